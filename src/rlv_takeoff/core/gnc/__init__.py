"""Guidance, navigation and control inside the loop: TLC guidance, MPC/IMPC and the constrained MPC
with its QP, the baseline feedback laws, allocation, open-loop schedules, sensors and the
controllers' model."""

"""Designs made before a run flies: the nominal trajectory, the paper's gains, the baseline gain
tables, the controller registry, and packing all of it with the configuration into the core's
arrays."""

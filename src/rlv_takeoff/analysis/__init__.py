"""Linear analysis along a run: linearisation of (1) and the laws as LTI systems (python-control)."""

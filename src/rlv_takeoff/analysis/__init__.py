"""Linear analysis along a run: linearisation of (1), the laws as LTI systems (python-control)."""

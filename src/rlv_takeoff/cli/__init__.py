"""The ``rlv-takeoff`` command line."""

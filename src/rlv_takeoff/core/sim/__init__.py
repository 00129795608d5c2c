"""The compiled takeoff: the multi-rate loop, RK4 with the events, the recorder and the running
statistics."""

"""The vehicle and its world: one module per physical effect (frames, atmosphere, aerodynamics,
propulsion, gear, actuators, wind, turbulence) and the equations of motion (1) that sum them."""

"""Built-in scenarios, as TOML data files (``rlv-takeoff list`` shows them)."""

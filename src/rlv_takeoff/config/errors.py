"""The one error type for user mistakes in configuration."""


class ConfigError(ValueError):
    """A user mistake in a vehicle or scenario file; its message is one line."""

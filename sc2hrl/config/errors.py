"""The one exception of a config that parses but makes no sense."""


class ConfigError(ValueError):
    """A config value that parses but makes no sense; the message names the key."""

"""YAML configuration shipped with trolleybot (read with trolleybot.config)."""

"""Built-in case files (TOML)."""

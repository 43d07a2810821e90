"""The package version, in one place (read by pyproject.toml and at run time)."""

__version__ = "0.2.0"

"""The package version (one place: pyproject reads nothing from it, keep both equal)."""

__version__ = "0.1.0"

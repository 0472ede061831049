"""The package version, in a leaf module so any layer can import it without importing
:mod:`uph` itself (no import circle)."""

__version__ = "0.4.0"

"""The version of trackstab_exact (the one source: setuptools reads it, ``trackstab --version`` prints it)."""

__version__ = "0.1.0"

"""hsrwalk: Hong & Lee 2016 humanoid walking with an evolutionary optimised CPG, in PyBullet."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("hsrwalk")
except PackageNotFoundError:  # pragma: no cover - running from a source tree without install
    __version__ = "0.0.0"

__all__ = ["__version__"]

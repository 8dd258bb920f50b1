"""hsrwalk: Hong & Lee 2016 humanoid walking with an evolutionary optimised CPG, in PyBullet."""

from importlib.metadata import PackageNotFoundError, version

from hsrwalk.jit_cache import use_source_keyed_cache

use_source_keyed_cache()

try:
    __version__ = version("hsrwalk")
except PackageNotFoundError:  # pragma: no cover - running from a source tree without install
    __version__ = "0.0.0"

__all__ = ["__version__"]

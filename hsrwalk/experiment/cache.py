"""A run directory's cache of finished rollouts, so that an interrupted experiment redoes none of them.

Each finished walk's metrics are written atomically to ``<run>/rollouts/<key>.json``, the key being a
hash of the walk's full spec and of what was asked of it (metrics only, or trace and recording).
"""

from __future__ import annotations

import hashlib
import json
from math import isfinite
from pathlib import Path
from typing import Any

from hsrwalk.io import atomic_write_json
from hsrwalk.spec.walk import WalkSpec


def walk_key(spec: WalkSpec, kind: str) -> str:
    """A stable key of a walk (spec JSON plus ``kind``); an undisturbed walk's leaves out its
    ``disturbances`` (its key is what it was before walks could be disturbed)."""
    plain = {"disturbances"} if spec.disturbances.none else None
    payload = spec.model_dump_json(exclude=plain) + "|" + kind
    return hashlib.sha256(payload.encode()).hexdigest()[:20]


#: The key under which a cache entry names its top-level non-finite floats ("nan", "inf", "-inf").
NONFINITE = "_nonfinite"


class RolloutCache:
    """Finished walks of one run directory."""

    def __init__(self, root: Path) -> None:
        self.dir = root / "rollouts"
        self.dir.mkdir(parents=True, exist_ok=True)
        self.hits = 0
        self.misses = 0

    def get(self, key: str) -> dict[str, Any] | None:
        """The cached metrics, or None (a corrupt entry counts as missing)."""
        f = self.dir / f"{key}.json"
        if not f.exists():
            return None
        try:
            data: dict[str, Any] = json.loads(f.read_text())
        except (OSError, json.JSONDecodeError):
            return None
        self.hits += 1
        for name, text in data.pop(NONFINITE, {}).items():
            data[name] = float(text)
        return data

    def put(self, key: str, metrics: dict[str, Any]) -> None:
        """Store finished metrics (strict JSON: the top-level non-finite floats named under
        :data:`NONFINITE`, so that :meth:`get` gives them back, bit for bit)."""
        self.misses += 1
        odd = {k: repr(v) for k, v in metrics.items() if isinstance(v, float) and not isfinite(v)}
        atomic_write_json(self.dir / f"{key}.json", {**metrics, NONFINITE: odd} if odd else metrics)

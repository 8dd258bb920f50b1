"""Fingerprint three whole walks (one per condition) to check that a refactor moves no bit.

Usage: python tools/fingerprint_walks.py OUT.json [--compare BASE.json] [--engine pybullet|mujoco]

Each walk is experiments/walk.yaml on the calibrated robot at S = 5 cm with a micro-perturbed
posture; the fingerprint holds the SHA-256 of the trace array, of the CPG rows, the metrics and the
command events. With --compare, prints every difference and exits 1 if there is any.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def fingerprint(engine: str) -> dict[str, dict[str, object]]:
    """The fingerprint of each condition's walk."""
    from hsrwalk.sim.rollout import rollout
    from hsrwalk.spec import load_robot
    from hsrwalk.spec.walk import load_walk

    robot = load_robot(ROOT / "data" / "robots" / "hsrix-calibrated.yaml")
    out: dict[str, dict[str, object]] = {}
    for cond in ("constant", "cpg", "cpg-feedback"):
        overrides = {
            "condition": cond,
            "gait": {"command": {"step_length": 0.05}},
            "posture_offsets": [1e-6 * i for i in range(12)],
            "sim": {"engine": engine},
        }
        spec = load_walk(ROOT / "experiments" / "walk.yaml", overrides)
        r = rollout(spec.model_copy(update={"robot": robot}), keep_trace=True)
        assert r.trace is not None
        arr = np.ascontiguousarray(r.trace.to_numpy(dtype=np.float64))
        out[cond] = {
            "trace_sha": hashlib.sha256(arr.tobytes()).hexdigest(),
            "shape": list(arr.shape),
            "cpg_sha": hashlib.sha256(np.ascontiguousarray(r.cpg_trace).tobytes()).hexdigest(),
            "metrics": json.loads(json.dumps(r.metrics.to_dict(), default=str)),
            "events": [str(e) for e in r.events],
        }
    return out


def main() -> int:
    """Write the fingerprint; compare it with a base one if asked."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--compare", type=Path)
    ap.add_argument("--engine", default="pybullet", choices=("pybullet", "mujoco"))
    args = ap.parse_args()
    fp = fingerprint(args.engine)
    args.out.write_text(json.dumps(fp, indent=1, sort_keys=True))
    if args.compare is None:
        return 0
    base = json.loads(args.compare.read_text())
    diffs = [(c, k) for c in base for k in base[c] if base[c][k] != fp.get(c, {}).get(k)]
    for c, k in diffs:
        print(f"{c}.{k}: differs")
    print("identical" if not diffs else f"{len(diffs)} differences")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())

"""Fingerprint three whole walks (one per condition) to check that a refactor moves no bit.

Usage: python tools/fingerprint_walks.py OUT.json [--compare BASE.json] [--engine pybullet|mujoco]

Each walk is experiments/walk.yaml on the calibrated robot at S = 5 cm with a micro-perturbed
posture; the fingerprint holds the SHA-256 of the trace array, of the CPG rows, the metrics and the
command events. Two more walks are pushed (cpg-feedback, a lateral push anchored to step 2's single
support and one at a time), and in MuJoCo every walk is also walked without a trace, by the
compiled loop (its metrics and CPG rows). With --compare, prints every difference of the base's
fields (metrics added since are listed, not counted) and exits 1 if there is any.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


#: The pushed walks: a push anchored to the gait and one to the clock, at the torso's COM (as
#: every push was before pushes at the body's COM), and a named push at the body's COM.
PUSHES = {
    "cpg-feedback+push-step": {"step": 2, "phase": 0.3, "direction": [0, 1, 0], "impulse": 0.6,
                               "point": "torso_com"},
    "cpg-feedback+push-time": {"step": None, "time": 2.1, "direction": [1, 0, 0], "impulse": 1.0,
                               "point": "torso_com"},
    "cpg-feedback+push-inward": {"step": 2, "phase": 0.5, "direction": "inward", "impulse": 0.6,
                                 "point": "body_com"},
}  # fmt: skip


def fingerprint(engine: str) -> dict[str, dict[str, object]]:
    """The fingerprint of each condition's walk (and the pushed walks)."""
    from hsrwalk.sim.walk.rollout import rollout
    from hsrwalk.spec import load_robot
    from hsrwalk.spec.walk import load_walk

    robot = load_robot(ROOT / "data" / "robots" / "hsrix-calibrated.yaml")
    out: dict[str, dict[str, object]] = {}
    walks = {c: (c, None) for c in ("constant", "cpg", "cpg-feedback")}
    walks |= {name: ("cpg-feedback", push) for name, push in PUSHES.items()}
    for name, (cond, push) in walks.items():
        overrides = {
            "condition": cond,
            "gait": {"command": {"step_length": 0.05}},
            "posture_offsets": [1e-6 * i for i in range(12)],
            "sim": {"engine": engine},
        }
        if push is not None:
            overrides["disturbances"] = {"pushes": [{"duration": 0.1, **push}]}
        spec = load_walk(ROOT / "experiments" / "walk.yaml", overrides)
        spec = spec.model_copy(update={"robot": robot})
        r = rollout(spec, keep_trace=True)
        assert r.trace is not None
        arr = np.ascontiguousarray(r.trace.to_numpy(dtype=np.float64))
        if engine == "mujoco":
            c = rollout(spec, keep_trace=False)
            out[name + "/compiled"] = {
                "cpg_sha": hashlib.sha256(np.ascontiguousarray(c.cpg_trace).tobytes()).hexdigest(),
                "metrics": json.loads(json.dumps(c.metrics.to_dict(), default=str)),
            }
        out[name] = {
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
    diffs = []
    for c in base:
        for k, was in base[c].items():
            now = fp.get(c, {}).get(k)
            if k == "metrics" and isinstance(now, dict) and isinstance(was, dict):
                added = sorted(set(now) - set(was))
                if added:
                    print(f"{c}.metrics: new fields {', '.join(added)}")
                now = {x: now.get(x) for x in was}
            if was != now:
                diffs.append((c, k))
    for c, k in diffs:
        print(f"{c}.{k}: differs")
    print("identical" if not diffs else f"{len(diffs)} differences")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())

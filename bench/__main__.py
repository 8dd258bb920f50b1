"""Run the benchmarks and write bench/results.json: `python -m bench [--only NAME ...]`.

``optimizers`` runs TPEP (its defaults) on the constrained suite, two seeds at 100,000 evaluations,
in about a minute on 2 cores. ``optimizers-comparison`` adds the 1997 scheme, scipy DE, CMA-ES,
pymoo ISRES and the TPEP ablation (each new option off in turn); it takes about half an hour and runs
only when named: ``python -m bench --only optimizers-comparison``.
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path
from typing import Any

from hsrwalk.io import atomic_write_json

from . import optimizers

#: Figures copied to the top level of results.json (each also sits under its suite).
HEADLINE = (
    "tick_us",
    "rollout_overhead",
    "recording_overhead",
    "pool_speedup",
    "ray_speedup",
    "tpep_solved",
    "sensitivity_cv_f",
    "sensitivity_cv_zmp_var_x",
    "sensitivity_cv_zmp_var_y",
    "ray_cluster_overhead",
    "ray_cluster_speedup",
    "mujoco_walk_speedup",
    "mujoco_rollout_overhead",
    "robustness_branch_ratio",
    "dcm_kernel_us",
    "dcm_controller_us",
)
#: Suites that run only when named with --only (they take many minutes).
ON_REQUEST = ("optimizers-comparison", "walk-optimizers")


def _machine() -> dict[str, Any]:
    import os

    return {
        "platform": platform.platform(),
        "python": platform.python_version(),
        "cpus": os.cpu_count(),
    }


def main() -> None:
    parser = argparse.ArgumentParser(prog="python -m bench", description=__doc__)
    parser.add_argument("--only", nargs="*", default=None, help="benchmarks to run (default: all)")
    parser.add_argument("--out", type=Path, default=Path(__file__).parent / "results.json")
    args = parser.parse_args()
    suites = {
        "optimizers": lambda: optimizers.run(),
        "optimizers-comparison": optimizers.run_comparison,
    }
    try:
        from . import balance, branching, engines, performance, sensitivity, walk_comparison

        suites.update(performance.SUITES)
        suites.update(engines.SUITES)
        suites.update(sensitivity.SUITES)
        suites.update(walk_comparison.SUITES)
        suites.update(branching.SUITES)
        suites.update(balance.SUITES)
    except ImportError:
        pass
    try:
        import ray  # noqa: F401

        from . import ray_cluster

        suites["ray_cluster"] = ray_cluster.run
    except ImportError:
        pass
    results: dict[str, Any] = json.loads(args.out.read_text()) if args.out.exists() else {}
    results["machine"] = _machine()
    for name, fn in suites.items():
        if (args.only and name not in args.only) or (not args.only and name in ON_REQUEST):
            continue
        t0 = time.perf_counter()
        out = fn()
        results[name] = out
        # the headline figures also at the top level
        results.update({k: v for k, v in out.items() if k in HEADLINE})
        print(f"\n## {name} ({time.perf_counter() - t0:.1f} s)\n")
        if name.startswith("optimizers"):
            print(optimizers.table(out))
        else:
            print(json.dumps(out, indent=2))
        atomic_write_json(args.out, results)
    print(f"\nwrote {args.out}")


if __name__ == "__main__":
    main()

"""Regenerate data/reference/walk-replicates.json (the intervals another machine must reproduce).

Run: python tools/make_reference.py
"""

from __future__ import annotations

from hsrwalk.experiment.reference import REFERENCE, reference_intervals
from hsrwalk.io import atomic_write_json

if __name__ == "__main__":
    result = reference_intervals()
    atomic_write_json(REFERENCE, result)
    for c, r in result["conditions"].items():
        print(f"{c}: f = {r['mean_f_N']:.2f} N [{r['ci_low']:.2f}, {r['ci_high']:.2f}]")
    print(f"wrote {REFERENCE}")

"""How chaotic the default walks are: ``hsrwalk sensitivity`` on the default experiment.

Eight copies of each condition at the experiment's step lengths, the torso COM moved sideways by
k micrometres (k = 0..7). Writes the worst CV of f over the three conditions
(``sensitivity_cv_f``) and the worst CVs of the x and y ZMP variances, beside the issue's targets
(5 % and 10 %), and the same for the rigid contact (``rigid_*``) measured in the same run.
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]


def _worst(result: dict[str, Any], metric: str) -> float:
    return max(float(s[metric]["cv"]) for s in result["conditions"].values())


def sensitivity() -> dict[str, Any]:
    """The default contact and the rigid one, each at its own experiment's steps."""
    from hsrwalk.experiment.sensitivity import run_sensitivity
    from hsrwalk.spec.experiment import load_experiment

    out: dict[str, Any] = {}
    for prefix, overrides in (("", {}), ("rigid_", {"sim.contact.model": "rigid"})):
        spec = load_experiment(ROOT / "experiments" / "paper.yaml", overrides)
        with tempfile.TemporaryDirectory() as tmp:
            r = run_sensitivity(spec, Path(tmp))
        out[f"{prefix}sensitivity_cv_f"] = r["worst_cv_f"]
        out[f"{prefix}sensitivity_cv_zmp_var_x"] = _worst(r, "zmp_var_x_cm2")
        out[f"{prefix}sensitivity_cv_zmp_var_y"] = _worst(r, "zmp_var_y_cm2")
        out[f"{prefix}conditions"] = r["conditions"]
    out["targets"] = {"cv_f": 0.05, "cv_zmp_var": 0.10}
    return out


SUITES = {"sensitivity": sensitivity}

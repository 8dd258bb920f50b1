"""The paper's published results (Hong & Lee 2016, sec. 3; method notes sec. 5), the reference
every report sets ours beside."""

from __future__ import annotations

#: f [N] over the seven steps, and the maximum step length [cm], per condition.
PAPER: dict[str, dict[str, float]] = {
    "constant": {"f_N": 15341.43, "max_step_cm": 5.5},
    "cpg": {"f_N": 20199.36, "max_step_cm": 6.5},
    "cpg-feedback": {"f_N": 13513.12, "max_step_cm": 6.5},
}

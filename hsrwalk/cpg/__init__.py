"""The CPG: two Matsuoka neural oscillators (eq. 3-4), GRF feedback (eq. 7), and signal analysis."""

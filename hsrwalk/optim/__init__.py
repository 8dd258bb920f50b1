"""Constrained optimisation: TPEP (two-phase evolutionary programming), evaluation backends, checkpoints."""

"""Experiments: run directories with provenance, conditions, maximum-step search, metrics."""

"""Balance laws beside the vertical motion: the state estimator and the DCM stabilizer."""

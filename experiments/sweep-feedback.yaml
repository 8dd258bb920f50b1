# yaml-language-server: $schema=../docs/schemas/sweep.json
# The feedback question, asked fairly: f of the cpg-feedback walk over a map of (k_com, k_foot),
# both signs of both gains, Table 3's point (-0.001959, -0.000165) and zero included, for both
# readings of eq. 7 (absolute |sum F - m g|, as printed; signed sum F - m g), in MuJoCo, at the
# paper's common step of 5.5 cm, 4 paired replicates. Every point is paired with the zero-gain
# point of its law (the feedback walk without feedback is the cpg walk bit for bit); the map
# (figures/gain-map.png, gain-map.csv) shows f with feedback / f without and marks where the 95 %
# interval excludes 1. The oscillator is Table 3's, so the map does not depend on our optimisation.
# Run: hsrwalk sweep experiments/sweep-feedback.yaml --out runs/gain-map     (about 3 minutes)
experiment: paper-table3.yaml
grid:
  sim.engine: [mujoco]
  cpg.feedback.law: [absolute, signed]
  cpg.k_com: [-0.01, -0.005, -0.001959, -0.001, 0.0, 0.001, 0.0025, 0.005, 0.01]   # 1/N
  cpg.k_foot: [-0.05, -0.01, -0.000165, 0.0, 0.02, 0.1, 0.2, 0.3]                  # 1/N
  condition: [cpg-feedback]
step_length: 0.055
replicates: {n: 4, kind: seeded, com_offset: 1.0e-6, posture_offset: 1.0e-6}
backend: pool

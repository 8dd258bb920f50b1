# yaml-language-server: $schema=../docs/schemas/sweep.json
# The feedback gain map of experiments/sweep-feedback.yaml in PyBullet, on a coarser grid: f of the
# cpg-feedback walk over (k_com, k_foot), both signs, Table 3's point and zero included, both
# readings of eq. 7, at the paper's common step of 5.5 cm, 4 paired replicates, each point paired
# with the zero-gain point of its law. Table 3's oscillator.
# Run: hsrwalk sweep experiments/sweep-feedback-pybullet.yaml --out runs/gain-map-pybullet   (about 5 minutes)
experiment: paper-table3.yaml
grid:
  sim.engine: [pybullet]
  cpg.feedback.law: [absolute, signed]
  cpg.k_com: [-0.005, -0.001959, 0.0, 0.0025, 0.01]  # 1/N
  cpg.k_foot: [-0.000165, 0.0, 0.1, 0.2]              # 1/N
  condition: [cpg-feedback]
step_length: 0.055
replicates: {n: 4, kind: seeded, com_offset: 1.0e-6, posture_offset: 1.0e-6}
backend: pool

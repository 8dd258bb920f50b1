# yaml-language-server: $schema=../docs/schemas/sweep.json
# Why drawn JVRC-1 robots deviate laterally under the DCM stabilizer: the same 8 robots of
# experiments/jvrc1-balance.yaml (replicates_of: experiment), their encoder zeros drawn within
# +-0, 0.25 and 0.5 deg (the balance run's) and every other factor as drawn there (each factor is
# drawn whatever its half-width, so the robots differ in the encoder zeros only). Each walks open
# loop and under the stabilizer at the scaled 4 cm step (the balance run's common protocol), the
# stabilizer with its kinematic estimator and with the engine's state (is it the estimator?).
# Run: hsrwalk sweep experiments/sweep-encoder-zeros.yaml --out runs/sweep-encoder-zeros
experiment: jvrc1-balance.yaml
grid:
  replicates.model.joint_offset: [0.0, 0.0043633, 0.0087266]   # rad: 0, 0.25, 0.5 deg
  balance.estimator.kind: [kinematic, ground-truth]           # the stabilizer's COM: sensed, or the engine's
  condition: [constant, constant+dcm, cpg+dcm]
step_length: 0.1434               # m: 0.04 m * lambda
replicates_of: experiment         # the experiment's 8 drawn robots, the swept factor changed
backend: pool

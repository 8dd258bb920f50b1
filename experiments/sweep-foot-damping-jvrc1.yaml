# yaml-language-server: $schema=../docs/schemas/sweep.json
# Kajita's foot damping on JVRC-1 under the DCM stabilizer (experiments/sweep-foot-damping.yaml on
# HSR-IX): its gain (omega per Zc of CoP error) against its leak (omega), on the 8 robots of
# experiments/jvrc1-balance.yaml (replicates_of: experiment), constant+dcm and cpg+dcm at the scaled
# 4 cm step, flat: the walks of issue 38's target (the ZMP's sd about the plan at most 1 cm).
# Run: hsrwalk sweep experiments/sweep-foot-damping-jvrc1.yaml --out runs/sweep-foot-damping-jvrc1
experiment: jvrc1-balance.yaml
grid:
  balance.foot_damping: [0.25, 0.5, 1.0]            # omega / Zc
  balance.foot_leak: [0.2, 0.05, 0.02]              # omega
  condition: [constant+dcm, cpg+dcm]
step_length: 0.1434               # m: 0.04 m * lambda
replicates_of: experiment         # the experiment's 8 drawn robots
backend: pool

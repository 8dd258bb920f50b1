# yaml-language-server: $schema=../docs/schemas/sweep.json
# Kajita's foot force difference control on JVRC-1 under the DCM stabilizer: its gain (sqrt(g Zc) per
# share of the weight; 0 is off, 0.014 the default, Caron's 1e-4 s/kg on HRP-4) against the foot
# damping's gain (omega per Zc of CoP error), on the 8 robots of experiments/jvrc1-balance.yaml
# (replicates_of: experiment), constant+dcm and cpg+dcm at the scaled 4 cm step, flat: the walks of
# issue 38's target (the ZMP's sd about the plan at most 1 cm).
# Run: hsrwalk sweep experiments/sweep-force-difference-jvrc1.yaml --out runs/sweep-force-difference-jvrc1
experiment: jvrc1-balance.yaml
grid:
  balance.force_difference: [0.0, 0.014, 0.03]      # sqrt(g Zc) per share of the weight
  balance.foot_damping: [0.25, 0.5]                 # omega / Zc
  condition: [constant+dcm, cpg+dcm]
step_length: 0.1434               # m: 0.04 m * lambda
replicates_of: experiment         # the experiment's 8 drawn robots
backend: pool

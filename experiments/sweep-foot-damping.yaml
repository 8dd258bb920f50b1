# yaml-language-server: $schema=../docs/schemas/sweep.json
# Kajita's foot damping on HSR-IX under the DCM stabilizer: its gain (omega per Zc of CoP error)
# against its leak (the rate at which each sole's damping angle returns to zero, in omega). A
# sole whose ankle must hold a steady correction (an encoder zero off by 0.5 deg, a COM off its
# model) keeps a CoP error of leak * angle / gain in steady state, which alternates with the
# support foot. Every point walks constant+dcm and cpg+dcm at 4 cm on 8 robots drawn within model
# error the controller does not know (experiments/paper-balance.yaml's), flat and pushed inward
# with 1.2 N*s at mid single support of step 3 (about 1.2 times the ankle-only bound J0).
# experiments/sweep-foot-damping-jvrc1.yaml and -talos.yaml ask the same on the larger robots.
# Run: hsrwalk sweep experiments/sweep-foot-damping.yaml --out runs/sweep-foot-damping
experiment: paper-balance.yaml
cases:
  flat: {disturbances: {}}
  pushed-inward: {disturbances: {pushes: [{step: 3, phase: 0.5, support: single, direction: inward, impulse: 1.2, duration: 0.1}]}}
grid:
  balance.foot_damping: [0.25, 0.5, 1.0]            # omega / Zc
  balance.foot_leak: [0.2, 0.05, 0.02]              # omega
  condition: [constant+dcm, cpg+dcm]
step_length: 0.04
replicates:
  kind: model
  controller_model: nominal
  n: 8
  seed: 0
  model:
    distribution: uniform
    com_offset: 0.003
    link_mass: 0.05
    pad_stiffness: 0.25
    pad_damping: 0.25
    servo_gain: 0.20
    friction: 0.20
    thigh_length: 0.002
    shank_length: 0.002
    hip_spacing: 0.002
    ankle_height: 0.002
    foot_length: 0.005
    foot_width: 0.005
    joint_offset: 0.0087266
    fsr_noise: 0.0
    fsr_gain: 0.05
    joint_damping: 0.30
    joint_friction: 0.30
backend: pool

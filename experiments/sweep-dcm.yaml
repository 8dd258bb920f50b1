# yaml-language-server: $schema=../docs/schemas/sweep.json
# The DCM stabilizer's gains (balance: kind dcm; hsrwalk.balance), swept around its defaults on
# HSR-IX in MuJoCo: the DCM gain k_p (its error decays at omega (k_p - 1)), the COM admittance
# (omega^2 per metre of ZMP error) and Kajita's foot damping (omega per Zc of CoP error), each
# in the robot's own units (omega = sqrt(g / Zc), Zc), so that the same numbers are the same law
# on JVRC-1 and TALOS. Every point walks constant+dcm and cpg+dcm at 4 cm on 4 robots drawn
# within model error the controller does not know (experiments/paper-balance.yaml's ranges),
# flat and pushed inward (toward the swing foot, the hardest lateral push) with 1.2 N*s at mid
# single support of step 3: about 1.2 times the ankle-only capture bound J0. The summary gives
# each point's ZMP variance (measured minus planned) with its interval and how many walks
# completed; the defaults (k_p 2, admittance 3, damping 0.25) sit inside the grid.
# Run: hsrwalk sweep experiments/sweep-dcm.yaml --out runs/sweep-dcm     (about 10 minutes)
experiment: paper-balance.yaml
cases:
  flat: {disturbances: {}}
  pushed-inward: {disturbances: {pushes: [{step: 3, phase: 0.5, support: single, direction: inward, impulse: 1.2, duration: 0.1}]}}
grid:
  balance.k_p: [1.0, 1.5, 2.0, 3.0, 4.0]            # 1: omega (k_p - 1) = 0, no DCM feedback
  balance.com_admittance: [0.0, 1.5, 3.0, 6.0]      # omega^2
  balance.foot_damping: [0.0, 0.25, 0.5]            # omega / Zc
  condition: [constant+dcm, cpg+dcm]
step_length: 0.04
replicates:
  kind: model
  controller_model: nominal
  n: 4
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

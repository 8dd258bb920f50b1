# yaml-language-server: $schema=../docs/schemas/experiment.json
# Pushes under both balance laws: experiments/paper-balance.yaml's six conditions (the three
# vertical motions open loop and under the DCM stabilizer) pushed at the body's COM at mid single
# support of step 3, every magnitude of each grid walked by every condition and replicate
# (robustness.search: grid), on 8 drawn robots. Each push is also scored against the physics:
# the capture-point bound J0 = m omega d of the LIPM at the push's first sample (the largest
# impulse the ankles alone could absorb), and eta = first failure / J0 per replicate.
# Run: hsrwalk run-experiment experiments/paper-balance-robustness.yaml
robot: ../data/robots/hsrix-calibrated.yaml
cpg: ../data/cpg/optimized-table3-gains.yaml
sim: {engine: mujoco}
gait:
  command: {single_support: 0.8, double_support: 0.4}   # Tss, Tds [s] (paper)
  n_steps: 7
conditions: [constant, cpg, cpg-feedback, constant+dcm, cpg+dcm, cpg-feedback+dcm]
balance:                        # the stabilizer of the +dcm conditions (its defaults, written out)
  kind: dcm
  k_p: 2.0                      # DCM gain: its error decays at omega (k_p - 1)
  k_i: 0.0                      # integral gain, in units of omega
  com_admittance: 3.0           # the COM reference accelerates at 3 omega^2 (p_measured - p_d)
  com_lipm: 0.0                 # no LIPM feedforward of the ZMP shift (unstable with the servos' lag)
  com_damping: 3.0              # in units of omega
  com_limit: 0.15               # largest COM shift per axis, in units of Zc
  foot_damping: 0.25            # Kajita 2010's damping of each sole's CoP: omega per Zc of error
  foot_leak: 0.2                # in units of omega
  ankle_limit: 0.1              # rad
  reach: saturate               # a COM shift the legs cannot reach shrinks to one they do
  estimator: {kind: kinematic, position_gain: 0.3, velocity_gain: 0.05}
max_step: {low: 0.01, high: 0.12, resolution: 0.001, method: bisect}   # m
feedback_step: same-as-cpg
common_step: null               # the largest step that every condition reaches
perturbations:
  - {name: nominal, seed: 0}
backend: pool
replicates:
  kind: model     # each replicate a robot and world drawn from the ranges below; replicate 0 nominal
  controller_model: nominal   # the drawn robot is the plant; the controller keeps the nominal model
  n: 8
  seed: 0
  model:
    distribution: uniform   # within +- each half-width
    com_offset: 0.003       # m, torso COM in x and in y
    link_mass: 0.05         # each of the 13 links' masses, +-5 %
    pad_stiffness: 0.25     # sole pads' Young's modulus, +-25 %
    pad_damping: 0.25       # sole pads' viscosity, +-25 %
    servo_gain: 0.20        # position-servo gain Kp, +-20 %
    friction: 0.20          # floor friction coefficient, +-20 %
    thigh_length: 0.002     # m, both legs' thigh, +-2 mm
    shank_length: 0.002     # m, both legs' shank, +-2 mm
    hip_spacing: 0.002      # m, +-2 mm
    ankle_height: 0.002     # m, +-2 mm
    foot_length: 0.005      # m, the sole's length, +-5 mm
    foot_width: 0.005       # m, the sole's width, +-5 mm
    joint_offset: 0.0087266 # rad, each joint's encoder zero, +-0.5 deg
    fsr_noise: 0.0          # N
    fsr_gain: 0.05          # each sole's FSR gain error, +-5 %
    joint_damping: 0.30     # each joint's damping, +-30 %
    joint_friction: 0.30    # each joint's friction, +-30 %
robustness:
  step_length: 0.04              # m: a step every condition walks
  search: grid                   # every magnitude of every grid
  tests:
    # inward: toward the swing foot (+y here), outward: over the support foot's outer edge (-y)
    - {name: inward-push, kind: push, direction: inward, point: body_com, step: 3, phase: 0.5,
       support: single, duration: 0.1, low: 0.4, high: 4.0, resolution: 0.05}      # N s
    - {name: outward-push, kind: push, direction: outward, point: body_com, step: 3, phase: 0.5,
       support: single, duration: 0.1, low: 0.6, high: 3.0, resolution: 0.05}      # N s
    - {name: forward-push, kind: push, direction: forward, point: body_com, step: 3, phase: 0.5,
       support: single, duration: 0.1, low: 1.0, high: 4.0, resolution: 0.1}       # N s
    - {name: backward-push, kind: push, direction: backward, point: body_com, step: 3,
       phase: 0.5, support: single, duration: 0.1, low: 1.0, high: 4.0, resolution: 0.1}  # N s
record: false

robot:
  name: hsrix
  height: 0.528
  mass: 5.5
  legs:
    thigh_length: 0.094526749
    shank_length: 0.094526749
    ankle_height: 0.03
    hip_spacing: 0.07
    masses:
      hip_yaw: 0.1
      hip_roll: 0.18
      thigh: 0.22
      shank: 0.2
      ankle: 0.1
      foot: 0.12
    right_masses: null
    foot:
      length: 0.1
      width: 0.06
      thickness: 0.01
      ankle_x_offset: 0.0
  torso:
    width: 0.12
    depth: 0.08
    com_height: 0.09
    com_x: 0.0
    com_y: 0.0
  joints:
    hip_yaw:
      lower: -0.8
      upper: 0.8
      velocity: 6.0
      torque: 3.0
    hip_roll:
      lower: -0.6
      upper: 0.6
      velocity: 6.0
      torque: 6.0
    hip_pitch:
      lower: -1.8
      upper: 1.0
      velocity: 6.0
      torque: 6.0
    knee:
      lower: -0.05
      upper: 2.4
      velocity: 6.0
      torque: 8.0
    ankle_pitch:
      lower: -1.2
      upper: 1.2
      velocity: 6.0
      torque: 6.0
    ankle_roll:
      lower: -0.6
      upper: 0.6
      velocity: 6.0
      torque: 4.0
  nominal:
    com_height: 0.2395
    foot_spacing: null
  knee_margin: 0.002
sim:
  engine: pybullet
  time_step: 0.001
  control_period: 0.005
  solver_iterations: 50
  gravity: 9.81
  position_gain: 0.3
  velocity_gain: 1.0
  interpolate_targets: true
  gui: false
  contact:
    model: compliant
    pad:
      side: 0.015
      thickness: 0.003
      youngs_modulus: 1600000.0
      viscosity: 4000.0
    lateral_friction: 1.0
    spinning_friction: 0.003
    rolling_friction: 0.0
    restitution: 0.0
    friction_anchor: true
  fsr:
    bandwidth: null
    noise: 0.0
    resolution: 0.0
  fall:
    min_torso_height: 0.12
    max_tilt: 0.6
    max_speed: 1000.0
  settle_time: 0.5
gait:
  command:
    step_length: 0.04
    lateral_step: null
    turn: 0.0
    single_support: 0.8
    double_support: 0.4
  n_steps: 7
  foot_height: 0.01
  foot_touchdown: eq6
  touchdown_time: 0.1
  start_time: 1.0
  stop_time: 1.0
  rest_time: 0.5
  first_swing: right
  zmp_margin: 0.005
  zmp_family: two-level
  min_replan_time: 0.1
  changes: []
cpg:
  c: 2.999695583157964
  tau: 0.31718173092540725
  tau_prime: 0.20653682271757043
  a: 0.4968996642116032
  k_com: -0.001959
  k_foot: -0.000165
  feedback:
    law: absolute
  beta: 2.5
  w_fe: 2.0
  cross:
    ee: 0.0
    ef: 0.5
    fe: 0.5
    ff: 0.0
  init1:
    u_e: 0.768
    u_f: -0.028
    v_e: 0.442
    v_f: 0.258
  init2:
    u_e: 0.767
    u_f: -0.026
    v_e: 0.442
    v_f: 0.258
  a_com: 0.01
  a_foot: 0.01
  com_reading: dip
cpg_warmup: 3.6
conditions:
- constant
- cpg
- cpg-feedback
- constant+dcm
- cpg+dcm
- cpg-feedback+dcm
max_step:
  low: 0.01
  high: 0.12
  resolution: 0.001
  method: bisect
  fraction: 0.9
  walk_at: nominal
  window: 15
feedback_step: same-as-cpg
common_step: null
perturbations:
- name: nominal
  seed: 0
  torso_com_y: null
  torso_com_x: null
replicates:
  n: 18
  kind: model
  com_offset: 1.0e-06
  posture_offset: 1.0e-06
  seed: 0
  controller_model: nominal
  model:
    distribution: uniform
    com_offset: 0.003
    link_mass: 0.05
    pad_stiffness: 0.25
    pad_damping: 0.25
    servo_gain: 0.2
    friction: 0.2
    thigh_length: 0.002
    shank_length: 0.002
    hip_spacing: 0.002
    ankle_height: 0.002
    foot_length: 0.005
    foot_width: 0.005
    joint_offset: 0.0087266
    joint_damping: 0.3
    joint_friction: 0.3
    fsr_gain: 0.05
    fsr_noise: 0.0
metrics:
  window: steps
  transition_window: 0.05
findings:
  margin: 0.02
  min_spread: 0.0001
disturbances:
  terrain:
    kind: flat
  pushes: []
robustness: null
backend: pool
workers: 1
ray_address: null
record: true

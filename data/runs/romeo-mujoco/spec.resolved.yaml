robot:
  kind: imported
  name: romeo
  description: package://example-robot-data/robots/romeo_description/urdf/romeo.urdf
  package_dirs: []
  base_link: body
  legs:
    left:
      joints:
      - LHipYaw
      - LHipRoll
      - LHipPitch
      - LKneePitch
      - LAnklePitch
      - LAnkleRoll
      sole:
        frame: l_sole
        parent: null
        xyz:
        - 0.0
        - 0.0
        - 0.0
        rpy:
        - 0.0
        - 0.0
        - 0.0
        length: 0.1778
        width: 0.1119
        thickness: 0.01
    right:
      joints:
      - RHipYaw
      - RHipRoll
      - RHipPitch
      - RKneePitch
      - RAnklePitch
      - RAnkleRoll
      sole:
        frame: r_sole
        parent: null
        xyz:
        - 0.0
        - 0.0
        - 0.0
        rpy:
        - 0.0
        - 0.0
        - 0.0
        length: 0.1778
        width: 0.1119
        thickness: 0.01
    root: null
  posture:
    srdf: null
    state: null
    keyframe: null
    joints:
      LHipYaw: 0.0
      LHipRoll: 0.0
      LHipPitch: -0.4898
      LKneePitch: 0.8217
      LAnklePitch: -0.332
      LAnkleRoll: 0.0
      RHipYaw: 0.0
      RHipRoll: 0.0
      RHipPitch: -0.4898
      RKneePitch: 0.8217
      RAnklePitch: -0.332
      RAnkleRoll: 0.0
    com_height: null
  knee_margin: 0.002
  base_com_offset:
  - 0.0
  - 0.0
sim:
  engine: mujoco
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
      youngs_modulus: 4253956.13
      viscosity: 17705.1694
    lateral_friction: 1.0
    spinning_friction: 0.00831486867
    rolling_friction: 0.0
    restitution: 0.0
    friction_anchor: true
  fsr:
    bandwidth: null
    noise: 0.0
    resolution: 0.0
  fall:
    min_torso_height: 0.332594747
    max_tilt: 0.6
    max_speed: 1000.0
  settle_time: 0.832409588
gait:
  command:
    step_length: 0.054761206
    lateral_step: null
    turn: 0.0
    single_support: 1.33185534
    double_support: 0.66592767
  n_steps: 7
  foot_height: 0.0277162289
  foot_touchdown: eq6
  touchdown_time: 0.166481918
  start_time: 1.66481918
  stop_time: 1.66481918
  rest_time: 0.832409588
  first_swing: right
  zmp_margin: 0.0138581144
  zmp_family: two-level
  min_replan_time: 0.166481918
  changes: []
cpg:
  c: 2.999695583157964
  tau: 0.528050228
  tau_prime: 0.343846463
  a: 0.4968996642116032
  k_com: -0.000265844251
  k_foot: -2.23911697e-05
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
  a_com: 0.013690301
  a_foot: 0.0277162289
  com_reading: dip
cpg_warmup: 5.99334903
conditions:
- constant
- cpg
- cpg-feedback
max_step:
  low: 0.0277162289
  high: 0.332594747
  resolution: 0.00277162289
  method: bisect
  fraction: 0.9
feedback_step: same-as-cpg
common_step: null
perturbations:
- name: nominal
  seed: 0
  torso_com_y: null
  torso_com_x: null
replicates:
  n: 8
  kind: seeded
  com_offset: 1.0e-06
  posture_offset: 1.0e-06
  seed: 0
  controller_model: nominal
  model: null
metrics:
  window: steps
  transition_window: 0.0832409588
findings:
  margin: 0.02
  min_spread: 0.0001
disturbances:
  terrain:
    kind: flat
  pushes: []
robustness: null
backend: pool
workers: null
ray_address: null
record: true

robot:
  kind: imported
  name: talos
  description: package://example-robot-data/robots/talos_data/robots/talos_reduced.urdf
  package_dirs: []
  base_link: base_link
  legs:
    left:
      joints: null
      sole:
        frame: left_sole_link
        parent: null
        xyz:
        - 0.0
        - 0.0
        - 0.0
        rpy:
        - 0.0
        - 0.0
        - 0.0
        length: 0.2
        width: 0.1
        thickness: 0.01
    right:
      joints: null
      sole:
        frame: right_sole_link
        parent: null
        xyz:
        - 0.0
        - 0.0
        - 0.0
        rpy:
        - 0.0
        - 0.0
        - 0.0
        length: 0.2
        width: 0.1
        thickness: 0.01
    root: null
  posture:
    srdf: package://example-robot-data/robots/talos_data/srdf/talos.srdf
    state: half_sitting
    keyframe: null
    joints: {}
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
      youngs_modulus: 7175000.0
      viscosity: 34320.0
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
  settle_time: 0.9565
gait:
  command:
    step_length: 0.1464
    lateral_step: null
    turn: 0.0
    single_support: 1.53
    double_support: 0.7652
  n_steps: 7
  foot_height: 0.0366
  foot_touchdown: eq6
  touchdown_time: 0.1913
  start_time: 1.913
  stop_time: 1.913
  rest_time: 0.9565
  first_swing: right
  zmp_margin: 0.0183
  zmp_family: two-level
  min_replan_time: 0.1913
  changes: []
cpg:
  c: 2.999695583157964
  tau: 0.6068
  tau_prime: 0.3951
  a: 0.4968996642116032
  k_com: -0.0001194
  k_foot: -1.005e-05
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
  a_com: 0.0366
  a_foot: 0.0366
  com_reading: dip
cpg_warmup: 6.887
conditions:
- constant
- cpg
- cpg-feedback
- constant+dcm
- cpg+dcm
- cpg-feedback+dcm
max_step:
  low: 0.0366
  high: 0.4392
  resolution: 0.00366
  method: bisect
  fraction: 0.9
  walk_at: nominal
  window: 15
feedback_step: same-as-cpg
common_step: 0.1464
perturbations:
- name: nominal
  seed: 0
  torso_com_y: null
  torso_com_x: null
replicates:
  n: 4
  kind: model
  com_offset: 1.0e-06
  posture_offset: 1.0e-06
  seed: 0
  controller_model: nominal
  model:
    distribution: uniform
    com_offset: 0.01098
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
robustness:
  step_length: 0.1464
  search: grid
  fraction: 0.9
  tests:
  - name: inward-push
    kind: push
    low: 12.56
    high: 125.6
    resolution: 3.139
    direction: inward
    frame: world
    point: body_com
    step: 3
    phase: 0.5
    support: single
    duration: 0.1913
    correlation_length: 0.05
    seed: 0
    seeds: 1
    distance: 0.2
    allow_straddle: false
  - name: outward-push
    kind: push
    low: 18.83
    high: 94.17
    resolution: 3.139
    direction: outward
    frame: world
    point: body_com
    step: 3
    phase: 0.5
    support: single
    duration: 0.1913
    correlation_length: 0.05
    seed: 0
    seeds: 1
    distance: 0.2
    allow_straddle: false
  - name: forward-push
    kind: push
    low: 31.39
    high: 125.6
    resolution: 6.278
    direction: forward
    frame: world
    point: body_com
    step: 3
    phase: 0.5
    support: single
    duration: 0.1913
    correlation_length: 0.05
    seed: 0
    seeds: 1
    distance: 0.2
    allow_straddle: false
  - name: backward-push
    kind: push
    low: 31.39
    high: 125.6
    resolution: 6.278
    direction: backward
    frame: world
    point: body_com
    step: 3
    phase: 0.5
    support: single
    duration: 0.1913
    correlation_length: 0.05
    seed: 0
    seeds: 1
    distance: 0.2
    allow_straddle: false
backend: pool
workers: 1
ray_address: null
record: false

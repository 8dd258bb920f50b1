experiment:
  robot:
    kind: imported
    name: talos
    description: package://example-robot-data/robots/talos_data/robots/talos_reduced.urdf
    base_link: base_link
    legs:
      left:
        sole:
          frame: left_sole_link
          length: 0.2
          width: 0.1
      right:
        sole:
          frame: right_sole_link
          length: 0.2
          width: 0.1
    posture:
      srdf: package://example-robot-data/robots/talos_data/srdf/talos.srdf
      state: half_sitting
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
  gait:
    command:
      single_support: 1.53
      double_support: 0.7652
      step_length: 0.1464
    n_steps: 7
    foot_height: 0.0366
    start_time: 1.913
    stop_time: 1.913
    rest_time: 0.9565
    touchdown_time: 0.1913
    zmp_margin: 0.0183
    min_replan_time: 0.1913
  sim:
    engine: mujoco
    settle_time: 0.9565
    contact:
      pad:
        youngs_modulus: 7175000.0
        viscosity: 34320.0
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
    walk_at: nominal
    window: 15
  feedback_step: same-as-cpg
  common_step: 0.1464
  perturbations:
  - name: nominal
    seed: 0
  replicates:
    kind: model
    controller_model: nominal
    n: 8
    seed: 0
    model:
      distribution: uniform
      com_offset: 0.01098
      link_mass: 0.05
      pad_stiffness: 0.25
      pad_damping: 0.25
      servo_gain: 0.2
      friction: 0.2
      joint_offset: 0.0087266
      fsr_gain: 0.05
  backend: pool
grid:
  balance.foot_damping:
  - 0.25
  - 0.5
  - 1.0
  balance.foot_leak:
  - 0.2
  - 0.05
  - 0.02
  condition:
  - constant+dcm
  - cpg+dcm
cases: {}
step_length: 0.1464
disturbances: null
max_step: false
replicates:
  n: 8
  kind: seeded
  com_offset: 1.0e-06
  posture_offset: 1.0e-06
  seed: 0
  controller_model: nominal
  model: null
replicates_of: experiment
seed: 0
backend: pool
workers: 1
ray_address: null

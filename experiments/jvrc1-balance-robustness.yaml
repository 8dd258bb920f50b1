# yaml-language-server: $schema=../docs/schemas/experiment.json
# Pushes on JVRC-1 under both balance laws: experiments/jvrc1-balance.yaml's six conditions
# (the three vertical motions open loop and under the DCM stabilizer), pushed at the body's COM
# at mid single support of step 3, every magnitude of each grid walked by every condition and
# replicate (robustness.search: grid), on 4 drawn robots (replicates 0 to 3 of the balance run).
# The grids are experiments/paper-balance-robustness.yaml's scaled by m sqrt(g Zc) (the Froude
# rule: x mu sqrt(lambda) = 21.48, each push lasting 0.1 s * sqrt(lambda)) at half its
# resolution; every row is also scored against the capture-point bound J0 = m omega d (eta = J / J0).
# Run: hsrwalk run-experiment experiments/jvrc1-balance-robustness.yaml
robot: ../data/robots/jvrc1.yaml
cpg:   # data/cpg/optimized-table3-gains.yaml, scaled
  c: 2.999695583157964            # dimensionless: as is
  tau: 0.6005                     # 0.3172 s * sqrt(lambda): the oscillator's period follows Tss + Tds
  tau_prime: 0.391                # 0.2065 s * sqrt(lambda)
  a: 0.4968996642116032           # dimensionless: as is
  k_com: -1.727e-4                # -1.959e-3 1/N / mu: the feedback's effect per unit GRF error
  k_foot: -1.454e-5               # -1.65e-4 1/N / mu
  feedback: {law: absolute}
  beta: 2.5
  w_fe: 2.0
  cross: {ee: 0.0, ef: 0.5, fe: 0.5, ff: 0.0}
  init1: {u_e: 0.768, u_f: -0.028, v_e: 0.442, v_f: 0.258}
  init2: {u_e: 0.767, u_f: -0.026, v_e: 0.442, v_f: 0.258}
  a_com: 0.03585                  # 0.01 m * lambda: the CPG's vertical COM amplitude
  a_foot: 0.03585                 # 0.01 m * lambda: its foot lift amplitude
  com_reading: dip
cpg_warmup: 6.816                 # 3.6 s * sqrt(lambda)
gait:
  command:
    single_support: 1.515         # Tss: 0.8 s * sqrt(lambda)
    double_support: 0.7573        # Tds: 0.4 s * sqrt(lambda)
    step_length: 0.1434           # 4 cm * lambda: the short walks of tests/test_imported_walks.py (the
                                  # protocols set S)
  n_steps: 7
  foot_height: 0.03585            # 0.01 m * lambda (cycloid lift)
  start_time: 1.893               # 1.0 s * sqrt(lambda)
  stop_time: 1.893                # 1.0 s * sqrt(lambda)
  rest_time: 0.9467               # 0.5 s * sqrt(lambda)
  touchdown_time: 0.1893          # 0.1 s * sqrt(lambda)
  zmp_margin: 0.01792             # 0.005 m * lambda
  min_replan_time: 0.1893         # 0.1 s * sqrt(lambda)
sim:
  engine: mujoco
  settle_time: 0.9467             # 0.5 s * sqrt(lambda)
  contact:
    pad:                          # the pads' sinkage in proportion: E * mu / lambda (same pad size)
      youngs_modulus: 5.064e+6     # 1.6e+6 Pa * mu / lambda
      viscosity: 2.397e+4          # 4.0e+3 Pa*s * mu / lambda * sqrt(lambda)
conditions: [constant, cpg, cpg-feedback, constant+dcm, cpg+dcm, cpg-feedback+dcm]
max_step: {low: 0.03585, high: 0.4302, resolution: 0.003585, method: bisect, walk_at: nominal, window: 15}   # 0.01, 0.12, 0.001 m * lambda
feedback_step: same-as-cpg
common_step: 0.1434              # m: the common protocol at the scaled 4 cm step (0.04 m * lambda), where the
                                  # stabilizer is judged (ZMP sd about the plan <= 1 cm)
perturbations:
  - {name: nominal, seed: 0}
replicates:
  kind: model                     # robots drawn within model error; replicate 0 nominal
  controller_model: nominal       # the drawn robot is the plant; the controller keeps the file's
  n: 4
  seed: 0
  model:
    distribution: uniform
    com_offset: 0.01076             # m, torso COM in x and y: 3 mm * lambda
    link_mass: 0.05               # each link's mass, +-5 %
    pad_stiffness: 0.25           # sole pads' Young's modulus, +-25 %
    pad_damping: 0.25             # sole pads' viscosity, +-25 %
    servo_gain: 0.20              # position-servo gain, +-20 %
    friction: 0.20                # floor friction, +-20 %
    joint_offset: 0.0087266       # rad, each joint's encoder zero, +-0.5 deg
    fsr_gain: 0.05                # each sole's FSR gain, +-5 %
backend: pool
robustness:
  step_length: 0.1434              # m: the scaled 4 cm step, which every condition walks
  search: grid                   # every magnitude of every grid
  tests:                         # N s: HSR-IX's grids (0.4-4.0, 0.6-3.0, 1-4, 1-4 N s) scaled
    # inward: toward the swing foot, outward: over the support foot's outer edge
    - {name: inward-push, kind: push, direction: inward, point: body_com, step: 3, phase: 0.5,
       support: single, duration: 0.1893, low: 8.592, high: 85.92, resolution: 2.148}
    - {name: outward-push, kind: push, direction: outward, point: body_com, step: 3, phase: 0.5,
       support: single, duration: 0.1893, low: 12.89, high: 64.44, resolution: 2.148}
    - {name: forward-push, kind: push, direction: forward, point: body_com, step: 3, phase: 0.5,
       support: single, duration: 0.1893, low: 21.48, high: 85.92, resolution: 4.296}
    - {name: backward-push, kind: push, direction: backward, point: body_com, step: 3,
       phase: 0.5, support: single, duration: 0.1893, low: 21.48, high: 85.92, resolution: 4.296}
record: false

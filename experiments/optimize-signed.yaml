# yaml-language-server: $schema=../docs/schemas/optimize.json
# The CPG optimisation of experiments/optimize.yaml with eq. 7 in its signed reading, in MuJoCo.
# Decision vector x = (c, tau, tau', a, k_com, k_foot); objective f = sum over the seven-step walk of
# |F_l + F_r - m g| plus P when the robot falls; twelve equality constraints c1..c12 on the CPG outputs.
# Run: hsrwalk optimize experiments/optimize-signed.yaml --out runs/opt-signed   (about 2 minutes)
robot: ../data/robots/hsrix-calibrated.yaml   # legs calibrated to the paper's 5.5 cm (hsrwalk calibrate)
cpg: ../data/cpg/paper-table3-signed.yaml   # Table 3, signed feedback law
gait:
  command: {step_length: 0.04, single_support: 0.8, double_support: 0.4}
  n_steps: 7
bounds:
  c:         {low: 2.0,     high: 4.0}
  tau:       {low: 0.2,     high: 0.45}     # s
  tau_prime: {low: 0.12,    high: 0.3}      # s
  a:         {low: 0.35,    high: 0.75}
  k_com:     {low: -0.01,   high: 0.01}     # 1/N, both signs (the gain map's optimum is inside)
  k_foot:    {low: -0.1,    high: 0.4}      # 1/N, both signs; f rises again beyond about 0.2
fall_penalty: 100000.0                      # N (P of eq. 8; the paper's value is lost in the OCR)
replicates: 2               # each candidate: the mean f of 2 paired micro-perturbed walks
validation_replicates: 8    # then the optimum and Table 3 on 8 paired replicates, with intervals
tpep:
  max_evals: 480
  population: 12
  phase2_population: 6
  tournament: 6
  phase1_fraction: 0.5
  penalty: 100000.0
  inner_generations: 4
  penalty2_init: 1000.0
  include_start: true        # Table 3 is one individual of the first population
  local_search: true         # MuJoCo walks are smooth at the SQP step
seed: 0
backend: pool
sim: {engine: mujoco}

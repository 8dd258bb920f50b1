# Shipped result of a full default run: hsrwalk optimize experiments/optimize.yaml (seed 0, 720 walks,
# 14 min on 2 idle cores, git 3e1a73a). Convergence: optimized-history.parquet; details: optimized-result.json.
# CPG parameters optimised by TPEP (hsrwalk optimize), seed 0, 720 walks; f = 1879.515 N, max |c| = 0.00839
c: 3.0011472362015024
tau: 0.31356838585482333
tau_prime: 0.20413973240593963
a: 0.5033388010774987
k_com: -0.000297921009571105
k_foot: 0.00031901214500844896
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

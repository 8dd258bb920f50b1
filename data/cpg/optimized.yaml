# Shipped result of a full default run: hsrwalk optimize experiments/optimize.yaml (seed 0, 720 walks,
# 21 min on 2 cores, git 77f3221). Convergence: optimized-history.parquet; details: optimized-result.json.
# CPG parameters optimised by TPEP (hsrwalk optimize), seed 0, 720 walks; f = 1137.651 N, max |c| = 0.00559
c: 2.9978746709038764
tau: 0.3177929656858781
tau_prime: 0.20686780506253763
a: 0.4931749593398267
k_com: -8.891168669903298e-05
k_foot: -0.00017165931457600522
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

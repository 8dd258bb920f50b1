# yaml-language-server: $schema=../../docs/schemas/cpg.json
# CPG parameters optimised by TPEP (hsrwalk optimize), seed 0, 480 candidates x 2 replicates; mean f = 1913.627 N, max |c| = 0.00284
c: 2.999695583157964
tau: 0.31718173092540725
tau_prime: 0.20653682271757043
a: 0.4968996642116032
k_com: 0.0
k_foot: 0.0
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

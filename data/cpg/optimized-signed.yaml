# yaml-language-server: $schema=../../docs/schemas/cpg.json
# CPG parameters optimised by TPEP (hsrwalk optimize), seed 0, 480 candidates x 2 replicates; mean f = 1860.309 N, max |c| = 0.00986
c: 2.9836466180933257
tau: 0.31740718415962926
tau_prime: 0.2063946631364792
a: 0.49887149791946717
k_com: -0.0018523458250933992
k_foot: -0.0002840917707288681
feedback:
  law: signed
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

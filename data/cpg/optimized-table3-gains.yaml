# yaml-language-server: $schema=../../docs/schemas/cpg.json
# The shipped optimised oscillator (data/cpg/optimized.yaml: the fair optimisation, gains searched over
# both signs, returned zero gains: every gain that lowers f breaks the twelve constraints, see the
# README) with Table 3's feedback gains, so that the default experiment's cpg-feedback condition
# tests the paper's gains. Made from those two files by the commit that ships them.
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

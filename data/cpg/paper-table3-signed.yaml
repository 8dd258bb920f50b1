# yaml-language-server: $schema=../../docs/schemas/cpg.json
# Hong & Lee 2016, Table 3, with eq. 7 in its signed reading: feed = k (F_l + F_r - m g) instead of
# the printed k |F_l + F_r - m g| (see hsrwalk.spec.cpg.FeedbackSpec). The start of the signed-law
# optimisation (experiments/optimize-signed.yaml).
c: 2.977
tau: 0.313         # s
tau_prime: 0.204   # s
a: 0.522
k_com: -0.001959   # 1/N
k_foot: -0.000165  # 1/N
feedback: {law: signed}

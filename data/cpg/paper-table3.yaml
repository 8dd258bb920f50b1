# yaml-language-server: $schema=../../docs/schemas/cpg.json
# Hong & Lee 2016, Table 3: CPG parameters optimised by TPEP (with Table 1's weights and initial
# states and Table 2's amplitude scaling factors, which are the defaults of the other fields).
c: 2.977
tau: 0.313         # s
tau_prime: 0.204   # s
a: 0.522
k_com: -0.001959   # 1/N
k_foot: -0.000165  # 1/N

# Eq. (21): "cost = 5000 ‖COT‖ − 5000 v_avg".
# Reading: ‖COT‖ as the scalar |COT| of Eq. (20), SPEC's first choice. The default reads
# it as the Euclidean norm of the per-joint COT vector (learning.cot_norm: joint_l2),
# the notation's literal sense, which the sensitivity study supports
# (docs/fidelity.md §6).
learning:
  cot_norm: scalar

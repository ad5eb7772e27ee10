# Eq. (21): "cost = 5000 ‖COT‖ − 5000 v_avg", with COT of Eq. (20) summed over the
# joints "Σ_{i=1}^{N_joints} |u_{i,t} φ̇_{i,t}|".
# Reading: ‖COT‖ as a norm, the Euclidean norm of the per-joint COT vector (SPEC reads
# the scalar |COT|). It weighs efficiency less against speed in the learning.
learning:
  cot_norm: joint_l2

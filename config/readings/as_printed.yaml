# Every equation and the contact sentence read literally: Eq. (19) "(1/t_max) Σ
# Ẋ_CM dt", Eq. (20) "G m_total X_CM(t_max)", Eq. (21) "5000 ‖COT‖" as a norm over the
# joints, and §2.3.2 "points spaced dx_segment = 0.001 m" with Table 3's
# "dx_segment 0.01 m" as the factor of F_N. (W_min stays the Euclidean "any point on
# the opposite boundary", x_min Table 2's 0.0004 and λ the text's (3, 3, 7, 7): those
# are SPEC's literal choices already.)
contact:
  dx_segment: 0.001
  force_factor: 0.01
metrics:
  v_avg_divisor: t_max
  cot_distance: position
learning:
  cot_norm: joint_l2

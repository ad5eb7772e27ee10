# §2.2.3.1: "To ensure stability, the kernel activity is bounded such that
# 0.0005 ≤ x ≤ 1, as in Rouse and Daltorio (2024)"; Table 2: "x  Kernel Activation
# [0.0004, 1]".
# Reading: the text's floor (SPEC follows Table 2). The floor, not the noise, sets the
# SHC period.
shc:
  x_min: 0.0005

# Eq. (20): "COT = Σ_{t=t_start}^{t_max} Σ_i |u_{i,t} φ̇_{i,t}| / (G m_total X_CM(t_max))".
# Reading: as printed, the denominator is the position X_CM(t_max) measured from the
# start of the run, not the displacement since t_start (SPEC). It differs only where
# t_start > 0 (the uneven channels, and Table 4's "COT after t = 1 s"), and it stays
# defined for a robot that stalls after entering the channel.
metrics:
  cot_distance: position

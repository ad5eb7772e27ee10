# Eq. (20): "COT = Σ_{t=t_start}^{t_max} Σ_i |u_{i,t} φ̇_{i,t}| / (G m_total X_CM(t_max))".
# Reading: the denominator as the displacement since t_start, X_CM(t_max) − X_CM(t_start),
# SPEC's first choice. The default reads it as printed, the position X_CM(t_max)
# measured from the start of the run (metrics.cot_distance: position), which the
# sensitivity study supports (docs/fidelity.md §6). The two differ only where
# t_start > 0 (the uneven channels, and Table 4's "COT after t = 1 s").
metrics:
  cot_distance: displacement

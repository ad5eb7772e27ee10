# Eq. (19): "v_avg = (1/t_max) Σ_{t=t_start}^{t_max} (Ẋ_CM dt)_t".
# Reading: as printed, the displacement since t_start divided by t_max (SPEC divides by
# t_max − t_start). It differs only where t_start > 0: the uneven channels, where
# t_start is the moment the robot has fully entered the uneven section.
metrics:
  v_avg_divisor: t_max

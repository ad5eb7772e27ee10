# §2.2.6: "We define efficiency as the overall cost of transport (COT) (Equation 20),
# where t_start = 0 s"; Eqs. (19)-(20) sum "from t = t_start to t_max". §2.3.3 instead:
# "We compute the COT and velocity using only time steps after the robot has fully
# entered the uneven section" (the default, metrics.window: after_entry).
# Reading: the uneven channels' velocity and COT over the whole run, from t = 0 (the
# 1.5 m lead-in included), one window for both. Applied to finished runs: no
# simulation reruns.
metrics:
  window: whole_run

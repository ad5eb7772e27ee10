# §3.2: "frictional forces are overestimated such that the robot slows abruptly. In
# future work, this can be resolved with smaller time steps during contact."
# §2.3.2, Eq. (23): the stiction ramp |F_t| = (|v_T| / v0) F_S, slope mu_s F_N / v0
# (800 F_N N s/m with Table 3's v0 = 0.001 m/s), far too stiff for the explicit 1 ms
# step: a stuck point's friction flips sign from step to step (it chatters).
# Reading: the ramp stepped implicitly (a linearised backward-Euler step of the
# tangential velocity, shcsnake.contact), which does not chatter at 1 ms and agrees
# with fine sub-steps of the explicit form (docs/fidelity.md, "Stiction and the
# contact time step"). The same forces, so open water and the learning are shared.
contact:
  stiction: implicit

# §2.3.2, Eq. (23): the stiction ramp |F_t| = (|v_T| / v0) F_S, slope mu_s F_N / v0
# (800 F_N N s/m with Table 3's v0 = 0.001 m/s). §3.2: "frictional forces are
# overestimated such that the robot slows abruptly. In future work, this can be
# resolved with smaller time steps during contact."
# The default steps the ramp implicitly (a linearised backward-Euler step of the
# tangential velocity, shcsnake.contact), which is converged in time at 1 ms.
# Reading (SPEC's first choice): Eq. (23) at the step's velocity, stepped explicitly at
# 1 ms, which chatters (a stuck point's friction flips sign from step to step) unless
# the contact step is small (docs/fidelity.md, "Stiction and the contact time step").
# The same forces in open water, so open water and the learning are shared.
contact:
  stiction: explicit

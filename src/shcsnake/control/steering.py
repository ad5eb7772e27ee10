"""Heading control shared by both controller families (paper Eqs. 2–4 and the PID in Eq. 12).

ψ = mean(θ) (Eq. 2), ψ_ref = −atan(Y_CM/Δ) (Eq. 3); the error e = ψ_ref − ψ and its first two
derivatives feed the serpenoid PI law (Eq. 4) and the SHC steering term P(z_ref − z).
ψ̇ = mean θ̇ and ψ̈ = mean θ̈ (from the previous dynamics solve) are exact; the derivatives of
ψ_ref are backward differences (SPEC §3).
"""

from __future__ import annotations

import numba
import numpy as np

# layout of the steering state vector (kept by the simulation loop)
S_PSI_REF = 0  # ψ_ref at the previous step
S_PSI_REF_D = 1  # dψ_ref/dt at the previous step
S_PSI_DD = 2  # ψ̈ from the previous dynamics solve
S_STEPS = 3  # number of steps taken (0, 1, 2+)
S_INTEGRAL = 4  # ∫ e dt (serpenoid PI)
STATE_SIZE = 5


@numba.njit(cache=True)
def heading_error(theta, thetad, y_cm, delta, dt, state, err):
    """Write err = (e, ė, ë) for the current step and update the backward differences."""
    n = theta.size
    psi = 0.0
    psid = 0.0
    for i in range(n):
        psi += theta[i]
        psid += thetad[i]
    psi /= n
    psid /= n
    psi_ref = -np.arctan(y_cm / delta)  # Eq. (3)
    psi_ref_d = 0.0
    psi_ref_dd = 0.0
    if state[S_STEPS] >= 1.0:
        psi_ref_d = (psi_ref - state[S_PSI_REF]) / dt
    if state[S_STEPS] >= 2.0:
        psi_ref_dd = (psi_ref_d - state[S_PSI_REF_D]) / dt
    err[0] = psi_ref - psi
    err[1] = psi_ref_d - psid
    err[2] = psi_ref_dd - state[S_PSI_DD]
    state[S_PSI_REF] = psi_ref
    state[S_PSI_REF_D] = psi_ref_d
    state[S_STEPS] += 1.0

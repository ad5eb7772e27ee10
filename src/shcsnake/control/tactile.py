"""Which links' contact reaches which tactile signal: the paper's global z_T or per joint.

The paper's two tactile laws read one signal, z_T = 1 when any link touches a wall
(§2.2.2, Eq. 7; §2.2.5, Eq. 18): "Joints are uniformly impacted by tactile inputs from
all segments". Its future work (§2.2.5, "alternative SHC formulations that allow tactile
sensors to impact joints independently"; §4) asks for per-joint adaptation. Both are
one law here: a family keeps R tactile signals z_r, and a 0/1 *reach* matrix
(R × n_links) says which links' contact each one reads,

    z_r = 1 if some link i with reach[r, i] = 1 touched a wall in the last step, else 0.

``tactile`` of a controller (``config.controllers``) picks the reach:

* ``true`` — the paper's: one signal (R = 1) read from every link, z_0 = z_T exactly
  (the predicate :func:`shcsnake.contact.sense` uses for z_T);
* ``joint`` — per joint: joint i (joining links i and i+1, tail to head) reads the two
  links it joins, :func:`joint_reach`. The serpenoid keeps one amplitude per joint
  (R = n_joints, Eq. 7 per joint, the per-joint form of Travers et al.'s Eq. 6); the SHC
  one rate per kernel (R = K), kernel k reading the joints whose forcing row of Eq. (12)
  weights it (:func:`kernel_reach`);
* ``false`` — no sensing: the paper's reach with k_T = 0 (every rate 1, no admittance
  forcing).

Design: which contacts reach joint i
------------------------------------
Considered, and why the adjacent links with a max (logical or) were chosen:

* **adjacent links i and i+1, max (chosen)**. A contact on a link bends the two joints
  at its ends first; a binary signal keeps the paper's gains meaningful (k_T = 0.55 of
  Eq. 18 and k_T = 500 of Eq. 7 were set for z ∈ {0, 1}), and the equivalences hold by
  construction: every link touching gives z_i = 1 = z_T for every joint, none gives
  z_i = 0 = z_T. Every link reaches at least one joint (tail link: joint 1 only; head
  link: joint n−1 only).
* **adjacent links, mean** (z_i ∈ {0, ½, 1}). Halves the response to a single touching
  link, i.e. a second gain the paper never set; also equals z_T at all/no contact, but
  a contact confined to one link (the common case at a wall) would get half the
  paper's adaptation.
* **a distance-weighted kernel over all links** (e.g. Gaussian in the arc length from
  joint i to link j's centre). Smoother, but adds a width the paper gives no value for
  (a constant to tune), and a touch anywhere moves every joint a little, which is
  nearly the global law again.
* **the external joint torque, as Travers et al. sense it (Eq. 6)**, from
  ``Sensors.fx, fy``: the moment about joint i of the contact forces on the links on
  one side. Physically closest to Eq. (6), but its scale (N m) needs a new gain in
  place of k_T, and the penalty contact force (Eq. 23) depends on the penetration
  depth, which the paper calls overestimated (§3.2): the response would inherit the
  contact model's artefacts. Kept binary instead.

For the SHC, the joints read kernels, not links: joint i's forcing (Eq. 12) reads the
kernels of row i of w (Eq. 13: columns i−1, i, i+1, i+2 of each cycle). Kernel k then
speeds up (rate 1 + k_T, Eq. 18) when any joint whose row reads it is in contact. A
kernel no joint reads (with 5 joints and 9 kernels per cycle: the 8th of each cycle)
only times the cycle; it reads every link (z_T), so that all-contact is the global law.
The alternative, one SHC network per joint, changes only the touched joints' forcing
but leaves their cycles out of phase for good once contact ends (the cycle's phase is
neutral), losing the coordination the paper credits the global term with; one shared
network with per-kernel rates changes phase differences only while contact is partial.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from shcsnake._jit import kernel

__all__ = [
    "MODES",
    "joint_reach",
    "mode",
    "reach",
    "touched",
    "touched_numpy",
]

#: The values of a controller's ``tactile`` key, by the mode they select.
MODES = {False: "none", True: "global", "joint": "joint"}


def mode(spec: dict[str, Any]) -> str:
    """The tactile mode of controller ``spec``: ``none``, ``global`` or ``joint``."""
    value = spec["tactile"]
    for key, name in MODES.items():
        if value is key or (isinstance(key, str) and value == key):
            return name
    raise ValueError(f"tactile must be true, false or 'joint', got {value!r}")


def joint_reach(n_links: int) -> NDArray[np.float64]:
    """(n_links − 1) × n_links: joint i reads the links it joins, i and i + 1."""
    out = np.zeros((n_links - 1, n_links))
    idx = np.arange(n_links - 1)
    out[idx, idx] = 1.0
    out[idx, idx + 1] = 1.0
    return out


def reach(
    spec: dict[str, Any], n_links: int, targets: NDArray[np.bool_] | None = None
) -> NDArray[np.float64]:
    """The reach matrix (R × n_links) of controller ``spec``.

    ``targets`` : (R × n_joints) bool, which joints each of a family's R signals serves
    (the SHC's kernels, :func:`shcsnake.control.shc.kernel_reach`); the identity (one
    signal per joint) when omitted. A signal that serves no joint reads every link.
    Without per-joint sensing (``global``, ``none``) the reach is one row of ones.
    """
    if mode(spec) != "joint":
        return np.ones((1, n_links))
    joints = joint_reach(n_links) > 0
    if targets is None:
        targets = np.eye(n_links - 1, dtype=bool)
    if targets.ndim != 2 or targets.shape[1] != n_links - 1:
        raise ValueError(
            f"targets must be (R, {n_links - 1}) (one column per joint), "
            f"got {targets.shape}"
        )
    out = np.any(targets[:, :, None] & joints[None, :, :], axis=1)
    out[~np.any(targets, axis=1)] = True  # serves no joint: the global z_T
    return np.ascontiguousarray(out, dtype=float)


@kernel
def touched(reach, r, touch):
    """z_r: 1.0 if a link that signal ``r`` reaches touched (``touch[i] > 0``), else 0.0."""
    for i in range(touch.size):
        if reach[r, i] > 0.0 and touch[i] > 0.0:
            return 1.0
    return 0.0


def touched_numpy(reach, touch) -> NDArray[np.float64]:
    """Reference of :func:`touched` for every signal at once: (R,) of 0.0 / 1.0."""
    hit = (np.asarray(reach) > 0) & (np.asarray(touch) > 0)[None, :]
    return np.any(hit, axis=1).astype(float)

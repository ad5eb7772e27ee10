"""Eqs. (19)–(20) and the amplitude/phase measures on hand-made trajectories."""

from __future__ import annotations

import numpy as np
import pytest

from shcsnake.metrics import (
    average_velocity,
    cost_of_transport,
    joint_amplitudes_deg,
    joint_phase_offsets_deg,
    wrap_deg,
)


def test_average_velocity_hand_made():
    t = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    x = np.array([0.0, 0.1, 0.4, 0.5, 0.9])
    assert average_velocity(t, x) == pytest.approx(0.9 / 4)
    assert average_velocity(t, x, t_start=1.0) == pytest.approx(0.8 / 3)


def test_cost_of_transport_hand_made():
    # 2 W for 4 s = 8 J over 0.9 m, m = 3.44 kg, G = 9.81
    t = np.arange(5.0)
    x = np.array([0.0, 0.1, 0.4, 0.5, 0.9])
    energy = 2.0 * t
    assert cost_of_transport(t, x, energy, 3.44, 9.81) == pytest.approx(
        8 / (9.81 * 3.44 * 0.9)
    )
    assert cost_of_transport(
        t, x, energy, 3.44, 9.81, 1.0, "displacement"
    ) == pytest.approx(6 / (9.81 * 3.44 * 0.8))
    assert cost_of_transport(t, x, energy, 3.44, 9.81, 1.0) == pytest.approx(
        6 / (9.81 * 3.44 * 0.9)  # the default: Eq. (20) as printed, X_CM(t_max)
    )


def test_cost_of_transport_undefined_without_progress():
    t = np.arange(3.0)
    assert np.isnan(cost_of_transport(t, np.array([0.0, 0.1, -0.1]), t, 3.44))
    assert np.isnan(cost_of_transport(t, np.zeros(3), t, 3.44))


def test_amplitude_and_phase_of_travelling_wave():
    t = np.arange(0, 36, 0.01)
    phases = np.radians([0, 40, 80, 120, 160])
    amps = np.radians([10, 20, 30, 20, 10])
    phi = amps * np.sin(2 * np.pi / 3.6 * t[:, None] + phases)
    assert np.allclose(joint_amplitudes_deg(phi), [10, 20, 30, 20, 10], atol=0.05)
    assert np.allclose(joint_phase_offsets_deg(phi), 40.0, atol=0.5)


def test_wrap_deg():
    assert np.allclose(wrap_deg([190, -190, 180, 360]), [-170, 170, 180, 0])


def test_summary_of_a_diverged_run_has_one_nan_per_joint_of_the_robot():
    from shcsnake.metrics import summarise

    n = 3  # a four-link robot
    series = {"t": np.linspace(0, 1, 11), "x_cm": np.zeros(11), "energy": np.zeros(11)}
    series |= {f"phi_{i}": np.zeros(11) for i in range(1, n + 1)}
    series |= {f"phi_ref_{n}": np.zeros(11)}  # a reference is not a joint
    s = summarise(series, status="diverged", m_total=1.0, gravity=9.81, cot_late_start=0.5,
                  steady_fraction=0.5, contact_fraction=0.0)  # fmt: skip
    assert len(s["joint_amplitude_deg"]) == n
    assert len(s["joint_phase_offset_deg"]) == n - 1

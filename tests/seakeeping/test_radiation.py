"""Cummins radiation: retardation functions and their state-space fit.

The synthetic case has a closed form: K(t) = exp(-a t) cos(b t) gives
B(w) = (1/2)[a/(a^2+(w-b)^2) + a/(a^2+(w+b)^2)] and
A(w) - A_inf = -(1/(2w))[(w-b)/(a^2+(w-b)^2) + (w+b)/(a^2+(w+b)^2)].
"""
import numpy as np
import pytest

from solvers.errors import InputError
from solvers.seakeeping.radiation import (
    convolution_force,
    era_fit,
    fit_radiation,
    rebuild_coefficients,
    retardation_functions,
)

A_DECAY, B_OSC = 0.6, 1.3


def analytic(w):
    a, b = A_DECAY, B_OSC
    bw = 0.5 * (a / (a**2 + (w - b) ** 2) + a / (a**2 + (w + b) ** 2))
    aw = -0.5 / w * ((w - b) / (a**2 + (w - b) ** 2) + (w + b) / (a**2 + (w + b) ** 2))
    return aw, bw


def synthetic_database(ainf=2.0):
    # This kernel's B(0) is not zero (a real hull's is): start the table near 0
    w = np.linspace(1e-3, 40.0, 4000)
    aw, bw = analytic(w)
    am = np.zeros((len(w), 6, 6))
    bd = np.zeros((len(w), 6, 6))
    for k in range(6):  # same kernel on every diagonal, scaled
        am[:, k, k] = ainf + (k + 1) * aw
        bd[:, k, k] = (k + 1) * bw
    return w, am, bd, ainf * np.eye(6)


def test_retardation_function_matches_closed_form():
    w = np.linspace(0.0, 40.0, 4001)  # this B(0) is not zero: tabulate it there
    _, bw = analytic(np.maximum(w, 1e-9))
    t = np.linspace(0, 8, 81)
    k = retardation_functions(w, 3 * bw, t, tail_power=None)
    exact = 3 * np.exp(-A_DECAY * t) * np.cos(B_OSC * t)
    # The table stops at w_max = 40 while this B decays only like a/w^2: the
    # omitted tail is at most (2/pi) * 3 * a / w_max (its value at t = 0).
    tail = 2 / np.pi * 3 * A_DECAY / w[-1]
    assert np.max(np.abs(k - exact)) < tail + 2e-3
    assert np.max(np.abs(k - exact)[t > 1]) < 0.2 * tail + 2e-3


def test_inverse_transform_rebuilds_coefficients():
    t = np.linspace(0, 60, 6001)
    kern = np.exp(-A_DECAY * t) * np.cos(B_OSC * t)
    w = np.array([0.3, 1.0, 2.0, 4.0])
    a, b = rebuild_coefficients(w, t, kern, added_mass_inf=0.0)
    aw, bw = analytic(w)
    np.testing.assert_allclose(b, bw, rtol=2e-3)
    np.testing.assert_allclose(a, aw, rtol=2e-3)


def test_era_recovers_an_exact_second_order_kernel():
    t = np.arange(0, 30, 0.05)
    kern = np.exp(-A_DECAY * t) * np.cos(B_OSC * t)
    m = era_fit(t, kern, order=2)
    assert m.order == 2
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(m.a).real), [-A_DECAY, -A_DECAY], rtol=1e-6)
    np.testing.assert_allclose(m.kernel(t[:50]), kern[:50], atol=1e-8)


def test_state_space_fit_rebuilds_a_and_b_within_5_percent():
    w, am, bd, ainf = synthetic_database()
    model = fit_radiation(w, am, bd, ainf, length_scale_m=1.0, tolerance=0.05)
    q = model.quality()
    assert len(q["pairs"]) == 6  # only the diagonal is significant
    assert q["max_error_b"] < 0.05 and q["max_error_a"] < 0.05
    # and the stacked model's memory force equals the convolution for a velocity history
    dt = model.kernel_t_s[1] - model.kernel_t_s[0]
    n = 400
    tt = np.arange(n) * dt
    vel = np.zeros((n, 6))
    vel[:, 2] = np.sin(0.9 * tt) * (1 - np.exp(-tt))
    z = np.zeros(model.n_states)
    for k in range(n - 1):  # RK2 in time on the states, velocity linear in between
        v0, v1 = vel[k], vel[k + 1]
        d1 = model.state_derivative(z, v0)
        d2 = model.state_derivative(z + dt * d1, v1)
        z = z + 0.5 * dt * (d1 + d2)
    f_ss = model.memory_force(z)
    f_conv = convolution_force(model.kernel_t_s, model.kernel, vel)
    assert f_ss[2] == pytest.approx(f_conv[2], rel=0.03, abs=1e-3 * np.abs(f_conv).max() + 1e-12)


def test_bad_database_shape_is_refused():
    with pytest.raises(InputError, match="hydrodb"):
        fit_radiation(np.linspace(0.1, 1, 5), np.zeros((5, 3, 3)), np.zeros((5, 3, 3)), np.zeros((3, 3)),
                      length_scale_m=1.0)

"""The Q2/P1 implicit finite-element reference (studies/axisym_q2p1.py): its tangent, and a
small-mesh impact at low speed against Hertz, momentum and energy."""
import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "studies"))
import axisym_q2p1 as Q  # noqa: E402


def test_gradient_and_tangent_match_finite_differences():
    # the Newton tangent is the exact Hessian of the strain + floor energy: central differences of
    # the energy and of its gradient agree to the differencing error (O(eps^2) ~ 1e-9 relative)
    b = Q.Ball(0.025, 2, 1.24e4, 0.45, 1060.0, 50.0)
    rng = np.random.default_rng(1)
    on_axis = b.X[:, 0] == 0
    x = b.X + 0.05 * b.R * rng.standard_normal(b.X.shape)
    x[on_axis, 0] = 0.0
    x[:, 1] -= 0.96 * b.R               # the lower cap below the floor
    u = b.R * rng.standard_normal(x.shape)
    u[on_axis, 0] = 0.0
    eps = 1e-7
    energy = lambda y: b.energy_grad(y)[0] + b.floor(y)[0]            # noqa: E731
    grad = lambda y: b.energy_grad(y)[1] + b.floor(y)[1]              # noqa: E731
    _, _, Ke, _ = b.energy_grad(x, tangent=True)
    _, _, _, Hs = b.floor(x, tangent=True)
    K = b.stiffness(Ke, Hs)
    assert np.sum(grad(x) * u) == pytest.approx((energy(x + eps * u) - energy(x - eps * u)) / (2 * eps), rel=1e-6)
    fd = ((grad(x + eps * u) - grad(x - eps * u)) / (2 * eps)).reshape(-1)
    assert np.linalg.norm(K @ u.reshape(-1) - fd) < 1e-6 * np.linalg.norm(fd)


def test_mass_and_volume_of_the_ball():
    # the lumped masses (with the surface mass moved inward) sum to rho 4/3 pi R^3 to the
    # isoparametric boundary's error, and the floor's area to 4 pi R^2
    b = Q.Ball(0.025, 3, 1.24e4, 0.499, 1060.0, 50.0)
    V = 4.0 / 3.0 * math.pi * b.R ** 3
    assert b.m.sum() == pytest.approx(1060.0 * V, rel=1e-4)
    assert np.all(b.m[b.surface] == 0.0) and np.all(b.m[~b.surface] > 0)
    assert b.dA.sum() == pytest.approx(4 * math.pi * b.R ** 2, rel=1e-4)


@pytest.mark.slow
def test_low_speed_impact_against_hertz_momentum_and_energy():
    # V/Vc = 0.05 (Y_m/R = 0.14): Hertz's Eq. 1 at Eq. 3 (small strain) is ~8 % below the
    # finite-strain continuum there (gelparticles.reduced.hertz); on 3 cells a 15 % bar
    from gelparticles.reduced import hertz

    out = Q.run(0.05, 3, duration_nd=10.0, dt_nd=0.04)
    assert out["status"] == "completed"
    _, _, meta = Q.summarise(out)
    assert meta["n_peaks"] == 1
    assert meta["peak_force_nd"] == pytest.approx(hertz.peak_force(0.05, 0.499), rel=0.15)
    # impulse = M (V_in + V_out): int F ds in Fc tau_c units over M V = (4 pi / 3) (V/Vc) Fc tau_c
    s, f = out["s"], out["f"]
    impulse = np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(s)) * 3 / (4 * math.pi) / 0.05
    assert impulse == pytest.approx(1.0 + out["restitution"], rel=1e-3)
    # energy: the conservative floor and generalized-alpha's damping of unresolved modes only
    assert out["energy_error"] < 1e-3

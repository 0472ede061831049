"""Heave-pitch planing hydrodynamics (uph.model.planing_hull) against openplaning as an oracle."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import uph
from uph.errors import ParameterError
from uph.model import planing_hull as ph
from uph.units import DEG, KNOT

op = pytest.importorskip(
    "openplaning",
    reason="openplaning (test extra) is the oracle; it needs setuptools<81 (pkg_resources)",
)


def _oracle(h: ph.HullData, u: float, **kw):  # type: ignore[no-untyped-def]
    """openplaning's boat for the same numbers, solved, with its EOM matrices."""
    r_g = math.sqrt(h.I_y / h.m)
    boat = op.PlaningBoat(u, h.weight, h.b, h.lcg, h.vcg, r_g, h.beta / DEG, h.epsilon / DEG,
                          h.v_T, h.l_T, ahr=0.0, rho=h.rho, g=h.g, nu=h.nu, **kw)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        boat.get_steady_trim()
        boat.get_eom_matrices()
        boat.check_porpoising()
    return boat


def test_oracle_reproduces_its_readme() -> None:
    """The oracle itself: openplaning's README example (Savitsky '76 boat, trim tab, '76
    wetted lengths, Townsin roughness) gives 2.878945 deg and z_wl 0.1384811 m."""
    boat = op.PlaningBoat(13.07, 827400, 7.315, 10.67, 7.315 / 7, 0.25 * 24.38, 15, 0,
                          7.315 / 7, 10.67, 24.38, 1.402, Lf=0.3048, sigma=1.0, delta=5,
                          wetted_lengths_type=3, roughness_penalty_type=2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        boat.get_steady_trim()
    assert boat.tau == pytest.approx(2.878945, abs=1e-5)
    assert boat.z_wl == pytest.approx(0.1384811, abs=1e-6)


def test_readme_boat_matches_oracle() -> None:
    """The README's boat as uph models it (Faltinsen wave-rise wetted lengths, no trim tab,
    smooth ITTC-57 hull) against openplaning with the same options. Without its trim tab
    the boat's wetted keel (27.7 m) exceeds the 24.38 m LOA, so no hull.L is given."""
    h = ph.hull_data(827400.0, 7.315, 15 * DEG, 10.67, 7.315 / 7, m=827400 / 9.8066,
                     I_y=827400 / 9.8066 * (0.25 * 24.38) ** 2, rho=1025.87,
                     g=9.8066)
    eq = ph.equilibrium_of(h, 13.07)
    boat = _oracle(h, 13.07)
    assert eq.trim / DEG == pytest.approx(boat.tau, abs=0.1)
    assert eq.cg_height == pytest.approx(boat.z_wl, abs=2e-3)
    assert eq.wetted_keel == pytest.approx(boat.L_K, rel=0.01)
    M, B, C = ph.matrices_of(h, eq)
    np.testing.assert_allclose(M, boat.mass_matrix, rtol=0.05)
    np.testing.assert_allclose(B, boat.damping_matrix, rtol=0.05)
    np.testing.assert_allclose(C, boat.restoring_matrix, rtol=0.05)


def _paper_boat(lcg: float) -> uph.params.Params:
    """The physical set (the paper's hull, thrust at the transom 0.084 m above the keel,
    epsilon 4 deg) at LCG ``lcg`` and r_y 0.5 m."""
    return uph.params.load("physical", {"planing.lcg": lcg, "hull.I_y": 20.8 * 0.5**2})


@pytest.mark.parametrize("lcg", [0.40, 0.60])
@pytest.mark.parametrize("kn", [10.0, 15.0, 20.0])
def test_paper_boat_matches_oracle(lcg: float, kn: float) -> None:
    p = _paper_boat(lcg)
    u = kn * KNOT
    h = ph.hull_data_from(p)
    eq = uph.model.equilibrium(p, u)
    boat = _oracle(h, u)
    assert eq.trim / DEG == pytest.approx(boat.tau, abs=0.1)
    assert eq.cg_height == pytest.approx(boat.z_wl, abs=2e-3)
    # openplaning reports the thrust's horizontal component as -F_x
    assert eq.thrust * math.cos(h.epsilon + eq.trim) == pytest.approx(
        -boat.thrust_force[0], rel=0.05)
    M, B, C = uph.model.heave_pitch_matrices(p, u, thrust="balanced")
    np.testing.assert_allclose(M, boat.mass_matrix, rtol=0.05)
    np.testing.assert_allclose(B, boat.damping_matrix, rtol=0.05)
    np.testing.assert_allclose(C, boat.restoring_matrix, rtol=0.05)
    # the simulator's linearisation holds the thrust fixed: only C moves, by a few per cent
    M_f, B_f, C_f = uph.model.heave_pitch_matrices(p, u)
    np.testing.assert_array_equal(M_f, M)
    np.testing.assert_array_equal(B_f, B)
    np.testing.assert_allclose(C_f, C, rtol=0.15)
    growth, freq = uph.model.porpoising_margin(p, u)
    oracle_growth, _ = ph.eigen_margin(boat.mass_matrix, boat.damping_matrix,
                                       boat.restoring_matrix)
    assert (growth > 0) == bool(boat.porpoising[0][0]) == (oracle_growth > 0)
    assert freq >= 0.0


def test_brief_porpoising_case() -> None:
    """Brief Sec. 4: LCG 0.40 m, r_y 0.5 m, 10 kn porpoises at about 2.3 Hz; at 15-20 kn the
    same boat is stable, and the paper's r_y = 0.147 m is stable at 10 kn."""
    p = _paper_boat(0.40)
    growth, freq = uph.model.porpoising_margin(p, 10 * KNOT)
    assert growth > 0.1
    assert 1.8 < freq < 2.8
    for kn in (15.0, 20.0):
        assert uph.model.porpoising_margin(p, kn * KNOT)[0] < 0.0
    light = p.replace({"hull.I_x": 0.2, "hull.I_y": 0.452, "hull.I_z": 0.275})
    assert uph.model.porpoising_margin(light, 10 * KNOT)[0] < 0.0


def test_trends() -> None:
    """Moving the LCG aft raises the trim; more speed lowers it; a steady state carries the
    weight (net vertical force and moment vanish at the balancing thrust)."""
    u = 12 * KNOT
    aft, fwd = (uph.model.equilibrium(_paper_boat(x), u) for x in (0.40, 0.60))
    assert aft.trim > fwd.trim
    assert uph.model.equilibrium(_paper_boat(0.5), 20 * KNOT).trim < \
        uph.model.equilibrium(_paper_boat(0.5), 10 * KNOT).trim
    h = ph.hull_data_from(_paper_boat(0.5))
    fx, fz, my = ph.heave_pitch_load(aft.cg_height, aft.trim, u, aft.thrust,
                                     ph.hull_data_from(_paper_boat(0.40)))
    assert abs(fz) < 1e-6 * h.weight and abs(my) < 1e-6 * h.weight
    assert fx == pytest.approx(0.0, abs=1e-6 * h.weight)


def test_physical_equilibrium_fields() -> None:
    eq = uph.model.equilibrium(uph.params.load("physical"), 10 * KNOT)
    assert 2.5 * DEG < eq.trim < 3.1 * DEG  # brief: 2.80 deg at LCG 0.448 m (epsilon 0)
    assert 0.0 <= eq.wetted_chine < eq.wetted_keel < 2.0
    assert eq.thrust >= eq.resistance > 0.0


def test_bad_input() -> None:
    paper = uph.params.load("paper")  # LCG 1.47 m as printed
    with pytest.raises(ParameterError, match=r"planing\.lcg.*kn"):
        uph.model.equilibrium(paper, 10 * KNOT)
    outside = uph.params.load("physical", {"planing.lcg": 2.5})
    with pytest.raises(ParameterError, match="outside the hull"):
        uph.model.equilibrium(outside, 10 * KNOT)
    with pytest.raises(ParameterError, match="speed"):
        uph.model.equilibrium(uph.params.load("physical"), 0.0)
    short = uph.params.load("physical", {"hull.L": 0.5})
    with pytest.raises(ParameterError, match=r"wetted keel .*10 kn.*hull\.L = 0\.5"):
        uph.model.equilibrium(short, 10 * KNOT)
    for err in (ParameterError,):
        try:
            uph.model.equilibrium(paper, 10 * KNOT)
        except err as e:
            assert "\n" not in str(e)


def test_mean_velocity_is_the_shared_helper() -> None:
    """The kernel's inlined V_m equals uph.model.planing.mean_velocity_ratio: the friction of
    hull_forces_full matches a recomputation through the helper."""
    from uph.model.planing import mean_velocity_ratio

    h = ph.hull_data_from(uph.params.load("physical"))
    u, tau, z = 8.0, 2.5 * DEG, 0.08
    L_K, L_C, x_s, lam = ph.wetted_lengths(z, tau, h)
    drag, vert, _, normal, _ = ph.hull_forces_full(z, tau, u, h)
    r_f_cos = drag - normal * math.sin(tau)
    v_m = u * mean_velocity_ratio(lam, tau, h.beta)
    s = (min(x_s, L_K) ** 2 * h.b / (2 * x_s) + h.b * L_C) / math.cos(h.beta)
    c_f = 0.075 / (math.log10(v_m * lam * h.b / h.nu) - 2) ** 2
    assert r_f_cos == pytest.approx(0.5 * h.rho * c_f * s * v_m**2 * math.cos(tau), rel=1e-9)


def test_lift_finite_at_rest() -> None:
    """Savitsky's 1/C_v^2 term is buoyancy: the lift is continuous down to U = 0."""
    h = ph.hull_data_from(uph.params.load("physical"))
    at_rest = ph.hull_forces(0.05, 2 * DEG, 0.0, h)[1]
    assert at_rest > 0
    assert ph.hull_forces(0.05, 2 * DEG, 1e-3, h)[1] == pytest.approx(at_rest, rel=1e-3)

"""Moment, shear, rotation and reactions of a run (mode-acceleration method) on Beam and Bridge."""

import warnings

import numpy as np
import pytest

import tblib
from tblib import load_effects

E, I, MASS, SPAN = 3.5e10, 1.43, 15000.0, 20.0
SPEED = 27.78


def relative_error(value, reference):
    return float(np.abs(value - reference).max() / np.abs(reference).max())


def point_load(force=1e5):
    return tblib.Vehicle("point load", wheels=[tblib.Wheel("axle", 0.0, load=force)])


@pytest.fixture(scope="module")
def tbdim_runs(beam, car):
    """The TBDIM over the Skidträsk Bridge with 1 … 40 modes (the reference)."""
    return {n: tblib.simulate(tblib.models.tbdim(car), beam, speed=SPEED, n_modes=n) for n in (1, 3, 10, 40)}


# -- the closed forms of Beam ----------------------------------------------------------------------
def test_beam_static_effects_of_a_point_load(beam):
    L, a = beam.span, 12.0
    b = L - a
    assert beam.static_effect("moment", a, a) == pytest.approx(a * b / L, rel=1e-14)
    np.testing.assert_allclose(beam.static_effect("shear", a, [5.0, 12.0, 20.0]), [b / L, -a / L, -a / L])
    np.testing.assert_allclose(beam.static_reactions(a), [b / L, a / L])
    x, h = np.array([5.0, 20.0]), 1e-4
    u = lambda s: beam.static_effect("deflection", a, s)  # noqa: E731
    np.testing.assert_allclose(beam.static_effect("rotation", a, x), (u(x + h) - u(x - h)) / (2 * h), rtol=1e-7)


def test_beam_modal_effects_are_the_derivatives_of_the_modes(beam):
    x = np.linspace(0.0, 36.0, 11)
    np.testing.assert_allclose(beam.modal_effect("moment", x, 4), -beam.EI * beam.mode_shapes(x, 4, 2), rtol=1e-10,
                               atol=1e-6)
    # each mode's reactions balance its inertia load ω² m ∫ φ dx
    n = np.arange(1, 5)
    inertia = beam.omegas(4) ** 2 * beam.mass * beam.span / (n * np.pi) * (1 - np.cos(n * np.pi))
    np.testing.assert_allclose(beam.modal_reactions(4).sum(axis=0), inertia, rtol=1e-12, atol=1e-3)


@pytest.mark.parametrize("kind", ["deflection", "rotation", "moment", "shear"])
def test_bridge_modal_effects_equal_the_beam_ones(beam, kind):
    """The FE twin's modal moment and shear come from equilibrium with the inertia load."""
    twin = tblib.Bridge.from_beam(beam)
    x = np.linspace(0.0, 36.0, 37)
    exact = beam.modal_effect(kind, x, 5)
    # measured 8.5e-7 (deflection, moment, shear) and 2.9e-5 (rotation) of each mode's largest value
    scale = np.abs(exact).max(axis=0)
    np.testing.assert_allclose(twin.modal_effect(kind, x, 5) / scale, exact / scale, atol=5e-5)
    np.testing.assert_allclose(twin.modal_reactions(5), beam.modal_reactions(5),
                               atol=1e-5 * np.abs(beam.modal_reactions(5)).max())


# -- convergence in modes -------------------------------------------------------------------------
def test_moment_converges_with_modes_and_beats_the_modal_sum(tbdim_runs):
    reference = tbdim_runs[40].moment(18.0)
    errors = {n: relative_error(res.moment(18.0), reference) for n, res in tbdim_runs.items()}
    plain = {n: relative_error(load_effects.modal_sum(res, "moment", 18.0), reference)
             for n, res in tbdim_runs.items()}
    # measured: mode-acceleration 6.1e-3, 1.4e-3, 2.3e-4 with 1, 3, 10 modes; the plain sum 11 %, 5.8 %, 1.1 %
    assert errors[10] < 1e-3 and errors[1] < 1e-2
    assert errors[1] > errors[3] > errors[10]
    assert plain[10] > 10 * errors[10] and plain[10] > 5e-3


def test_shear_converges_with_modes_where_the_modal_sum_does_not(tbdim_runs):
    reference = tbdim_runs[40].shear(9.0)
    errors = {n: relative_error(res.shear(9.0), reference) for n, res in tbdim_runs.items()}
    plain = relative_error(load_effects.modal_sum(tbdim_runs[40], "shear", 9.0), reference)
    # measured 2.2e-3 with 10 modes; the plain sum of 40 modes is still 26 % off (Gibbs at the wheels)
    assert errors[10] < 5e-3 and errors[3] > errors[10]
    assert plain > 0.1


def test_reactions_converge_and_balance_the_wheels_and_the_inertia(tbdim_runs, beam):
    reference = tbdim_runs[40].reactions
    assert relative_error(tbdim_runs[10].reactions, reference) < 5e-3  # measured 2.2e-3
    res = tbdim_runs[10]
    assert res.reactions.shape == (res.t.size, 2)
    x = np.linspace(0.0, beam.span, 4001)
    inertia = np.trapezoid(beam.mass * res.acceleration(x), x, axis=1)
    forces, _ = load_effects.wheel_forces(res)
    # undamped: ΣR = ΣF - ∫ m ü dx, to the quadrature error (measured 6e-8)
    np.testing.assert_allclose(res.reactions.sum(axis=1), forces.sum(axis=1) - inertia,
                               atol=1e-6 * res.vehicle.loads.sum())


def test_reactions_of_a_damped_continuous_bridge_balance_exactly(car):
    """Rayleigh C = α M + β K: ΣR = ΣF - Σ_n (∫ m φ_n) (q̈_n + α q̇_n), with the exact integrals of
    the FE modes. β K is internal (K times a rigid motion is zero): it adds no net force, so the
    stiffness-proportional part of the modal damping must not appear in the balance."""
    three = tblib.Bridge.continuous((15.0, 20.0, 15.0), E, I, MASS, damping=0.03, rayleigh=(4.0, 30.0))
    res = tblib.simulate(tblib.models.tbdim(car), three, speed=30.0, n_modes=8)
    integral, _ = three._inertia_integrals(np.array(three.length), 8)
    alpha, beta = three.rayleigh_coefficients
    assert alpha > 0.0 and beta > 0.0 and beta == three.stiffness_damping
    modal_inertia = (res.q_ddot + alpha * res.q_dot) @ integral
    forces, _ = load_effects.wheel_forces(res)
    np.testing.assert_allclose(res.reactions.sum(axis=1), forces.sum(axis=1) - modal_inertia,
                               atol=1e-9 * res.vehicle.loads.sum())


@pytest.mark.parametrize("n_modes", [5, 10, 30, 60, 120])
def test_rayleigh_reactions_balance_the_load_with_any_number_of_modes(n_modes):
    """A 100 kN force over a 25 m span with 3 % Rayleigh damping: before the fix the balance
    missed 0.64 / 1.0 / 2.9 / 5.4 / 16.5 % of the load with 5 / 10 / 30 / 60 / 120 modes."""
    span = tblib.Bridge.simply_supported(25.0, E, I, MASS, damping=0.03, rayleigh=(3.0, 60.0))
    force = tblib.Vehicle("force", wheels=(tblib.Wheel("axle", 0.0, load=1e5),))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", tblib.DiscretisationWarning)  # 120 modes: the mesh, on purpose
        res = tblib.simulate(force, span, speed=25.0, n_modes=n_modes)
    integral, _ = span._inertia_integrals(np.array(span.length), n_modes)
    alpha, _ = span.rayleigh_coefficients
    expected = 1e5 * res.kinematics.on_span[:, 0] - (res.q_ddot + alpha * res.q_dot) @ integral
    assert np.abs(res.reactions.sum(axis=1) - expected).max() < 1e-9 * 1e5


# -- slow crossings reproduce the influence lines --------------------------------------------------
@pytest.fixture(scope="module")
def slow_two_span():
    """A point load of 100 kN creeping over two 20 m spans at 0.5 m/s: 80 s, 8000 steps."""
    two = tblib.Bridge.continuous((SPAN, SPAN), E, I, MASS, damping=0.05)
    return two, tblib.simulate(point_load(), two, speed=0.5, n_modes=10, dt=1e-2)


def test_slow_crossing_deflection_is_the_static_influence_line(slow_two_span):
    two, res = slow_two_span
    position = 0.5 * res.t
    on = position < two.length
    exact = 1e5 * two.static_effect("deflection", np.where(on, position, 0.0), 10.0) * on
    # the plain modal sum of the deflection (no static correction): measured 1.6e-3, and 3.1e-3 at
    # 1 m/s: the difference is the (small) dynamic response, proportional to the speed
    assert relative_error(res.deflection(10.0), exact) < 4e-3


def test_slow_crossing_moments_and_reactions_are_the_influence_lines(slow_two_span):
    two, res = slow_two_span
    position = 0.5 * res.t
    on = position < two.length
    a = np.where(on, position, 0.0)
    exact_moment = 1e5 * two.static_effect("moment", a, np.array([10.0, 20.0])[:, None]).T * on[:, None]
    # the dynamic part of a quasi-static crossing: measured 1.2e-3 of the peak moment (2.5e-3 at
    # 1 m/s, 6e-4 at 0.25 m/s)
    assert relative_error(res.moment([10.0, 20.0]), exact_moment) < 3e-3
    # the load at mid-span 1: (13, 22, -3) P / 32, moment 13 P L / 64 under it, -3 P L / 32 over the pier
    at = np.argmin(np.abs(position - 10.0))
    np.testing.assert_allclose(res.reactions[at], np.array([13.0, 22.0, -3.0]) / 32.0 * 1e5, atol=2e-3 * 1e5)
    assert res.moment(10.0)[at] == pytest.approx(13.0 * 1e5 * SPAN / 64.0, rel=2e-3)
    assert res.moment(20.0)[at] == pytest.approx(-3.0 * 1e5 * SPAN / 32.0, rel=2e-3)


def test_beam_and_twin_give_the_same_load_effects(beam, car):
    twin = tblib.Bridge.from_beam(beam)
    runs = [tblib.simulate(tblib.models.tbdim(car), b, speed=SPEED, n_modes=10) for b in (beam, twin)]
    for effect in ("moment", "shear", "rotation"):
        values = [getattr(res, effect)(np.array([9.0, 18.0])) for res in runs]
        assert relative_error(values[1], values[0]) < 3e-5, effect  # measured 1.0e-5 (shear)
    assert relative_error(runs[1].reactions, runs[0].reactions) < 1e-5


def test_load_effect_shapes_and_bad_positions(tbdim_runs):
    res = tbdim_runs[3]
    assert res.moment(18.0).shape == res.t.shape
    assert res.shear([3.0, 9.0, 18.0]).shape == (res.t.size, 3)
    with pytest.raises(ValueError, match=r"x must lie on the span \[0, 36\] m"):
        res.moment(37.0)
    with pytest.raises(ValueError, match="kind must be one of deflection, rotation, moment, shear"):
        load_effects.load_effect(res, "torsion", 3.0)


@pytest.mark.parametrize("end, tolerance_10, tolerance_20", [
    # measured 3.2e-4 and 5.0e-5 with rigid ends; 1.3e-2 and 1.9e-3 on the spring (5e8 N/m)
    ("rigid", 1e-3, 2e-4),
    ("spring", 3e-2, 5e-3),
])
def test_moment_convergence_on_a_general_bridge(car, end, tolerance_10, tolerance_20):
    """Two unequal sections, a rotational spring at the pier. On an elastic end bearing the
    bridge end moves, so a wheel leaving it drops its load at once: an impulse that excites the
    high modes, and the moment converges more slowly with the number of modes."""
    supports = [tblib.Support(0.0), tblib.Support(16.0, rotational_stiffness=1e9),
                tblib.Support(36.0) if end == "rigid" else tblib.Support(36.0, stiffness=5e8)]
    bridge = tblib.Bridge([tblib.Segment(16.0, E, I, MASS), tblib.Segment(20.0, E, 1.6 * I, 1.2 * MASS)],
                          supports, damping=0.02)
    vehicle, x = tblib.models.tbdim(car), np.array([8.0, 16.0, 26.0])
    reference = tblib.simulate(vehicle, bridge, 30.0, n_modes=40).moment(x)
    errors = [relative_error(tblib.simulate(vehicle, bridge, 30.0, n_modes=n).moment(x), reference)
              for n in (5, 10, 20)]
    assert errors[0] > errors[1] > errors[2]
    assert errors[1] < tolerance_10 and errors[2] < tolerance_20


def test_reactions_balance_on_springs_and_a_cantilever_end(car):
    """Elastic bearings (R = k u), a rotational spring and a 4 m overhang: ΣR still balances the
    wheels and the deck inertia (measured 1.5e-9), and at the free end moment and shear vanish."""
    bridge = tblib.Bridge([tblib.Segment(16.0, E, I, MASS), tblib.Segment(20.0, E, 1.6 * I, 1.2 * MASS),
                           tblib.Segment(4.0, E, I, MASS)],
                          [tblib.Support(0.0, stiffness=2e9), tblib.Support(16.0, rotational_stiffness=1e9),
                           tblib.Support(36.0, stiffness=5e8)], damping=0.02)
    res = tblib.simulate(tblib.models.tbdim(car), bridge, 30.0, n_modes=10)
    integral, _ = bridge._inertia_integrals(np.array(bridge.length), 10)
    omega, zeta = bridge.omegas(10), bridge.modal_damping(10)
    forces, _ = load_effects.wheel_forces(res)
    expected = forces.sum(axis=1) - (res.q_ddot + 2 * zeta * omega * res.q_dot) @ integral
    np.testing.assert_allclose(res.reactions.sum(axis=1), expected, atol=1e-8 * res.vehicle.loads.sum())
    assert np.abs(res.moment(40.0)).max() < 1e-6 * np.abs(res.moment(26.0)).max()
    assert np.abs(res.shear(40.0)).max() < 1e-6 * np.abs(res.shear(26.0)).max()


def test_studies_take_a_bridge(car):
    twin = tblib.Bridge.from_beam(tblib.Beam.skidtrask())
    rows = [tblib.studies.peak_table(tblib.studies.compare_models(("MCFM", "TBDIM"), car=car, beam=b, n_modes=3))
            for b in (twin, tblib.Beam.skidtrask())]
    assert [row["run"] for row in rows[0]] == ["MCFM", "TBDIM"]
    for on_twin, on_beam in zip(*rows):
        assert on_twin["max_midspan_mm"] == pytest.approx(on_beam["max_midspan_mm"], rel=1e-6)
        assert on_twin["max_deck_acceleration"] == pytest.approx(on_beam["max_deck_acceleration"], rel=1e-5)


def test_a_trains_load_effects_sum_over_the_wheels_on_the_bridge_only_and_equal_the_sums_over_all():
    bridge = tblib.bridge_studies.continuous_bridge(2, SPAN)
    res = tblib.simulate(tblib.trains.hslm("A1"), bridge, 200 / 3.6, n_modes=8, dt=2e-3)
    points = np.array([5.0, 10.0, 20.0, 30.0])
    moment, shear, reactions = res.moment(points), res.shear(points), res.reactions
    assert "psi" not in res.kinematics.__dict__  # no steps × every wheel × modes array was formed
    # the same sums over every wheel at every step, zero off the bridge
    forces, positions = load_effects.wheel_forces(res)
    residual = res.q - (np.einsum("tj,tjn->tn", forces, res.kinematics.psi)
                        / (bridge.modal_mass * bridge.omegas(res.n_modes) ** 2))
    for kind, effect in (("moment", moment), ("shear", shear)):
        full = (load_effects._static_part(res, kind, points, forces, positions)
                + residual @ bridge.modal_effect(kind, points, res.n_modes).T)
        assert relative_error(effect, full) < 1e-13, kind
    full = (np.einsum("tj,tjk->tk", forces, bridge.static_reactions(positions))
            + residual @ bridge.modal_reactions(res.n_modes).T)
    assert relative_error(reactions, full) < 1e-13

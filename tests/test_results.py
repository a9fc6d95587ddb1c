"""The ``Result`` of a run: derived quantities are consistent with each other and with the solver."""

import numpy as np
import pytest

import tblib
from tblib.models import BUILDERS

SPEED = 27.78
MODELS = list(BUILDERS)
INTERACTION = ["MMM", "MSDMM", "TAVBM", "TBDIM"]


@pytest.fixture(scope="module")
def exact_runs(beam, car):
    """The interaction models with the exact (convective) kinematics, 27.78 m/s, 5 modes, 1 ms."""
    return {name: tblib.simulate(BUILDERS[name](car), beam, speed=SPEED, convective=True)
            for name in INTERACTION}


def all_runs(thesis_runs, exact_runs):
    return list(thesis_runs.values()) + list(exact_runs.values())


# -- contact forces --------------------------------------------------------------------------------
@pytest.mark.parametrize("model", MODELS)
def test_contact_forces_equal_the_weight_before_anything_moves(thesis_runs, car, model):
    res = thesis_runs[model]
    assert res.contact_forces.shape == (res.t.size, res.vehicle.n_wheels)
    # t = 0: at rest in static equilibrium, each contact force is its static load (measured exact)
    np.testing.assert_allclose(res.contact_forces[0], res.vehicle.loads, rtol=1e-12)
    assert res.contact_forces[0].sum() == pytest.approx(car.weight, rel=1e-12)


def test_rear_axles_ride_on_rigid_ground_before_they_enter(thesis_runs):
    """TBDIM: until axle 3 enters (t = d/v = 0.576 s) axles 3 and 4 are off the span (erratum
    E11): their windowed mode shapes and their motion are exactly zero. Their contact forces still
    change a little, through the rear bogie that the entering front of the car tilts."""
    res = thesis_runs["TBDIM"]
    before = res.t < 16.0 / SPEED
    assert np.all(res.kinematics.psi[before, 2:] == 0.0)
    assert np.all(res.wheel_motion[0][before, 2:] == 0.0)
    assert np.all(~res.kinematics.on_span[before, 2:])
    change = np.max(np.abs(res.contact_forces[before, 2:] - res.vehicle.loads[2:]))
    # measured 124 N on a static load of 154.5 kN: nonzero, and below 0.5 % of the load
    assert 0.0 < change < 5e-3 * res.vehicle.loads[2]


@pytest.mark.parametrize("model, convective", [("MCFM", False)] + [(m, c) for m in ("MSDMM", "TAVBM", "TBDIM")
                                                                     for c in (False, True)])
def test_contact_forces_balance_the_vehicle(thesis_runs, exact_runs, model, convective):
    """Σ contact forces = weight - Σ unsprung mass · wheel acceleration - Σ body mass · heave
    acceleration at every step (vertical equilibrium of the whole vehicle; internal springs cancel)."""
    res = (exact_runs if convective else thesis_runs)[model]
    vehicle = res.vehicle
    heave = [vehicle.dof_names.index(body.heave) for body in vehicle.bodies]
    body_mass = np.array([body.mass for body in vehicle.bodies])
    balance = (vehicle.total_load - res.wheel_motion[2] @ vehicle.unsprung_masses
               - (res.y_ddot[:, heave] @ body_mass if heave else 0.0))
    # measured 3.8e-16 of the weight (round-off); tolerance 1e-12
    assert np.max(np.abs(res.contact_forces.sum(axis=1) - balance)) < 1e-12 * vehicle.total_load
    if model != "MCFM":
        # and they really vary: measured max |Σ F - W| / W = 0.7 % (TBDIM) ... 2.2 % (MSDMM)
        assert np.max(np.abs(res.contact_forces.sum(axis=1) - vehicle.total_load)) > 1e-3 * vehicle.total_load


@pytest.mark.parametrize("model", INTERACTION)
@pytest.mark.parametrize("convective", [False, True])
def test_contact_forces_drive_the_beam(thesis_runs, exact_runs, beam, model, convective):
    """The beam's modal equations hold with the contact forces as the load:
    μ (q̈ + 2ζω q̇ + ω² q) = Σ_j ψ_j F_j at every step (ψ windowed)."""
    res = (exact_runs if convective else thesis_runs)[model]
    omega = beam.omegas(res.n_modes)
    lhs = beam.modal_mass * (res.q_ddot + 2.0 * beam.damping * omega * res.q_dot + omega**2 * res.q)
    rhs = np.einsum("tjn,tj->tn", res.kinematics.psi, res.contact_forces)
    # measured 5e-16 ... 9e-16 of the largest modal load (round-off); tolerance 1e-12
    assert np.max(np.abs(lhs - rhs)) < 1e-12 * np.max(np.abs(rhs))


def test_contact_forces_drive_a_damped_beam(damped_beam, car):
    res = tblib.simulate(BUILDERS["TBDIM"](car), damped_beam, speed=SPEED, convective=True)
    omega = damped_beam.omegas(res.n_modes)
    lhs = damped_beam.modal_mass * (res.q_ddot + 2.0 * damped_beam.damping * omega * res.q_dot
                                    + omega**2 * res.q)
    rhs = np.einsum("tjn,tj->tn", res.kinematics.psi, res.contact_forces)
    # measured 9.9e-16 with ζ = 0.02; tolerance 1e-12
    assert np.max(np.abs(lhs - rhs)) < 1e-12 * np.max(np.abs(rhs))


# -- deflection, velocity, acceleration -------------------------------------------------------------------
def test_deflection_at_midspan_is_midspan(thesis_runs, beam):
    for res in thesis_runs.values():
        np.testing.assert_array_equal(res.deflection(beam.span / 2.0), res.midspan)
        assert res.max_midspan == res.midspan.max()


def test_deflection_is_zero_at_the_supports(thesis_runs, beam):
    for res in thesis_runs.values():
        ends = res.deflection([0.0, beam.span])
        # sin(n π) = 1.2e-16 n: measured |u| < 1e-18 m; tolerance 1e-12 of the peak
        assert np.max(np.abs(ends)) < 1e-12 * res.max_midspan


def test_deflection_shapes(thesis_runs, beam):
    res = thesis_runs["TBDIM"]
    nt = res.t.size
    assert res.deflection(9.0).shape == (nt,)
    assert res.deflection([0.0, 9.0, 18.0]).shape == (nt, 3)
    assert res.deflection(np.array([9.0, 18.0])).shape == (nt, 2)
    assert res.velocity([9.0]).shape == (nt, 1)
    assert res.acceleration([9.0, 27.0]).shape == (nt, 2)
    # the columns are the scalar calls
    both = res.deflection([9.0, 18.0])
    # (equal up to the summation order of the matmul: measured 1.4e-20 m; tolerance 1e-18 m)
    np.testing.assert_allclose(both[:, 1], res.deflection(18.0), rtol=0, atol=1e-18)
    np.testing.assert_allclose(both[:, 0], res.deflection(9.0), rtol=0, atol=1e-18)
    # symmetric mode shapes: the deflection at x equals that of the odd modes minus the even ones
    # at L - x
    q = res.q
    sign = (-1.0) ** np.arange(res.n_modes)  # φ_n(L - x) = -(-1)^n φ_n(x)
    np.testing.assert_allclose(res.deflection(27.0), (q * sign) @ np.sin(np.arange(1, 6) * np.pi * 9.0 / 36.0),
                               rtol=0, atol=1e-15)


@pytest.mark.parametrize("model", ["MCFM", "MMM", "TBDIM"])
def test_acceleration_is_the_newmark_second_difference(thesis_runs, model):
    """β = 1/4: u_{n+1} - 2 u_n + u_{n-1} = Δt²/4 (a_{n+1} + 2 a_n + a_{n-1}) exactly, and
    u_{n+1} - u_n = Δt/2 (v_{n+1} + v_n)."""
    res = thesis_runs[model]
    dt, x = res.dt, 9.0
    u, v, a = res.deflection(x), res.velocity(x), res.acceleration(x)
    second = (u[2:] - 2.0 * u[1:-1] + u[:-2]) / dt**2
    # measured 1.1e-11 ... 2.8e-11 of max |a| (round-off of a second difference); tolerance 2e-10
    assert np.max(np.abs(second - (a[2:] + 2.0 * a[1:-1] + a[:-2]) / 4.0)) < 2e-10 * np.abs(a).max()
    # measured 1e-13 ... 2e-13 of max |v|; tolerance 1e-11
    assert np.max(np.abs((u[1:] - u[:-1]) / dt - (v[1:] + v[:-1]) / 2.0)) < 1e-11 * np.abs(v).max()
    # the plain central difference agrees to O(Δt²): measured 0.60 % (MCFM) ... 0.89 % (TBDIM)
    # of max |a| = 0.15-0.38 m/s²; tolerance 2 %
    assert np.max(np.abs(second - a[1:-1])) < 2e-2 * np.abs(a).max()


# -- vehicle DOFs ------------------------------------------------------------------------------------------
def test_dof_by_name(thesis_runs):
    res = thesis_runs["TBDIM"]
    for i, name in enumerate(res.vehicle.dof_names):
        np.testing.assert_array_equal(res.dof(name), res.y[:, i])
        np.testing.assert_array_equal(res.dof(name, 1), res.y_dot[:, i])
        np.testing.assert_array_equal(res.dof(name, 2), res.y_ddot[:, i])


def test_unknown_dof_lists_the_allowed_names(thesis_runs):
    with pytest.raises(KeyError, match="allowed names: z, alpha_c, s_r, alpha_r, s_f, alpha_f"):
        thesis_runs["TBDIM"].dof("alpha")
    with pytest.raises(KeyError, match="z, alpha"):
        thesis_runs["TAVBM"].dof("alpha_c")
    with pytest.raises(KeyError, match="no DOFs"):
        thesis_runs["MCFM"].dof("z")


def test_dof_derivative_must_be_0_1_2(thesis_runs):
    with pytest.raises(ValueError, match="derivative"):
        thesis_runs["MSDMM"].dof("z", 3)


def test_spring_by_name(thesis_runs):
    res = thesis_runs["MSDMM"]
    # the elongation of the suspension is z minus the wheel (= beam under the wheel)
    np.testing.assert_allclose(res.spring("suspension"), res.dof("z") - res.wheel_motion[0][:, 0],
                               rtol=0, atol=1e-18)
    np.testing.assert_array_equal(res.spring("suspension"), res.spring_elongations[:, 0])
    with pytest.raises(KeyError, match="suspension"):
        res.spring("primary 1")


def test_vehicle_starts_at_rest_in_equilibrium(thesis_runs):
    for res in thesis_runs.values():
        if res.vehicle.n_dofs:
            np.testing.assert_array_equal(res.y[0], 0.0)
            np.testing.assert_array_equal(res.y_dot[0], 0.0)
            np.testing.assert_array_equal(res.y_ddot[0], 0.0)
        np.testing.assert_array_equal(res.q[0], 0.0)


# -- DAF, time, repr ----------------------------------------------------------------------------------------
def test_daf_above_one_at_the_thesis_speed(thesis_runs, beam, car):
    res = thesis_runs["MCFM"]
    # static max = p L³ / 48 EI = 6.97 mm, sampled on the time grid: measured -9.6e-9 relative
    # (the worst case for a load v dt / 2 from mid-span is 6 (v dt / 2)² / L² = 9e-7); tolerance 1.5e-6
    assert res.static_midspan.max() == pytest.approx(beam.static_midspan_deflection(car.weight), rel=1.5e-6)
    # measured DAF 1.161
    assert res.daf == pytest.approx(res.max_midspan / res.static_midspan.max(), rel=1e-15)
    assert 1.1 < res.daf < 1.25


def test_daf_about_one_at_very_low_speed(beam, car):
    res = tblib.simulate(tblib.models.mcfm(car), beam, speed=0.5, dt=0.02)
    # measured 1.0018; tolerance 0.5 %
    assert res.daf == pytest.approx(1.0, abs=5e-3)


@pytest.mark.parametrize("model", MODELS)
def test_t_normalised_ends_at_one(thesis_runs, model):
    res = thesis_runs[model]
    assert res.t_normalised[0] == 0.0
    # the grid ends at the first step on or after the crossing: 1 <= end < 1 + dt / crossing
    assert 1.0 - 1e-9 <= res.t_normalised[-1] < 1.0 + res.dt / res.crossing_time
    assert np.all(np.diff(res.t_normalised) > 0.0)


def test_static_midspan_is_the_influence_line(thesis_runs, beam):
    """static_midspan: Σ_j P_j · influence(x_j) with the exact Euler–Bernoulli influence line."""
    res = thesis_runs["TBDIM"]
    positions = res.kinematics.position
    expected = np.zeros(res.t.size)
    for j, load in enumerate(res.vehicle.loads):
        on = (positions[:, j] >= 0.0) & (positions[:, j] < beam.span)
        expected[on] += beam.static_deflection(load, positions[on, j], beam.span / 2.0)
    np.testing.assert_allclose(res.static_midspan, expected, rtol=1e-12, atol=1e-18)
    # zero before entry, symmetric in time for a symmetric load group on a symmetric span
    assert res.static_midspan[0] == 0.0


def test_repr_is_readable(thesis_runs):
    text = repr(thesis_runs["TBDIM"])
    for fragment in ("TBDIM", "27.78 m/s", "100.0 km/h", "36 m span", "5 modes", "thesis (partial)",
                     "5.444 mm", "DAF 1.049"):
        assert fragment in text, text
    assert "\n" not in text and len(text) < 300
    assert "exact kinematics" in repr(tblib.simulate(tblib.models.mmm(tblib.Carriage.mark4()),
                                                     tblib.Beam.skidtrask(), speed=SPEED, convective=True))


def test_result_records_its_inputs(thesis_runs, beam):
    res = thesis_runs["TBDIM"]
    assert res.beam is beam
    assert (res.speed, res.dt, res.n_modes, res.convective) == (SPEED, 1e-3, 5, False)
    assert res.q.shape == (res.t.size, 5) and res.y.shape == (res.t.size, 6)


@pytest.mark.parametrize("convective", [False, True])
def test_moving_loads_press_with_their_loads_and_no_wheel_motion_is_computed(beam, convective):
    train = tblib.trains.hslm("A1")
    res = tblib.simulate(train, beam, 250 / 3.6, n_modes=5, dt=2e-3, convective=convective)
    forces = res.contact_forces
    assert np.array_equal(forces, train.wheel_loads(res.t)) and forces.flags.writeable
    assert "wheel_motion" not in res.__dict__  # the shortcut: loads only, nothing else to add
    # the general sum (loads - unsprung mass × wheel acceleration + springs) gives the same
    assert np.array_equal(forces, forces - train.unsprung_masses * res.wheel_motion[2])

"""``simulate``: one vehicle crossing one beam, from the parameters to a :class:`Result`."""

from __future__ import annotations

import warnings

import numpy as np

from . import _checks
from . import irregularity as irregularity_module
from .assembly import assemble
from .bridge import BridgeModel, check_bridge
from .results import Result
from .solver import newmark
from .vehicle import Vehicle

#: Longest run, s: a day. Nothing on a bridge lasts longer, and a longer run is a typo (a
#: speed in the wrong unit) that the step count would otherwise blame on dt.
MAX_DURATION = 86_400.0


def history_width(vehicle: Vehicle, n_modes: int) -> int:
    """Numbers a run holds per time step: x, ẋ, ẍ, the predictors and the wheels' mode shapes."""
    n = n_modes + vehicle.n_dofs
    return 5 * n + 1 + 2 * vehicle.n_wheels * n_modes


#: The modes of a ``Beam`` when ``n_modes`` is not given: the thesis's five.
THESIS_MODES = 5

#: Fewest steps a run takes in a period of the bridge's first mode without a
#: :class:`~tblib.DiscretisationWarning`. Newmark's average-acceleration rule lengthens a period
#: T by about (π Δt / T)² / 3: 5 % at 8 steps a period, 3.3 % at 10 (the thesis's "high" time
#: step of 20 ms is 18 steps of the Skidträsk Bridge's first period, 1 %).
STEPS_PER_PERIOD = 8

def default_modes(beam: BridgeModel) -> tuple[int, str]:
    """The number of modes a run keeps when ``n_modes`` is not given, and the rule, in words.

    A ``Beam``: the thesis's 5 (:data:`THESIS_MODES`). A ``Bridge``: the fewest modes that give
    the static deflection of a point load anywhere to 1e-3 (:meth:`tblib.Bridge.converged_modes`),
    which converges the run's deflection to about 1e-3; the load effects then add every mode
    of the mesh (:mod:`tblib.load_effects`).
    """
    converged = getattr(beam, "converged_modes", None)
    if converged is None:
        return THESIS_MODES, f"the thesis's {THESIS_MODES} modes (a Beam)"
    n = converged()
    return n, (f"{n} modes: the fewest that give the static deflection to 1e-3 (up to "
               f"{float(beam.frequencies(n)[-1]):.4g} Hz); the load effects add the other "
               f"{beam.max_modes - n} modes of the mesh")


#: Below this speed parameter α = v / (2 f₁ L) the first mode follows the load quasi-statically
#: (its dynamic part is of order α²): a time step that does not resolve its period is harmless.
QUASI_STATIC_SPEED_PARAMETER = 0.01


def check_resolution(beam: BridgeModel, n_modes: int, dt: float, speed: float, what: str = "the run") -> None:
    """Warn (:class:`~tblib.DiscretisationWarning`) where ``dt`` or a Bridge's mesh is too coarse.

    The rules: at least :data:`STEPS_PER_PERIOD` steps in a period of the first mode (the one
    that carries the deflection) unless the crossing is quasi-static for it (speed parameter
    below :data:`QUASI_STATIC_SPEED_PARAMETER`), and a Bridge's mesh fine enough for the highest
    mode kept (:meth:`tblib.Bridge.mesh_problem`).
    """
    f1 = float(beam.frequencies(1)[0])
    period = 1.0 / f1
    dynamic = speed / (2.0 * f1 * beam.span) > QUASI_STATIC_SPEED_PARAMETER
    if dynamic and dt > period / STEPS_PER_PERIOD * (1.0 + 1e-9):
        warnings.warn(f"dt = {dt:g} s takes {period / dt:.3g} steps in a period of the first mode ({period:.3g} s): "
                      f"fewer than {STEPS_PER_PERIOD}, so {what} is off by more than about 5 % (Newmark lengthens a "
                      f"period T by (pi dt / T)^2 / 3). Use dt <= {period / STEPS_PER_PERIOD:.3g} s",
                      _checks.DiscretisationWarning, stacklevel=3)
    problem = beam.mesh_problem(n_modes) if hasattr(beam, "mesh_problem") else None  # a Beam has no mesh
    if problem:
        warnings.warn(problem, _checks.DiscretisationWarning, stacklevel=3)


def time_grid(vehicle: Vehicle, beam: BridgeModel, speed: float, dt: float, t_end: float | None,
              n_modes: int = 1) -> np.ndarray:
    """Times 0, dt, 2 dt, … up to ``t_end`` (default: when the last axle has left the span).

    Refuses a dt that is not smaller than the run, and a run too long to hold in memory
    (:data:`tblib._checks.MAX_HISTORY`). A ``t_end`` before the last axle has left issues a
    :class:`~tblib.TruncationWarning`: the run then misses the rest of the crossing.
    """
    with np.errstate(over="ignore"):
        crossing = (beam.span + vehicle.length) / speed
    if not crossing <= MAX_DURATION:
        raise ValueError(f"speed = {speed:g} m/s is too small: the crossing would take {crossing:.3g} s, more than "
                         f"{MAX_DURATION:g} s; give speed >= {(beam.span + vehicle.length) / MAX_DURATION:.3g} m/s")
    t_end = crossing if t_end is None else _checks.positive("t_end", t_end)
    if t_end > MAX_DURATION:
        raise ValueError(f"t_end must be at most {MAX_DURATION:g} s (a day of bridge response), got {t_end:g} s")
    width = history_width(vehicle, n_modes)
    holding = f"n_modes = {n_modes} with {vehicle.n_wheels} wheel(s) and {vehicle.n_dofs} vehicle DOF(s)"
    n_steps = _checks.step_count(dt, t_end, width, what="the run length", holding=holding)
    if t_end < crossing * (1.0 - 1e-12):
        warnings.warn(f"t_end = {t_end:g} s stops the run before the last axle leaves the span at "
                      f"{crossing:g} s: the result is truncated (its peaks may lie later)",
                      _checks.TruncationWarning, stacklevel=3)
    return dt * np.arange(n_steps + 1)


def simulate(vehicle: Vehicle, beam: BridgeModel, speed: float, n_modes: int | None = None, dt: float = 1e-3,
             convective: bool = False, t_end: float | None = None,
             beta: float = 0.25, gamma: float = 0.5, irregularity=None, lead_in: float | None = None) -> Result:
    """Run ``vehicle`` over ``beam`` at constant ``speed`` and integrate with Newmark-β.

    Parameters
    ----------
    vehicle : Vehicle
        A train model, e.g. ``tblib.models.tbdim(tblib.Carriage.mark4())``.
    beam : Beam or Bridge
        The bridge, e.g. ``tblib.Beam.skidtrask()`` or ``tblib.Bridge.continuous((20.0, 20.0), ...)``.
    speed : float
        v, m/s (> 0). 100 km/h = 27.78 m/s (erratum E17: the thesis code used 27.8).
    n_modes : int, optional
        Number of beam modes N (>= 1) coupled with the vehicle. Default (None): the rule of
        :func:`default_modes`: 5 for a ``Beam`` (the thesis's), and for a ``Bridge`` the fewest
        that converge the deflection to 1e-3 (its load effects add every mode of the mesh).
        ``result.n_modes`` and ``result.mode_rule`` say what was used.
    dt : float
        Time step, s (> 0).
    convective : bool
        False (default): wheel velocity and acceleration as partial time derivatives, as the
        thesis does. True: exact total derivatives, u_t + v u_x and u_tt + 2 v u_xt + v² u_xx
        (erratum E10).
    t_end : float, optional
        End time, s. Default: the moment the last axle leaves the span, (L + length) / v.
        A later time adds free vibration of the beam after the vehicle has left; an earlier one
        truncates the crossing and issues a :class:`~tblib.TruncationWarning`.
    beta, gamma : float
        Newmark parameters, default 1/4 and 1/2 (average acceleration).
    irregularity : tblib.track.Profile, optional
        A rail profile r(x) (m, positive downward, x from the left support) that the wheels
        follow on top of the beam; see :mod:`tblib.irregularity`. None: a smooth track.
    lead_in : float, optional
        Distance (m) the vehicle rides on rigid track with the profile before the first axle
        reaches the span; time then starts at -lead_in / v. Default 0 on a smooth track (the
        thesis's start), and long enough for the vehicle to settle with an irregularity
        (:func:`tblib.irregularity.default_lead_in`).

    Wheels with a ``contact_stiffness`` ride on linearised Hertz springs: their unsprung masses
    become DOFs ``w_1``, ``w_2`` … of ``result.vehicle``.

    Returns
    -------
    Result
        With ``t``, ``midspan``, ``deflection(x)``, ``acceleration(x)``, ``dof(name)``,
        ``contact_forces``, ``daf`` and more.

    Examples
    --------
    >>> import tblib
    >>> res = tblib.simulate(tblib.models.mcfm(tblib.Carriage.mark4()), tblib.Beam.skidtrask(), speed=27.78)
    >>> f"{res.max_midspan * 1e3:.2f} mm"
    '8.10 mm'
    """
    _checks.instance("vehicle", vehicle, Vehicle, "a tblib Vehicle (e.g. tblib.models.tbdim(car))")
    check_bridge("beam", beam)
    speed = _checks.positive("speed", speed)
    if n_modes is None:
        n_modes, mode_rule = default_modes(beam)
    else:
        n_modes, mode_rule = _checks.positive_int("n_modes", n_modes), "given"
    dt = _checks.positive("dt", dt)
    convective = _checks.boolean("convective", convective)
    beam.omegas(n_modes)  # refuses more modes than the bridge has, before any work

    vehicle = irregularity_module.rolling_vehicle(vehicle)
    t = time_grid(vehicle, beam, speed, dt, t_end, n_modes)
    on_track = irregularity is not None or lead_in is not None
    if on_track:
        profile, lead_in = irregularity_module.check_irregularity(irregularity, lead_in, vehicle, beam, speed, t[-1])
        irregularity_module.check_profile_resolution(profile, speed, dt)
        # the lead-in steps come before t = 0, on the same grid, so t = 0 stays a step
        n_lead = int(np.ceil(lead_in / (speed * dt) - 1e-9))
        _checks.step_count(dt, (n_lead + len(t)) * dt, history_width(vehicle, n_modes), what="the run with its lead-in")
        t = dt * np.arange(-n_lead, len(t))
    system = assemble(vehicle, beam, speed, t, n_modes, convective)
    track = {}
    if on_track:
        track["track"] = irregularity_module.TrackInput.of(profile, system.kinematics.position, speed, lead_in)
        system = irregularity_module.IrregularSystem.of(system, track["track"])
    check_resolution(beam, n_modes, dt, speed)
    solution = newmark(system, beta=beta, gamma=gamma)
    check_finite(solution, vehicle, dt)
    N = n_modes
    return (irregularity_module.IrregularResult if track else Result)(
        t=t, q=solution.x[:, :N], q_dot=solution.v[:, :N], q_ddot=solution.a[:, :N],
        y=solution.x[:, N:], y_dot=solution.v[:, N:], y_ddot=solution.a[:, N:],
        beam=beam, vehicle=vehicle, speed=speed, dt=dt, n_modes=N, convective=convective,
        kinematics=system.kinematics, beta=beta, gamma=gamma, mode_rule=mode_rule,
        load_effect_modes=None if mode_rule == "given" else getattr(beam, "max_modes", None), **track)


def check_finite(solution, vehicle: Vehicle, dt: float) -> None:
    """Refuse (:class:`~tblib.NonFiniteResultError`) a solution with NaN or infinity in it."""
    if not (np.isfinite(solution.x).all() and np.isfinite(solution.a).all()):
        k, c = vehicle.spring_stiffness, vehicle.spring_damping
        springs = (f"; the stiffest spring is {k.max():.3g} N/m and the strongest damper {c.max():.3g} N s/m"
                   if k.size else "")
        raise _checks.NonFiniteResultError(
            f"the integration overflowed to NaN or infinity at dt = {dt:g} s{springs}: the inputs are out of "
            f"the range a double can hold (a stiffness, damping, mass or load too large or too small). Use "
            f"physical values")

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

def history_width(vehicle: Vehicle, n_modes: int) -> int:
    """Numbers a run holds per time step: x, ẋ, ẍ, the predictors and the wheels' mode shapes."""
    n = n_modes + vehicle.n_dofs
    return 5 * n + 1 + 2 * vehicle.n_wheels * n_modes


def time_grid(vehicle: Vehicle, beam: BridgeModel, speed: float, dt: float, t_end: float | None,
              n_modes: int = 1) -> np.ndarray:
    """Times 0, dt, 2 dt, … up to ``t_end`` (default: when the last axle has left the span).

    Refuses a dt that is not smaller than the run, and a run too long to hold in memory
    (:data:`tblib._checks.MAX_HISTORY`). A ``t_end`` before the last axle has left issues a
    :class:`~tblib.TruncationWarning`: the run then misses the rest of the crossing.
    """
    crossing = (beam.span + vehicle.length) / speed
    if not np.isfinite(crossing):
        raise ValueError(f"speed = {speed:g} m/s is too small: the crossing would take {crossing:g} s")
    t_end = crossing if t_end is None else _checks.positive("t_end", t_end)
    width = history_width(vehicle, n_modes)
    holding = f"n_modes = {n_modes} with {vehicle.n_wheels} wheel(s) and {vehicle.n_dofs} vehicle DOF(s)"
    n_steps = _checks.step_count(dt, t_end, width, what="the run length", holding=holding)
    if t_end < crossing * (1.0 - 1e-12):
        warnings.warn(f"t_end = {t_end:g} s stops the run before the last axle leaves the span at "
                      f"{crossing:g} s: the result is truncated (its peaks may lie later)",
                      _checks.TruncationWarning, stacklevel=3)
    return dt * np.arange(n_steps + 1)


def simulate(vehicle: Vehicle, beam: BridgeModel, speed: float, n_modes: int = 5, dt: float = 1e-3,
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
    n_modes : int
        Number of beam modes N (>= 1).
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
    n_modes = _checks.positive_int("n_modes", n_modes)
    dt = _checks.positive("dt", dt)
    convective = _checks.boolean("convective", convective)

    vehicle = irregularity_module.rolling_vehicle(vehicle)
    t = time_grid(vehicle, beam, speed, dt, t_end, n_modes)
    on_track = irregularity is not None or lead_in is not None
    if on_track:
        profile, lead_in = irregularity_module.check_irregularity(irregularity, lead_in, vehicle, beam, speed, t[-1])
        # the lead-in steps come before t = 0, on the same grid, so t = 0 stays a step
        n_lead = int(np.ceil(lead_in / (speed * dt) - 1e-9))
        _checks.step_count(dt, (n_lead + len(t)) * dt, history_width(vehicle, n_modes), what="the run with its lead-in")
        t = dt * np.arange(-n_lead, len(t))
    system = assemble(vehicle, beam, speed, t, n_modes, convective)
    track = {}
    if on_track:
        track["track"] = irregularity_module.TrackInput.of(profile, system.kinematics.position, speed, lead_in)
        system = irregularity_module.IrregularSystem.of(system, track["track"])
    solution = newmark(system, beta=beta, gamma=gamma)
    N = n_modes
    return (irregularity_module.IrregularResult if track else Result)(
        t=t, q=solution.x[:, :N], q_dot=solution.v[:, :N], q_ddot=solution.a[:, :N],
        y=solution.x[:, N:], y_dot=solution.v[:, N:], y_ddot=solution.a[:, N:],
        beam=beam, vehicle=vehicle, speed=speed, dt=dt, n_modes=N, convective=convective,
        kinematics=system.kinematics, **track)

"""Vehicles as data: rigid bodies, wheels and the springs and dampers between them.

A vehicle is a description, not a solver. Every train model of the thesis — from the moving
force to the full TBDIM — is a :class:`Vehicle` built from three kinds of parts:

* :class:`Wheel` — a contact point that rides on the rail at a fixed distance behind the first
  axle. It carries a static load (its share of the weight, and the harmonic load of the MHFM) and
  an unsprung mass that moves with the beam under it.
* :class:`Body` — a rigid body with a vertical DOF and, if it has a pitch inertia, a pitch DOF.
* :class:`Spring` — a spring and dashpot in parallel from a point of an upper body to a point of a
  lower body or to a wheel.

Conventions (errata.md §1): displacements positive downward; a point of a body at longitudinal
offset ξ ahead of its centre moves ``z - ξ α``; a spring force is compression-positive,
``f = k e + c de/dt`` with elongation ``e = (upper point) - (lower point)``. Vehicle DOFs are
measured from static equilibrium on rigid ground, which is why weights act only at the wheels.
Positions are measured **behind the first axle** (m): the foremost wheel enters the span at t = 0.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import Union

import numpy as np

from . import _checks

#: Where a spring is attached: a part's name (its centre, or the wheel itself), or
#: ``(name, position)`` with the position in m behind the first axle.
Attachment = Union[str, tuple]

#: Largest stiffness of a spring (and of a wheel's contact spring), N/m, and largest damping of
#: a dashpot, N·s/m: some eleven orders of magnitude above the stiffest part of a real train on
#: its track (the Hertz contact, ~1.5e9 N/m), fifteen above a damper (~1e5 N·s/m). Measured on
#: the TBDIM with its secondary suspension made stiffer or more damped: 1e20 still gives the
#: contact forces to 1e-3 at dt = 0.1 to 10 ms, 1e25 gives singular matrices or forces of
#: 1e19 N, larger values NaN (:class:`tblib.solver.IllConditionedWarning` warns long before).
MAX_STIFFNESS = 1e20
MAX_DAMPING = 1e20
#: Largest lever arm of a spring on a pitching body: the distance from the body's centre to the
#: point the spring is attached to, m. A rigid car body is at most ~30 m long (lever arms up to
#: ~15 m); beyond a kilometre a position is a typo, and the pitch stiffness k ξ² of a spring
#: grows with its square (at ξ = 1e300 m it overflows to infinity). At this bound and
#: :data:`MAX_STIFFNESS` a run is still finite.
MAX_LEVER_ARM = 1000.0


class UnknownNameError(KeyError, ValueError):
    """A name (of a DOF, a spring, a part, a model …) that does not exist; the message lists those that do.

    Both a ``KeyError`` (a failed lookup, Python's convention) and a ``ValueError`` (so that
    ``except ValueError`` catches every bad input to tblib).
    """

    # KeyError's str() is the repr of its argument, in quotes: show the plain message instead
    __str__ = BaseException.__str__


def _bounded(name: str, value, largest: float, unit: str, positive: bool) -> float:
    """A finite number > 0 (``positive``) or >= 0, at most ``largest`` (in ``unit``)."""
    value = _checks.positive(name, value) if positive else _checks.non_negative(name, value)
    if value > largest:
        raise ValueError(f"{name} must be at most {largest:.0e} {unit}, got {value:g} {unit}")
    return value


@dataclasses.dataclass(frozen=True)
class Wheel:
    """A wheelset (contact point) riding on the rail.

    Parameters
    ----------
    name : str
        Unique name, e.g. ``"axle 1"``.
    position : float
        Distance behind the first axle, m (>= 0).
    load : float
        Static wheel load on the rail, N (its share of the weight of everything above it).
    unsprung_mass : float, optional
        Mass moving with the rail under the wheel, kg (0 for a pure force).
    amplitude, frequency : float, optional
        Harmonic load P (1 + A sin Ω t): amplitude A (-) and Ω (rad/s); 0 for a constant load.
    contact_stiffness : float, optional
        Linearised Hertz contact stiffness between this wheel and the rail, N/m (> 0, at most
        :data:`MAX_STIFFNESS`). None (default): rigid contact, the wheel follows the rail. With
        a value the unsprung mass rides on that spring (see
        :func:`tblib.irregularity.rolling_vehicle`).
    """

    name: str
    position: float
    load: float
    unsprung_mass: float = 0.0
    amplitude: float = 0.0
    frequency: float = 0.0
    contact_stiffness: float | None = None

    def __post_init__(self):
        _checks.string("Wheel name", self.name)
        object.__setattr__(self, "position", _checks.non_negative(f"{self.name} position", self.position))
        object.__setattr__(self, "load", _checks.finite(f"{self.name} load", self.load))
        object.__setattr__(self, "unsprung_mass",
                           _checks.non_negative(f"{self.name} unsprung_mass", self.unsprung_mass))
        object.__setattr__(self, "amplitude", _checks.finite(f"{self.name} amplitude", self.amplitude))
        object.__setattr__(self, "frequency", _checks.non_negative(f"{self.name} frequency", self.frequency))
        if not np.isfinite(abs(self.load) * (1.0 + abs(self.amplitude))):
            raise ValueError(f"{self.name}: the largest load P (1 + |A|) must be finite, got load = {self.load:g} N "
                             f"and amplitude = {self.amplitude:g}")
        if self.contact_stiffness is not None:  # the track's wheel-rail contact (tblib.irregularity)
            object.__setattr__(self, "contact_stiffness",
                               _bounded(f"{self.name} contact_stiffness", self.contact_stiffness, MAX_STIFFNESS,
                                        "N/m", positive=True))


@dataclasses.dataclass(frozen=True)
class Body:
    """A rigid body of the vehicle: car body, bogie, or a sprung mass.

    Parameters
    ----------
    name : str
        Unique name, e.g. ``"car body"``.
    mass : float
        Mass, kg.
    heave : str
        Name of its vertical DOF (the thesis symbol), e.g. ``"z"``.
    position : float, optional
        Position of its centre behind the first axle, m.
    inertia : float, optional
        Pitch moment of inertia, kg·m². ``None`` (default): the body does not pitch.
    pitch : str, optional
        Name of its pitch DOF, required with ``inertia``, e.g. ``"alpha_c"``.
    """

    name: str
    mass: float
    heave: str
    position: float = 0.0
    inertia: float | None = None
    pitch: str | None = None

    def __post_init__(self):
        _checks.string("Body name", self.name)
        _checks.string(f"{self.name} heave (the name of its vertical DOF)", self.heave)
        if self.pitch is not None:
            _checks.string(f"{self.name} pitch (the name of its pitch DOF)", self.pitch)
        object.__setattr__(self, "mass", _checks.positive(f"{self.name} mass", self.mass))
        object.__setattr__(self, "position", _checks.finite(f"{self.name} position", self.position))
        if (self.inertia is None) != (self.pitch is None):
            raise ValueError(f"body {self.name!r}: give both inertia and pitch, or neither")
        if self.inertia is not None:
            object.__setattr__(self, "inertia", _checks.positive(f"{self.name} inertia", self.inertia))

    @property
    def dofs(self) -> tuple[str, ...]:
        return (self.heave,) if self.pitch is None else (self.heave, self.pitch)


@dataclasses.dataclass(frozen=True)
class Spring:
    """A linear spring and a viscous damper in parallel between two points.

    Parameters
    ----------
    name : str
        Unique name, e.g. ``"secondary front"``.
    stiffness : float
        k, N/m (> 0, at most :data:`MAX_STIFFNESS`).
    damping : float
        c, N·s/m (>= 0, at most :data:`MAX_DAMPING`).
    upper : str or (str, float)
        The upper point: a body's name (its centre) or ``(body name, position)`` with the
        position in m behind the first axle; on a body that pitches, at most
        :data:`MAX_LEVER_ARM` from its centre (checked when the :class:`Vehicle` is built).
    lower : str or (str, float)
        The lower point: a body as above, or a wheel's name.
    """

    name: str
    stiffness: float
    damping: float
    upper: Attachment
    lower: Attachment

    def __post_init__(self):
        _checks.string("Spring name", self.name)
        object.__setattr__(self, "stiffness", _bounded(f"{self.name} stiffness", self.stiffness, MAX_STIFFNESS,
                                                       "N/m", positive=True))
        object.__setattr__(self, "damping", _bounded(f"{self.name} damping", self.damping, MAX_DAMPING,
                                                     "N·s/m", positive=False))
        for end in ("upper", "lower"):
            object.__setattr__(self, end, _attachment(f"spring {self.name!r}: {end}", getattr(self, end)))
        if _split(self.upper)[0] == _split(self.lower)[0]:
            raise ValueError(f"spring {self.name!r} joins {_split(self.upper)[0]!r} to itself: upper and lower "
                             f"must be two different parts")


def _attachment(what: str, attachment) -> Attachment:
    """A part's name, or ``(name, position)`` with a finite position, m."""
    if isinstance(attachment, str):
        return _checks.string(what, attachment)
    if not isinstance(attachment, (tuple, list)) or len(attachment) != 2 or not isinstance(attachment[0], str):
        raise _checks.ParameterTypeError(f"{what} must be a part's name or a (name, position) pair such as "
                                         f"('car body', 0.0), got {attachment!r}")
    return (_checks.string(what, attachment[0]),
            _checks.finite(f"{what} position on {attachment[0]!r}", attachment[1]))


def _split(attachment: Attachment) -> tuple[str, float | None]:
    if isinstance(attachment, str):
        return attachment, None
    name, position = attachment
    return name, position


@dataclasses.dataclass(frozen=True)
class Vehicle:
    """A train model as data: its wheels, rigid bodies and springs.

    The order of ``bodies`` fixes the order of the DOFs (each body: heave, then pitch).
    Build one with the functions of :mod:`tblib.models`, or by hand::

        Vehicle("sprung mass",
                wheels=(Wheel("axle", 0.0, load=9.81 * 6000, unsprung_mass=250.0),),
                bodies=(Body("mass", 5750.0, heave="z"),),
                springs=(Spring("suspension", 1.6e6, 0.0, upper="mass", lower="axle"),))
    """

    name: str
    wheels: tuple[Wheel, ...]
    bodies: tuple[Body, ...] = ()
    springs: tuple[Spring, ...] = ()

    def __post_init__(self):
        _checks.string("Vehicle name", self.name)
        for field, kind in (("wheels", Wheel), ("bodies", Body), ("springs", Spring)):
            parts = _checks.items(field, getattr(self, field), kind, f"tblib.{kind.__name__} objects",
                                  allow_empty=True)
            object.__setattr__(self, field, parts)
        if not self.wheels:
            raise ValueError("a vehicle needs at least one wheel")
        names = [part.name for part in self.wheels + self.bodies]
        if len(set(names)) != len(names):
            raise ValueError(f"wheel and body names must be unique, got {names}")
        if len(set(self.dof_names)) != len(self.dof_names):
            raise ValueError(f"DOF names must be unique, got {self.dof_names}")
        if len(set(self.spring_names)) != len(self.spring_names):
            raise ValueError(f"spring names must be unique, got {list(self.spring_names)}")
        G, S = self._spring_geometry  # resolves every attachment now, so typos fail at construction
        seen = {}
        for spring, g, s in zip(self.springs, G, S):
            # two springs with the same elongation (up to its sign) join the same two points;
            # every spring moves a body (wheels are only lower points), so g is not all zero
            sign = np.copysign(1.0, g[np.flatnonzero(g)[0]])
            key = (sign * g + 0.0).tobytes() + (sign * s + 0.0).tobytes()
            if key in seen:
                raise ValueError(f"springs {seen[key]!r} and {spring.name!r} join the same two points: give "
                                 f"one spring with the summed stiffness and damping")
            seen[key] = spring.name

    # -- structure ------------------------------------------------------------------------
    @property
    def dof_names(self) -> tuple[str, ...]:
        """Names of the vehicle DOFs in solver order (thesis symbols)."""
        return tuple(name for body in self.bodies for name in body.dofs)

    @property
    def car_body_dofs(self) -> list[int]:
        """Indices in :attr:`dof_names` of the car-body heave DOFs (``z``, or ``z_…`` in a train)."""
        return [i for i, name in enumerate(self.dof_names) if name == "z" or name.startswith("z_")]

    @property
    def n_dofs(self) -> int:
        return len(self.dof_names)

    @property
    def n_wheels(self) -> int:
        return len(self.wheels)

    @property
    def wheel_positions(self) -> np.ndarray:
        """Positions of the wheels as given, m."""
        return np.array([wheel.position for wheel in self.wheels])

    @property
    def wheel_offsets(self) -> np.ndarray:
        """Distances of the wheels behind the first (foremost) wheel, m; wheel j enters at offset/v."""
        positions = self.wheel_positions
        return positions - positions.min()

    @property
    def length(self) -> float:
        """Distance from the first to the last wheel, m."""
        return float(np.ptp(self.wheel_positions))

    @property
    def loads(self) -> np.ndarray:
        """Static wheel loads, N."""
        return np.array([wheel.load for wheel in self.wheels])

    @property
    def unsprung_masses(self) -> np.ndarray:
        return np.array([wheel.unsprung_mass for wheel in self.wheels])

    @property
    def total_load(self) -> float:
        return float(self.loads.sum())

    @property
    def is_moving_force(self) -> bool:
        """True when the vehicle is only a set of moving loads (no bodies, no unsprung mass)."""
        return not self.bodies and not np.any(self.unsprung_masses)

    @property
    def mass_matrix(self) -> np.ndarray:
        """Diagonal mass matrix of the vehicle DOFs (kg and kg·m²)."""
        diagonal = []
        for body in self.bodies:
            diagonal.append(body.mass)
            if body.pitch is not None:
                diagonal.append(body.inertia)
        return np.diag(np.array(diagonal, dtype=float)).reshape(self.n_dofs, self.n_dofs)

    def wheel_loads(self, t) -> np.ndarray:
        """Wheel loads P_j(t) = P_j (1 + A_j sin Ω_j t), shape ``(len(t), n_wheels)``, N."""
        t = _checks.finite_array("t", t).reshape(-1, 1)
        loads, amplitude, frequency = self._load_arrays
        if not amplitude.any():
            return np.broadcast_to(loads, (t.shape[0], loads.size))
        return loads * (1.0 + amplitude * np.sin(frequency * t))

    @functools.cached_property
    def _load_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return (self.loads, np.array([wheel.amplitude for wheel in self.wheels]),
                np.array([wheel.frequency for wheel in self.wheels]))

    @functools.cached_property
    def _spring_geometry(self) -> tuple[np.ndarray, np.ndarray]:
        """(G, S): elongation of spring i is ``G[i] @ y - S[i] @ w`` with w the wheel displacements.

        G has shape (n_springs, n_dofs), S (n_springs, n_wheels).
        """
        bodies = {body.name: body for body in self.bodies}
        wheel_index = {wheel.name: j for j, wheel in enumerate(self.wheels)}
        dof_index = {name: i for i, name in enumerate(self.dof_names)}
        G = np.zeros((len(self.springs), self.n_dofs))
        S = np.zeros((len(self.springs), self.n_wheels))
        for i, spring in enumerate(self.springs):
            for attachment, sign in ((spring.upper, 1.0), (spring.lower, -1.0)):
                part, position = _split(attachment)
                if part in bodies:
                    body = bodies[part]
                    G[i, dof_index[body.heave]] += sign
                    if body.pitch is not None and position is not None:
                        # a point xi ahead of the centre moves z - xi*alpha; positions grow rearward
                        xi = body.position - position
                        if abs(xi) > MAX_LEVER_ARM:
                            end = "upper" if sign > 0 else "lower"
                            raise ValueError(f"spring {spring.name!r}: {end} position on {part!r} must lie within "
                                             f"{MAX_LEVER_ARM:g} m of its centre (at {body.position:g} m), got "
                                             f"{position:g} m, a lever arm of {abs(xi):g} m")
                        G[i, dof_index[body.pitch]] -= sign * xi
                elif part in wheel_index and sign < 0:
                    S[i, wheel_index[part]] = 1.0
                elif part in wheel_index:
                    raise ValueError(f"spring {spring.name!r}: a wheel can only be the lower point")
                else:
                    known = sorted(bodies) + sorted(wheel_index)
                    raise UnknownNameError(f"spring {spring.name!r}: unknown part {part!r}; known parts: {known}")
        return G, S

    @property
    def spring_names(self) -> tuple[str, ...]:
        return tuple(spring.name for spring in self.springs)

    @property
    def spring_stiffness(self) -> np.ndarray:
        return np.array([spring.stiffness for spring in self.springs])

    @property
    def spring_damping(self) -> np.ndarray:
        return np.array([spring.damping for spring in self.springs])

    def spring_matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """The incidence matrices (G, S) described in :attr:`_spring_geometry` (copies)."""
        G, S = self._spring_geometry
        return G.copy(), S.copy()

    # -- composition ----------------------------------------------------------------------
    def shifted(self, offset: float, suffix: str) -> "Vehicle":
        """This vehicle ``offset`` m further back, every part and DOF name ending in ``suffix``.

        Used to build trains: see :func:`combine`.
        """
        offset = _checks.finite("offset", offset)
        suffix = _checks.string("suffix", suffix)

        def move(attachment):
            part, position = _split(attachment)
            return part + suffix if position is None else (part + suffix, position + offset)

        wheels = tuple(dataclasses.replace(w, name=w.name + suffix, position=w.position + offset)
                       for w in self.wheels)
        bodies = tuple(dataclasses.replace(b, name=b.name + suffix, position=b.position + offset,
                                           heave=b.heave + suffix,
                                           pitch=None if b.pitch is None else b.pitch + suffix)
                       for b in self.bodies)
        springs = tuple(dataclasses.replace(s, name=s.name + suffix, upper=move(s.upper), lower=move(s.lower))
                        for s in self.springs)
        return Vehicle(self.name + suffix, wheels, bodies, springs)

    def __repr__(self) -> str:
        positions = ", ".join(f"{p:g}" for p in self.wheel_positions)
        dofs = ", ".join(self.dof_names) or "none"
        return (f"Vehicle({self.name!r}: {self.n_wheels} wheel(s) at [{positions}] m, "
                f"DOFs: {dofs}; {len(self.springs)} spring(s); total load {self.total_load / 1e3:.1f} kN)")


def combine(name: str, parts) -> Vehicle:
    """One vehicle from several (e.g. the carriages of a train, placed by :meth:`Vehicle.shifted`)."""
    parts = _checks.items("parts", parts, Vehicle, "tblib Vehicles")
    return Vehicle(name,
                   wheels=tuple(w for p in parts for w in p.wheels),
                   bodies=tuple(b for p in parts for b in p.bodies),
                   springs=tuple(s for p in parts for s in p.springs))

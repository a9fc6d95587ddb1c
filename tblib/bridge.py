r"""Any bridge as data: Euler–Bernoulli beam elements, segments, supports, FE modes.

A :class:`Bridge` is a straight Euler–Bernoulli beam made of :class:`Segment`\ s of constant
E, I and mass per length, resting on :class:`Support`\ s at any position: pinned (the default),
fixed (rotation clamped) or elastic (vertical and/or rotational springs). It is discretised by
two-node Hermite-cubic beam elements (DOFs: deflection u and rotation θ = ∂u/∂x at each node,
u positive downward as everywhere in tblib), with a node at every segment boundary and support.

Its modes come from the generalised eigenproblem K φ = ω² M φ (consistent mass; scipy's
dense symmetric solver ``eigh`` over the free DOFs, 2 per node: a few milliseconds for the
default 100 elements), computed once per bridge and cached; the statics use a banded Cholesky
factor of K, also cached. A mode shape is a cubic on each element, evaluated in one compiled
pass (element by bisection, then Horner), so a run on a Bridge costs what it costs on a Beam. They are scaled so that
∫ m φ_n² dx = μ = (total mass) / 2 for every mode, which is ``Beam``'s modal mass m L / 2 for a
uniform span: the assembly's beam block μ I stays diagonal and the solver needs no second path.

Both :class:`tblib.Beam` (closed-form simply supported span) and :class:`Bridge` satisfy the
:class:`BridgeModel` protocol, which lists everything the assembly, the solver, the results,
the sweeps and the Eurocode helpers use.

Static load effects of a point load (used by the mode-acceleration method of
:mod:`tblib.load_effects`) are exact, not approximated by the mesh:

* Hermite elements give the exact nodal deflections and rotations of an Euler–Bernoulli beam
  under a point load anywhere, when the load enters through its consistent nodal loads
  (the shape functions at the load point): the exact solution between nodes of an unloaded
  element is a cubic. Inside the loaded element the fixed–fixed particular solution of the
  point load is added, so deflection and rotation are exact everywhere.
* The support reactions follow from the same nodal solution and are exact; bending moment and
  shear then follow from equilibrium of the part of the beam left of the cut (reactions and
  loads), also exact.

The modal moments and shears come from the same equilibrium: the mode φ_n is in static
equilibrium with its inertia load ω_n² m φ_n and its own support reactions, so its moment is
Σ (reaction moments) - ω_n² ∫_0^x m φ_n(s) (x - s) ds, integrated exactly over the Hermite
cubics. This converges like the FE mode shapes themselves (O(h⁴)), much faster than the
piecewise-linear Hermite curvature.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Protocol, runtime_checkable

import numpy as np

from . import _checks
from ._jit import compiled


@runtime_checkable
class BridgeModel(Protocol):
    """What tblib needs of a bridge: :class:`tblib.Beam` and :class:`tblib.Bridge` both provide it.

    Geometry: ``length`` and its alias ``span`` (m), ``midspan_position`` (m: the point whose
    deflection ``Result.midspan`` reports), ``support_positions`` (m, ascending),
    ``check_position(x, name)``. Dynamics: ``modal_mass`` (kg, the same for every mode),
    ``omegas(n)`` (rad/s), ``frequencies(n)`` (Hz), ``damping`` (the ratio given),
    ``modal_damping(n)`` (ζ_n of each mode), ``mode_shapes(x, n, derivative)`` (φ_n, φ_n',
    φ_n''), ``total_mass`` (kg). Load effects: ``static_deflection(force, load_position, x)``,
    ``static_effect(kind, load_position, x)``, ``static_reactions(load_position, couples)``,
    ``modal_effect(kind, x, n)``, ``modal_reactions(n)`` (see :mod:`tblib.load_effects`) and
    ``stiffness_damping`` (β of a Rayleigh C = α M + β K, s; 0 for modal damping).
    """

    length: float
    span: float
    damping: float
    modal_mass: float
    total_mass: float
    midspan_position: float
    support_positions: np.ndarray
    stiffness_damping: float

    def check_position(self, x, name: str = "x") -> np.ndarray: ...
    def omegas(self, n_modes: int) -> np.ndarray: ...
    def frequencies(self, n_modes: int) -> np.ndarray: ...
    def modal_damping(self, n_modes: int) -> np.ndarray: ...
    def mode_shapes(self, x, n_modes: int, derivative: int = 0) -> np.ndarray: ...
    def static_deflection(self, force: float, load_position, x) -> np.ndarray: ...
    def static_effect(self, kind: str, load_position, x) -> np.ndarray: ...
    def static_reactions(self, load_position, couples: bool = False): ...
    def modal_effect(self, kind: str, x, n_modes: int) -> np.ndarray: ...
    def modal_reactions(self, n_modes: int) -> np.ndarray: ...


#: The load effects a bridge can give, with their units.
EFFECTS = {"deflection": "m", "rotation": "rad", "moment": "N·m", "shear": "N"}


def check_effect(kind: str) -> str:
    if kind not in EFFECTS:
        raise ValueError(f"kind must be one of {', '.join(EFFECTS)}, got {kind!r}")
    return kind


def check_bridge(name: str, value):
    """Return ``value`` if it is a tblib bridge (``Beam`` or ``Bridge``), else raise."""
    if not isinstance(value, BridgeModel):
        raise _checks.ParameterTypeError(f"{name} must be a tblib.Beam or tblib.Bridge, got "
                                         f"{type(value).__name__}")
    return value


@dataclasses.dataclass(frozen=True)
class Segment:
    """A piece of the bridge of constant section.

    Parameters
    ----------
    length : float
        m (> 0).
    E : float
        Elastic modulus, N/m² (> 0).
    I : float
        Second moment of area, m⁴ (> 0).
    mass : float
        Mass per unit length, kg/m (> 0).
    """

    length: float
    E: float
    I: float  # noqa: E741 - the usual symbol
    mass: float

    def __post_init__(self):
        for name in ("length", "E", "I", "mass"):
            object.__setattr__(self, name, _checks.positive(f"segment {name}", getattr(self, name)))

    @property
    def EI(self) -> float:
        """Bending stiffness, N·m²."""
        return self.E * self.I


@dataclasses.dataclass(frozen=True)
class Support:
    """A support at ``x`` (m from the left end of the bridge).

    Parameters
    ----------
    x : float
        Position, m, on the bridge [0, length].
    stiffness : float
        Vertical stiffness, N/m, >= 0; ``math.inf`` (the default) is a rigid vertical support.
    rotational_stiffness : float
        Rotational stiffness, N·m/rad, >= 0; 0 (the default) lets the beam rotate freely (a pin),
        ``math.inf`` clamps the rotation.

    Examples
    --------
    >>> Support(0.0)                       # pinned
    Support(x=0.0, stiffness=inf, rotational_stiffness=0.0)
    >>> Support.fixed(30.0).rotational_stiffness
    inf
    """

    x: float
    stiffness: float = math.inf
    rotational_stiffness: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "x", _checks.finite("support x", self.x))
        for name in ("stiffness", "rotational_stiffness"):
            value = _checks.real(f"support {name}", getattr(self, name))
            if not value >= 0.0:  # also refuses NaN
                raise ValueError(f"support {name} must be >= 0 (math.inf for rigid), got {value!r}")
            object.__setattr__(self, name, value)
        if self.stiffness == 0.0 and self.rotational_stiffness == 0.0:
            raise ValueError(f"the support at x = {self.x:g} m restrains nothing: give stiffness > 0 "
                             "or rotational_stiffness > 0")

    @classmethod
    def fixed(cls, x: float) -> "Support":
        """Clamped: no deflection, no rotation."""
        return cls(x, stiffness=math.inf, rotational_stiffness=math.inf)


#: Most elements a bridge may have. The eigen-analysis is dense in the free DOFs (about twice
#: the elements): 1000 elements take about 2 s and 100 MB; 100 elements already give the first
#: frequency of a uniform span to 2e-8 and the tenth to 3e-6.
MAX_ELEMENTS = 1000

#: Mesh keys (segment ends, supports) closer than this fraction of the target element length
#: are one node: a piece that short is rigid against the elements beside it (its stiffness
#: grows as 1 / h³), and an element of it would make K lose every digit of its neighbours.
MERGE_FRACTION = 1e-4

#: A Cholesky pivot of K smaller than this fraction of its diagonal entry means that the bridge,
#: or a part of it, is almost free to move as a rigid body (a near-mechanism): a support spring
#: far softer than the bridge, or a segment far stiffer than the one it hangs on. The lowest
#: frequency then loses digits as the pivot falls. Measured on a 36 m span of 612 t pinned at
#: one end (100 elements): a spring of 100 N/m at the other (pivot 1.4e-7) gives its rocking
#: frequency to 1.5e-4, 10 N/m (1.4e-8) to 1.5e-3, 1 N/m (1.3e-9) is refused; a half span 1e6
#: times stiffer than the other (pivot 6e-8) gives f1 to about 2e-5, 1e7 times (6e-9) is refused.
MECHANISM_PIVOT = 1e-8

#: A mode n is resolved by a mesh whose elements are all shorter than 1 / this of its wavelength
#: 2π / k_n, k_n = (ω_n² m / EI)^(1/4) the local wavenumber: Hermite cubics then give its
#: frequency to about 1 % (measured on a uniform span: 1.1 % at 3 elements a wavelength, 0.4 %
#: at 4, 0.1 % at 5.7, 27 % at 1).
ELEMENTS_PER_WAVELENGTH = 3

#: Largest relative residual of a mode that is returned (:func:`_mode_residuals`: about 1e-15
#: for an accurate mode): a mode less accurate than this is left out (``max_modes`` counts the
#: accurate ones).
MODE_RESIDUAL = 1e-6


@dataclasses.dataclass(frozen=True)
class _Mesh:
    """Nodes, elements and the global FE matrices of a bridge (internal)."""

    nodes: np.ndarray          # (n_nodes,) m
    h: np.ndarray              # (n_el,) element lengths, m
    EI: np.ndarray             # (n_el,) N·m²
    m: np.ndarray              # (n_el,) kg/m
    K_beam: np.ndarray         # (n_dof, n_dof) element stiffness only (no springs)
    K: np.ndarray              # K_beam + support springs
    M: np.ndarray              # consistent mass
    free: np.ndarray           # (n_dof,) bool: not rigidly restrained
    support_nodes: np.ndarray  # (n_supports,) node index of each support


def _mesh_keys(bounds: np.ndarray, supports: np.ndarray, tolerance: float) -> np.ndarray:
    """The nodes every mesh must have: segment ends and supports, none closer than ``tolerance``.

    A key within ``tolerance`` of the one kept before it is dropped, unless it is a support
    (supports are at least ``tolerance`` apart) or the end of the bridge: then it takes the
    place of the key before it. Both ends stay where they are.
    """
    keys = np.union1d(bounds, supports)
    is_support = np.isin(keys, supports)
    kept, kept_support = [keys[0]], [bool(is_support[0])]
    for key, support in zip(keys[1:], is_support[1:]):
        if key - kept[-1] > tolerance:
            kept.append(key)
            kept_support.append(bool(support))
        elif (support or key == keys[-1]) and not kept_support[-1] and len(kept) > 1:
            kept[-1], kept_support[-1] = key, bool(support)
    kept[-1] = keys[-1]
    return np.array(kept)


def _mode_residuals(K: np.ndarray, M: np.ndarray, shapes: np.ndarray, lam: np.ndarray) -> np.ndarray:
    """‖K φ - λ M φ‖ / ‖|K| |φ| + λ |M| |φ|‖ of each column φ of ``shapes`` with its λ.

    The residual against the size of the terms that cancel in it (a componentwise backward
    error): a stiff spring's force k u is large and cancels against the beam's, so rounding
    leaves ε k u there even in an exact mode; this measure is a few ε for any accurate mode.
    """
    size = np.abs(K) @ np.abs(shapes) + (np.abs(M) @ np.abs(shapes)) * lam
    return np.linalg.norm(K @ shapes - (M @ shapes) * lam, axis=0) / np.linalg.norm(size, axis=0)


def _element_matrices(h: float, EI: float, m: float) -> tuple[np.ndarray, np.ndarray]:
    """Hermite-cubic element stiffness and consistent mass, DOFs (u_1, θ_1, u_2, θ_2)."""
    k = EI / h**3 * np.array([[12.0, 6 * h, -12.0, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                              [-12.0, -6 * h, 12.0, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])
    mass = m * h / 420.0 * np.array([[156.0, 22 * h, 54.0, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                     [54.0, 13 * h, 156.0, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
    return k, mass


def _hermite(xi: np.ndarray, h: np.ndarray, derivative: int) -> np.ndarray:
    """The four Hermite shape functions (or their x-derivatives) at ξ ∈ [0, 1], shape (…, 4)."""
    if derivative == 0:
        N = (1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3), 3 * xi**2 - 2 * xi**3, h * (xi**3 - xi**2))
    elif derivative == 1:
        N = ((-6 * xi + 6 * xi**2) / h, 1 - 4 * xi + 3 * xi**2, (6 * xi - 6 * xi**2) / h, 3 * xi**2 - 2 * xi)
    else:
        N = ((-6 + 12 * xi) / h**2, (-4 + 6 * xi) / h, (6 - 12 * xi) / h**2, (6 * xi - 2) / h)
    return np.stack(N, axis=-1)


def _fixed_fixed(s: np.ndarray, a: np.ndarray, h: np.ndarray, EI: np.ndarray, derivative: int) -> np.ndarray:
    """Deflection (or rotation) at s of a clamped–clamped element of length h under a unit load at a.

    Classical closed form (e.g. Roark's formulas, fixed–fixed beam, concentrated load):
    y = b² s² (3 a h - (3 a + b) s) / (6 EI h³) for s ≤ a, b = h - a, and its mirror image.
    """
    b = h - a
    left, right = s <= a, s > a
    sr = h - s
    if derivative == 0:
        yl = b**2 * s**2 * (3 * a * h - (3 * a + b) * s) / (6 * EI * h**3)
        yr = a**2 * sr**2 * (3 * b * h - (3 * b + a) * sr) / (6 * EI * h**3)
    else:
        yl = b**2 * s * (2 * a * h - (3 * a + b) * s) / (2 * EI * h**3)
        yr = -(a**2) * sr * (2 * b * h - (3 * b + a) * sr) / (2 * EI * h**3)
    return np.where(left, yl, np.where(right, yr, 0.0))


@dataclasses.dataclass(frozen=True)
class Bridge:
    """A bridge of Euler–Bernoulli beam segments on any supports, with FE modes.

    Parameters
    ----------
    segments : sequence of Segment
        From left to right; the bridge is as long as their sum.
    supports : sequence of Support
        At distinct positions on [0, length]. The bridge must not be a mechanism: at least two
        vertical restraints, or one vertical and one rotational restraint.
    damping : float
        Damping ratio ζ, 0 ≤ ζ < 1: of every mode, or (with ``rayleigh``) at the two frequencies.
    rayleigh : (float, float), optional
        Two frequencies f_a < f_b (Hz). Rayleigh damping C = α M + β K with ζ = ``damping`` at
        both; mode n then has ζ_n = α / (2 ω_n) + β ω_n / 2.
    elements : int
        About how many beam elements over the whole length (>= 1; default 100). Every segment
        boundary and support is a node; each piece between them gets at least one element.

    Examples
    --------
    >>> bridge = Bridge.simply_supported(span=36.0, E=2.1e11, I=0.41, mass=17000.0)
    >>> round(float(bridge.frequencies(1)[0]), 3)       # Beam.skidtrask(): 2.728 Hz
    2.728
    >>> two = Bridge.continuous(spans=(20.0, 20.0), E=3.5e10, I=1.43, mass=15000.0)
    >>> two.length, two.support_positions.tolist()
    (40.0, [0.0, 20.0, 40.0])
    """

    segments: tuple
    supports: tuple
    damping: float = 0.0
    rayleigh: tuple | None = None
    elements: int = 100

    def __post_init__(self):
        segments = tuple(self.segments) if isinstance(self.segments, (list, tuple)) else None
        if not segments or not all(isinstance(s, Segment) for s in segments):
            raise _checks.ParameterTypeError("segments must be a non-empty list of tblib.Segment")
        supports = tuple(self.supports) if isinstance(self.supports, (list, tuple)) else None
        if not supports or not all(isinstance(s, Support) for s in supports):
            raise _checks.ParameterTypeError("supports must be a non-empty list of tblib.Support")
        length = float(sum(s.length for s in segments))
        elements = _checks.positive_int("elements", self.elements)
        if elements > MAX_ELEMENTS:
            raise ValueError(f"elements must be at most {MAX_ELEMENTS} (the dense eigen-analysis of "
                             f"{2 * MAX_ELEMENTS} DOFs takes about 2 s; 100 elements give f1 to 2e-8), got {elements}")
        on_bridge = 1e-9 * length
        supports = tuple(sorted(supports, key=lambda s: s.x))
        for s in supports:
            if s.x < -on_bridge or s.x > length + on_bridge:
                raise ValueError(f"supports must lie on the bridge [0, {length:g}] m, got x = {s.x:g} m")
        xs = np.array([s.x for s in supports])
        tolerance = MERGE_FRACTION * length / elements  # what the mesh would merge into one node
        if np.any(np.diff(xs) <= tolerance):
            raise ValueError(f"supports must be at distinct positions, got two at x = "
                             f"{xs[1:][np.diff(xs) <= tolerance][0]:g} m (they must be at least {tolerance:.3g} m "
                             f"apart: {MERGE_FRACTION:g} of an element)")
        vertical = sum(s.stiffness > 0.0 for s in supports)
        rotational = sum(s.rotational_stiffness > 0.0 for s in supports)
        if vertical < 2 and not (vertical == 1 and rotational >= 1):
            raise ValueError("supports make a mechanism (the bridge would float or rotate freely): give at "
                             "least two vertical restraints, or one vertical and one rotational")
        object.__setattr__(self, "segments", segments)
        object.__setattr__(self, "supports", supports)
        object.__setattr__(self, "damping", _checks.in_range("damping", self.damping, 0.0, 1.0))
        if self.rayleigh is not None:
            pair = _checks.positive_array("rayleigh", self.rayleigh)
            if pair.shape != (2,) or not pair[0] < pair[1]:
                raise ValueError(f"rayleigh must be two frequencies f_a < f_b in Hz, got {self.rayleigh!r}")
            object.__setattr__(self, "rayleigh", (float(pair[0]), float(pair[1])))
        object.__setattr__(self, "elements", elements)
        self._check_mechanism()

    # -- constructors ---------------------------------------------------------------------
    @classmethod
    def continuous(cls, spans, E: float, I: float, mass: float, damping: float = 0.0,  # noqa: E741
                   **options) -> "Bridge":
        """A uniform beam continuous over ``spans`` (m each), pinned at every span end."""
        spans = _checks.positive_array("spans", spans).ravel()
        if spans.size == 0:
            raise ValueError("spans must hold at least one span length (m)")
        segments = [Segment(float(span), E, I, mass) for span in spans]
        ends = np.concatenate([[0.0], np.cumsum(spans)])
        return cls(segments, [Support(float(x)) for x in ends], damping=damping, **options)

    @classmethod
    def simply_supported(cls, span: float, E: float, I: float, mass: float,  # noqa: E741
                         damping: float = 0.0, **options) -> "Bridge":
        """One pinned–pinned span: the FE twin of :class:`tblib.Beam`."""
        return cls.continuous((span,), E, I, mass, damping, **options)

    @classmethod
    def fixed(cls, span: float, E: float, I: float, mass: float, damping: float = 0.0,  # noqa: E741
              **options) -> "Bridge":
        """One span clamped at both ends."""
        span = _checks.positive("span", span)
        return cls([Segment(span, E, I, mass)], [Support.fixed(0.0), Support.fixed(span)], damping=damping,
                   **options)

    @classmethod
    def from_beam(cls, beam, **options) -> "Bridge":
        """The FE twin of a :class:`tblib.Beam` (same span, EI, mass and damping)."""
        from .beam import Beam

        _checks.instance("beam", beam, Beam, "a tblib.Beam (a Bridge is already a Bridge)")
        return cls.simply_supported(beam.span, beam.E, beam.I, beam.mass, beam.damping, **options)

    # -- geometry ---------------------------------------------------------------------------
    @property
    def length(self) -> float:
        """Total length, m."""
        return float(sum(s.length for s in self.segments))

    @property
    def span(self) -> float:
        """Alias of :attr:`length` (what ``Beam`` calls its span)."""
        return self.length

    @property
    def support_positions(self) -> np.ndarray:
        return np.array([s.x for s in self.supports])

    @property
    def spans(self) -> np.ndarray:
        """Distances between neighbouring supports, m."""
        return np.diff(self.support_positions)

    @property
    def midspan_position(self) -> float:
        """The middle of the longest span (the first one if several are equally long), m.

        For a single support pair (or none between) the middle of the bridge.
        """
        x = self.support_positions
        if len(x) < 2:
            return self.length / 2.0
        spans = np.diff(x)
        i = int(np.argmax(spans > spans.max() * (1.0 - 1e-9)))
        return float(0.5 * (x[i] + x[i + 1]))

    @property
    def total_mass(self) -> float:
        return float(sum(s.mass * s.length for s in self.segments))

    @property
    def modal_mass(self) -> float:
        """μ = total mass / 2, kg: every mode is scaled to ∫ m φ_n² dx = μ (m L / 2 of ``Beam``)."""
        return 0.5 * self.total_mass

    def check_position(self, x, name: str = "x") -> np.ndarray:
        """Return ``x`` as an array, or raise ``ValueError`` if any point is off [0, length]."""
        x = _checks.finite_array(name, x)
        if np.any(x < 0.0) or np.any(x > self.length):
            raise ValueError(f"{name} must lie on the bridge [0, {self.length:g}] m, got {x!r}")
        return x

    # -- finite elements ------------------------------------------------------------------
    @functools.cached_property
    def _mesh(self) -> _Mesh:
        bounds = np.concatenate([[0.0], np.cumsum([s.length for s in self.segments])])
        target = self.length / self.elements
        keys = _mesh_keys(bounds, self.support_positions, MERGE_FRACTION * target)
        nodes = [keys[:1]]
        for a, b in zip(keys[:-1], keys[1:]):
            nodes.append(np.linspace(a, b, max(1, int(round((b - a) / target))) + 1)[1:])
        nodes = np.concatenate(nodes)
        mids = 0.5 * (nodes[1:] + nodes[:-1])
        which = np.clip(np.searchsorted(bounds, mids, side="right") - 1, 0, len(self.segments) - 1)
        h = np.diff(nodes)
        EI = np.array([self.segments[i].EI for i in which])
        m = np.array([self.segments[i].mass for i in which])
        n_dof = 2 * len(nodes)
        K, M = np.zeros((n_dof, n_dof)), np.zeros((n_dof, n_dof))
        for e in range(len(h)):
            k_e, m_e = _element_matrices(h[e], EI[e], m[e])
            K[2 * e:2 * e + 4, 2 * e:2 * e + 4] += k_e
            M[2 * e:2 * e + 4, 2 * e:2 * e + 4] += m_e
        K_total, free = K.copy(), np.ones(n_dof, dtype=bool)
        support_nodes = np.array([int(np.argmin(np.abs(nodes - s.x))) for s in self.supports])
        for s, node in zip(self.supports, support_nodes):
            for dof, k in ((2 * node, s.stiffness), (2 * node + 1, s.rotational_stiffness)):
                if math.isinf(k):
                    free[dof] = False
                else:
                    K_total[dof, dof] += k
        return _Mesh(nodes=nodes, h=h, EI=EI, m=m, K_beam=K, K=K_total, M=M, free=free,
                     support_nodes=support_nodes)

    @property
    def n_elements(self) -> int:
        return len(self._mesh.h)

    @property
    def max_modes(self) -> int:
        """The most modes the mesh gives accurately (at most its free DOFs; see :attr:`mode_residuals`)."""
        return int(self._eigen[0].size)

    @functools.cached_property
    def _stiffness_factor(self) -> np.ndarray:
        """Upper band Cholesky factor of K on the free DOFs (K is banded: a DOF couples to at most
        three neighbours on each side), in LAPACK's band storage."""
        import scipy.linalg

        mesh = self._mesh
        K = mesh.K[np.ix_(mesh.free, mesh.free)]
        n, width = K.shape[0], 3
        banded = np.zeros((width + 1, n))
        for d in range(width + 1):
            banded[width - d, d:] = np.diagonal(K, d)
        try:
            return scipy.linalg.cholesky_banded(banded)
        except np.linalg.LinAlgError:
            return None

    def _check_mechanism(self) -> None:
        """Refuse supports that leave the bridge (almost) free to move as a rigid body.

        Elimination takes from each diagonal entry of K what the DOFs before it already carry;
        what is left (the pivot) is the stiffness that holds that DOF once the others are free.
        A pivot below :data:`MECHANISM_PIVOT` of its diagonal entry is a support that restrains
        almost nothing: the statics and the lowest mode would be noise.
        """
        factor = self._stiffness_factor
        mesh = self._mesh
        diagonal = np.diagonal(mesh.K)[mesh.free]
        pivots = None if factor is None else factor[-1] ** 2
        if pivots is None or np.any(pivots < MECHANISM_PIVOT * diagonal):
            springs = [f"x = {s.x:g} m" for s in self.supports
                       if 0.0 < s.stiffness < math.inf or 0.0 < s.rotational_stiffness < math.inf]
            which = f" (elastic supports at {', '.join(springs)})" if springs else ""
            raise ValueError(f"the bridge is a near-mechanism{which}: it, or a part of it, is almost free to move as "
                             f"a rigid body (a support spring far softer than the bridge, or a segment over 1e6 "
                             f"times stiffer than its neighbour), so its statics and lowest mode would lose more "
                             f"than 8 of 16 digits. Give the springs a stiffness closer to the bridge's own (its "
                             f"elements are about {float(np.median(12 * mesh.EI / mesh.h**3)):.2g} N/m), add a "
                             f"rigid support, or bring the segments' E I within 1e6 of each other")

    @functools.cached_property
    def _eigen(self) -> tuple[np.ndarray, np.ndarray]:
        """ω² of every accurate FE mode, and the modes on all DOFs (zeros where rigid), ∫ m φ² = μ.

        Solved in the inverse form M φ = (1/ω²) K φ through the Cholesky factor K = Uᵀ U: the
        symmetric matrix U⁻ᵀ M U⁻¹ has the eigenvalues 1/ω², so the lowest modes are its largest
        eigenvalues and come out accurate to rounding of the largest, whatever the spread of the
        stiffnesses (stiff springs, very short or very stiff pieces, a fine mesh). ``eigh(K, M)``
        would factor M and lose the lowest ω² against the largest entries of K. Every mode is
        then checked by its residual (:data:`MODE_RESIDUAL`); the inaccurate ones (the highest
        modes when K spans many decades, and the infinite ones of a massless DOF) are left out.
        """
        import scipy.linalg

        mesh = self._mesh
        f = mesh.free
        n = int(f.sum())
        upper = np.zeros((n, n))
        for d in range(4):
            rows = np.arange(n - d)
            upper[rows, rows + d] = self._stiffness_factor[3 - d, d:]
        inverse = scipy.linalg.solve_triangular(upper, np.eye(n))
        M, K = mesh.M[np.ix_(f, f)], mesh.K[np.ix_(f, f)]
        compliance, vectors = scipy.linalg.eigh(inverse.T @ M @ inverse)
        compliance, vectors = compliance[::-1], vectors[:, ::-1]
        positive = compliance > 1e-14 * compliance[0]  # 1/ω² ~ 0: a massless DOF, no mode
        shapes = inverse @ vectors[:, positive]            # φᵀ K φ = 1, φᵀ M φ = 1/ω²
        lam = 1.0 / compliance[positive]
        mass_norm = np.sqrt(np.einsum("in,in->n", shapes, M @ shapes))
        shapes /= mass_norm
        residual = _mode_residuals(K, M, shapes, lam)
        accurate = int(np.argmax(residual > MODE_RESIDUAL)) if np.any(residual > MODE_RESIDUAL) else lam.size
        if accurate == 0:
            raise ValueError(f"the bridge's first mode cannot be computed accurately (residual {residual[0]:.2g}, "
                             f"more than {MODE_RESIDUAL:g}): its stiffnesses or masses span too many decades")
        modes = np.zeros((len(f), accurate))
        modes[f] = shapes[:, :accurate] * np.sqrt(self.modal_mass)
        # a definite sign: the first clearly non-zero deflection from the left is positive
        u = modes[0::2]
        first = np.argmax(np.abs(u) > 1e-3 * np.abs(u).max(axis=0), axis=0)
        modes *= np.sign(u[first, np.arange(u.shape[1])])
        return lam[:accurate], modes

    @property
    def mode_residuals(self) -> np.ndarray:
        """The relative residual of every returned mode (see :data:`MODE_RESIDUAL`): the accuracy check."""
        mesh = self._mesh
        f = mesh.free
        lam, modes = self._eigen
        return _mode_residuals(mesh.K[np.ix_(f, f)], mesh.M[np.ix_(f, f)], modes[f], lam)

    def converged_modes(self, tolerance: float = 1e-3) -> int:
        """The fewest modes whose sum gives the static deflection of any point load anywhere to
        ``tolerance`` of the largest: the default ``n_modes`` of :func:`tblib.simulate`.

        The rule: with G(x, a) the exact static deflection at x under a unit load at a (the
        FE statics) and G_N = Σ_{n≤N} φ_n(x) φ_n(a) / (μ ω_n²) its modal sum, N is the smallest
        with max |G - G_N| ≤ ``tolerance`` · max |G| over every pair of mesh nodes. A run's
        deflection is its modal sum, and its dynamic part converges faster than the static
        one (the inertia of mode n falls as 1/ω_n⁴), so this converges the deflection of a run
        to about ``tolerance`` (``tests/test_default_modes.py``); the load effects add every
        mode of the mesh (:mod:`tblib.load_effects`). At least 3 modes, at most
        :attr:`max_modes`. Measured (100 elements): 6 modes on one span of 25 m, 14 on two, 20 on
        three spans of 20, 25 and 20 m.
        """
        tolerance = _checks.in_range("tolerance", tolerance, 1e-12, 1.0)
        cache = self.__dict__.setdefault("_converged_modes", {})
        if tolerance not in cache:
            lam, modes = self._eigen
            remainder = self._flexibility[0::2, 0::2].copy()
            limit = tolerance * np.abs(remainder).max()
            shapes = modes[0::2]
            count = lam.size
            for n in range(lam.size):
                remainder -= np.outer(shapes[:, n], shapes[:, n] / (self.modal_mass * lam[n]))
                if n + 1 >= 3 and np.abs(remainder).max() <= limit:
                    count = n + 1
                    break
            cache[tolerance] = count
        return cache[tolerance]

    def mesh_problem(self, n_modes: int) -> str | None:
        """Why the mesh is too coarse for the first ``n_modes`` modes, or None if it is fine.

        The rule: every element no longer than 1 / :data:`ELEMENTS_PER_WAVELENGTH` of the
        local wavelength of mode ``n_modes`` (frequency to about 1 %).
        """
        mesh = self._mesh
        omega = float(self.omegas(n_modes)[-1])
        wavelength = 2.0 * np.pi / (omega**2 * mesh.m / mesh.EI) ** 0.25
        worst = int(np.argmax(mesh.h / wavelength))
        if mesh.h[worst] <= wavelength[worst] / ELEMENTS_PER_WAVELENGTH:
            return None
        return (f"the mesh of {self.n_elements} elements is too coarse for mode {n_modes} "
                f"({omega / (2.0 * np.pi):.4g} Hz): its wavelength is {wavelength[worst]:.3g} m and an element "
                f"{mesh.h[worst]:.3g} m; the rule is at least {ELEMENTS_PER_WAVELENGTH} elements a wavelength "
                f"(frequency to about 1 %). Give more elements= or fewer modes")

    def _check_modes(self, n_modes: int) -> int:
        n_modes = _checks.positive_int("n_modes", n_modes)
        if n_modes > self.max_modes:
            raise ValueError(f"n_modes must be at most {self.max_modes} for this mesh of {self.n_elements} "
                             f"elements (its accurate modes), got {n_modes}: increase elements=")
        return n_modes

    def omegas(self, n_modes: int) -> np.ndarray:
        """Circular natural frequencies ω_n of the first ``n_modes`` modes, rad/s."""
        return np.sqrt(self._eigen[0][:self._check_modes(n_modes)])

    def frequencies(self, n_modes: int) -> np.ndarray:
        """Natural frequencies f_n = ω_n / 2π, Hz."""
        return self.omegas(n_modes) / (2.0 * np.pi)

    def modal_damping(self, n_modes: int) -> np.ndarray:
        """Damping ratio ζ_n of each of the first ``n_modes`` modes."""
        omega = self.omegas(n_modes)
        if self.rayleigh is None:
            return np.full(len(omega), self.damping)
        alpha, beta = self.rayleigh_coefficients
        return alpha / (2.0 * omega) + beta * omega / 2.0

    @property
    def rayleigh_coefficients(self) -> tuple[float, float]:
        """(α, β) of C = α M + β K (1/s, s): ζ = ``damping`` at both ``rayleigh`` frequencies;
        (0, 0) without Rayleigh damping."""
        if self.rayleigh is None:
            return 0.0, 0.0
        wa, wb = 2.0 * np.pi * np.asarray(self.rayleigh)
        return float(2.0 * self.damping * wa * wb / (wa + wb)), float(2.0 * self.damping / (wa + wb))

    @property
    def stiffness_damping(self) -> float:
        """β of C = α M + β K, s: the internal (stiffness-proportional) damping, which the load
        effects carry to the supports (:mod:`tblib.load_effects`). 0 without Rayleigh damping."""
        return self.rayleigh_coefficients[1]

    def _locate(self, x: np.ndarray):
        """Element index, local ξ ∈ [0, 1], element length of every point (clipped to the bridge)."""
        mesh = self._mesh
        e = np.clip(np.searchsorted(mesh.nodes, x, side="right") - 1, 0, len(mesh.h) - 1)
        h = mesh.h[e]
        return e, np.clip((x - mesh.nodes[e]) / h, 0.0, 1.0), h

    def _cubics(self, vectors: np.ndarray) -> np.ndarray:
        """Hermite interpolation of nodal vectors (n_dof, k) as cubics in ξ: (n_el, 4, k), Σ_p c_p ξ^p."""
        h = self._mesh.h[:, None]
        u1, t1, u2, t2 = vectors[0:-2:2], vectors[1:-2:2], vectors[2::2], vectors[3::2]
        return np.ascontiguousarray(np.stack([u1, h * t1, -3 * u1 - 2 * h * t1 + 3 * u2 - h * t2,
                                              2 * u1 + h * t1 - 2 * u2 + h * t2], axis=1))

    def _interpolate(self, table: np.ndarray, x, derivative: int = 0) -> np.ndarray:
        """Evaluate cubics (n_el, 4, k) of :meth:`_cubics` at ``x``: shape np.shape(x) + (k,)."""
        x = np.asarray(x, dtype=float)
        mesh = self._mesh
        out = _evaluate_cubics(x.ravel(), mesh.nodes, mesh.h, table, derivative)
        return out.reshape(x.shape + (table.shape[-1],))

    def mode_shapes(self, x, n_modes: int, derivative: int = 0) -> np.ndarray:
        """Mode shapes φ_n (or their x-derivatives) at positions ``x``, as ``Beam.mode_shapes``.

        Parameters
        ----------
        x : array_like
            Positions, m. Not windowed: a point off the bridge gets the value at the nearer end.
        n_modes : int
            Number of modes (at most :attr:`max_modes`).
        derivative : {0, 1, 2}
            φ, φ' (1/m) or φ'' (1/m², piecewise linear along each element).

        Returns
        -------
        ndarray, shape ``np.shape(x) + (n_modes,)``
        """
        if isinstance(derivative, bool) or derivative not in (0, 1, 2):
            raise ValueError(f"derivative must be 0, 1 or 2, got {derivative!r}")
        return self._interpolate(self._cubic_table(self._check_modes(n_modes)), _checks.finite_array("x", x),
                                 derivative)

    def _cubic_table(self, n_modes: int) -> np.ndarray:
        """(n_elements, 4, n_modes): the cubic coefficients of the first ``n_modes`` modes, cached."""
        tables = self.__dict__.setdefault("_cubic_tables", {})
        if n_modes not in tables:
            tables[n_modes] = np.ascontiguousarray(self._mass_moments[0][:, :, :n_modes])
        return tables[n_modes]

    # -- statics ----------------------------------------------------------------------------
    @functools.cached_property
    def _flexibility(self) -> np.ndarray:
        """K⁻¹ on the free DOFs, embedded in the full DOF set (zeros where rigidly restrained),
        from the band Cholesky factor of K."""
        import scipy.linalg

        mesh = self._mesh
        f = mesh.free
        flexibility = np.zeros_like(mesh.K)
        flexibility[np.ix_(f, f)] = scipy.linalg.cho_solve_banded((self._stiffness_factor, False), np.eye(int(f.sum())))
        return flexibility

    def _support_actions(self, displacement: np.ndarray, load: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Force and couple of every support on the beam (downward / θ-conjugate positive).

        ``displacement`` and ``load``: nodal vectors (n_dof, k). Rigid: (K_beam d - f) at the
        restrained DOF; elastic: -k d. Returns two arrays (n_supports, k).
        """
        import scipy.sparse

        mesh = self._mesh
        rows = np.stack([2 * mesh.support_nodes, 2 * mesh.support_nodes + 1], axis=1).ravel()
        residual = scipy.sparse.csr_array(mesh.K_beam[rows]) @ displacement - load[rows]
        force, couple = [], []
        for i, s in enumerate(self.supports):
            for out, row, k in ((force, 2 * i, s.stiffness), (couple, 2 * i + 1, s.rotational_stiffness)):
                out.append(residual[row] if math.isinf(k) else -k * displacement[rows[row]])
        return np.array(force), np.array(couple)

    @functools.cached_property
    def _reaction_lines(self) -> np.ndarray:
        """The influence lines of the upward support forces and the support couples, as cubics.

        A unit load at a enters as the nodal loads N(a); the support actions are linear in N(a),
        so row i of the matrix (actions per unit nodal load i) is the nodal vector to interpolate.
        Returns (n_el, 4, 2 n_supports): forces first, then couples.
        """
        identity = np.eye(self._mesh.K.shape[0])
        force, couple = self._support_actions(self._flexibility, identity)
        return self._cubics(np.concatenate([-force.T, couple.T], axis=1))

    def static_reactions(self, load_position, couples: bool = False):
        """Upward reaction (N) of every support under a unit downward load at ``load_position``.

        Exact (see the module notes). Shape ``np.shape(load_position) + (n_supports,)``. With
        ``couples`` also the couple (N·m, θ-conjugate: clockwise positive) each support puts on
        the beam (zero unless it restrains the rotation), as a second array.
        """
        both = self._interpolate(self._reaction_lines, self.check_position(load_position, "load_position"))
        n = len(self.supports)
        return (both[..., :n], both[..., n:]) if couples else both[..., :n]

    def static_effect(self, kind: str, load_position, x) -> np.ndarray:
        """Exact static ``kind`` at ``x`` under a unit downward point load at ``load_position``.

        ``kind``: "deflection" (m/N), "rotation" (rad/N), "moment" (N·m/N, sagging positive) or
        "shear" (N/N: V = dM/dx, the upward force on the part left of the cut). At a point load or
        a support the shear is the value just to its right (at x = length, just to the left).
        ``load_position`` and ``x`` broadcast.
        """
        check_effect(kind)
        load_position = self.check_position(load_position, "load_position")
        a, x = np.broadcast_arrays(load_position, self.check_position(x))
        if kind in ("deflection", "rotation"):
            d = 0 if kind == "deflection" else 1
            ea, xia, ha = self._locate(a)
            ex, xix, hx = self._locate(x)
            Na = _hermite(xia, ha, 0)
            Nx = _hermite(xix, hx, d)
            dofs_a = 2 * ea[..., None] + np.arange(4)
            dofs_x = 2 * ex[..., None] + np.arange(4)
            F = self._flexibility[dofs_x[..., :, None], dofs_a[..., None, :]]
            value = np.einsum("...i,...ij,...j->...", Nx, F, Na)
            same = ea == ex
            particular = _fixed_fixed(xix * hx, xia * ha, hx, self._mesh.EI[ex], d)
            return value + np.where(same, particular, 0.0)
        R, C = self.static_reactions(load_position, couples=True)  # at the loads only, then broadcast
        n = len(self.supports)
        R, C = np.broadcast_to(R, a.shape + (n,)), np.broadcast_to(C, a.shape + (n,))
        load = _left_of(a, x, self.length)
        return _equilibrium(kind, x, self.support_positions, self.length, R, C, -load, -load * (x - a))

    def static_deflection(self, force: float, load_position, x) -> np.ndarray:
        """Exact static deflection (m, downward) at ``x`` under a point ``force`` (N) at ``load_position``."""
        force = _checks.finite("force", force)
        a = self.check_position(load_position, "load_position")
        x = self.check_position(x, "x")
        return force * self.static_effect("deflection", a, x)

    # -- modal load effects ---------------------------------------------------------------
    @functools.cached_property
    def _modal_actions(self) -> tuple[np.ndarray, np.ndarray]:
        """Support force and couple (n_supports, n_all_modes) holding each mode against its inertia."""
        lam, modes = self._eigen
        import scipy.sparse

        return self._support_actions(modes, lam * (scipy.sparse.csr_array(self._mesh.M) @ modes))

    def modal_reactions(self, n_modes: int) -> np.ndarray:
        """Upward reaction (N) of every support in each mode: shape (n_supports, n_modes).

        The forces that hold the mode shape φ_n (unit modal coordinate) in equilibrium with its
        inertia load ω_n² m φ_n; they sum to ω_n² ∫ m φ_n dx.
        """
        return -self._modal_actions[0][:, :self._check_modes(n_modes)]

    @functools.cached_property
    def _mass_moments(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per-element polynomial coefficients of φ_n in ξ and the running ∫ m φ ds, ∫ m φ s ds at nodes."""
        mesh = self._mesh
        coeffs = self._cubics(self._eigen[1])      # (n_el, 4, n_modes): φ = Σ_p c_p ξ^p
        h, x0, m = mesh.h[:, None], mesh.nodes[:-1, None], mesh.m[:, None]
        p = np.arange(4)[:, None]
        whole0 = m * h * (coeffs / (p + 1)).sum(axis=1)
        whole1 = m * h * (coeffs * (x0[:, None] / (p + 1) + h[:, None] / (p + 2))).sum(axis=1)
        start = lambda w: np.concatenate([np.zeros((1, w.shape[1])), np.cumsum(w, axis=0)])[:-1]  # noqa: E731
        return coeffs, start(whole0), start(whole1)

    def _inertia_integrals(self, x: np.ndarray, n_modes: int) -> tuple[np.ndarray, np.ndarray]:
        """∫_0^x m φ_n ds and ∫_0^x m φ_n (x - s) ds, exact over the Hermite cubics."""
        coeffs, first0, first1 = self._mass_moments
        e, xi, h = self._locate(x)
        mesh = self._mesh
        c = np.moveaxis(coeffs[e, :, :n_modes], -2, 0)    # (4, …, n)
        xi, h = xi[..., None], h[..., None]
        x0, m = mesh.nodes[e][..., None], mesh.m[e][..., None]
        powers = np.stack([xi ** (p + 1) for p in range(4)])
        powers2 = np.stack([xi ** (p + 2) for p in range(4)])
        p = np.arange(4).reshape((4,) + (1,) * (c.ndim - 1))
        part0 = m * h * (c * powers / (p + 1)).sum(axis=0)
        part1 = m * h * (c * (x0 * powers / (p + 1) + h * powers2 / (p + 2))).sum(axis=0)
        I0 = first0[e, :n_modes] + part0
        J = first1[e, :n_modes] + part1
        return I0, x[..., None] * I0 - J

    def modal_effect(self, kind: str, x, n_modes: int) -> np.ndarray:
        """``kind`` (see :meth:`static_effect`) of each mode at ``x``: shape np.shape(x) + (n_modes,).

        Deflection and rotation interpolate the mode; moment and shear follow from the
        equilibrium of the mode with its inertia load ω_n² m φ_n and its support reactions.
        """
        check_effect(kind)
        n_modes = self._check_modes(n_modes)
        x = np.asarray(x, dtype=float)
        if kind in ("deflection", "rotation"):
            return self.mode_shapes(x, n_modes, 0 if kind == "deflection" else 1)
        lam = self._eigen[0][:n_modes]
        force, couple = self._modal_actions
        I0, I1 = self._inertia_integrals(x, n_modes)
        return _equilibrium(kind, x[..., None], self.support_positions, self.length, -force[:, :n_modes].T,
                            couple[:, :n_modes].T, -lam * I0, -lam * I1)

    def __repr__(self) -> str:
        spans = ", ".join(f"{s:g}" for s in self.spans)
        return (f"Bridge(length={self.length:g} m, spans=({spans}) m, {len(self.segments)} segment(s), "
                f"{len(self.supports)} supports, damping={self.damping:g}"
                f"{'' if self.rayleigh is None else f' (Rayleigh at {self.rayleigh[0]:g}, {self.rayleigh[1]:g} Hz)'}"
                f", {self.n_elements} elements; f1={self.frequencies(1)[0]:.4g} Hz)")


@compiled
def _evaluate_cubics(x, nodes, h, table, derivative):
    """φ (or φ', φ'') at every x from the per-element cubics φ = Σ_p c_p ξ^p, (n_points, n_modes).

    The element of each point by bisection, then Horner: one pass, no temporary arrays (the
    mode shapes under every wheel at every step are the one large evaluation of a run).
    Points off the bridge take the value at the nearer end.
    """
    n_el, _, n = table.shape
    out = np.empty((x.size, n))
    for i in range(x.size):
        xv = min(max(x[i], nodes[0]), nodes[-1])
        e = min(max(np.searchsorted(nodes, xv, side="right") - 1, 0), n_el - 1)
        he = h[e]
        xi = min(max((xv - nodes[e]) / he, 0.0), 1.0)
        for k in range(n):
            c0, c1, c2, c3 = table[e, 0, k], table[e, 1, k], table[e, 2, k], table[e, 3, k]
            if derivative == 0:
                out[i, k] = c0 + xi * (c1 + xi * (c2 + xi * c3))
            elif derivative == 1:
                out[i, k] = (c1 + xi * (2.0 * c2 + xi * 3.0 * c3)) / he
            else:
                out[i, k] = (2.0 * c2 + 6.0 * c3 * xi) / (he * he)
    return out


def _left_of(position: np.ndarray, x: np.ndarray, length: float) -> np.ndarray:
    """1.0 where ``position`` counts as left of the cut at x: ≤ x (right limit), or < x at the right end."""
    return np.where((position < x) | ((position == x) & (x < length)), 1.0, 0.0)


def _equilibrium(kind, x, supports, length, reactions, couples, load_force, load_moment):
    """Shear or moment at the cut x from the equilibrium of the part of the beam left of it.

    ``reactions``: upward support forces, ``couples``: their θ-conjugate couples on the beam,
    both of shape ``np.shape(x) + (n_supports,)`` or broadcastable to it (for the modes, x gets a
    trailing axis of 1 and the arrays are (n_modes, n_supports)). ``load_force``: the upward
    resultant of the loads left of the cut (minus the downward loads); ``load_moment``: their
    sagging moment about the cut. V = Σ_left R_k + load_force,
    M = Σ_left (C_k + R_k (x - x_k)) + load_moment.
    """
    cut = x[..., None]
    left = _left_of(supports, cut, length)
    if kind == "shear":
        return (left * reactions).sum(axis=-1) + load_force
    return (left * (couples + reactions * (cut - supports))).sum(axis=-1) + load_moment

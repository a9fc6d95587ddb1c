"""The bridge: a simply supported Euler–Bernoulli beam in modal coordinates (thesis §2.1).

The deflection is expanded in the sine modes of a simply supported span,

    u(x, t) = sum_n phi_n(x) q_n(t),   phi_n(x) = sin(n pi x / L),

with circular frequencies omega_n = (n pi / L)^2 sqrt(EI / m) (eq. 2-12) and modal mass m L / 2.
Displacements are positive downward (errata.md §1).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from . import _checks
from .bridge import _equilibrium, _left_of, check_effect


@dataclasses.dataclass(frozen=True)
class Beam:
    """A simply supported, uniform Euler–Bernoulli beam.

    Parameters
    ----------
    span : float
        Length L between the supports, m.
    E : float
        Elastic modulus, N/m².
    I : float
        Second moment of area, m⁴.
    mass : float
        Mass per unit length m, kg/m.
    damping : float, optional
        Modal damping ratio ζ applied to every mode, 0 ≤ ζ < 1 (the thesis uses 0).

    Examples
    --------
    >>> beam = Beam.skidtrask()
    >>> round(float(beam.frequencies(1)[0]), 3)
    2.728
    """

    span: float
    E: float
    I: float  # noqa: E741 - the thesis symbol
    mass: float
    damping: float = 0.0

    def __post_init__(self):
        for name in ("span", "E", "I", "mass"):
            object.__setattr__(self, name, _checks.positive(name, getattr(self, name)))
        object.__setattr__(self, "damping", _checks.in_range("damping", self.damping, 0.0, 1.0))
        # each input may be a float while a product of them overflows (or underflows) a float
        E, I, mass, span = (np.float64(getattr(self, name)) for name in ("E", "I", "mass", "span"))
        with np.errstate(over="ignore", under="ignore"):
            derived = {"EI": E * I, "EI / mass": E * I / mass, "mass × span": mass * span,
                       "omega_1": (np.pi / span) ** 2 * np.sqrt(E * I / mass)}
        for what, value in derived.items():
            if not (np.isfinite(value) and value > 0.0):
                raise ValueError(f"span = {self.span:g} m, E = {self.E:g} Pa, I = {self.I:g} m^4, mass = "
                                 f"{self.mass:g} kg/m give {what} = {value:g}: not a finite positive number; "
                                 f"check the units of the inputs")

    # -- constructors ---------------------------------------------------------------------
    @classmethod
    def skidtrask(cls, damping: float = 0.0) -> "Beam":
        """The Skidträsk Bridge of thesis Table 1: L = 36 m, E = 210 GPa, I = 0.41 m⁴, m = 17 t/m."""
        return cls(span=36.0, E=2.1e11, I=0.41, mass=17000.0, damping=damping)

    @classmethod
    def from_frequency(cls, span: float, f1: float, mass: float, damping: float = 0.0,
                       E: float = 2.1e11) -> "Beam":
        """A beam of given span, first natural frequency ``f1`` (Hz) and mass per length (kg/m).

        The bending stiffness EI is chosen to give ``f1``; E is only a label (210 GPa by
        default) and I follows from it.
        """
        span = _checks.positive("span", span)
        f1 = _checks.positive("f1", f1)
        mass = _checks.positive("mass", mass)
        E = _checks.positive("E", E)
        with np.errstate(over="ignore", under="ignore"):
            EI = np.float64(mass) * (2.0 * np.pi * np.float64(f1)) ** 2 * (np.float64(span) / np.pi) ** 4
        if not (np.isfinite(EI / E) and EI > 0.0):
            raise ValueError(f"span = {span:g} m, f1 = {f1:g} Hz, mass = {mass:g} kg/m need EI = {EI:g} N m^2 "
                             f"(I = {EI / E:g} m^4 for E = {E:g} Pa): not a finite positive number")
        return cls(span=span, E=E, I=float(EI / E), mass=mass, damping=damping)

    # -- modal properties -----------------------------------------------------------------
    @property
    def EI(self) -> float:
        """Bending stiffness, N·m²."""
        return self.E * self.I

    @property
    def modal_mass(self) -> float:
        """Modal mass of every sine mode, m L / 2 in kg."""
        return 0.5 * self.mass * self.span

    @property
    def total_mass(self) -> float:
        """Mass of the whole span, kg."""
        return self.mass * self.span

    def omegas(self, n_modes: int) -> np.ndarray:
        """Circular natural frequencies ω_n of the first ``n_modes`` modes, rad/s (eq. 2-12)."""
        n = np.arange(1, _mode_count(n_modes) + 1)
        return (n * np.pi / self.span) ** 2 * np.sqrt(self.EI / self.mass)

    def frequencies(self, n_modes: int) -> np.ndarray:
        """Natural frequencies f_n = ω_n / 2π of the first ``n_modes`` modes, Hz."""
        return self.omegas(n_modes) / (2.0 * np.pi)

    def wavenumbers(self, n_modes: int) -> np.ndarray:
        """n π / L for the first ``n_modes`` modes, 1/m."""
        return np.arange(1, _mode_count(n_modes) + 1) * np.pi / self.span

    def check_position(self, x, name: str = "x") -> np.ndarray:
        """Return ``x`` as an array, or raise ``ValueError`` if any point is off [0, L]."""
        x = _checks.finite_array(name, x)
        if np.any(x < 0.0) or np.any(x > self.span):
            raise ValueError(f"{name} must lie on the span [0, {self.span:g}] m, got {x!r}")
        return x

    def mode_shapes(self, x, n_modes: int, derivative: int = 0) -> np.ndarray:
        """Mode shapes φ_n (or their x-derivatives) at positions ``x``.

        Parameters
        ----------
        x : array_like
            Positions on the span, m (not windowed: callers outside [0, L] must window).
        n_modes : int
            Number of modes.
        derivative : {0, 1, 2}
            0: sin(k x); 1: k cos(k x); 2: -k² sin(k x), with k = n π / L.

        Returns
        -------
        ndarray, shape ``np.shape(x) + (n_modes,)``
        """
        k = self.wavenumbers(n_modes)
        if isinstance(derivative, bool) or derivative not in (0, 1, 2):
            raise ValueError(f"derivative must be 0, 1 or 2, got {derivative!r}")
        sines, cosines = _harmonics(_checks.finite_array("x", x) * (np.pi / self.span), len(k),
                                    cosines=derivative == 1)
        if derivative == 0:
            return sines
        if derivative == 1:
            return k * cosines
        return -(k**2) * sines

    def static_deflection(self, force: float, load_position, x) -> np.ndarray:
        """Exact static deflection (m, downward) at ``x`` under a point ``force`` (N).

        Euler–Bernoulli closed form (no modal truncation). ``load_position`` and ``x`` broadcast.
        For the load at mid-span and ``x = L/2`` this is F L³ / (48 EI).
        """
        force = _checks.finite("force", force)
        a = self.check_position(load_position, "load_position")
        x = self.check_position(x, "x")
        return force * self.static_effect("deflection", a, x)

    def static_midspan_deflection(self, force: float) -> float:
        """F L³ / (48 EI): the largest static deflection under a point force, m."""
        return _checks.finite("force", force) * self.span**3 / (48.0 * self.EI)

    # -- the bridge protocol (tblib.bridge.BridgeModel) ---------------------------------------
    @property
    def length(self) -> float:
        """Alias of :attr:`span`, m (what :class:`tblib.Bridge` calls it)."""
        return self.span

    @property
    def midspan_position(self) -> float:
        """L / 2, m."""
        return self.span / 2.0

    @property
    def support_positions(self) -> np.ndarray:
        """The two supports, 0 and L, m."""
        return np.array([0.0, self.span])

    @property
    def stiffness_damping(self) -> float:
        """0.0: the beam's damping is modal (the same ζ in every mode), none of it stiffness-proportional."""
        return 0.0

    def modal_damping(self, n_modes: int) -> np.ndarray:
        """ζ of each of the first ``n_modes`` modes: :attr:`damping` for every one."""
        return np.full(_checks.positive_int("n_modes", n_modes), self.damping)

    def static_reactions(self, load_position, couples: bool = False):
        """Upward support reactions (N) under a unit downward load at ``load_position``: (L - a)/L, a/L.

        With ``couples`` also the support couples, zero for pins, as a second array.
        """
        a = self.check_position(load_position, "load_position")[..., None]
        reactions = np.concatenate([1.0 - a / self.span, a / self.span], axis=-1)
        return (reactions, np.zeros_like(reactions)) if couples else reactions

    def static_effect(self, kind: str, load_position, x) -> np.ndarray:
        """Exact static ``kind`` at ``x`` under a unit downward point load at ``load_position``.

        ``kind``: "deflection" (m/N), "rotation" (rad/N, ∂u/∂x), "moment" (N·m/N, sagging
        positive) or "shear" (N/N, V = dM/dx: the upward force on the part left of the cut; at the
        load point the value just to its right). Closed forms of the simply supported beam.
        """
        check_effect(kind)
        a, x = np.broadcast_arrays(self.check_position(load_position, "load_position"), self.check_position(x))
        L, EI = self.span, self.EI
        b = L - a
        if kind == "deflection":
            left = b * x * (L**2 - b**2 - x**2) / (6.0 * EI * L)
            right = a * (L - x) * (L**2 - a**2 - (L - x) ** 2) / (6.0 * EI * L)
            return np.where(x <= a, left, right)
        if kind == "rotation":
            left = b * (L**2 - b**2 - 3.0 * x**2) / (6.0 * EI * L)
            right = -a * (L**2 - a**2 - 3.0 * (L - x) ** 2) / (6.0 * EI * L)
            return np.where(x <= a, left, right)
        load = _left_of(a, x, L)
        return _equilibrium(kind, x, self.support_positions, L, self.static_reactions(a), 0.0, -load,
                            -load * (x - a))

    def modal_effect(self, kind: str, x, n_modes: int) -> np.ndarray:
        """``kind`` of each sine mode at ``x``, shape np.shape(x) + (n_modes,).

        φ = sin kx; rotation φ'; moment -EI φ'' = EI k² sin kx; shear -EI φ''' = EI k³ cos kx.
        """
        check_effect(kind)
        k = self.wavenumbers(n_modes)
        kx = np.asarray(x, dtype=float)[..., None] * k
        if kind == "deflection":
            return np.sin(kx)
        if kind == "rotation":
            return k * np.cos(kx)
        if kind == "moment":
            return self.EI * k**2 * np.sin(kx)
        return self.EI * k**3 * np.cos(kx)

    def modal_reactions(self, n_modes: int) -> np.ndarray:
        """Upward support reactions (N) of each sine mode, (2, n_modes): EI k³ and -EI k³ cos(n π)."""
        k = self.wavenumbers(n_modes)
        n = np.arange(1, len(k) + 1)
        return np.stack([self.EI * k**3, -self.EI * k**3 * np.cos(n * np.pi)])

    def __repr__(self) -> str:
        return (f"Beam(span={self.span:g} m, E={self.E:.4g} Pa, I={self.I:.4g} m^4, "
                f"mass={self.mass:g} kg/m, damping={self.damping:g}; f1={self.frequencies(1)[0]:.4g} Hz)")


#: Most beam modes a function computes (a guard against a mistyped n_modes, not a physical limit).
MAX_MODES = 1_000_000


def _mode_count(n_modes) -> int:
    n_modes = _checks.positive_int("n_modes", n_modes)
    if n_modes > MAX_MODES:
        raise ValueError(f"n_modes must be at most {MAX_MODES}, got {n_modes}")
    return n_modes


def _harmonics(theta: np.ndarray, n: int, cosines: bool = True) -> tuple[np.ndarray, np.ndarray | None]:
    """sin(j θ) (and cos(j θ)) for j = 1 … n, on a new last axis.

    Chebyshev's recurrence sin((j+1)θ) = 2 cos θ sin(jθ) - sin((j-1)θ) needs two trigonometric
    evaluations per point instead of n; its rounding error grows only linearly in j.
    """
    s = np.empty((n,) + theta.shape)
    c = np.empty((n,) + theta.shape) if cosines else None
    s[0], cos_theta = np.sin(theta), np.cos(theta)
    twice_cos = 2.0 * cos_theta
    if n > 1:
        s[1] = twice_cos * s[0]
    for j in range(2, n):
        s[j] = twice_cos * s[j - 1] - s[j - 2]
    if cosines:
        c[0] = cos_theta
        if n > 1:
            c[1] = twice_cos * cos_theta - 1.0
        for j in range(2, n):
            c[j] = twice_cos * c[j - 1] - c[j - 2]
        c = np.moveaxis(c, 0, -1)
    return np.moveaxis(s, 0, -1), c

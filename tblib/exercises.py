r"""Answer checks for the exercises of the notebooks.

``check("08.3", value)`` compares a student's number for exercise 3 of notebook 08 with a
reference that tblib computes on the spot (nothing is stored), and says whether it is right,
close or wrong, and why. ``check_newmark(function)`` and ``check_mmm_mass_matrix(function)``
run a student's own Newmark-β loop or moving-mass matrix against tblib's and explain where
they differ.

>>> from tblib.exercises import check
>>> print(check("08.3", 78.6))  # doctest: +ELLIPSIS
08.3 right: 78.6 km/h, reference 78.56 km/h (right within 2 %, close within 10 %): ...
>>> check("08.3", 78.6 / 3.6).verdict
'wrong'
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import numpy as np

from . import _checks, analytic, models, solver
from .assembly import assemble
from .beam import Beam
from .bridge import Bridge, Support
from .carriage import Carriage
from .trains import HSLM_A
from .simulation import simulate
from .vehicle import UnknownNameError

#: The speed of the thesis, 100 km/h (erratum E17), m/s.
THESIS_SPEED = 27.78


@dataclasses.dataclass(frozen=True)
class CheckResult:
    """The verdict on one answer.

    Attributes
    ----------
    exercise : str
        "NN.k": notebook NN, exercise k.
    verdict : str
        "right", "close" or "wrong".
    value, reference : float or None
        The student's number and tblib's (None for the code checks).
    unit : str
    message : str
        Why: what the reference is, and the likely slip if the answer is wrong.
    """

    exercise: str
    verdict: str
    value: float | None
    reference: float | None
    unit: str
    message: str

    @property
    def right(self) -> bool:
        return self.verdict == "right"

    def __str__(self) -> str:
        if self.value is None:
            return f"{self.exercise} {self.verdict}: {self.message}"
        return (f"{self.exercise} {self.verdict}: {self.value:.4g} {self.unit}, reference "
                f"{self.reference:.4g} {self.unit} {self.message}")

    __repr__ = __str__


@dataclasses.dataclass(frozen=True)
class _Exercise:
    question: str
    unit: str
    reference: Callable[[], float]
    right: float  # relative tolerance for "right"
    close: float  # relative tolerance for "close"
    why: str


def _skidtrask() -> Beam:
    return Beam.skidtrask()


def _mark4() -> Carriage:
    return Carriage.mark4()


def _f1() -> float:
    return float(_skidtrask().frequencies(1)[0])


def _mmm_lowest_frequency_at_midspan(total_mass: float) -> float:
    """Lowest frequency (Hz) of the bridge with the MMM mass frozen at mid-span, 3 modes."""
    beam, car = _skidtrask(), _mark4()
    car = dataclasses.replace(car, Mc=car.Mc + total_mass - car.total_mass)
    t = np.array([beam.span / 2.0 / THESIS_SPEED])
    run = assemble(models.mmm(car), beam, THESIS_SPEED, t, n_modes=3)
    _, K, _ = run.damping_stiffness_load()
    M = run.mass()
    return float(np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M[0], K[0])).real)[0]) / (2 * np.pi))


def _notebook_15_section() -> dict:
    """The section of notebook 15's exercises (N/m², m⁴, kg/m)."""
    return {"E": 3.5e10, "I": 1.43, "mass": 15000.0}


def _f1_on_a_spring(stiffness: float) -> float:
    """f_1 (Hz) of notebook 15's reference span (20 m, 5 Hz, 15 t/m) with its right bearing a spring."""
    from .bridge_studies import continuous_bridge

    rigid = continuous_bridge(1, span=20.0, f1=5.0, mass=15000.0, damping=0.02)
    bearings = (rigid.supports[0], Support(rigid.length, stiffness=stiffness))
    return float(Bridge(rigid.segments, bearings, damping=rigid.damping).frequencies(1)[0])


def _tbdim_peak_mm(Mc: float) -> float:
    car = dataclasses.replace(_mark4(), Mc=Mc)
    return 1e3 * simulate(models.tbdim(car), _skidtrask(), speed=THESIS_SPEED, n_modes=5, dt=1e-3).max_midspan




EXERCISES: dict[str, _Exercise] = {
    "01.1": _Exercise("f_10 of the Skidträsk Bridge", "Hz",
                      lambda: float(_skidtrask().frequencies(10)[9]), 0.005, 0.05,
                      "f_n = n² f_1 (Beam.frequencies)"),
    "01.3": _Exercise("f_1 of Beam(span=36, E=2.1e11, I=0.82, mass=17000)", "Hz",
                      lambda: float(Beam(span=36.0, E=2.1e11, I=0.82, mass=17000.0).frequencies(1)[0]),
                      0.005, 0.05, "f_1 = (π/2L²) √(EI/m)"),
    "02.2": _Exercise("bogie pitch frequency with the lever arm d/2 (erratum E1)", "Hz",
                      lambda: math.sqrt(2 * 2 * _mark4().kp * (_mark4().d / 2) ** 2 / _mark4().Ib)
                      / (2 * math.pi), 0.01, 0.05,
                      "f = √(2 k_vp (d/2)² / I_b) / 2π with k_vp = 2 k_p"),
    "03.2": _Exercise("Ω/ω_1 for which Ω - Ω_1 = ω_1 at 100 km/h", "(ratio)",
                      lambda: 1.0 + math.pi * THESIS_SPEED / _skidtrask().span / (2 * math.pi * _f1()),
                      0.002, 0.02, "Ω = ω_1 + Ω_1, Ω_1 = πv/L"),
    "04.1": _Exercise("lowest frequency with a 100 t carriage (M = 121 t) at mid-span", "Hz",
                      lambda: _mmm_lowest_frequency_at_midspan(_mark4().total_mass + 100e3 - _mark4().Mc),
                      0.01, 0.05, "eigenvalues of tblib's M, K of the MMM, 3 modes, mass at L/2"),
    "05.1": _Exercise("tuned secondary stiffness k_s = M_c (2π f_1)² / 4", "N/m",
                      lambda: _mark4().Mc * (2 * math.pi * _f1()) ** 2 / 4.0, 0.01, 0.1,
                      "car body on 4 k_s tuned to f_1 (in N/m, not kN/m)"),
    "06.1": _Exercise("speed of the bogie resonance v = f_1 d", "km/h",
                      lambda: 3.6 * _f1() * _mark4().d, 0.03, 0.1,
                      "the rear bogie arrives one period of mode 1 after the front one"),
    "07.1": _Exercise("bogie bounce frequency with k_p = 20 MN/m", "Hz",
                      lambda: math.sqrt((2 * 2 * 20e6 + 2 * _mark4().ks) / _mark4().Mb) / (2 * math.pi),
                      0.01, 0.05, "√((2 k_vp + k_vs)/M_b)/2π, k_vp = 2 k_p, k_vs = 2 k_s"),
    "08.3": _Exercise("bogie resonance speed with d = 8 m", "km/h",
                      lambda: 3.6 * _f1() * 8.0, 0.02, 0.1, "v_1 = f_1 d"),
    "09.1": _Exercise("TBDIM peak mid-span deflection for M_c = 100 t at 100 km/h", "mm",
                      lambda: _tbdim_peak_mm(100e3), 0.01, 0.05,
                      "tblib.simulate of the TBDIM, 5 modes, dt = 1 ms"),
    "10.2": _Exercise("speed at which v/d equals the car-body bounce frequency", "km/h",
                      lambda: 3.6 * analytic.bounce(_mark4())[0] * _mark4().d,
                      0.02, 0.1, "v = f_b d, f_b = √(4 k_s/M_c)/2π (tblib.analytic.bounce)"),
    "10.3": _Exercise("bogie bounce frequency of the Table 2 carriage", "Hz",
                      lambda: math.sqrt((4 * _mark4().kp + 2 * _mark4().ks) / _mark4().Mb) / (2 * math.pi),
                      0.01, 0.05, "the bogie stands on 4 k_p (two wheelsets of 2 k_p) under 2 k_s"),
    "12.3": _Exercise("span that cancels the first resonance of HSLM-A4", "m",
                      lambda: 1.5 * HSLM_A["A4"].D, 0.02, 0.08,
                      "cos(π L/D) = 0 with L/D = 3/2 in the range 25 … 35 m"),
    "13.1": _Exercise("car-body bounce frequency with k_s = 6000 kN/m", "Hz",
                      lambda: analytic.bounce(dataclasses.replace(_mark4(), ks=6e6))[0], 0.02, 0.1,
                      "f_z = √(4 k_s/M_c)/2π on the secondary springs (tblib.analytic.bounce)"),
    "14.2": _Exercise("ζ_C,max = (M/μ) α / 2 at 100 km/h", "(ratio)",
                      lambda: (_mark4().total_mass / _skidtrask().modal_mass)
                      * THESIS_SPEED / (2 * _f1() * _skidtrask().span) / 2.0, 0.01, 0.05,
                      "M the carriage mass, μ = mL/2, α = v/(2 f_1 L)"),
    "15.1": _Exercise("f_1 clamped-clamped / f_1 simply supported, 20 m span", "(ratio)",
                      lambda: float(Bridge.fixed(20.0, **_notebook_15_section()).frequencies(1)[0]
                                    / Bridge.simply_supported(20.0, **_notebook_15_section())
                                    .frequencies(1)[0]), 0.005, 0.05,
                      "(β L / π)² with β L = 4.730 from cos β L cosh β L = 1"),
    "15.2": _Exercise("f_1 of the reference span on a right bearing of k = 1e8 N/m", "Hz",
                      lambda: _f1_on_a_spring(1e8), 0.01, 0.05,
                      "Bridge with Support(20.0, stiffness=1e8): spring and bending in series"),
    "15.3": _Exercise("f_1 of two continuous spans of 16 and 24 m", "Hz",
                      lambda: float(Bridge.continuous((16.0, 24.0), **_notebook_15_section())
                                    .frequencies(1)[0]), 0.01, 0.05,
                      "Bridge.continuous((16.0, 24.0), ...): between single spans of 24 and 16 m"),
}

#: Likely slips: (factor, explanation), tried when an answer is wrong.
_SLIPS = ((-1.0, "the sign is wrong"), (2.0, "a factor 2 too large"), (0.5, "a factor 2 too small"),
          (2 * math.pi, "a factor 2π too large: rad/s instead of Hz?"),
          (1 / (2 * math.pi), "a factor 2π too small: Hz instead of rad/s?"),
          (1 / 3.6, "a factor 3.6 too small: m/s instead of km/h?"),
          (3.6, "a factor 3.6 too large: km/h instead of m/s?"),
          (1e-3, "a factor 1000 too small: kN/m or t instead of N/m or kg?"),
          (1e3, "a factor 1000 too large: check the units"), (math.sqrt(2), "a factor √2 too large"),
          (1 / math.sqrt(2), "a factor √2 too small"))



def _weld_contact_force_variation_percent(length: float = 3.0) -> float:
    """Notebook 16, exercise 3: largest |F_j/P_j - 1| (%) of the TBDIM on Hertz contact springs
    (3 GN/m per wheelset) over a 1 mm cosine dip of ``length`` m at mid-span, 200 km/h, dt 0.1 ms,
    no lead-in, on the Skidträsk Bridge with 1 % damping and 5 modes."""
    from .track import dip

    vehicle = models.tbdim(_mark4(), contact_stiffness=3e9)
    res = simulate(vehicle, Beam.skidtrask(damping=0.01), 200 / 3.6, n_modes=5, dt=1e-4,
                   irregularity=dip(depth=1e-3, length=length, at=18.0), lead_in=0.0)
    return 100.0 * float(np.abs(res.contact_forces / res.vehicle.loads - 1.0).max())


EXERCISES["16.3"] = _Exercise("largest contact-force variation under a 1 mm, 3 m dip at 200 km/h", "%",
                              _weld_contact_force_variation_percent, 0.03, 0.1,
                              "TBDIM with contact_stiffness=3e9, dt = 0.1 ms, lead_in = 0, "
                              "max |F/P - 1| in per cent")

def _verdict(error: float, right: float, close: float) -> str:
    return "right" if error <= right else "close" if error <= close else "wrong"


def check(exercise: str, value) -> CheckResult:
    """Check a numerical answer to an exercise.

    Parameters
    ----------
    exercise : str
        "NN.k", notebook NN, exercise k, e.g. ``"08.3"``; ``EXERCISES`` lists those with a
        numerical answer.
    value : float
        The answer, a finite real number (an int, a float, a numpy scalar or a 0-d array; not
        a bool or a string), in the unit of ``EXERCISES[exercise].unit``.

    Returns
    -------
    CheckResult
        "right" within the exercise's ``right`` relative tolerance, "close" within ``close``,
        else "wrong", with the reference (computed now by tblib) and the likely slip.
    """
    known = ", ".join(EXERCISES)
    if not isinstance(exercise, str):
        raise _checks.ParameterTypeError(f'exercise must be a string "NN.k" (notebook NN, exercise k) such as '
                                         f'"08.3", one of {known}; got {type(exercise).__name__} {exercise!r}')
    if exercise not in EXERCISES:
        raise UnknownNameError(f"exercise must be one of {known}; got {exercise!r}")
    spec = EXERCISES[exercise]
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        value = value.item()  # a 0-d array, as numpy computations sometimes return
    try:
        value = _checks.finite("value", value)
    except _checks.ParameterTypeError:  # worded for a student: "78.6" or True looks like a number
        raise _checks.ParameterTypeError(f"value must be a number (the answer to {exercise}, in {spec.unit}); a "
                                         f"{type(value).__name__} is not one, got {value!r}") from None
    reference = float(spec.reference())
    error = abs(value / reference - 1.0)
    verdict = _verdict(error, spec.right, spec.close)
    tolerance = f"(right within {spec.right * 100:.3g} %, close within {spec.close * 100:.3g} %)"
    message = f"{tolerance}: {spec.question}; {spec.why}"
    if verdict == "wrong":
        slips = [text for factor, text in _SLIPS if abs(value / (factor * reference) - 1.0) <= spec.close]
        message += (f". Off by {(value / reference - 1) * 100:+.1f} %" if not slips else f". Likely {slips[0]}")
    elif verdict == "close":
        message += f". Off by {(value / reference - 1) * 100:+.2f} %: round less, or keep more modes/digits"
    return CheckResult(exercise, verdict, value, reference, spec.unit, message)


# --- write it yourself: a Newmark-β loop (notebook 03) ----------------------------------------

@dataclasses.dataclass(frozen=True)
class _ConstantSystem:
    """M ẍ + C ẋ + K x = f(t) with constant matrices: the protocol of :func:`tblib.solver.newmark`."""

    t: np.ndarray
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    f: np.ndarray

    @property
    def size(self) -> int:
        return self.M.shape[0]

    def matrices(self, steps: slice = slice(None)):
        f = self.f[steps]
        m = len(f)
        return (np.broadcast_to(self.M, (m,) + self.M.shape), np.broadcast_to(self.C, (m,) + self.C.shape),
                np.broadcast_to(self.K, (m,) + self.K.shape), f)


def _newmark_reference(m, c, k, f, dt, beta=0.25, gamma=0.5) -> np.ndarray:
    t = dt * np.arange(len(f))
    system = _ConstantSystem(t, np.array([[m]]), np.array([[c]]), np.array([[k]]), np.asarray(f)[:, None])
    return solver.newmark(system, beta=beta, gamma=gamma).x[:, 0]


def _newmark_case():
    """The car body of the MSDMM on its suspension (M_c on 4 k_s, 4 c_s), hit by a step load and
    shaken at 1.5 Hz: 400 steps of 10 ms."""
    car = _mark4()
    m, k, c, dt = car.Mc, 4 * car.ks, 4 * car.cs, 0.01
    t = dt * np.arange(400)
    f = car.Mc * 9.81 * (0.1 + 0.05 * np.sin(2 * np.pi * 1.5 * t))
    return m, c, k, f, dt


def _compare(x, reference, tolerance=1e-6):
    scale = np.max(np.abs(reference))
    return np.max(np.abs(x - reference)) <= tolerance * scale


def check_newmark(step_function) -> CheckResult:
    """Run a student's Newmark-β loop for one DOF against :func:`tblib.solver.newmark`.

    Parameters
    ----------
    step_function : callable
        ``step_function(m, c, k, f, dt)`` with mass m (kg), damping c (N·s/m), stiffness k (N/m),
        the load f (N) at t_n = n dt (array of n_t values) and the step dt (s); it starts from
        rest (x = ẋ = 0, ẍ_0 from equilibrium) and returns the displacements x_n (m), n_t values,
        with average acceleration (β = 1/4, γ = 1/2).

    Returns
    -------
    CheckResult
        "right" if every step agrees to 1e-6 of the peak; otherwise the likely slip (a sign,
        a factor, a step late or early, other β/γ, ẍ_0 = 0) or the first step that differs.
    """
    m, c, k, f, dt = _newmark_case()
    reference = _newmark_reference(m, c, k, f, dt)
    name = "03.4"
    x = _students_answer(name, lambda: np.asarray(step_function(m, c, k, f.copy(), dt), dtype=float).reshape(-1),
                         reference.shape, lambda got: f"return one displacement per load value: "
                                                      f"{reference.shape[0]} values, got {got[0]}")
    if isinstance(x, CheckResult):
        return x
    if _compare(x, reference):
        return CheckResult(name, "right", None, None, "",
                           f"all {len(x)} steps agree with tblib.solver.newmark to 1e-6 of the peak")
    slips = [(-reference, "the sign is wrong: with everything positive downward, x follows +f"),
             (_newmark_reference(m, c, k, np.r_[f[0], f[:-1]], dt),
              "off by one step in the load: the step to t_{n+1} must use f[n+1], not f[n]"),
             (np.r_[0.0, reference[:-1]], "one step late: x[0] is the rest state, x[1] the first step"),
             (np.r_[reference[1:], np.nan], "one step early: return x[0] = 0 (rest) first, then x[1] …"),
             (_newmark_reference(m, c, k, f, dt, beta=1 / 6), "this is β = 1/6 (linear acceleration); "
                                                               "average acceleration is β = 1/4"),
             (_newmark_reference(m, c, k, np.r_[0.0, f[1:]], dt),
              "ẍ_0 is taken as 0: start from equilibrium, ẍ_0 = (f_0 - c ẋ_0 - k x_0)/m")]
    for candidate, explanation in slips:
        ok = np.isfinite(candidate)
        if _compare(x[ok], candidate[ok]):
            return CheckResult(name, "wrong", None, None, "", explanation)
    factor = float(x @ reference / (reference @ reference))
    if abs(factor - 1.0) > 1e-3 and _compare(x, factor * reference):
        return CheckResult(name, "wrong", None, None, "", f"right shape, wrong size: x is {factor:.4g} times "
                                                          "tblib's (a constant a_0 … a_7 or dt² slip?)")
    first = int(np.argmax(np.abs(x - reference) > 1e-6 * np.max(np.abs(reference))))
    return CheckResult(name, "wrong", None, None, "",
                       f"first differs at step {first} (t = {first * dt:.2f} s): {x[first]:.6g} m against "
                       f"{reference[first]:.6g} m; check the predictor and the update of ẋ and ẍ there")


def _students_answer(name: str, compute, shape: tuple, wrong_shape):
    """The array the student's code returns, or the "wrong" verdict when it raises or returns
    another shape (``wrong_shape(got)`` says what was expected)."""
    try:
        answer = compute()
    except Exception as error:  # the student's code: report whatever it raised
        return CheckResult(name, "wrong", None, None, "", f"your function raised {error!r}")
    if answer.shape != shape:
        return CheckResult(name, "wrong", None, None, "", wrong_shape(answer.shape))
    return answer


# --- write it yourself: the mass matrix of the moving-mass model (notebook 04) -----------------

def _mmm_times(beam: Beam, speed: float) -> np.ndarray:
    crossing = beam.span / speed
    return np.array([0.1, 0.3, 0.5, 0.77, 1.2]) * crossing  # the last one after the exit


def check_mmm_mass_matrix(mass_matrix_function, n_modes: int = 3) -> CheckResult:
    """Compare a student's MMM mass matrix M(t) with tblib's assembly.

    Parameters
    ----------
    mass_matrix_function : callable
        ``mass_matrix_function(t, beam, car, speed, n_modes)`` returning the (n_modes, n_modes)
        mass matrix (kg) of the beam rows of the moving-mass model at time t (s) for the
        Skidträsk Bridge and the Mark 4 carriage at 100 km/h; the mass enters at t = 0.
    n_modes : int
        Number of modes to check with.

    Returns
    -------
    CheckResult
        "right" if it matches :meth:`tblib.assembly.System.mass` to 1e-9 (relative) at five
        times, one of them after the mass has left; otherwise what part differs.
    """
    beam, car, speed, name = _skidtrask(), _mark4(), THESIS_SPEED, "04.4"
    times = _mmm_times(beam, speed)
    reference = assemble(models.mmm(car), beam, speed, times, n_modes).mass()
    mu = beam.modal_mass
    student = _students_answer(name, lambda: np.array([np.asarray(mass_matrix_function(t, beam, car, speed, n_modes),
                                                                  dtype=float) for t in times]),
                               reference.shape, lambda got: f"return an ({n_modes}, {n_modes}) matrix; got shape "
                                                            f"{got[1:]}")
    if isinstance(student, CheckResult):
        return student

    def same(a, b):
        return np.allclose(a, b, rtol=1e-9, atol=1e-9 * mu)

    if same(student, reference):
        return CheckResult(name, "right", None, None, "",
                           f"M(t) = μ I + M ψψᵀ agrees with tblib's assembly at {len(times)} times")
    identity = mu * np.eye(n_modes)
    moving = reference - identity
    on_span = [same(s, r) for s, r in zip(student[:-1], reference[:-1])]
    diagnoses = [
        (reference / mu, "you divided by μ = mL/2: that is the thesis's eq. 2-11 form; tblib's M is in kg"),
        (moving, "the beam's own modal mass μ I = (mL/2) I is missing"),
        (identity + moving * 9.81, "the moving part has a factor g: use the mass M, not the weight Mg"),
        (identity + moving * car.Mc / car.total_mass, "use the whole carriage mass M = M_c + 2M_b + 4M_a, "
                                                     "not the car body's M_c"),
        (identity + moving * 2.0, "the moving part is twice too large"),
    ]
    for candidate, explanation in diagnoses:
        if same(student, candidate):
            return CheckResult(name, "wrong", None, None, "", explanation)
    if all(on_span) and not same(student[-1], reference[-1]):
        return CheckResult(name, "wrong", None, None, "",
                           "right while the mass is on the span, wrong after it has left: window the mode "
                           "shapes, ψ = ε φ(vt) with ε = 0 off the span (erratum E11)")
    first = int(np.argmin(on_span + [False]))
    return CheckResult(name, "wrong", None, None, "",
                       f"differs at t = {times[first]:.3f} s (mass at x = {speed * times[first]:.2f} m): "
                       f"largest entry error {np.max(np.abs(student[first] - reference[first])):.4g} kg; "
                       "M(t) = μ I + M ψ ψᵀ with ψ_n = sin(nπ vt/L)")

"""Bad input fails early with a clear ValueError / TypeError / KeyError that names the parameter."""

import dataclasses

import numpy as np
import pytest

import tblib
from tblib import Body, Spring, Vehicle, Wheel

SPEED = 27.78
NAN, INF = float("nan"), float("inf")


@pytest.fixture(scope="module")
def mcfm_result(beam, car):
    return tblib.simulate(tblib.models.mcfm(car), beam, speed=SPEED, dt=0.01)


# -- beam --------------------------------------------------------------------------------------------
BEAM = dict(span=36.0, E=2.1e11, I=0.41, mass=17000.0)


@pytest.mark.parametrize("name", ["span", "E", "I", "mass"])
@pytest.mark.parametrize("value", [0.0, -1.0, NAN, INF, -INF])
def test_beam_non_positive_or_non_finite(name, value):
    with pytest.raises(ValueError, match=name):
        tblib.Beam(**{**BEAM, name: value})


@pytest.mark.parametrize("name", ["span", "E", "I", "mass"])
@pytest.mark.parametrize("value", ["36", None, True, [36.0]])
def test_beam_non_numeric(name, value):
    with pytest.raises(TypeError, match=name):
        tblib.Beam(**{**BEAM, name: value})


@pytest.mark.parametrize("damping", [-0.01, 1.0, 1.5, NAN, INF])
def test_beam_damping_outside_0_1(damping):
    with pytest.raises(ValueError, match="damping"):
        tblib.Beam(**BEAM, damping=damping)
    with pytest.raises(ValueError, match="damping"):
        tblib.Beam.skidtrask(damping=damping)


@pytest.mark.parametrize("damping", [0.0, 0.02, 0.999])
def test_beam_damping_inside_0_1_is_accepted(damping):
    assert tblib.Beam(**BEAM, damping=damping).damping == damping


@pytest.mark.parametrize("name, kwargs", [
    ("span", dict(span=0.0, f1=2.7, mass=17000.0)),
    ("f1", dict(span=36.0, f1=-2.7, mass=17000.0)),
    ("mass", dict(span=36.0, f1=2.7, mass=NAN)),
    ("damping", dict(span=36.0, f1=2.7, mass=17000.0, damping=1.0)),
])
def test_beam_from_frequency(name, kwargs):
    with pytest.raises(ValueError, match=name):
        tblib.Beam.from_frequency(**kwargs)


@pytest.mark.parametrize("n_modes, error", [(0, ValueError), (-1, ValueError), (2.5, TypeError),
                                            ("5", TypeError), (5.0, TypeError), (True, TypeError)])
def test_beam_n_modes(beam, n_modes, error):
    with pytest.raises(error, match="n_modes"):
        beam.frequencies(n_modes)


# -- simulate -------------------------------------------------------------------------------------------
@pytest.mark.parametrize("speed", [0.0, -27.78, NAN, INF])
def test_simulate_bad_speed(beam, car, speed):
    with pytest.raises(ValueError, match="speed"):
        tblib.simulate(tblib.models.mcfm(car), beam, speed=speed)


def test_simulate_non_numeric_speed(beam, car):
    with pytest.raises(TypeError, match="speed"):
        tblib.simulate(tblib.models.mcfm(car), beam, speed="27.78")


@pytest.mark.parametrize("dt", [0.0, -1e-3, NAN, INF])
def test_simulate_bad_dt(beam, car, dt):
    with pytest.raises(ValueError, match="dt"):
        tblib.simulate(tblib.models.mcfm(car), beam, speed=SPEED, dt=dt)


@pytest.mark.parametrize("dt", [1.296, 2.0, 100.0])  # the MCFM run lasts L/v = 1.2959 s
def test_simulate_dt_longer_than_the_run(beam, car, dt):
    with pytest.raises(ValueError, match="dt must be smaller than the run"):
        tblib.simulate(tblib.models.mcfm(car), beam, speed=SPEED, dt=dt)


def test_simulate_dt_longer_than_t_end(beam, car):
    with pytest.raises(ValueError, match="dt"):
        tblib.simulate(tblib.models.mcfm(car), beam, speed=SPEED, dt=0.1, t_end=0.05)


def test_simulate_too_many_steps(beam, car):
    with pytest.raises(ValueError, match="increase dt"):
        tblib.simulate(tblib.models.mcfm(car), beam, speed=SPEED, dt=1e-8)


@pytest.mark.parametrize("t_end", [0.0, -1.0, NAN])
def test_simulate_bad_t_end(beam, car, t_end):
    with pytest.raises(ValueError, match="t_end"):
        tblib.simulate(tblib.models.mcfm(car), beam, speed=SPEED, t_end=t_end)


@pytest.mark.parametrize("n_modes, error", [(0, ValueError), (-1, ValueError), (2.5, TypeError),
                                            ("5", TypeError)])  # None: the default rule
def test_simulate_bad_n_modes(beam, car, n_modes, error):
    with pytest.raises(error, match="n_modes"):
        tblib.simulate(tblib.models.mcfm(car), beam, speed=SPEED, n_modes=n_modes)


def test_simulate_accepts_numpy_integers_and_floats(beam, car):
    res = tblib.simulate(tblib.models.mcfm(car), beam, speed=np.float64(SPEED), n_modes=np.int64(3),
                         dt=np.float32(0.01))
    assert res.n_modes == 3 and isinstance(res.n_modes, int)


@pytest.mark.parametrize("vehicle", ["tbdim", None, 1.0])
def test_simulate_with_a_non_vehicle(beam, vehicle):
    with pytest.raises(TypeError, match="vehicle"):
        tblib.simulate(vehicle, beam, speed=SPEED)


def test_simulate_with_a_carriage_instead_of_a_vehicle(beam, car):
    with pytest.raises(TypeError, match="vehicle must be a tblib Vehicle"):
        tblib.simulate(car, beam, speed=SPEED)


def test_simulate_with_a_non_beam(car):
    with pytest.raises(TypeError, match="beam"):
        tblib.simulate(tblib.models.mcfm(car), 36.0, speed=SPEED)


@pytest.mark.parametrize("convective", ["yes", 1, None])
def test_simulate_convective_must_be_bool(beam, car, convective):
    with pytest.raises(TypeError, match="convective"):
        tblib.simulate(tblib.models.mcfm(car), beam, speed=SPEED, convective=convective)


# -- result queries -------------------------------------------------------------------------------------
@pytest.mark.parametrize("x", [-0.1, 36.01, [1.0, 40.0], [-1e-9], NAN, INF])
def test_position_outside_the_span(mcfm_result, x):
    for query in (mcfm_result.deflection, mcfm_result.velocity, mcfm_result.acceleration):
        with pytest.raises(ValueError, match="x"):
            query(x)


def test_position_outside_the_span_message(mcfm_result):
    with pytest.raises(ValueError, match=r"x must lie on the span \[0, 36\] m"):
        mcfm_result.deflection(40.0)


def test_unknown_dof(beam, car):
    res = tblib.simulate(tblib.models.msdmm(car), beam, speed=SPEED, dt=0.01)
    with pytest.raises(KeyError, match="'alpha'.*allowed names: z"):
        res.dof("alpha")


def test_unknown_spring(beam, car):
    res = tblib.simulate(tblib.models.tbdim(car), beam, speed=SPEED, dt=0.01)
    with pytest.raises(KeyError, match="secondary front"):
        res.spring("suspension")


# -- carriage and models -----------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["Mc", "Ic", "Mb", "Ib", "Ma", "kp", "ks", "l"])
@pytest.mark.parametrize("value", [-1.0, 0.0, NAN])
def test_carriage_must_be_positive(car, name, value):
    with pytest.raises(ValueError, match=name):
        dataclasses.replace(car, **{name: value})


@pytest.mark.parametrize("name", ["cp", "cs", "d"])
def test_carriage_may_be_zero_but_not_negative(car, name):
    assert getattr(dataclasses.replace(car, **{name: 0.0}), name) == 0.0
    with pytest.raises(ValueError, match=name):
        dataclasses.replace(car, **{name: -1.0})


def test_carriage_non_numeric(car):
    with pytest.raises(TypeError, match="Mc"):
        dataclasses.replace(car, Mc="42110")


@pytest.mark.parametrize("build", list(tblib.models.BUILDERS.values()))
def test_models_need_a_carriage(build):
    with pytest.raises(TypeError, match="car"):
        build({"Mc": 42110.0})


def test_mhfm_parameters(car):
    with pytest.raises(ValueError, match="frequency"):
        tblib.models.mhfm(car, frequency=-1.0)
    with pytest.raises(ValueError, match="amplitude"):
        tblib.models.mhfm(car, amplitude=NAN)


@pytest.mark.parametrize("kwargs, name", [
    (dict(mass=0.0, stiffness=1e6), "mass"),
    (dict(mass=1e3, stiffness=0.0), "stiffness"),
    (dict(mass=1e3, stiffness=1e6, damping=-1.0), "damping"),
    (dict(mass=1e3, stiffness=1e6, unsprung_mass=-1.0), "unsprung_mass"),
])
def test_sprung_mass_parameters(kwargs, name):
    with pytest.raises(ValueError, match=name):
        tblib.models.sprung_mass(**kwargs)


# -- vehicle parts ------------------------------------------------------------------------------------------
def test_spring_attached_to_an_unknown_part():
    with pytest.raises(ValueError, match=r"unknown part 'bogie'.*known parts: \['body', 'wheel'\]"):
        Vehicle("v", wheels=(Wheel("wheel", 0.0, load=1e4),), bodies=(Body("body", 1e3, heave="z"),),
                springs=(Spring("s", 1e6, 0.0, upper="bogie", lower="wheel"),))


def test_spring_attached_to_an_unknown_point_of_a_body():
    with pytest.raises(ValueError, match="unknown part 'car'"):
        Vehicle("v", wheels=(Wheel("wheel", 0.0, load=1e4),), bodies=(Body("body", 1e3, heave="z"),),
                springs=(Spring("s", 1e6, 0.0, upper=("car", 0.0), lower="wheel"),))


def test_wheel_cannot_be_the_upper_point():
    with pytest.raises(ValueError, match="lower point"):
        Vehicle("v", wheels=(Wheel("wheel", 0.0, load=1e4),), bodies=(Body("body", 1e3, heave="z"),),
                springs=(Spring("s", 1e6, 0.0, upper="wheel", lower="body"),))


def test_vehicle_needs_a_wheel_and_unique_names():
    with pytest.raises(ValueError, match="at least one wheel"):
        Vehicle("v", wheels=())
    with pytest.raises(ValueError, match="unique"):
        Vehicle("v", wheels=(Wheel("a", 0.0, load=1.0), Wheel("a", 1.0, load=1.0)))
    with pytest.raises(ValueError, match="DOF names must be unique"):
        Vehicle("v", wheels=(Wheel("a", 0.0, load=1.0),),
                bodies=(Body("b1", 1.0, heave="z"), Body("b2", 1.0, heave="z")))


@pytest.mark.parametrize("kwargs, name", [
    (dict(position=-1.0), "position"),
    (dict(unsprung_mass=-1.0), "unsprung_mass"),
    (dict(load=NAN), "load"),
    (dict(frequency=-1.0), "frequency"),
])
def test_wheel_parameters(kwargs, name):
    with pytest.raises(ValueError, match=f"axle {name}"):
        Wheel("axle", **{**dict(position=0.0, load=1e4), **kwargs})


def test_body_parameters():
    with pytest.raises(ValueError, match="car body mass"):
        Body("car body", -1.0, heave="z")
    with pytest.raises(ValueError, match="both inertia and pitch"):
        Body("car body", 1.0, heave="z", inertia=1.0)
    with pytest.raises(ValueError, match="car body inertia"):
        Body("car body", 1.0, heave="z", inertia=0.0, pitch="alpha")


def test_spring_parameters():
    with pytest.raises(ValueError, match="s stiffness"):
        Spring("s", 0.0, 0.0, upper="a", lower="b")
    with pytest.raises(ValueError, match="s damping"):
        Spring("s", 1.0, -1.0, upper="a", lower="b")


# -- a wrong type is also a ValueError ----------------------------------------------------------------
@pytest.mark.parametrize("call, pattern", [
    (lambda beam, car: tblib.simulate(tblib.models.mcfm(car), beam, speed=SPEED, n_modes=2.5),
     "n_modes must be a positive integer, got float"),
    (lambda beam, car: tblib.simulate(tblib.models.mcfm(car), beam, speed="27"), "speed must be a real number"),
    (lambda beam, car: tblib.simulate(car, beam, speed=SPEED), "vehicle must be a tblib Vehicle"),
    (lambda beam, car: beam.frequencies(2.5), "n_modes must be a positive integer"),
    (lambda beam, car: tblib.studies.speed_sweep(tblib.models.mcfm(car), "beam", [20.0]), "beam must be a tblib.Beam"),
    (lambda beam, car: tblib.studies.speed_sweep(tblib.models.mcfm(car), beam, ["fast"]),
     "speeds must be a number or an array of numbers"),
], ids=["n_modes 2.5", "speed str", "car as vehicle", "frequencies 2.5", "sweep beam str", "sweep speeds str"])
def test_wrong_types_raise_an_error_that_is_both_type_and_value_error(beam, car, call, pattern):
    """``except ValueError`` catches every bad input, and so does ``except TypeError`` a bad type."""
    with pytest.raises(ValueError, match=pattern) as caught:
        call(beam, car)
    assert isinstance(caught.value, TypeError) and isinstance(caught.value, tblib.ParameterTypeError)


def test_position_that_is_not_a_number_names_x(mcfm_result):
    with pytest.raises(ValueError, match="x must be a number"):
        mcfm_result.deflection("a")


# -- speed sweeps refuse what simulate refuses -----------------------------------------------------------
@pytest.mark.parametrize("vehicle", ["hslm", "tbdim"])
def test_sweep_dt_longer_than_the_run(beam, car, vehicle):
    train = tblib.trains.hslm("A1") if vehicle == "hslm" else tblib.models.tbdim(car)
    with pytest.raises(ValueError, match="dt must be smaller than the shortest run"):
        tblib.studies.speed_sweep(train, beam, [20.0, 80.0], dt=100.0)


@pytest.mark.parametrize("vehicle", ["hslm", "tbdim"])
def test_sweep_too_many_steps(beam, car, vehicle):
    """A mistyped dt fails at once with advice, instead of filling the memory."""
    train = tblib.trains.hslm("A1") if vehicle == "hslm" else tblib.models.tbdim(car)
    with pytest.raises(ValueError, match="increase dt to at least"):
        tblib.studies.speed_sweep(train, beam, [20.0, 80.0], dt=1e-8)


# -- issue 8: every bad input a clear error naming the parameter -------------------------------------
WHEEL = Wheel("w", 0.0, load=1e4)
BODY = Body("body", 1e3, heave="z", position=0.0, inertia=1e3, pitch="alpha")


def _vehicle(*springs, bodies=(BODY,)):
    return Vehicle("v", wheels=(WHEEL,), bodies=bodies, springs=springs)


def _mcfm():
    return tblib.models.mcfm(tblib.Carriage.mark4())


def _force_sweep():
    return tblib.studies.speed_sweep(_mcfm(), tblib.Beam.skidtrask(), [20.0])


BAD_INPUT = [  # (id, call, error, pattern of the message)
    # vehicles as data
    ("wheels=None", lambda: Vehicle("v", wheels=None), TypeError, r"wheels must be a list or tuple of tblib\.Wheel"),
    ("wheels=Wheel", lambda: Vehicle("v", wheels=WHEEL), TypeError, r"wheels must be a list or tuple of tblib\.Wheel"),
    ("wheels=['a']", lambda: Vehicle("v", wheels=["a"]), TypeError, r"wheels\[0\] is str 'a'"),
    ("wheels={}", lambda: Vehicle("v", wheels={"w": WHEEL}), TypeError, r"wheels must be a list or tuple"),
    ("bodies=[wheel]", lambda: Vehicle("v", wheels=(WHEEL,), bodies=(WHEEL,)), TypeError, r"bodies\[0\] is Wheel"),
    ("springs=spring", lambda: _vehicle(Spring("s", 1e6, 0.0, upper="body", lower="w")).__class__(
        "v", wheels=(WHEEL,), bodies=(BODY,), springs=Spring("s", 1e6, 0.0, upper="body", lower="w")),
     TypeError, r"springs must be a list or tuple of tblib\.Spring"),
    ("vehicle name None", lambda: Vehicle(None, wheels=(WHEEL,)), TypeError, r"Vehicle name must be a string"),
    ("upper=None", lambda: Spring("s", 1e6, 0.0, upper=None, lower="w"), TypeError,
     r"spring 's': upper must be a part's name or a \(name, position\) pair"),
    ("upper=('body',)", lambda: Spring("s", 1e6, 0.0, upper=("body",), lower="w"), TypeError,
     r"spring 's': upper must be a part's name or a \(name, position\) pair"),
    ("upper=42", lambda: Spring("s", 1e6, 0.0, upper=42, lower="w"), TypeError,
     r"spring 's': upper must be a part's name"),
    ("lower=('body', 'x')", lambda: Spring("s", 1e6, 0.0, upper="w", lower=("body", "x")), TypeError,
     r"spring 's': lower position on 'body' must be a real number"),
    ("lower=('body', nan)", lambda: Spring("s", 1e6, 0.0, upper="w", lower=("body", NAN)), ValueError,
     r"spring 's': lower position on 'body' must be finite"),
    ("upper=''", lambda: Spring("s", 1e6, 0.0, upper="", lower="w"), ValueError, r"upper must be a non-empty string"),
    ("upper == lower", lambda: Spring("s", 1e6, 0.0, upper="body", lower="body"), ValueError,
     r"spring 's' joins 'body' to itself"),
    ("two points of one body", lambda: Spring("s", 1e6, 0.0, upper=("body", 0.0), lower=("body", 2.0)), ValueError,
     r"spring 's' joins 'body' to itself"),
    ("spring name 3", lambda: Spring(3, 1e6, 0.0, upper="body", lower="w"), TypeError, r"Spring name must be a string"),
    ("spring stiffness True", lambda: Spring("s", True, 0.0, upper="body", lower="w"), TypeError,
     r"s stiffness must be a real number"),
    ("duplicate spring names", lambda: _vehicle(Spring("s", 1e6, 0.0, upper=("body", 0.0), lower="w"),
                                                Spring("s", 1e6, 0.0, upper=("body", 1.0), lower="w")),
     ValueError, r"spring names must be unique, got \['s', 's'\]"),
    ("parallel springs", lambda: _vehicle(Spring("a", 1e6, 0.0, upper="body", lower="w"),
                                          Spring("b", 2e6, 0.0, upper=("body", 0.0), lower="w")),
     ValueError, r"springs 'a' and 'b' join the same two points"),
    ("parallel springs, reversed", lambda: _vehicle(
        Spring("a", 1e6, 0.0, upper="body", lower="w"), Spring("ab", 1e6, 0.0, upper="body", lower="top"),
        Spring("ba", 1e6, 0.0, upper="top", lower="body"), bodies=(BODY, Body("top", 1e3, heave="z_top"))),
     ValueError, r"springs 'ab' and 'ba' join the same two points"),
    ("heave=None", lambda: Body("b", 1e3, heave=None), TypeError, r"b heave \(the name of its vertical DOF\) must be "
                                                                  r"a string"),
    ("heave=''", lambda: Body("b", 1e3, heave=""), ValueError, r"b heave .* must be a non-empty string"),
    ("pitch=3", lambda: Body("b", 1e3, heave="z", inertia=1.0, pitch=3), TypeError, r"b pitch .* must be a string"),
    ("body name None", lambda: Body(None, 1e3, heave="z"), TypeError, r"Body name must be a string"),
    ("wheel name None", lambda: Wheel(None, 0.0, load=1e4), TypeError, r"Wheel name must be a string"),
    ("wheel load True", lambda: Wheel("w", 0.0, load=True), TypeError, r"w load must be a real number"),
    ("wheel load 1e4j", lambda: Wheel("w", 0.0, load=1e4j), TypeError, r"w load must be a real number"),
    ("wheel position np.bool_", lambda: Wheel("w", np.bool_(True), load=1.0), TypeError,
     r"w position must be a real number"),
    # beams whose derived quantities overflow
    ("EI overflows", lambda: tblib.Beam(36.0, 1e300, 1e300, 17000.0), ValueError, r"give EI = inf"),
    ("EI underflows", lambda: tblib.Beam(36.0, 1e-300, 1e-300, 17000.0), ValueError, r"give EI = 0"),
    ("EI / m overflows", lambda: tblib.Beam(36.0, 2.1e11, 0.41, 1e-320), ValueError, r"give EI / mass = inf"),
    ("omega_1 overflows", lambda: tblib.Beam(1e-200, 2.1e11, 0.41, 17000.0), ValueError, r"give omega_1 = inf"),
    ("from_frequency overflows", lambda: tblib.Beam.from_frequency(1e100, 1e100, 1e5), ValueError,
     r"need EI = inf"),
    ("n_modes 10**30", lambda: tblib.Beam.skidtrask().frequencies(10**30), ValueError,
     r"n_modes must be at most 1000000"),
    ("derivative=True", lambda: tblib.Beam.skidtrask().mode_shapes(1.0, 3, derivative=True), ValueError,
     r"derivative must be 0, 1 or 2, got True"),
    # simulate: overflowing step counts
    ("dt=1e-310", lambda: tblib.simulate(_mcfm(), tblib.Beam.skidtrask(), SPEED, dt=1e-310), ValueError,
     r"dt = 1e-310 s needs inf steps"),
    ("speed=5e-324", lambda: tblib.simulate(_mcfm(), tblib.Beam.skidtrask(), 5e-324), ValueError,
     r"speed = 4.94066e-324 m/s is too small: the crossing would take inf s"),
    ("t_end=1e308", lambda: tblib.simulate(_mcfm(), tblib.Beam.skidtrask(), SPEED, t_end=1e308), ValueError,
     r"t_end must be at most 86400 s"),
    ("speed=1e-300", lambda: tblib.simulate(_mcfm(), tblib.Beam.skidtrask(), 1e-300), ValueError,
     r"speed = 1e-300 m/s is too small: the crossing would take 3\.6e\+301 s"),
    ("n_modes=100000", lambda: tblib.simulate(_mcfm(), tblib.Beam.skidtrask(), SPEED, n_modes=100000), ValueError,
     r"numbers each \(n_modes = 100000 with 1 wheel\(s\).*or hold fewer numbers a step \(fewer modes"),
    ("n_modes=10**30", lambda: tblib.simulate(_mcfm(), tblib.Beam.skidtrask(), SPEED, n_modes=10**30), ValueError,
     r"n_modes must be at most 1000000"),
    ("convective=np.int64(1)", lambda: tblib.simulate(_mcfm(), tblib.Beam.skidtrask(), SPEED,
                                                       convective=np.int64(1)),
     TypeError, r"convective must be True or False"),
    # trains and Eurocode values
    ("mark4_rake car str", lambda: tblib.trains.mark4_rake(2, car="mark4"), TypeError,
     r"car must be a tblib\.Carriage"),
    ("mark4_rake n True", lambda: tblib.trains.mark4_rake(True), TypeError, r"n must be a positive integer"),
    ("frequency limit of a str", lambda: tblib.eurocode.acceleration_frequency_limit("beam"), TypeError,
     r"beam must be a tblib\.Beam"),
    ("modes_up_to of a str", lambda: tblib.eurocode.modes_up_to("beam", 30.0), TypeError, r"beam must be a tblib\.Beam"),
    ("damping of a list", lambda: tblib.eurocode.damping(["steel"], 15.0), ValueError, r"unknown bridge kind \['steel'\]"),
    ("track None", lambda: tblib.eurocode.deck_acceleration_limit(None), ValueError, r"unknown track None"),
    ("comfort_level str", lambda: tblib.eurocode.comfort_level("1.0"), TypeError,
     r"acceleration must be a real number, got str"),
    ("comfort_level complex", lambda: tblib.eurocode.comfort_level(1 + 1j), TypeError,
     r"acceleration must be a real number, got complex"),
    ("comfort_level bool", lambda: tblib.eurocode.comfort_level(True), TypeError,
     r"acceleration must be a real number, got bool"),
    # studies
    ("carriage_study None", lambda: tblib.studies.carriage_study(None, [1.0]), TypeError,
     r"parameter must be a string, got NoneType"),
    ("carriage_study []", lambda: tblib.studies.carriage_study("Mc", []), ValueError,
     r"values must hold at least one value"),
    ("carriage_study model None", lambda: tblib.studies.carriage_study("Mc", [4e4], model=None), ValueError,
     r"unknown model None"),
    ("carriage_study relative 'yes'", lambda: tblib.studies.carriage_study("Mc", [1.0], relative="yes"), TypeError,
     r"relative must be True or False"),
    ("compare_models 'MCFM'", lambda: tblib.studies.compare_models("MCFM"), TypeError,
     r"names must be a list or tuple of model names .* got str 'MCFM'"),
    ("compare_models []", lambda: tblib.studies.compare_models([]), ValueError, r"names must not be empty"),
    ("compare_models [1]", lambda: tblib.studies.compare_models([1]), TypeError, r"names\[0\] is int 1"),
    ("speed_study []", lambda: tblib.studies.speed_study(_mcfm(), []), ValueError,
     r"speeds must hold at least one value"),
    ("speed_sweep convective 'yes'", lambda: tblib.studies.speed_sweep(_mcfm(), tblib.Beam.skidtrask(), [20.0],
                                                                       convective="yes"),
     TypeError, r"convective must be True or False, got str 'yes'"),
    ("speed_sweep n_modes True", lambda: tblib.studies.speed_sweep(_mcfm(), tblib.Beam.skidtrask(), [20.0],
                                                                   n_modes=True),
     TypeError, r"n_modes must be a positive integer, got bool"),
    ("frequency_limit below f1", lambda: tblib.studies.speed_sweep(
        tblib.trains.hslm("A1"), tblib.Beam.from_frequency(15.0, 6.0, 2e4), [108.0], frequency_limit=5.0),
     ValueError, r"frequency_limit must be at least f1 = 6 Hz"),
    # plots
    ("draw_sweep {}", lambda: tblib.plots.draw_sweep({}), TypeError, r"sweeps must be a non-empty dict"),
    ("draw_sweep list", lambda: tblib.plots.draw_sweep([_force_sweep()]), TypeError, r"sweeps must be a non-empty dict"),
    ("draw_sweep {'a': 1}", lambda: tblib.plots.draw_sweep({"a": 1.0}), TypeError,
     r"sweeps\['a'\] must be a tblib\.studies\.SpeedSweep"),
    ("draw_sweep envelope 'no'", lambda: tblib.plots.draw_sweep({"a": _force_sweep()}, envelope="no"), TypeError,
     r"envelope must be True or False"),
    ("draw_sweep quantity None", lambda: tblib.plots.draw_sweep({"a": _force_sweep()}, None), ValueError,
     r"unknown quantity None"),
]


@pytest.mark.parametrize("call, error, pattern", [case[1:] for case in BAD_INPUT], ids=[case[0] for case in BAD_INPUT])
def test_bad_input_gives_a_clear_error(call, error, pattern):
    with pytest.raises(error, match=pattern):
        call()
    if error is TypeError:  # every bad type is also a ValueError (tblib.ParameterTypeError)
        with pytest.raises(tblib.ParameterTypeError, match=pattern):
            call()


def test_numpy_scalars_and_lists_are_accepted():
    spring = Spring("s", np.float64(1e6), np.int64(0), upper=["body", np.float64(0.0)], lower="w")
    assert spring.upper == ("body", 0.0)
    vehicle = Vehicle("v", wheels=[WHEEL], bodies=iter([BODY]), springs=[spring])
    assert vehicle.wheels == (WHEEL,) and vehicle.bodies == (BODY,)
    assert tblib.eurocode.comfort_level(np.float32(1.2)) == "good"


# -- issue 8 §2: wrong or silent results ------------------------------------------------------------------
def test_deflection_takes_positions_of_any_shape(beam, car):
    res = tblib.simulate(tblib.models.mcfm(car), beam, speed=SPEED, n_modes=2, dt=0.01)
    x = np.array([[3.0, 9.0, 18.0], [20.0, 27.0, 36.0]])
    for query in (res.deflection, res.velocity, res.acceleration):
        grid = query(x)
        assert grid.shape == (len(res.t), 2, 3)
        flat = query(x.ravel())
        assert np.array_equal(grid.reshape(len(res.t), 6), flat)
        # the same sums in another order (BLAS): rel 1e-13
        assert np.allclose(grid[:, 1, 0], query(20.0), rtol=1e-13, atol=0.0)
    # against the sum over the modes by hand
    n = np.arange(1, 3)
    by_hand = np.einsum("tn,abn->tab", res.q, np.sin(n * np.pi * x[..., None] / beam.span))
    assert np.allclose(res.deflection(x), by_hand, rtol=1e-12, atol=1e-18)
    assert res.deflection(18.0).shape == res.t.shape


def test_speed_sweep_keeps_every_mode_of_the_band_by_default():
    """A 60 m span (f1 1.15 Hz): the 30 Hz band holds 5 modes; 3 (the old default) are 7 % low."""
    beam = tblib.Beam.from_frequency(span=60.0, f1=1.15, mass=2e4, damping=0.01)
    train, speeds = tblib.trains.hslm("A1"), [200 / 3.6]
    sweep = tblib.studies.speed_sweep(train, beam, speeds, dt=2e-3)
    assert sweep.n_modes == tblib.eurocode.modes_up_to(beam, sweep.frequency_limit) == 5
    with pytest.warns(tblib.TruncationWarning, match=r"n_modes = 3 keeps modes up to 10\.3 Hz, but the deck-"
                                                     r"acceleration band up to 30 Hz holds 5"):
        three = tblib.studies.speed_sweep(train, beam, speeds, n_modes=3, dt=2e-3)
    assert three.max_acceleration[0] < 0.95 * sweep.max_acceleration[0]


def test_speed_sweep_warns_when_n_modes_is_below_the_band():
    beam = tblib.Beam.from_frequency(span=15.0, f1=6.0, mass=2e4, damping=0.01)
    with pytest.warns(tblib.TruncationWarning, match=r"n_modes = 2 .* band up to 54 Hz holds 3"):
        tblib.studies.speed_sweep(tblib.trains.hslm("A1"), beam, [108.0], n_modes=2)
    # a band that the modes cover: no warning (pytest turns warnings into errors)
    narrow = tblib.studies.speed_sweep(tblib.trains.hslm("A1"), beam, [108.0], n_modes=2, frequency_limit=24.0)
    assert narrow.n_modes == 2 and narrow.max_acceleration[0] > 0


def test_simulate_warns_when_t_end_stops_before_the_crossing(beam, car):
    with pytest.warns(tblib.TruncationWarning, match=r"t_end = 1 s stops the run before the last axle leaves the "
                                                     r"span at 1\.29"):
        res = tblib.simulate(tblib.models.mcfm(car), beam, speed=SPEED, t_end=1.0)
    assert res.t[-1] == pytest.approx(1.0)


# -- issue 8 §3: vehicles that crashed or hung -------------------------------------------------------------
def _unloaded(load):
    return Vehicle("unloaded", wheels=(Wheel("w", 0.0, load=load),))


@pytest.mark.parametrize("load", [0.0, -1e5])
def test_daf_of_a_vehicle_that_does_not_press_down_is_refused(beam, load):
    res = tblib.simulate(_unloaded(load), beam, speed=SPEED, dt=0.01)
    assert "DAF undefined (no downward load)" in repr(res)
    with pytest.raises(ValueError, match=r"the DAF needs a vehicle that presses the beam down .* total load of"):
        res.daf
    sweep = tblib.studies.speed_sweep(_unloaded(load), beam, [20.0, 30.0])
    with pytest.raises(ValueError, match=r"the DAF needs a vehicle that presses the beam down"):
        sweep.daf


def test_draw_vehicle_lays_out_a_loop_of_springs():
    """Bodies joined in a loop (a on b, b on c, c on a) once made draw_vehicle run for ever."""
    import matplotlib.pyplot as plt

    bodies = tuple(Body(name, 1e3, heave=f"z_{name}") for name in "abc")
    springs = (Spring("ground", 1e6, 0.0, upper="a", lower="w"), Spring("ab", 1e6, 0.0, upper="a", lower="b"),
               Spring("bc", 1e6, 0.0, upper="b", lower="c"), Spring("ca", 1e6, 0.0, upper="c", lower="a"))
    vehicle = Vehicle("loop", wheels=(WHEEL,), bodies=bodies, springs=springs)
    assert sorted(tblib.plots._levels(vehicle).values()) == [0, 1, 2, 3]
    fig, ax = plt.subplots()
    tblib.plots.draw_vehicle(ax, vehicle)
    plt.close(fig)


def test_draw_vehicle_draws_a_coupled_rake(car):
    import matplotlib.pyplot as plt

    rake = tblib.trains.mark4_rake(3, car, coupler_stiffness=1e6, coupler_damping=1e3)
    levels = tblib.plots._levels(rake)
    assert all(levels[f"car body_{k}"] > levels[f"front bogie_{k}"] == 1 for k in (1, 2, 3))
    fig, ax = plt.subplots()
    tblib.plots.draw_vehicle(ax, rake)
    plt.close(fig)


# -- the command line --------------------------------------------------------------------------------------
@pytest.mark.parametrize("arguments, pattern", [
    (["--dpi", "0"], r"--dpi must lie in 10 … 1200, got 0"),
    (["--dpi", "100000"], r"--dpi must lie in 10 … 1200, got 100000"),
    (["--out", "FILE"], r"--out must name a folder, but .*a_file is a file"),
])
def test_cli_refuses_bad_options(tmp_path, capsys, arguments, pattern):
    import re

    from tblib.__main__ import main

    (tmp_path / "a_file").write_text("")
    arguments = [str(tmp_path / "a_file") if a == "FILE" else a for a in arguments]
    with pytest.raises(SystemExit, match="2"):
        main(["figures", "--out", str(tmp_path), "--only", "2-1", *arguments])
    assert re.search(pattern, capsys.readouterr().err)


def test_cli_refuses_a_folder_inside_a_file(tmp_path, capsys):
    from tblib.__main__ import main

    (tmp_path / "a_file").write_text("")
    assert main(["figures", "--out", str(tmp_path / "a_file" / "sub"), "--only", "2-1"]) == 2
    assert "cannot make the folder --out" in capsys.readouterr().err


# -- a hostile user's sweep beyond issue 8 ------------------------------------------------------------------
HOSTILE = [  # (id, call, error, pattern)
    ("speed 10**400", lambda: tblib.simulate(_mcfm(), tblib.Beam.skidtrask(), 10**400), ValueError,
     r"speed must be finite, got an integer beyond the float range"),
    ("span 10**400", lambda: tblib.Beam(10**400, 1.0, 1.0, 1.0), ValueError, r"span must be finite, got an integer"),
    ("harmonic load overflows", lambda: tblib.models.mhfm(tblib.Carriage.mark4(), amplitude=1e308), ValueError,
     r"axle: the largest load P \(1 \+ \|A\|\) must be finite"),
    ("hslm_variant 10**9 coaches", lambda: tblib.trains.hslm_variant("A1", 10**9), ValueError,
     r"n_coaches must be at most 1000"),
    ("mark4_rake 10**6 cars", lambda: tblib.trains.mark4_rake(10**6), ValueError, r"n must be at most 100 carriages"),
    ("peak_table of a list", lambda: tblib.studies.peak_table([1.0]), TypeError, r"runs must be a dict of tblib Results"),
    ("peak_table of floats", lambda: tblib.studies.peak_table({"a": 1.0}), TypeError,
     r"runs\['a'\] must be a tblib Result"),
    ("resonance orders 'abc'", lambda: _force_sweep().resonance_speeds(18.0, orders="abc"), TypeError,
     r"orders must be a number or an array of numbers"),
    ("resonance orders 0", lambda: _force_sweep().resonance_speeds(18.0, orders=(0, 1)), ValueError,
     r"orders must be positive"),
    ("series quantity None", lambda: tblib.plots.series(tblib.simulate(_mcfm(), tblib.Beam.skidtrask(), SPEED,
                                                                       dt=0.01), None),
     TypeError, r"quantity must be a string"),
    ("shifted suffix 1", lambda: _mcfm().shifted(1.0, 1), TypeError, r"suffix must be a string"),
    ("shifted offset nan", lambda: _mcfm().shifted(NAN, "_2"), ValueError, r"offset must be finite"),
    ("combine [1]", lambda: tblib.vehicle.combine("train", [1]), TypeError, r"parts\[0\] is int 1"),
    ("combine []", lambda: tblib.vehicle.combine("train", []), ValueError, r"parts must not be empty"),
    ("wheel_loads 'a'", lambda: _mcfm().wheel_loads("a"), TypeError, r"t must be a number or an array"),
    ("moving_force t None", lambda: tblib.analytic.moving_force(None, 18.0, tblib.Beam.skidtrask(), force=1e5,
                                                               speed=SPEED),
     TypeError, r"t must be a number or an array of numbers, got None"),
    ("draw_sweep limits list", lambda: tblib.plots.draw_sweep({"a": _force_sweep()}, limits=[3.5]), TypeError,
     r"limits must be a dict of label → value"),
]


@pytest.mark.parametrize("call, error, pattern", [case[1:] for case in HOSTILE], ids=[case[0] for case in HOSTILE])
def test_hostile_input_gives_a_clear_error(call, error, pattern):
    with pytest.raises(error, match=pattern):
        call()

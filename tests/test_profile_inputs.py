"""Hostile inputs to the rail profiles (tblib.track) and the time step that must resolve them
(tblib.irregularity.check_profile_resolution)."""

import numpy as np
import pytest

import tblib
from tblib import irregularity, track
from tblib._checks import DiscretisationWarning, ParameterTypeError

SPEED = 27.78


# -- 1. the shortest wavelength and the time step ----------------------------------------------
@pytest.mark.parametrize("profile, shortest", [
    (track.harmonic(1e-3, 12.0), 12.0),
    (track.dip(2e-3, 3.0, at=18.0), 3.0),
    (track.random_profile("FRA4", 200.0, seed=3, wavelengths=(0.5, 80.0)), 0.5),
    (track.Profile([0.0, 0.4, 1.0, 1.5, 2.5], [0.0, 1e-3, 0.0, -1e-3, 0.0]), 0.8),  # 2 × the closest pair
    (2.5 * track.dip(2e-3, 3.0, at=18.0), 3.0),
    (track.harmonic(1e-3, 7.0) * 0.5, 7.0),
    # periodic: the wrap from x[-1] = 2.8 to x[0] + period = 3.0 is the closest pair
    (track.Profile([0.0, 1.0, 2.0, 2.8], [0.0, 1e-3, 0.0, -1e-3], period=3.0), 0.4),
])
def test_every_profile_knows_its_shortest_wavelength(profile, shortest):
    assert profile.shortest_wavelength == pytest.approx(shortest, rel=1e-12)


def test_a_time_step_that_aliases_the_profile_is_refused():
    """λ = 13.9 mm at 27.78 m/s passes in 0.5 ms: dt = 1 ms is half a step per wavelength."""
    prof = track.harmonic(1e-3, 0.0139)
    with pytest.raises(ValueError, match=r"dt = 0.001 s aliases the profile.*0.5 steps.*"
                                         r"largest allowed dt is λ_min / \(2 v\) = 0.00025 s.*"
                                         r"shortest wavelength is at least 2 v dt = 0.0556 m"):
        irregularity.check_profile_resolution(prof, SPEED, 1e-3)


def test_a_coarse_time_step_warns_with_the_rule():
    prof = track.harmonic(1e-3, 0.0139)
    with pytest.warns(DiscretisationWarning, match=r"dt = 0.0001 s resolves the profile poorly.*5 steps.*"
                                                   r"at least 10 steps per shortest wavelength: "
                                                   r"dt <= λ_min / \(10 v\) = 5e-05 s"):
        irregularity.check_profile_resolution(prof, SPEED, 1e-4)


def test_ten_steps_per_wavelength_pass_silently():
    """At exactly λ_min / (10 v), as computed by the user, and for a smooth track (warnings
    are errors in this suite)."""
    prof = track.dip(1e-3, 0.5, at=18.0)
    irregularity.check_profile_resolution(prof, 50.0, 0.5 / (10 * 50.0))
    irregularity.check_profile_resolution(None, SPEED, 1.0)


@pytest.mark.parametrize("args, error, message", [
    ((np.zeros(10), SPEED, 1e-3), ParameterTypeError, r"profile must be a tblib.track.Profile"),
    ((track.harmonic(1e-3, 12.0), "27", 1e-3), ParameterTypeError, r"speed must be a real number"),
    ((track.harmonic(1e-3, 12.0), SPEED, 0.0), ValueError, r"dt must be positive"),
])
def test_check_profile_resolution_checks_its_arguments(args, error, message):
    with pytest.raises(error, match=message):
        irregularity.check_profile_resolution(*args)


def test_simulate_refuses_a_time_step_that_aliases_the_profile(beam, car):
    """Unchecked, this run gives a 12 m mid-span deflection (5.456 mm at dt = 1e-5 s)."""
    with pytest.raises(ValueError, match=r"dt = 0.001 s aliases the profile"):
        tblib.simulate(tblib.models.tbdim(car), beam, SPEED, dt=1e-3, irregularity=track.harmonic(1e-3, 0.0139),
                       lead_in=0.0)


def test_simulate_warns_about_a_coarse_time_step(beam, car):
    with pytest.warns(DiscretisationWarning, match=r"at least 10 steps per shortest wavelength"):
        tblib.simulate(tblib.models.tbdim(car), beam, SPEED, dt=1e-3, irregularity=track.harmonic(1e-4, 0.1),
                       lead_in=0.0)


# -- 2. and 3. wavenumbers, wavelengths and amplitudes in range --------------------------------
@pytest.mark.parametrize("wavenumber", [1e-200, 1e-4, 1e4, [1.0, 1e300]])
def test_psd_refuses_wavenumbers_outside_its_range(wavenumber):
    with pytest.raises(ValueError, match=r"wavenumber must lie in \[0.0006283, 6283\] rad/m"):
        track.psd("FRA4", wavenumber)


@pytest.mark.parametrize("kind", list(track.SPECTRA))
def test_psd_is_finite_and_positive_over_its_whole_range(kind):
    omega = np.array([2 * np.pi / track.MAX_WAVELENGTH, 1.0, 2 * np.pi / track.MIN_WAVELENGTH])
    values = track.psd(kind, omega)
    assert np.all(np.isfinite(values)) and np.all(values > 0.0)


def test_band_variance_refuses_a_band_outside_the_range():
    """Unchecked, quad over 1 nm … 1000 km returned 7.8e-26 m² (the true integral diverges)."""
    with pytest.raises(ValueError, match=r"wavelengths\[0\] \(shortest wavelength\) must lie in \[0.001, 10000\] m"):
        track.band_variance("FRA4", (1e-9, 1e9))
    with pytest.raises(ValueError, match=r"wavelengths\[1\] \(longest wavelength\) must lie in"):
        track.band_variance("FRA4", (1.0, 1e5))


@pytest.mark.parametrize("call, message", [
    (lambda: track.harmonic(1e-3, 1e-300), r"wavelength must lie in \[0.001, 10000\] m"),
    (lambda: track.harmonic(1e-3, 1e300), r"wavelength must lie in \[0.001, 10000\] m"),
    (lambda: track.dip(1e-3, 1e-9, at=0.0), r"length must lie in \[0.001, 10000\] m"),
    (lambda: track.harmonic(1e308, 1e-3), r"amplitude must keep \|r\| <= 1 m"),
    (lambda: track.dip(-2.0, 3.0, at=0.0), r"depth must keep \|r\| <= 1 m"),
    (lambda: 1e308 * track.harmonic(1.0, 1e-3), r"factor must keep \|r\| <= 1 m.*1e\+308 × the profile's max"),
    (lambda: track.Profile([0, 1, 2, 3], [0.0, 3.0, -2.0, 0.0]), r"r must keep \|r\| <= 1 m.*max \|r\| = 3 m"),
])
def test_wavelengths_and_amplitudes_out_of_range_are_refused(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_the_extreme_profiles_in_range_are_finite():
    """At MIN_WAVELENGTH and MAX_AMPLITUDE r'' = 4e7 1/m; before, 1e-300 m overflowed."""
    x = np.linspace(0.0, 1e-3, 7)
    for prof in (track.harmonic(track.MAX_AMPLITUDE, track.MIN_WAVELENGTH),
                 track.dip(track.MAX_AMPLITUDE, track.MIN_WAVELENGTH, at=5e-4),
                 track.harmonic(track.MAX_AMPLITUDE, track.MAX_WAVELENGTH)):
        assert all(np.all(np.isfinite(values)) for values in prof.at(x))


# -- 4. the seed -------------------------------------------------------------------------------
@pytest.mark.parametrize("seed, error, message", [
    (-1, ValueError, r"seed must be a non-negative integer \(>= 0\), got -1"),
    (np.int64(-3), ValueError, r"seed must be a non-negative integer"),
    (1.5, ParameterTypeError, r"seed must be None, a non-negative integer, a numpy.random.SeedSequence or a "
                              r"numpy.random.Generator, got float 1.5"),
    ("abc", ParameterTypeError, r"seed must be None.*got str 'abc'"),
    (True, ParameterTypeError, r"seed must be None.*got bool True"),
    ([1, 2], ParameterTypeError, r"seed must be None.*got list"),
])
def test_bad_seeds_are_refused(seed, error, message):
    with pytest.raises(error, match=message):
        track.random_profile("FRA4", 100.0, seed=seed)


def test_good_seeds_are_taken():
    same = [track.random_profile("FRA4", 100.0, seed=seed).r
            for seed in (7, np.int64(7), np.random.SeedSequence(7), np.random.default_rng(7))]
    for r in same[1:]:
        np.testing.assert_array_equal(r, same[0])
    assert track.random_profile("FRA4", 100.0, seed=None).r.shape == same[0].shape


# -- 5. the size of a random profile -----------------------------------------------------------
@pytest.mark.parametrize("length, wavelengths, message", [
    (1e9, (1.0, 80.0), r"length = 1e\+09 m with wavelengths\[0\] = 1 m needs 6.4e\+10 samples.*"
                       r"MAX_PROFILE_SAMPLES = 16777216.*largest length is 262144 m"),
    (1000.0, (1e-3, 80.0), r"length = 1000 m with wavelengths\[0\] = 0.001 m.*largest length is 262.144 m"),
    (100.0, (1e-6, 80.0), r"wavelengths\[0\] \(shortest wavelength\) must lie in \[0.001, 10000\] m"),
])
def test_a_random_profile_too_large_for_memory_is_refused(length, wavelengths, message):
    with pytest.raises(ValueError, match=message):
        track.random_profile("FRA4", length, seed=1, wavelengths=wavelengths)


# -- 6. the samples of a Profile ---------------------------------------------------------------
X4 = [0.0, 1.0, 2.0, 3.0]


@pytest.mark.parametrize("x, r, error, message", [
    (np.zeros((2, 4)) + np.arange(4), np.zeros((2, 4)), ValueError, r"x must be a 1-D array of samples, got an "
                                                                    r"array of shape \(2, 4\)"),
    (X4, np.zeros((4, 1)), ValueError, r"r must be a 1-D array of samples.*\(4, 1\)"),
    (5.0, 0.0, ValueError, r"x must be a 1-D array of samples.*shape \(\)"),
    (X4, np.array([0, 1j, 0, 0]), ParameterTypeError, r"r must be a number or an array of numbers \(real"),
    (np.array(X4) + 0j, np.zeros(4), ParameterTypeError, r"x must be a number or an array of numbers \(real"),
    ([0.0, 1.0, 2.0, 3.0, 4.0], np.zeros(4), ValueError, r"x and r must have the same length"),
    ([0.0, 2.0, 1.0, 3.0], np.zeros(4), ValueError, r"x must be strictly increasing"),
    ([0.0, 1e-200, 2e-200, 3e-200], [0.0, 1e-3, -1e-3, 0.0], ValueError,
     r"x: samples 1e-200 m apart hold wavelengths down to 2e-200 m, below tblib.track.MIN_WAVELENGTH"),
    ([-1e308, 0.0, 1e308, 1.7e308], np.zeros(4), ValueError, r"x must lie within ±1e\+09 m"),
])
def test_bad_samples_are_refused(x, r, error, message):
    with pytest.raises(error, match=message):
        track.Profile(x, r)


def test_a_periodic_profile_may_repeat_its_first_sample():
    """x spanning the whole period with r[-1] == r[0] (as the docstring allows): before, scipy
    refused it ("`x` must be strictly increasing sequence")."""
    r = [0.0, 1e-3, -1e-3, 0.0]
    prof = track.Profile(X4, r, period=3.0)
    assert prof(0.7) == pytest.approx(prof(3.7), abs=1e-18)
    np.testing.assert_array_equal(prof.x, X4[:3])
    assert prof.shortest_wavelength == 2.0
    with pytest.raises(ValueError, match=r"x spans the whole period 3 m, so r\[-1\] must equal r\[0\]"):
        track.Profile(X4, [0.0, 1e-3, -1e-3, 1e-3], period=3.0)
    with pytest.raises(ValueError, match=r"x: samples 0.0002 m apart \(with the wrap from x\[-1\] to x\[0\] \+ "
                                         r"period\) hold wavelengths down to 0.0004 m"):
        track.Profile(X4, r, period=3.0002)


# -- 7. numbers given as strings ---------------------------------------------------------------
PROF = track.harmonic(1e-3, 12.0)


@pytest.mark.parametrize("call, name", [
    (lambda: track.psd("FRA4", "1"), "wavenumber"),
    (lambda: track.psd("FRA4", ["1", "2"]), "wavenumber"),
    (lambda: track.psd(4, 1.0), "kind"),
    (lambda: track.band_variance("FRA4", ("1", "80")), r"wavelengths\[0\]"),
    (lambda: track.band_variance("FRA4", "18"), "wavelengths"),
    (lambda: track.harmonic("1e-3", 12), "amplitude"),
    (lambda: track.harmonic(1e-3, "12"), "wavelength"),
    (lambda: track.harmonic(1e-3, 12, phase="0"), "phase"),
    (lambda: track.dip("1e-3", 3.0, at=18.0), "depth"),
    (lambda: track.dip(1e-3, "3", at=18.0), "length"),
    (lambda: track.dip(1e-3, 3.0, at="18"), "at"),
    (lambda: track.random_profile("FRA4", "100"), "length"),
    (lambda: track.random_profile("FRA4", 100.0, wavelengths=(1.0, "80")), r"wavelengths\[1\]"),
    (lambda: track.random_profile("FRA4", 100.0, seed="1"), "seed"),
    (lambda: track.Profile(["0", "1", "2", "3"], [0, 0, 0, 0]), "x"),
    (lambda: track.Profile(X4, ["0", "0", "0", "0"]), "r"),
    (lambda: track.Profile(X4, [0, 0, 0, 0], period="4"), "period"),
    (lambda: "2" * PROF, "factor"),
    (lambda: PROF * "2", "factor"),
    (lambda: PROF("1.0"), "x"),
    (lambda: PROF.curvature(["1.0"]), "x"),
    (lambda: PROF.at("1.0"), "x"),
    (lambda: irregularity.check_profile_resolution(PROF, SPEED, "1e-3"), "dt"),
])
def test_numbers_given_as_strings_are_refused(call, name):
    with pytest.raises(ParameterTypeError, match=rf"^{name}(?!\w)"):
        call()

"""The default number of modes of a Bridge converges what a run reports (issue 15, item 1).

With ``n_modes`` not given, a Bridge couples the fewest modes that give the static deflection to
1e-3 (``Bridge.converged_modes``) and its load effects add every other mode of the mesh one way.
Against a run that couples every mode of the mesh (the full FE model at the same dt), the
deflection and every load effect agree to 1e-3 of their peak on one, two and three spans.
Before, the default of 5 modes missed the two-span deflection by 7.7e-3 and its reactions by
2.6e-2; the reactions needed about 60 modes to reach 1e-3.
"""

import warnings

import numpy as np
import pytest

import tblib
from tblib import models

E, I, MASS = 3.5e10, 1.43, 15000.0
SPEED = 30.0


def error(value, reference):
    return float(np.abs(value - reference).max() / np.abs(reference).max())


@pytest.fixture(scope="module")
def vehicle():
    # a sprung mass on an unsprung wheel: the wheel's mass rides with the deck, so the contact
    # force and the deck's motion depend on each other
    return models.sprung_mass(20000.0, 1e6, 1e4, unsprung_mass=2000.0)


SPANS = {"one span": (25.0,), "two spans": (25.0, 25.0), "three spans": (20.0, 25.0, 20.0)}


@pytest.mark.parametrize("spans", SPANS.values(), ids=SPANS.keys())
def test_default_modes_converge_deflection_and_load_effects(vehicle, spans):
    bridge = tblib.Bridge.continuous(spans, E, I, MASS, damping=0.02)
    res = tblib.simulate(vehicle, bridge, SPEED)
    assert res.n_modes == bridge.converged_modes() < bridge.max_modes
    assert res.load_effect_modes == bridge.max_modes
    assert "static deflection to 1e-3" in res.mode_rule
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", tblib.DiscretisationWarning)  # every mode: the mesh's highest, on purpose
        full = tblib.simulate(vehicle, bridge, SPEED, n_modes=bridge.max_modes)
    middle = bridge.midspan_position
    x = np.array([0.25, 0.5, 0.75]) * bridge.length
    assert error(res.midspan, full.midspan) < 1e-3
    assert error(res.deflection(x), full.deflection(x)) < 1e-3
    assert error(res.reactions, full.reactions) < 1e-3
    assert error(res.moment(middle), full.moment(middle)) < 1e-3
    assert error(res.shear(x), full.shear(x)) < 1e-3
    assert error(res.rotation(x), full.rotation(x)) < 1e-3


def test_the_old_default_of_five_modes_was_not_converged(vehicle):
    """What the rule fixes: five coupled modes with the mode-acceleration sum alone."""
    bridge = tblib.Bridge.continuous((25.0, 25.0), E, I, MASS, damping=0.02)
    five = tblib.simulate(vehicle, bridge, SPEED, n_modes=5)
    assert five.mode_rule == "given" and five.load_effect_modes is None
    default = tblib.simulate(vehicle, bridge, SPEED)
    assert error(five.midspan, default.midspan) > 5e-3
    assert error(five.reactions, default.reactions) > 1e-2


def test_a_beam_keeps_the_thesis_five_modes():
    res = tblib.simulate(models.mcfm(tblib.Carriage.mark4()), tblib.Beam.skidtrask(), 27.78)
    assert res.n_modes == 5 and res.load_effect_modes is None
    assert "thesis" in res.mode_rule


def test_converged_modes_follow_the_rule():
    bridge = tblib.Bridge.continuous((25.0, 25.0), E, I, MASS)
    n = bridge.converged_modes()
    G = bridge._flexibility[0::2, 0::2]
    lam, modes = bridge._eigen
    shapes = modes[0::2]

    def modal(count):
        return (shapes[:, :count] / (bridge.modal_mass * lam[:count])) @ shapes[:, :count].T

    assert np.abs(modal(n) - G).max() <= 1e-3 * np.abs(G).max() < np.abs(modal(n - 1) - G).max()
    assert bridge.converged_modes(1e-4) > n
    with pytest.raises(ValueError, match="tolerance must lie in"):
        bridge.converged_modes(0.0)

"""tblib: train–bridge dynamic interaction, from the moving force to the full train model.

>>> import tblib
>>> beam = tblib.Beam.skidtrask()
>>> car = tblib.Carriage.mark4()
>>> res = tblib.simulate(tblib.models.tbdim(car), beam, speed=27.78, n_modes=5, dt=1e-3)
>>> res.midspan.shape == res.t.shape
True
"""

from . import (analytic, bridge_studies, eurocode, irregularity, load_effects, models, montecarlo, studies,
               track, trains)
from ._checks import DiscretisationWarning, NonFiniteResultError, ParameterTypeError, TruncationWarning
from .beam import Beam
from .bridge import Bridge, BridgeModel, Segment, Support
from .carriage import GRAVITY, Carriage
from .results import Result
from .simulation import simulate
from .vehicle import Body, Spring, UnknownNameError, Vehicle, Wheel

__version__ = "0.1.0"

#: Submodules imported on first use (``tblib.plots``): the apps and plots need matplotlib or
#: ipywidgets, the exercise checks are for the notebooks only.
_LAZY = ("apps", "exercises", "plots")


def __getattr__(name):
    if name in _LAZY:
        import importlib

        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

__all__ = ["Beam", "Body", "Bridge", "BridgeModel", "Carriage", "DiscretisationWarning", "GRAVITY",
           "NonFiniteResultError", "ParameterTypeError", "Result",
           "Segment", "Spring", "Support", "TruncationWarning", "UnknownNameError", "Vehicle", "Wheel", "analytic", "apps",
           "bridge_studies", "eurocode", "exercises", "irregularity", "load_effects", "models", "montecarlo",
           "plots", "simulate", "studies", "track", "trains", "__version__"]

"""glidecli: regenerate and check the figures of A. Miele's 1960 report *Analytical Theory of
the Flight Paths of a Glider over a Flat Earth*."""
from typing import TYPE_CHECKING

__version__ = "0.2.0"

FIRST_FIGURE, LAST_FIGURE = 1, 31          # the report's Figs. 1-31 (stated here only)
REPORT_FIGURES = range(FIRST_FIGURE, LAST_FIGURE + 1)
# The report's sections: one module each in figures/, checks/ and statements/, imported in this
# order (stated here only)
SECTION_MODULES = ("homogeneous", "shallow_sounding", "reentry", "skip")

# The resolutions (dots per inch) glidecli draws at by default (stated here only): a figure of
# the report (glidecli fig/all --dpi, the report's figures, the build cache's key and the Python
# API's FigureData.plot(), whose Figure is the one glidecli fig writes); the images of glidecli
# simulate and montecarlo (their --dpi, the validity and corridor maps); and what a notebook
# shows (the API's images and Figures as Jupyter displays them).
FIGURE_DPI = 150
SIMULATE_DPI = 120
NOTEBOOK_DPI = 100

# The Python API (glidecli.api), importable from here: loaded on first use, so that
# ``import glidecli`` (and ``glidecli --help``) imports neither numpy nor matplotlib.
_API = ("figure", "verify", "claims", "simulate", "montecarlo", "FigureData", "Simulation",
        "MonteCarlo", "Table",
        "InputError", "SpecError", "CaseFileError", "IntegrationError")
__all__ = ["__version__", "REPORT_FIGURES", *_API]

if TYPE_CHECKING:     # what a user's type checker and IDE see: the API's own typed names
    from .api import CaseFileError as CaseFileError
    from .api import FigureData as FigureData
    from .api import InputError as InputError
    from .api import IntegrationError as IntegrationError
    from .api import MonteCarlo as MonteCarlo
    from .api import Simulation as Simulation
    from .api import SpecError as SpecError
    from .api import Table as Table
    from .api import claims as claims
    from .api import figure as figure
    from .api import montecarlo as montecarlo
    from .api import simulate as simulate
    from .api import verify as verify


def __getattr__(name):
    if name in _API:
        from . import api

        return getattr(api, name)
    raise AttributeError(f"module 'glidecli' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_API))

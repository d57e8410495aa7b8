"""The former home of a transition's setting-out table: :mod:`easement.io.csv.curve` under its old name.

Every name of that module is here too (its private ones through
``__getattr__``); the functions and constants are the same objects, so
that patch the module itself (``easement.io.csv.curve``), not this name.
"""

from .csv import curve as _module
from .csv.curve import *  # noqa: F401,F403
from .csv.curve import __all__  # noqa: F401


def __getattr__(name: str):
    return getattr(_module, name)

"""The former home of the route's LandXML writer and reader: :mod:`easement.io.landxml.route` under its old name.

Every name of that module is here too (its private ones through
``__getattr__``); the functions and constants are the same objects, so
that patch the module itself (``easement.io.landxml.route``), not this name.
"""

from .landxml import route as _module
from .landxml.route import *  # noqa: F401,F403
from .landxml.route import __all__  # noqa: F401


def __getattr__(name: str):
    return getattr(_module, name)

"""The former home of the route's IFC writer: :mod:`easement.io.ifc.route` under its old name.

Every name of that module is here too (its private ones through
``__getattr__``); the functions and constants are the same objects, so
that patch the module itself (``easement.io.ifc.route``), not this name.
"""

from .ifc import route as _module
from .ifc.route import *  # noqa: F401,F403
from .ifc.route import __all__  # noqa: F401


def __getattr__(name: str):
    return getattr(_module, name)

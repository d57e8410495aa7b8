"""The former home of the route's DXF writer: :mod:`easement.io.dxf.route` under its old name.

Every name of that module is here too (its private ones through
``__getattr__``); the functions and constants are the same objects, so
that patch the module itself (``easement.io.dxf.route``), not this name.
"""

from .dxf import route as _module
from .dxf.route import *  # noqa: F401,F403
from .dxf.route import __all__  # noqa: F401


def __getattr__(name: str):
    return getattr(_module, name)

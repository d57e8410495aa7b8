"""The old name of :mod:`easement.validate`, kept importable: ``from easement.checks import finite, positive``.

The validators live in :mod:`easement.validate` (one rule for what a number is, in a
scalar and a column form); this module re-exports every one of them under the same name.

>>> from easement import checks, validate
>>> checks.finite is validate.finite and checks.positive is validate.positive
True
"""

from __future__ import annotations

from . import validate as _validate
from .validate import *  # noqa: F401,F403  (re-exported)

__all__ = list(_validate.__all__)

"""Moved to :mod:`easement.app.design_spec`; this module stays as an alias of it (issue 11: spec parsing and summaries
live in :mod:`easement.app`, the layer the command line and the web share)."""

import sys

from ..app import design_spec as _moved

sys.modules[__name__] = _moved

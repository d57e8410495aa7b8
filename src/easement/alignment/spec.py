"""Moved to :mod:`easement.app.alignment_spec`; this module stays as an alias of it (issue 11: spec parsing and summaries
live in :mod:`easement.app`, the layer the command line and the web share)."""

import sys

from ..app import alignment_spec as _moved

sys.modules[__name__] = _moved

"""Moved to :mod:`easement.alignment_figure` (the figure) and :mod:`easement.alignment.sampling`
(:func:`element_samples`); this module stays as an alias of the figure module, which also has
``element_samples``."""

import sys

from .. import alignment_figure as _moved

sys.modules[__name__] = _moved

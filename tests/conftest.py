"""Settings for the whole test suite.

Hypothesis runs without its per-example deadline: the deadline is a wall-clock
limit, and on a shared, loaded machine it fails correct code at random.  Speed
is measured in ``benchmarks/``, never asserted in the tests.
"""

from hypothesis import settings

settings.register_profile("easement", deadline=None)
settings.load_profile("easement")

"""What the command line and the web share, above the core and the file formats.

* :mod:`~easement.app.design_spec` — design spec files (one transition) → conditions and a curve;
* :mod:`~easement.app.alignment_spec` — alignment spec files → a route;
* :mod:`~easement.app.design_report` and :mod:`~easement.app.alignment_report` — the summaries
  (dicts for ``--json`` and the web, text for the terminal) of a designed curve and of a route.

Nothing here knows about argparse or HTTP; nothing in the core (:mod:`easement.kernels`,
conditions, construction, curves, analysis, :mod:`easement.alignment`) imports it.  The
old homes (``easement.io.spec``, ``easement.alignment.spec``, ``easement.report``,
``easement.alignment.report``) stay importable as aliases.
"""

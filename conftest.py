"""Collection rules for the doctests under src/ (``--doctest-modules``).

The modules below are aliases of modules that moved (each replaces itself in
``sys.modules`` by its new home, whose doctests run there): collecting them
again would only re-import the new module under the old file name.
"""

collect_ignore = [
    "src/easement/io/spec.py",
    "src/easement/alignment/spec.py",
    "src/easement/report.py",
    "src/easement/alignment/report.py",
    "src/easement/alignment/plot.py",
]

"""Spans, certified deviation and CPU time of the lower-degree approximations behind ``--dxf-max-degree``.

    python benchmarks/approximate.py              # the paper's cases, cubic, 1e-3 to 1e-9 m
    python benchmarks/approximate.py --repeats 5

For each of the paper's designs of degree above 3 (cases b, c, e; Bézier and
B-spline forms) and each tolerance, one row: the spans of the cubic
(:func:`easement.approximation.approximate`), its certified deviation (m) and
the CPU time (:func:`time.process_time`, minimum over ``--repeats`` runs).
Last, the slowest cases the bounds allow, on the septic case e at 1e-12 m:
a linear approximation, refused at the span cap, and a quadratic one, which
needs almost all of the 50,000 spans (the work is bounded by
``4 · max_approximation_spans`` spans fitted in all rounds).  The suite asserts nothing about time: it measures.
"""

from __future__ import annotations

import argparse
import time

from easement import design
from easement.approximation import approximate
from easement.errors import EasementError
from easement.reference import example_conditions

TOLERANCES = (1e-3, 1e-4, 1e-6, 1e-9)  # m


def _cpu(work, repeats: int) -> tuple[float, object]:
    best, result = float("inf"), None
    for _ in range(repeats):
        start = time.process_time()
        try:
            result = work()
        except EasementError as error:
            result = error
        best = min(best, time.process_time() - start)
    return best, result


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    print(f"{'case':<12}{'degree':>7}{'tolerance (m)':>15}{'spans':>7}{'deviation (m)':>15}{'CPU (s)':>10}")
    for case in "bce":
        for form in ("bezier", "bspline"):
            curve = design(example_conditions(case), form)
            if curve.degree <= 3:
                continue
            for tolerance in TOLERANCES:
                seconds, result = _cpu(lambda: approximate(curve, 3, tolerance), args.repeats)
                spans = result.curve.knots.size - 7
                print(f"{case + ' ' + form:<12}{curve.degree:>7}{tolerance:>15g}{spans:>7}"
                      f"{result.deviation:>15.3g}{seconds:>10.3f}")
    curve = design(example_conditions("e"), "bezier")
    seconds, result = _cpu(lambda: approximate(curve, 1, 1e-12), 1)
    print(f"\nlinear, 1e-12 m (refused): {seconds:.2f} s CPU: {result}")
    seconds, result = _cpu(lambda: approximate(curve, 2, 1e-12), 1)
    print(f"quadratic, 1e-12 m: {seconds:.2f} s CPU: {result.curve.knots.size - 5} spans, {result.describe()}")


if __name__ == "__main__":
    main()

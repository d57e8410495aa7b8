r"""The paper's worked examples, reproduced by the library: ``easement paper``.

:func:`run` recomputes, from the endpoint conditions alone,

* **Table 2** — for each case a–e the number of conditions ``m``, the Bézier
  degree ``m - 1`` and the B-spline degree and internal knot count;
* **Table 4** — for the worked examples b, c, e (Table 3) the Bézier and
  B-spline control ordinates and abscissae as multiples of Δ and the knot
  vectors, each beside the value the paper prints, with an agreement mark
  (:meth:`easement.reference.Entry.agrees`);
* for each curve its length, the largest lateral change of acceleration
  :math:`|z| = v^3 |d\kappa/dl|` (Eq. 16) at the design speed, where it occurs,
  and whether it exceeds the comfort limit;

prints them, and (optionally) draws Figs. 5–7 and one self-contained
``index.html`` into a folder.  :func:`table2_rows` and :func:`table4_rows`
return the same numbers as data.

Source: Sánchez-Reyes, J. and Chacón, J. M. (2018), "Nonparametric Bézier
representation of polynomial transition curves", J. Surv. Eng. 144(2),
Tables 2–4 and Figs. 5–7.  Errata as in ``docs/equations.md``: Table 3
prints the end angle θn as 180° (case c) and 150° (case e), which are tangent
*lines*; as angles of a graph y(x) in (−90°, 90°) they are 0° and −30°, and
Table 4 agrees with those.
"""

from __future__ import annotations

import html
import sys
from fractions import Fraction
from pathlib import Path
from typing import NamedTuple, TextIO

from . import __version__
from .conditions import Conditions, EndCondition, preset
from .construct import design
from .curves import TransitionCurve
from .errors import EasementError
from .io.atomic import write_text
from .reference import EXAMPLE_CASES, example_conditions, load, parse_entry
from .units import DEFAULT_COMFORT_LIMIT, DEFAULT_SPEED_KMH, kmh_to_ms, ms_to_kmh
from .validate import positive

__all__ = [
    "run",
    "table2_rows",
    "table4_rows",
    "format_table2",
    "format_table4",
    "Table2Row",
    "Table4Row",
    "Value",
    "FIGURES",
    "ERRATA",
]

#: The figure files of each worked example (written as .svg and .png).
FIGURES = {"b": "fig5_case_b", "c": "fig6_case_c", "e": "fig7_case_e"}

#: What easement reads differently from the printed paper, in one paragraph.
ERRATA = (
    "Table 3 prints the end tangent angle as θn = 180° (case c) and θn = 150° (case e). "
    "Those are tangent lines, not angles of a graph y(x), which lie in (−90°, 90°); easement "
    "takes them as θn = 0° and θn = −30°, and Table 4 (the control points) agrees with these "
    "values. The paper's end-point rule \"replace {y0, θ0, κ0} by {yn, 180° − θn, κn}\" flips "
    "the sign of the curvature term; easement applies the mirror image x → Δ − x, i.e. "
    "{yn, −θn, κn} (docs/equations.md)."
)

#: The speed the paper states for its z plots, m/s ("v = 33.3 m/s (120 km/h)").
PAPER_SPEED = 33.3

#: The paper's remark on comfort (Examples section), checked against the computation.
COMFORT_REMARK = "In Case b, the peak value of z(t) slightly exceeds the recommended maximum for travel comfort"

# Representative values for the cases without a worked example (the paper gives none):
# a line (θ0 = 10°) to a circle of radius 300 m turning clockwise, over Δ = 100 m.
_REPRESENTATIVE = {
    "a": (100.0, EndCondition.make(angle=10.0, label="start"),
          EndCondition.make(angle=0.0, radius=-300.0, label="end")),
    "d": (100.0, EndCondition.make(angle=10.0, label="start"),
          EndCondition.make(angle=0.0, radius=-300.0, label="end")),
}

_FORM_NAMES = {"bezier": "Bézier", "bspline": "B-spline"}


# --------------------------------------------------------------------- data
class Table2Row(NamedTuple):
    """One row of Table 2, computed, beside the paper's."""

    case: str
    m: int
    bezier_degree: int
    bspline_degree: int
    internal_knots: int
    paper: dict
    conditions: Conditions

    @property
    def agrees(self) -> bool:
        """True if every computed number is the paper's."""
        return (self.m, self.bezier_degree, self.bspline_degree, self.internal_knots) == (
            self.paper["m"], self.paper["bezier_degree"], self.paper["bspline_degree"], self.paper["internal_knots"]
        )


class Value(NamedTuple):
    """One control-point coordinate as a multiple of Δ, beside the paper's printed entry."""

    name: str  # "y1", "d2", "ξ3"
    computed: float  # multiple of Δ
    printed: str | None  # the paper's entry in paper.json notation ('1/4', '0.382~', 'sqrt(3)/7'), or None
    agrees: bool | None  # None where the paper prints nothing


class Table4Row(NamedTuple):
    """One curve of Table 4 (case, form), computed, beside the paper's, with its comfort check."""

    case: str
    figure: int
    form: str
    degree: int
    delta: float
    curve: TransitionCurve
    ordinates: tuple[Value, ...]
    abscissae: tuple[Value, ...]
    knots: tuple[Fraction, ...]  # paper's notation: end knots of multiplicity `degree`
    paper_knots: tuple[Fraction, ...] | None  # None for a Bézier curve (the paper prints none)
    length: float  # m
    max_z_x: float  # m, where |z| is largest
    max_z: float  # m/s³, signed
    speed: float  # m/s
    comfort_limit: float  # m/s³

    @property
    def max_z_t(self) -> float:
        """Where |z| is largest, as t = x/Δ."""
        return self.max_z_x / self.delta

    @property
    def exceeds(self) -> bool:
        """True if |z| exceeds the comfort limit somewhere."""
        return abs(self.max_z) > self.comfort_limit

    @property
    def knots_agree(self) -> bool | None:
        """True if the knot vector is the paper's (exactly, as fractions); None for Bézier."""
        if self.paper_knots is None:
            return None
        floats = self.curve.paper_knots
        return self.knots == self.paper_knots and all(
            abs(float(u) - float(p)) <= 1e-12 for u, p in zip(floats, self.paper_knots)
        )

    @property
    def agrees(self) -> bool:
        """True if the degree, every printed coordinate and the knot vector agree with the paper."""
        values = [v.agrees for v in self.ordinates + self.abscissae if v.agrees is not None]
        return all(values) and self.knots_agree is not False

    @property
    def label(self) -> str:
        """``'Bézier n = 4'`` or ``'B-spline n = 3'``, as the paper's Table 4 says."""
        return f"{_FORM_NAMES[self.form]} n = {self.degree}"


def _speed(speed_kmh) -> float:
    return kmh_to_ms(positive("speed_kmh", speed_kmh, "km/h"))




def _fraction(u: float) -> Fraction:
    return Fraction(float(u)).limit_denominator(1000)


def table2_rows() -> list[Table2Row]:
    """Table 2 computed by the library: each case's conditions (:func:`~easement.conditions.preset`), designed.

    Cases b, c, e use their worked example (Table 3); a and d, which have
    none, use representative values (Δ = 100 m, θ0 = 10°, Rn = −300 m).  The
    degrees and knot counts are those of the designed curves.

    >>> [(r.case, r.m, r.bezier_degree, r.bspline_degree, r.internal_knots, r.agrees) for r in table2_rows()][:2]
    [('a', 5, 4, 3, 1, True), ('b', 5, 4, 3, 1, True)]
    """
    table = load()["table2"]
    rows = []
    for case in sorted(table):
        if case in EXAMPLE_CASES:
            example = example_conditions(case)
            delta, start, end = example.delta, example.start, example.end
        else:
            delta, start, end = _REPRESENTATIVE[case]
        conditions = preset(case, delta, start, end)
        bezier = design(conditions, "bezier")
        bspline = design(conditions, "bspline")
        rows.append(Table2Row(case, conditions.count(), bezier.degree, bspline.degree,
                              int(bspline.interior_knots.size), table[case], conditions))
    return rows


def _values(prefix: str, computed, printed) -> tuple[Value, ...]:
    out = []
    for k, v in enumerate(computed):
        text = None if printed is None else printed[k]
        agrees = None if text is None else parse_entry(text).agrees(float(v))
        out.append(Value(f"{prefix}{k}", float(v), text, agrees))
    return tuple(out)


def table4_rows(speed_kmh: float = DEFAULT_SPEED_KMH, comfort_limit: float = DEFAULT_COMFORT_LIMIT) -> list[Table4Row]:
    """Table 4 computed by the library, with length and max |z| at ``speed_kmh`` (km/h).

    One row per worked example (b, c, e) and form (Bézier, B-spline), in
    that order.  The paper prints no abscissae for Bézier curves (they are
    k/n, Eq. 2), so those :class:`Value` s have ``printed = None``.

    >>> rows = table4_rows()
    >>> [(r.case, r.form, r.degree, r.agrees) for r in rows][:2]
    [('b', 'bezier', 4, True), ('b', 'bspline', 3, True)]
    """
    speed = _speed(speed_kmh)
    comfort_limit = positive("comfort_limit", comfort_limit, "m/s³")
    examples = load()["examples"]
    rows = []
    for case in EXAMPLE_CASES:
        example = examples[case]
        conditions = example_conditions(case)
        for form in ("bezier", "bspline"):
            paper = example[form]
            curve = design(conditions, form)
            if curve.degree != paper["degree"]:
                raise EasementError(  # pragma: no cover - guarded by the tests
                    f"case {case} {form}: designed degree {curve.degree}, the paper's is {paper['degree']}"
                )
            ordinate = "y" if form == "bezier" else "d"
            x, z = curve.max_abs_z(speed)
            paper_knots = paper.get("paper_knots")
            rows.append(Table4Row(
                case=case,
                figure=int(example["figure"]),
                form=form,
                degree=curve.degree,
                delta=curve.delta,
                curve=curve,
                ordinates=_values(ordinate, curve.ordinates / curve.delta, paper["ordinates"]),
                abscissae=_values("ξ", curve.abscissae / curve.delta, paper.get("abscissae")),
                knots=tuple(_fraction(u) for u in curve.paper_knots),
                paper_knots=None if paper_knots is None else tuple(Fraction(t) for t in paper_knots),
                length=curve.length(),
                max_z_x=x,
                max_z=z,
                speed=speed,
                comfort_limit=comfort_limit,
            ))
    return rows


# ------------------------------------------------------------------- text
def _mark(agrees: bool | None) -> str:
    return {True: "✓", False: "✗ DIFFERS", None: ""}[agrees]


def _printed(text: str | None) -> str:
    """The paper's entry as printed: ``'0.382~'`` → ``'0.382'``, ``'2*sqrt(3)/21'`` → ``'2√3/21'``.

    >>> _printed("2*sqrt(3)/21"), _printed("0.382~"), _printed(None)
    ('2√3/21', '0.382', '—')
    """
    if text is None:
        return "—"
    return text.rstrip("~").replace("*sqrt(", "√").replace("sqrt(", "√").replace(")", "")


def _knot_text(knots) -> str:
    return "{" + ", ".join(str(u) for u in knots) + "}"


def _describe_end(end: EndCondition, suffix: str) -> str:
    parts = []
    if end.y is not None:
        parts.append(f"y{suffix} = {end.y:g} m")
    if end.angle is not None:
        parts.append(f"θ{suffix} = {end.angle:.6g}°")
    if end.curvature is not None:
        parts.append(f"R{suffix} = ∞" if end.curvature == 0 else f"R{suffix} = {end.radius:.6g} m")
    if end.curvature_rate is not None:
        parts.append("smooth curvature (dκ/dl = 0)" if end.smooth else f"dκ/dl = {end.curvature_rate:g} 1/m²")
    return ", ".join(parts)


def describe_conditions(conditions: Conditions) -> str:
    """One line of the conditions, in the paper's symbols: ``'Δ = 500 m; start: y0 = 0 m, …; end: …'``."""
    return (f"Δ = {conditions.delta:g} m; start: {_describe_end(conditions.start, '0')}; "
            f"end: {_describe_end(conditions.end, 'n')}")


def format_table2(rows: list[Table2Row]) -> str:
    """Table 2 as fixed-width text."""
    lines = [
        "Table 2. Degrees from the number of conditions m (computed by easement | paper)",
        f"  {'case':<5}{'m':>3}  {'Bézier n':>8}  {'B-spline n / internal knots':>27}   "
        f"{'paper (same order)':<20}agrees",
    ]
    for r in rows:
        p = r.paper
        paper = f"{p['m']}, {p['bezier_degree']}, {p['bspline_degree']} / {p['internal_knots']}"
        lines.append(f"  {r.case:<5}{r.m:>3}  {r.bezier_degree:>8}  {f'{r.bspline_degree} / {r.internal_knots}':>27}"
                     f"   {paper:<20}{_mark(r.agrees)}")
    lines.append("  Cases b, c, e: the worked examples of Table 3; a and d have none, so representative values:")
    lines += [f"    {r.case}: {describe_conditions(r.conditions)}" for r in rows if r.case in _REPRESENTATIVE]
    return "\n".join(lines)


def format_table4(rows: list[Table4Row]) -> str:
    """Table 4 (control points, knots) and the comfort check as fixed-width text."""
    lines = [
        "Table 4. Control points as multiples of Δ (computed by easement | printed in the paper)",
        "  The paper's decimals are mostly truncated (0.0874 is printed 0.087), once rounded (case c",
        "  Bézier y1 = Δ/15 = 0.0667Δ is printed 0.067): a decimal agrees when the computed value lies",
        "  within one unit of its last printed digit; fractions and roots must be exact.",
    ]
    examples = load()["examples"]
    for r in rows:
        if r.form == "bezier":
            conditions = r.curve.conditions
            lines += ["", f"Fig. {r.figure}. {examples[r.case]['title']}",
                      f"  {describe_conditions(conditions)}"]
        name = "y_k" if r.form == "bezier" else "d_k"
        lines.append(f"  {r.label}")
        lines.append(f"    {'k':>3}  {name + '/Δ':>10}  {'paper':>8}  {'':<10}{'ξ_k/Δ':>10}  {'paper':>8}")
        for o, a in zip(r.ordinates, r.abscissae):
            k = o.name[1:]
            a_paper = _printed(a.printed) if a.printed else f"{_fraction(a.computed)} *"
            lines.append(f"    {k:>3}  {o.computed:>10.6f}  {_printed(o.printed):>8}  {_mark(o.agrees):<10}"
                         f"{a.computed:>10.6f}  {a_paper:>8}  {_mark(a.agrees)}".rstrip())
        if r.paper_knots is None:
            lines.append(f"    knots  t = {_knot_text(r.knots)}  (no internal knots; * ξ_k = k/n, Eq. 2)")
        else:
            lines.append(f"    knots  t = {_knot_text(r.knots)}   paper: {_knot_text(r.paper_knots)}  "
                         f"{_mark(r.knots_agree)}")
        verdict = "EXCEEDS" if r.exceeds else "within"
        lines.append(f"    length {r.length:.3f} m;  max |z| = {abs(r.max_z):.4f} m/s³ at t = {r.max_z_t:.4f} "
                     f"(x = {r.max_z_x:.2f} m);  {verdict} the comfort limit {r.comfort_limit:g} m/s³")
    return "\n".join(lines)


def _comfort_summary(rows: list[Table4Row]) -> str:
    speed = rows[0].speed
    limit = rows[0].comfort_limit
    lines = [f"Comfort at v = {speed:.4g} m/s ({ms_to_kmh(speed):.4g} km/h), limit |z| ≤ {limit:g} m/s³:"]
    for r in rows:
        lines.append(f"  case {r.case}  {r.label:<14} max |z| = {abs(r.max_z):.4f} m/s³  "
                     f"{'EXCEEDS' if r.exceeds else 'ok'}")
    lines.append(f"  The paper: \"{COMFORT_REMARK}.\"")
    note = _rounding_note(rows)
    if note:
        lines.append(f"  ({note})")
    return "\n".join(lines)


def _rounding_note(rows: list[Table4Row]) -> str:
    """At 120 km/h: the paper's v = 33.3 m/s is rounded, and what that changes."""
    speed = rows[0].speed
    if abs(ms_to_kmh(speed) - DEFAULT_SPEED_KMH) > 1e-9:
        return ""
    first = rows[0]
    at_paper = abs(first.curve.max_abs_z(PAPER_SPEED)[1])
    lower = 100.0 * (1.0 - (PAPER_SPEED / speed) ** 3)
    return (f"The paper rounds {DEFAULT_SPEED_KMH:g} km/h to v = {PAPER_SPEED:g} m/s; easement uses "
            f"{DEFAULT_SPEED_KMH:g}/3.6 = {speed:.4g} m/s. "
            f"z grows as v³, so at the paper's speed every |z| is {lower:.1f} % lower: {at_paper:.4f} m/s³ "
            f"for the case {first.case} {first.label} curve.")


def _text(t2: list[Table2Row], t4: list[Table4Row]) -> str:
    source = load()["source"]
    return "\n\n".join([
        f"easement {__version__} — the worked examples of Sánchez-Reyes & Chacón (2018), J. Surv. Eng. 144(2)",
        f"Source: {source}",
        f"Errata: {ERRATA}",
        format_table2(t2),
        format_table4(t4),
        _comfort_summary(t4),
    ]) + "\n"


# ------------------------------------------------------------------- HTML
_CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; color: #1b1b1b;
       max-width: 76rem; margin: 2rem auto; padding: 0 1.5rem; line-height: 1.45; }
h1 { font-size: 1.6rem; margin-bottom: .2rem; } h2 { margin-top: 2.5rem; border-bottom: 1px solid #ccc; }
h3 { margin-bottom: .3rem; }
.note { background: #fff8e6; border-left: 4px solid #e0a800; padding: .6rem 1rem; }
.source { color: #444; font-size: .95rem; }
table { border-collapse: collapse; margin: .6rem 0 1rem; font-variant-numeric: tabular-nums; }
th, td { border: 1px solid #d0d0d0; padding: .25rem .6rem; text-align: right; }
th { background: #f2f2f2; } td.l, th.l { text-align: left; }
.ok { color: #137333; font-weight: 600; } .bad { color: #b00020; font-weight: 700; }
figure { margin: 1rem 0; } figure img { width: 100%; height: auto; border: 1px solid #e4e4e4; }
figcaption { font-size: .95rem; color: #333; }
.tables { display: flex; flex-wrap: wrap; gap: 2rem; }
code { font-size: .95em; }
"""


def _h(text) -> str:
    return html.escape(str(text), quote=True)


def _mark_html(agrees: bool | None) -> str:
    if agrees is None:
        return "<td></td>"
    return '<td class="ok">✓</td>' if agrees else '<td class="bad">✗</td>'


_VERDICT_HTML = {True: '<td class="bad">exceeds</td>', False: '<td class="ok">within</td>'}


def _table2_html(rows: list[Table2Row]) -> str:
    out = ['<table><tr><th class="l">case</th><th>m</th><th>Bézier n</th><th>B-spline n / internal knots</th>'
           '<th>paper</th><th>agrees</th></tr>']
    for r in rows:
        p = r.paper
        out.append(f'<tr><td class="l">{_h(r.case)}</td><td>{r.m}</td><td>{r.bezier_degree}</td>'
                   f'<td>{r.bspline_degree} / {r.internal_knots}</td>'
                   f'<td>{p["m"]}, {p["bezier_degree"]}, {p["bspline_degree"]} / {p["internal_knots"]}</td>'
                   f'{_mark_html(r.agrees)}</tr>')
    out.append("</table>")
    return "\n".join(out)


def _curve_html(r: Table4Row) -> str:
    name = "y<sub>k</sub>" if r.form == "bezier" else "d<sub>k</sub>"
    out = [f"<div><h3>{_h(r.label)}</h3>",
           f'<table><tr><th>k</th><th>{name}/Δ</th><th>paper</th><th></th>'
           f'<th>ξ<sub>k</sub>/Δ</th><th>paper</th><th></th></tr>']
    for o, a in zip(r.ordinates, r.abscissae):
        a_paper = _printed(a.printed) if a.printed else f"{_fraction(a.computed)}*"
        out.append(f"<tr><td>{_h(o.name[1:])}</td><td>{o.computed:.6f}</td><td>{_h(_printed(o.printed))}</td>"
                   f"{_mark_html(o.agrees)}<td>{a.computed:.6f}</td><td>{_h(a_paper)}</td>{_mark_html(a.agrees)}</tr>")
    out.append("</table>")
    if r.paper_knots is None:
        out.append(f"<p>Knots t = {_h(_knot_text(r.knots))} (no internal knots; * ξ<sub>k</sub> = k/n, Eq. 2).</p>")
    else:
        mark = '<span class="ok">✓</span>' if r.knots_agree else '<span class="bad">✗</span>'
        out.append(f"<p>Knots t = {_h(_knot_text(r.knots))}; paper: {_h(_knot_text(r.paper_knots))} {mark}</p>")
    verdict = ('<span class="bad">exceeds</span>' if r.exceeds else '<span class="ok">within</span>')
    out.append(f"<p>Length {r.length:.3f} m. Max |z| = {abs(r.max_z):.4f} m/s³ at t = {r.max_z_t:.4f} "
               f"(x = {r.max_z_x:.2f} m): {verdict} the comfort limit {r.comfort_limit:g} m/s³.</p></div>")
    return "\n".join(out)


_CASE_TEXT = {
    "b": "Interpolation of position and tangent at both ends, but of curvature only at the start (κ0). "
         "Data: Example 1 (universal transition curve UTC-1) of Kobryń (2016a).",
    "c": "Classical G² Hermite interpolation: position, tangent and curvature at both ends. "
         "Data: Example 2 (UTC-2) of Kobryń (2016a).",
    "e": "G³ transition between two straight lines (smooth curvature at both ends): the first and the last "
         "four control points are aligned on the tangent lines. Data: Example 1 (general transition curve) "
         "of Kobryń (2011).",
}


def _shape_sentence(r: Table4Row) -> str:
    curve = r.curve
    parts = []
    inflections = curve.inflections()
    if inflections.size:
        parts.append("inflection I at t = " + ", ".join(f"{x / r.delta:.3f}" for x in inflections))
    extrema = curve.curvature_extrema()
    if extrema:
        parts.append("curvature extremum E at t = " + ", ".join(
            f"{e.x / r.delta:.3f} (R = {1 / e.curvature:.0f} m)" for e in extrema))
    if r.form == "bspline" and curve.interior_knots.size:
        parts.append("internal knots at t = " + ", ".join(str(_fraction(u)) for u in curve.interior_knots))
    return f"{r.label}: " + "; ".join(parts) + "."


def _title(case: str) -> str:
    """The example's title from paper.json, with G2/G3 typeset as G²/G³."""
    return load()["examples"][case]["title"].replace("G2", "G²").replace("G3", "G³")


def _case_html(case: str, rows: list[Table4Row], title: str) -> str:
    bezier, bspline = rows
    stem = FIGURES[case]
    conditions = bezier.curve.conditions
    cubic = bspline.degree == 3
    continuity = (
        "The B-spline is a cubic, only C² at its internal knots: its curvature comb has a cusp there and z(t) "
        "jumps (the z panel draws each knot span separately)."
        if cubic else
        "The B-spline is a quartic, C³ at its internal knots: its comb is smooth there and z(t) is continuous, "
        "with kinks at the knots."
    )
    return "\n".join([
        f'<section id="case-{case}">',
        f"<h2>Fig. {bezier.figure}. {_h(title)}</h2>",
        f"<p>{_h(_CASE_TEXT[case])}</p>",
        f"<p>Conditions (Table 3, corrected): {_h(describe_conditions(conditions))}.</p>",
        f"<figure><img src=\"{stem}.svg\" alt=\"Fig. {bezier.figure}: case {case}, Bézier and B-spline "
        f"solutions with control polygons, curvature combs and z(t)\">",
        f"<figcaption>Top: the Bézier and the B-spline solution with their control polygons, curvature combs "
        f"(one scale for both) and marked points. Bottom: z(t) of both at v = {bezier.speed:.4g} m/s against "
        f"the comfort limit ±{bezier.comfort_limit:g} m/s³. "
        f"Also as <a href=\"{stem}.png\">PNG</a>.</figcaption></figure>",
        f"<p>{_h(_shape_sentence(bezier))} {_h(_shape_sentence(bspline))} {_h(continuity)}</p>",
        '<div class="tables">',
        _curve_html(bezier),
        _curve_html(bspline),
        "</div>",
        "</section>",
    ])


def _html(t2: list[Table2Row], t4: list[Table4Row]) -> str:
    data = load()
    speed = t4[0].speed
    by_case = {case: [r for r in t4 if r.case == case] for case in EXAMPLE_CASES}
    comfort = "".join(
        f'<tr><td class="l">{_h(r.case)}</td><td class="l">{_h(r.label)}</td><td>{abs(r.max_z):.4f}</td>'
        f'<td>{r.max_z_t:.4f}</td><td>{r.length:.3f}</td>'
        f'{_VERDICT_HTML[r.exceeds]}</tr>'
        for r in t4
    )
    sections = "\n".join(_case_html(c, by_case[c], _title(c)) for c in EXAMPLE_CASES)
    note = _rounding_note(t4)
    rounding = f"<p>{_h(note)}</p>" if note else ""
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>easement — the worked examples of Sánchez-Reyes &amp; Chacón (2018)</title>
<style>{_CSS}</style>
</head>
<body>
<h1>Nonparametric Bézier and B-spline transition curves: the paper's examples</h1>
<p class="source">Computed by easement {_h(__version__)} from the endpoint conditions alone.
Source: {_h(data["source"])}</p>
<div class="note"><strong>Errata.</strong> {_h(ERRATA)}</div>

<h2>Table 2. Degrees from the number of conditions</h2>
<p>m conditions fix a Bézier curve of degree m − 1, or a B-spline of degree 3 (G² data) or 4 (smooth
curvature) with m − degree − 1 internal knots. Cases b, c and e use their worked example; a and d have
none, so representative values are used ({_h("; ".join(f"{r.case}: {describe_conditions(r.conditions)}"
                                                   for r in t2 if r.case in _REPRESENTATIVE))}).</p>
{_table2_html(t2)}

<h2>Comfort: lateral change of acceleration</h2>
<p>z = v³ dκ/dl (Eq. 16) at v = {speed:.4g} m/s ({ms_to_kmh(speed):.4g} km/h), against the recommended
maximum |z| ≤ {t4[0].comfort_limit:g} m/s³. The paper: “{_h(COMFORT_REMARK)}.”</p>
<table><tr><th class="l">case</th><th class="l">curve</th><th>max |z| (m/s³)</th><th>at t</th>
<th>length (m)</th><th>comfort</th></tr>
{comfort}
</table>
{rounding}

<p>Table 4 below gives the control points as multiples of Δ beside the printed values. The paper's
decimals are mostly truncated (0.0874 is printed 0.087), once rounded (case c Bézier y<sub>1</sub> = Δ/15 = 0.0667Δ
is printed 0.067): a decimal agrees when the computed value lies within one unit of its last printed digit;
fractions and roots must agree exactly.</p>
{sections}
</body>
</html>
"""


# -------------------------------------------------------------------- run
def run(
    out_dir: Path,
    speed_kmh: float = DEFAULT_SPEED_KMH,
    comfort_limit: float = DEFAULT_COMFORT_LIMIT,
    stream: TextIO = sys.stdout,
    figures: bool = True,
    *,
    progress=None,
    name: str = "out_dir",
) -> None:
    """Reproduce the paper's Tables 2 and 4 (printed to ``stream`` and written to ``out_dir``) and Figs. 5–7.

    Parameters
    ----------
    out_dir : path
        Folder for ``tables.txt`` (the tables as printed), and with ``figures``
        ``fig5_case_b.svg/.png``, ``fig6_case_c.svg/.png``,
        ``fig7_case_e.svg/.png`` and ``index.html``; created if missing.
    speed_kmh : float
        Design speed in km/h for z (the paper: 120 km/h).
    comfort_limit : float
        Recommended maximum of |z| in m/s³ (the paper: 0.6, Baykal et al. 1997).
    stream : text stream
        Where the tables go (also when ``figures`` is false).
    figures : bool
        Draw the figures and the HTML page (needs matplotlib).
    progress : callable, optional
        Called with ``(done, total, what)`` before each long step (a figure,
        the page), for a progress display; ``None``: silent.
    name : str
        What messages call ``out_dir`` (the command line says ``--out``).

    Every file is written atomically.  Bad parameters raise
    :class:`~easement.errors.EasementError` before anything is printed or written.
    """
    speed = _speed(speed_kmh)
    comfort_limit = positive("comfort_limit", comfort_limit, "m/s³")
    if not isinstance(figures, bool):
        raise EasementError(f"figures = {figures!r} must be true or false", field="figures", value=figures)
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise EasementError(f"{name} {str(out)!r} is a file, not a folder; give a folder to write the tables"
                            f"{' and figures' if figures else ''} into")
    plot = None
    if figures:
        from . import plot

        plot.require_matplotlib()  # fail now, not after the tables, if matplotlib is missing
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise EasementError(f"cannot create {name} {str(out)!r}: {exc.strerror or exc}") from None

    t2 = table2_rows()
    t4 = table4_rows(speed_kmh, comfort_limit)
    text = _text(t2, t4)
    stream.write(text)
    tables = out / "tables.txt"
    write_text(tables, text)
    written = [tables]
    if plot is not None:
        steps = len(EXAMPLE_CASES) + 1
        for i, case in enumerate(EXAMPLE_CASES):
            rows = [r for r in t4 if r.case == case]
            title = f"Fig. {rows[0].figure}. {_title(case)}"
            if progress is not None:
                progress(i, steps, f"drawing Fig. {rows[0].figure} (case {case})")
            fig = plot.transition_figure([r.curve for r in rows], speed=speed, comfort_limit=comfort_limit,
                                         title=title)
            for suffix in (".svg", ".png"):
                written.append(plot.save(fig, out / f"{FIGURES[case]}{suffix}"))
        if progress is not None:
            progress(steps - 1, steps, "writing index.html")
        page = out / "index.html"
        write_text(page, _html(t2, t4))
        written.append(page)
    if progress is not None:
        progress(1, 1, "done")
    stream.write("\nWrote " + ", ".join(str(p) for p in written) + "\n")

r"""STEP (ISO 10303-21) files: a placed transition curve as an exact B-spline, and back.

:func:`write_step` writes a :class:`~easement.placement.PlacedCurve` as one
``B_SPLINE_CURVE_WITH_KNOTS`` in a complete AP242 product structure, in
metres; :func:`read_step` reads the first B-spline curve of any STEP file
(AP203, AP214, AP242, ...) into a :class:`~easement.nurbs.SplineData`, in
metres.  Both are written here, on the standard alone: no dependency.

What :func:`write_step` writes
------------------------------
* Header: ``FILE_DESCRIPTION`` (implementation level ``'2;1'``),
  ``FILE_NAME`` (the file's name, an ISO 8601 time stamp, easement as the
  originating system) and ``FILE_SCHEMA`` AP242,
  ``AP242_MANAGED_MODEL_BASED_3D_ENGINEERING_MIM_LF { 1 0 10303 442 1 1 4 }``.
* The product structure CAD importers look for: ``APPLICATION_CONTEXT``,
  ``APPLICATION_PROTOCOL_DEFINITION``, ``PRODUCT_CONTEXT``, ``PRODUCT``
  (named after the curve), ``PRODUCT_DEFINITION_FORMATION``,
  ``PRODUCT_DEFINITION_CONTEXT``, ``PRODUCT_DEFINITION``,
  ``PRODUCT_DEFINITION_SHAPE``, ``PRODUCT_RELATED_PRODUCT_CATEGORY`` and a
  ``SHAPE_DEFINITION_REPRESENTATION`` that ties the product to
* a ``GEOMETRICALLY_BOUNDED_WIREFRAME_SHAPE_REPRESENTATION`` holding an
  ``AXIS2_PLACEMENT_3D`` (the map origin) and a ``GEOMETRIC_CURVE_SET`` with
  the curve, in a 3-D ``GEOMETRIC_REPRESENTATION_CONTEXT`` whose
  ``GLOBAL_UNIT_ASSIGNED_CONTEXT`` says **metre** (``SI_UNIT($,.METRE.)``, no
  prefix), radian and steradian, and whose
  ``GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT`` gives a distance uncertainty of
  :data:`UNCERTAINTY` metres.  This is the entity set of OpenCascade's own
  AP242 writer for a wire-frame edge, without its ``TRIMMED_CURVE``: the
  spline is its whole parameter range.
* The curve: ``B_SPLINE_CURVE_WITH_KNOTS(name, degree, (control points),
  .UNSPECIFIED., closed, .F., (multiplicities), (distinct knots),
  .UNSPECIFIED.)``, non-rational (unit weights), the control points
  ``CARTESIAN_POINT`` s (easting, northing, 0) in metres.
  ``closed_curve`` is ``.T.`` only if the first and last control points are
  equal (never for a transition); ``self_intersect`` is ``.F.``: a graph
  y(x) never crosses itself, and a rigid placement keeps that.
* **Knot domain [0, Δ]**: the knots are Δ times the curve's knots on [0, 1],
  so the spline's parameter *is* the local abscissa x in metres, as in the DXF
  file of :func:`easement.io.dxf.write_dxf`; the point at parameter u is
  ``placed.point(u)``.
* Every real in Python's shortest round-trip form (:func:`repr`), written as
  a STEP real (``431250.5``, ``1.E-07``): reading it back gives the same
  double.  Strings are encoded as Part 21 wants (``''`` for a quote, ``\\``
  for a backslash, ``\X2\…\X0\`` for anything outside printable ASCII).
  Lines are wrapped between parameters to at most 80 characters.

The file is written atomically (:func:`~easement.io.atomic.atomic_path`): on
any error the target is untouched and no temporary file is left.

What :func:`read_step` reads
----------------------------
A parser of the exchange structure of ISO 10303-21 (comments, strings with
their escapes, simple and complex entity instances, typed parameters, ``$``
and ``*``), not of any schema: it finds the first entity instance, in file
order, that is a ``B_SPLINE_CURVE_WITH_KNOTS`` — simple, or the complex
instance of a rational curve ``( BOUNDED_CURVE() B_SPLINE_CURVE(…)
B_SPLINE_CURVE_WITH_KNOTS(…) … RATIONAL_B_SPLINE_CURVE((weights)) … )`` —
looks up its ``CARTESIAN_POINT`` s, and converts them to metres with the
length unit of its representation context: an ``SI_UNIT`` with any prefix
(``.MILLI.`` → × 1/1000), or a ``CONVERSION_BASED_UNIT`` (inch, foot, ...)
through its ``LENGTH_MEASURE_WITH_UNIT``.  Whatever trims the curve
elsewhere (an ``EDGE_CURVE`` between vertices) is not applied; a
``TRIMMED_CURVE`` that cuts the curve short by parameter values is an error,
not silently ignored.

The reader keeps to its ``limits`` (:class:`~easement.limits.Limits`): a
regular file of at most ``max_file_bytes`` (:func:`easement.io.files.read_bytes`),
at most ``max_entities`` entity instances, and a curve of at most
``max_control_points`` control points and ``max_knots`` knots *counted with
their multiplicities*, refused from the text of the curve before its lists
are parsed or its knots expanded (a multiplicity of 10⁹ costs nothing).
"""

from __future__ import annotations

import datetime as _dt
import math
import re
from collections import deque
from fractions import Fraction

import numpy as np

from ..errors import EasementError, FormatError
from ..limits import LIMITS, Limits, shown
from ..placement import PlacedCurve
from .atomic import file_path
from .files import over_limit, read_bytes
from .header import header_arguments, write_cad_file
from ..nurbs import SplineData

__all__ = ["write_step", "read_step", "step_text", "SCHEMA", "UNCERTAINTY", "SI_PREFIXES"]

#: The schema named in ``FILE_SCHEMA``: AP242 (ISO 10303-442), edition 1 as OpenCascade writes it.
SCHEMA = "AP242_MANAGED_MODEL_BASED_3D_ENGINEERING_MIM_LF { 1 0 10303 442 1 1 4 }"

#: Distance uncertainty of the written representation context, metres.
UNCERTAINTY = 1e-7

#: SI prefixes of ISO 10303-41 ``si_prefix`` → their factor, exact.
SI_PREFIXES = {
    "EXA": Fraction(10) ** 18, "PETA": Fraction(10) ** 15, "TERA": Fraction(10) ** 12,
    "GIGA": Fraction(10) ** 9, "MEGA": Fraction(10) ** 6, "KILO": Fraction(10) ** 3,
    "HECTO": Fraction(10) ** 2, "DECA": Fraction(10), "DECI": Fraction(1, 10),
    "CENTI": Fraction(1, 100), "MILLI": Fraction(1, 10**3), "MICRO": Fraction(1, 10**6),
    "NANO": Fraction(1, 10**9), "PICO": Fraction(1, 10**12), "FEMTO": Fraction(1, 10**15),
    "ATTO": Fraction(1, 10**18),
}

_WIDTH = 80  # longest line written


# ==================================================================== values
class Ref(int):
    """An entity instance name ``#n`` as a parameter."""

    def __repr__(self):
        return f"#{int(self)}"

    def __str__(self):
        return str(int(self))


class Enum(str):
    """An enumeration value ``.NAME.`` (without the dots)."""

    def __repr__(self):
        return f".{str(self)}."


class Typed:
    """A typed parameter ``KEYWORD(value)``, e.g. ``LENGTH_MEASURE(1.E-07)``."""

    __slots__ = ("keyword", "value")

    def __init__(self, keyword: str, value):
        self.keyword, self.value = keyword, value

    def __repr__(self):
        return f"{self.keyword}({self.value!r})"


class Binary:
    """A binary parameter ``"0F3"`` (its hexadecimal digits, the first one the count of unused bits)."""

    __slots__ = ("digits",)

    def __init__(self, digits: str):
        self.digits = digits

    def __repr__(self):
        return f'"{self.digits}"'


DERIVED = type("Derived", (), {"__repr__": lambda self: "*"})()  # the ``*`` of a re-declared attribute


# ==================================================================== write
def _real(value: float) -> str:
    """A STEP real with the same double: ``repr`` with a '.' in the mantissa and ``E``.

    >>> [_real(v) for v in (431250.5, 1.0, 1e-07, -2.5e+16, 0.1)]
    ['431250.5', '1.0', '1.E-07', '-2.5E+16', '0.1']
    """
    text = repr(float(value))
    if "e" in text:
        mantissa, exponent = text.split("e")
        if "." not in mantissa:
            mantissa += "."
        return f"{mantissa}E{exponent}"
    return text


def _string(text: str) -> str:
    r"""A Part 21 string literal: quotes doubled, backslashes doubled, non-ASCII as ``\X2\``/``\X4\``.

    >>> _string("it's"), _string("Übergang"), _string("a\\b")
    ("'it''s'", "'\\X2\\00DC\\X0\\bergang'", "'a\\\\b'")
    """
    out, wide = [], []

    def flush():
        if wide:
            if any(ord(c) > 0xFFFF for c in wide):
                out.append("\\X4\\" + "".join(f"{ord(c):08X}" for c in wide) + "\\X0\\")
            else:
                out.append("\\X2\\" + "".join(f"{ord(c):04X}" for c in wide) + "\\X0\\")
            wide.clear()

    for char in text:
        if 32 <= ord(char) <= 126:
            flush()
            out.append({"'": "''", "\\": "\\\\"}.get(char, char))
        else:
            wide.append(char)
    flush()
    return "'" + "".join(out) + "'"


def _list(items) -> str:
    return "(" + ",".join(items) + ")"


# A piece of a record that may end a line: up to a ',', '(' or ' ' outside strings.
_PIECE = re.compile(r"(?:'(?:[^']|'')*'|[^',( ])*(?:[,( ]|$)")


def _wrap(record: str) -> str:
    """Break a record between tokens (never inside a string) to lines of at most 80 characters.

    Line breaks between tokens are insignificant in Part 21.  Only a string
    longer than a line stands alone on a longer one.
    """
    if len(record) <= _WIDTH:
        return record
    lines, line = [], ""
    for piece in filter(None, _PIECE.findall(record)):
        if line.strip() and len(line) + len(piece.rstrip()) > _WIDTH:
            lines.append(line.rstrip())
            line = "  " if len(piece.rstrip()) + 2 <= _WIDTH else ""
        line += piece
    lines.append(line.rstrip())
    return "\n".join(lines)


def _local_now() -> _dt.datetime:
    """Now, as a time-zone aware local time (STEP's FILE_NAME carries the offset)."""
    return _dt.datetime.now(_dt.timezone.utc).astimezone()


def step_text(placed: PlacedCurve, *, name: str | None = None, filename: str = "transition.step",
              timestamp: _dt.datetime | None = None) -> str:
    """The text of the STEP file :func:`write_step` writes (see the module documentation).

    Parameters
    ----------
    placed : PlacedCurve or TransitionCurve
    name : str, optional
        Name of the product and of the curve; default ``placed.name``.
    filename : str
        The name given in ``FILE_NAME``.
    timestamp : datetime, optional
        The time stamp of ``FILE_NAME``; default now.

    Returns
    -------
    str
        The whole exchange structure, lines ending in ``\\n``.
    """
    from .. import __version__

    placed, name, timestamp = header_arguments(placed, name, timestamp, default_time=_local_now)
    nurbs = placed.nurbs()
    delta = placed.curve.delta
    knots = delta * np.asarray(nurbs.knots, dtype=float)  # parameter = local abscissa x, metres
    distinct, multiplicities = np.unique(knots, return_counts=True)
    points = np.asarray(nurbs.control_points, dtype=float)

    records: list[str] = []

    def add(text: str) -> str:
        records.append(text)
        return f"#{len(records)}"

    label = _string(name)
    application = add("APPLICATION_CONTEXT('Managed model based 3d engineering')")
    add(f"APPLICATION_PROTOCOL_DEFINITION('international standard',"
        f"'ap242_managed_model_based_3d_engineering',2013,{application})")
    product_context = add(f"PRODUCT_CONTEXT('',{application},'mechanical')")
    product = add(f"PRODUCT({label},{label},{_string('transition curve (easement)')},({product_context}))")
    add(f"PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,({product}))")
    formation = add(f"PRODUCT_DEFINITION_FORMATION('','',{product})")
    definition_context = add(f"PRODUCT_DEFINITION_CONTEXT('part definition',{application},'design')")
    definition = add(f"PRODUCT_DEFINITION('design','',{formation},{definition_context})")
    shape = add(f"PRODUCT_DEFINITION_SHAPE('','',{definition})")
    length = add("( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT($,.METRE.) )")
    angle = add("( NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.) )")
    solid = add("( NAMED_UNIT(*) SI_UNIT($,.STERADIAN.) SOLID_ANGLE_UNIT() )")
    uncertainty = add(f"UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE({_real(UNCERTAINTY)}),{length},"
                      f"'distance_accuracy_value','confusion accuracy')")
    context = add(f"( GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT(({uncertainty})) "
                  f"GLOBAL_UNIT_ASSIGNED_CONTEXT(({length},{angle},{solid})) "
                  f"REPRESENTATION_CONTEXT('map','3D context, metres') )")
    origin = add("CARTESIAN_POINT('',(0.0,0.0,0.0))")
    axis = add("DIRECTION('',(0.0,0.0,1.0))")
    ref_direction = add("DIRECTION('',(1.0,0.0,0.0))")
    frame = add(f"AXIS2_PLACEMENT_3D('',{origin},{axis},{ref_direction})")
    poles = [add(f"CARTESIAN_POINT('',({_real(e)},{_real(n)},0.0))") for e, n in points]
    closed = ".T." if np.array_equal(points[0], points[-1]) else ".F."
    curve = add(
        f"B_SPLINE_CURVE_WITH_KNOTS({label},{nurbs.degree},{_list(poles)},.UNSPECIFIED.,{closed},.F.,"
        f"{_list(str(int(m)) for m in multiplicities)},{_list(_real(k) for k in distinct)},.UNSPECIFIED.)"
    )
    curve_set = add(f"GEOMETRIC_CURVE_SET('',({curve}))")
    representation = add(f"GEOMETRICALLY_BOUNDED_WIREFRAME_SHAPE_REPRESENTATION({label},({frame},{curve_set}),"
                         f"{context})")
    add(f"SHAPE_DEFINITION_REPRESENTATION({shape},{representation})")

    system = _string(f"easement {__version__}")
    stamp = timestamp.isoformat(timespec="seconds")
    header = [
        "ISO-10303-21;",
        "HEADER;",
        _wrap(f"FILE_DESCRIPTION(({_string(f'transition curve {name}')}),'2;1');"),
        _wrap(f"FILE_NAME({_string(filename)},{_string(stamp)},(''),(''),{system},{system},'');"),
        _wrap(f"FILE_SCHEMA(({_string(SCHEMA)}));"),
        "ENDSEC;",
        "DATA;",
    ]
    body = [_wrap(f"#{i}={text};") for i, text in enumerate(records, start=1)]
    return "\n".join(header + body + ["ENDSEC;", "END-ISO-10303-21;"]) + "\n"


def write_step(path, placed: PlacedCurve, *, name: str | None = None,
               timestamp: _dt.datetime | None = None) -> None:
    """Write a placed transition curve to a STEP AP242 file as an exact B-spline, in metres.

    See the module documentation for what the file holds.  The spline's knots
    are ``Δ · curve.knots`` (domain [0, Δ]): its parameter is the local
    abscissa x in metres, and its control points are ``placed.control_points``
    with z = 0.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write (``.step`` or ``.stp`` by convention; replaced if it exists).
    placed : PlacedCurve or TransitionCurve
        The curve and its map placement; a bare curve is written with the
        default :class:`~easement.placement.Placement`.
    name : str, optional
        Name of the product and of the curve; default ``placed.name``.
    timestamp : datetime, optional
        The time stamp of ``FILE_NAME``; default now (local time, with its
        UTC offset).  Give one for reproducible files.

    Raises
    ------
    EasementError
        Bad arguments, or the file cannot be written; the target is then untouched.
    """
    write_cad_file(path, placed, step_text, "STEP", name=name, timestamp=timestamp)


# ===================================================================== read
# One statement: everything up to the next ';' that is not inside a string.
_STATEMENT = re.compile(r"\s*((?:[^;']++|'(?:[^']++|'')*+')*+);")
_COMMENT_OR_STRING = re.compile(r"'(?:[^']|'')*'|/\*.*?\*/", re.S)
_INSTANCE = re.compile(r"#(\d+)\s*=\s*(.*)", re.S)
_TOKEN = re.compile(
    r"""\s*(?:
      (?P<string>'(?:[^']|'')*')
    | (?P<ref>\#\d+)
    | (?P<enum>\.[A-Za-z_][A-Za-z0-9_]*\.)
    | (?P<real>[+-]?\d+\.\d*(?:[Ee][+-]?\d+)?)
    | (?P<integer>[+-]?\d+)
    | (?P<keyword>!?[A-Za-z_][A-Za-z0-9_]*)
    | (?P<binary>"[0-9A-Fa-f]*")
    | (?P<punct>[(),$*])
    )""",
    re.X,
)
_ESCAPE = re.compile(r"\\X2\\((?:[0-9A-F]{4})*)\\X0\\|\\X4\\((?:[0-9A-F]{8})*)\\X0\\|\\X\\([0-9A-F]{2})"
                     r"|\\S\\(.)|\\P[A-I]\\|\\\\")


def _decode(literal: str) -> str:
    r"""The text of a Part 21 string literal (quotes included): escapes undone.

    >>> _decode("'it''s \\X2\\00DC\\X0\\ber \\X\\E9 a\\\\b'")
    "it's Über é a\\b"
    """
    body = literal[1:-1].replace("''", "'")

    def one(m: re.Match) -> str:
        if m.group(1) is not None:
            return "".join(chr(int(m.group(1)[i:i + 4], 16)) for i in range(0, len(m.group(1)), 4))
        if m.group(2) is not None:
            return "".join(chr(int(m.group(2)[i:i + 8], 16)) for i in range(0, len(m.group(2)), 8))
        if m.group(3) is not None:
            return chr(int(m.group(3), 16))
        if m.group(4) is not None:
            return chr(ord(m.group(4)) + 128)
        if m.group(0) == "\\\\":
            return "\\"
        return ""  # \PA\ .. \PI\ select an ISO 8859 page for \S\; Latin-1 is assumed

    return _ESCAPE.sub(one, body)


class _Instance(dict):
    """A parsed entity instance: keyword → parameter list (one keyword unless complex)."""

    def __init__(self, number: int, parts, complex_: bool):
        super().__init__(parts)
        self.number, self.complex = number, complex_

    def keywords(self) -> str:
        return " ".join(self) if self.complex else next(iter(self))


class _StepFile:
    """The entity instances of a STEP file, parsed on demand."""

    def __init__(self, path, limits: Limits = LIMITS):
        self.name = file_path(path)
        self.limits = limits
        raw = read_bytes(self.name, what="STEP file", limits=limits)
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError:
            text = raw.decode("latin-1")
        text = _COMMENT_OR_STRING.sub(lambda m: m.group(0) if m.group(0)[0] == "'" else " ", text)
        self.bodies: dict[int, str] = {}
        self._parsed: dict[int, _Instance] = {}
        self._split(text)

    def error(self, message: str) -> FormatError:
        return FormatError(f"STEP file {self.name!r}: {message}")

    # ------------------------------------------------------------ structure
    def _split(self, text: str) -> None:
        pos, section, started, ended = 0, None, False, False
        while not ended:
            m = _STATEMENT.match(text, pos)
            if m is None:
                rest = text[pos:].strip()
                if not started:
                    raise self.error("not an ISO 10303-21 file: it does not start with 'ISO-10303-21;'")
                if rest:
                    raise self.error(f"unterminated statement {_clip(rest)!r} (a ';' or a closing quote "
                                     "is missing)")
                raise self.error("the file ends before END-ISO-10303-21; (it is cut short)")
            pos = m.end()
            statement = m.group(1).strip()
            if not started:
                if statement != "ISO-10303-21":
                    raise self.error("not an ISO 10303-21 file: it does not start with 'ISO-10303-21;'")
                started = True
                continue
            keyword = re.match(r"[A-Za-z_][A-Za-z0-9_-]*", statement)
            word = keyword.group(0).upper() if keyword else ""
            if statement.startswith("#"):
                if section != "DATA":
                    raise self.error(f"entity instance {_clip(statement)!r} outside a DATA section")
                self._instance(statement)
            elif word == "END-ISO-10303-21":
                if section is not None:
                    raise self.error(f"END-ISO-10303-21 inside the {section} section (ENDSEC; is missing)")
                ended = True
            elif word == "ENDSEC":
                if section is None:
                    raise self.error("ENDSEC without a section")
                section = None
            elif section is None and word in ("HEADER", "DATA", "ANCHOR", "REFERENCE", "SIGNATURE"):
                section = word
            elif section in ("HEADER", "ANCHOR", "REFERENCE", "SIGNATURE"):
                continue  # header entities and edition-3 sections: nothing to read there
            else:
                raise self.error(f"unexpected statement {_clip(statement)!r}"
                                 + (f" in the {section} section" if section else " between sections"))
        if not self.bodies:
            raise self.error("no entity instances (no DATA section, or an empty one)")

    def _instance(self, statement: str) -> None:
        m = _INSTANCE.fullmatch(statement)
        if m is None:
            raise self.error(f"malformed entity instance {_clip(statement)!r}: '#<number> = ...' expected")
        number = int(m.group(1))
        if len(self.bodies) >= self.limits.max_entities:
            raise self.error(f"{len(self.bodies) + 1} entity instances at #{number}, "
                             + over_limit("max_entities", self.limits))
        if number in self.bodies:
            raise self.error(f"entity #{number} is defined twice")
        self.bodies[number] = m.group(2).strip()

    # -------------------------------------------------------------- parsing
    def __getitem__(self, number: int) -> _Instance:
        if number not in self._parsed:
            if number not in self.bodies:
                raise self.error(f"entity #{number} is referenced but not defined")
            self._parsed[number] = self._parse(number, self.bodies[number])
        return self._parsed[number]

    def _parse(self, number: int, body: str) -> _Instance:
        tokens = []
        pos = 0
        while pos < len(body):  # the body is stripped: no whitespace at its end
            m = _TOKEN.match(body, pos)
            if m is None:
                rest = body[pos:].strip()
                hint = " (is a ';' missing before it?)" if rest.startswith("=") else ""
                raise self.error(f"#{number}: cannot read {_clip(rest)!r}{hint}")
            tokens.append((m.lastgroup, m.group(m.lastgroup)))
            pos = m.end()
        parser = _Parser(tokens, lambda msg: self.error(f"#{number}: {msg}"))
        return parser.instance(number)

    def keywords_of(self, number: int) -> set[str]:
        return set(self[number])


def _clip(text: str, size: int = 60) -> str:
    text = " ".join(text.split())
    return text if len(text) <= size else text[: size - 3] + "..."


class _Parser:
    """Recursive descent over the tokens of one entity instance body."""

    def __init__(self, tokens, error):
        self.tokens, self.i, self.error = tokens, 0, error

    def peek(self):
        return self.tokens[self.i] if self.i < len(self.tokens) else (None, None)

    def take(self, kind=None, text=None):
        token = self.peek()
        if token[0] is None or (kind and token[0] != kind) or (text and token[1] != text):
            want = text or kind
            raise self.error(f"{want!r} expected, found {token[1]!r}" if token[0] else f"{want!r} expected at the end")
        self.i += 1
        return token

    def instance(self, number: int) -> _Instance:
        if self.peek() == ("punct", "("):
            self.take()
            parts = []
            while self.peek() != ("punct", ")"):
                keyword = self.take("keyword")[1].upper()
                parts.append((keyword, self.arguments()))
            self.take("punct", ")")
            if not parts:
                raise self.error("empty complex entity instance")
            result = _Instance(number, parts, True)
        else:
            keyword = self.take("keyword")[1].upper()
            result = _Instance(number, [(keyword, self.arguments())], False)
        if self.i != len(self.tokens):
            raise self.error(f"unexpected {self.tokens[self.i][1]!r} after the entity")
        return result

    def arguments(self) -> list:
        self.take("punct", "(")
        values = []
        if self.peek() == ("punct", ")"):
            self.take()
            return values
        while True:
            values.append(self.value())
            kind, text = self.take("punct")
            if text == ")":
                return values
            if text != ",":
                raise self.error(f"',' or ')' expected, found {text!r}")

    def value(self):
        kind, text = self.peek()
        if kind == "punct" and text == "(":
            return self.arguments()
        self.take()
        if kind == "string":
            return _decode(text)
        if kind == "ref":
            return Ref(int(text[1:]))
        if kind == "enum":
            return Enum(text[1:-1].upper())
        if kind == "real":
            return float(text)
        if kind == "integer":
            return int(text)
        if kind == "binary":
            return Binary(text[1:-1])
        if kind == "keyword":
            inner = self.arguments()
            if len(inner) != 1:
                raise self.error(f"typed parameter {text}(...) must hold one value, got {len(inner)}")
            return Typed(text.upper(), inner[0])
        if text == "$":
            return None
        if text == "*":
            return DERIVED
        raise self.error(f"a value expected, found {text!r}")


# ---------------------------------------------------------------- the curve
_BSPLINE = re.compile(r"\bB_SPLINE_CURVE_WITH_KNOTS\s*\(", re.I)
_STRING = re.compile(r"'(?:[^']|'')*'")
_OTHER_SPLINES = re.compile(r"\b(B_SPLINE_CURVE|BEZIER_CURVE|UNIFORM_CURVE|QUASI_UNIFORM_CURVE)\s*\(", re.I)


def _integer(step: _StepFile, where: str, what: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise step.error(f"{where}: {what} must be an integer, got {shown(value)}")
    return value


def _number(step: _StepFile, where: str, what: str, value) -> float:
    if isinstance(value, Typed):
        value = value.value
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise step.error(f"{where}: {what} must be a number, got {shown(value)}")
    try:
        number = float(value)
    except OverflowError:  # an integer of hundreds of digits (tests/test_analyze_fuzz.py)
        raise step.error(f"{where}: {what} = {shown(value)} is beyond double precision") from None
    if not math.isfinite(number):
        raise step.error(f"{where}: {what} = {shown(value)} must be a finite number")
    return number


def _numbers(step: _StepFile, where: str, what: str, value) -> list[float]:
    if not isinstance(value, list):
        raise step.error(f"{where}: {what} must be a list, got {value!r}")
    return [_number(step, where, what, v) for v in value]


def _curve_fields(step: _StepFile, instance: _Instance) -> dict:
    """Name, degree, point references, multiplicities, knots and weights of a B-spline instance."""
    where = f"#{instance.number} B_SPLINE_CURVE_WITH_KNOTS" + (" (complex instance)" if instance.complex else "")
    if not instance.complex:
        params = instance["B_SPLINE_CURVE_WITH_KNOTS"]
        if len(params) != 9:
            raise step.error(f"{where}: 9 parameters expected, got {len(params)}")
        name, degree, points, _form, _closed, _self, mults, knots, _spec = params
        weights = None
    else:
        for keyword in ("B_SPLINE_CURVE", "B_SPLINE_CURVE_WITH_KNOTS"):
            if keyword not in instance:
                raise step.error(f"{where}: a complex B-spline instance needs {keyword}(...)")
        base, with_knots = instance["B_SPLINE_CURVE"], instance["B_SPLINE_CURVE_WITH_KNOTS"]
        if len(base) != 5 or len(with_knots) != 3:
            raise step.error(f"{where}: B_SPLINE_CURVE needs 5 parameters and B_SPLINE_CURVE_WITH_KNOTS 3, "
                             f"got {len(base)} and {len(with_knots)}")
        degree, points = base[0], base[1]
        mults, knots = with_knots[0], with_knots[1]
        name = (instance.get("REPRESENTATION_ITEM") or [""])[0]
        weights = None
        if "RATIONAL_B_SPLINE_CURVE" in instance:
            rational = instance["RATIONAL_B_SPLINE_CURVE"]
            if len(rational) != 1:
                raise step.error(f"{where}: RATIONAL_B_SPLINE_CURVE needs 1 parameter, got {len(rational)}")
            weights = _numbers(step, where, "weights", rational[0])
    degree = _integer(step, where, "degree", degree)
    if not isinstance(points, list) or not points or not all(isinstance(p, Ref) for p in points):
        raise step.error(f"{where}: the control points must be a list of entity references, got {points!r}")
    if not isinstance(mults, list):
        raise step.error(f"{where}: the knot multiplicities must be a list, got {mults!r}")
    mults = [_integer(step, where, "a knot multiplicity", m) for m in mults]
    knots = _numbers(step, where, "knots", knots)
    if len(mults) != len(knots) or any(m < 1 for m in mults):
        raise step.error(f"{where}: {len(knots)} distinct knots need as many multiplicities >= 1, got {mults}")
    return {"where": where, "name": name if isinstance(name, str) else "", "degree": degree,
            "points": points, "mults": mults, "knots": knots, "weights": weights}


def _check_size(step: _StepFile, number: int, bare: str, keyword: str = "B_SPLINE_CURVE_WITH_KNOTS") -> None:
    """Refuse spline instance ``number`` if its text (``bare``: strings emptied) holds more than the limits allow.

    Counted on the text, before the instance is parsed: its references are
    its control points, and its list items (the commas between them) are
    its control points, weights, multiplicities and distinct knots.
    """
    limits = step.limits
    refs = bare.count("#")
    if refs > limits.max_control_points:
        raise step.error(f"#{number} {keyword} has {refs} control points, "
                         + over_limit("max_control_points", limits))
    items = bare.count(",") + 1
    most = 2 * limits.max_control_points + 2 * limits.max_knots + 16
    if items > most:
        raise step.error(f"#{number} {keyword} has {items} parameters and list items, more than "
                         f"the {most} of a curve of max_control_points = {limits.max_control_points} and "
                         f"max_knots = {limits.max_knots} (a reader reads more with limits=dataclasses.replace("
                         "easement.limits.LIMITS, max_control_points=..., max_knots=...))")


def _first_curve(step: _StepFile) -> int | None:
    """The number of the first B_SPLINE_CURVE_WITH_KNOTS instance, checked for its size before it is parsed."""
    for n, body in step.bodies.items():
        if not _BSPLINE.search(body):
            continue
        bare = _STRING.sub("''", body)
        if not _BSPLINE.search(bare):  # the keyword was inside a string
            continue
        _check_size(step, n, bare)
        if "B_SPLINE_CURVE_WITH_KNOTS" in step[n]:
            return n
    return None


def _point(step: _StepFile, ref: Ref, where: str) -> list[float]:
    instance = step[ref]
    if instance.complex or "CARTESIAN_POINT" not in instance:
        raise step.error(f"{where}: control point #{ref} is a {instance.keywords()}, unsupported "
                         "(only CARTESIAN_POINT is read)")
    params = instance["CARTESIAN_POINT"]
    if len(params) != 2:
        raise step.error(f"#{ref} CARTESIAN_POINT: 2 parameters expected, got {len(params)}")
    coordinates = _numbers(step, f"#{ref} CARTESIAN_POINT", "coordinates", params[1])
    if len(coordinates) not in (2, 3):
        raise step.error(f"#{ref} CARTESIAN_POINT: 2 or 3 coordinates expected, got {len(coordinates)}")
    return coordinates


# ------------------------------------------------------------------ units
def _flat_refs(value):
    if isinstance(value, Ref):
        yield value
    elif isinstance(value, list):
        for v in value:
            yield from _flat_refs(v)
    elif isinstance(value, Typed):
        yield from _flat_refs(value.value)


def _length_factor(step: _StepFile, ref: Ref, depth: int = 0) -> Fraction:
    """Metres per unit of the length unit ``ref``, as an exact fraction of its decimal data."""
    if depth > 8:
        raise step.error(f"#{ref}: length unit defined in a loop of conversions")
    unit = step[ref]
    where = f"#{ref} {unit.keywords()}"
    if "SI_UNIT" in unit:
        params = unit["SI_UNIT"]
        if len(params) < 2:
            raise step.error(f"{where}: SI_UNIT needs a prefix and a name")
        prefix, name = params[-2], params[-1]
        if not isinstance(name, Enum) or name != "METRE":
            raise step.error(f"{where}: length unit {name!r} is not METRE")
        if prefix is None:
            return Fraction(1)
        if not isinstance(prefix, Enum) or prefix not in SI_PREFIXES:
            raise step.error(f"{where}: unknown SI prefix {prefix!r}; valid: {', '.join(SI_PREFIXES)}")
        return SI_PREFIXES[prefix]
    if "CONVERSION_BASED_UNIT" in unit:
        params = unit["CONVERSION_BASED_UNIT"]
        if len(params) != 2 or not isinstance(params[1], Ref):
            raise step.error(f"{where}: CONVERSION_BASED_UNIT(name, conversion factor) expected")
        measure = step[params[1]]
        mwu = next((measure[k] for k in measure if k.endswith("MEASURE_WITH_UNIT")), None)
        if mwu is None or len(mwu) != 2 or not isinstance(mwu[1], Ref):
            raise step.error(f"#{params[1]}: a LENGTH_MEASURE_WITH_UNIT(value, unit) expected for the "
                             f"conversion factor of {params[0]!r}, got {measure.keywords()}")
        value = _number(step, f"#{params[1]}", "conversion factor", mwu[0])
        if not (math.isfinite(value) and value > 0):
            raise step.error(f"#{params[1]}: conversion factor {value!r} must be a positive number")
        return Fraction(repr(value)) * _length_factor(step, mwu[1], depth + 1)
    raise step.error(f"{where}: unsupported length unit (SI_UNIT or CONVERSION_BASED_UNIT expected)")


def _is_length_unit(step: _StepFile, ref: Ref) -> bool:
    unit = step[ref]
    if "LENGTH_UNIT" in unit:
        return True
    si = unit.get("SI_UNIT")
    return bool(si) and si[-1] == "METRE"


def _context_unit(step: _StepFile, number: int) -> Fraction | None:
    """Metres per length unit of representation context ``number``, or None if it gives none."""
    params = step[number].get("GLOBAL_UNIT_ASSIGNED_CONTEXT")
    if not params or not isinstance(params[-1], list):
        return None
    units = [r for r in params[-1] if isinstance(r, Ref) and _is_length_unit(step, r)]
    if not units:
        return None
    return _length_factor(step, units[0])


def _curve_unit(step: _StepFile, curve: int) -> tuple[Fraction, int]:
    """Metres per length unit for the curve, and the context that says so."""
    contexts = [n for n, body in step.bodies.items() if "GLOBAL_UNIT_ASSIGNED_CONTEXT" in body.upper()]
    factors = {}
    for n in contexts:
        factor = _context_unit(step, n)
        if factor is not None:
            factors[n] = factor
    if not factors:
        raise step.error("no length unit: no representation context has a GLOBAL_UNIT_ASSIGNED_CONTEXT "
                         "with a LENGTH_UNIT")
    if len(set(factors.values())) == 1:
        return next(iter(factors.values())), next(iter(factors))
    # Contexts disagree: walk up from the curve to the representation that holds it.
    users: dict[int, list[int]] = {}
    for n, body in step.bodies.items():
        for ref in set(re.findall(r"#(\d+)", body)):
            users.setdefault(int(ref), []).append(n)
    queue, seen = deque([curve]), {curve}
    while queue:
        for user in users.get(queue.popleft(), []):
            if user in seen:
                continue
            seen.add(user)
            for ref in _flat_refs(list(step[user].values())):
                if ref in factors:
                    return factors[ref], ref
            queue.append(user)
    raise step.error(f"the representation contexts give different length units and none holds #{curve}")


def _check_trims(step: _StepFile, curve: int, first: float, last: float) -> None:
    for n, body in step.bodies.items():
        if "TRIMMED_CURVE" not in body.upper() or f"#{curve}" not in body:
            continue
        params = step[n].get("TRIMMED_CURVE")
        if not params or len(params) != 6 or params[1] != curve:
            continue
        values = [v.value for trim in params[2:4] if isinstance(trim, list)
                  for v in trim if isinstance(v, Typed) and v.keyword == "PARAMETER_VALUE"]
        tol = 1e-12 * (last - first)
        if any(not isinstance(v, (int, float)) or min(abs(v - first), abs(v - last)) > tol for v in values):
            raise step.error(f"#{curve} is trimmed by #{n} TRIMMED_CURVE to parameters {values} inside its "
                             f"knot range [{first!r}, {last!r}]; easement reads whole splines only")


def read_step(path, *, limits: Limits = LIMITS) -> SplineData:
    """Read the first B-spline curve of a STEP file, in metres.

    Parameters
    ----------
    path : str or os.PathLike
        A STEP (ISO 10303-21) file of any application protocol.
    limits : Limits
        Bounds on the file (``max_file_bytes``, ``max_entities``) and on the
        curve (``max_control_points``, ``max_knots`` with multiplicities,
        ``max_degree``), checked before any list is expanded.

    Returns
    -------
    SplineData
        Degree, full knot vector (on the file's own parameter domain),
        control points ``(N + 1, 2)`` in metres, or ``(N + 1, 3)`` if any z
        is non-zero, weights (``None`` for a non-rational curve) and
        ``source``: the file, the entity and its name, and the length unit.

    Notes
    -----
    The curve is the first instance, in file order, of
    ``B_SPLINE_CURVE_WITH_KNOTS`` (simple, or complex with
    ``RATIONAL_B_SPLINE_CURVE``).  Coordinates are converted to metres by the
    length unit of the representation context that holds the curve (if the
    file's contexts all agree, that one); the conversion is applied as an
    exact fraction of the file's decimal data (a millimetre file is divided by
    1000, not multiplied by 0.001).

    Raises
    ------
    FormatError
        If the file is missing, not a regular file, larger than the limits
        allow, not ISO 10303-21, malformed (the message
        names the entity), cut short, has no B-spline curve with knots
        (or only forms easement does not read), or no length unit, or if the
        curve is not a valid clamped B-spline or is trimmed to part of its
        knot range.
    """
    step = _StepFile(path, limits)
    found = _first_curve(step)
    if found is None:
        other = next((n for n, body in step.bodies.items() if _OTHER_SPLINES.search(body)
                      and _check_size(step, n, _STRING.sub("''", body), "spline") is None
                      and step.keywords_of(n) & {"B_SPLINE_CURVE", "BEZIER_CURVE", "UNIFORM_CURVE",
                                                 "QUASI_UNIFORM_CURVE"}), None)
        if other is not None:
            raise step.error(f"#{other} is a {step[other].keywords()}, unsupported: easement reads "
                             "B_SPLINE_CURVE_WITH_KNOTS")
        raise step.error("no B_SPLINE_CURVE_WITH_KNOTS entity")
    fields = _curve_fields(step, step[found])
    where = fields["where"]
    if len(fields["points"]) > limits.max_control_points:
        raise step.error(f"{where}: {len(fields['points'])} control points, "
                         + over_limit("max_control_points", limits))
    total = sum(fields["mults"])  # before np.repeat: a multiplicity of 10**9 is 8 GB of knots
    if total > limits.max_knots:
        raise step.error(f"{where}: the knot multiplicities (largest {max(fields['mults'])}) add up to {total} "
                         "knots, " + over_limit("max_knots", limits))
    points = [_point(step, ref, where) for ref in fields["points"]]
    if len({len(p) for p in points}) != 1:
        raise step.error(f"{where}: the control points mix 2-D and 3-D coordinates")
    knots = np.repeat(fields["knots"], fields["mults"])
    degree = fields["degree"]
    if knots.size != len(points) + degree + 1:
        raise step.error(f"{where}: {len(points)} control points of degree {degree} need "
                         f"{len(points) + degree + 1} knots with multiplicity, got {knots.size}")
    weights = fields["weights"]
    if weights is not None and len(weights) != len(points):
        raise step.error(f"{where}: {len(points)} weights expected, got {len(weights)}")
    factor, context = _curve_unit(step, found)
    xyz = np.array(points, dtype=float)
    xyz = xyz * float(factor.numerator) / float(factor.denominator) if max(
        factor.numerator, factor.denominator) < 2**53 else xyz * float(factor)
    if xyz.shape[1] == 3 and not np.any(xyz[:, 2]):
        xyz = xyz[:, :2]
    if knots.size and np.all(np.diff(knots) >= 0):
        _check_trims(step, found, float(knots[0]), float(knots[-1]))
    unit = "m" if factor == 1 else f"{float(factor)!r} m"
    source = f"{step.name}: {where} {fields['name']!r} (length unit {unit}, context #{context})"
    try:
        return SplineData(degree, knots, xyz, weights, source=source, limits=limits)
    except EasementError as err:
        raise step.error(f"{where}: {err}") from None

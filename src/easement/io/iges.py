r"""IGES 5.3 files: a placed transition curve as an exact rational B-spline entity, and back.

:func:`write_iges` writes a :class:`~easement.placement.PlacedCurve` as one
entity 126 (rational B-spline curve) in metres; :func:`read_iges` reads the
first entity 126 of any IGES file into a
:class:`~easement.nurbs.SplineData`, in metres.  Both are written here, on
the standard alone: no dependency.

What :func:`write_iges` writes
------------------------------
The fixed-format ASCII file of IGES 5.3: lines of exactly 80 characters,
columns 1–72 data, column 73 the section letter, columns 74–80 the
sequence number, in five sections:

* **Start** (``S``): a readable description of the curve.
* **Global** (``G``): parameter delimiter ``1H,``, record delimiter ``1H;``,
  the product's name, the file's name, easement as the sending system,
  32-bit integers, IEEE single (38, 6) and double (308, 15) precision,
  model space scale 1.0, **units flag 6 and units name 1HM (metres)**, one
  line weight of 0.001 m, the time stamp (``15HYYYYMMDD.HHNNSS``), the
  resolution :data:`RESOLUTION` m, the largest coordinate, IGES version flag
  11 (5.3) and drafting standard 0 (none).
* **Directory Entry** (``D``): two lines of ten 8-column fields for the
  curve: entity type 126, its first Parameter Data line, status
  ``00000000`` (visible, independent, geometry), parameter line count, form
  0, and the first 8 characters of the name as entity label.
* **Parameter Data** (``P``): columns 1–64 data, columns 66–72 the
  entity's Directory Entry pointer.  Entity 126: K = N (control points − 1),
  M = degree, PROP1 = 1 (planar), PROP2 = 0 (open; 1 only if the first and
  last control points are equal), PROP3 = 1 (polynomial: the weights are all
  1.0), PROP4 = 0 (non-periodic), the full knot sequence, the weights, the
  control points (easting, northing, 0), the parameter range V0 = 0,
  V1 = Δ, and the unit normal (0, 0, 1) of the curve's plane.
* **Terminate** (``T``): the line count of each section.

**Knot domain [0, Δ]**: the knots are Δ times the curve's knots on [0, 1],
so the spline's parameter *is* the local abscissa x in metres, as in the DXF
and STEP files; the point at parameter u is ``placed.point(u)``.  Every real
is Python's shortest round-trip form (:func:`repr`, at most 17 significant
digits) with a decimal point, and a ``D`` (double precision) exponent where
it needs one (``1.D-07``): reading it back gives the same double.  No
parameter is split across lines except Hollerith strings longer than a line.
Text is ASCII: accented letters lose their accents (``Übergang`` →
``Ubergang``), other characters become ``?``.

The file is written atomically (:func:`~easement.io.atomic.atomic_path`): on
any error the target is untouched and no temporary file is left.

What :func:`read_iges` reads
----------------------------
A parser of the fixed ASCII form (not the compressed or binary forms) that
takes the delimiters and the units from the Global section, and the first
entity 126 that is not a curve in a surface's parameter space (entity use
flag 05) from the Directory Entry and Parameter Data sections.  A
transformation matrix (entity 124) that the curve points to is applied to
its control points (a B-spline is invariant under affine maps), then the
coordinates are converted to metres by the units flag (:data:`UNITS`;
flag 3 names the unit in the units name).  The model space scale is not
applied, as CAD readers do not.

The reader keeps to its ``limits`` (:class:`~easement.limits.Limits`): a
regular file of at most ``max_file_bytes`` (:func:`easement.io.files.read_bytes`),
at most ``max_entities`` Directory Entries, and a curve whose K + 1 control
points, K + M + 2 knots and degree M are within ``max_control_points``,
``max_knots`` and ``max_degree``, checked on its first two parameters before
the others are parsed.
"""

from __future__ import annotations

import datetime as _dt
import math
import re
import unicodedata
from fractions import Fraction

import numpy as np

from ..errors import EasementError, FormatError
from ..limits import LIMITS, Limits
from ..placement import PlacedCurve
from .atomic import file_path
from .files import over_limit, read_bytes
from .header import header_arguments, write_cad_file
from ..nurbs import SplineData

__all__ = ["write_iges", "read_iges", "iges_text", "UNITS", "UNIT_NAMES", "RESOLUTION", "IGES_VERSION"]

#: IGES version flag of the Global section: 11 is IGES 5.3.
IGES_VERSION = 11

#: Minimum user-intended resolution written in the Global section, metres.
RESOLUTION = 1e-7

#: Units flag (Global parameter 14) → (units name, metres per unit, exact).
UNITS = {
    1: ("IN", Fraction(254, 10000)),
    2: ("MM", Fraction(1, 1000)),
    4: ("FT", Fraction(3048, 10000)),
    5: ("MI", Fraction(1609344, 1000)),
    6: ("M", Fraction(1)),
    7: ("KM", Fraction(1000)),
    8: ("MIL", Fraction(254, 10**7)),
    9: ("UM", Fraction(1, 10**6)),
    10: ("CM", Fraction(1, 100)),
    11: ("UIN", Fraction(254, 10**10)),
}

#: Units name (Global parameter 15, for units flag 3) → metres per unit.
UNIT_NAMES = {name: factor for name, factor in UNITS.values()} | {"INCH": UNITS[1][1]}

_SECTIONS = "SGDPT"


# ==================================================================== write
def _real(value: float) -> str:
    """An IGES real with the same double: ``repr`` with a '.' and a ``D`` exponent.

    >>> [_real(v) for v in (431250.5, 1.0, 1e-07, -2.5e+16, 0.0)]
    ['431250.5', '1.0', '1.D-07', '-2.5D+16', '0.0']
    """
    text = repr(float(value))
    if "e" in text:
        mantissa, exponent = text.split("e")
        if "." not in mantissa:
            mantissa += "."
        return f"{mantissa}D{exponent}"
    return text


def _ascii(text: str) -> str:
    """``text`` in printable ASCII: accents dropped, anything else ``?``.

    >>> _ascii("Übergang – km 12")
    'Ubergang ? km 12'
    """
    out = []
    for char in unicodedata.normalize("NFKD", text):
        if unicodedata.combining(char):
            continue
        out.append(char if 32 <= ord(char) <= 126 else "?")
    return "".join(out)


def _hollerith(text: str) -> str:
    """A Hollerith string ``nHtext``; the empty string is the empty (default) field."""
    return f"{len(text)}H{text}" if text else ""


def _pack(fields: list[str], width: int, record_delimiter: str = ";") -> list[str]:
    """Free-format fields joined by ',' and ended by ``record_delimiter``, packed into lines.

    A field never spans two lines, except a Hollerith string longer than
    the room on a line: it fills the line to the last column and goes on
    in the next.
    """
    tokens = [f + "," for f in fields[:-1]] + [fields[-1] + record_delimiter]
    lines, line = [], ""
    for token in tokens:
        if len(line) + len(token) <= width:
            line += token
        elif len(token) <= width:
            lines.append(line)
            line = token
        else:  # a long Hollerith string: continue it from column to column
            room = width - len(line)
            lines.append(line + token[:room])
            token = token[room:]
            while len(token) > width:
                lines.append(token[:width])
                token = token[width:]
            line = token
    lines.append(line)
    return lines


def _timestamp(when: _dt.datetime) -> str:
    return _hollerith(when.strftime("%Y%m%d.%H%M%S"))


def iges_text(placed: PlacedCurve, *, name: str | None = None, filename: str = "transition.iges",
              timestamp: _dt.datetime | None = None) -> str:
    """The text of the IGES file :func:`write_iges` writes (see the module documentation).

    Parameters
    ----------
    placed : PlacedCurve or TransitionCurve
    name : str, optional
        Name of the product and of the curve; default ``placed.name``.
    filename : str
        The file name given in the Global section.
    timestamp : datetime, optional
        The time stamps of the Global section; default now (local time).

    Returns
    -------
    str
        The whole file: lines of 80 characters, each ending in ``\\n``.
    """
    from .. import __version__

    placed, name, timestamp = header_arguments(placed, name, timestamp, default_time=_dt.datetime.now)
    nurbs = placed.nurbs()
    curve = placed.curve
    knots = curve.delta * np.asarray(nurbs.knots, dtype=float)  # parameter = local abscissa x, metres
    points = np.asarray(nurbs.control_points, dtype=float)
    weights = np.asarray(nurbs.weights, dtype=float)
    label = _ascii(name)
    system = f"easement {__version__}"

    start = [f"easement {__version__}: transition curve {label}",
             f"{curve.form} of degree {curve.degree}, delta = {curve.delta!r} m, as one entity 126",
             "(rational B-spline curve) in metres: x = easting, y = northing, z = 0;",
             "knots on [0, delta]: the curve parameter is the local abscissa x (m)."]
    start_lines = []
    for text in start:
        start_lines.extend(text[i:i + 72] for i in range(0, len(text), 72))

    max_coordinate = float(np.max(np.abs(points)))
    global_fields = [
        "1H,", "1H;", _hollerith(label), _hollerith(_ascii(filename)), _hollerith(system), _hollerith(system),
        "32", "38", "6", "308", "15", _hollerith(label), "1.0", "6", _hollerith("M"), "1", _real(0.001),
        _timestamp(timestamp), _real(RESOLUTION), _real(max_coordinate), "", "", str(IGES_VERSION), "0",
        _timestamp(timestamp),
    ]
    global_lines = _pack(global_fields, 72)

    closed = int(np.array_equal(points[0], points[-1]))
    polynomial = int(np.all(weights == weights[0]))
    count = points.shape[0]
    parameters = ["126", str(count - 1), str(nurbs.degree), "1", str(closed), str(polynomial), "0"]
    parameters += [_real(k) for k in knots]
    parameters += [_real(w) for w in weights]
    for e, n in points:
        parameters += [_real(e), _real(n), _real(0.0)]
    parameters += [_real(knots[0]), _real(knots[-1]), _real(0.0), _real(0.0), _real(1.0)]
    de_number = 1
    pd_lines = [f"{line:<64} {de_number:7d}" for line in _pack(parameters, 64)]

    entity_label = label.strip()[:8]
    de_fields_1 = [126, 1, 0, 0, 0, 0, 0, 0, "00000000"]
    de_fields_2 = [126, 0, 0, len(pd_lines), 0, "", "", entity_label, 0]
    de_lines = ["".join(f"{str(f):>8}" for f in de_fields_1), "".join(f"{str(f):>8}" for f in de_fields_2)]

    out = []
    for section, lines in (("S", start_lines), ("G", global_lines), ("D", de_lines), ("P", pd_lines)):
        out.extend(f"{data:<72}{section}{i:07d}" for i, data in enumerate(lines, start=1))
    counts = "".join(f"{s}{n:7d}" for s, n in zip("SGDP", map(len, (start_lines, global_lines, de_lines,
                                                                    pd_lines))))
    out.append(f"{counts:<72}T{1:07d}")
    return "\n".join(out) + "\n"


def write_iges(path, placed: PlacedCurve, *, name: str | None = None,
               timestamp: _dt.datetime | None = None) -> None:
    """Write a placed transition curve to an IGES 5.3 file as an exact B-spline, in metres.

    See the module documentation for what the file holds.  The spline's knots
    are ``Δ · curve.knots`` (domain [0, Δ]): its parameter is the local
    abscissa x in metres, and its control points are ``placed.control_points``
    with z = 0.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write (``.iges`` or ``.igs`` by convention; replaced if it exists).
    placed : PlacedCurve or TransitionCurve
        The curve and its map placement; a bare curve is written with the
        default :class:`~easement.placement.Placement`.
    name : str, optional
        Name of the product (Global section) and entity label (its first 8
        characters); default ``placed.name``.
    timestamp : datetime, optional
        The time stamps of the Global section; default now (local time).
        Give one for reproducible files.

    Raises
    ------
    EasementError
        Bad arguments, or the file cannot be written; the target is then untouched.
    """
    write_cad_file(path, placed, iges_text, "IGES", name=name, timestamp=timestamp)


# ===================================================================== read
_HOLLERITH = re.compile(r"(\d+)H")


class _Hollerith(str):
    """A string parameter (as opposed to a number still in its text form)."""


class _Reader:
    def __init__(self, path, limits: Limits = LIMITS):
        self.name = file_path(path)
        self.limits = limits
        raw = read_bytes(self.name, what="IGES file", limits=limits)
        text = raw.decode("latin-1")
        lines = re.split(r"\r\n|\r|\n", text)  # not str.splitlines: a Hollerith string may hold \x0c or \x85
        if len(lines) == 1 and len(text) > 80 and len(text) % 80 == 0:  # records without line breaks
            lines = [text[i:i + 80] for i in range(0, len(text), 80)]
        while lines and not lines[-1].strip():
            lines.pop()
        self.sections: dict[str, list[str]] = {s: [] for s in _SECTIONS}
        order = ""
        for number, line in enumerate(lines, start=1):
            if len(line) < 73 or len(line) > 80:
                raise self.error(f"line {number} has {len(line)} characters; IGES lines have 80, with the "
                                 "section letter in column 73")
            letter = line[72]
            if letter in "BC":
                raise self.error(f"line {number}: the {'binary' if letter == 'B' else 'compressed'} form of "
                                 "IGES is not supported (only the fixed ASCII form)")
            if letter not in _SECTIONS:
                raise self.error(f"line {number}: section letter {letter!r} in column 73; valid: S, G, D, P, T")
            if not order or order[-1] != letter:
                if letter in order or (order and _SECTIONS.index(letter) < _SECTIONS.index(order[-1])):
                    raise self.error(f"line {number}: section {letter} out of order (sections run S, G, D, P, T)")
                order += letter
            self.sections[letter].append(line.ljust(80))
        if not lines:
            raise self.error("empty file")
        names = {"G": "Global", "D": "Directory Entry", "P": "Parameter Data", "T": "Terminate"}
        for letter, section in names.items():
            if not self.sections[letter]:
                raise self.error(f"no {section} section ({letter} in column 73)")
        self._check_terminate()

    def error(self, message: str) -> FormatError:
        return FormatError(f"IGES file {self.name!r}: {message}")

    def _check_terminate(self) -> None:
        line = self.sections["T"][0]
        for i, letter in enumerate("SGDP"):
            field = line[8 * i: 8 * i + 8]
            if field[0] != letter or not field[1:].strip().isdigit():
                raise self.error(f"Terminate section {line[:32].rstrip()!r}: 'S      n' 'G      n' 'D      n' "
                                 "'P      n' expected")
            if int(field[1:]) != len(self.sections[letter]):
                raise self.error(f"Terminate section counts {int(field[1:])} {letter} lines, the file has "
                                 f"{len(self.sections[letter])} (is it cut short?)")

    # ------------------------------------------------------------ free format
    def fields(self, text: str, pos: int, where: str, pd: str, rd: str, most: int | None = None) -> list:
        """Free-format fields from ``pos`` to the record delimiter: Holleriths as strings, the rest as text.

        With ``most``, stop after that many fields (the record may go on).
        """
        out = []
        delimiter = re.compile(f"[{re.escape(pd)}{re.escape(rd)}]")
        while most is None or len(out) < most:
            while pos < len(text) and text[pos] == " ":
                pos += 1
            m = _HOLLERITH.match(text, pos)
            if m:
                size = int(m.group(1))
                value = text[m.end(): m.end() + size]
                if len(value) < size:
                    raise self.error(f"{where}: Hollerith string {text[pos:pos + 20]!r}... runs past the end")
                out.append(_Hollerith(value))
                pos = m.end() + size
                while pos < len(text) and text[pos] == " ":
                    pos += 1
                if pos >= len(text) or text[pos] not in (pd, rd):
                    raise self.error(f"{where}: delimiter expected after Hollerith string {value!r}")
            else:
                found = delimiter.search(text, pos)
                if found is None:
                    raise self.error(f"{where}: no record delimiter {rd!r} at the end")
                end = found.start()
                out.append(text[pos:end].strip())
                pos = end
            if text[pos] == rd:
                return out
            pos += 1
        return out

    def global_section(self) -> list:
        """The Global section's parameters, from the delimiters (1 and 2) on: strings and number texts."""
        text = "".join(line[:72] for line in self.sections["G"])
        pos, delimiters = 0, []
        for default in (",", ";"):
            while text.startswith(" ", pos):
                pos += 1
            if text.startswith("1H", pos) and pos + 2 < len(text):
                delimiters.append(text[pos + 2])
                pos += 3
            else:
                delimiters.append(default)
            while text.startswith(" ", pos):
                pos += 1
            # Field 1 ends with the parameter delimiter; field 2 with either delimiter.
            if pos >= len(text) or text[pos] not in delimiters:
                raise self.error(f"Global section {text[:24]!r}: the delimiters must be given as 1H, and 1H; "
                                 "(or left empty for those defaults)")
            if len(delimiters) == 1:
                pos += 1
        self.pd, self.rd = delimiters
        if self.pd == self.rd:
            raise self.error(f"Global section: parameter and record delimiters are both {self.pd!r}")
        if text[pos] == self.rd:
            return delimiters
        return delimiters + self.fields(text, pos + 1, "Global section", self.pd, self.rd)

    # --------------------------------------------------------- directory
    def directory(self) -> list[dict]:
        lines = self.sections["D"]
        if len(lines) % 2:
            raise self.error(f"Directory Entry section has {len(lines)} lines; entries take 2 lines each")
        if len(lines) // 2 > self.limits.max_entities:
            raise self.error(f"{len(lines) // 2} Directory Entries, " + over_limit("max_entities", self.limits))
        entries = []
        for i in range(0, len(lines), 2):
            first, second = lines[i], lines[i + 1]
            f1 = [first[8 * k: 8 * k + 8] for k in range(9)]
            f2 = [second[8 * k: 8 * k + 8] for k in range(9)]
            number = i + 1
            try:
                entity = int(f1[0])
                entry = {
                    "number": number, "type": entity, "pd": int(f1[1]),
                    "transform": int(f1[6]) if f1[6].strip() else 0,
                    "status": f1[8].strip().rjust(8, "0"),
                    "count": int(f2[3]), "form": int(f2[4]) if f2[4].strip() else 0,
                    "label": f2[7].strip(),
                }
            except ValueError:
                raise self.error(f"Directory Entry {number}: malformed fields {first[:72].rstrip()!r}") from None
            if _int(f2[0]) != entity:  # also a second line whose type field is not a number
                raise self.error(f"Directory Entry {number}: entity type {entity} on its first line, "
                                 f"{f2[0].strip()} on its second")
            entries.append(entry)
        return entries

    def parameters(self, entry: dict, most: int | None = None) -> list:
        """The parameters of ``entry`` (after its type); with ``most``, only the first ``most`` of them."""
        lines = self.sections["P"]
        start, count = entry["pd"], entry["count"]
        where = f"entity {entry['type']} (Directory Entry {entry['number']})"
        if start < 1 or count < 1 or start + count - 1 > len(lines):
            raise self.error(f"{where}: Parameter Data lines {start}..{start + count - 1} do not exist "
                             f"(the section has {len(lines)})")
        chunk = lines[start - 1: start - 1 + count]
        for k, line in enumerate(chunk):
            pointer = line[64:72].strip()
            if not pointer.isdigit() or int(pointer) != entry["number"]:
                raise self.error(f"Parameter Data line {start + k}: Directory Entry pointer {pointer!r} in "
                                 f"columns 66-72, {entry['number']} expected")
        text = "".join(line[:64] for line in chunk)
        values = self.fields(text, 0, where, self.pd, self.rd, None if most is None else most + 1)
        if not values or _int(values[0]) != entry["type"]:
            raise self.error(f"{where}: its Parameter Data start with {values[:1]}, not the entity type")
        return values[1:]


def _int(text):
    try:
        return int(text)
    except (TypeError, ValueError):
        return None


def _number(reader: _Reader, where: str, what: str, text) -> float:
    if isinstance(text, _Hollerith) or text in ("", None):
        raise reader.error(f"{where}: {what} must be a number, got {text!r}")
    try:
        value = float(text.replace("D", "E").replace("d", "e"))
    except ValueError:
        raise reader.error(f"{where}: {what} must be a number, got {text!r}") from None
    if not math.isfinite(value):
        raise reader.error(f"{where}: {what} must be finite, got {text!r}")
    return value


def _integer(reader: _Reader, where: str, what: str, text, valid=None) -> int:
    value = _int(text) if not isinstance(text, _Hollerith) else None
    if value is None or (valid is not None and value not in valid):
        hint = f"; valid: {', '.join(map(str, valid))}" if valid is not None else ""
        raise reader.error(f"{where}: {what} must be an integer, got {text!r}{hint}")
    return value


def _units(reader: _Reader, params: list) -> tuple[Fraction, str]:
    """Metres per model unit from the Global section's units flag (14) and name (15)."""
    flag_text = params[13] if len(params) > 13 else ""
    name = str(params[14]).strip().upper() if len(params) > 14 and params[14] else ""
    flag = 1 if flag_text == "" else _integer(reader, "Global section", "units flag (parameter 14)", flag_text,
                                              sorted(set(UNITS) | {3}))
    if flag == 3:
        if name not in UNIT_NAMES:
            raise reader.error(f"Global section: units flag 3 with units name {name!r}; valid names: "
                               f"{', '.join(UNIT_NAMES)}")
        return UNIT_NAMES[name], name
    return UNITS[flag][1], UNITS[flag][0]


def _transform(reader: _Reader, entries: dict, pointer: int, depth: int = 0) -> np.ndarray:
    """The 3 × 4 matrix [R | T] of transformation matrix entity 124 at ``pointer``, with its own chain."""
    if depth > 16:
        raise reader.error(f"Directory Entry {pointer}: transformation matrices point to each other in a loop")
    entry = entries.get(pointer)
    if entry is None or entry["type"] != 124:
        raise reader.error(f"transformation matrix pointer {pointer} is not an entity 124")
    where = f"entity 124 (Directory Entry {pointer})"
    params = reader.parameters(entry)
    if len(params) < 12:
        raise reader.error(f"{where}: 12 numbers expected, got {len(params)}")
    matrix = np.array([_number(reader, where, "matrix entry", p) for p in params[:12]]).reshape(3, 4)
    if entry["transform"]:
        outer = _transform(reader, entries, entry["transform"], depth + 1)
        matrix = np.hstack([outer[:, :3] @ matrix[:, :3], outer[:, :3] @ matrix[:, 3:] + outer[:, 3:]])
    return matrix


def _check_size(reader: _Reader, where: str, head: list) -> None:
    """Refuse a curve whose K and M (the first two parameters, ``head``) exceed the limits, before it is parsed."""
    if len(head) < 2:
        return  # too few parameters: the full parse says so
    k, degree = _int(head[0]), _int(head[1])
    if k is None or degree is None:
        return  # not integers: the full parse says so
    limits = reader.limits
    if degree > limits.max_degree:
        raise reader.error(f"{where}: degree M = {degree}, " + over_limit("max_degree", limits))
    if k + 1 > limits.max_control_points:
        raise reader.error(f"{where}: K = {k} is {k + 1} control points, " + over_limit("max_control_points", limits))
    if k + degree + 2 > limits.max_knots:
        raise reader.error(f"{where}: K = {k} and M = {degree} are {k + degree + 2} knots, "
                           + over_limit("max_knots", limits))


def read_iges(path, *, limits: Limits = LIMITS) -> SplineData:
    """Read the first rational B-spline curve (entity 126) of an IGES file, in metres.

    Parameters
    ----------
    path : str or os.PathLike
        An IGES file in the fixed ASCII form (any version).
    limits : Limits
        Bounds on the file (``max_file_bytes``, ``max_entities`` Directory
        Entries) and on the curve (``max_control_points``, ``max_knots``,
        ``max_degree``): K and M are read and checked before the rest of the
        entity's parameters.

    Returns
    -------
    SplineData
        Degree, full knot vector (on the file's own parameter domain),
        control points ``(N + 1, 2)`` in metres, or ``(N + 1, 3)`` if any z
        is non-zero, weights (``None`` if they are all equal: a polynomial
        curve, as PROP3 = 1 says) and ``source``: the file, the entity and its
        label, and the units.

    Notes
    -----
    Curves in a surface's parameter space (entity use flag 05) are skipped.
    A transformation matrix (entity 124) is applied; the model space scale is
    not.  The units conversion is an exact fraction (a millimetre file is
    divided by 1000).

    Raises
    ------
    FormatError
        If the file is missing, not a regular file, beyond the limits, not
        fixed-format IGES, malformed (the message
        names the line or entity), cut short (the Terminate counts disagree),
        has no entity 126, uses unknown units, or the curve's parameter range
        [V0, V1] is only part of its knot range, or the curve is not a valid
        clamped B-spline.
    """
    reader = _Reader(path, limits)
    params = reader.global_section()
    factor, unit = _units(reader, params)
    entries = reader.directory()
    by_number = {e["number"]: e for e in entries}
    curves = [e for e in entries if e["type"] == 126]
    model = [e for e in curves if e["status"][4:6] != "05"]
    if not model:
        if curves:
            raise reader.error("its entities 126 are all curves in a surface's parameter space (entity use 05)")
        types = sorted({e["type"] for e in entries})
        raise reader.error(f"no rational B-spline curve (entity 126); its entity types are {types}")
    entry = model[0]
    where = f"entity 126 (Directory Entry {entry['number']})"
    _check_size(reader, where, reader.parameters(entry, most=2))
    values = reader.parameters(entry)
    if len(values) < 6:
        raise reader.error(f"{where}: K, M and PROP1-4 expected, got {len(values)} parameters")
    k = _integer(reader, where, "K (parameter 1)", values[0])
    degree = _integer(reader, where, "M (parameter 2, the degree)", values[1])
    if degree < 1 or k < degree:
        raise reader.error(f"{where}: K = {k} and M = {degree} must satisfy K >= M >= 1")
    for i in range(4):  # PROP1-4 are flags: checked, not needed (the data decide planarity and weights)
        _integer(reader, where, f"PROP{i + 1}", values[2 + i], (0, 1))
    n_knots, n_points = k + degree + 2, k + 1
    needed = 6 + n_knots + n_points + 3 * n_points + 2
    if len(values) < needed:
        raise reader.error(f"{where}: K = {k} and M = {degree} need at least {needed} parameters, got "
                           f"{len(values)}")
    numbers = [_number(reader, where, f"parameter {i + 7}", v) for i, v in enumerate(values[6:needed])]
    knots = np.array(numbers[:n_knots])
    weights = np.array(numbers[n_knots:n_knots + n_points])
    xyz = np.array(numbers[n_knots + n_points:n_knots + 4 * n_points]).reshape(n_points, 3)
    v0, v1 = numbers[-2:]
    if np.any(weights <= 0):
        raise reader.error(f"{where}: weights must be positive, got {weights.tolist()}")
    first, last = float(knots[degree]), float(knots[-degree - 1])
    tol = 1e-12 * max(abs(last - first), 1e-300)
    if not (abs(v0 - first) <= tol and abs(v1 - last) <= tol):
        raise reader.error(f"{where}: parameter range [V0, V1] = [{v0!r}, {v1!r}] is not the knot range "
                           f"[{first!r}, {last!r}]; easement reads whole splines only")
    if entry["transform"]:
        matrix = _transform(reader, by_number, entry["transform"])
        xyz = xyz @ matrix[:, :3].T + matrix[:, 3]
    xyz = xyz * float(factor.numerator) / float(factor.denominator)  # small integers: one rounding each
    if not np.any(xyz[:, 2]):
        xyz = xyz[:, :2]
    if np.all(weights == weights[0]):
        weights = None  # polynomial (PROP3 = 1 says so, but the weights decide)
    label = f" {entry['label']!r}" if entry["label"] else ""
    source = f"{reader.name}: {where}{label} (units {unit})"
    try:
        return SplineData(degree, knots, xyz, weights, source=source, limits=limits)
    except EasementError as err:
        raise reader.error(f"{where}: {err}") from None

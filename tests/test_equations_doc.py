"""docs/equations.md covers every equation of the paper that the code cites.

Label convention (stated at the top of docs/equations.md): each of the paper's
numbered equations has a line that *starts* with ``**Eq. N**``.  The citations
collected from ``src/easement/**/*.py`` are ``Eq. N``, ``Eqs. N–M`` / ``Eqs. N-M``
(a range, every number in it) and lists such as ``Eqs. 2, 12`` or
``Eqs. 5–8 and 12–15``.  A number with a decimal point (``The NURBS Book,
Eq. 3.4``) belongs to another book and is not collected.

The page must also cite the paper (authors, year, journal), and no file of the
repository may still point to the old working note ``EQUATIONS.md``, except
docs/equations.md saying where it comes from.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "equations.md"
SRC = ROOT / "src" / "easement"

# Built by concatenation so that this file does not refer to the old note itself.
OLD_NOTE = "EQUATIONS" + ".md"

#: Files this change may not edit; they are reported to the lead instead.  While one of
#: them still cites the old note its check is an expected failure, afterwards it passes.
PENDING = {"README.md"}

_NUMBER = r"\d+(?![.,]?\d)"  # an integer, not the "3" of "3.4"
_ITEM = rf"{_NUMBER}(?:\s*[–-]\s*{_NUMBER})?"  # N or N–M
CITATION = re.compile(rf"\bEqs?\.\s*\(?({_ITEM}(?:\s*(?:,|and|or)\s*{_ITEM})*)")
LABEL = re.compile(r"^\*\*Eq\. (\d+)\*\*", re.MULTILINE)


def cited_numbers(text: str) -> set[int]:
    """The paper's equation numbers cited in ``text`` (ranges expanded)."""
    out: set[int] = set()
    for match in CITATION.finditer(text):
        for item in re.split(r"\s*(?:,|and|or)\s*", match.group(1)):
            ends = [int(v) for v in re.split(r"\s*[–-]\s*", item)]
            out.update(range(ends[0], ends[-1] + 1))
    return out


def labelled_numbers(text: str) -> set[int]:
    """The equation numbers that have a ``**Eq. N**`` line in ``text``."""
    return {int(v) for v in LABEL.findall(text)}


def code_citations() -> dict[int, list[str]]:
    where: dict[int, list[str]] = {}
    for path in sorted(SRC.rglob("*.py")):
        for number in cited_numbers(path.read_text(encoding="utf-8")):
            where.setdefault(number, []).append(str(path.relative_to(ROOT)))
    return where


def repository_files() -> list[Path]:
    """The tracked files (git), or the project's own folders where git is unavailable."""
    try:
        listed = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout
        names = [name for name in listed.decode("utf-8").split("\0") if name]
        return [ROOT / name for name in names if (ROOT / name).is_file()]
    except (OSError, subprocess.CalledProcessError):
        files = [ROOT / "README.md"]
        for folder in ("src", "docs", "tests"):
            files += [p for p in (ROOT / folder).rglob("*") if p.is_file() and ".egg-info" not in str(p)]
        return files


def test_the_citation_pattern():
    text = (
        "Eq. 5; Eqs. 5–7 and 12-13; Eqs. 2, 12; (Eq. 16); Eq. 15, r = 3; "
        "The NURBS Book, Eq. 3.4; quotient rule (Eq. 4.8)."
    )
    assert cited_numbers(text) == {2, 5, 6, 7, 12, 13, 15, 16}
    assert labelled_numbers("**Eq. 7** — curvature\nsee **Eq. 8**\n") == {7}


def test_the_code_cites_equations():
    # Guards the collection itself: the code is known to cite Eqs. 1-3, 5-16.
    assert {1, 2, 3, 7, 12, 14, 16} <= set(code_citations())


def test_every_cited_equation_is_in_the_doc():
    labels = labelled_numbers(DOC.read_text(encoding="utf-8"))
    missing = {n: files for n, files in code_citations().items() if n not in labels}
    assert not missing, (
        "equations cited in src/easement but without a '**Eq. N**' line in docs/equations.md: "
        + "; ".join(f"Eq. {n} (cited in {', '.join(files)})" for n, files in sorted(missing.items()))
    )


def test_the_doc_labels_each_equation_once_in_the_papers_numbering():
    numbers = LABEL.findall(DOC.read_text(encoding="utf-8"))
    assert len(numbers) == len(set(numbers)), "an equation is labelled twice"
    assert {int(v) for v in numbers} <= set(range(1, 17)), "the paper numbers its equations 1 to 16"


def test_the_doc_cites_the_paper():
    head = " ".join(DOC.read_text(encoding="utf-8")[:2000].replace(">", " ").split())  # blockquote, line breaks
    for needed in ("Sánchez-Reyes", "Chacón", "2018", "Journal of Surveying Engineering",
                   "Nonparametric Bézier Representation of Polynomial Transition Curves", "144(2)"):
        assert needed in head, f"docs/equations.md does not cite the paper near the top: {needed!r} missing"


def _refers(path: Path) -> bool:
    return OLD_NOTE.encode() in path.read_bytes()


def test_nothing_refers_to_the_old_note():
    offenders = [
        str(path.relative_to(ROOT))
        for path in repository_files()
        if path != DOC and path.name != Path(__file__).name and str(path.relative_to(ROOT)) not in PENDING
        and _refers(path)
    ]
    assert not offenders, f"files still citing {OLD_NOTE} instead of docs/equations.md: {offenders}"


@pytest.mark.parametrize("name", sorted(PENDING))
def test_pending_files_refer_to_the_doc(name):
    path = ROOT / name
    if path.is_file() and _refers(path):
        lines = [i for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1) if OLD_NOTE in line]
        pytest.xfail(f"{name} still cites {OLD_NOTE} on line(s) {lines}; it should cite docs/equations.md")

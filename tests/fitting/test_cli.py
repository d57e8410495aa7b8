"""easement fit on the command line: the summary, the spec (which easement alignment loads), the exports; bad input."""

import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from easement.cli import main

from .survey import curve, survey


@pytest.fixture(scope="module")
def points_csv(tmp_path_factory):
    rng = np.random.default_rng(2)
    points, _ = survey(curve(), rng, spacing=2.0, noise=0.005)
    path = tmp_path_factory.mktemp("fit") / "pts.csv"
    path.write_text("id,E,N\n" + "".join(f"{i},{e:.4f},{n:.4f}\n" for i, (e, n) in enumerate(points)))
    return path


@pytest.mark.slow
def test_fit_writes_the_spec_the_exports_and_the_json(points_csv, tmp_path, capsys):
    targets = [tmp_path / name for name in ("a.toml", "a.xml", "a.csv", "a.dxf")]
    status = main(["fit", str(points_csv), "--json", "--spec", str(targets[0]), "--offsets", str(tmp_path / "o.csv"),
                   *sum((["--export", str(t)] for t in targets[1:]), []), "--plot", str(tmp_path / "a.png")])
    assert status == 0
    summary = json.loads(capsys.readouterr().out)
    assert [e["kind"] for e in summary["elements"]] == ["line", "transition", "arc", "transition", "line"]
    assert set(summary["elements"][1]) == {"kind", "family", "start_station", "length", "start_radius", "end_radius",
                                           "start_easting", "start_northing", "bearing"}
    assert summary["residuals"]["rms"] == pytest.approx(0.005, rel=0.25)
    assert len(summary["residuals"]["elements"]) == 5 and summary["spec"]["element"][2]["type"] == "arc"
    assert all(t.exists() for t in targets) and (tmp_path / "a.png").stat().st_size > 0
    offsets = (tmp_path / "o.csv").read_text().splitlines()
    assert offsets[0] == "easting,northing,station,offset,element" and len(offsets) == summary["points"] + 1
    # the spec is an element-wise alignment spec: easement alignment lays it out
    assert main(["alignment", str(targets[0]), "--json"]) == 0
    route = json.loads(capsys.readouterr().out)
    assert len(route["elements"]) == 5


def test_bad_input_is_one_line(tmp_path, capsys):
    path = tmp_path / "p.csv"
    path.write_text("E,N\n1000,2000\n1010,oops\n1020,2003\n")
    assert main(["fit", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "northing" in err
    assert main(["fit", str(path), "--spec", str(tmp_path / "x.yaml")]) == 2
    assert "--spec" in capsys.readouterr().err


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.lists(st.one_of(st.floats(allow_nan=True, allow_infinity=True).map(repr),
                                   st.text(alphabet="0123456789.,;-eE xyNEa\t", max_size=8)),
                         min_size=0, max_size=4), max_size=7),
       st.sampled_from(["E,N", "easting northing", "", "x;y;z", "lat,lon"]))
def test_fuzz_the_reader_and_the_command(tmp_path, capsys, rows, header):
    path = tmp_path / "fuzz.csv"
    path.write_text(header + "\n" + "\n".join(",".join(r) for r in rows) + "\n")
    status = main(["fit", str(path)])
    out, err = capsys.readouterr()
    assert status in (0, 2)
    if status == 2:
        assert err.startswith("easement: error:") and err.count("\n") == 1

"""Reading survey points: text columns by name or position, DXF, LandXML, degrees refused, limits, route order."""

import numpy as np
import pytest

from easement.errors import FormatError
from easement.fitting.order import drop_repeats, route_order
from easement.fitting.points import parse_text, read_points


def test_columns_by_header_name_and_by_position():
    text = "# a survey\nid;Z;N;E\n1;100;2000;1000\n2;101;2001;1010\n3;102;2003;1020\n"
    survey = parse_text(text)
    assert survey.xy.tolist() == [[1000, 2000], [1010, 2001], [1020, 2003]] and survey.z.tolist() == [100, 101, 102]
    chosen = parse_text("1000 2000 5\n1010 2001 0\n1020 2003 10\n", columns={"easting": 1, "northing": 2,
                                                                            "station": 3})
    assert chosen.station.tolist() == [5, 0, 10]


@pytest.mark.parametrize("text, field", [
    ("E,N\n1000,2000\n1010,x\n1020,2003\n", "row[1].northing"),
    ("a,b\n1,2\n3,4\n5,6\n", "columns.easting"),
    ("E,N\n1000,2000\n1010\n1020,2003\n", "row[1]"),
    ("E,N\n1000,2000\n", "points"),
    ("latitude,longitude\n48.1,11.5\n48.2,11.6\n48.3,11.7\n", "columns.latitude"),
    ("11.50,48.10\n11.51,48.11\n11.52,48.12\n", "points"),
])
def test_bad_text_names_the_field(text, field):
    with pytest.raises(FormatError) as error:
        parse_text(text)
    assert error.value.field == field


def test_files_dxf_landxml_and_the_limits(tmp_path):
    ezdxf = pytest.importorskip("ezdxf")
    doc = ezdxf.new()
    doc.modelspace().add_lwpolyline([(1000.0, 2000.0), (1010.0, 2001.0), (1020.0, 2003.0)])
    doc.modelspace().add_point((1030.0, 2006.0, 5.0))
    doc.saveas(tmp_path / "s.dxf")
    assert read_points(tmp_path / "s.dxf").xy.tolist() == [[1000, 2000], [1010, 2001], [1020, 2003], [1030, 2006]]
    xml = ('<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" version="1.2"><Units><Metric '
           'linearUnit="meter"/></Units><CgPoints><CgPoint>2000 1000 5</CgPoint><CgPoint>2001 1010 5</CgPoint>'
           '<CgPoint>2003 1020 6</CgPoint></CgPoints></LandXML>')
    (tmp_path / "s.xml").write_text(xml)
    survey = read_points(tmp_path / "s.xml")
    assert survey.xy.tolist() == [[1000, 2000], [1010, 2001], [1020, 2003]] and survey.z.tolist() == [5, 5, 6]
    (tmp_path / "s.csv").write_text("E,N\n" + "".join(f"{1000 + i},{2000}\n" for i in range(10)))
    with pytest.raises(FormatError, match="max_points = 5"):
        read_points(tmp_path / "s.csv", max_points=5)
    with pytest.raises(FormatError, match="not a survey format"):
        read_points(tmp_path / "s.step")
    with pytest.raises(FormatError, match="folder"):
        read_points(tmp_path / "d.csv" if (tmp_path / "d.csv").mkdir() is None else None)


def test_route_order_and_repeats():
    rng = np.random.default_rng(0)
    s = np.linspace(0.0, 600.0, 301)
    xy = np.column_stack([300 * np.sin(s / 300), 300 * (1 - np.cos(s / 300))])
    order = route_order(xy[rng.permutation(len(xy))])
    shuffled = xy[rng.permutation(len(xy))]
    ordered = shuffled[route_order(shuffled)]
    steps = np.hypot(*np.diff(ordered, axis=0).T)
    assert np.allclose(steps, 2.0, atol=1e-9)  # a walk along the arc, 2 m a step
    assert len(order) == len(xy)
    assert route_order(xy).tolist() == list(range(len(xy)))  # already in order: kept
    assert drop_repeats(np.array([[0, 0], [0, 0], [1, 0], [1, 0.0005], [2, 0]])).tolist() == [True, False, True,
                                                                                            False, True]

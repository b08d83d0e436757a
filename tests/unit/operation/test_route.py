"""Routes (operation/route.py): the three ways to give one, and the bad routes refused with a
message naming the entry (DESIGN §3 'Errors are for people')."""

import numpy as np
import pytest

from locodyn.operation.route import RouteError, builtin_routes, load_route, read_route_csv

ELEMENTS = [
    {"type": "straight", "length": 2000.0, "grade": 5.0},
    {"type": "curve", "direction": "left", "radius": 900.0, "cant": 0.06, "arc_length": 400.0,
     "entry_transition": 100.0, "exit_transition": 100.0},
    {"type": "straight", "length": 1400.0, "grade": -3.0},
]
LIMITS = [{"start": 0.0, "limit": 80.0}, {"start": 2500.0, "limit": 60.0}, {"start": 3200.0, "limit": 80.0}]


def route(**changes):
    return {"elements": ELEMENTS, "speed_limits": LIMITS, **changes}


def test_a_route_of_elements():
    r = load_route(route(stops=[{"position": 3500.0, "dwell": 30.0}]))
    assert (r.start, r.end) == (0.0, 4000.0)
    assert r.limit_at(100.0) == pytest.approx(80.0 / 3.6)
    assert r.limit_at(2600.0) == pytest.approx(60.0 / 3.6)
    assert r.lowest_limit(2400.0, 3300.0) == pytest.approx(60.0 / 3.6)
    assert r.stops == ((3500.0, 30.0),)
    assert r.alignment.grade(1000.0) == pytest.approx(0.005)
    assert r.alignment.curvature(2300.0) == pytest.approx(1 / 900.0)


def test_limits_in_metres_per_second():
    r = load_route(route(speed_units="m/s", speed_limits=[{"start": 0.0, "limit": 20.0}]))
    assert r.limit_at(3000.0) == 20.0


@pytest.mark.parametrize("name", sorted(builtin_routes()))
def test_builtin_routes_load(name):
    r = load_route(name)
    assert r.length > 10e3 and np.all(r.limits > 0)


def test_a_csv_profile(tmp_path):
    path = tmp_path / "line.csv"
    path.write_text("# a line\ndistance [km], grade [permille], radius [m], speed_limit [km/h]\n"
                    "0.0, 4.0, 0, 80\n1.5, 4.0, -700, 60\n2.0, -2.0, 0, 80\n3.0, 0, 0, 80\n",
                    encoding="utf-8")
    r = load_route({"file": str(path), "stops": [{"position": 2500.0}]})
    assert r.end == 3000.0
    assert r.alignment.grade(1000.0) == pytest.approx(0.004)
    assert r.alignment.curvature(1700.0) == pytest.approx(-1 / 700.0)  # negative: to the right
    assert r.limit_changes() == [(0.0, pytest.approx(80 / 3.6)), (1500.0, pytest.approx(60 / 3.6)),
                                 (2000.0, pytest.approx(80 / 3.6))]
    assert r.stops == ((2500.0, 60.0),)


def test_a_route_file_relative_to_the_scenario(tmp_path):
    (tmp_path / "line.toml").write_text(
        "[route]\ndescription = 'x'\n[[route.elements]]\ntype = 'straight'\nlength = 3000.0\n"
        "[[route.speed_limits]]\nstart = 0.0\nlimit = 100.0\n", encoding="utf-8")
    r = load_route({"file": "line.toml"}, folder=tmp_path)
    assert r.end == 3000.0 and r.limit_at(10.0) == pytest.approx(100 / 3.6)


# --- refused routes ------------------------------------------------------------------------------


def message(data, folder=None):
    with pytest.raises(RouteError) as info:
        load_route(data, folder)
    return str(info.value)


def test_overlapping_elements_are_refused():
    elements = [dict(ELEMENTS[0]), {"type": "straight", "length": 500.0, "start": 1500.0}]
    text = message(route(elements=elements))
    assert "elements[1]" in text and "1500" in text


def test_unordered_limits_are_refused():
    text = message(route(speed_limits=[{"start": 0.0, "limit": 80.0}, {"start": 3000.0, "limit": 60.0},
                                       {"start": 2000.0, "limit": 70.0}]))
    assert "speed_limits[2].start = 2000 m" in text and "order of travel" in text


def test_a_limit_of_zero_is_refused_where_the_train_must_pass():
    text = message(route(speed_limits=[{"start": 0.0, "limit": 80.0}, {"start": 1000.0, "limit": 0.0}]))
    assert "speed_limits[1].limit" in text and "must be > 0" in text and "stops" in text


def test_limits_must_begin_at_the_start_and_end_before_the_end():
    assert "the route's start" in message(route(speed_limits=[{"start": 100.0, "limit": 80.0}]))
    text = message(route(speed_limits=[{"start": 0.0, "limit": 80.0}, {"start": 5000.0, "limit": 60.0}]))
    assert "beyond the route's end" in text


def test_stops_must_be_on_the_run_in_order():
    assert "stops[0].position = 4500 m" in message(route(stops=[{"position": 4500.0}]))
    text = message(route(stops=[{"position": 3000.0}, {"position": 2000.0}]))
    assert "stops[1]" in text and "order of travel" in text


def test_one_source_only():
    assert "one of name" in message({"name": "hilly-line", "elements": ELEMENTS})
    assert "needs its speed limits" in message({"elements": ELEMENTS})


def test_unknown_names_and_files():
    assert "did you mean 'hilly-line'" in message({"name": "hilly-lin"})
    assert "no such file" in message({"file": "nowhere.csv"})


@pytest.mark.parametrize("text, expected", [
    ("distance [m], grade [permille]\n0, 1\n100, 2\n50, 1\n", "does not increase"),
    ("distance [m], grade [per cent]\n0, 1\n100, 2\n200, 1\n", "unknown unit 'per cent'"),
    ("distance [m], gradient [permille]\n0, 1\n100, 2\n200, 1\n", "unknown column 'gradient'"),
    ("distance [m], speed_limit [km/h]\n0, 80\n100, 0\n200, 80\n", "must be > 0"),
    ("distance [m], grade [permille]\n0, 1\n100, x\n200, 1\n", "line 3, column 'grade'"),
    ("distance [m], grade [permille]\n0, 200\n100, 2\n200, 1\n", "grade"),
])
def test_bad_csv_profiles(tmp_path, text, expected):
    path = tmp_path / "bad.csv"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(RouteError, match=expected):
        read_route_csv(path)

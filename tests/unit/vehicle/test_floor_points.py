"""Floor points in a multibody description: validated like every other value, then turned into
one accelerometer (``floor_point``) per point on the carbody."""

import tomllib

import pytest

from locodyn.vehicle.description import VehicleError, builtin_vehicles
from locodyn.vehicle.multibody_description import MAX_FLOOR_POINTS, load_multibody


def _manchester() -> dict:
    return tomllib.loads(builtin_vehicles()["manchester-1"].read_text(encoding="utf-8"))


def _load(data):
    return load_multibody("manchester-1", data=data)


def _point(value, units="m"):
    return {"value": value, "units": units, "source": "test"}


def test_the_builtin_vehicles_carry_the_three_en12299_points():
    """Above each bogie centre and at the carbody's centre, on the floor: relative to the centre
    of gravity, x = ±half the bogie-centre spacing, z = floor height − centre-of-gravity height
    (Manchester: bogie centres 19 m apart, cg 1.8 m, floor assumed 1.25 m; EU07: pivots 8.55 m
    apart, cg 1.80 m, floor assumed 1.60 m)."""
    points = load_multibody("manchester-1").floor_points()
    assert points == {"front": pytest.approx([9.5, 0, -0.55]), "centre": pytest.approx([0, 0, -0.55]),
                      "rear": pytest.approx([-9.5, 0, -0.55])}
    points = load_multibody("eu07-3d").floor_points()
    assert points["front"] == pytest.approx([4.275, 0, -0.2])
    assert points["rear"] == pytest.approx([-4.275, 0, -0.2])


def test_floor_points_are_listed_with_their_sources():
    entries = {key: source for key, _, _, source in load_multibody("manchester-1").entries()}
    assert "assumed" in entries["bodies.carbody.floor_points.front"]


def test_a_description_without_floor_points_has_none():
    data = _manchester()
    del data["bodies"]["carbody"]["floor_points"]
    assert _load(data).floor_points() == {}


def test_an_override_moves_a_floor_point():
    vehicle = load_multibody("manchester-1", {"bodies.carbody.floor_points.front": [9.0, 0.5, 1.3]})
    assert vehicle.floor_points()["front"] == pytest.approx([9.0, 0.5, -0.5])


@pytest.mark.parametrize("change, message", [
    (lambda d: d["bodies"]["bogie_1"].update(floor_points={"p": _point([9.5, 0, 1.0])}),
     "'floor_points' belong to the carbody"),
    (lambda d: d["bodies"]["carbody"]["floor_points"].update(front=_point([9500, 0, 1250], "mm")),
     "units 'mm': floor_points.front [x, y, z] is in 'm'"),
    (lambda d: d["bodies"]["carbody"]["floor_points"].update(front={**_point([9.5, 0, 1.25]), "note": 1}),
     "note"),
    (lambda d: d["bodies"]["carbody"]["floor_points"].update(front=_point([9.5, 1.25])),
     "needs three numbers"),
    (lambda d: d["bodies"]["carbody"]["floor_points"].update(front=_point([25.0, 0, 1.25])),
     "within 20 m of its centre of gravity"),
    (lambda d: d["bodies"]["carbody"]["floor_points"].update(front=_point([9.5, 0, -1.0])),
     "0 to 5 m above rail"),
    (lambda d: d["bodies"]["carbody"]["floor_points"].update({"front point": _point([9.5, 0, 1.25])}),
     "name 'front point'"),
    (lambda d: d["bodies"]["carbody"].update(floor_points={}), "0 points; give 1 to 16"),
    (lambda d: d["bodies"]["carbody"].update(floor_points={
        f"p{k}": _point([0.1 * k, 0, 1.25]) for k in range(MAX_FLOOR_POINTS + 1)}), "17 points"),
])
def test_bad_floor_points_are_refused_naming_the_key(change, message):
    data = _manchester()
    change(data)
    with pytest.raises(VehicleError) as error:
        _load(data)
    assert message in str(error.value)
    assert "floor_points" in str(error.value)

"""The simulation's Python API: scenarios as names, paths, dicts or objects, overrides, and what the
results record about the run (DESIGN §6: the scenario as TOML text, the model actually used)."""

import tomllib

import numpy as np
import pytest

import locodyn
from locodyn.scenario import ScenarioError, parse_scenario

SHORT = {"duration": 0.5, "train": {"mass": 0.0}, "rail": {"condition": "dry", "creep_law": "kalker-linear"},
         "program": {"mode": "table", "positions": [[0.0, 0]]}}


@pytest.fixture(scope="module")
def from_dict():
    return locodyn.run(SHORT, overrides={"wheelset[2].radius": 0.62})


def test_a_dict_scenario_is_recorded_as_toml_text(from_dict):
    recorded = tomllib.loads(from_dict.attrs["scenario"])
    assert recorded["duration"] == 0.5
    assert recorded["overrides"] == {"wheelset[2].radius": 0.62}
    assert parse_scenario(recorded) == parse_scenario({**SHORT, "overrides": {"wheelset[2].radius": 0.62}})


def test_the_model_attribute_names_the_creep_law_used(from_dict):
    assert "kalker-linear creep law" in from_dict.attrs["model"]
    assert "longitudinal" in from_dict.attrs["model"]


def test_overrides_reach_the_results(from_dict):
    assert list(from_dict.wheel_radius.values) == [0.625, 0.62, 0.625, 0.625]


def test_a_scenario_object_runs_like_its_dict():
    scenario = parse_scenario(SHORT)
    ds = locodyn.run(scenario)
    assert tomllib.loads(ds.attrs["scenario"])["rail"]["creep_law"] == "kalker-linear"


@pytest.mark.parametrize("bad", [None, 42, ["eu07-startup"]])
def test_something_that_is_not_a_scenario_is_refused(bad):
    with pytest.raises(ScenarioError, match="scenario"):
        locodyn.run(bad)


def test_a_mistyped_builtin_name_gets_a_suggestion():
    with pytest.raises(ScenarioError, match="did you mean 'eu07-startup'"):
        locodyn.run("eu07-statup")


def test_a_built_simulation_runs_again_as_new():
    """A run changes the system's tables (contactor positions, relay states); a second run of the
    same built simulation must start from the built state and give identical results."""
    scenario, _ = locodyn.load_scenario("eu07-startup")
    short = scenario.model_copy(update={"duration": 8.0})
    again = locodyn.build(short)
    first = locodyn.run(again)
    second = locodyn.run(again)
    assert first.attrs["events"] == second.attrs["events"]
    for name in ("speed", "armature_current", "line_current"):
        np.testing.assert_array_equal(first[name].values, second[name].values)


def test_model_copy_is_checked_and_reaches_the_vehicle():
    scenario, _ = locodyn.load_scenario("eu07-startup")
    worn = scenario.model_copy(update={"overrides": {"wheelset[3].radius": 0.6}})
    assert worn.vehicle_description().per_instance("wheelset.radius")[2] == 0.6
    with pytest.raises(ValueError, match="'duration' = -1"):
        scenario.model_copy(update={"duration": -1.0})


def test_output_variables_keep_only_the_named_results():
    """A scenario's output_variables select the result variables (the static ones stay)."""
    ds = locodyn.run({**SHORT, "output_variables": ["speed", "armature_current"]})
    assert set(ds.data_vars) == {"speed", "armature_current", "wheel_radius"}


def test_the_results_record_whether_the_mesh_stiffness_varied(from_dict):
    """The durability analysis reads this to rate the teeth with K_v = 1 (no double counting)."""
    assert from_dict.attrs["mesh_stiffness_variation"] == 0
    flexible = SHORT | {"duration": 0.02, "output_interval": 0.001, "drivetrain": "flexible",
                        "drivetrain_options": {"mesh_stiffness_variation": True}}
    ds = locodyn.run(flexible)
    assert ds.attrs["mesh_stiffness_variation"] == 1 and ds.attrs["drivetrain"] == "flexible"


def test_the_sparse_linear_solver_solves_the_same_equations():
    """solver.linear_solver = "sparse" hands CVODE the Jacobian's entries on its declared pattern
    (every numeric nonzero lies on it: tests/unit/system/test_jacobian.py); the run then
    follows the dense solver's: both LU solve the same Newton systems and differ by rounding
    only. 8 s of the start-up, through its first notches: the same events (as recorded, to
    1 ms), the speed and currents within 1e-6 of their largest values (measured 8e-10 and
    7e-9; the margin allows for other processors' rounding, which the step control amplifies)."""
    from locodyn.solver.segments import SparseJacobian

    scenario, _ = locodyn.load_scenario("eu07-startup")
    dense = locodyn.build(scenario.model_copy(update={"duration": 8.0}))
    sparse = locodyn.build(scenario.model_copy(update={
        "duration": 8.0, "solver": scenario.solver.model_copy(update={"linear_solver": "sparse"})}))
    assert dense.sparsity() is None and sparse.sparsity() is not None  # 30 states: dense by default

    n = sparse.system.state_count
    y = sparse.initial + 1e-3 * sparse.system.scales()
    wrapped = SparseJacobian(sparse.compiled.jacobian, sparse.sparsity())
    values = np.zeros(wrapped.matrix.nnz)
    wrapped(0.0, y, np.zeros(n), values, sparse.userdata)
    full = np.zeros((n, n))
    sparse.compiled.jacobian(0.0, y, np.zeros(n), full, sparse.userdata)
    gathered = wrapped.matrix.copy()
    gathered.data = values
    np.testing.assert_array_equal(gathered.toarray(), full)

    a, b = locodyn.run(dense), locodyn.run(sparse)
    assert a.attrs["complete"] == b.attrs["complete"] == 1

    assert a.attrs["events"] == b.attrs["events"] and len(a.attrs["events"].splitlines()) >= 8
    for name in ("speed", "armature_current", "line_current"):
        scale = float(np.max(np.abs(a[name].values)))
        assert np.max(np.abs(a[name].values - b[name].values)) < 1e-6 * scale, name

"""The model reference generator reads what the code declares, and all of it.

Each check compares the generated text with the declarations read another way: the kinds an
assembled system actually contains, the vehicle description's own entries, the scenario models'
fields, the outputs of an assembled system; and a kind declared only in this test's temporary
package must appear without anything listing it.
"""

from __future__ import annotations

import textwrap
from typing import Annotated, Literal

import pytest
from pydantic import BaseModel, Field

from locodyn.reference import generate
from locodyn.reference.kinds import discover_kinds, render_kind
from locodyn.reference.markdown import cell, value_text
from locodyn.reference.physics import PhysicsIndex
from locodyn.reference.scenarios import field_docstrings, fields_table, sections_of, type_text
from locodyn.reference.vehicles import source_status
from locodyn.scenario import Scenario, load_scenario
from locodyn.simulation import assemble
from locodyn.vehicle.description import CONNECTION, SECTIONS, load_vehicle


@pytest.fixture(scope="module")
def text():
    return generate()


@pytest.fixture(scope="module")
def startup_system():
    scenario, _ = load_scenario("eu07-startup")
    return assemble(scenario)


def test_every_kind_of_an_assembled_system_is_discovered_and_documented(text, startup_system):
    declared = {d.kind.name for d in discover_kinds()}
    used = {kind.name for kind in startup_system.kinds}
    assert used <= declared, f"kinds in the system but not discovered: {used - declared}"
    for name in declared:
        assert f'<a id="kind-{name}"></a>' in text


def test_a_kind_in_a_new_module_appears_without_being_listed(tmp_path, monkeypatch):
    package = tmp_path / "extra_kinds"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "pusher.py").write_text(textwrap.dedent('''
        """Component kind ``pusher``: a constant force F on a body (see
        :mod:`locodyn.mechanics.resistance` for the resistance it works against)."""
        from locodyn.components.base import Kind, Parameter, Port, Stage
        from locodyn.components.energy import FLOW_KIND as IMPORTED_KIND  # not declared here
        from locodyn.mechanics.resistance import grade_force

        def push(t, y, dydt, s, p, l, x, d):
            s[0] += p[0, 0] - grade_force(p[0, 1], 0.0)

        PUSHER_KIND = Kind(
            name="pusher", description=__doc__,
            parameters=(Parameter("force", "N", "pushing force"), Parameter("mass", "kg", "body mass")),
            ports=(Port("force", "N", "add", "into the body's external force"),),
            stages=(Stage("push", push, writes=("force",)),),
        )
    '''))
    monkeypatch.syspath_prepend(str(tmp_path))
    found = discover_kinds("extra_kinds")
    assert [(d.attribute, d.kind.name) for d in found] == [("PUSHER_KIND", "pusher")]
    physics = PhysicsIndex()
    direct = physics.add_kind_module(found[0].module, "pusher", found[0].kind.description)
    assert direct == ["locodyn.mechanics.resistance", "locodyn.mechanics.resistance.grade_force"]
    section = render_kind(found[0], physics, direct)
    assert "| `force` | N |" in section and "| `mass` | kg |" in section
    assert "add (into another's sum)" in section


def test_physics_is_followed_through_the_calls_to_the_equations(text):
    """rolling_contact calls longitudinal_contact, which calls the creep-law dispatch, which calls
    Polach's kernel and friction law: their docstrings (the equations) are in the reference."""
    physics = PhysicsIndex()
    for declared in discover_kinds():
        physics.add_kind_module(declared.module, declared.kind.name, declared.kind.description)
    reached = physics.used_by("rolling_contact")
    for name in ("locodyn.contact.transient_creep.longitudinal_contact",
                 "locodyn.contact.creep.creep_forces_with_coefficients",
                 "locodyn.contact.polach.polach_kernel", "locodyn.contact.polach.falling_friction"):
        assert name in reached
    from locodyn.contact.polach import falling_friction
    assert falling_friction.py_func.__doc__.strip().splitlines()[0] in text
    # a docstring's pointer (creep_settings) is listed, but its input checks are not followed
    assert "locodyn.contact.creep.creep_settings" in physics.entries
    assert not any(name.startswith("locodyn.contact.checks") for name in physics.entries)


def test_every_vehicle_schema_value_with_its_bounds(text):
    for section, (_, specs) in SECTIONS.items():
        for key, spec in specs.items():
            assert f"| `{key}` | {cell(spec.units)} | {cell(spec.allowed())} |" in text, (section, key)
    for key, spec in CONNECTION.items():
        assert f"| `{key}` | {cell(spec.units)} | {cell(spec.allowed())} |" in text


def test_every_eu07_value_with_its_source_and_status(text):
    for key, _, units, source in load_vehicle("eu07").entries():
        assert f"| `{key}` |" in text and cell(source) in text, key


@pytest.mark.parametrize("source, status", [
    ("assumed: typical carbody centre of gravity", "assumed"),
    ("MSZ total 0.14 ohm per motor; assumed split, see armature_resistance", "partly assumed"),
    ("derived: ISO 6336-3:2006 method B", "derived"),
    ("PLW, MSZ: service mass 80 t", "sourced"),
])
def test_source_status(source, status):
    assert source_status(source) == status


def test_every_scenario_field_of_every_section(text):
    for section in [None, *sections_of(Scenario)]:
        model = Scenario if section is None else section.model
        docs = field_docstrings(model)
        for name in model.model_fields:
            row = f"| `{name}` |"
            assert row in text, (model.__name__, name)
            if name in docs:
                assert cell(docs[name]) in text


class _Example(BaseModel):
    speed: Annotated[float, Field(gt=0.0, le=5.0)] = 1.0
    """Speed of the example [m/s]."""
    mode: Literal["a", "b"] = "a"
    limit: Annotated[int, Field(ge=1)] | None = None
    """An optional limit."""


def test_field_docstrings_and_types_as_written():
    assert field_docstrings(_Example) == {"speed": "Speed of the example [m/s].", "limit": "An optional limit."}
    rows = fields_table(_Example, {})
    assert "| `speed` | number > 0.0, ≤ 5.0 | 1.0 | Speed of the example [m/s]. |" in rows
    assert '| `mode` | "a" \\| "b" | "a" |  |' in rows
    assert "| `limit` | integer ≥ 1, or unset | unset | An optional limit. |" in rows
    assert type_text(list[tuple[float, int]], {}) == "list of [number, integer]"


def test_every_result_variable_of_the_assembled_systems(text, startup_system, design_variables):
    for output in startup_system.outputs:
        assert f"| `{output.variable}` | {', '.join(('time',) + output.dims)} | {cell(output.units)} |" in text
    for name in design_variables:
        assert f"| `{name}` |" in text
    scenario, _ = load_scenario("eu07-flexible-slip")
    flexible = assemble(scenario)
    assert any(o.variable.startswith("drivetrain_") for o in flexible.outputs)
    for output in flexible.outputs:
        assert f"| `{output.variable}` |" in text


class _Leaf(BaseModel):
    kind: Literal["leaf"]
    size: float = 1.0


class _Other(BaseModel):
    kind: Literal["other"]


class _Tree(BaseModel):
    children: list["_Tree"] = []
    parts: list[Annotated[_Leaf | _Other, Field(discriminator="kind")]] = []


_Tree.model_rebuild()


def test_sections_through_lists_and_unions_and_a_model_containing_itself():
    found = [(s.path, s.model.__name__) for s in sections_of(_Tree)]
    assert found == [("parts", "_Leaf"), ("parts", "_Other")]


@pytest.mark.parametrize("value, text", [(2.1e11, "2.1e11"), (1.0e7, "1e7"), (80000.0, "80000.0"),
                                         (5.2e-6, "5.2e-6"), (0.6125, "0.6125"), (True, "true"),
                                         ("eu07", '"eu07"'), ([1, 2], "[1, 2]"), (None, "unset")])
def test_values_as_toml_writes_them_and_floats_exactly(value, text):
    assert value_text(value) == text
    if isinstance(value, float):
        assert float(text) == value

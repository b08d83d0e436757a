"""The model reference (``docs/model-reference.md``), generated from the code's own declarations.

Everything in it is read from what the code declares, so it cannot drift from the model: the
component kinds of :mod:`locodyn.components` (parameters, states, ports, stages, events, outputs,
with units), the physics functions their kernels call (their docstrings carry the equations and
references), the vehicle description schema and the built-in vehicle data with the source of
every value, the scenario schema with the docstrings of its fields, and the result variables of
the built-in scenarios. ``locodyn reference`` writes it; the test suite fails when the committed
file differs from what :func:`generate` gives.
"""

from __future__ import annotations

from pathlib import Path

from .kinds import discover_kinds, render_kind, render_overview
from .markdown import link
from .physics import PhysicsIndex, render as render_physics
from .scenarios import render_results, render_scenario_schema
from .vehicles import render_data, render_schema

DEFAULT_PATH = Path("docs") / "model-reference.md"
COMMAND = "locodyn reference --out docs/model-reference.md"

CHAPTERS = (
    ("1. Component kinds", "chapter kinds"),
    ("2. Physics functions", "chapter physics"),
    ("3. Vehicle description schema", "chapter vehicle schema"),
    ("4. Built-in vehicle data and their sources", "chapter vehicle data"),
    ("5. Scenario schema", "chapter scenario"),
    ("6. Result variables", "chapter results"),
)

INTRO = f"""# locodyn model reference

Generated from the code's declarations by `{COMMAND}`; do not edit it by hand. The test suite
regenerates it and fails when this file differs from what the code declares.

SI units throughout; units in brackets. A component kind declares per instance its parameters
(one float row per instance), its states (a block of the state vector; the scale sets each
state's absolute tolerance), its ports (signals it reads, writes, owns as a sum or adds into),
its compiled stages (ordered by the signals they exchange), its events (root functions that end
an integration segment) and its outputs (the result variables). The physics functions are listed
with the docstrings that give their equations, units and references.
"""


def generate() -> str:
    """The whole reference as Markdown text."""
    from .markdown import heading

    kinds = discover_kinds()
    physics = PhysicsIndex()
    direct = [physics.add_kind_module(k.module, k.kind.name, k.kind.description) for k in kinds]
    kind_sections = [render_kind(k, physics, used) for k, used in zip(kinds, direct)]
    contents = "\n".join(f"{k + 1}. {link(title.split('. ', 1)[1], name)}"
                         for k, (title, name) in enumerate(CHAPTERS))
    body = [
        INTRO, "## Contents\n", contents + "\n",
        heading(2, CHAPTERS[0][0], CHAPTERS[0][1]),
        f"{len(kinds)} kinds are declared in `locodyn.components`.\n",
        render_overview(kinds), *kind_sections,
        heading(2, CHAPTERS[1][0], CHAPTERS[1][1]),
        "The functions and classes the kinds' kernels and Python parts call, and those they call in "
        "turn, by module; \"compiled\" marks a numba-compiled function.\n",
        render_physics(physics),
        heading(2, CHAPTERS[2][0], CHAPTERS[2][1]),
        "`locodyn.vehicle.description.SECTIONS`: every value is a table "
        "`{ value = …, units = \"…\", source = \"…\" }` in exactly these units.\n",
        render_schema(),
        heading(2, CHAPTERS[3][0], CHAPTERS[3][1]),
        "Status: *sourced* (a published source), *derived* (computed from other values), *partly "
        "assumed* (a published value with an assumed part, e.g. a split), *assumed* (no public "
        "source; the reasoning is given).\n",
        render_data(),
        heading(2, CHAPTERS[4][0], CHAPTERS[4][1]),
        render_scenario_schema(),
        heading(2, CHAPTERS[5][0], CHAPTERS[5][1]),
        render_results(),
    ]
    text = "\n".join(part.rstrip("\n") + "\n" for part in body if part)
    return text.rstrip("\n") + "\n"


def write(path: str | Path = DEFAULT_PATH) -> Path:
    """Write the reference to path (its folder is created); return the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(generate(), encoding="utf-8")
    return path


__all__ = ["COMMAND", "DEFAULT_PATH", "discover_kinds", "generate", "write"]

"""The vehicle description schema and the built-in vehicle data with the source of every value.

The schema is :data:`locodyn.vehicle.description.SECTIONS` (and the connections'
:data:`~locodyn.vehicle.description.CONNECTION`); the data are the files of the package's vehicle
folder: vehicle descriptions read through :func:`~locodyn.vehicle.description.load_vehicle`, the
other parameter sets there (drive trains, durability) read as TOML, every ``{ value, units,
source }`` table of them listed.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ..tomlfile import read_toml
from ..vehicle.description import CONNECTION, SECTIONS, builtin_vehicles, load_vehicle
from ..vehicle.multibody_description import is_multibody
from .markdown import code, heading, table, text_block, value_text

STATUSES = ("sourced", "derived", "partly assumed", "assumed")


def source_status(source: str) -> str:
    """How a value is known: 'assumed' (its source says so first), 'derived' (computed from
    other values), 'partly assumed' (a published value with an assumed part), or 'sourced'."""
    text = source.strip().lower()
    if text.startswith("assumed"):
        return "assumed"
    if text.startswith("derived"):
        return "derived"
    if "assumed" in text:
        return "partly assumed"
    return "sourced"


def render_schema() -> str:
    parts = []
    for section, (instances, specs) in SECTIONS.items():
        if instances is None:
            where = "one value for the vehicle"
        else:
            where = (f"per instance: one value for all, or a list of one value per instance "
                     f"(instances counted by `{instances if '.' in instances else section + '.' + instances}`)")
        parts.append(heading(3, code(f"[{section}]"), f"vehicle section {section}"))
        parts.append(where + ".\n")
        rows = [[code(key), spec.units, spec.allowed(), "yes" if spec.optional else "", spec.description]
                for key, spec in specs.items()]
        parts.append(table(["key", "units", "allowed", "optional", "description"], rows))
    parts.append(heading(3, code("[circuit.connections.<name>]"), "vehicle section circuit.connections"))
    parts.append("One table per connection of the field groups into parallel branches.\n")
    rows = [[code(key), spec.units, spec.allowed(), spec.description] for key, spec in CONNECTION.items()]
    parts.append(table(["key", "units", "allowed", "description"], rows))
    return "\n".join(parts)


def header_comment(path: Path) -> str:
    """The comment block a data file opens with (its legend of sources)."""
    lines = []
    for line in path.read_text(encoding="utf-8").splitlines():
        if not line.startswith("#"):
            break
        lines.append(line[1:].removeprefix(" "))
    return "\n".join(lines)


def _walk(data, path=""):
    """(dotted path, value, units, source) of every {value, units, source} table in TOML data."""
    if isinstance(data, dict):
        if "value" in data and "source" in data:
            yield path, data["value"], data.get("units", ""), data["source"]
            return
        for key, value in data.items():
            yield from _walk(value, f"{path}.{key}" if path else key)
    elif isinstance(data, list):
        for k, item in enumerate(data):
            label = item.get("name") if isinstance(item, dict) and isinstance(item.get("name"), str) else k
            yield from _walk(item, f"{path}[{label}]")


def _values_table(entries) -> tuple[str, dict]:
    counts = dict.fromkeys(STATUSES, 0)
    rows = []
    for key, value, units, source in entries:
        status = source_status(source)
        counts[status] += 1
        rows.append([code(key), value_text(value), units, status, source])
    return table(["key", "value", "units", "status", "source"], rows), counts


def _counts_text(counts: dict) -> str:
    total = sum(counts.values())
    return f"{total} values: " + ", ".join(f"{n} {status}" for status, n in counts.items() if n) + ".\n"


def _data_files() -> list[Path]:
    folder = resources.files("locodyn") / "data" / "vehicles"
    return sorted(Path(str(entry)) for entry in folder.iterdir() if entry.name.endswith(".toml"))


def render_data() -> str:
    vehicles = {path.resolve(): name for name, path in builtin_vehicles().items()}
    parts = []
    for path in _data_files():
        name = vehicles.get(path.resolve())
        data = read_toml(path, path.name, ValueError)
        if name is not None and is_multibody(data):
            entries = list(_walk(data))
            title = f"multibody vehicle description `{name}` (`{path.name}`)"
        elif name is not None:
            entries = list(load_vehicle(name).entries())
            title = f"vehicle description `{name}` (`{path.name}`)"
        else:
            entries = list(_walk(data))
            title = f"parameter set `{path.name}`"
        if not entries:
            continue
        parts.append(heading(3, title, f"data {path.name}"))
        comment = header_comment(path)
        if comment:
            parts.append(text_block(comment))
        rows, counts = _values_table(entries)
        parts.append(_counts_text(counts))
        parts.append(rows)
    return "\n".join(parts)

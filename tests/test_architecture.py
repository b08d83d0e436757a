"""Imports run one way (DESIGN §1): physics functions import nothing of locodyn above them;
components import physics; the assembler imports components; the vehicle models import the
assembler; simulation and analyses import the models; the command line imports the library.
No module imports another module's private names.

Checked on the source itself (every import statement, at any depth in a module), so a new
upward import or a private import fails here.
"""

import ast
from pathlib import Path

import locodyn

PACKAGE = Path(locodyn.__file__).parent
BASE = {"constants", "tomlfile", "validation", "_version", "_compiled_cache"}
PHYSICS = {"traction", "drivetrain", "contact", "track", "mechanics", "operation", "fatigue"}
LAYERS = [  # each layer may import its own and the layers before it
    BASE,
    PHYSICS,
    {"components"},
    {"system"},
    {"vehicle", "scenario"},
    {"simulation", "results", "summary", "analysis", "durability", "batch", "plots", "plots_multibody",
     "report", "compare", "export", "events", "selection", "solver", "reference"},
    {"cli", "__init__", "__main__", "_entry"},
]


def layer_of(name: str) -> int:
    for index, members in enumerate(LAYERS):
        if name in members:
            return index
    raise AssertionError(f"module locodyn.{name} is in no layer of this test; add it to one")


def imports(path: Path):
    """(top-level locodyn module imported, names imported) of every import in a file."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    parts = path.relative_to(PACKAGE).with_suffix("").parts
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                package = list(parts[:-1])  # a module's package; for __init__.py, itself
                base = package[:len(package) - (node.level - 1)]
                target = base + (node.module.split(".") if node.module else [])
            elif node.module and node.module.startswith("locodyn"):
                target = node.module.split(".")[1:]
            else:
                continue
            yield target, [a.name for a in node.names]
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("locodyn."):
                    yield alias.name.split(".")[1:], []


def test_imports_run_one_way():
    wrong = []
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE).with_suffix("").parts
        own = layer_of(parts[0])
        for target, _ in imports(path):
            if not target:
                continue
            if layer_of(target[0]) > own:
                wrong.append(f"{'/'.join(parts)} imports locodyn.{'.'.join(target)}")
    assert not wrong, "upward imports:\n" + "\n".join(wrong)


def test_no_private_names_cross_modules():
    wrong = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for target, names in imports(path):
            for name in names:
                if name.startswith("_") and not name.startswith("__"):
                    wrong.append(f"{path.relative_to(PACKAGE)} imports {name} from {'.'.join(target)}")
    assert not wrong, "\n".join(wrong)

"""docs/model-reference.md is what the code declares now: regenerated here and compared whole.

The reference is generated from the component kinds, the physics functions' docstrings, the
schemas and the built-in data (locodyn.reference). Any change to one of those without
regenerating the file fails here, with the command that regenerates it.
"""

import difflib
from pathlib import Path

from locodyn.reference import COMMAND, generate

COMMITTED = Path(__file__).resolve().parents[1] / "docs" / "model-reference.md"


def test_committed_reference_matches_the_code():
    assert COMMITTED.is_file(), f"{COMMITTED} is missing; generate it with '{COMMAND}'"
    committed = COMMITTED.read_text(encoding="utf-8")
    generated = generate()
    if committed != generated:
        diff = "".join(list(difflib.unified_diff(
            committed.splitlines(keepends=True), generated.splitlines(keepends=True),
            "docs/model-reference.md (committed)", "generated from the code"))[:60])
        raise AssertionError(f"docs/model-reference.md is out of date; regenerate it with '{COMMAND}' "
                             f"(from the repository's root) and commit it. First differences:\n{diff}")

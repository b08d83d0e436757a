"""The scenario example in the README is a valid scenario as written."""

import re
import tomllib
from pathlib import Path

from locodyn.scenario import parse_scenario

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_scenario_example_validates():
    block = re.search(r"```toml\n(.*?)```", README.read_text(encoding="utf-8"), re.S).group(1)
    scenario = parse_scenario(tomllib.loads(block), origin="README example")
    assert scenario.program.mode == "table"
    assert scenario.program.weakening_at(50.0) == 1


def _block_after(marker: str, language: str) -> str:
    text = README.read_text(encoding="utf-8")
    start = text.index(marker)
    return re.search(rf"```{language}\n(.*?)```", text[start:], re.S).group(1)


def test_readme_smallest_scenario_validates_with_the_defaults():
    block = _block_after("The smallest scenario file", "toml")
    scenario = parse_scenario(tomllib.loads(block), origin="README smallest scenario")
    assert scenario.vehicle == "eu07" and scenario.train.mass == 0.0 and scenario.rail.condition == "dry"


def test_readme_changing_a_scenario_runs_as_written():
    """The section's code runs and does what its comments say (a 20 s run of 1200 t on a dry
    rail, the overrides reach the vehicle, model_copy changes what it was given)."""
    namespace = {}
    exec(_block_after("### Changing a scenario from Python", "python"), namespace)
    lighter, worn = namespace["lighter"], namespace["worn"]
    assert float(lighter.time[-1]) == 20.0 and lighter.attrs["complete"] == 1
    assert "mass = 1200000.0" in lighter.attrs["scenario"]
    assert list(worn.wheel_radius.values) == [0.625, 0.625, 0.6125, 0.625]
    assert namespace["shorter"].duration == 10.0
    assert namespace["denser"].train.mass == 2.2e6 and namespace["denser"].duration == 10.0

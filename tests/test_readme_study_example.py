"""The study example in the README's "Parameter studies" section is a valid study as written,
with the case count the README states."""

import re
import tomllib
from pathlib import Path

from locodyn.batch import check_study, parse_study

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_study_example_validates():
    section = README.read_text(encoding="utf-8").split("## Parameter studies", 1)[1]
    block = re.search(r"```toml\n(.*?)```", section, re.S).group(1)
    study = check_study(parse_study(tomllib.loads(block), origin="README example"))
    assert study.case_count == 3 * 2 * 3 * 20 == 360
    assert [m.output_name for m in study.schema.metrics][-1] == "time_to_60_kmh"
    assert {axis.source for axis in study.axes} == {"grid", "zip group 1", "random"}

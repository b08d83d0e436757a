"""Every example in examples/ runs as a user runs it (a separate Python process) and writes the
figures it promises.

Fast settings where the example takes them (shorter runs, fewer study points, a coarser contact
table); each still reaches what it is about: the series-parallel transition at 15.7 s (01), the
first slip within 5 s (02, 03), a worn and an unworn wheelset in series and series-parallel (04).
"""

import re
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

CASES = {
    "01_startup.py": (["--duration", "20"],
                      ["program", "speed", "currents", "motor_torque", "contact_forces", "traction_torque"],
                      r"series-parallel from t = 15\.\d s"),
    "02_wet_rail_slip.py": (["--duration", "8"], ["zoom", "adhesion", "program", "speed"],
                            r"wheel-slip relay picked up [1-9]\d* times"),
    "03_flexible_drive.py": (["--duration", "6"],
                             ["pair_torques", "zoom", "gear_mesh_spectrum", "modes_free", "modes_fixed"],
                             r"supports 'fixed'"),
    "04_worn_wheel_study.py": (["--differences", "0,25", "--duration", "30", "--series-time", "8"],
                               ["load_sharing"], r"^\s+25\.0\s"),
    "05_contact_geometry.py": (["--step", "0.5"], ["geometry", "conicity", "en15302_e1"],
                               r"EN 15302 case E1"),
}


def test_every_example_is_run_here():
    assert sorted(p.name for p in EXAMPLES.glob("[0-9][0-9]_*.py")) == sorted(CASES)


@pytest.mark.parametrize("name", sorted(CASES))
def test_example_runs_and_writes_its_figures(name, tmp_path):
    arguments, figures, printed = CASES[name]
    result = subprocess.run([sys.executable, str(EXAMPLES / name), str(tmp_path), *arguments],
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-3000:]
    assert re.search(printed, result.stdout, re.MULTILINE), result.stdout
    for figure in figures:
        path = tmp_path / f"{figure}.png"
        assert path.read_bytes()[:8] == PNG_SIGNATURE, f"{name} did not write {path.name}"
        assert str(path) in result.stdout, f"{name} does not say it wrote {path.name}"


@pytest.mark.parametrize("name, arguments, says", [
    ("01_startup.py", ["--duration", "-5"], "duration"),
    ("04_worn_wheel_study.py", ["--differences", "0", "--duration", "20", "--series-time", "19"], "--series-time"),
    ("05_contact_geometry.py", ["--step", "5"], "--step"),
])
def test_bad_input_ends_in_one_message_and_status_2(name, arguments, says, tmp_path):
    result = subprocess.run([sys.executable, str(EXAMPLES / name), str(tmp_path), *arguments],
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 2, result.stderr
    assert says in result.stderr and "Traceback" not in result.stderr

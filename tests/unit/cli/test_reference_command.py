"""`locodyn reference`: writes the generated reference; --check tells a stale file from a current one."""

from typer.testing import CliRunner

from locodyn.cli import app
from locodyn.reference import COMMAND


def test_writes_then_checks_then_finds_a_stale_copy(tmp_path):
    target = tmp_path / "docs" / "model-reference.md"
    runner = CliRunner()
    written = runner.invoke(app, ["reference", "--out", str(target)])
    assert written.exit_code == 0, written.output
    assert target.read_text(encoding="utf-8").startswith("# locodyn model reference")

    current = runner.invoke(app, ["reference", "--check", "--out", str(target)])
    assert current.exit_code == 0, current.output

    target.write_text(target.read_text(encoding="utf-8").replace("| `duration` |", "| `length` |"),
                      encoding="utf-8")
    stale = runner.invoke(app, ["reference", "--check", "--out", str(target)])
    assert stale.exit_code == 1
    assert "differs from what the code declares" in stale.output and COMMAND in stale.output


def test_a_folder_is_refused_with_a_message(tmp_path):
    for arguments in (["reference", "--out", str(tmp_path)], ["reference", "--check", "--out", str(tmp_path)]):
        result = CliRunner().invoke(app, arguments)
        assert result.exit_code == 2
        assert "is a folder" in result.output
        assert "Traceback" not in result.output

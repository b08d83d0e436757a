"""The output folder: refused when it is not the study's own, nothing overwritten; the manifest;
the lock; cut-short writes removed (DESIGN §8: every case's result is written once, completely).
"""

from __future__ import annotations

import json

import pytest

from locodyn.batch import StudyError, load_study
from locodyn.batch.folder import MANIFEST, OutputFolder

STUDY = {"base": "eu07-startup", "overrides": {"duration": 3.0}, "grid": {"train.mass": [1.0e5, 2.0e5]}}


@pytest.fixture(scope="module")
def study():
    return load_study(STUDY)


def snapshot(folder):
    return {p.relative_to(folder): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_new_folder_gets_the_manifest(tmp_path, study):
    folder = OutputFolder(tmp_path / "new" / "study", study)
    folder.prepare()
    manifest = json.loads((folder.path / MANIFEST).read_text())
    assert manifest["study_hash"] == study.hash
    assert manifest["case_count"] == 2
    assert manifest["case_table"] == {"train.mass": [1.0e5, 2.0e5]}
    assert manifest["axes"][0]["units"] == "kg"
    assert folder.case_path(2).name == "case-0002.nc"
    folder.release()


def test_the_same_study_resumes_in_its_folder(tmp_path, study):
    first = OutputFolder(tmp_path, study)
    first.prepare()
    first.release()
    (tmp_path / "cases" / ".case-0001.nc.abc.part").write_bytes(b"cut short")
    again = OutputFolder(tmp_path, load_study(STUDY))
    assert again.resuming
    again.prepare()  # no error, and the cut-short write is gone
    assert not list((tmp_path / "cases").iterdir())
    again.release()


def test_a_folder_of_another_study_is_refused_and_kept(tmp_path, study):
    folder = OutputFolder(tmp_path, study)
    folder.prepare()
    folder.release()
    before = snapshot(tmp_path)
    other = load_study({**STUDY, "grid": {"train.mass": [1.0e5, 3.0e5]}})
    with pytest.raises(StudyError, match="holds another study"):
        OutputFolder(tmp_path, other).prepare()
    assert snapshot(tmp_path) == before


def test_a_folder_with_other_files_is_refused_and_kept(tmp_path, study):
    (tmp_path / "notes.txt").write_text("mine")
    (tmp_path / "cases").mkdir()
    (tmp_path / "cases" / "results.nc").write_bytes(b"x")
    before = snapshot(tmp_path)
    with pytest.raises(StudyError, match=r"files that are not this study's \(cases/results.nc, notes.txt\)"):
        OutputFolder(tmp_path, study).prepare()
    assert snapshot(tmp_path) == before


def test_study_files_without_a_manifest_are_refused(tmp_path, study):
    (tmp_path / "cases").mkdir()
    (tmp_path / "cases" / "case-0001.nc").write_bytes(b"x")
    with pytest.raises(StudyError, match="no manifest"):
        OutputFolder(tmp_path, study).check()


def test_a_file_is_not_a_folder(tmp_path, study):
    (tmp_path / "f").write_text("")
    with pytest.raises(StudyError, match="is a file; give a folder"):
        OutputFolder(tmp_path / "f", study).check()


def test_two_sweeps_cannot_write_one_folder(tmp_path, study):
    first = OutputFolder(tmp_path, study)
    first.prepare()
    with pytest.raises(StudyError, match="another sweep is writing"):
        OutputFolder(tmp_path, study).prepare()
    first.release()
    second = OutputFolder(tmp_path, study)
    second.prepare()
    second.release()

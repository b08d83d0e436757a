"""A study's output folder: manifest, case files, summary; refusal of a folder that is not its own.

Layout::

    study.json          manifest: format, study hash, study text, axes, case table
    cases/case-0001.nc  one results file per case, written whole or not at all
    summary.nc          metrics (and kept time series) over the ``case`` dimension
    metrics.csv         the same metrics as a table
    figures/*.png       metric figures

A folder holding another study (another hash) or files not of this layout is refused before
anything is written. A lock file keeps two sweeps from writing to one folder at once.
"""

from __future__ import annotations

import json
import os
import re
import tempfile
from pathlib import Path

from .._version import __version__
from .study import FORMAT, Study, StudyError

MANIFEST = "study.json"
CASES = "cases"
SUMMARY = "summary.nc"
METRICS_CSV = "metrics.csv"
FIGURES = "figures"
LOCK = ".lock"

_TEMPORARY = re.compile(r"^\..+\.part$")  # a write in progress or cut short (tempfile names)
_CASE = re.compile(r"^case-\d+\.nc$")
_FIGURE = re.compile(r"^[\w.-]+\.png$")


def write_bytes_atomic(path: Path, content: bytes) -> Path:
    """Write bytes under a temporary name in the target folder and rename them into place."""
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(content)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)  # as an ordinary new file, not mkstemp's 0600
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    return path


def write_text_atomic(path: Path, text: str) -> Path:
    return write_bytes_atomic(path, text.encode("utf-8"))


class OutputFolder:
    """The output folder of one study."""

    def __init__(self, path: str | Path, study: Study):
        self.path = Path(path).absolute()
        self.study = study
        self.width = max(4, len(str(study.case_count)))
        self._lock = None

    def case_path(self, number: int) -> Path:
        return self.path / CASES / f"case-{number:0{self.width}d}.nc"

    @property
    def resuming(self) -> bool:
        return (self.path / MANIFEST).is_file()

    def check(self) -> None:
        """Refuse a folder that is not empty, new, or this study's own; writes nothing."""
        where = f"--out {self.path}"
        if self.path.exists() and not self.path.is_dir():
            raise StudyError(f"{where}: is a file; give a folder")
        for parent in self.path.parents:
            if parent.exists():
                if not parent.is_dir():
                    raise StudyError(f"{where}: '{parent}' is a file, not a folder")
                break
        if not self.path.is_dir():
            return
        strangers = self._strangers()
        manifest = self.path / MANIFEST
        if strangers:
            shown = ", ".join(sorted(strangers)[:5]) + (" …" if len(strangers) > 5 else "")
            raise StudyError(f"{where}: the folder holds files that are not this study's ({shown}); "
                             f"give an empty or new folder, or this study's own folder to resume")
        if not manifest.is_file():
            if any(self.path.iterdir()):
                raise StudyError(f"{where}: the folder holds study files but no manifest ({MANIFEST}); "
                                 f"give an empty or new folder")
            return
        try:
            recorded = json.loads(manifest.read_text(encoding="utf-8"))
            recorded_hash = recorded["study_hash"]
            recorded_format = recorded["format"]
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise StudyError(f"{where}: the manifest {manifest} cannot be read ({exc}); give another "
                             f"folder") from None
        if recorded_format != FORMAT:
            raise StudyError(f"{where}: the folder holds a study of format {recorded_format!r}, not "
                             f"{FORMAT!r}; give another folder")
        if recorded_hash != self.study.hash:
            origin = recorded.get("origin", "?")
            raise StudyError(
                f"{where}: the folder holds another study ('{origin}', hash {recorded_hash[:12]}…; this "
                f"study's hash is {self.study.hash[:12]}…); give another folder, or rerun that study")

    def _strangers(self) -> list[str]:
        """Entries of the folder that this layout does not have."""
        found = []
        for entry in self.path.iterdir():
            name = entry.name
            if name in (CASES, FIGURES) and entry.is_dir():
                pattern = _CASE if name == CASES else _FIGURE
                found += [f"{name}/{e.name}" for e in entry.iterdir()
                          if not (e.is_file() and (pattern.match(e.name) or _TEMPORARY.match(e.name)))]
            elif not (entry.is_file() and (name in (MANIFEST, SUMMARY, METRICS_CSV, LOCK)
                                           or _TEMPORARY.match(name))):
                found.append(name)
        return found

    def prepare(self) -> None:
        """Create the folder, take its lock, write the manifest if new, remove cut-short writes."""
        self.check()
        (self.path / CASES).mkdir(parents=True, exist_ok=True)
        self._take_lock()
        manifest = self.path / MANIFEST
        if not manifest.is_file():
            write_text_atomic(manifest, json.dumps(self.manifest(), indent=1, default=str) + "\n")
        self.remove_temporary()

    def manifest(self) -> dict:
        study = self.study
        return {
            "format": FORMAT,
            "study_hash": study.hash,
            "origin": study.origin,
            "locodyn_version": __version__,
            "base": study.base_name,
            "case_count": study.case_count,
            "axes": [{"name": a.name, "kind": a.kind, "source": a.source, "units": a.units,
                      "long_name": a.long_name} for a in study.axes],
            "case_files": f"{CASES}/case-{'N' * self.width}.nc",
            "case_table": study.case_table(),
            "study": study.text,
        }

    def remove_temporary(self) -> None:
        """Remove files of writes that were cut short (a killed worker leaves its temporary file)."""
        for folder in (self.path, self.path / CASES, self.path / FIGURES):
            if folder.is_dir():
                for entry in folder.iterdir():
                    if _TEMPORARY.match(entry.name) and entry.is_file():
                        entry.unlink(missing_ok=True)

    def _take_lock(self) -> None:
        try:
            import fcntl
        except ImportError:  # no advisory locks on this platform
            return
        handle = open(self.path / LOCK, "w")
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            raise StudyError(f"--out {self.path}: another sweep is writing to this folder") from None
        self._lock = handle

    def release(self) -> None:
        if self._lock is not None:
            self._lock.close()
            self._lock = None

"""What a worker does for one case: run it (unless its file is already complete), write its
results file atomically, and return the case's summary row.

The task is idempotent: a case's file is either complete or absent (or, for a run that ended
incomplete, the partial results marked ``complete = 0``), so a task run twice — because its
worker died and the scheduler gave it to another, or because a study is resumed — gives the same
file and the same row.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import dask
import numpy as np
import xarray as xr

from .metrics import Metric


@dataclass(frozen=True)
class MetricCall:
    """One metric of a study: the summary variable's name, the metric, its parameters."""

    name: str
    metric: Metric
    parameters: dict = field(default_factory=dict)

    def __call__(self, ds: xr.Dataset) -> float:
        return self.metric(ds, **self.parameters)


@dataclass(frozen=True)
class CaseTask:
    number: int
    scenario: dict
    path: str
    study_hash: str
    metrics: tuple[MetricCall, ...]
    series: tuple[str, ...] = ()
    series_times: np.ndarray | None = None  # [s] the summary's time grid


@dataclass
class CaseRow:
    number: int
    status: str  # "complete", "incomplete" (the run ended early) or "failed" (no results)
    message: str
    ran: bool  # simulated by this task (False: its complete file was already there)
    wall_time: float  # [s] of the simulation, as recorded in its file
    metrics: dict[str, float]
    series: xr.Dataset | None = None
    task_time: float = math.nan  # [s] of the whole task on its worker: run, file, metrics


def finished_results(path: Path, study_hash: str) -> xr.Dataset | None:
    """The case's results if its file is there, of this study and complete; else None."""
    if not path.is_file():
        return None
    from ..results import open_results

    try:
        ds = open_results(path)
    except (OSError, ValueError):
        return None  # unreadable: run the case again
    if ds.attrs.get("study_hash") != study_hash or int(ds.attrs.get("complete", 0)) != 1:
        return None
    return ds


def run_case(task: CaseTask) -> CaseRow:
    """Run one case (or read its finished file) and return its row; never raises for the case."""
    from ..results import write_netcdf
    from ..simulation import run

    started = time.perf_counter()
    path = Path(task.path)
    ds = finished_results(path, task.study_hash)
    ran = ds is None
    if ran:
        try:
            ds = run(task.scenario)
            ds.attrs["study_hash"] = task.study_hash
            ds.attrs["case"] = task.number
            # inside a worker xarray would guard the write with a cluster-wide lock, a round trip
            # to the scheduler per write call (0.8 s a file); only this task writes this file
            with dask.config.set(scheduler="synchronous"):
                write_netcdf(ds, path)
        except Exception as exc:  # noqa: BLE001 - any failure of one case is that case's result
            return CaseRow(task.number, "failed", f"{type(exc).__name__}: {exc}", True, math.nan,
                           {call.name: math.nan for call in task.metrics},
                           task_time=time.perf_counter() - started)
    row = summary_row(ds, task, ran)
    row.task_time = time.perf_counter() - started
    return row


def summary_row(ds: xr.Dataset, task: CaseTask, ran: bool) -> CaseRow:
    """The metrics (NaN unless the run completed) and kept time series of one case's results."""
    complete = int(ds.attrs.get("complete", 0)) == 1
    message = str(ds.attrs.get("message", ""))
    metrics = {}
    for call in task.metrics:
        value = math.nan
        if complete:
            try:
                value = call(ds)
            except Exception as exc:  # noqa: BLE001 - a metric's failure is recorded, not fatal
                message += f"{'; ' if message else ''}metric {call.name}: {type(exc).__name__}: {exc}"
        metrics[call.name] = value
    series = subsample(ds, task.series, task.series_times) if task.series else None
    return CaseRow(task.number, "complete" if complete else "incomplete", message, ran,
                   float(ds.attrs.get("wall_time", math.nan)), metrics, series)


def subsample(ds: xr.Dataset, variables, times: np.ndarray) -> xr.Dataset:
    """The variables at the output samples nearest to ``times`` [s] (NaN where the run has none)."""
    present = [name for name in variables if name in ds]
    kept = ds[present]
    if ds.sizes.get("time", 0) > 1:
        spacing = float(np.min(np.diff(ds.time.values)))
        kept = kept.reindex(time=times, method="nearest", tolerance=0.5 * spacing)
    else:
        kept = kept.reindex(time=times)
    kept.attrs = {}
    return kept


def warm(scenario: dict) -> float:
    """Load (or compile) a case's compiled code in this process; the time it took [s]."""
    from ..simulation import build

    started = time.perf_counter()
    build(scenario)
    return time.perf_counter() - started

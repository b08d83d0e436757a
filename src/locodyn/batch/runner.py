"""Running a study on dask.distributed: a local cluster or an existing scheduler.

Order of work: the study is checked whole (names, values, size, output folder) before any
process starts; then the cluster starts (or the scheduler is reached, within
``CONNECT_TIMEOUT``), the first case is compiled once in this process so the workers load it from
the shared on-disk cache, every worker loads it, and the cases are handed out — a bounded number
at a time, so a study of a million cases does not hold a million tasks. Each case is one task
(:func:`locodyn.batch.worker.run_case`) that writes its own file; a worker that dies loses only
the case it was running, which the scheduler gives to another worker.
"""

from __future__ import annotations

import logging
import math
import os
import threading
import time
import uuid
from concurrent.futures import CancelledError
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import dask
import numpy as np
import xarray as xr
from distributed import WorkerPlugin

from ..results import write_netcdf
from .folder import FIGURES, METRICS_CSV, SUMMARY, OutputFolder, write_text_atomic
from .study import MAX_CASES, Study, StudyError, load_study
from .summary import metrics_csv, summary_dataset
from .worker import CaseRow, CaseTask, MetricCall, run_case, warm

CONNECT_TIMEOUT = 5.0  # [s] to reach an existing scheduler
WORKER_TIMEOUT = 120.0  # [s] default time a scheduler may be without workers before the study stops
WATCH_INTERVAL = 0.5  # [s] between two looks at the scheduler's workers
MAX_LOCAL_WORKERS = 256
EXTRA_OUTPUTS = ("wheel_radius",)  # results variables added besides the system's outputs


class SweepAborted(RuntimeError):
    """The study could not go on (the scheduler was lost); the finished cases are kept."""


@dataclass(frozen=True)
class SweepProgress:
    """Where a study stands, passed to the progress callable after every finished case."""

    done: int
    total: int
    failed: int  # cases that did not complete
    ran: int  # cases simulated in this sweep (the others were complete already)
    scheduler: str  # the scheduler's address


@dataclass
class SweepResult:
    """What a sweep leaves: its folder, the summary, which cases ran and which did not complete."""

    folder: Path
    summary: xr.Dataset
    ran: list[int]
    failed: list[int]
    study_hash: str
    figures: list[Path]

    @property
    def summary_path(self) -> Path:
        return self.folder / SUMMARY

    @property
    def metrics_path(self) -> Path:
        return self.folder / METRICS_CSV


def metric_calls(study: Study) -> tuple[MetricCall, ...]:
    from .metrics import get_metric

    return tuple(MetricCall(entry.output_name, get_metric(entry.metric), entry.parameters)
                 for entry in study.schema.metrics)


def check_study(study, allow_large: bool = False) -> Study:
    """Load a study and check it whole — form, base, axis names, size, every case's values —
    without running anything. allow_large: accept more than MAX_CASES cases."""
    study = load_study(study)
    if study.case_count > MAX_CASES and not allow_large:
        raise StudyError(f"study '{study.origin}': {study.case_count:,} cases is more than {MAX_CASES:,}; "
                         f"check the axes, or confirm with --yes (allow_large=True)")
    study.check_cases()
    return study


def sweep(study, out, workers: int | None = None, scheduler: str | None = None, *,
          progress: Callable[[SweepProgress], None] | None = None, allow_large: bool = False,
          figures: bool = True, worker_timeout: float = WORKER_TIMEOUT) -> SweepResult:
    """Run every case of a study and write its results, summary and figures into ``out``.

    study: a study TOML path, a dict in the study format or a :class:`~locodyn.batch.Study`.
    workers: local single-threaded worker processes (default: the machine's cores); scheduler: the
    address (``tcp://host:port``) or scheduler file of a running dask scheduler instead. Running
    the same study into the same folder again runs only the cases that are missing or did not
    complete. allow_large: run a study of more than MAX_CASES cases. worker_timeout [s]: how long
    the scheduler may be without any worker (at the start, or after losing them all) before the
    study stops with :class:`SweepAborted` instead of waiting for ever.
    """
    if isinstance(worker_timeout, bool) or not isinstance(worker_timeout, (int, float)) or not worker_timeout > 0:
        raise StudyError(f"worker timeout {worker_timeout!r}: give a time in seconds > 0")
    study = check_study(study, allow_large)
    folder = OutputFolder(out, study)
    folder.check()
    calls = metric_calls(study)
    first = study.scenario(1)
    series, times = _series(study, first)
    try:
        with _connect(workers, scheduler, worker_timeout) as (client, address):
            _compile(first)
            folder.prepare()
            _warm_workers(client, first)
            rows = _fan_out(client, study, folder, calls, series, times, progress, address, worker_timeout)
        folder.remove_temporary()  # of workers killed while writing; their cases ran again
        summary = summary_dataset(study, rows, calls)
        write_netcdf(summary, folder.path / SUMMARY)
        write_text_atomic(folder.path / METRICS_CSV, metrics_csv(summary))
        written = []
        if figures:
            from .plots import save_study_figures

            written = save_study_figures(summary, folder.path / FIGURES)
    finally:
        folder.release()
    return SweepResult(folder.path, summary, sorted(r.number for r in rows if r.ran),
                       sorted(r.number for r in rows if r.status != "complete"), study.hash, written)


def _series(study: Study, first: dict) -> tuple[tuple[str, ...], np.ndarray | None]:
    """The kept series' names, checked against the first case's outputs, and their time grid [s]."""
    spec = study.schema.series
    if spec is None:
        return (), None
    from ..scenario import parse_scenario
    from ..simulation import assemble
    from ..validation import suggestion

    try:
        outputs = assemble(parse_scenario(first)).outputs
    except Exception:  # noqa: BLE001 - the case fails on its worker and its message is recorded
        outputs = None
    if outputs is not None:
        known = sorted({output.variable for output in outputs} | set(EXTRA_OUTPUTS))
        for name in spec.variables:
            if name not in known:
                raise StudyError(f"study '{study.origin}': 'series.variables': '{name}' is not a result "
                                 f"variable{suggestion(name, known)} (variables: {', '.join(known)})")
    interval = spec.interval or float(first.get("output_interval", 0.01))
    durations = [float(first["duration"])]
    if "duration" in study.axis_names:
        durations += [float(v) for v in study.values_of("duration")]
    count = int(math.floor(max(durations) / interval + 1e-9)) + 1
    return tuple(spec.variables), interval * np.arange(count)


def _compile(first: dict) -> None:
    """Compile the first case here, once, into the on-disk cache the local workers share."""
    from ..simulation import build

    try:
        build(first)
    except Exception:  # noqa: BLE001 - the case fails on its worker and its message is recorded
        pass


@contextmanager
def _connect(workers, scheduler, worker_timeout: float = WORKER_TIMEOUT):
    """(client, scheduler address) of a new local cluster or of the given scheduler."""
    from distributed import Client, LocalCluster

    if scheduler is not None:
        if workers is not None:
            raise StudyError("give either a number of local workers or a scheduler, not both")
        target = Path(str(scheduler))
        options = {"scheduler_file": str(target)} if target.is_file() else {"address": str(scheduler)}
        try:
            client = Client(**options, timeout=CONNECT_TIMEOUT, set_as_default=False)
        except (OSError, TimeoutError, ValueError, TypeError) as exc:
            raise StudyError(f"--scheduler {scheduler!r}: no dask scheduler answered within "
                             f"{CONNECT_TIMEOUT:g} s ({type(exc).__name__}: {exc})") from None
        try:
            try:
                client.wait_for_workers(1, timeout=worker_timeout)
            except TimeoutError:
                raise StudyError(f"--scheduler {scheduler!r}: the scheduler has no workers (none joined "
                                 f"within {worker_timeout:g} s)") from None
            yield client, client.scheduler.address
        finally:
            client.close()
        return
    count = (os.cpu_count() or 1) if workers is None else workers
    if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= MAX_LOCAL_WORKERS:
        raise StudyError(f"--workers {workers!r}: give a whole number of worker processes, 1…{MAX_LOCAL_WORKERS}")
    # the workers' statistical profiler samples the running case every 10 ms and slows a
    # start-up's integration by a third; without a dashboard nobody reads its profiles
    with dask.config.set({"distributed.worker.profile.enabled": False}):
        cluster = LocalCluster(n_workers=count, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=None, silence_logs=logging.ERROR)
    try:
        with Client(cluster, set_as_default=False) as client:
            client.register_plugin(_LeaveInterruptToTheClient(), name="locodyn-interrupt")
            yield client, cluster.scheduler_address
    finally:
        cluster.close()


class _LeaveInterruptToTheClient(WorkerPlugin):
    """Local workers ignore Ctrl-C (the terminal sends it to them too): the client stops the
    study and closes them, instead of every worker printing its own traceback."""

    name = "locodyn-interrupt"

    def setup(self, worker):
        import signal
        import threading

        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)



def _warm_workers(client, scenario: dict) -> None:
    """Every worker loads the first case's compiled code before the cases are handed out."""
    token = uuid.uuid4().hex[:8]
    futures = [client.submit(warm, scenario, workers=[address], allow_other_workers=False,
                             key=f"locodyn-warm-{k}-{token}")
               for k, address in enumerate(client.nthreads())]
    client.gather(futures, errors="skip")  # a failing case fails again on its own, with its message
    for future in futures:
        future.release()


class _Watchdog:
    """Cancels the study's tasks once the scheduler has had no worker for ``timeout`` [s]: the
    tasks would otherwise wait for a worker for ever."""

    def __init__(self, client, futures: dict, timeout: float):
        self.client, self.futures, self.timeout = client, futures, timeout
        self.reason = ""
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._watch, name="locodyn-sweep-watchdog", daemon=True)

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()
        return False

    def _watch(self):
        alone_since = None
        while not self._stop.wait(WATCH_INTERVAL):
            try:
                workers = len(self.client.nthreads())
            except Exception:  # noqa: BLE001 - a lost scheduler cancels the tasks by itself
                continue
            if workers:
                alone_since = None
                continue
            alone_since = alone_since or time.monotonic()
            if time.monotonic() - alone_since >= self.timeout:
                self.reason = f"the scheduler has had no worker for {self.timeout:g} s"
                self.client.cancel(list(self.futures.values()))
                return


def _fan_out(client, study, folder, calls, series, times, progress, address, worker_timeout) -> list[CaseRow]:
    from distributed import as_completed

    token = uuid.uuid4().hex[:8]
    threads = sum(client.nthreads().values()) or 1
    window = max(16, 4 * threads)  # tasks handed to the scheduler at once
    numbers = iter(range(1, study.case_count + 1))
    submitted: dict[str, int] = {}
    futures: dict[str, object] = {}
    running = as_completed(loop=client.loop)

    def submit_next() -> None:
        number = next(numbers, None)
        if number is None:
            return
        task = CaseTask(number, study.scenario(number), str(folder.case_path(number)), study.hash,
                        calls, series, times)
        future = client.submit(run_case, task, key=f"locodyn-case-{number}-{token}")
        submitted[future.key] = number
        futures[future.key] = future
        running.add(future)

    if progress is not None:
        progress(SweepProgress(0, study.case_count, 0, 0, address))
    for _ in range(window):
        submit_next()
    rows: list[CaseRow] = []
    failed = ran = 0
    with _Watchdog(client, futures, worker_timeout) as watchdog:
        for future in running:
            number = submitted.pop(future.key)
            try:
                # still in the watchdog's set: a result whose worker died before it was fetched is
                # computed again, and without workers only the watchdog's cancel ends the wait
                row = future.result()
            except CancelledError as exc:  # the scheduler or every worker is gone: no case can finish
                raise SweepAborted(
                    f"the study stopped after {len(rows)} of {study.case_count} cases: "
                    f"{watchdog.reason or exc}; the finished cases are kept in {folder.path}: run the same "
                    f"study again to run the others") from None
            except Exception as exc:  # noqa: BLE001 - e.g. the case killed its workers again and again
                row = CaseRow(number, "failed", f"{type(exc).__name__}: {exc}", True, math.nan,
                              {call.name: math.nan for call in calls})
            futures.pop(future.key, None)
            future.release()
            rows.append(row)
            failed += row.status != "complete"
            ran += row.ran
            submit_next()
            if progress is not None:
                progress(SweepProgress(len(rows), study.case_count, failed, ran, address))
    return rows

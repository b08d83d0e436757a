"""The study's summary: one Dataset over the ``case`` dimension, and its metrics as CSV.

Coordinates along ``case``: the case number and every axis's value (named by the axis, with its
units). Variables: every metric (units of the metric), ``complete`` (1/0), ``status``,
``message``, ``wall_time`` and, if the study keeps them, time series as (case, time, …).
"""

from __future__ import annotations

import csv
import io
import json

import numpy as np
import xarray as xr

from .._version import __version__
from .study import Study
from .worker import CaseRow, MetricCall


def _coordinate(values: list) -> np.ndarray:
    """Numbers stay numbers; text, tables and mixed values become text (tables as JSON)."""
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return np.asarray(values, float) if any(isinstance(v, float) for v in values) else np.asarray(values)
    if all(isinstance(v, bool) for v in values):
        return np.asarray(values, bool)
    return np.asarray([v if isinstance(v, str) else json.dumps(v, sort_keys=True) for v in values], dtype=str)


def summary_dataset(study: Study, rows: list[CaseRow], metrics: tuple[MetricCall, ...]) -> xr.Dataset:
    """The summary of a study from the rows of all its cases."""
    rows = sorted(rows, key=lambda row: row.number)
    numbers = [row.number for row in rows]
    coords = {"case": ("case", np.asarray(numbers), {"long_name": "case number"})}
    table = {axis.name: [] for axis in study.axes}
    for number in numbers:
        for name, value in study.case_values(number).items():
            table[name].append(value)
    for axis in study.axes:
        attrs = {"long_name": f"{axis.long_name} (study axis, {axis.source})", "study_axis": axis.source}
        if axis.units:
            attrs["units"] = axis.units
        coords[axis.name] = ("case", _coordinate(table[axis.name]), attrs)
    data = {}
    for call in metrics:
        metric = call.metric
        long_name = metric.long_name
        parameters = {key: default for key, (default, _) in metric.parameters.items()} | call.parameters
        if parameters:
            long_name += " (" + ", ".join(f"{k} = {v:.4g} {metric.parameters[k][1]}".rstrip()
                                          for k, v in parameters.items()) + ")"
        data[call.name] = ("case", np.asarray([row.metrics.get(call.name, np.nan) for row in rows], float),
                           {"units": metric.units, "long_name": long_name, "metric": metric.name})
    data["complete"] = ("case", np.asarray([int(row.status == "complete") for row in rows], np.int8),
                        {"units": "1", "long_name": "the case ran to its end (1) or not (0)"})
    data["status"] = ("case", np.asarray([row.status for row in rows], dtype=str),
                      {"long_name": "complete, incomplete (the run ended early) or failed (no results)"})
    data["message"] = ("case", np.asarray([row.message for row in rows], dtype=str),
                       {"long_name": "why the case did not complete, or the run's own message"})
    data["wall_time"] = ("case", np.asarray([row.wall_time for row in rows], float),
                         {"units": "s", "long_name": "wall time of the case's simulation"})
    data["task_time"] = ("case", np.asarray([row.task_time for row in rows], float),
                         {"units": "s", "long_name": "wall time of the case's task on its worker "
                                                     "(this sweep: run or read, file, metrics)"})
    summary = xr.Dataset(data, coords=coords, attrs={
        "title": "locodyn parameter study summary",
        "locodyn_version": __version__,
        "study_hash": study.hash,
        "study": study.text,
        "base_scenario": study.base_name,
        "axes": "\n".join(study.axis_names),
        "case_count": study.case_count,
        "complete_cases": sum(row.status == "complete" for row in rows),
    })
    series = [row.series.expand_dims(case=[row.number]) for row in rows if row.series is not None]
    if series:
        kept = xr.concat(series, dim="case", join="outer", data_vars="all", coords="minimal",
                         compat="override", combine_attrs="drop_conflicts")
        for name in kept.data_vars:
            summary[name] = kept[name].reindex(case=numbers)
        summary["time"].attrs.update(units="s", long_name="time (sampling of the kept series)")
        summary["case"].attrs.update(long_name="case number")  # assignment dropped them
    return summary


def metrics_csv(summary: xr.Dataset) -> str:
    """The per-case table (axes, status, metrics with their units in the header) as CSV text."""
    axes = [name for name in summary.attrs.get("axes", "").split("\n") if name]
    metrics = [name for name, v in summary.data_vars.items() if v.dims == ("case",) and "metric" in v.attrs]
    columns = ["case", *axes, "status", *metrics, "wall_time", "task_time", "message"]
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow([f"{c} [{summary[c].attrs['units']}]" if "units" in summary[c].attrs and c != "case" else c
                     for c in columns])
    values = [summary[c].values for c in columns]
    for k in range(summary.sizes["case"]):
        writer.writerow([_cell(column[k]) for column in values])
    return buffer.getvalue()


def _cell(value):
    if isinstance(value, (float, np.floating)):
        return "" if np.isnan(value) else repr(float(value))
    if isinstance(value, np.generic):
        return value.item()
    return value

"""Figures of a study's summary: a metric against one axis (lines) or two (a heat map), and a
scatter matrix of random axes and metrics. Each function takes the summary Dataset and returns a
Figure; cases that did not complete carry NaN and are left out.
"""

from __future__ import annotations

import itertools
import math
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

MAX_LINES = 10  # lines in one panel before a figure would stop being readable
MAX_ANNOTATED_CELLS = 144  # heat-map cells written out as numbers


def study_axes(summary: xr.Dataset) -> list[str]:
    return [name for name in summary.attrs.get("axes", "").split("\n") if name]


def study_metrics(summary: xr.Dataset) -> list[str]:
    return [name for name, v in summary.data_vars.items() if v.dims == ("case",) and "metric" in v.attrs]


def _label(summary: xr.Dataset, name: str) -> str:
    units = summary[name].attrs.get("units", "")
    return f"{name} [{units}]" if units else name


def _check(summary: xr.Dataset, name: str, what: str) -> None:
    allowed = study_axes(summary) if what == "axis" else study_metrics(summary)
    if name not in allowed:
        from ..validation import suggestion

        raise ValueError(f"{what} '{name}': not one of this study's {what}s{suggestion(name, allowed)} "
                         f"({', '.join(allowed) or 'none'})")


def _positions(values: np.ndarray) -> tuple[np.ndarray, list | None]:
    """Numeric positions of axis values; text values are placed 0, 1, … in order of appearance."""
    if np.issubdtype(values.dtype, np.number) or values.dtype == bool:
        return values.astype(float), None
    labels = list(dict.fromkeys(values.tolist()))
    return np.asarray([labels.index(v) for v in values.tolist()], float), labels


def _varied(summary: xr.Dataset, names: list[str]) -> list[str]:
    return [n for n in names if len(set(summary[n].values.tolist())) > 1]


def _draw_lines(ax, summary: xr.Dataset, metric: str, x: str) -> None:
    others = [n for n in _varied(summary, study_axes(summary)) if n != x
              and not _follows(summary, n, x)]
    keys = [tuple(summary[n].values[k].item() for n in others) for k in range(summary.sizes["case"])]
    groups = list(dict.fromkeys(keys))
    if len(groups) > MAX_LINES:
        raise ValueError(f"metric '{metric}' against '{x}': the other axes ({', '.join(others)}) make "
                         f"{len(groups)} lines; select cases first (e.g. summary.where(..., drop=True))")
    positions, labels = _positions(summary[x].values)
    values = summary[metric].values
    for group in groups:
        chosen = np.asarray([key == group for key in keys]) & np.isfinite(values)
        order = np.argsort(positions[chosen], kind="stable")
        label = ", ".join(f"{n} = {v:g}" if isinstance(v, float) else f"{n} = {v}"
                          for n, v in zip(others, group)) or None
        ax.plot(positions[chosen][order], values[chosen][order], "o-", label=label)
    failed = summary.complete.values != 1
    if failed.any():  # marked along the bottom: they have no value to plot
        ax.plot(positions[failed], np.full(failed.sum(), 0.03), "x", color="C3",
                transform=ax.get_xaxis_transform(), label="did not complete", clip_on=False)
    undefined = int((summary.complete.values == 1).sum() - np.isfinite(values).sum())
    if undefined > 0:  # e.g. a speed not reached: no value, though the run completed
        ax.text(0.99, 0.02, f"no value in {undefined} complete case{'s' if undefined > 1 else ''}",
                transform=ax.transAxes, ha="right", va="bottom", fontsize="x-small", color="0.35")
    if positions.size:  # the whole axis, so that every panel of a figure spans the same range
        low, high = positions.min(), positions.max()
        pad = 0.04 * (high - low) if high > low else 0.5
        ax.set_xlim(low - pad, high + pad)
    if labels is not None:
        ax.set_xticks(range(len(labels)), labels)
    ax.set_xlabel(_label(summary, x))
    ax.set_ylabel(_label(summary, metric))
    ax.grid(True, alpha=0.3)
    if len(groups) > 1 or failed.any():
        ax.legend(fontsize="x-small", loc="best")


def _follows(summary: xr.Dataset, name: str, x: str) -> bool:
    """Whether axis ``name`` is zipped with ``x`` (varies with it, so it is not another line)."""
    source = summary[name].attrs.get("study_axis", "")
    return source.startswith("zip") and source == summary[x].attrs.get("study_axis")


def plot_metric_lines(summary: xr.Dataset, metric: str, x: str):
    """A metric against one axis; one line per combination of the other varied axes."""
    _check(summary, metric, "metric")
    _check(summary, x, "axis")
    fig, ax = plt.subplots(figsize=(7, 4.2))
    _draw_lines(ax, summary, metric, x)
    ax.set_title(summary[metric].attrs.get("long_name", metric), fontsize="medium")
    fig.tight_layout()
    return fig


def _draw_map(fig, ax, summary: xr.Dataset, metric: str, x: str, y: str) -> None:
    others = [n for n in _varied(summary, study_axes(summary)) if n not in (x, y)
              and not _follows(summary, n, x) and not _follows(summary, n, y)]
    if others:
        raise ValueError(f"heat map of '{metric}' over '{x}' and '{y}': the axes {', '.join(others)} vary "
                         f"too; select cases first (e.g. summary.where(..., drop=True))")
    px, x_labels = _positions(summary[x].values)
    py, y_labels = _positions(summary[y].values)
    xs, ys = np.unique(px), np.unique(py)
    grid = np.full((ys.size, xs.size), np.nan)
    complete = np.zeros(grid.shape, bool)
    for value, done, i, j in zip(summary[metric].values, summary.complete.values == 1,
                                 np.searchsorted(ys, py), np.searchsorted(xs, px)):
        grid[i, j] = value
        complete[i, j] = done
    image = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis",
                      extent=None, interpolation="nearest")
    ax.set_xticks(range(xs.size), x_labels if x_labels else [f"{v:.4g}" for v in xs],
                  rotation=45 if xs.size > 6 else 0)
    ax.set_yticks(range(ys.size), y_labels if y_labels else [f"{v:.4g}" for v in ys])
    ax.set_xlabel(_label(summary, x))
    ax.set_ylabel(_label(summary, y))
    fig.colorbar(image, ax=ax, label=_label(summary, metric))
    if grid.size <= MAX_ANNOTATED_CELLS:
        finite = grid[np.isfinite(grid)]
        middle = (finite.min() + finite.max()) / 2 if finite.size else 0.0
        for (i, j), value in np.ndenumerate(grid):
            # NaN of a complete case: the quantity is undefined there (e.g. a speed not reached)
            text = f"{value:.4g}" if not math.isnan(value) else ("n/a" if complete[i, j] else "failed")
            ax.text(j, i, text, ha="center", va="center", fontsize="x-small",
                    color="black" if math.isnan(value) or value >= middle else "white")


def plot_metric_map(summary: xr.Dataset, metric: str, x: str, y: str):
    """A heat map of a metric over two axes (the other axes must not vary)."""
    for name, what in ((metric, "metric"), (x, "axis"), (y, "axis")):
        _check(summary, name, what)
    fig, ax = plt.subplots(figsize=(7, 5))
    _draw_map(fig, ax, summary, metric, x, y)
    ax.set_title(summary[metric].attrs.get("long_name", metric), fontsize="medium")
    fig.tight_layout()
    return fig


def plot_metrics(summary: xr.Dataset, x: str, y: str | None = None, metrics: list[str] | None = None):
    """Every metric (or the given ones) against one axis (lines) or two (heat maps), one panel each."""
    metrics = metrics or study_metrics(summary)
    for name in metrics:
        _check(summary, name, "metric")
    _check(summary, x, "axis")
    if y is not None:
        _check(summary, y, "axis")
    columns = 2 if len(metrics) > 1 else 1
    rows = math.ceil(len(metrics) / columns)
    width = 6.2 if y is None else 6.8
    fig, axes = plt.subplots(rows, columns, figsize=(width * columns, 3.6 * rows), squeeze=False)
    for ax, metric in zip(axes.flat, metrics):
        if y is None:
            _draw_lines(ax, summary, metric, x)
        else:
            _draw_map(fig, ax, summary, metric, x, y)
        ax.set_title(summary[metric].attrs.get("long_name", metric), fontsize="small")
    for ax in list(axes.flat)[len(metrics):]:
        ax.set_visible(False)
    fig.suptitle(f"{summary.attrs.get('base_scenario', '')}: {summary.sizes['case']} cases")
    fig.tight_layout()
    return fig


def plot_scatter_matrix(summary: xr.Dataset, variables: list[str] | None = None):
    """Pairwise scatter of axes and metrics (default: the random axes and every metric); the
    diagonal holds each variable's histogram. Incomplete cases are left out."""
    if variables is None:
        variables = [n for n in study_axes(summary) if summary[n].attrs.get("study_axis") == "random"
                     and np.issubdtype(summary[n].dtype, np.number)] + study_metrics(summary)
    for name in variables:
        if name not in summary:
            raise ValueError(f"scatter matrix: '{name}' is neither an axis nor a metric of this study")
    complete = summary.complete.values == 1
    n = len(variables)
    fig, axes = plt.subplots(n, n, figsize=(1.9 * n + 1, 1.9 * n + 1), squeeze=False)
    for (i, row), (j, column) in itertools.product(enumerate(variables), enumerate(variables)):
        ax = axes[i, j]
        yv = summary[row].values[complete]
        xv = summary[column].values[complete]
        if i == j:
            # the histogram on its own scale, so the panel's y axis keeps the row's values
            finite = xv[np.isfinite(xv)]
            counts = ax.twinx()
            counts.hist(finite, bins=min(20, max(5, int(np.sqrt(max(finite.size, 1))))), color="C0", alpha=0.5)
            counts.set_yticks([])
            if finite.size:
                low, high = finite.min(), finite.max()
                pad = 0.05 * (high - low) if high > low else 0.5 * abs(high) or 1.0
                ax.set_xlim(low - pad, high + pad)
                ax.set_ylim(low - pad, high + pad)
        else:
            ax.scatter(xv, yv, s=8, alpha=0.7)
        ax.xaxis.set_major_locator(MaxNLocator(3))
        ax.yaxis.set_major_locator(MaxNLocator(4))
        ax.tick_params(labelsize="xx-small")
        ax.xaxis.get_offset_text().set_fontsize("xx-small")
        ax.yaxis.get_offset_text().set_fontsize("xx-small")
        if i == n - 1:
            ax.set_xlabel(_label(summary, column), fontsize="x-small")
        else:
            ax.set_xticklabels([])
        if j == 0:
            ax.set_ylabel(_label(summary, row), fontsize="x-small")
        else:
            ax.set_yticklabels([])
    fig.suptitle(f"{summary.attrs.get('base_scenario', '')}: {int(complete.sum())} complete cases of "
                 f"{summary.sizes['case']}")
    fig.tight_layout()
    return fig


def _file_name(text: str) -> str:
    return re.sub(r"[^\w.-]+", "_", text).strip("_")


def save_study_figures(summary: xr.Dataset, folder: Path) -> list[Path]:
    """The standard figures of a study: a scatter matrix if it has random axes; every metric
    against its one independent axis (lines) or its two (heat maps); lines against the first of
    more axes when they make few enough lines. Returns the files written."""
    from .folder import write_bytes_atomic

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    figures = {}
    axes = study_axes(summary)
    if any(summary[n].attrs.get("study_axis") == "random" for n in axes) and summary.complete.any():
        figures["scatter_matrix.png"] = plot_scatter_matrix(summary)
    else:
        # a zipped axis follows the first axis of its group: count the group once
        independent = []
        for name in _varied(summary, axes):
            if not any(_follows(summary, name, other) for other in independent):
                independent.append(name)
        if len(independent) == 2:
            x, y = independent
            figures[f"metrics_over_{_file_name(x)}_and_{_file_name(y)}.png"] = plot_metrics(summary, x, y)
        elif independent:
            try:
                figures[f"metrics_against_{_file_name(independent[0])}.png"] = plot_metrics(summary, independent[0])
            except ValueError:
                pass  # too many lines to read: the summary is there for figures of the user's choice
    written = []
    for name, fig in figures.items():
        written.append(write_bytes_atomic(folder / name, _png(fig)))
        plt.close(fig)
    return written


def _png(fig) -> bytes:
    import io

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    return buffer.getvalue()

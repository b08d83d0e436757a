"""Figures of a study's summary, on summaries built from made-up rows (the figures' content is
what is checked: which lines, which cells, which labels)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from locodyn.batch import load_study, plot_metric_lines, plot_metric_map, plot_scatter_matrix
from locodyn.batch.plots import save_study_figures
from locodyn.batch.runner import metric_calls
from locodyn.batch.summary import summary_dataset
from locodyn.batch.worker import CaseRow

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def summary_of(data: dict, speed):
    """A summary whose final_speed is speed(axis values) and whose case 2 failed."""
    study = load_study({"base": "eu07-startup", "overrides": {"duration": 3.0},
                        "metrics": ["final_speed", "peak_motor_current"], **data})
    rows = []
    for n in range(1, study.case_count + 1):
        values = study.case_values(n)
        failed = n == 2
        rows.append(CaseRow(n, "failed" if failed else "complete", "", True, 0.1,
                            {"final_speed": math.nan if failed else speed(values),
                             "peak_motor_current": math.nan if failed else 400.0 + n}))
    return summary_dataset(study, rows, metric_calls(study))


def mass_speed(values):
    return 20.0 - values["train.mass"] / 1.0e5 - (1.0 if values.get("rail.condition") == "wet" else 0.0)


def test_lines_one_per_value_of_the_other_axis():
    summary = summary_of({"grid": {"train.mass": [2e5, 4e5, 8e5], "rail.condition": ["dry", "wet"]}},
                         mass_speed)
    fig = plot_metric_lines(summary, "final_speed", "train.mass")
    ax = fig.axes[0]
    assert [line.get_label() for line in ax.lines] == ["rail.condition = dry", "rail.condition = wet",
                                                       "did not complete"]
    np.testing.assert_array_equal(ax.lines[0].get_ydata(), [18.0, 16.0, 12.0])
    np.testing.assert_array_equal(ax.lines[1].get_xdata(), [4e5, 8e5])  # case 2 (2e5, wet) failed
    np.testing.assert_array_equal(ax.lines[1].get_ydata(), [15.0, 11.0])
    np.testing.assert_array_equal(ax.lines[2].get_xdata(), [2e5])
    assert ax.get_xlabel() == "train.mass [kg]" and ax.get_ylabel() == "final_speed [m/s]"


def test_heat_map_cells_and_failed_cells():
    summary = summary_of({"grid": {"train.mass": [2e5, 4e5, 8e5], "rail.condition": ["dry", "wet"]}},
                         mass_speed)
    fig = plot_metric_map(summary, "final_speed", "train.mass", "rail.condition")
    ax = fig.axes[0]
    grid = ax.images[0].get_array()
    assert grid.shape == (2, 3)  # rail conditions × masses
    assert grid[1, 2] == 11.0 and grid[0, 0] == 18.0
    assert [t.get_text() for t in ax.get_yticklabels()] == ["dry", "wet"]
    assert "failed" in [t.get_text() for t in ax.texts]


def test_heat_map_refuses_a_third_varied_axis():
    summary = summary_of({"grid": {"train.mass": [2e5, 4e5], "rail.condition": ["dry", "wet"],
                                   "line.voltage": [2800.0, 3000.0]}}, mass_speed)
    with pytest.raises(ValueError, match="line.voltage vary too"):
        plot_metric_map(summary, "final_speed", "train.mass", "rail.condition")
    with pytest.raises(ValueError, match="not one of this study's metrics; did you mean 'final_speed'"):
        plot_metric_lines(summary, "final_sped", "train.mass")


def test_scatter_matrix_of_random_axes_and_metrics():
    summary = summary_of({"random": {"cases": 30, "seed": 3, "axes": {
        "train.mass": {"distribution": "uniform", "low": 2e5, "high": 8e5}}}}, mass_speed)
    fig = plot_scatter_matrix(summary)
    assert len(fig.axes) == 9 + 3  # train.mass, final_speed, peak_motor_current; 3 histogram scales
    # row final_speed, column train.mass (the diagonal's histogram scales come after the 9 panels)
    scatter = fig.axes[3].collections[0].get_offsets()
    assert len(scatter) == 29  # the failed case is left out
    np.testing.assert_allclose(scatter[:, 1], 20.0 - scatter[:, 0] / 1.0e5)


def test_standard_figures_for_each_kind_of_study(tmp_path):
    one = summary_of({"grid": {"train.mass": [2e5, 4e5, 8e5]}}, mass_speed)
    two = summary_of({"grid": {"train.mass": [2e5, 4e5, 8e5], "rail.condition": ["dry", "wet"]}}, mass_speed)
    zipped = summary_of({"zip": [{"train.mass": [2e5, 4e5, 8e5], "line.voltage": [2800.0, 2900.0, 3000.0]}]},
                        mass_speed)
    randomised = summary_of({"random": {"cases": 20, "seed": 1, "axes": {
        "train.mass": {"distribution": "normal", "mean": 5e5, "std": 1e5}}}}, mass_speed)
    names = {}
    for label, summary in (("one", one), ("two", two), ("zipped", zipped), ("random", randomised)):
        written = save_study_figures(summary, tmp_path / label)
        names[label] = [p.name for p in written]
        for path in written:
            assert path.read_bytes()[:8] == PNG_MAGIC
    assert names == {"one": ["metrics_against_train.mass.png"],
                     "two": ["metrics_over_train.mass_and_rail.condition.png"],
                     "zipped": ["metrics_against_train.mass.png"],
                     "random": ["scatter_matrix.png"]}

"""Parameter studies and batch runs on dask.distributed.

A study (TOML, :mod:`locodyn.batch.schema`) names a base scenario and axes of parameters by
dotted name — scenario keys (``train.mass``, ``rail.condition``) or vehicle values
(``wheelset[3].radius``) — as a full grid, zipped lists or seeded random draws; :func:`sweep` runs
every case on a local cluster or an existing scheduler, one results file per case, and writes a
summary Dataset over the ``case`` dimension with the study's metrics (:data:`METRICS`).
"""

from .metrics import METRICS, Metric, register_metric
from .runner import SweepAborted, SweepProgress, SweepResult, check_study, sweep
from .study import MAX_CASES, Study, StudyError, load_study, parse_study

__all__ = [
    "METRICS", "MAX_CASES", "Metric", "Study", "StudyError", "SweepAborted", "SweepProgress", "SweepResult",
    "check_study", "load_study", "parse_study", "plot_metric_lines", "plot_metric_map", "plot_metrics",
    "plot_scatter_matrix", "register_metric", "sweep",
]

_PLOTS = ("plot_metric_lines", "plot_metric_map", "plot_metrics", "plot_scatter_matrix")


def __getattr__(name):
    """The figure functions, imported on first use so that workers need not load matplotlib."""
    if name in _PLOTS:
        from . import plots

        return getattr(plots, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

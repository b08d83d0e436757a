"""The study description's schema (pydantic): base scenario, axes, metrics, time series.

Only the form is checked here; whether every axis names a parameter and every value suits it is
checked against the base scenario in :mod:`locodyn.batch.study`.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, model_validator

from .metrics import DEFAULT_METRICS, get_metric

RESERVED_NAMES = ("case", "time", "status", "complete", "message", "wall_time", "task_time")


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)


def _values_listed(values: dict) -> dict:
    for name, listed in values.items():
        if not listed:
            raise ValueError(f"axis '{name}' is empty: give at least one value")
    return values


class Uniform(_Strict):
    """Values drawn uniformly from [low, high)."""

    distribution: Literal["uniform"]
    low: float
    high: float

    @model_validator(mode="after")
    def _ordered(self):
        if not self.high > self.low:
            raise ValueError(f"high = {self.high} must be above low = {self.low}")
        return self


class Normal(_Strict):
    """Values drawn from a normal distribution (mean, standard deviation std > 0)."""

    distribution: Literal["normal"]
    mean: float
    std: Annotated[float, Field(gt=0.0)]


class Choice(_Strict):
    """Values drawn from a list, with optional weights (relative, not all zero)."""

    distribution: Literal["choice"]
    values: Annotated[list[Any], Field(min_length=1)]
    weights: list[Annotated[float, Field(ge=0.0)]] | None = None

    @model_validator(mode="after")
    def _weights(self):
        if self.weights is not None:
            if len(self.weights) != len(self.values):
                raise ValueError(f"{len(self.weights)} weights for {len(self.values)} values")
            if not sum(self.weights) > 0.0:
                raise ValueError("the weights are all zero")
        return self


Distribution = Annotated[Uniform | Normal | Choice, Field(discriminator="distribution")]


class RandomAxes(_Strict):
    """Axes drawn at random, ``cases`` draws from a generator seeded with ``seed``."""

    cases: Annotated[int, Field(ge=1)]
    seed: Annotated[int, Field(ge=0)]
    axes: Annotated[dict[str, Distribution], Field(min_length=1)]


def _metric_entry(value):
    return {"metric": value} if isinstance(value, str) else value


class MetricEntry(BaseModel):
    """A registered metric, optionally under its own name and with parameters (SI units)."""

    model_config = ConfigDict(extra="allow", strict=True, allow_inf_nan=False, frozen=True)
    metric: str
    name: str | None = None

    @model_validator(mode="after")
    def _known(self):
        metric = get_metric(self.metric)
        for key, value in self.parameters.items():
            if key not in metric.parameters:
                allowed = ", ".join(metric.parameters) or "none"
                raise ValueError(f"metric '{self.metric}' has no parameter '{key}' (parameters: {allowed})")
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"metric '{self.metric}': parameter {key} = {value!r} is not a finite "
                                 f"number [{metric.parameters[key][1]}]")
        return self

    @property
    def parameters(self) -> dict:
        return dict(self.model_extra or {})

    @property
    def output_name(self) -> str:
        return self.name or self.metric


class Series(_Strict):
    """Result variables to keep in the summary, sampled every ``interval`` [s]."""

    variables: Annotated[list[str], Field(min_length=1)]
    interval: Annotated[float, Field(gt=0.0)] | None = None
    """[s] default: the scenario's output interval."""


class StudySchema(_Strict):
    description: str = ""
    base: Annotated[str, Field(min_length=1)]
    """Base scenario: a built-in name or a TOML path (relative to the study file)."""
    overrides: dict[str, Any] = {}
    """Values replaced in every case, by dotted name (scenario keys or vehicle values)."""
    grid: dict[str, list[Any]] = {}
    """Axes of a full grid: every combination of their values."""
    zip: list[dict[str, list[Any]]] = []
    """Groups of axes varied together: in each group the lists have one length."""
    random: RandomAxes | None = None
    metrics: Annotated[list[Annotated[MetricEntry, BeforeValidator(_metric_entry)]], Field(min_length=1)] = [
        MetricEntry(metric=name) for name in DEFAULT_METRICS]
    series: Series | None = None

    @model_validator(mode="after")
    def _axes(self):
        _values_listed(self.grid)
        for number, group in enumerate(self.zip, start=1):
            if not group:
                raise ValueError(f"zip group {number} is empty: give its axes as lists of one length")
            _values_listed(group)
            lengths = {name: len(values) for name, values in group.items()}
            if len(set(lengths.values())) > 1:
                described = ", ".join(f"'{name}' has {n}" for name, n in lengths.items())
                raise ValueError(f"zip group {number}: zipped lists must have equal lengths, but {described}")
        seen: dict[str, str] = {}
        for name, where in self.axis_sources():
            if name in seen:
                raise ValueError(f"axis '{name}' appears twice (in {seen[name]} and in {where})")
            if name in self.overrides:
                raise ValueError(f"'{name}' is both a base override and an axis ({where}); keep one")
            seen[name] = where
        names = [m.output_name for m in self.metrics]
        for name in names:
            if names.count(name) > 1:
                raise ValueError(f"metric name '{name}' is used twice; give the entries their own 'name'")
            if name in RESERVED_NAMES or name in seen:
                raise ValueError(f"metric name '{name}' is taken by the summary's {name!r}; give the "
                                 f"entry another 'name'")
        if self.series:
            clash = [v for v in self.series.variables if v in names or v in RESERVED_NAMES or v in seen]
            if clash:
                raise ValueError(f"series variable '{clash[0]}' has the name of a metric, an axis or a "
                                 f"summary variable")
        return self

    def axis_sources(self) -> list[tuple[str, str]]:
        """(axis name, where it is defined) in case-table order."""
        found = [(name, "grid") for name in self.grid]
        for number, group in enumerate(self.zip, start=1):
            found += [(name, f"zip group {number}") for name in group]
        if self.random:
            found += [(name, "random") for name in self.random.axes]
        return found

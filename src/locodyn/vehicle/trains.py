"""Trailing trains by type, their air brake and the line supply, from the data file ``trains.toml``.

Each value there is ``{ value, units, source }``; :func:`train_data` returns the values of a
section as plain numbers (or texts), with :func:`train_sources` for the sources.
"""

from __future__ import annotations

from functools import lru_cache
from importlib import resources

from ..tomlfile import read_toml

TRAIN_TYPES = ("mixed", "passenger", "freight-loaded", "freight-empty", "light-engine")
"""Train types a scenario may name; "light-engine" runs without a train."""


@lru_cache(maxsize=1)
def _data() -> dict:
    path = resources.files("locodyn") / "data" / "trains.toml"
    return read_toml(str(path), "train data 'trains.toml'")


def _section(path: str) -> dict:
    part = _data()
    for key in path.split("."):
        part = part[key]
    return part


def train_data(path: str) -> dict:
    """Values of a section of trains.toml by dotted path, e.g. ``"types.passenger"``,
    ``"brake_positions.G"``, ``"brake_pipe"``, ``"supply"``, ``"light_engine"``."""
    return {key: entry["value"] for key, entry in _section(path).items()}


def train_sources(path: str) -> dict:
    """Sources of the values of a section."""
    return {key: entry["source"] for key, entry in _section(path).items()}

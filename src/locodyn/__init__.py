"""locodyn: coupled electromechanical dynamics of electric rail vehicles."""

from ._compiled_cache import configure as _configure_compiled_cache
from ._version import __version__

_configure_compiled_cache()

_EXPORTS = {
    "run": "simulation",
    "build": "simulation",
    "run_to_netcdf": "simulation",
    "load_scenario": "scenario",
    "ScenarioError": "scenario",
    "load_vehicle": "vehicle.description",
    "sweep": "batch",
}

__all__ = sorted(_EXPORTS) + ["__version__"]


def __getattr__(name):
    """The public functions, imported on first use so that ``import locodyn`` stays light."""
    if name in _EXPORTS:
        from importlib import import_module

        return getattr(import_module(f"{__name__}.{_EXPORTS[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

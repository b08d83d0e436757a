"""Result variables: names, dimensions, units; Dataset assembly and netCDF output."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from .constants import SIDES

COORDINATE_NAMES = {
    "motor": "traction motor",
    "wheelset": "wheelset, from the front",
    "side": "side, looking forward",
    "group": "vehicle group of the trailing train, from the front",
}
TIME_CHUNK = 1024  # rows of a netCDF chunk along time in a streamed file


def _label_key(label):
    """Coordinate order: numbers by value, names like 'S2' by their number, else by text."""
    if isinstance(label, (int, float, np.integer, np.floating)):
        return (0, float(label), "")
    text = str(label)
    if text in SIDES:
        return (1, SIDES.index(text), "")
    digits = "".join(c for c in text if c.isdigit())
    return (2, int(digits) if digits else 0, text)


def _coordinate_labels(outputs) -> dict:
    """Each dimension's labels, in coordinate order, from the outputs' entries."""
    labels: dict[str, set] = {}
    for output in outputs:
        for entry, _ in output.entries:
            for dim, label in zip(output.dims, entry):
                labels.setdefault(dim, set()).add(label)
    return {dim: sorted(values, key=_label_key) for dim, values in labels.items()}


def _variable_values(output, coords, samples) -> np.ndarray:
    """One output variable's values (time, its dims...) from the sample columns."""
    shape = (samples.shape[0],) + tuple(len(coords[d]) for d in output.dims)
    values = np.full(shape, np.nan)
    for entry, column in output.entries:
        index = tuple(coords[d].index(label) for d, label in zip(output.dims, entry))
        values[(slice(None),) + index] = samples[:, column]
    return values


def build_dataset(outputs, times, samples, attrs=None) -> xr.Dataset:
    """The results Dataset from an assembled system's output declarations and its samples.

    outputs: the system's :class:`~locodyn.system.assembler.OutputColumn` list (variable, units,
    long name, dims and where each entry sits in the sample columns); samples: (time, column).
    """
    coords = _coordinate_labels(outputs)
    data = {}
    for output in outputs:
        data[output.variable] = xr.Variable(("time",) + output.dims,
                                            _variable_values(output, coords, samples),
                                            attrs={"units": output.units, "long_name": output.long_name})
    coordinates = {"time": ("time", np.asarray(times), {"units": "s", "long_name": "time"})}
    for dim, values in coords.items():
        coordinates[dim] = (dim, np.asarray(values), {"long_name": COORDINATE_NAMES.get(dim, dim)})
    return xr.Dataset(data, coords=coordinates, attrs=dict(attrs or {}))


class OutputError(ValueError):
    """An output path that cannot or must not be written."""


def check_writable(path: str | Path, inputs=(), option: str = "--out") -> None:
    """Refuse, before any work, an output that could not be written or must not be.

    A folder, a device or anything else that is not a regular file, one of the run's own input
    files, a path under a file, or a folder where no file can be created (read-only, or a virtual
    file system such as /proc): an :class:`OutputError` naming the option and the path.
    """
    path = Path(path)
    if path.is_dir():
        raise OutputError(f"{option} {path}: is a folder; give a file name")
    if path.exists() and not path.is_file():
        raise OutputError(f"{option} {path}: is not a regular file (a device or other special file); "
                          f"give a file name")
    for source in inputs:
        try:
            if source is not None and path.exists() and Path(source).exists() and path.samefile(source):
                raise OutputError(f"{option} {path}: is the input file {source}; give another name")
        except OSError:
            pass
    folder = next((parent for parent in path.parents if parent.exists()), Path("."))
    if not folder.is_dir():
        raise OutputError(f"{option} {path}: '{folder}' is a file, not a folder")
    try:
        handle, probe = tempfile.mkstemp(prefix=".locodyn-write-test-", dir=folder)
        os.close(handle)
        os.unlink(probe)
    except OSError as exc:
        raise OutputError(f"{option} {path}: cannot create a file in '{folder}': "
                          f"{exc.strerror or exc}") from None


def _remove_stale_parts(path: Path) -> None:
    """Remove temporary files an earlier, killed write of this target left behind."""
    for part in path.parent.glob(f".{path.name}.*.part"):
        pid = part.name[len(path.name) + 2:].split(".")[0]
        if pid.isdigit() and _alive(int(pid)):
            continue  # another process is writing it now
        part.unlink(missing_ok=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def write_netcdf(dataset: xr.Dataset, path: str | Path) -> Path:
    """Write netCDF-4 to a temporary name in the target folder and rename it into place.

    The temporary name carries the writer's process id, so a later write of the same target
    removes what a killed writer left behind.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    _remove_stale_parts(path)
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.{os.getpid()}.", suffix=".part",
                                         dir=path.parent)
    os.close(handle)
    try:
        dataset.to_netcdf(temporary, engine="netcdf4", format="NETCDF4")  # 4-5x faster than h5netcdf at writing
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)  # as an ordinary new file, not mkstemp's 0600
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    return path


class StreamingWriter:
    """Results written to a netCDF-4 file chunk by chunk as a run goes (a sink of
    :func:`locodyn.solver.segments.integrate`).

    The file is a temporary one in the target's folder (named as :func:`write_netcdf` names it)
    until :meth:`finish` writes the final attributes and renames it into place; until then its
    attributes say ``complete = 0``. Every chunk is written with the file opened and closed again,
    so what is on disk is a readable file at every moment.
    """

    def __init__(self, path, outputs, static: dict, attrs: dict):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        _remove_stale_parts(self.path)
        handle, temporary = tempfile.mkstemp(prefix=f".{self.path.name}.{os.getpid()}.", suffix=".part",
                                             dir=self.path.parent)
        os.close(handle)
        self.temporary = Path(temporary)
        self.outputs = outputs
        self.coords = _coordinate_labels(outputs)
        self.static = static
        self.attrs = dict(attrs)
        self.rows = 0

    def write(self, times, samples) -> None:
        """Append rows: times [s] and their samples (time, column)."""
        import netCDF4

        creating = self.rows == 0
        try:
            if creating:
                ds = build_dataset(self.outputs, times, samples, self.attrs)
                for name, variable in self.static.items():
                    ds[name] = variable
                encoding = {name: {"chunksizes": (TIME_CHUNK,) + ds[name].shape[1:]}
                            for name in ds.variables if ds[name].dims[:1] == ("time",)}
                ds.to_netcdf(self.temporary, engine="netcdf4", format="NETCDF4",
                             unlimited_dims=["time"], encoding=encoding)
            else:
                with netCDF4.Dataset(self.temporary, "a") as f:
                    f.set_auto_mask(False)
                    first, last = self.rows, self.rows + len(times)
                    f.variables["time"][first:last] = times
                    for output in self.outputs:
                        f.variables[output.variable][first:last, ...] = _variable_values(
                            output, self.coords, samples)
        except BaseException:
            # a half-created file is removed; an append interrupted (Ctrl-C, SIGTERM) leaves the
            # rows before it in a closed, readable file, and writing the same rows again finishes it
            if creating:
                self.temporary.unlink(missing_ok=True)
            raise
        self.rows += len(times)

    def reader(self):
        """The partial file opened lazily (xarray), for analyses before :meth:`finish`."""
        return xr.open_dataset(self.temporary, engine="h5netcdf")

    def finish(self, attrs: dict, keep: bool = True) -> Path | None:
        """Write the final attributes and rename the file into place (keep=False: remove it)."""
        import netCDF4

        if not keep or self.rows == 0 or not self.temporary.exists():
            self.temporary.unlink(missing_ok=True)
            return None
        try:
            with netCDF4.Dataset(self.temporary, "a") as f:
                for key, value in attrs.items():
                    f.setncattr(key, int(value) if isinstance(value, bool) else value)
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(self.temporary, 0o666 & ~umask)
            os.replace(self.temporary, self.path)
        except BaseException:
            self.temporary.unlink(missing_ok=True)
            raise
        return self.path


def is_multibody(ds: xr.Dataset) -> bool:
    """True for results of the multibody model: ``attrs["model"]`` starts with "multibody" (the
    model, then its description, drive train and creep law)."""
    return str(ds.attrs.get("model", "")).startswith("multibody")


def open_results(path: str | Path) -> xr.Dataset:
    """Open a results file written by :func:`write_netcdf` (loaded into memory)."""
    with xr.open_dataset(path, engine="h5netcdf") as dataset:
        return dataset.load()


def run_scenario(ds: xr.Dataset) -> dict:
    """The scenario a results file was computed with, as data (empty if it cannot be read)."""
    from .tomlfile import parse_toml

    try:
        return parse_toml(ds.attrs.get("scenario", "") or "", "scenario")
    except ValueError:
        return {}


def run_vehicle(ds: xr.Dataset):
    """The vehicle a results file was computed with, its scenario's overrides applied.

    The vehicle file recorded in the results if it exists here, else the built-in vehicle of the
    recorded name (results written on another machine).
    """
    from .vehicle.description import load_vehicle

    return load_vehicle(_vehicle_source(ds), overrides=run_scenario(ds).get("overrides") or None)


def _vehicle_source(ds: xr.Dataset) -> str:
    source = ds.attrs.get("vehicle_file") or ds.attrs.get("vehicle", "eu07")
    return source if Path(source).is_file() else ds.attrs.get("vehicle", "eu07")


def run_description(ds: xr.Dataset):
    """The vehicle description a results file was computed with, longitudinal or multibody (a
    :class:`~locodyn.vehicle.multibody_description.MultibodyVehicle` with its traction), its
    scenario's overrides applied; found as in :func:`run_vehicle`."""
    from .vehicle.multibody_description import load_any_vehicle

    return load_any_vehicle(_vehicle_source(ds), overrides=run_scenario(ds).get("overrides") or None)

"""Writing results safely: format by extension, paths checked before the work, atomic files.

A result is never half-written at its final path: writers put it under a temporary name in
the same folder and rename it into place when it is complete (``os.replace`` is atomic on
one file system), so an interrupted run (Ctrl-C, SIGTERM, SIGKILL, a full disk) leaves
either no file or the previous good one, plus at worst a hidden ``.NAME.partial-*`` file.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path

from ..errors import ParameterError

#: Result formats by file extension.
DATASET_FORMATS = {".nc": "netcdf", ".zarr": "zarr"}
#: Shape sequences may also go to WCON.
SHAPE_FORMATS = {**DATASET_FORMATS, ".wcon": "wcon"}
#: Picture formats matplotlib writes without extra software.
FIGURE_FORMATS = {f".{e}": e for e in ("png", "svg", "pdf", "jpg", "jpeg", "eps", "ps", "tif")}
ANIMATION_FORMATS = {".gif": "gif", ".mp4": "mp4"}


def output_format(path, formats: dict, option: str = "output") -> str:
    """The format of ``path`` chosen by its extension among ``formats`` (ParameterError
    naming the extensions allowed otherwise)."""
    suffix = Path(path).suffix.lower()
    if suffix not in formats:
        known = ", ".join(sorted(formats))
        raise ParameterError(f"{option} {path}: unknown extension {suffix!r}; use one of {known}")
    return formats[suffix]


def check_output_path(path, formats: dict, option: str = "output") -> str:
    """Check, before any work, that ``path`` can be written: known extension, an existing
    folder that accepts files, not an existing folder itself (unless the format is a
    folder, as Zarr is). Returns the format."""
    fmt = output_format(path, formats, option)
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise ParameterError(f"{option} {path}: folder {folder} does not exist (create it first)")
    if target.is_dir() and fmt != "zarr":
        raise ParameterError(f"{option} {path}: is a folder")
    try:
        with tempfile.NamedTemporaryFile(dir=folder, prefix=f".{target.name}.probe-"):
            pass
    except OSError as exc:
        raise ParameterError(f"{option} {path}: folder {folder} is not writable ({exc})") from None
    return fmt


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path`` (same extension) to write into; on success
    it replaces ``path`` in one rename, on any exception or interrupt it is removed and
    ``path`` is left as it was."""
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    handle, name = tempfile.mkstemp(
        dir=folder, prefix=f".{target.name}.partial-", suffix=target.suffix
    )
    os.close(handle)
    temp = Path(name)
    temp.unlink()  # writers create it themselves (some write folders)
    try:
        yield temp
        _replace(temp, target)
    except BaseException:
        _remove(temp)
        raise


def _replace(temp: Path, target: Path) -> None:
    if temp.is_dir() and target.exists():
        # a folder (Zarr) cannot replace a folder in one step: move the old one aside first
        old = target.with_name(f".{target.name}.old-{os.getpid()}")
        os.replace(target, old)
        os.replace(temp, target)
        _remove(old)
    else:
        os.replace(temp, target)


def _remove(path: Path) -> None:
    if path.is_dir():
        shutil.rmtree(path, ignore_errors=True)
    elif path.exists():
        path.unlink()


def save_dataset(ds, path) -> str:
    """Write an xarray Dataset to NetCDF4 (``.nc``, via h5netcdf) or Zarr (``.zarr``),
    following the CF conventions (:func:`undulate.io.cf.annotate`), atomically; returns
    the path."""
    from .cf import annotate

    fmt = output_format(path, DATASET_FORMATS)
    ds = annotate(ds)
    with atomic_path(path) as temp:
        if fmt == "zarr":
            ds.to_zarr(temp, mode="w")
        else:
            ds.to_netcdf(temp, engine="h5netcdf")
    return str(path)


def save_shapes(ds, path, points: str, time: str = "time") -> str:
    """Write a result to NetCDF or Zarr, or its lab-frame shapes (variable ``points``,
    ``(time, point, space)`` in m) to WCON; atomically; returns the path."""
    fmt = output_format(path, SHAPE_FORMATS)
    if fmt != "wcon":
        return save_dataset(ds, path)
    from .recording import Recording
    from .wcon import write_wcon

    recording = Recording(ds[time].values, ds[points].values, source=str(path))
    with atomic_path(path) as temp:
        write_wcon(temp, recording)
    return str(path)

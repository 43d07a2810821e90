"""HDF5 skeleton files: Tierpsy Tracker output, WormPose-style posture files.

Layouts read (Tierpsy's docs/OUTPUTS.md; WormPose's sample data):

- Tierpsy ``*_skeletons.hdf5``: ``/skeleton`` ``(rows, points, 2)`` in pixels of the full
  camera frame, indexed by ``/trajectories_data`` (``worm_index_joined``, ``frame_number``,
  ``skeleton_id``, optional ``timestamp_time``, ``is_good_skel``), whose attributes hold
  ``expected_fps`` (or ``fps``) and ``microns_per_pixel``.
- Tierpsy ``*_features.hdf5`` / ``*_featuresN.hdf5``: ``/coordinates/skeletons`` in microns,
  indexed by ``/features_timeseries`` or ``/trajectories_data`` (``worm_index`` or
  ``worm_index_joined``, ``timestamp`` or ``frame_number``).
- WormPose-style: ``/skeletons`` ``(frames, points, 2)`` in pixels of camera-cropped frames
  and a ``framerate`` attribute. The crop follows the worm, so there is **no lab-frame
  path**: the recording is marked ``metadata["lab_frame"] = False``.

Centroid-only files (e.g. a ``(worms, frames, 2)`` ``X_cm`` array) are refused with a clear
message: they have no shapes.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import FormatError
from .recording import Recording, parse_length, require_array_size, require_real


def open_hdf5(path: Path):
    """The HDF5 file at ``path`` opened for reading, or one clear error."""
    import h5py

    try:
        return h5py.File(path, "r")
    except OSError as exc:
        raise FormatError(path, f"not a readable HDF5 file ({exc})") from None


def read_hdf5(path, *, worm_id: str | None = None, pixel_size: float | None = None) -> Recording:
    """Read one worm's skeletons from an HDF5 file (see the module docstring)."""
    path = Path(path)
    with open_hdf5(path) as f:
        if "skeleton" in f and "trajectories_data" in f:
            return _tierpsy(
                path, f["skeleton"], f["trajectories_data"], worm_id, pixel_size, pixels=True
            )
        if "coordinates" in f and "skeletons" in f["coordinates"]:
            table = (
                f["features_timeseries"]
                if "features_timeseries" in f
                else f.get("trajectories_data")
            )
            if table is None:
                raise FormatError(
                    path, "/coordinates/skeletons without a features_timeseries table"
                )
            return _tierpsy(
                path, f["coordinates/skeletons"], table, worm_id, pixel_size, pixels=False
            )
        if "skeletons" in f:
            return _cropped(path, f["skeletons"], pixel_size)
        centroids = [k for k, v in f.items() if getattr(v, "ndim", 0) >= 2 and v.shape[-1] == 2]
        if centroids:
            raise FormatError(
                path,
                f"dataset(s) {centroids} hold centroids only (last axis x, y): no skeletons;"
                " read them as tracks (undulate tracks FILE)",
            )
        raise FormatError(path, f"no skeleton dataset found (top level: {sorted(f.keys())})")


def _attribute(table, names, default=None):
    for name in names:
        if name in table.attrs:
            return float(np.asarray(table.attrs[name]).ravel()[0])
    return default


def _field(rows, names, path):
    for name in names:
        if name in rows.dtype.names:
            return np.asarray(rows[name])
    raise FormatError(path, f"table lacks a column {names[0]!r} (has {rows.dtype.names})")


def _tierpsy(path, skeletons, table, worm_id, pixel_size, pixels: bool) -> Recording:
    rows = table[()]
    worm = _field(rows, ("worm_index_joined", "worm_index"), path)
    frame = _field(rows, ("frame_number", "timestamp"), path).astype(int)
    row_of = (
        _field(rows, ("skeleton_id",), path).astype(int)
        if "skeleton_id" in rows.dtype.names
        else np.arange(len(rows))
    )
    fps = _attribute(table, ("expected_fps", "fps"))
    if fps is None or not fps > 0:
        raise FormatError(path, "no frame rate: expected an 'expected_fps' or 'fps' attribute")
    ids, counts = np.unique(worm[row_of >= 0], return_counts=True)
    if ids.size == 0:
        raise FormatError(path, "no skeletons in the trajectories table")
    notes = []
    if worm_id is None:
        chosen = ids[np.argmax(counts)]
        if ids.size > 1:
            notes.append(f"{ids.size} worms in file; using worm {chosen} (most skeletons)")
    else:
        chosen = type(ids[0])(worm_id) if str(worm_id).lstrip("-").isdigit() else worm_id
        if chosen not in ids:
            raise FormatError(path, f"no worm {worm_id!r}; worms: {ids.tolist()}")
    mine = (worm == chosen) & (row_of >= 0)
    if "is_good_skel" in rows.dtype.names:
        bad = mine & (np.asarray(rows["is_good_skel"]) == 0)
        mine &= ~bad
        if bad.any():
            notes.append(
                f"{int(bad.sum())} skeleton(s) flagged not good by Tierpsy treated as missing"
            )
    first, last = frame[worm == chosen].min(), frame[worm == chosen].max()
    n_frames = last - first + 1
    if first < 0:
        raise FormatError(path, f"negative frame number {first} in the trajectories table")
    require_array_size(path, (n_frames, skeletons.shape[1], 2), f"worm {chosen}'s frames")
    if row_of[mine].size and row_of[mine].max() >= skeletons.shape[0]:
        raise FormatError(
            path,
            f"skeleton_id {row_of[mine].max()} points past the {skeletons.shape[0]} "
            "skeletons stored",
        )
    xy = np.full((n_frames, skeletons.shape[1], 2), np.nan)
    xy[frame[mine] - first] = np.asarray(skeletons[()], dtype=float)[row_of[mine]]
    if pixels:
        microns = _attribute(table, ("microns_per_pixel",))
        xy_units = table.attrs.get("xy_units", "pixels")
        xy_units = xy_units.decode() if isinstance(xy_units, bytes) else str(xy_units)
        if pixel_size is None and (microns is None or (microns == 1 and "pix" in xy_units)):
            raise FormatError(
                path,
                "skeletons are in pixels with no microns_per_pixel: give a pixel size (m per px)",
            )
        if pixel_size is None and not (np.isfinite(microns) and microns > 0):
            raise FormatError(path, f"microns_per_pixel must be > 0, got {microns:g}")
        scale = parse_length(pixel_size) if pixel_size is not None else microns * 1e-6
    else:
        scale = 1e-6
    t = (np.arange(n_frames) + first) / fps
    notes.append(
        f"Tierpsy layout, worm {chosen}: {int(mine.sum())} skeletons over {n_frames} frames "
        f"at {fps:g} fps"
    )
    return Recording(
        t,
        xy * scale,
        source=str(path),
        notes=notes,
        metadata={"layout": "tierpsy", "worm": str(chosen)},
    )


def _cropped(path, skeletons, pixel_size) -> Recording:
    if skeletons.ndim != 3 or skeletons.shape[-1] != 2:
        raise FormatError(path, f"/skeletons must be (frames, points, 2), got {skeletons.shape}")
    require_array_size(path, skeletons.shape)
    require_real(skeletons, path, "/skeletons")
    xy = np.asarray(skeletons[()], dtype=float)
    rate = _attribute(skeletons, ("framerate", "fps")) or _attribute(
        skeletons.file, ("framerate", "fps")
    )
    if rate is None or not rate > 0:
        raise FormatError(path, "no frame rate: expected a 'framerate' attribute")
    scale = 1.0 if pixel_size is None else parse_length(pixel_size)
    notes = [
        "WormPose-style skeletons in camera-cropped frames: shapes only, no lab-frame path",
        "coordinates in pixels" + ("" if pixel_size is None else f" x {scale:g} m/px"),
    ]
    meta = {
        "layout": "cropped",
        "lab_frame": False,
        "length_unit": "px" if pixel_size is None else "m",
    }
    return Recording(
        np.arange(len(xy)) / rate, xy * scale, source=str(path), notes=notes, metadata=meta
    )

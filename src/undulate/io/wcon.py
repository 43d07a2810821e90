"""WCON (OpenWorm tracker-commons) reader and writer, written from the specification.

A WCON file is a JSON object with a required ``units`` block (a unit string for ``t``,
``x``, ``y`` and every other numeric field) and ``data``: a record or a list of records,
each with a string ``id``, times ``t`` and per-time skeletons ``x``, ``y``. The same ``id``
may recur in several records (merged by time). Optional per-record fields read here:
origin offsets ``ox``/``oy`` (added to every coordinate; scalar or per time), ``head``
("L": first point is the head, "R": last, "?": unknown; scalar or per time). Missing
values are ``null`` or absent. Unknown keys and ``@``-tagged fields are ignored. Files may
be zipped (``.wcon.zip``) and chunked (``files`` with ``next`` names in the same folder).
"""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import numpy as np

from ..errors import FormatError
from ..geometry import resample_by_arclength
from .recording import Recording, length_scale, time_scale


def _load_json(path: Path) -> dict:
    try:
        if zipfile.is_zipfile(path):
            with zipfile.ZipFile(path) as z:
                names = [n for n in z.namelist() if n.endswith(".wcon") or n.endswith(".json")]
                if len(names) != 1:
                    raise FormatError(path, f"zip must hold one .wcon file, holds {z.namelist()}")
                text = z.read(names[0]).decode("utf-8")
        else:
            text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise FormatError(path, f"cannot read file ({exc.strerror or exc})") from None
    except UnicodeDecodeError:
        raise FormatError(path, "not UTF-8 text") from None
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise FormatError(
            path, f"invalid JSON at line {exc.lineno}, column {exc.colno}: {exc.msg}"
        ) from None
    if not isinstance(doc, dict):
        raise FormatError(path, "top level must be a JSON object")
    return doc


def _chunks(path: Path) -> list[tuple[Path, dict]]:
    """The file and the chunks it links to with ``files.next`` (same folder)."""
    seen, out, todo = set(), [], [path]
    while todo:
        p = todo.pop(0)
        if p.resolve() in seen:
            continue
        seen.add(p.resolve())
        doc = _load_json(p)
        out.append((p, doc))
        files = doc.get("files")
        nxt = files.get("next") if isinstance(files, dict) else None
        todo.extend(p.parent / name for name in ([nxt] if isinstance(nxt, str) else nxt or []))
    return out


def _units(doc: dict, path: Path, pixel_size):
    units = doc.get("units")
    if not isinstance(units, dict):
        raise FormatError(path, "missing the required 'units' object")
    for key in ("t", "x", "y"):
        if key not in units:
            raise FormatError(path, f"units has no entry for '{key}'")
    scales = {"t": time_scale(units["t"], path, "t")}
    for key in ("x", "y", "ox", "oy"):
        if key in units:
            scales[key] = length_scale(units[key], path, pixel_size, what=f"'{key}'")
    scales.setdefault("ox", scales["x"])
    scales.setdefault("oy", scales["y"])
    return scales


def _per_time(value, n: int, path, rid, name):
    """A scalar or per-time list as a list of length n."""
    if isinstance(value, list):
        if len(value) != n:
            raise FormatError(
                path, f"record id {rid}: '{name}' has {len(value)} entries for {n} times"
            )
        return value
    return [value] * n


def _to_float_array(values, path, rid, name) -> np.ndarray:
    if values is None:
        return np.array([np.nan])
    if not isinstance(values, list):
        values = [values]
    try:
        return np.array([np.nan if v is None else float(v) for v in values], dtype=float)
    except (TypeError, ValueError):
        raise FormatError(path, f"record id {rid}: non-numeric value in '{name}'") from None


def _record_frames(rec: dict, path: Path, scales: dict):
    """Yield (id, t, raw, xy, head) for every time of one record: ``raw`` the coordinates
    as written (m) and ``xy`` with the origin offsets added, both ``(points, 2)``."""
    if not isinstance(rec, dict):
        raise FormatError(path, "every entry of 'data' must be an object")
    for key in ("id", "t", "x", "y"):
        if key not in rec:
            raise FormatError(path, f"a record lacks the required field '{key}'")
    rid = rec["id"]
    if not isinstance(rid, str):
        rid = str(rid)
    ts = rec["t"] if isinstance(rec["t"], list) else [rec["t"]]
    n = len(ts)
    scalar_t = not isinstance(rec["t"], list)
    xs = [rec["x"]] if scalar_t else _per_time(rec["x"], n, path, rid, "x")
    ys = [rec["y"]] if scalar_t else _per_time(rec["y"], n, path, rid, "y")
    oxs = _per_time(rec.get("ox", 0.0), n, path, rid, "ox")
    oys = _per_time(rec.get("oy", 0.0), n, path, rid, "oy")
    heads = _per_time(rec.get("head", "L"), n, path, rid, "head")
    for i in range(n):
        if ts[i] is None or not isinstance(ts[i], (int, float)):
            raise FormatError(path, f"record id {rid}: time {i} is not a number")
        x = _to_float_array(xs[i], path, rid, "x") * scales["x"]
        y = _to_float_array(ys[i], path, rid, "y") * scales["y"]
        if x.shape != y.shape:
            raise FormatError(
                path, f"record id {rid}, t={ts[i]}: x has {x.size} points, y has {y.size}"
            )
        ox = np.nan if oxs[i] is None else float(oxs[i]) * scales["ox"]
        oy = np.nan if oys[i] is None else float(oys[i]) * scales["oy"]
        raw = np.stack([x, y], axis=-1)
        head = heads[i] if heads[i] in ("L", "R", "?") else "?"
        if head == "R":
            raw = raw[::-1]
        yield rid, float(ts[i]) * scales["t"], raw, raw + np.array([ox, oy]), head


def read_wcon(path, worm_id: str | None = None, pixel_size: float | None = None) -> Recording:
    """Read one animal's skeletons from a WCON file (plain, zipped or chunked).

    With several ids, ``worm_id`` picks one; without it the id with the most frames is
    taken and a note says so. Records of the same id are merged by time; a time given
    twice with different skeletons is an error. Frames whose point count differs from the
    most common one are resampled by arclength to it (noted).
    """
    path = Path(path)
    frames: dict[str, dict[float, tuple]] = {}
    meta = {}
    for chunk_path, doc in _chunks(path):
        scales = _units(doc, chunk_path, pixel_size)
        if "data" not in doc:
            raise FormatError(chunk_path, "missing the required 'data' field")
        data = doc["data"] if isinstance(doc["data"], list) else [doc["data"]]
        meta = meta or (doc.get("metadata") if isinstance(doc.get("metadata"), dict) else {})
        for rec in data:
            for rid, t, raw, xy, head in _record_frames(rec, chunk_path, scales):
                old = frames.setdefault(rid, {}).get(t)
                if old is None:
                    frames[rid][t] = (xy, head, raw)
                elif old[2].shape != raw.shape or not np.allclose(old[2], raw, equal_nan=True):
                    raise FormatError(chunk_path, f"id {rid}: two different skeletons at t={t} s")
    if not frames:
        raise FormatError(path, "no records in 'data'")
    notes = []
    if worm_id is None:
        worm_id = max(frames, key=lambda k: len(frames[k]))
        if len(frames) > 1:
            notes.append(
                f"file has ids {sorted(frames)}; using id {worm_id!r} "
                f"({len(frames[worm_id])} frames)"
            )
    elif str(worm_id) not in frames:
        raise FormatError(path, f"no id {worm_id!r}; ids are {sorted(frames)}")
    return _assemble(frames[str(worm_id)], path, notes, meta)


def _assemble(by_time: dict, path: Path, notes: list, meta: dict) -> Recording:
    times = np.array(sorted(by_time))
    skeletons = [by_time[t][0] for t in times]
    heads = {by_time[t][1] for t in times}
    counts = np.array([s.shape[0] for s in skeletons])
    n = int(np.bincount(counts).argmax())
    xy = np.full((len(times), n, 2), np.nan)
    resampled = 0
    for i, s in enumerate(skeletons):
        if not np.isfinite(s).all():
            continue
        if s.shape[0] == n:
            xy[i] = s
        elif s.shape[0] >= 2 and n >= 2:
            xy[i] = resample_by_arclength(s, n)
            resampled += 1
    if resampled:
        notes.append(f"{resampled} frame(s) resampled by arclength to {n} points")
    return Recording(
        times, xy, source=str(path), head_known="?" not in heads, notes=notes, metadata=meta
    )


def write_wcon(path, recording: Recording, worm_id: str = "1") -> None:
    """Write a recording as WCON, coordinates in mm and time in s, nulls for gaps."""

    def cells(a):
        return [None if not np.isfinite(v) else round(float(v) * 1e3, 9) for v in a]

    data = {
        "id": worm_id,
        "t": [float(t) for t in recording.t],
        "x": [cells(f[:, 0]) for f in recording.xy],
        "y": [cells(f[:, 1]) for f in recording.xy],
        "head": "L" if recording.head_known else "?",
    }
    doc = {
        "units": {"t": "s", "x": "mm", "y": "mm"},
        "data": [data],
        "metadata": {"software": {"name": "undulate"}},
    }
    Path(path).write_text(json.dumps(doc))

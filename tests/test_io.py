"""Readers and writers: round trips, the real files in ../shared/data, malformed input."""

from __future__ import annotations

import json
import zipfile

import numpy as np
import pytest

from undulate import gaits
from undulate.errors import FormatError, InputError
from undulate.io import (
    Recording,
    read_recording,
    write_csv,
    write_npz,
    write_wcon,
)


@pytest.fixture
def recording() -> Recording:
    gait = gaits.celegans_crawl(n_points=11)
    t = gait.times(0.5, 12)
    xy = gait.shapes(t) + np.array([1e-3, 2e-3])
    xy[4] = np.nan  # a gap
    return Recording(t, xy, source="synthetic")


@pytest.mark.parametrize(
    "writer, suffix", [(write_npz, ".npz"), (write_csv, ".csv"), (write_wcon, ".wcon")]
)
def test_round_trip(tmp_path, recording, writer, suffix):
    path = tmp_path / f"rec{suffix}"
    writer(path, recording)
    back = read_recording(path)
    np.testing.assert_allclose(back.t, recording.t)
    np.testing.assert_allclose(back.xy, recording.xy, rtol=1e-9, atol=1e-15)
    assert [s.start for s in back.segments()] == [0, 5]


def test_npz_units_and_pixels(tmp_path, recording):
    np.savez(tmp_path / "mm.npz", t=recording.t, xy=recording.xy * 1e3, units="mm")
    np.testing.assert_allclose(read_recording(tmp_path / "mm.npz").xy, recording.xy)
    np.savez(tmp_path / "px.npz", t=recording.t, xy=recording.xy / 5e-6, units="px")
    with pytest.raises(FormatError, match="pixel size"):
        read_recording(tmp_path / "px.npz")
    back = read_recording(tmp_path / "px.npz", pixel_size=5e-6)
    np.testing.assert_allclose(back.xy, recording.xy)
    np.savez(tmp_path / "ft.npz", t=recording.t, xy=recording.xy, units="ft")
    with pytest.raises(FormatError, match=r"ft\.npz: unknown length unit 'ft'"):
        read_recording(tmp_path / "ft.npz")


def test_csv_in_microns(tmp_path, recording):
    path = tmp_path / "um.csv"
    write_csv(path, Recording(recording.t, recording.xy * 1e6))
    np.testing.assert_allclose(read_recording(path, units="um").xy, recording.xy)


def test_wcon_zipped_and_chunked(tmp_path, recording):
    write_wcon(tmp_path / "a.wcon", recording)
    with zipfile.ZipFile(tmp_path / "a.wcon.zip", "w") as z:
        z.write(tmp_path / "a.wcon", "a.wcon")
    np.testing.assert_allclose(read_recording(tmp_path / "a.wcon.zip").xy, recording.xy, atol=1e-15)
    doc = json.loads((tmp_path / "a.wcon").read_text())
    rec = doc["data"][0]
    first = {
        **doc,
        "data": [{**rec, "t": rec["t"][:3], "x": rec["x"][:3], "y": rec["y"][:3]}],
        "files": {"current": "c1.wcon", "next": ["c2.wcon"]},
    }
    second = {**doc, "data": [{**rec, "t": rec["t"][3:], "x": rec["x"][3:], "y": rec["y"][3:]}]}
    (tmp_path / "c1.wcon").write_text(json.dumps(first))
    (tmp_path / "c2.wcon").write_text(json.dumps(second))
    back = read_recording(tmp_path / "c1.wcon")
    np.testing.assert_allclose(back.xy, recording.xy, atol=1e-15)


def test_wcon_offsets_head_and_units(tmp_path):
    doc = {
        "units": {"t": "ms", "x": "um", "y": "mm", "ox": "mm", "oy": "mm"},
        "data": [
            {
                "id": "w",
                "t": [0, 40],
                "x": [[0, 100, 200], [0, 100, 200]],
                "y": [[0, 0, 0], [0, 0.1, 0]],
                "ox": [1, 2],
                "oy": 0,
                "head": "R",
            }
        ],
    }
    (tmp_path / "o.wcon").write_text(json.dumps(doc))
    r = read_recording(tmp_path / "o.wcon")
    np.testing.assert_allclose(r.t, [0, 0.04])
    np.testing.assert_allclose(r.xy[0, :, 0], [1.2e-3, 1.1e-3, 1e-3])  # head was last
    np.testing.assert_allclose(r.xy[1, :, 0], [2.2e-3, 2.1e-3, 2e-3])
    np.testing.assert_allclose(r.xy[1, 1, 1], 1e-4)


@pytest.mark.parametrize(
    "content, message",
    [
        ("{not json", "invalid JSON at line 1"),
        ('{"data": []}', "units"),
        ('{"units": {"t": "s", "x": "mm"}, "data": []}', "'y'"),
        ('{"units": {"t": "fortnight", "x": "mm", "y": "mm"}, "data": []}', "time unit"),
        ('{"units": {"t": "s", "x": "mm", "y": "mm"}}', "'data'"),
        ('{"units": {"t": "s", "x": "mm", "y": "mm"}, "data": [{"id": "1", "t": [0]}]}', "'x'"),
        (
            '{"units": {"t": "s", "x": "mm", "y": "mm"}, "data": '
            '[{"id": "1", "t": [0, 1], "x": [[1, 2]], "y": [[1, 2]]}]}',
            "2 times",
        ),
        (
            '{"units": {"t": "s", "x": "mm", "y": "mm"}, "data": '
            '[{"id": "1", "t": [0], "x": [[1, 2]], "y": [[1, 2, 3]]}]}',
            "x has 2 points",
        ),
        (
            '{"units": {"t": "s", "x": "mm", "y": "mm"}, "data": '
            '[{"id": "1", "t": [0], "x": [["a", 2]], "y": [[1, 2]]}]}',
            "not a number",
        ),
        (
            '{"units": {"t": "s", "x": "mm", "y": "mm"}, "data": '
            '[{"id": "1", "t": [0], "x": [[1, 2]], "y": [[1, 2]]},'
            ' {"id": "1", "t": [0], "x": [[1, 3]], "y": [[1, 2]]}]}',
            "two different",
        ),
        ("[1, 2]", "JSON object"),
    ],
)
def test_malformed_wcon(tmp_path, content, message):
    path = tmp_path / "bad.wcon"
    path.write_text(content)
    with pytest.raises(FormatError, match=message) as info:
        read_recording(path)
    assert "bad.wcon" in str(info.value)


@pytest.mark.parametrize(
    "content, message",
    [
        ("x0,y0\n1,2\n", "no 't' column"),
        ("t,x0,y0,x2,y2\n0,1,2,3,4\n", "no index missing"),
        ("t,x0,y0\n0,1\n", "line 2: 2 fields"),
        ("t,x0,y0\n0,1,abc\n", "line 2: column y0"),
        ("t,x0,y0\n,1,2\n", "missing value in column t"),
        ("t\n", "header row and at least one"),
    ],
)
def test_malformed_csv(tmp_path, content, message):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(FormatError, match=message):
        read_recording(path)


def test_unknown_and_missing_files(tmp_path):
    with pytest.raises(FormatError, match="no such file"):
        read_recording(tmp_path / "none.wcon")
    (tmp_path / "x.txt").write_text("1")
    with pytest.raises(FormatError, match="unknown file type"):
        read_recording(tmp_path / "x.txt")
    (tmp_path / "x.npz").write_text("not a zip")
    with pytest.raises(FormatError, match="not a readable NPZ"):
        read_recording(tmp_path / "x.npz")


def test_recording_rejects_bad_time_and_reports_partial_frames():
    xy = np.zeros((3, 4, 2)) + np.arange(4)[None, :, None]
    with pytest.raises(InputError, match="not strictly increasing at frame 2"):
        Recording([0, 1, 1], xy)
    xy[1, 2, 0] = np.nan
    r = Recording([0, 1, 2], xy)
    assert not r.valid[1] and np.isnan(r.xy[1]).all()
    assert "some missing points" in r.notes[0]


def test_unusable_recordings_are_named():
    one_point = Recording([0, 1], np.zeros((2, 1, 2)), source="c.wcon")
    with pytest.raises(InputError, match=r"c\.wcon: 1 point"):
        one_point.require_usable()
    empty = Recording([0, 1], np.full((2, 5, 2), np.nan), source="e.npz")
    with pytest.raises(InputError, match="no valid frame"):
        empty.require_usable()
    single = Recording([0], np.ones((1, 5, 2)) * np.arange(5)[None, :, None], source="s")
    with pytest.raises(InputError, match="no two consecutive"):
        single.require_usable()


# --- real recordings -------------------------------------------------------------------


def test_tierpsy_offfood_wcon(data_dir):
    r = read_recording(data_dir / "tierpsy_wcon" / "ocr-3_offfood_example.wcon")
    assert r.xy.shape == (820, 49, 2)
    assert r.valid.sum() == 482
    assert len(r.segments(min_frames=1)) > 50  # short runs between stage moves
    lengths = np.linalg.norm(np.diff(r.xy[r.valid], axis=1), axis=-1).sum(axis=1)
    assert 0.8e-3 < np.median(lengths) < 1.4e-3  # an adult worm, in metres


def test_tierpsy_onfood_wcon_in_mm_with_irregular_time(data_dir):
    r = read_recording(data_dir / "tierpsy_wcon" / "asic-1_onfood_example.wcon")
    assert r.xy.shape == (212, 49, 2) and r.valid.all()
    assert np.diff(r.t).max() > 0.1 > np.diff(r.t).min()
    lengths = np.linalg.norm(np.diff(r.xy, axis=1), axis=-1).sum(axis=1)
    assert 0.5e-3 < np.median(lengths) < 1.5e-3


def test_tracker_commons_examples(data_dir):
    folder = data_dir / "tracker_commons_wcon"
    plain = read_recording(folder / "minimax.wcon")
    zipped = read_recording(folder / "minimaxzipped.wcon.zip")
    np.testing.assert_array_equal(np.isnan(plain.xy), np.isnan(zipped.xy))
    assert any("ids" in n for n in plain.notes)
    assert read_recording(folder / "minimax.wcon", worm_id="2").frames == 2
    with pytest.raises(FormatError, match="no id '9'"):
        read_recording(folder / "minimax.wcon", worm_id="9")
    off = read_recording(folder / "offset_and_centroid.wcon", worm_id="1")
    np.testing.assert_allclose(off.xy[0, :, 0], [6.5e-3, 7e-3, 7.5e-3])  # x + ox, in m


def test_sibernetic_file_with_malformed_time_unit(data_dir):
    path = data_dir / "tracker_commons_wcon" / "sibernetic_test_small_SIMULATED.wcon"
    with pytest.raises(FormatError, match="unknown time unit 's - check with Andrey!!'"):
        read_recording(path)

"""Seeded byte flips and truncations of a valid EXR frame and of a valid sequence.json: every case is read
correctly or refused with a FormatError that names the file; never another exception, a crash, a hang or a
silent wrong read.

What "read correctly" means:
- EXR: the format has no checksum over pixel data, so a flipped byte inside a pixel chunk may decode to other
  values and no reader can tell. The criterion is therefore by region: a flip in the header or the chunk offset
  table (before the first pixel chunk) must be refused or decode to exactly the original values; a flip inside
  the pixel chunks must be refused or decode to the original channels, sizes and dtypes; a truncated file must be
  refused (it lacks at least one chunk) or decode exactly. A decode is also deterministic (two reads agree).
- sequence.json: a flip can turn one valid number into another, which is undetectable; the criterion is that
  what is read is exactly what the file says: a parsed file dumps back to the JSON it holds (no coercion of a
  string to a number, no key dropped), and everything else is a FormatError naming the file.

The EXR cases run in a child process with a time limit, so a crash or a hang in the decoder fails the test.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rtdenoise.errors import FormatError
from rtdenoise.sequence import Sequence

CASES = 300  # per file: 2/3 flips, 1/3 truncations

EXR_FUZZ = r'''
import json, struct, sys
from pathlib import Path
import numpy as np
from rtdenoise.errors import FormatError
from rtdenoise.exr import read_exr

src, work, seed, cases = Path(sys.argv[1]), Path(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
names, size = json.loads(sys.argv[5]), tuple(json.loads(sys.argv[6]))
good = src.read_bytes()
orig = read_exr(src, names, size=size)
# the header ends with a 0 byte after its attributes (name\0 type\0 int32 size, value); the offset table follows,
# and its first entry is where the first pixel chunk starts
pos = 8
while good[pos] != 0:
    pos = good.index(b"\0", pos) + 1
    pos = good.index(b"\0", pos) + 1
    (n,) = struct.unpack_from("<i", good, pos)
    pos += 4 + n
data_start = struct.unpack_from("<Q", good, pos + 1)[0]
rng = np.random.default_rng(seed)
tally = {"refused": 0, "identical": 0, "changed_pixels": 0}
bad = []
for case in range(cases):
    b = bytearray(good)
    if case % 3 == 2:
        cut = int(rng.integers(0, len(good)))
        b, where, region = b[:cut], cut, "truncated"
    else:
        where = int(rng.integers(0, len(good)))
        b[where] ^= 1 << int(rng.integers(0, 8))
        region = "header" if where < data_start else "pixels"
    p = work / f"case{case:03d}.exr"
    p.write_bytes(bytes(b))
    try:
        got = read_exr(p, names, size=size)
        again = read_exr(p, names, size=size)
    except FormatError as e:
        if str(p) not in str(e):
            bad.append(f"case {case} ({region} @{where}): message does not name the file: {e}")
        tally["refused"] += 1
        continue
    except Exception as e:
        bad.append(f"case {case} ({region} @{where}): {type(e).__name__}: {e}")
        continue
    finally:
        p.unlink()
    same_structure = all(got[n].shape == orig[n].shape and got[n].dtype == orig[n].dtype for n in names)
    identical = same_structure and all(np.array_equal(got[n], orig[n], equal_nan=True) for n in names)
    deterministic = all(np.array_equal(got[n], again[n], equal_nan=True) for n in names)
    if not deterministic or not same_structure or (not identical and region != "pixels"):
        bad.append(f"case {case} ({region} @{where}): decoded {'differently' if same_structure else 'wrong shape'}")
    tally["identical" if identical else "changed_pixels"] += 1
print(json.dumps({"tally": tally, "bad": bad, "data_start": data_start, "size": len(good)}))
'''


@pytest.fixture(scope="module")
def small_exr(tmp_path_factory, conformance_dir):
    """A real frame (conformance room_x1 frame 1) cut to 16x16 with colour, normal and depth: ZIP and uncompressed."""
    from rtdenoise.exr import read_exr, write_exr

    root = tmp_path_factory.mktemp("fuzz_exr")
    a = read_exr(conformance_dir / "room_x1" / "input" / "0001.exr", ["color", "normal", "depth"])
    crop = {k: np.ascontiguousarray(v[:, 20:36, 24:40]) for k, v in a.items()}
    out = {}
    for comp in ("zip", "none"):
        out[comp] = root / f"frame_{comp}.exr"
        write_exr(out[comp], crop, compression=comp)
    return out


@pytest.mark.parametrize("compression", ["zip", "none"])
def test_exr_reader_refuses_or_reads_every_flip_and_truncation(small_exr, tmp_path, compression):
    r = subprocess.run([sys.executable, "-c", EXR_FUZZ, str(small_exr[compression]), str(tmp_path), "19",
                        str(CASES), json.dumps(["color", "normal", "depth"]), "[16, 16]"],
                       capture_output=True, text=True, timeout=240)
    assert r.returncode == 0, f"the decoder crashed (rc {r.returncode}): {r.stderr[-2000:]}"
    res = json.loads(r.stdout.strip().splitlines()[-1])
    assert res["bad"] == [], res["bad"][:10]
    t = res["tally"]
    assert sum(t.values()) == CASES
    assert t["refused"] >= CASES // 3  # every truncation that cuts a chunk, and most header flips
    if compression == "none":
        assert t["changed_pixels"] > 0  # raw pixel bytes: flips there decode to other values (no checksum)


def _dump(meta) -> object:
    return json.loads(meta.model_dump_json(exclude_none=True))


def test_sequence_json_reader_refuses_or_reads_exactly_what_the_file_says(tmp_path, conformance_dir):
    src = conformance_dir / "room_x1"
    seq = tmp_path / "seq"
    seq.mkdir()
    good = (src / "sequence.json").read_bytes()
    rng = np.random.default_rng(23)
    tally = {"refused": 0, "read": 0}
    for case in range(CASES):
        b = bytearray(good)
        if case % 3 == 2:
            b = b[:int(rng.integers(0, len(good)))]
        else:
            b[int(rng.integers(0, len(good)))] ^= 1 << int(rng.integers(0, 8))
        path = seq / "sequence.json"
        path.write_bytes(bytes(b))
        try:
            meta = Sequence(seq).meta
        except FormatError as e:
            assert str(path) in str(e), (case, str(e))
            tally["refused"] += 1
            continue
        raw = json.loads(bytes(b))
        if isinstance(raw.get("scene"), dict) or raw.get("scene") is None:
            raw.pop("scene", None) if raw.get("scene") is None else None
        assert _dump(meta) == raw, f"case {case}: read something else than the file holds"
        tally["read"] += 1
    assert tally["refused"] > CASES // 2 and tally["read"] > 0, tally

"""EXR I/O through the OpenEXR package: multi-channel, half or float, ZIP/PIZ, reading only what is asked.

Channels are addressed by the format's names (``color``, ``normal``...) and come back as numpy arrays of
shape (C, H, W) in the file's own dtype (float16 or float32), so a round trip is bit-exact.
Reading uses OpenEXR's ``InputFile`` because it decodes only the requested channels; writing uses
``OpenEXR.File``.
"""

from __future__ import annotations

import os
import struct
from pathlib import Path
from typing import Iterable, Mapping

import Imath
import numpy as np
import OpenEXR

from .channels import CHANNELS, spec
from .errors import ChannelDTypeError, ChannelSizeError, MissingChannelError, TruncatedFileError

_PT = Imath.PixelType
_NP_OF = {_PT.HALF: np.float16, _PT.FLOAT: np.float32}
COMPRESSIONS = {
    "none": OpenEXR.NO_COMPRESSION,
    "zip": OpenEXR.ZIP_COMPRESSION,
    "piz": OpenEXR.PIZ_COMPRESSION,
}


# scanlines per chunk of each compression (OpenEXR's numbering), for the layout check below
_LINES_PER_CHUNK = {0: 1, 1: 1, 2: 1, 3: 16, 4: 32, 5: 16, 6: 32, 7: 32, 8: 32, 9: 256}
_HEADER_READ = 1 << 20


def _check_layout(path: Path) -> None:
    """Refuse a file whose header or chunk table is inconsistent before OpenEXR decodes it: the C decoder trusts
    some fields (a channel's sampling, the chunk offsets) and can crash the process on a corrupt value.

    Checks: magic and version, a single-part scanline image (the format, docs/FORMAT.md), every attribute within
    the file, channels of type uint/half/float with sampling 1, a known compression, a data window of positive
    size, and an offset table whose every entry points at a chunk leader (its first scanline and packed size)
    that lies within the file.
    """
    size = path.stat().st_size
    with open(path, "rb") as fh:
        head = fh.read(_HEADER_READ)

        def bad(what: str) -> TruncatedFileError:
            return TruncatedFileError(f"{path}: not a readable EXR file ({what})")

        if len(head) < 8 or head[:4] != b"\x76\x2f\x31\x01":
            raise bad("no EXR magic number")
        (version,) = struct.unpack_from("<I", head, 4)
        if version & 0xFF != 2 or version & 0x1A00:  # tiled (0x200), deep (0x800), multi-part (0x1000)
            raise bad(f"version field {version:#x}: expected a single-part scanline image")
        attrs, pos = {}, 8
        try:
            while head[pos] != 0:
                end = head.index(b"\0", pos)
                tend = head.index(b"\0", end + 1)
                name, kind = head[pos:end].decode("utf-8"), head[end + 1:tend].decode("utf-8")
                (n,) = struct.unpack_from("<i", head, tend + 1)
                if n < 0 or tend + 5 + n > len(head):
                    raise bad(f"attribute {name!r} runs past the header")
                attrs[name] = head[tend + 5:tend + 5 + n]
                if kind == "string":
                    attrs[name].decode("utf-8")
                pos = tend + 5 + n
        except UnicodeDecodeError:
            raise bad("an attribute name or text that is not UTF-8") from None
        except (IndexError, ValueError, struct.error):
            raise bad("header cut short") from None
        for key in ("channels", "compression", "dataWindow"):
            if key not in attrs:
                raise bad(f"no {key!r} attribute")
        ch, k = attrs["channels"], 0
        while k < len(ch) and ch[k] != 0:
            end = ch.find(b"\0", k)
            if end < 0 or end + 17 > len(ch):
                raise bad("channel list cut short")
            try:  # the OpenEXR module crashes on a name that is not UTF-8
                ch[k:end].decode("utf-8")
            except UnicodeDecodeError:
                raise bad(f"channel name {ch[k:end]!r} is not UTF-8") from None
            ptype, xs, ys = struct.unpack_from("<i", ch, end + 1)[0], *struct.unpack_from("<ii", ch, end + 9)
            if ptype not in (0, 1, 2) or xs != 1 or ys != 1:
                raise bad(f"channel {ch[k:end].decode('latin-1')!r}: pixel type {ptype}, sampling {xs}x{ys}")
            k = end + 17
        compression = attrs["compression"][0] if attrs["compression"] else -1
        if compression not in _LINES_PER_CHUNK:
            raise bad(f"unknown compression {compression}")
        x0, y0, x1, y1 = struct.unpack("<4i", attrs["dataWindow"][:16].ljust(16, b"\0"))
        if x1 < x0 or y1 < y0 or (x1 - x0 + 1) * (y1 - y0 + 1) > 1 << 28:
            raise bad(f"data window ({x0}, {y0})-({x1}, {y1})")
        lines = _LINES_PER_CHUNK[compression]
        chunks = (y1 - y0 + lines) // lines
        table = pos + 1
        fh.seek(table)
        raw = fh.read(8 * chunks)
        if len(raw) < 8 * chunks:
            raise bad("chunk offset table cut short")
        for offset in struct.unpack(f"<{chunks}Q", raw):
            if not table + 8 * chunks <= offset <= size - 8:
                raise bad(f"chunk offset {offset} outside the file ({size} bytes)")
            fh.seek(offset)
            y, packed = struct.unpack("<ii", fh.read(8))
            if (y - y0) % lines or not y0 <= y <= y1 or packed < 0 or offset + 8 + packed > size:
                raise bad(f"chunk at {offset}: scanline {y}, {packed} bytes")


def _open(path: Path) -> OpenEXR.InputFile:
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such EXR file")
    _check_layout(path)
    try:
        f = OpenEXR.InputFile(str(path))
    except Exception as e:  # OpenEXR raises plain exceptions for bad magic / short headers
        raise TruncatedFileError(f"{path}: cannot read EXR header ({e})") from e
    if not f.isComplete():
        f.close()
        raise TruncatedFileError(f"{path}: file is incomplete (truncated write?)")
    return f


def exr_info(path: str | os.PathLike) -> tuple[tuple[int, int], dict[str, str]]:
    """Return ((W, H), {exr channel name: 'half'|'float'|'uint'}) from the header only."""
    path = Path(path)
    f = _open(path)
    try:
        h = f.header()
    finally:
        f.close()
    dw = h["dataWindow"]
    size = (dw.max.x - dw.min.x + 1, dw.max.y - dw.min.y + 1)
    names = {0: "uint", 1: "half", 2: "float"}
    return size, {k: names[v.type.v] for k, v in h["channels"].items()}


def read_exr(
    path: str | os.PathLike,
    channels: Iterable[str],
    size: tuple[int, int] | None = None,
) -> dict[str, np.ndarray]:
    """Read the named format channels of an EXR file.

    Args:
        path: the EXR file.
        channels: format channel names (``"color"``, ``"depth"``...); only these are decoded.
        size: expected (W, H); a mismatch raises :class:`ChannelSizeError`.

    Returns:
        ``{name: array (C, H, W)}`` in the stored dtype (float16 or float32).
    """
    path = Path(path)
    f = _open(path)
    try:
        h = f.header()
        dw = h["dataWindow"]
        w, hgt = dw.max.x - dw.min.x + 1, dw.max.y - dw.min.y + 1
        if size is not None and (w, hgt) != tuple(size):
            raise ChannelSizeError(f"{path}: image is {w}x{hgt}, expected {size[0]}x{size[1]} (W x H)")
        present = h["channels"]
        out: dict[str, np.ndarray] = {}
        for name in channels:
            sp = spec(name)
            planes = []
            for exr_name in sp.exr_names:
                if exr_name not in present:
                    raise MissingChannelError(
                        f"{path}: missing channel {exr_name!r} (needed for {name!r}); "
                        f"present: {', '.join(sorted(present))}"
                    )
                pt = present[exr_name].type.v
                if pt not in _NP_OF:
                    raise ChannelDTypeError(f"{path}: channel {exr_name!r} is uint, expected half or float")
                try:
                    raw = f.channel(exr_name, _PT(pt))
                except Exception as e:
                    raise TruncatedFileError(f"{path}: cannot decode channel {exr_name!r} ({e})") from e
                arr = np.frombuffer(raw, dtype=_NP_OF[pt])
                if arr.size != w * hgt:
                    raise TruncatedFileError(f"{path}: channel {exr_name!r} has {arr.size} values, expected {w * hgt}")
                planes.append(arr.reshape(hgt, w))
            dtypes = {p.dtype for p in planes}
            if len(dtypes) > 1:
                raise ChannelDTypeError(f"{path}: components of {name!r} mix half and float")
            out[name] = np.stack(planes, 0)
        return out
    finally:
        f.close()


def write_exr(
    path: str | os.PathLike,
    channels: Mapping[str, np.ndarray],
    compression: str = "zip",
    atomic: bool = True,
) -> None:
    """Write format channels ``{name: array (C, H, W)}`` (float16 or float32 each) to an EXR file.

    With ``atomic`` the file is written to a temporary name beside the target and renamed, so a killed
    writer never leaves a truncated frame under the final name.
    """
    path = Path(path)
    planes: dict[str, np.ndarray] = {}
    shape = None
    for name, arr in channels.items():
        sp = spec(name)
        arr = np.asarray(arr)
        if arr.ndim != 3 or arr.shape[0] != sp.size:
            raise ValueError(f"channel {name!r}: expected shape ({sp.size}, H, W), got {arr.shape}")
        if arr.dtype not in (np.float16, np.float32):
            raise ValueError(f"channel {name!r}: expected float16 or float32, got {arr.dtype}")
        if shape is None:
            shape = arr.shape[1:]
        elif arr.shape[1:] != shape:
            raise ValueError(f"channel {name!r}: size {arr.shape[1:]} differs from {shape}")
        for comp, exr_name in zip(arr, sp.exr_names):
            planes[exr_name] = np.ascontiguousarray(comp)
    if not planes:
        raise ValueError(f"{path}: nothing to write")
    header = {"compression": COMPRESSIONS[compression], "type": OpenEXR.scanlineimage}
    path.parent.mkdir(parents=True, exist_ok=True)
    target = path.with_name(path.name + f".tmp{os.getpid()}") if atomic else path
    # OpenEXR picks the output file type from the suffix, so keep ".exr" at the end of the temp name.
    target = target.with_name(target.name + ".exr") if atomic else target
    with OpenEXR.File(header, planes) as f:
        f.write(str(target))
    if atomic:
        os.replace(target, path)


def known_channels_in(exr_channel_names: Iterable[str]) -> list[str]:
    """Format channels fully present in a list of EXR channel names."""
    names = set(exr_channel_names)
    return [c for c, s in CHANNELS.items() if all(n in names for n in s.exr_names)]

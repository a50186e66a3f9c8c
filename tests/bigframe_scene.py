"""A scene folder whose photos are upsampled copies of another's, with the calibration scaled exactly
(issue 14.4: big frames with known content). Shared by tests/test_bigframe.py and benchmarks/bigframe.py.

Pixel coordinates have their origin at the frame's corner (conventions.md: pixel centres at i + 0.5), so
scaling width, height, f, cx, cy, b1 and b2 by s maps every world point to s x its old pixel; PIL's
resize samples output pixel centre i + 0.5 at input (i + 0.5) / s, the same map. The buildings, the
orientations and the ground truth are the source's (truth/ is linked, not copied)."""
from __future__ import annotations

import os
import re
import shutil
from pathlib import Path

from PIL import Image

#: calibration elements that are lengths in pixels (scaled by s); the k*, p* act on normalised
#: coordinates and stay
PIXEL_TERMS = ("width", "height", "f", "cx", "cy", "b1", "b2")


def scale_calibration_xml(text: str, s: float) -> str:
    """The calibration XML with every pixel term scaled by ``s`` (width and height rounded to whole pixels)."""
    def one(m: re.Match) -> str:
        tag, value = m.group(1), float(m.group(2))
        new = str(int(round(value * s))) if tag in ("width", "height") else repr(value * s)
        return f"<{tag}>{new}</{tag}>"
    return re.sub(r"<(" + "|".join(PIXEL_TERMS) + r")>\s*([-+0-9.eE]+)\s*</\1>", one, text)


def upsample_scene(src: Path, dst: Path, s: int, quality: int = 92) -> Path:
    """``dst``: the scene folder ``src`` (fxtex.synth layout: calibration.xml, images/*.jpg) with every
    photo resized by the whole factor ``s`` (bilinear: the interpolation a bake of the source applies to its pixels, with no overshoot) and saved as JPEG at ``quality``, and the
    calibration scaled. Written once: an existing dst/scene.toml is reused."""
    src, dst = Path(src), Path(dst)
    if (dst / "scene.toml").exists():
        return dst
    tmp = dst.with_name(dst.name + ".partial")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    for entry in src.iterdir():
        if entry.name == "images":
            continue
        if entry.name == "calibration.xml":
            (tmp / entry.name).write_text(scale_calibration_xml(entry.read_text(), s))
        elif entry.is_dir():
            os.symlink(entry.resolve(), tmp / entry.name)
        else:
            shutil.copy2(entry, tmp / entry.name)
    (tmp / "images").mkdir()
    for photo in sorted((src / "images").iterdir()):
        with Image.open(photo) as im:
            big = im.convert("RGB").resize((im.width * s, im.height * s), Image.BILINEAR)
        big.save(tmp / "images" / (photo.stem + ".jpg"), quality=quality)
        del big
    shutil.rmtree(dst, ignore_errors=True)
    tmp.rename(dst)
    return dst

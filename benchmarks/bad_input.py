"""Time ``fxtex info`` on hostile variants of a small scene (issue 9 point 2 and the readers' review).

Each case writes one corrupted file into a fresh copy of a 3-photo scene and runs
``fxtex.cli.main(["info", SCENE])`` in-process; prints the case, the file's size, the exit status,
the wall time and the first 90 characters of the one stderr line. Target: exit 2 for every refused case; the issue-9 XML cases < 2 s.

    .venv/bin/python benchmarks/bad_input.py
"""
from __future__ import annotations

import contextlib
import io
import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))            # this checkout's fxtex, not an installed copy
sys.path.insert(0, str(ROOT / "tests"))

from scenefiles import SMALL_CAL, calibration_xml, write_scene  # noqa: E402

from fxtex.cli.main import main  # noqa: E402


def billion_laughs() -> str:
    ents = ['<!ENTITY lol "lol">'] + [f'<!ENTITY lol{i} "{("&lol;" if i == 1 else f"&lol{i - 1};") * 10}">'
                                      for i in range(1, 10)]
    body = calibration_xml(SMALL_CAL).split("\n", 1)[1].replace("<date>2024-01-01T00:00:00Z</date>", "<date>&lol9;</date>")
    return '<?xml version="1.0"?>\n<!DOCTYPE calibration [\n' + "\n".join(ents) + "\n]>\n" + body


def big_date(mib: int) -> str:
    line = "2024-01-01T00:00:00Z " * 4 + "\n"
    return calibration_xml(SMALL_CAL).replace("<date>2024-01-01T00:00:00Z</date>",
                                              "<date>" + line * (mib * 2 ** 20 // len(line)) + "</date>")


def comb_obj(teeth: int) -> str:
    pts = [(0.0, 0.0), (2.0 * teeth, 0.0)]
    for i in range(teeth, 0, -1):
        pts += [(2.0 * i - 0.5, 10.0), (2.0 * i - 1.0, 1.0)]
    return ("".join(f"v {500000 + x!r} {4400000 + y!r} 5.0\n" for x, y in pts)
            + "f " + " ".join(str(i + 1) for i in range(len(pts))) + "\n")


CASES = {
    "calibration: billion laughs in <date>": ("calibration.xml", billion_laughs),
    "calibration: 8 MiB multi-line <date>": ("calibration.xml", lambda: big_date(8)),
    "calibration: 200k empty elements": ("calibration.xml", lambda: calibration_xml(SMALL_CAL).replace(
        "</calibration>", "<x/>" * 200_000 + "</calibration>")),
    "calibration: 16 MiB of <camera> elements (cameras.xml)": ("calibration.xml", lambda: (
        "<document><chunk><cameras>" + "<camera><x/></camera>" * 800_000 + "</cameras></chunk></document>")),
    "scene.toml: 5000 nested arrays": ("scene.toml", lambda: "x = " + "[" * 5000 + "\n"),
    "exterior: 20 M empty lines": ("exterior.txt", lambda: "\n" * 20_000_000),
    "exterior: 8 MiB comment lines": ("exterior.txt", lambda: "#\n" * 4_000_000),
    "exterior: comma-separated": ("exterior.txt", lambda: "IMG_0000,500000,4400000,120,0,0,0\n"),
    "buildings: concave polygon, 1202 corners": ("buildings.obj", lambda: comb_obj(600)),
    "buildings: concave polygon, 998 corners (accepted)": ("buildings.obj", lambda: comb_obj(498)),
}


def main_() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        base = write_scene(Path(tmp) / "base", 3)
        print(f"{'case':58s} {'bytes':>10s} {'exit':>4s} {'s':>6s}  stderr")
        for name, (file, make) in CASES.items():
            root = Path(tmp) / "case"
            shutil.rmtree(root, ignore_errors=True)
            shutil.copytree(base, root)
            text = make()
            (root / file).write_text(text, encoding="utf-8")
            err = io.StringIO()
            t = time.perf_counter()
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
                rc = main(["info", str(root)])
            dt = time.perf_counter() - t
            line = err.getvalue().strip().replace(str(root) + "/", "")
            print(f"{name:58s} {len(text):10d} {rc:4d} {dt:6.2f}  {line[:90]}")


if __name__ == "__main__":
    main_()

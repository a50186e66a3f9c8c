"""Readers of the Metashape calibration XML and the Omega-Phi-Kappa export (conventions.md §1, §3)."""
import re

import numpy as np
import pytest
from camera_vectors import CAL, OPK, C, M
from scenefiles import (
    OPK_HEADER,
    TEST_CAMERA_OPK_LINE,
    calibration_xml,
    cameras_xml,
    old_calibration_xml,
    opk_line,
    write_opk,
)

from fxtex.camera import Calibration, rotation_from_opk
from fxtex.errors import SceneError
from fxtex.scene.formats.metashape_xml import read_calibration
from fxtex.scene.formats.opk import _rotations_from_opk, read_opk

CONVENTIONS_XML = """<?xml version="1.0" encoding="UTF-8"?>
<calibration>
  <projection>frame</projection>
  <width>6000</width>
  <height>4000</height>
  <f>8000</f>
  <cx>12.5</cx>
  <cy>-7.25</cy>
  <b1>0.5</b1>
  <b2>-0.2</b2>
  <k1>-0.08</k1>
  <k2>0.02</k2>
  <k3>-0.001</k3>
  <p1>0.0004</p1>
  <p2>-0.0003</p2>
  <date>2024-01-01T00:00:00Z</date>
</calibration>
"""


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def error_of(fn, *args, **kw) -> str:
    with pytest.raises(SceneError) as info:
        fn(*args, **kw)
    return str(info.value)


# ---------------------------------------------------------------------------------- calibration XML


def test_conventions_calibration_reads_every_term(tmp_path):
    cal = read_calibration(write(tmp_path, "c.xml", CONVENTIONS_XML))
    assert cal == Calibration(width=6000, height=4000, f=8000.0, cx=12.5, cy=-7.25, b1=0.5, b2=-0.2, k1=-0.08,
                              k2=0.02, k3=-0.001, p1=0.0004, p2=-0.0003)
    assert isinstance(cal.width, int) and isinstance(cal.height, int)


def test_missing_terms_default_to_zero_and_order_does_not_matter(tmp_path):
    text = ("<calibration><b2>1.5</b2><f>100</f><height>30</height><k2>0.1</k2>"
            "<width>40</width><projection>frame</projection></calibration>")
    cal = read_calibration(write(tmp_path, "c.xml", text))
    assert cal == Calibration(width=40, height=30, f=100.0, b2=1.5, k2=0.1)


@pytest.mark.parametrize("projection", ["fisheye", "spherical", "cylindrical"])
def test_projection_other_than_frame_is_rejected_naming_line(tmp_path, projection):
    p = write(tmp_path, "c.xml", CONVENTIONS_XML.replace(">frame<", f">{projection}<"))
    msg = error_of(read_calibration, p)
    assert msg.startswith(f"{p}:3: ") and projection in msg and "frame" in msg


@pytest.mark.parametrize("old,new,expect", [
    ("<f>8000</f>", "<f>8e3x</f>", r":6: <f> is not a number: '8e3x'"),
    ("<k1>-0.08</k1>", "<k1>nan</k1>", r":11: <k1> must be finite"),
    ("<f>8000</f>", "", r":2: <calibration> has no <f>"),
    ("<f>8000</f>", "<f>0</f>", r":6: <f> must be > 0"),
    ("<f>8000</f>", "<f>-5</f>", r":6: <f> must be > 0"),
    ("<width>6000</width>", "", r":2: <calibration> has no <width>"),
    ("<height>4000</height>", "<height>40.5</height>", r":5: <height> must be a positive whole number"),
    ("<cx>12.5</cx>", "<cx>12.5</cx><cx>1</cx>", r":7: <cx> given twice \(first on line 7\)"),
    ("</calibration>", "</calibratio>", r":17: not well-formed XML"),
])
def test_bad_calibration_names_file_and_line(tmp_path, old, new, expect):
    p = write(tmp_path, "c.xml", CONVENTIONS_XML.replace(old, new))
    msg = error_of(read_calibration, p)
    assert msg.startswith(str(p)) and re.search(expect, msg), msg


def test_missing_calibration_file_is_a_scene_error(tmp_path):
    msg = error_of(read_calibration, tmp_path / "nope.xml")
    assert str(tmp_path / "nope.xml") in msg


def test_cameras_xml_sensor_prefers_adjusted_over_initial(tmp_path):
    initial = Calibration(width=6000, height=4000, f=7900.0)
    p = write(tmp_path, "cameras.xml", cameras_xml(CAL, initial=initial))
    assert read_calibration(p) == CAL


def test_cameras_xml_fisheye_sensor_is_rejected(tmp_path):
    p = write(tmp_path, "cameras.xml", cameras_xml(CAL, sensor_type="fisheye"))
    msg = error_of(read_calibration, p)
    assert msg.startswith(f"{p}:") and "fisheye" in msg


def test_old_photoscan_format_is_refused_by_default(tmp_path):
    p = write(tmp_path, "old.xml", old_calibration_xml(8000.5, 8000.0, 3012.5, 1992.75, 6000, 4000))
    msg = error_of(read_calibration, p)
    assert msg.startswith(f"{p}:6: ") and "old PhotoScan" in msg


def test_old_photoscan_format_converts_when_allowed(tmp_path):
    p = write(tmp_path, "old.xml", old_calibration_xml(8000.5, 8000.0, 3012.5, 1992.75, 6000, 4000, skew=-0.2,
                                                       k1=-0.08, p1=-0.0003, p2=0.0004))
    cal = read_calibration(p, allow_old_format=True)
    # f = fy, B1 = fx - fy, B2 = skew, cx/cy absolute -> offsets, p1/p2 swapped (conventions.md §3)
    assert cal == Calibration(width=6000, height=4000, f=8000.0, b1=0.5, b2=-0.2, cx=12.5, cy=-7.25, k1=-0.08,
                              p1=0.0004, p2=-0.0003)


def test_calibration_writer_round_trips(tmp_path):
    assert read_calibration(write(tmp_path, "c.xml", calibration_xml(CAL))) == CAL


# ---------------------------------------------------------------------------------- OPK


def test_conventions_opk_line_parses_to_the_test_camera_exactly(tmp_path):
    p = write_opk(tmp_path / "ext.txt", [TEST_CAMERA_OPK_LINE])
    (rec,) = read_opk(p)
    assert rec.photo_id == "OBL_0001" and rec.line == 3
    assert rec.position.dtype == np.float64 and rec.rotation.dtype == np.float64
    np.testing.assert_array_equal(rec.position, C)
    np.testing.assert_allclose(rec.rotation, M, rtol=0, atol=1e-15)
    assert (rec.omega, rec.phi, rec.kappa) == OPK
    np.testing.assert_allclose(rec.exterior.optical_axis,
                               [0.0697564737441253, 0.5286284075391818, -0.8459822936169371], rtol=0, atol=1e-15)


def test_angles_only_line_builds_m_from_the_angles(tmp_path):
    p = write_opk(tmp_path / "ext.txt", [opk_line("OBL_0001", C, *OPK, matrix=False)])
    (rec,) = read_opk(p)
    np.testing.assert_allclose(rec.rotation, M, rtol=0, atol=1e-15)


def test_batched_rotation_equals_the_scalar_model():
    rng = np.random.default_rng(7)
    angles = rng.uniform([-90, -89, -180], [90, 89, 180], size=(200, 3))
    batched = _rotations_from_opk(angles)
    scalar = np.stack([rotation_from_opk(*a) for a in angles])
    np.testing.assert_allclose(batched, scalar, rtol=0, atol=1e-15)


def test_tab_split_keeps_spaces_in_labels_and_whitespace_is_a_fallback(tmp_path):
    lines = [opk_line("photo with spaces", C, *OPK), opk_line("SPACED", C + 1, *OPK, sep="   ")]
    recs = read_opk(write_opk(tmp_path / "ext.txt", lines))
    assert [r.photo_id for r in recs] == ["photo with spaces", "SPACED"]
    assert [r.line for r in recs] == [3, 4]


def test_pix4d_header_line_is_skipped(tmp_path):
    text = "imageName X Y Z Omega Phi Kappa\n" + opk_line("IMG_1.JPG", C, *OPK, matrix=False, sep=" ") + "\n"
    (rec,) = read_opk(write(tmp_path, "p4d.txt", text))
    assert rec.photo_id == "IMG_1.JPG" and rec.line == 2


def test_matrix_contradicting_the_angles_is_rejected_with_both(tmp_path):
    bad = rotation_from_opk(32.0, -4.0, 91.001)   # a proper rotation, 0.001 deg of kappa away
    line = opk_line("OBL_0001", C, *OPK, M=bad)
    p = write_opk(tmp_path / "ext.txt", [opk_line("A", C, *OPK), line])
    msg = error_of(read_opk, p)
    assert msg.startswith(f"{p}:4: ") and "contradicts the angles" in msg
    assert "file M" in msg and "M from omega/phi/kappa = (32, -4, 91)" in msg


def test_matrix_that_is_not_a_rotation_is_rejected(tmp_path):
    p = write_opk(tmp_path / "ext.txt", [opk_line("A", C, *OPK, M=M * 1.01)])
    msg = error_of(read_opk, p)
    assert msg.startswith(f"{p}:3: ") and "not a rotation" in msg


@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "NaN"])
@pytest.mark.parametrize("field", [2, 5, 9])
def test_non_finite_values_are_rejected(tmp_path, value, field):
    parts = TEST_CAMERA_OPK_LINE.split("\t")
    parts[field] = value
    p = write_opk(tmp_path / "ext.txt", ["\t".join(parts)])
    msg = error_of(read_opk, p)
    assert msg.startswith(f"{p}:3: ") and "non-finite" in msg


@pytest.mark.parametrize("line,expect", [
    ("A\t1\t2\t3", "expected 7 fields"),
    ("A\t500100\tx\t800\t0\t0\t0", "Y is not a number: 'x'"),
    ("\t500100\t4400200\t800\t0\t0\t0", "empty PhotoID"),
])
def test_malformed_lines_name_file_and_line(tmp_path, line, expect):
    p = write_opk(tmp_path / "ext.txt", [opk_line("OK", C, *OPK), line])
    msg = error_of(read_opk, p)
    assert msg.startswith(f"{p}:4: ") and expect in msg


def test_duplicate_photo_id_is_rejected(tmp_path):
    p = write_opk(tmp_path / "ext.txt", [opk_line("A", C, *OPK), opk_line("B", C, *OPK), opk_line("A", C, *OPK)])
    msg = error_of(read_opk, p)
    assert msg.startswith(f"{p}:5: ") and "duplicate PhotoID 'A' (first on line 3)" in msg


def test_upward_optical_axis_is_a_warning_not_an_error(tmp_path):
    p = write_opk(tmp_path / "ext.txt", [opk_line("DOWN", C, 0, 0, 0), opk_line("UP", C, 180, 0, 0)])
    warnings = []
    recs = read_opk(p, warnings=warnings)
    assert len(recs) == 2 and len(warnings) == 1
    assert warnings[0].startswith(f"{p}:4: ") and "'UP'" in warnings[0]


def test_geographic_export_is_rejected(tmp_path):
    p = write_opk(tmp_path / "ext.txt", [opk_line("A", (11.57, 48.13, 800), *OPK), opk_line("B", (11.58, 48.14, 800), *OPK)])
    msg = error_of(read_opk, p)
    assert msg.startswith(f"{p}:3: ") and "lon" in msg and "projected CRS" in msg


def test_file_without_cameras_is_rejected(tmp_path):
    p = write(tmp_path, "ext.txt", OPK_HEADER.format(n=0))
    assert "no camera lines" in error_of(read_opk, p)


def test_non_utf8_file_names_line(tmp_path):
    p = tmp_path / "ext.txt"
    p.write_bytes(OPK_HEADER.format(n=1).encode() + b"caf\xe9\t1\t2\t3\t0\t0\t0\n")
    assert error_of(read_opk, p).startswith(f"{p}:3: ")


@pytest.mark.parametrize("eol", ["\n", "\r\n", "\r"])
def test_line_numbers_count_blank_and_comment_lines_for_any_line_end(tmp_path, eol):
    lines = ["# header", "", "   ", opk_line("A", C, *OPK), "  # indented comment", "", opk_line("B", C, *OPK), "B\tx"]
    p = tmp_path / "ext.txt"
    p.write_bytes(("\ufeff" + eol.join(lines) + eol).encode())
    msg = error_of(read_opk, p)
    assert msg.startswith(f"{p}:8: "), msg
    recs = read_opk(write(tmp_path, "ok.txt", eol.join(lines[:-1])))
    assert [r.line for r in recs] == [4, 7]


def test_cameras_xml_camera_section_is_skipped_not_searched(tmp_path):
    # a <sensor> inside <cameras> (none is, in Metashape's files) would count as a second sensor if searched
    cams = "".join(f'<camera id="{i}" label="IMG_{i}" sensor_id="0"><transform>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</transform>'
                   f"<sensor><calibration><f>1</f></calibration></sensor></camera>" for i in range(2000))
    text = cameras_xml(CAL).replace('<cameras next_id="0"/>', f"<cameras>{cams}</cameras><markers/>")
    assert read_calibration(write(tmp_path, "cameras.xml", text)) == CAL
    text = cameras_xml(CAL).replace('<cameras next_id="0"/>', "").replace("</chunk>", f"<cameras>{cams}</cameras></chunk>")
    assert read_calibration(write(tmp_path, "cameras2.xml", text)) == CAL

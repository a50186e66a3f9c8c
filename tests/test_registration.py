"""Registration (issue 12): the edge fit refines perturbed orientations towards the true ones,
leaves exact ones alone, refuses what it cannot fix, and its pieces (Jacobian, edges) are right."""
from __future__ import annotations

import copy
from dataclasses import replace

import numpy as np
import pytest

import fxtex
from fxtex.camera import Calibration, Camera, ExteriorOrientation, project
from fxtex.registration.apply import perturbed_orientations
from fxtex.registration.edges import model_edges
from fxtex.registration.fit import project_jacobian, reduced_calibration, register, rotation_vector_matrix
from fxtex.scene.building import Building
from fxtex.scene.facades import extract_facades
from fxtex.scene.load import load_scene
from fxtex.synth import SynthSpec, write_synthetic_scene
from fxtex.synth.evaluate import error_median, error_p95, pose_reprojection_errors
from fxtex.synth.truth import load_truth

#: trees, cars and per-photo gains present, so the fit must be robust to them
SPEC = SynthSpec(n_buildings=4, width=800, height=600, photos_per_direction=1, occluders=24, gain_jitter=0.1,
                 truth_texel_m=0.05, seed=7)


@pytest.fixture(scope="module")
def city(tmp_path_factory):
    root = tmp_path_factory.mktemp("registration") / "scene"
    write_synthetic_scene(root, SPEC)
    return load_scene(root), load_truth(root / "truth")


# --- the pieces --------------------------------------------------------------------------------
def test_the_jacobian_is_that_of_the_camera_model():
    """Analytic derivatives of the pixel (distortion included) with respect to the six parameters
    agree with central differences of fxtex.camera.project to 1e-5 relative."""
    cal = Calibration(1200, 900, 1500.0, cx=5.0, cy=-3.0, b1=0.4, b2=0.1, k1=-0.1, k2=0.04, k3=-0.008, p1=4e-4, p2=-3e-4)
    ext = ExteriorOrientation.from_opk([500100.0, 4400050.0, 400.0], 35.0, -10.0, 120.0)
    rng = np.random.default_rng(0)
    pts = ext.position + rng.uniform(-80, 80, (40, 3)) + ext.optical_axis * 400.0
    assert np.isfinite(project(pts, Camera(cal, ext))).all()
    uv, J = project_jacobian(pts, cal, ext.position, ext.rotation)
    assert np.allclose(uv, project(pts, Camera(cal, ext)), atol=1e-9, equal_nan=True)
    for k in range(6):
        e = np.zeros(6)
        e[k] = 1e-3 if k < 3 else 1e-6
        plus = ExteriorOrientation(ext.position + e[:3], rotation_vector_matrix(e[3:]) @ ext.rotation)
        minus = ExteriorOrientation(ext.position - e[:3], rotation_vector_matrix(-e[3:]) @ ext.rotation)
        fd = (project(pts, Camera(cal, plus)) - project(pts, Camera(cal, minus))) / (2 * e[k])
        assert np.abs(fd - J[:, :, k]).max() <= 1e-5 * np.abs(J[:, :, k]).max()


def test_a_reduced_calibration_maps_each_pixel_to_pixel_over_s():
    cal = Calibration(1001, 751, 1300.0, cx=6.5, cy=-4.25, b1=0.4, b2=0.2, k1=-0.1, p1=1e-4)
    ext = ExteriorOrientation.from_opk([0.0, 0.0, 300.0], 30.0, 5.0, 10.0)
    pts = np.array([[0.0, 150.0, 0.0], [40.0, 190.0, 10.0], [-60.0, 120.0, 5.0]])
    for s in (2, 4):
        small = reduced_calibration(cal, s)
        assert (small.width, small.height) == (-(-1001 // s), -(-751 // s))
        assert np.allclose(project(pts, Camera(small, ext)), project(pts, Camera(cal, ext)) / s, atol=1e-9)


def test_model_edges_are_the_creases_not_the_triangulation_nor_the_ground_line():
    """A triangulated box: its 4 vertical corners and 4 roof edges; the diagonals of its faces and
    the 4 edges on the ground are not model edges."""
    v = np.array([[x, y, z] for z in (0.0, 10.0) for y in (0.0, 8.0) for x in (0.0, 12.0)])
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (1, 5, 7, 3), (3, 7, 6, 2), (2, 6, 4, 0)]
    faces = np.array([t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))], np.int64)
    b = Building("box", v + [500000.0, 4400000.0, 50.0], faces)
    edges = model_edges([b], extract_facades([b], 0.1))
    assert len(edges) == 8
    dz = np.abs(edges.a[:, 2] - edges.b[:, 2])
    assert (np.isclose(dz, 10.0).sum(), np.isclose(dz, 0.0).sum()) == (4, 4)
    assert np.allclose(edges.a[dz == 0, 2], 60.0)                   # the roof outline; none on the ground


# --- the fit -----------------------------------------------------------------------------------
def test_perturbed_orientations_come_back_to_the_true_ones(city, gl):
    """sigma 0.3 m / 0.02 deg (1-4 px), trees and exposure differences present: after
    registration the pose error is <= 0.3 px median and <= 0.6 px at the 95th percentile over the
    photos (the issue's targets), every photo is better than before, and the kept ones report a
    lower residual."""
    scene, truth = city
    sc = perturbed_orientations(scene, 0.3, 0.02, 1)
    before = pose_reprojection_errors(sc, truth)
    assert error_median(before) > 1.0
    res = fxtex.register(sc)
    after = pose_reprojection_errors(sc, truth, res.orientations)
    assert error_median(after) <= 0.3 and error_p95(after) <= 0.6, after
    assert all(after[p] < before[p] for p in after), (before, after)
    assert [p.photo for p in res.photos] == [p.id for p in sc.photos]
    for p in res.photos:
        if p.kept and p.refined is not p.published:
            assert p.residual_after_px < p.residual_before_px
            assert np.allclose(p.d_position_m, p.refined.position - p.published.position)


def test_the_harder_case_too(city, gl):
    """sigma 1.0 m / 0.1 deg (5-8 px): median <= 0.3 px after, every kept photo within 0.6 px, a
    refused one named and left as published."""
    scene, truth = city
    sc = perturbed_orientations(scene, 1.0, 0.1, 1)
    before = pose_reprojection_errors(sc, truth)
    assert error_median(before) > 5.0
    res = register(sc)
    after = pose_reprojection_errors(sc, truth, res.orientations)
    assert error_median(after) <= 0.3, after
    for p in res.photos:
        assert after[p.photo] <= 0.6 if p.kept else (p.reason and after[p.photo] == before[p.photo])


def test_exact_orientations_stay_exact_and_the_result_is_deterministic(city, gl):
    """Unperturbed: no photo moves by more than 0.1 px; a second run gives the same orientations
    bit for bit."""
    scene, truth = city
    res = register(scene)
    moved = pose_reprojection_errors(scene, truth, res.orientations)
    assert max(moved.values()) <= 0.1, moved
    # confirmed, not refused: no warning for an orientation that needs no correction
    assert all(p.kept and p.refined is p.published and p.d_position_m == (0.0, 0.0, 0.0)
               for p in res.photos if "cost" not in p.reason), [p.reason for p in res.photos]
    again = register(scene)
    for a, b in zip(res.photos, again.photos):
        assert (a.refined.position == b.refined.position).all() and (a.refined.rotation == b.refined.rotation).all()
        assert (a.kept, a.reason) == (b.kept, b.reason)


def test_a_gross_error_is_refused_and_named_or_converges(city, gl):
    """One photo 5 m / 1 deg off (tens of pixels): it is refused with a reason (published kept)
    or converges to within 0.6 px; it never ends up worse than published; the others are untouched
    by it."""
    scene, truth = city
    sc = perturbed_orientations(scene, 5.0, 1.0, 3, only=0)
    res = register(sc)
    before = pose_reprojection_errors(sc, truth)
    after = pose_reprojection_errors(sc, truth, res.orientations)
    first = res.photos[0]
    if first.kept:
        assert after[first.photo] <= 0.6
    else:
        assert first.reason and first.refined is first.published
        assert after[first.photo] == before[first.photo]
    assert after[first.photo] <= before[first.photo]
    assert max(after[p.id] for p in sc.photos[1:]) <= 0.1


def test_the_caps_refuse_a_correction_they_do_not_allow(city, gl):
    """With caps below the perturbation every photo keeps its published orientation, named."""
    scene, _ = city
    sc = perturbed_orientations(scene, 0.3, 0.02, 1)
    res = register(sc, replace(sc.settings, register_max_shift_m=0.01, register_max_rotation_deg=0.001))
    assert all(not p.kept and "cap" in p.reason for p in res.photos), [p.reason for p in res.photos]
    assert all(p.refined is p.published and p.d_position_m == (0.0, 0.0, 0.0) for p in res.photos)
    assert all(np.linalg.norm(p.tried_position_m) > 0.01 for p in res.photos)


def test_an_unreadable_photo_keeps_its_published_orientation(city, gl, tmp_path):
    scene, _ = city
    sc = copy.copy(scene)
    sc.photos = [replace(scene.photos[0], image=tmp_path / "gone.jpg")] + list(scene.photos[1:2])
    res = register(sc)
    assert not res.photos[0].kept and "could not be read" in res.photos[0].reason
    assert res.photos[0].refined is sc.photos[0].exterior
    assert len(res.photos) == 2 and res.seconds > 0

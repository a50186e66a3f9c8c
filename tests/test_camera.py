"""The float64 camera model against conventions.md §6 and against OpenCV (an independent code path)."""
import numpy as np
import pytest
from camera_vectors import (
    CAL,
    CAMERA,
    CAMERA_B,
    EO,
    LOCAL_ORIGIN,
    NOT_PROJECTABLE,
    OPK,
    POINTS,
    UV,
    UV_B,
    XC_CV,
    C,
    M,
)

from fxtex.camera import (
    Calibration,
    Camera,
    ground_sampling_distance,
    incidence_angle,
    opk_from_rotation,
    pixel_to_ray,
    project,
    rotation_from_opk,
    world_to_camera_cv,
)

cv2 = pytest.importorskip("cv2")


def cv2_project(points, camera, origin):
    """conventions.md §5: the OpenCV oracle, Metashape pixels out."""
    cal, eo = camera.calibration, camera.exterior
    assert cal.k4 == cal.p3 == cal.p4 == 0.0 and cal.b2 == 0.0
    r_cv = np.diag([1.0, -1.0, -1.0]) @ eo.rotation
    rvec = cv2.Rodrigues(r_cv)[0]
    tvec = -r_cv @ (eo.position - origin)
    K = np.array([[cal.f + cal.b1, 0, cal.width / 2 + cal.cx - 0.5], [0, cal.f, cal.height / 2 + cal.cy - 0.5], [0, 0, 1]])
    dist = np.array([cal.k1, cal.k2, cal.p2, cal.p1, cal.k3])
    uv, _ = cv2.projectPoints((points - origin).reshape(-1, 1, 3), rvec, tvec, K, dist)
    return uv.reshape(-1, 2) + 0.5


def test_rotation_from_opk_matches_the_export_matrix():
    assert np.abs(rotation_from_opk(*OPK) - M).max() < 1e-15


def test_opk_round_trips_through_the_matrix():
    assert np.allclose(opk_from_rotation(M), OPK, atol=1e-12)


def test_points_in_the_cv_frame_match_the_vectors():
    assert np.abs(world_to_camera_cv(POINTS, EO) - XC_CV).max() < 1e-9


def test_projection_matches_the_test_vectors():
    assert np.abs(project(POINTS, CAMERA) - UV).max() < 1e-6


def test_affinity_and_skew_match_the_test_vectors():
    assert np.abs(project(POINTS, CAMERA_B) - UV_B).max() < 1e-6


def test_points_behind_or_at_the_centre_are_not_projectable():
    assert np.isnan(project(NOT_PROJECTABLE, CAMERA)).all()


def test_points_past_the_lens_fold_back_are_not_projectable():
    assert abs(CAL.foldback_r2 - 12.45) < 0.01  # conventions.md §4
    # 80 degrees off-axis (r^2 = tan^2 80 = 32 > 12.45) but in front of the camera
    d_cv = np.array([np.tan(np.radians(80)), 0.0, 1.0])
    p = C + 100 * (d_cv @ (np.diag([1.0, -1.0, -1.0]) @ M))
    assert np.isnan(project(p[None], CAMERA)).all()


def random_frame_points(camera, n, rng, depth=(150.0, 1200.0)):
    """World points whose true image falls all over the frame (built with OpenCV's undistortion)."""
    cal = camera.calibration
    uv = rng.uniform([0, 0], [cal.width, cal.height], size=(n, 2))
    K = np.array([[cal.f + cal.b1, 0, cal.width / 2 + cal.cx - 0.5], [0, cal.f, cal.height / 2 + cal.cy - 0.5], [0, 0, 1]])
    dist = np.array([cal.k1, cal.k2, cal.p2, cal.p1, cal.k3])
    # Approximate inverse (OpenCV iterates a fixed few times): good enough to spread the points.
    xy = cv2.undistortPoints((uv - 0.5).reshape(-1, 1, 2), K, dist).reshape(-1, 2)
    z = rng.uniform(*depth, size=n)
    x_cv = np.column_stack([xy * z[:, None], z])
    r_cv = np.diag([1.0, -1.0, -1.0]) @ camera.exterior.rotation
    return camera.exterior.position + x_cv @ r_cv


@pytest.mark.parametrize("seed", [0, 1])
def test_projection_matches_opencv_over_the_whole_frame(seed):
    rng = np.random.default_rng(seed)
    pts = random_frame_points(CAMERA, 5000, rng)
    ours = project(pts, CAMERA)
    theirs = cv2_project(pts, CAMERA, LOCAL_ORIGIN)
    assert np.isfinite(ours).all()
    assert np.abs(ours - theirs).max() < 1e-6


def test_projection_matches_opencv_with_affinity():
    cal = Calibration(**{**CAL.__dict__, "b1": 0.5})
    cam = Camera(cal, EO)
    pts = random_frame_points(cam, 2000, np.random.default_rng(2))
    assert np.abs(project(pts, cam) - cv2_project(pts, cam, LOCAL_ORIGIN)).max() < 1e-6


def test_pixel_to_ray_inverts_projection_within_1e4_px():
    rng = np.random.default_rng(3)
    for cam in (CAMERA, CAMERA_B):
        cal = cam.calibration
        uv = rng.uniform([0, 0], [cal.width, cal.height], size=(5000, 2))
        origin, d = pixel_to_ray(uv, cam)
        back = project(origin + 500.0 * d, cam)
        assert np.abs(back - uv).max() < 1e-4


def test_pixel_to_ray_points_along_the_true_ray():
    origin, d = pixel_to_ray(UV, CAMERA)
    true = (POINTS - C) / np.linalg.norm(POINTS - C, axis=1, keepdims=True)
    assert np.abs(d - true).max() < 1e-9
    assert np.array_equal(origin, C)


def test_incidence_angle_is_zero_head_on_and_ninety_edge_on():
    pts = np.array([[0.0, 10.0, 0.0], [0.0, 10.0, 0.0]])
    normals = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])  # wall facing the camera; wall edge-on
    inc = incidence_angle(pts, normals, np.zeros(3))
    assert abs(inc[0]) < 1e-12 and abs(inc[1] - 90.0) < 1e-12


def test_incidence_angle_of_a_45_degree_view():
    inc = incidence_angle(np.zeros((1, 3)), np.array([0.0, 0.0, 1.0]), np.array([10.0, 0.0, 10.0]))
    assert abs(inc[0] - 45.0) < 1e-12


def test_ground_sampling_distance_is_depth_over_focal_length():
    gsd = ground_sampling_distance(POINTS, CAMERA)
    assert np.allclose(gsd, XC_CV[:, 2] / CAL.f, rtol=1e-12)
    slanted = ground_sampling_distance(POINTS, CAMERA, normals=np.array([0.0, 0.0, 1.0]))
    assert (slanted > np.linalg.norm(XC_CV, axis=1) / CAL.f - 1e-12).all()

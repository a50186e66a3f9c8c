"""Depth + facade-ID pass: curved edges within the stated bound, nearest surface wins, distances exact."""
from dataclasses import replace

import numpy as np
from camera_vectors import CAMERA, LOCAL_ORIGIN

from fxtex.camera import Calibration, Camera, ExteriorOrientation, project
from fxtex.gl.uniforms import camera_uniforms, set_uniforms
from fxtex.stages.render import (
    DEPTH_RANGE_M,
    EDGE_TOLERANCE_PX,
    MAX_WORLD_EDGE_M,
    PATCHES_PER_DRAW,
    DepthIdRenderer,
    FacadeMesh,
    draw_commands,
    raster_r2_clamp,
    reachable_groups,
    split_long_edges,
)

#: the bound this pass promises for a straight edge's image (issue: < 0.5 px)
EDGE_BOUND_PX = 0.5


def soup(triangles_world, ids):
    """Triangles (each (3, 3) world metres) with their facade ids, split as fxtex splits them."""
    parts = [split_long_edges(np.asarray([t], float) - LOCAL_ORIGIN, MAX_WORLD_EDGE_M) for t in triangles_world]
    per = np.repeat(np.asarray(ids, np.uint32), [3 * len(p) for p in parts])
    return FacadeMesh(np.concatenate(parts).reshape(-1, 3).astype(np.float32), per)


def ground_quad(z=0.0):
    p = np.array([[499700, 4400300, z], [500600, 4400300, z], [500600, 4401300, z + 30], [499700, 4401300, z]], float)
    return [p[[0, 1, 2]], p[[0, 2, 3]]]


def max_chord_deviation(gl, mesh):
    """Largest deviation of a rasterized (tessellated) edge from the true curved image of the edge,
    measured on the GPU by shaders/depth_id_measure.glsl with the exact camera model."""
    dev, n, _ = measure_tessellation(gl, mesh, CAMERA, LOCAL_ORIGIN)
    return dev, n


def measure_tessellation(gl, mesh, camera, origin):
    """(largest chord deviation px, on-frame triangles, all tessellated triangles) of ``mesh``
    through the depth pass's tessellation (shaders/depth_id_measure.glsl)."""
    prog = gl.program("depth_id_measure")
    set_uniforms(prog, camera_uniforms(camera, origin))
    set_uniforms(prog, {"cam_r2_clamp": raster_r2_clamp(camera), "depth_range_m": DEPTH_RANGE_M,
                        "edge_tolerance_px": EDGE_TOLERANCE_PX})
    vbo = gl.ctx.buffer(mesh.positions.tobytes())
    out = gl.ctx.buffer(bytes(12))
    fbo = gl.ctx.simple_framebuffer((16, 16))
    vao = gl.ctx.vertex_array(prog, [(vbo, "3f", "in_position")])
    try:
        out.bind_to_storage_buffer(0)
        fbo.use()
        gl.ctx.patch_vertices = 3
        vao.render(gl.mgl.PATCHES, vertices=len(mesh.positions))
        res = np.frombuffer(out.read(), np.uint32)
        return float(res[:1].view(np.float32)[0]), int(res[1]), int(res[2])
    finally:
        gl.home()
        for o in (vao, fbo, out, vbo):
            o.release()


def test_tessellated_edges_follow_the_distorted_image_within_half_a_pixel(gl_clean):
    mesh = soup(ground_quad(), [0, 0])
    dev, n = max_chord_deviation(gl_clean, mesh)
    assert n > 1000  # the measurement saw the tessellated triangles
    assert dev < EDGE_BOUND_PX
    assert dev < 2 * EDGE_TOLERANCE_PX  # and the tolerance it aims at roughly holds


def test_without_tessellation_edges_would_miss_the_bound(gl_clean):
    """Sensitivity: the same quad as two huge triangles, capped at 64 pieces an edge, deviates."""
    p = ground_quad()
    mesh = FacadeMesh((np.concatenate(p) - LOCAL_ORIGIN).astype(np.float32), np.zeros(6, np.uint32))
    dev, _ = max_chord_deviation(gl_clean, mesh)
    assert dev > EDGE_BOUND_PX


def test_id_buffer_shows_the_nearest_surface_and_its_distance(gl_clean):
    # a ground quad (id 0) and a raised quad 25 m higher over part of it (id 1)
    low = ground_quad(0.0)
    high = [np.array([[500000, 4400500, 25], [500200, 4400500, 25], [500200, 4400700, 25]], float)]
    mesh = soup(low + high, [0, 0, 1])
    with DepthIdRenderer(gl_clean, mesh) as r:
        r.render(CAMERA, LOCAL_ORIGIN)
        ids, dist = r.read()
    centroid = high[0].mean(axis=0)[None]
    u, v = project(centroid, CAMERA)[0]
    assert ids[int(v), int(u)] == 2  # id + 1
    assert abs(dist[int(v), int(u)] - np.linalg.norm(centroid - CAMERA.exterior.position)) < 0.5
    # a ground point outside the raised triangle
    u, v = project(np.array([[499800.0, 4400900.0, 0.0]]), CAMERA)[0]
    assert ids[int(v), int(u)] == 1


def test_nothing_rendered_leaves_id_zero(gl_clean):
    far = [np.array([[600000, 4500000, 0], [600010, 4500000, 0], [600000, 4500010, 0]], float)]
    with DepthIdRenderer(gl_clean, soup(far, [0])) as r:
        r.render(CAMERA, LOCAL_ORIGIN)
        ids, _ = r.read()
    assert ids.max() == 0


#: a distortion-free 1200 x 800 camera at the origin whose CV frame is the world's: a point
#: (x, y, 100) is imaged at u = 600 + 10 x, v = 400 + 10 y
PLAIN = Camera(Calibration(width=1200, height=800, f=1000.0), ExteriorOrientation(np.zeros(3), np.diag([1.0, -1.0, -1.0])))


def stripes(n):
    """Triangle 0 off the frame (u 1900-1908), then ``n`` disjoint thin stripes across it, 25 px
    apart: each 4,400 px long, so that two of its edges tessellate at the maximum level 64."""
    x = np.r_[130.0, -55.0 + 2.5 * np.arange(n)]
    tri = np.stack([np.stack([x, np.full_like(x, -200.0), np.full_like(x, 100.0)], 1),
                    np.stack([x + 0.8, np.full_like(x, -200.0), np.full_like(x, 100.0)], 1),
                    np.stack([x + 0.4, np.full_like(x, 240.0), np.full_like(x, 100.0)], 1)], 1)
    return tri.reshape(-1, 3).astype(np.float32), np.repeat(np.arange(n + 1, dtype=np.uint32), 3)


def test_depth_pass_does_not_depend_on_how_the_geometry_is_batched(gl_clean):
    """Drawn together, 41 triangles tessellated at level 64 (about 3,100 vertices each) give the
    same id and distance buffers as each triangle drawn alone; the off-frame one appears nowhere.
    Before the draws were cut into PATCHES_PER_DRAW patches, the 22nd patch's vertex indices
    wrapped at 65,536 in llvmpipe's draw module: 89 % of the frame took wrong ids, the off-frame
    triangle's on 44 %."""
    pos, ids = stripes(40)
    with DepthIdRenderer(gl_clean, FacadeMesh(pos, ids)) as r:
        r.render(PLAIN, np.zeros(3))
        all_ids, all_dist = r.read()
    alone_ids, alone_dist = np.zeros_like(all_ids), np.zeros_like(all_dist)
    for i in range(len(ids) // 3):
        with DepthIdRenderer(gl_clean, FacadeMesh(pos[3 * i:3 * i + 3], ids[3 * i:3 * i + 3])) as r:
            r.render(PLAIN, np.zeros(3))
            a, d = r.read()
        assert not alone_ids[a > 0].any()          # disjoint stripes: a pixel has one owner
        alone_ids, alone_dist = np.where(a > 0, a, alone_ids), np.where(a > 0, d, alone_dist)
    assert len(np.unique(alone_ids)) == 41         # 40 stripes and the background
    np.testing.assert_array_equal(all_ids, alone_ids)
    np.testing.assert_array_equal(all_dist, alone_dist)
    assert not (all_ids == 1).any()                # off the frame, so nowhere in the buffer


def test_draw_commands_cover_each_run_in_bounded_draws():
    runs = np.array([[0, 3 * PATCHES_PER_DRAW * 2 + 6], [600, 3], [900, 0], [903, 3 * PATCHES_PER_DRAW]])
    c = draw_commands(runs)
    assert c.dtype == np.uint32 and c.shape[1] == 5
    assert (c[:, 0] <= 3 * PATCHES_PER_DRAW).all() and (c[:, 0] % 3 == 0).all() and (c[:, 1] == 1).all()
    covered = np.concatenate([np.arange(f, f + k) for k, _, f, _, _ in c])
    want = np.concatenate([np.arange(f, f + k) for f, k in runs])
    np.testing.assert_array_equal(covered, want)


def box_triangles(x, y, size, height, z=0.0):
    """The 12 triangles (world metres) of an axis-aligned box standing on ``z``."""
    lo, hi = np.array([x, y, z]), np.array([x + size, y + size, z + height])
    c = np.array([[lo[0], lo[1], lo[2]], [hi[0], lo[1], lo[2]], [hi[0], hi[1], lo[2]], [lo[0], hi[1], lo[2]]])
    c = np.concatenate([c, c + [0, 0, height]])
    quads = [(0, 1, 2, 3), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
    return [c[[a, b, d]] for a, b, _, d in quads] + [c[[b, e, d]] for _, b, e, d in quads]


def city_soup():
    """A grid of boxes 50 m apart over the test camera's view, one 600 m apart around and beyond it
    (one group per box, id = box), a box through the camera plane (200 m to its right) and one
    100 km away (the last two groups)."""
    near = [(x, y) for x in range(499900, 500600, 50) for y in range(4400350, 4401300, 50)]
    far = [(x, y) for x in range(498500, 501700, 600) for y in range(4398500, 4403000, 600)]
    boxes = [(x, y, 14.0, 10.0 + (i * 7) % 40) for i, (x, y) in enumerate(near + far)]
    side = CAMERA.exterior.position + 200.0 * CAMERA.exterior.rotation_cv[0] - 7.0
    boxes += [(side[0], side[1], 14.0, 14.0, side[2]), (600000.0, 4500000.0, 30.0, 20.0)]
    parts = [split_long_edges(np.asarray(box_triangles(*b)) - LOCAL_ORIGIN, MAX_WORLD_EDGE_M) for b in boxes]
    n = [3 * len(p) for p in parts]
    first = np.cumsum([0] + n[:-1])
    mesh = FacadeMesh(np.concatenate(parts).reshape(-1, 3).astype(np.float32),
                      np.repeat(np.arange(len(boxes), dtype=np.uint32), n), np.stack([first, n], axis=1))
    return mesh, len(boxes)


def test_culling_keeps_every_building_that_covers_a_pixel_of_the_box(gl_clean):
    """The depth + id buffers inside a scissor box (and over the whole frame) are the same with and
    without culling, bit for bit, while most of the city (and the box 100 km away) is not drawn."""
    mesh, n_boxes = city_soup()
    # the test camera's pose and distortion on a 1200 x 800 frame (llvmpipe time)
    c = CAMERA.calibration
    cam = Camera(replace(c, width=1200, height=800, f=c.f / 5, cx=c.cx / 5, cy=c.cy / 5), CAMERA.exterior)
    with DepthIdRenderer(gl_clean, mesh) as r:
        for box in [(440, 260, 280, 180), (0, 740, 120, 60), None]:
            x, y, w, h = box or (0, 0, 1200, 800)
            r.render(cam, LOCAL_ORIGIN, box, cull=False)
            ids_all, dist_all = (a[y:y + h, x:x + w] for a in r.read())
            assert r.last_drawn == len(mesh.positions)
            r.render(cam, LOCAL_ORIGIN, box)
            ids_cut, dist_cut = (a[y:y + h, x:x + w] for a in r.read())
            assert r.last_drawn < len(mesh.positions)
            seen = np.unique(ids_all[ids_all > 0])
            assert len(seen) >= (2 if box else 10)          # the box shows several buildings
            np.testing.assert_array_equal(ids_cut, ids_all)
            np.testing.assert_array_equal(dist_cut.view(np.uint32), dist_all.view(np.uint32))
        keep = reachable_groups(r.group_lo, r.group_hi, cam, LOCAL_ORIGIN, (440, 260, 280, 180))
    assert not keep[n_boxes - 1]                 # 100 km away: dropped
    assert keep[n_boxes - 2]                     # through the camera plane: kept
    assert 0 < keep.sum() < n_boxes // 2


def test_culling_drops_a_building_just_off_the_box_and_keeps_one_that_touches_it():
    """Sensitivity of the bound on a distortion-free camera: a box whose image ends 5 px before the
    scissor box is dropped; moved 5 px further in, so that it overlaps the box by about 1 px, kept."""
    # boxes 0.6 x 1 x 1 m, 100-101 m ahead: x (metres) maps to u = 600 + 10 x at the near face
    box = (700, 300, 100, 100)
    lo = np.array([[8.9, -5.0, 100.0], [9.5, -5.0, 100.0]])
    keep = reachable_groups(lo, lo + [0.6, 1.0, 1.0], PLAIN, np.zeros(3), box)
    assert not keep[0] and keep[1]


def test_culling_bounds_a_building_far_off_the_frame_by_the_frozen_projection():
    """Beyond the clamp radius the rasterizer's projection is linear (the frozen radial factor):
    a building 60 degrees off the axis of a distorted camera is dropped for a box on the frame,
    and kept for a box where its frozen-branch image falls (the bound is not just 'off-frame')."""
    c = CAMERA.calibration
    cam = Camera(replace(c, width=1200, height=800, f=c.f / 5, cx=c.cx / 5, cy=c.cy / 5), PLAIN.exterior)
    lo = np.array([[170.0, -5.0, 100.0]])            # x / z = 1.7: far outside the clamp radius
    hi = lo + [1.0, 1.0, 1.0]
    assert not reachable_groups(lo, hi, cam, np.zeros(3), (0, 0, 1200, 800))[0]
    rad = 1.0 + raster_r2_clamp(cam) * (c.k1 + raster_r2_clamp(cam) * (c.k2 + raster_r2_clamp(cam) * c.k3))
    u = 600 + cam.calibration.cx + rad * (cam.calibration.f + c.b1) * 1.7      # its frozen image's left edge
    assert reachable_groups(lo, hi, cam, np.zeros(3), (int(u), 300, 50, 100))[0]


def test_a_triangle_wholly_off_the_frame_is_not_tessellated(gl_clean):
    """Tessellation is bounded far outside the frame: the off-frame stripe of ``stripes`` (its
    image 1900-1908 px on a 1200 px frame, every point beyond the clamp radius) is drawn as one
    triangle (it was 64 pieces on its long edges, 6,081 triangles) and draws nothing; an on-frame
    stripe is still tessellated and drawn."""
    pos, ids = stripes(1)
    counts = []
    for k in range(2):
        mesh = FacadeMesh(pos[3 * k:3 * k + 3], ids[3 * k:3 * k + 3])
        counts.append(measure_tessellation(gl_clean, mesh, PLAIN, np.zeros(3))[2])
        with DepthIdRenderer(gl_clean, mesh) as r:
            r.render(PLAIN, np.zeros(3))
            drawn = (r.read()[0] > 0).any()
        assert drawn == (k == 1)
    assert counts[0] == 1
    assert counts[1] > 1000

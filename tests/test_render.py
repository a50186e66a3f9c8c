"""Depth + facade-ID pass: curved edges within the stated bound, nearest surface wins, distances exact."""
import numpy as np
from camera_vectors import CAMERA, LOCAL_ORIGIN

from fxtex.camera import project
from fxtex.gl.uniforms import camera_uniforms, set_uniforms
from fxtex.stages.render import (
    DEPTH_RANGE_M,
    EDGE_TOLERANCE_PX,
    MAX_WORLD_EDGE_M,
    DepthIdRenderer,
    FacadeMesh,
    raster_r2_clamp,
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
    prog = gl.program("depth_id_measure")
    set_uniforms(prog, camera_uniforms(CAMERA, LOCAL_ORIGIN))
    set_uniforms(prog, {"cam_r2_clamp": raster_r2_clamp(CAMERA), "depth_range_m": DEPTH_RANGE_M,
                        "edge_tolerance_px": EDGE_TOLERANCE_PX})
    vbo = gl.ctx.buffer(mesh.positions.tobytes())
    out = gl.ctx.buffer(bytes(8))
    fbo = gl.ctx.simple_framebuffer((16, 16))
    vao = gl.ctx.vertex_array(prog, [(vbo, "3f", "in_position")])
    try:
        out.bind_to_storage_buffer(0)
        fbo.use()
        gl.ctx.patch_vertices = 3
        vao.render(gl.mgl.PATCHES, vertices=len(mesh.positions))
        res = np.frombuffer(out.read(), np.uint32)
        return float(res[:1].view(np.float32)[0]), int(res[1])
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

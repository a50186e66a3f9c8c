"""distance.distance_to_area_exact: the GPU's exact capped distance pass in numpy, bit for bit (the
trim and the blend use it for their small caps, issue 14 point 3)."""
import numpy as np
import pytest

from fxtex.stages.distance import (
    EXACT_MAX_CAP,
    distance_to_area_exact,
    distance_to_area_reference,
    distance_to_areas,
)


def _masks(seed, n=40):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        h, w = rng.integers(1, 70, 2)
        kind = rng.integers(4)
        if kind == 0:
            yield rng.random((h, w)) < rng.choice([0.002, 0.03, 0.3, 0.8])
        elif kind == 1:   # blobs
            yy, xx = np.mgrid[:h, :w]
            m = np.zeros((h, w), bool)
            for _ in range(rng.integers(1, 4)):
                cy, cx, r = rng.integers(0, h), rng.integers(0, w), rng.integers(1, 15)
                m |= (yy - cy) ** 2 + (xx - cx) ** 2 <= r * r
            yield m
        elif kind == 2:   # nothing, or everything
            yield np.full((h, w), bool(rng.integers(2)))
        else:             # a single texel
            m = np.zeros((h, w), bool)
            m[rng.integers(h), rng.integers(w)] = True
            yield m


@pytest.mark.parametrize("cap", [0.5, 1.0, 1.5, 3.0, 9.0, 12.0, 20.3, EXACT_MAX_CAP])
def test_equals_the_gpu_pass_and_the_reference_bit_for_bit(gl, cap):
    areas = list(_masks(int(cap * 10)))
    gpu = distance_to_areas(gl, areas, cap)
    for a, g in zip(areas, gpu):
        got = distance_to_area_exact(a, cap)
        assert got.dtype == np.float32 and got.shape == a.shape
        assert np.array_equal(got, g)
        assert np.array_equal(got, distance_to_area_reference(a, cap))


def test_refuses_caps_it_does_not_compute():
    a = np.zeros((4, 4), bool)
    for cap in (0.0, -1.0, float("nan"), EXACT_MAX_CAP + 1):
        with pytest.raises(ValueError, match="cap"):
            distance_to_area_exact(a, cap)
    with pytest.raises(ValueError, match="bool"):
        distance_to_area_exact(np.zeros((4, 4), np.uint8), 3.0)

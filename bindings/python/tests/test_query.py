"""Index.intersect: ray queries without a renderer (isocast_index_intersect)."""
import math

import pytest

import isocast

np = pytest.importorskip("numpy")


def test_rays_through_a_sphere():
    with isocast.Volume.generate(isocast.Generator.SPHERE, 33, num_threads=1) as v, isocast.Index(v) as x:
        # rays along +x at y, z near the centre (16, 16, 16); R = 0.7 * 16
        n = 50
        o = np.zeros((n, 3))
        o[:, 0] = -5.0
        o[:, 1] = 16.0 + np.linspace(-5, 5, n)
        o[:, 2] = 16.3
        d = np.tile([1.0, 0.0, 0.0], (n, 1))
        h = x.intersect(o, d, 0.0, accuracy=isocast.Accuracy.EXACT, precision=isocast.Precision.DOUBLE)
        want = -5.0 * -1 + 16.0 - np.sqrt(11.2 ** 2 - (o[:, 1] - 16.0) ** 2 - 0.3 ** 2)
        assert np.all(np.isfinite(h["t"]))
        assert np.max(np.abs(h["t"] - want)) < 0.05          # a distance field, trilinear: ~0.02 voxel
        assert np.all(h["error"] < 1e-9)
        assert np.all(h["cell"] < 32 ** 3)
        assert np.all(h["normal"][:, 0] < -0.5)              # facing back along the ray
        assert np.allclose(np.linalg.norm(h["normal"], axis=1), 1.0, atol=1e-5)
        # occlusion: the same answer, no normals; a tfar short of the hit: none
        a = x.intersect(o, d, 0.0, any_hit=True)
        assert np.all(np.isfinite(a["t"])) and not np.any(a["normal"])
        s = x.intersect(o, d, 0.0, tfar=h["t"] - 0.1, normals=False)
        assert np.all(np.isinf(s["t"])) and np.all(s["cell"] == np.uint64(2 ** 64 - 1))


def test_query_errors():
    with isocast.Volume.generate(isocast.Generator.SPHERE, 9, num_threads=1) as v, isocast.Index(v) as x:
        with pytest.raises(ValueError):
            x.intersect(np.zeros((3, 3)), np.zeros((2, 3)), 0.0)
        with pytest.raises(isocast.IsocastError) as e:
            x.intersect(np.zeros((1, 3)), np.ones((1, 3)), math.nan)
        assert e.value.code == isocast.Status.INVALID_ARGUMENT
        with pytest.raises(TypeError):
            x.intersect(np.zeros((1, 3)), np.ones((1, 3)), "0")

"""Meshes from numpy arrays render as the same mesh read from a PLY file."""

import numpy as np
import pytest

import raggio


def icosahedron():
    t = (1 + 5**0.5) / 2
    v = np.array(
        [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
         [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]],
        dtype=np.float32,
    ) / np.float32(1.9)
    f = np.array(
        [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
         [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
         [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]],
        dtype=np.int64,
    )
    n = v / np.linalg.norm(v, axis=1, keepdims=True)
    uv = (v[:, :2] * 0.5 + 0.5).astype(np.float32)
    return v, f, n.astype(np.float32), uv


def write_ply(path, v, f, n=None, uv=None):
    props = ["property float x", "property float y", "property float z"]
    if n is not None:
        props += ["property float nx", "property float ny", "property float nz"]
    if uv is not None:
        props += ["property float u", "property float v"]
    lines = ["ply", "format ascii 1.0", f"element vertex {len(v)}", *props,
             f"element face {len(f)}", "property list uchar int vertex_indices", "end_header"]
    for i in range(len(v)):
        cols = list(v[i])
        if n is not None:
            cols += list(n[i])
        if uv is not None:
            cols += list(uv[i])
        # repr of a float32 reads back as the same float32.
        lines.append(" ".join(repr(float(c)) for c in cols))
    for t in f:
        lines.append("3 " + " ".join(str(int(i)) for i in t))
    path.write_text("\n".join(lines) + "\n")


def scene_with(mesh):
    return {
        "image": {"width": 40, "height": 30, "pixel_size": 0.1, "samples": 4},
        "camera": {"type": "pinhole", "eye": [0.4, 0.8, 5], "look_at": [0, 0, 0], "fov": 30},
        "materials": {"m": {"type": "phong", "color": [0.8, 0.6, 0.2], "ka": 0.2, "kd": 0.6, "ks": 0.3, "exp": 20}},
        "lights": [
            {"type": "ambient", "intensity": 0.3},
            {"type": "point", "position": [3, 4, 5], "intensity": 30.0, "shadows": True},
        ],
        "objects": [
            {"type": "mesh", "material": "m", "transform": [{"rotate_y": 20}], **mesh},
            {"type": "plane", "point": [0, -1, 0], "normal": [0, 1, 0], "material": "m"},
        ],
    }


@pytest.mark.parametrize("with_normals,with_uv,smooth", [
    (False, False, True), (True, False, True), (True, True, True), (True, True, False)])
def test_numpy_mesh_renders_as_the_ply(tmp_path, with_normals, with_uv, smooth):
    v, f, n, uv = icosahedron()
    n = n if with_normals else None
    uv = uv if with_uv else None
    write_ply(tmp_path / "ico.ply", v, f, n, uv)
    from_file = raggio.load_dict(scene_with({"file": "ico.ply", "smooth": smooth}), directory=tmp_path)
    arrays = {"vertices": v, "faces": f, "smooth": smooth}
    if n is not None:
        arrays["normals"] = n
    if uv is not None:
        arrays["uv"] = uv
    from_arrays = raggio.load_dict(scene_with(arrays))
    a = raggio.render(from_file, seed=1)
    b = raggio.render(from_arrays, seed=1)
    assert a.tobytes() == b.tobytes()
    assert a.std() > 0.01, "the mesh is in the picture"


def test_layouts_and_dtypes_give_the_same_mesh():
    v, f, _, _ = icosahedron()
    want = raggio.render(raggio.load_dict(scene_with({"vertices": v, "faces": f})))
    for vv, ff in [
        (v.astype(np.float64), f.astype(np.int32)),
        (np.asfortranarray(v), np.asfortranarray(f.astype(np.uint32))),
        (np.repeat(v, 2, axis=0)[::2], f.astype(np.uint16)),  # a strided view
        (v.astype(">f4"), f.astype(">i8")),  # big-endian
    ]:
        got = raggio.render(raggio.load_dict(scene_with({"vertices": vv, "faces": ff})))
        assert got.tobytes() == want.tobytes()


def test_arrays_are_not_kept_or_changed():
    import sys

    v, f, _, _ = icosahedron()
    before = (sys.getrefcount(v), sys.getrefcount(f))
    s = raggio.load_dict(scene_with({"vertices": v, "faces": f}))
    # The scene holds its own copy: the arrays are not referenced, and changing them
    # changes nothing.
    assert (sys.getrefcount(v), sys.getrefcount(f)) == before
    a = raggio.render(s)
    v[:] = 0
    assert raggio.render(s).tobytes() == a.tobytes()

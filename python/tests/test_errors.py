"""Every error path of the loaders raises SceneError with the command's message."""

import json

import numpy as np
import pytest

import raggio

tomllib = pytest.importorskip("tomllib")


def bad_corpus(root):
    return sorted(p for p in (root / "tests/corpus/bad").iterdir() if p.suffix in (".toml", ".json", ".nff"))


def test_scene_error_is_a_value_error():
    assert issubclass(raggio.SceneError, ValueError)
    for a in ("key", "file", "line", "column"):
        assert getattr(raggio.SceneError, a) is None


def test_every_bad_corpus_file_gives_the_cli_message(root, cli):
    files = bad_corpus(root)
    assert len(files) > 50
    for path in files:
        r = cli("check", path, check=False)
        assert r.returncode == 2, path
        want = r.stderr.strip()
        assert want.startswith("error: ")
        with pytest.raises(raggio.SceneError) as e:
            raggio.load_file(path)
        assert "error: " + str(e.value) == want, path
        assert e.value.file == str(path)
        # line and column come together, from the message's FILE:LINE:COLUMN.
        assert (e.value.line is None) == (e.value.column is None)
        if e.value.line is not None:
            assert str(e.value).startswith(f"{path}:{e.value.line}:{e.value.column}: ")
        # The attribute is the key itself; the message escapes control characters
        # and cuts long keys short.
        if e.value.key is not None and e.value.key.isprintable() and len(e.value.key) < 100:
            assert f"key `{e.value.key}`" in str(e.value)


def test_load_string_gives_the_file_message_with_its_name(root):
    for path in bad_corpus(root):
        fmt = path.suffix[1:]
        try:
            text = path.read_text()
        except UnicodeDecodeError:
            continue
        with pytest.raises(raggio.SceneError) as from_file:
            raggio.load_file(path)
        with pytest.raises(raggio.SceneError) as from_text:
            raggio.load_string(text, fmt, name=str(path), directory=path.parent)
        assert str(from_text.value) == str(from_file.value), path
        assert (from_text.value.key, from_text.value.line, from_text.value.column) == (
            from_file.value.key, from_file.value.line, from_file.value.column)


def no_duplicates(pairs):
    keys = [k for k, _ in pairs]
    if len(set(keys)) != len(keys):
        raise ValueError("duplicate key")  # JSON syntax a dict cannot hold
    return dict(pairs)


def test_load_dict_mirrors_the_file_schema(root):
    """A bad file that is valid TOML or JSON fails as a dict with the same key and
    message, without the position."""
    compared = 0
    for path in bad_corpus(root):
        try:
            if path.suffix == ".toml":
                d = tomllib.loads(path.read_text())
            elif path.suffix == ".json":
                d = json.loads(path.read_text(), object_pairs_hook=no_duplicates)
            else:
                continue
        except (ValueError, UnicodeDecodeError, RecursionError):
            continue  # a syntax error, which a dict cannot have
        with pytest.raises(raggio.SceneError) as from_file:
            raggio.load_file(path)
        with pytest.raises(raggio.SceneError) as from_dict:
            raggio.load_dict(d, directory=path.parent)
        f, g = from_file.value, from_dict.value
        if "invalid TOML" in str(f) or "invalid JSON" in str(f):
            continue  # the file's reader refuses what Python's accepts (its depth cap)
        if path.name == "json-integer-overflow.json":
            # JSON reads an integer beyond 64 bits as a float (RFC 8259 §6); a dict's
            # Python int is refused as TOML's is: tested in test_bad_dicts.
            continue
        assert g.key == f.key, path
        assert g.file is None and g.line is None and g.column is None
        where = f.file if f.line is None else f"{f.file}:{f.line}:{f.column}"
        tail = str(f)[len(where) + 2:]
        assert str(g) == "<dict>: " + tail, path
        compared += 1
    assert compared > 40


def test_missing_file(tmp_path):
    with pytest.raises(raggio.SceneError) as e:
        raggio.load_file(tmp_path / "nope.toml")
    assert str(e.value) == f"{tmp_path / 'nope.toml'}: no such file"
    assert (e.value.key, e.value.line, e.value.column) == (None, None, None)


@pytest.mark.parametrize(
    "text,fmt,key,line",
    [
        ("[image\nwidth = 1", "toml", None, 1),
        ('{"image": {"width": 1,}}', "json", "image", 1),
        ("[image]\nwidth = 10\nheight = 10\nsamples = 0\n", "toml", "image.samples", 4),
        ("v\nfrom 0 0 0\nat 0 0 -1\nup 0 1 0\nangle 0\nhither 1\nresolution 4 4\n", "nff", None, 5),
    ],
)
def test_load_string_errors_have_positions(text, fmt, key, line):
    with pytest.raises(raggio.SceneError) as e:
        raggio.load_string(text, fmt)
    assert e.value.file is None  # "<string>" names it in the message; it is no file
    assert e.value.key == key
    assert e.value.line == line
    assert e.value.column is not None


def test_load_string_bad_format():
    with pytest.raises(ValueError, match="format"):
        raggio.load_string("", "yaml")


def scene(**objects):
    return {
        "image": {"width": 8, "height": 8, "pixel_size": 0.5},
        "camera": {"type": "pinhole", "eye": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40},
        "objects": [objects],
    }


@pytest.mark.parametrize(
    "d,key,message",
    [
        ({"image": {"widht": 4, "height": 4}}, "image.widht", "unknown key (did you mean `width`?)"),
        ({"image": {"width": "4", "height": 4}}, "image.width", "expected an integer, found a string"),
        ({"image": {"width": 4, "height": 4},
          "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": -1}]},
         "objects[0].radius", "must be positive"),
        ({"image": {"width": 4, "height": 4}, 3: 1}, None, "keys must be strings, found int `3`"),
        ({"image": {"width": 4, "height": 4, "samples": {1, 2}}}, "image.samples", "unsupported value of type set"),
        ({"image": {"width": 2**70, "height": 4}}, "image.width", "integer beyond the 64-bit range"),
        ({"image": {"width": 4, "height": 4, "pixel_size": float("nan")}}, "image.pixel_size", "finite"),
        ({}, "image", "missing key: the scene needs `image`"),
    ],
)
def test_bad_dicts(d, key, message):
    with pytest.raises(raggio.SceneError) as e:
        raggio.load_dict(d)
    assert e.value.key == key
    assert message in str(e.value)
    assert e.value.file is None and e.value.line is None and e.value.column is None


def test_a_dict_holding_itself_is_refused():
    d = {"image": {"width": 4, "height": 4}}
    d["image"]["self"] = d
    with pytest.raises(raggio.SceneError, match="nested deeper than 128 levels"):
        raggio.load_dict(d)


def test_numpy_scalars_and_vectors_are_values():
    d = {
        "image": {"width": np.int64(8), "height": 8, "pixel_size": np.float32(0.5)},
        "materials": {"m": {"type": "flat", "color": np.array([1.0, 0.5, 0.0])}},
        "objects": [{"type": "sphere", "center": np.array([0.0, 0.0, 0.0]), "radius": 1, "material": "m"}],
    }
    s = raggio.load_dict(d)
    assert (s.width, s.height) == (8, 8)


TRI_V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=np.float32)
TRI_F = np.array([[0, 1, 2]], dtype=np.int32)


@pytest.mark.parametrize(
    "mesh,key,message",
    [
        (dict(vertices=TRI_V[:, :2], faces=TRI_F), "vertices",
         "expected an (N, 3) array of float32 or float64, found shape (3, 2)"),
        (dict(vertices=TRI_V.reshape(1, 3, 3), faces=TRI_F), "vertices", "found shape (1, 3, 3)"),
        (dict(vertices=TRI_V.astype(np.int32), faces=TRI_F), "vertices", "float32 or float64, found int32"),
        (dict(vertices=TRI_V.astype(np.float16), faces=TRI_F), "vertices", "found float16"),
        (dict(vertices=TRI_V.tolist(), faces=TRI_F), "vertices", "(a numpy array), found an array"),
        (dict(vertices=TRI_V, faces=TRI_F.astype(np.float64)), "faces", "array of integers, found float64"),
        (dict(vertices=TRI_V, faces=np.array([[0, 1]])), "faces", "(M, 3) array of integers, found shape (1, 2)"),
        (dict(vertices=TRI_V, faces=np.array([[0, 1, 3]])), "faces",
         "triangle 0: vertex index 3 out of range (there are 3 vertices)"),
        (dict(vertices=TRI_V, faces=np.array([[0, 1, 2], [0, -1, 2]])), "faces",
         "triangle 1: vertex index -1 out of range (there are 3 vertices)"),
        (dict(vertices=TRI_V, faces=np.array([[0, 1, 2**40]], dtype=np.uint64)), "faces",
         "vertex index 1099511627776 out of range"),
        (dict(vertices=np.array([[0, 0, 0], [1, np.nan, 0], [0, 1, 0]]), faces=TRI_F), "vertices",
         "vertex 1: position is not finite"),
        (dict(vertices=np.array([[0, 0, 0], [1e300, 0, 0], [0, 1, 0]]), faces=TRI_F), "vertices",
         "vertex 1: position is not finite (vertices are 32-bit floats"),
        (dict(vertices=TRI_V, faces=TRI_F, normals=TRI_V[:2]), "normals", "2 normals for 3 vertices"),
        (dict(vertices=TRI_V, faces=TRI_F, normals=np.full((3, 3), np.inf)), "normals",
         "vertex 0: normal is not finite"),
        (dict(vertices=TRI_V, faces=TRI_F, uv=np.zeros((3, 3))), "uv", "(N, 2) array"),
        (dict(vertices=TRI_V, faces=TRI_F, uv=np.zeros((4, 2))), "uv", "4 uvs for 3 vertices"),
        (dict(vertices=TRI_V), "faces", "a mesh with `vertices` needs `faces`"),
        (dict(vertices=TRI_V, faces=np.array([[0, 0, 1]])), "faces", "the mesh has no triangles"),
        (dict(icosphere=1, faces=TRI_F), "faces", "`faces` goes with `vertices`, not with `icosphere`"),
        (dict(file="x.ply", vertices=TRI_V, faces=TRI_F), "vertices",
         "give exactly one of `file`, `icosphere`, `grid` or `vertices`"),
    ],
)
def test_bad_numpy_meshes(mesh, key, message):
    with pytest.raises(raggio.SceneError) as e:
        raggio.load_dict(scene(type="mesh", **mesh))
    assert e.value.key == f"objects[0].{key}", str(e.value)
    assert message in str(e.value)
    assert str(e.value).startswith(f"<dict>: key `objects[0].{key}`: ")


def test_numpy_mesh_over_the_triangle_budget():
    v = np.zeros((3, 3), np.float32)
    with pytest.raises(raggio.SceneError, match="over the triangle budget") as e:
        raggio.load_dict(scene(type="mesh", vertices=v, faces=np.zeros((11, 3), np.int64)), max_triangles=10)
    assert e.value.key == "objects[0].faces"

"""Renders: bit-identity with the command's PFM, overrides, AOVs and progress."""

import sys

import numpy as np
import pytest

import raggio


@pytest.mark.parametrize(
    "scene,args,kw",
    [
        ("scenes/seed/multiple-objects-lit.toml", ["--width", "80", "--samples", "4", "--seed", "7"],
         dict(width=80, spp=4, seed=7)),
        ("scenes/seed/single-sphere.toml", [], {}),
        ("scenes/book/materials-glossy.toml", ["--width", "40", "--samples", "2", "--seed", "3"],
         dict(width=40, spp=2, seed=3)),
    ],
)
def test_bit_identical_to_the_cli_pfm(root, cli, pfm, tmp_path, scene, args, kw):
    path = root / scene
    out = tmp_path / "out.pfm"
    cli("render", path, "-o", out, "--quiet", *args)
    want = pfm(out)
    got = raggio.render(raggio.load_file(path), **kw)
    assert got.dtype == np.float32
    assert got.flags["C_CONTIGUOUS"]
    assert got.shape == want.shape
    # Bytes, not values: -0.0 against 0.0 or two NaNs would pass a value comparison.
    assert got.tobytes() == np.ascontiguousarray(want).tobytes()


def test_thread_count_does_not_change_the_image(lit_file):
    s = raggio.load_file(lit_file)
    a = raggio.render(s, threads=1, seed=5)
    b = raggio.render(s, threads=2, seed=5)
    assert a.tobytes() == b.tobytes()
    assert a.tobytes() != raggio.render(s, threads=1, seed=6).tobytes()


def test_aovs_match_the_cli_files(cli, pfm, lit_file, tmp_path):
    out = tmp_path / "out.pfm"
    text = lit_file.read_text().replace("samples = 4", 'samples = 4\naovs = ["albedo", "depth"]')
    aov_file = tmp_path / "aov.toml"
    aov_file.write_text(text)
    cli("render", aov_file, "-o", out, "--quiet")
    image, layers = raggio.render(raggio.load_file(lit_file), aovs=["albedo", "depth"])
    assert set(layers) == {"albedo", "depth"}
    assert layers["albedo"].shape == (32, 48, 3)
    assert layers["depth"].shape == (32, 48, 1)
    assert image.tobytes() == np.ascontiguousarray(pfm(out)).tobytes()
    albedo = pfm(tmp_path / "out.albedo.pfm")
    assert layers["albedo"].tobytes() == np.ascontiguousarray(albedo).tobytes()
    # The PFM of a one-channel layer is grey: the depth in all three channels.
    depth = pfm(tmp_path / "out.depth.pfm")
    assert np.array_equal(np.repeat(layers["depth"], 3, axis=2), depth)
    assert layers["depth"].max() > 0
    # Asking for AOVs does not change the colour.
    assert raggio.render(raggio.load_file(lit_file)).tobytes() == image.tobytes()


def test_bad_render_arguments_raise_value_error(lit_file):
    s = raggio.load_file(lit_file)
    for kw, msg in [
        (dict(spp=0), "spp: must be between 1 and 65536"),
        (dict(width=0), "at least 1"),
        (dict(threads=5000), "threads: must be at most 1024"),
        (dict(aovs=["albdeo"]), "unknown AOV \"albdeo\"; expected any of: albedo, normal"),
        (dict(aovs=["depth", "albedo", "depth"]), "\"depth\" is listed twice"),
        (dict(time_limit=-1), "time_limit"),
    ]:
        with pytest.raises(ValueError, match=msg):
            raggio.render(s, **kw)


def test_time_limit_renders_whole_passes(lit_file):
    s = raggio.load_file(lit_file)
    img = raggio.render(s, time_limit=0.2)
    assert img.shape == (32, 48, 3) and np.isfinite(img).all()


def test_progress_callable_sees_every_tile(lit_file):
    calls = []
    raggio.render(raggio.load_file(lit_file), width=400, progress=lambda d, t: calls.append((d, t)))
    assert calls, "the callback was never called"
    done, total = calls[-1]
    assert done == total > 0
    assert all(a[0] <= b[0] for a, b in zip(calls, calls[1:]))


def test_progress_error_stops_the_render(lit_file):
    def boom(done, total):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        raggio.render(raggio.load_file(lit_file), width=800, spp=16, progress=boom)


def test_text_bar_without_tqdm(lit_file, monkeypatch, capsys):
    # An entry of None makes `import tqdm` raise ImportError.
    monkeypatch.setitem(sys.modules, "tqdm", None)
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)
    raggio.render(raggio.load_file(lit_file), width=200, progress=True)
    err = capsys.readouterr().err
    assert "tiles" in err and err.endswith("\n")
    last = err.strip().split("\r")[-1]
    done, total = last.split("]")[1].split()[0].split("/")
    assert done == total


def test_tqdm_bar(lit_file, capsys):
    pytest.importorskip("tqdm")
    raggio.render(raggio.load_file(lit_file), progress=True)
    assert "raggio" in capsys.readouterr().err


def test_dict_of_a_toml_file_renders_the_same(root):
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    path = root / "scenes/seed/multiple-objects-lit.toml"
    with open(path, "rb") as f:
        d = tomllib.load(f)
    a = raggio.render(raggio.load_file(path), width=60, spp=2)
    b = raggio.render(raggio.load_dict(d), width=60, spp=2)
    assert a.tobytes() == b.tobytes()

"""write_image, show and the notebook views: the command's bytes and the check text."""

import html

import numpy as np
import pytest

import raggio


@pytest.mark.parametrize("ext", ["png", "pfm", "exr", "jpg"])
def test_write_image_writes_the_cli_bytes(cli, lit_file, tmp_path, ext):
    text = lit_file.read_text().replace(
        "samples = 4", 'samples = 4\nexposure = 0.5\ntonemap = "reinhard"')
    path = tmp_path / "t.toml"
    path.write_text(text)
    cli("render", path, "-o", tmp_path / f"cli.{ext}", "--quiet")
    scene = raggio.load_file(path)
    img = raggio.render(scene)
    raggio.write_image(tmp_path / f"py.{ext}", img, scene=scene)
    assert (tmp_path / f"py.{ext}").read_bytes() == (tmp_path / f"cli.{ext}").read_bytes()
    if ext == "png":
        # Without the scene the defaults apply: another picture.
        raggio.write_image(tmp_path / "plain.png", img)
        assert (tmp_path / "plain.png").read_bytes() != (tmp_path / "cli.png").read_bytes()
        # The overrides are the scene's keys.
        raggio.write_image(tmp_path / "over.png", img, exposure=0.5, tonemap="reinhard")
        assert (tmp_path / "over.png").read_bytes() == (tmp_path / "cli.png").read_bytes()


def test_write_image_errors(tmp_path):
    img = np.zeros((4, 4, 3), np.float32)
    for path, array, msg in [
        (tmp_path / "x.gif", img, "unknown image format"),
        (tmp_path / "x.png", np.zeros((4, 4)), r"\(H, W, 3\)"),
        (tmp_path / "x.png", np.zeros((4, 4, 3), np.int32), r"\(H, W, 3\)"),
        (tmp_path / "x.png", [[1, 2, 3]], r"\(H, W, 3\)"),
    ]:
        with pytest.raises(ValueError, match=msg):
            raggio.write_image(path, array)
    with pytest.raises(ValueError, match='tonemap: unknown value "filmic"; expected one of: clamp, reinhard, aces'):
        raggio.write_image(tmp_path / "x.png", img, tonemap="filmic")
    with pytest.raises(OSError):
        raggio.write_image(tmp_path / "no-such-dir" / "x.png", img)
    assert not list(tmp_path.iterdir()), "nothing half-written is left"


def test_show_has_the_png(tmp_path, lit_file):
    img = raggio.render(raggio.load_file(lit_file))
    shown = raggio.show(img)
    png = shown._repr_png_()
    assert png.startswith(b"\x89PNG\r\n\x1a\n")
    raggio.write_image(tmp_path / "a.png", img)
    assert png == (tmp_path / "a.png").read_bytes()
    # float64 arrays are images too (rounded to float32 as the film keeps them).
    assert raggio.show(img.astype(np.float64))._repr_png_() == png


def test_scene_html_is_the_check_summary(cli, lit_file):
    scene = raggio.load_file(lit_file)
    out = cli("check", lit_file).stdout
    assert scene.summary() == out
    h = scene._repr_html_()
    assert h.startswith("<pre") and html.escape(out, quote=False) in h


def test_summary_has_the_warnings(cli, tmp_path):
    p = tmp_path / "dark.toml"
    p.write_text('[image]\nwidth = 4\nheight = 4\n[[objects]]\ntype = "sphere"\ncenter = [0, 0, 0]\n'
                 'radius = 1\nmaterial = { type = "matte", color = [1, 1, 1] }\n')
    r = cli("check", p)
    scene = raggio.load_file(p)
    assert scene.warnings, "a lit material without light warns"
    assert scene.summary() == r.stdout + r.stderr


def test_quickstart_example_runs(root, tmp_path):
    import subprocess
    import sys

    r = subprocess.run([sys.executable, str(root / "examples/quickstart.py")], cwd=tmp_path,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    for name in ("quickstart.png", "quickstart.exr"):
        assert (tmp_path / name).stat().st_size > 100

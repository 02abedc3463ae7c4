"""Shared fixtures: the repository, the `raggio` command, scenes and a PFM reader."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _cli() -> pathlib.Path:
    """The command, built from this tree: RAGGIO_CLI, or target/{debug,release}/raggio,
    or built now (`cargo build -p raggio-cli`)."""
    env = os.environ.get("RAGGIO_CLI")
    if env:
        return pathlib.Path(env)
    for profile in ("debug", "release"):
        p = ROOT / "target" / profile / "raggio"
        if p.exists():
            return p
    subprocess.run(["cargo", "build", "-q", "-p", "raggio-cli"], cwd=ROOT, check=True)
    return ROOT / "target" / "debug" / "raggio"


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    return ROOT


@pytest.fixture(scope="session")
def cli():
    exe = _cli()

    def run(*args, check=True):
        return subprocess.run(
            [str(exe), *map(str, args)], capture_output=True, text=True, check=check
        )

    return run


def read_pfm(path) -> np.ndarray:
    """A colour PFM as a float32 (H, W, 3) array, row 0 at the top."""
    data = pathlib.Path(path).read_bytes()
    parts = data.split(b"\n", 3)
    assert parts[0] == b"PF"
    w, h = map(int, parts[1].split())
    scale = float(parts[2])
    assert scale < 0, "little-endian"
    body = np.frombuffer(parts[3], dtype="<f4")
    assert body.size == w * h * 3
    return np.flipud(body.reshape(h, w, 3))


@pytest.fixture(scope="session")
def pfm():
    return read_pfm


# A small lit scene with several samples per pixel: sampling, shading and shadows are
# all in the image, so bit-identity tests more than a flat colour.
LIT = """
[image]
width = 48
height = 32
pixel_size = 4.0
samples = 4

[materials.red]
type = "matte"
color = [1.0, 0.2, 0.1]
ka = 0.25
kd = 0.75

[[lights]]
type = "ambient"
intensity = 0.2

[[lights]]
type = "point"
position = [100.0, 100.0, 200.0]
intensity = 150000.0
falloff = "inverse_square"
shadows = true

[[objects]]
type = "sphere"
center = [0.0, 0.0, 0.0]
radius = 50.0
material = "red"

[[objects]]
type = "plane"
point = [0.0, -50.0, 0.0]
normal = [0.0, 1.0, 0.2]
material = "red"
"""


@pytest.fixture
def lit_file(tmp_path) -> pathlib.Path:
    p = tmp_path / "lit.toml"
    p.write_text(LIT)
    return p

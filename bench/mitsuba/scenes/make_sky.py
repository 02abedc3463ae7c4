#!/usr/bin/env python3
"""Writes sky.hdr: a small latitude-longitude environment map (64 × 32 texels, Radiance
RGBE, flat scanlines) for the HDR-environment validation scene (sky.toml): a blue sky
brightening towards the zenith, a dim brown ground below the horizon and a bright sun,
a Gaussian spot of 6° (σ) around the direction SUN, 35° above the horizon.

Texel (column i, row j from the top) is the direction raggio's environment light reads
there (docs/scene-format.md, `environment`: u = ½ + atan2(x, −z)/2π, v = ½ + asin(y)/π,
top row up), so the sun is where SUN points in raggio's world; Mitsuba gets the map
turned half a turn about +y (bench/mitsuba/scenes.py) and sees it in the same place.

    bench/.venv/bin/python bench/mitsuba/scenes/make_sky.py   # rewrites sky.hdr, sky.exr

sky-wide.exr is the same sky with a wider, dimmer sun (σ 15°, the same power) as
float32 OpenEXR (written with Mitsuba's Bitmap, so only when run under bench/.venv), for
sky-direct.toml: raggio's environment light read EXR before it read RGBE, so that scene
checks the map's orientation and filtering against Mitsuba with the book's direct
lighting alone, which samples the map by the cosine only: with the narrow sun a pixel's
few sun hits make its mean too skewed for the t-test at the test's sample counts.
"""

import math
from pathlib import Path

W, H = 64, 32
SUN = (-0.55, math.sin(math.radians(35.0)), -0.62)  # towards the sun (y up)
SUN_SIGMA = math.radians(6.0)
SUN_PEAK = (60.0, 55.0, 45.0)


def radiance(d, sigma=SUN_SIGMA):
    x, y, z = d
    n = math.sqrt(sum(c * c for c in SUN))
    s = [c / n for c in SUN]
    ang = math.acos(max(-1.0, min(1.0, x * s[0] + y * s[1] + z * s[2])))
    # The peak scaled by (σ₀/σ)² keeps the sun's power (a small Gaussian's integral is
    # ∝ σ²).
    sun = (SUN_SIGMA / sigma) ** 2 * math.exp(-0.5 * (ang / sigma) ** 2)
    if y >= 0:
        base = [c * (0.4 + 0.6 * y) for c in (0.35, 0.55, 1.0)]
    else:
        base = [0.18, 0.14, 0.10]
    return [b + p * sun for b, p in zip(base, SUN_PEAK)]


def rgbe(c):
    v = max(c)
    if v < 1e-32:
        return bytes(4)
    m, e = math.frexp(v)
    scale = m * 256.0 / v
    return bytes([min(255, int(c[0] * scale)), min(255, int(c[1] * scale)),
                  min(255, int(c[2] * scale)), e + 128])


def texels(sigma):
    """Rows top first of (column, row, direction radiance)."""
    for j in range(H):
        lat = (0.5 - (j + 0.5) / H) * math.pi  # v = 1 − (j + ½)/H, lat = (v − ½)·π
        for i in range(W):
            phi = ((i + 0.5) / W - 0.5) * 2.0 * math.pi  # u − ½ = atan2(x, −z)/2π
            d = (math.cos(lat) * math.sin(phi), math.sin(lat), -math.cos(lat) * math.cos(phi))
            yield radiance(d, sigma)


def main():
    out = bytearray(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n" + f"-Y {H} +X {W}\n".encode())
    for c in texels(SUN_SIGMA):
        out += rgbe(c)
    here = Path(__file__).parent
    (here / "sky.hdr").write_bytes(bytes(out))
    try:
        import mitsuba as mi
        import numpy as np
    except ImportError:
        print("make_sky: no mitsuba here (run under bench/.venv): sky-wide.exr not written")
        return
    mi.set_variant("scalar_rgb")
    wide = np.array(list(texels(math.radians(15.0))), dtype=np.float32).reshape(H, W, 3)
    mi.Bitmap(wide, pixel_format=mi.Bitmap.PixelFormat.RGB).write(str(here / "sky-wide.exr"))


if __name__ == "__main__":
    main()

"""Writes sky.png: a 256x128 latitude-longitude sky for lights-environment.toml.

The map follows raggio's convention (docs/scene-format.md, environment light): column u
is the azimuth, u = 1/2 looking down -z; row 0 is straight up. A blue gradient sky with a
warm sun disc at azimuth +x, 35 degrees up; a grey-green ground. Pure Python (zlib only)
so it can be regenerated anywhere: `python3 make-sky.py`.
"""
import math
import struct
import zlib

W, H = 256, 128


def srgb(v):
    v = max(0.0, min(1.0, v))
    e = 12.92 * v if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055
    return int(round(255 * e))


sun_az, sun_el = math.pi / 2, math.radians(35)
sun = (math.cos(sun_el) * math.sin(sun_az), math.sin(sun_el), -math.cos(sun_el) * math.cos(sun_az))
rows = []
for j in range(H):
    el = math.pi / 2 - (j + 0.5) / H * math.pi
    row = bytearray([0])
    for i in range(W):
        az = ((i + 0.5) / W - 0.5) * 2 * math.pi
        d = (math.cos(el) * math.sin(az), math.sin(el), -math.cos(el) * math.cos(az))
        if el >= 0:
            t = el / (math.pi / 2)
            c = [0.55 - 0.4 * t, 0.7 - 0.35 * t, 0.95 - 0.1 * t]
        else:
            t = min(1.0, -el / 0.3)
            c = [0.25 - 0.1 * t, 0.27 - 0.08 * t, 0.2 - 0.08 * t]
        cos_sun = sum(a * b for a, b in zip(d, sun))
        if cos_sun > math.cos(math.radians(9)):
            c = [1.0, 0.95, 0.8]
        elif cos_sun > 0.9:
            g = (cos_sun - 0.9) / (math.cos(math.radians(9)) - 0.9)
            c = [x + (y - x) * g * 0.6 for x, y in zip(c, [1.0, 0.9, 0.7])]
        row += bytes(srgb(x) for x in c)
    rows.append(bytes(row))


def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 2, 0, 0, 0))
png += chunk(b"IDAT", zlib.compress(b"".join(rows), 9)) + chunk(b"IEND", b"")
open("sky.png", "wb").write(png)

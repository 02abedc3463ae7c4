#!/usr/bin/env python3
"""Writes latlong.png, the 256×128 latitude–longitude test map of textures-image.toml.

Columns are longitude (u = 0 at the left edge, the −z seam of raggio's spherical
mapping), rows latitude (north pole at the top). Blue sea with sandy "continents" from
a few sines, white polar caps, a grid every 30°, and a red meridian at u = ½ (+z, the
side facing the default camera), so that a wrong mapping shows at a glance.
Only the standard library is used (zlib for the PNG's IDAT).
"""
import math
import struct
import zlib

W, H = 256, 128


def texel(x, y):
    u = (x + 0.5) / W
    v = 1.0 - (y + 0.5) / H
    lon = (u - 0.5) * 2.0 * math.pi
    lat = (v - 0.5) * math.pi
    if abs(x + 0.5 - W / 2) < 1.0:
        return (220, 30, 30)
    if abs(lat) > math.radians(70):
        return (240, 240, 245)
    d_lon = math.degrees(lon) % 30.0
    d_lat = math.degrees(lat) % 30.0
    if min(d_lon, 30 - d_lon) < 0.8 or min(d_lat, 30 - d_lat) < 0.8:
        return (200, 200, 200)
    land = math.sin(3 * lon) * math.cos(2 * lat) + 0.6 * math.sin(5 * lon + 2 * lat)
    if land > 0.55:
        return (60, 140, 50) if land > 0.9 else (200, 170, 110)
    return (30, 70, 150)


def chunk(kind, data):
    c = struct.pack(">I", len(data)) + kind + data
    return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


rows = b"".join(b"\0" + bytes(c for x in range(W) for c in texel(x, y)) for y in range(H))
png = (
    b"\x89PNG\r\n\x1a\n"
    + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 2, 0, 0, 0))
    + chunk(b"IDAT", zlib.compress(rows, 9))
    + chunk(b"IEND", b"")
)
with open(__file__.rsplit("/", 1)[0] + "/latlong.png" if "/" in __file__ else "latlong.png", "wb") as f:
    f.write(png)

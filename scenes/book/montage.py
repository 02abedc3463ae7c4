#!/usr/bin/env python3
"""Puts PFM images side by side (or one above the other) in one 8-bit sRGB PNG, each
enlarged by an integer factor without interpolation, with a grey border: the figures of
docs/images/sampling-*.png. Standard library only.

Usage: montage.py OUT.png SCALE across|down [--crop X,Y,W,H] IMAGE.pfm...
(--crop keeps the W×H pixels from column X, row Y of each image, row 0 at the top.)
"""
import struct
import sys
import zlib


def read_pfm(path):
    with open(path, "rb") as f:
        data = f.read()
    # Three whitespace-separated header tokens, then one whitespace byte, then floats.
    parts, pos = [], 0
    while len(parts) < 4:
        while data[pos : pos + 1].isspace():
            pos += 1
        start = pos
        while not data[pos : pos + 1].isspace():
            pos += 1
        parts.append(data[start:pos].decode())
    pos += 1
    kind, w, h, scale = parts[0], int(parts[1]), int(parts[2]), float(parts[3])
    assert kind == "PF", "colour PFM expected"
    fmt = "<" if scale < 0 else ">"
    vals = struct.unpack(fmt + "%df" % (w * h * 3), data[pos : pos + 12 * w * h])
    rows = [vals[(r * w) * 3 : (r + 1) * w * 3] for r in range(h)]
    rows.reverse()  # PFM stores the bottom row first
    return w, h, rows


def srgb(v):
    v = min(max(v, 0.0), 1.0)
    v = 12.92 * v if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055
    return int(round(v * 255))


def main():
    out, scale, direction, paths = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4:]
    border = 2 * scale if scale > 1 else 2
    crop = None
    if paths[0] == "--crop":
        crop = [int(v) for v in paths[1].split(",")]
        paths = paths[2:]
    images = [read_pfm(p) for p in paths]
    if crop:
        x0, y0, cw, ch = crop
        images = [(cw, ch, [row[3 * x0 : 3 * (x0 + cw)] for row in rows[y0 : y0 + ch]]) for _, _, rows in images]
    grey = bytes([128, 128, 128])
    tiles = []
    for w, h, rows in images:
        tw = w * scale + 2 * border
        lines = [grey * tw] * border
        for row in rows:
            px = b"".join(bytes(srgb(c) for c in row[3 * x : 3 * x + 3]) * scale for x in range(w))
            lines += [grey * border + px + grey * border] * scale
        lines += [grey * tw] * border
        tiles.append(lines)
    if direction == "across":
        height = max(len(t) for t in tiles)
        rows = [b"".join(t[r] if r < len(t) else b"" for t in tiles) for r in range(height)]
    else:
        rows = [line for t in tiles for line in t]
    width = len(rows[0]) // 3
    raw = b"".join(b"\x00" + r for r in rows)

    def chunk(tag, body):
        return struct.pack(">I", len(body)) + tag + body + struct.pack(">I", zlib.crc32(tag + body))

    png = b"\x89PNG\r\n\x1a\n"
    png += chunk(b"IHDR", struct.pack(">IIBBBBB", width, len(rows), 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(out, "wb") as f:
        f.write(png)


if __name__ == "__main__":
    main()

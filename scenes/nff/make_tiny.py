#!/usr/bin/env python3
"""Writes tiny.nff (run from this directory): a small SPD-style NFF scene using every
NFF entity raggio imports (v, b, l with and without colour, f, p, s, c, pp)."""
import math

out = []
w = out.append
w("# A small SPD-style scene in NFF (Haines' Neutral File Format), written for raggio's")
w("# NFF import: a mirrored sphere ringed by six small ones (a one-level \"sphere flake\"),")
w("# a glass sphere, an open cone and an open cylinder, a smooth patch dome and a floor")
w("# polygon, lit by three equal lights. Made by make_tiny.py.")
w("#")
w("#   raggio render scenes/nff/tiny.nff -o docs/images/mesh-nff.png")
w("v")
w("from 2.6 -5.2 2.4")
w("at 0 0 0.45")
w("up 0 0 1")
w("angle 40")
w("hither 0.01")
w("resolution 400 300")
w("b 0.078 0.361 0.753")
w("l 4 -3 6")
w("l -4 -4 5")
w("l 0 5 6 0.9 0.85 0.7")
w("# floor: beige matte")
w("f 1 0.75 0.33 0.8 0 0 0 1")
w("p 4")
for x, y in [(-4, -4), (4, -4), (4, 4), (-4, 4)]:
    w(f"{x} {y} 0")
w("# the flake: shiny grey mirror")
w("f 0.5 0.45 0.35 0.5 0.5 30 0 1")
w("s 0 0 0.6 0.6")
for k in range(6):
    a = 2 * math.pi * k / 6 + 0.3
    w(f"s {0.8 * math.cos(a):.6f} {0.8 * math.sin(a):.6f} {0.6:.6f} 0.2")
w("# glass sphere")
w("f 1 1 1 0.05 0.1 60 0.9 1.5")
w("s 1.7 -1.2 0.45 0.45")
w("# red cone and cylinder (open)")
w("f 0.9 0.2 0.15 0.8 0 0 0 1")
w("c")
w("-1.9 -0.6 0 0.45")
w("-1.9 -0.6 1.2 0")
w("c")
w("-0.9 -1.9 0 0.25")
w("-0.9 -1.9 0.7 0.25")
w("# a smooth dome of patches (pp: vertex normals)")
w("f 0.3 0.8 0.35 0.9 0 0 0 1")
cx, cy, r = 1.6, 1.6, 0.55
n, m = 12, 4


def pt(i, j):
    th = 2 * math.pi * i / n
    ph = (math.pi / 2) * j / m
    nx, ny, nz = math.cos(ph) * math.cos(th), math.cos(ph) * math.sin(th), math.sin(ph)
    return (cx + r * nx, cy + r * ny, r * nz), (nx, ny, nz)


for i in range(n):
    for j in range(m):
        quad = [pt(i, j), pt(i + 1, j), pt(i + 1, j + 1), pt(i, j + 1)]
        if j == m - 1:
            quad = quad[:3]
        w(f"pp {len(quad)}")
        for p, nn in quad:
            w(" ".join(f"{c:.6f}" for c in p + nn))
open("tiny.nff", "w").write("\n".join(out) + "\n")

#!/usr/bin/env python3
"""Writes the SPD `balls` scene, the "sphereflake", as NFF: the construction of Eric
Haines' Standard Procedural Databases (`balls.c`, SPD 3.x; Haines, "A Proposal for
Standard Graphics Environments", IEEE CG&A 7(11), 1987), written from its description:

- a sphere of radius 1/2 at the origin; each sphere sprouts 9 children of 1/3 its
  radius, touching it: 6 around its equator and 3 on its upper hemisphere, "up" being
  the direction from its parent (+z for the first); `--depth` levels of children, so
  1 + 9 + … + 9^depth spheres (depth 4, SPD's default size factor: 7381);
- a square floor polygon, 24 units wide, at z = −1/2;
- three lights at (4, 3, 2), (1, −4, 4), (−3, 1, 5); the view from (2.1, 1.3, 1.7)
  towards the origin, z up, 45°; SPD's sky-blue background.

SPD's spheres are mirrors (`f 1 0.9 0.7 0.5 0.5 37 0 1`), the floor matte beige.

    python3 scenes/nff/sphereflake.py > balls.nff          # SPD's scene, 512²
    raggio render balls.nff -o balls.png --samples 16

`--matte` makes the spheres matte (Kd 0.5, no mirror), `--black` drops the background,
`--far-lights K` moves the lights K times farther along the same directions: with
these, renderers whose point lights fall off as 1/r² (raggio's NFF lights do not) see
the same light to within (1 + 2/K)² over the scene — bench/bench.py's case (5) uses
`--matte --black --far-lights 10000`.
"""

from __future__ import annotations

import argparse
import math
import sys


def rotate(v, axis, angle):
    """v rotated by `angle` about the unit `axis` (Rodrigues' formula)."""
    c, s = math.cos(angle), math.sin(angle)
    k = axis
    kv = sum(a * b for a, b in zip(k, v))
    kxv = (k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0])
    return tuple(v[i] * c + kxv[i] * s + k[i] * kv * (1 - c) for i in range(3))


def unit(v):
    n = math.sqrt(sum(x * x for x in v))
    return tuple(x / n for x in v)


def child_directions():
    """The 9 unit directions of a sphere's children around +z: 3 at 54.7° above the
    equator (the triple (1, 1, 0)/√2, (1, 0, −1)/√2, (0, 1, −1)/√2 tilted about
    (1, −1, 0) by asin(2/√6), which puts the first at (1, 1, 2)/√6) and 6 on the
    equator, repeated three times 120° apart about z."""
    d = 1 / math.sqrt(2)
    axis = unit((1.0, -1.0, 0.0))
    trio = [rotate(v, axis, math.asin(2 / math.sqrt(6))) for v in
            ((d, d, 0.0), (d, 0.0, -d), (0.0, d, -d))]
    z = (0.0, 0.0, 1.0)
    return [rotate(v, z, k * 2 * math.pi / 3) for k in range(3) for v in trio]


def flake(depth: int):
    """(centre, radius) of every sphere, parents before their children."""
    dirs = child_directions()
    out = []

    def grow(centre, radius, up, level):
        out.append((centre, radius))
        if level == 0:
            return
        # The rotation that takes +z to `up`.
        if up[2] >= 1.0:
            turn = None
        elif up[2] <= -1.0:
            turn = ((0.0, 1.0, 0.0), math.pi)
        else:
            turn = (unit((-up[1], up[0], 0.0)), math.acos(up[2]))  # z × up
        dist = radius * (1 + 1 / 3)
        for v in dirs:
            w = v if turn is None else rotate(v, *turn)
            child = tuple(c + dist * x for c, x in zip(centre, w))
            grow(child, radius / 3, w, level - 1)

    grow((0.0, 0.0, 0.0), 0.5, (0.0, 0.0, 1.0), depth)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--depth", type=int, default=4, help="levels of children (default 4)")
    ap.add_argument("--resolution", type=int, default=512, help="image side (default 512)")
    ap.add_argument("--matte", action="store_true", help="matte spheres instead of mirrors")
    ap.add_argument("--black", action="store_true", help="no background colour")
    ap.add_argument("--far-lights", type=float, default=1.0, metavar="K",
                    help="the lights K times farther away, same directions")
    a = ap.parse_args()
    spheres = flake(a.depth)
    w = sys.stdout.write
    w(f"# SPD balls (sphereflake), depth {a.depth}: {len(spheres)} spheres; written by "
      f"scenes/nff/sphereflake.py {' '.join(sys.argv[1:])}\n")
    w("v\nfrom 2.1 1.3 1.7\nat 0 0 0\nup 0 0 1\nangle 45\nhither 0.01\n")
    w(f"resolution {a.resolution} {a.resolution}\n")
    if not a.black:
        w("b 0.078 0.361 0.753\n")
    for p in ((4, 3, 2), (1, -4, 4), (-3, 1, 5)):
        w("l " + " ".join(f"{a.far_lights * x:g}" for x in p) + "\n")
    w("f 1 0.75 0.33 0.8 0 0 0 1\np 4\n12 12 -0.5\n-12 12 -0.5\n-12 -12 -0.5\n12 -12 -0.5\n")
    w("f 1 0.9 0.7 0.5 0 0 0 1\n" if a.matte else "f 1 0.9 0.7 0.5 0.5 37 0 1\n")
    for (x, y, z), r in spheres:
        w(f"s {x:.9g} {y:.9g} {z:.9g} {r:.9g}\n")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Writes the small meshes the mesh example scenes use (run from this directory):

- knot.ply: a (2, 3) torus knot tube, binary little-endian PLY with vertex normals,
  32 x 6 vertices, 384 triangles.
- house.obj + house.mtl: a house of three OBJ groups (walls, roof, chimney), each with
  its own MTL material and Kd colour.
"""
import math
import struct


def knot(n=32, m=6, r_tube=0.22):
    def curve(t):
        # The (p, q) = (2, 3) torus knot on a torus of radii 1 and 0.45.
        r = 1.0 + 0.45 * math.cos(3 * t)
        return (r * math.cos(2 * t), 0.45 * math.sin(3 * t), r * math.sin(2 * t))

    pos, nrm = [], []
    for i in range(n):
        t = 2 * math.pi * i / n
        c = curve(t)
        c2 = curve(t + 1e-4)
        tan = [c2[k] - c[k] for k in range(3)]
        ln = math.sqrt(sum(x * x for x in tan))
        tan = [x / ln for x in tan]
        # A frame around the tangent: project the radial direction off it.
        rad = [c[0], 0.0, c[2]]
        d = sum(rad[k] * tan[k] for k in range(3))
        b1 = [rad[k] - d * tan[k] for k in range(3)]
        lb = math.sqrt(sum(x * x for x in b1))
        b1 = [x / lb for x in b1]
        b2 = [tan[1] * b1[2] - tan[2] * b1[1], tan[2] * b1[0] - tan[0] * b1[2], tan[0] * b1[1] - tan[1] * b1[0]]
        for j in range(m):
            a = 2 * math.pi * j / m
            nv = [math.cos(a) * b1[k] + math.sin(a) * b2[k] for k in range(3)]
            nrm.append(nv)
            pos.append([c[k] + r_tube * nv[k] for k in range(3)])
    faces = []
    for i in range(n):
        for j in range(m):
            a = i * m + j
            b = ((i + 1) % n) * m + j
            c = ((i + 1) % n) * m + (j + 1) % m
            d = i * m + (j + 1) % m
            faces += [(a, b, c), (a, c, d)]
    # Wind every face so its normal agrees with the vertex normals (outward).
    out = []
    for f in faces:
        p = [pos[k] for k in f]
        e1 = [p[1][k] - p[0][k] for k in range(3)]
        e2 = [p[2][k] - p[0][k] for k in range(3)]
        g = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]]
        s = sum(g[k] * sum(nrm[v][k] for v in f) for k in range(3))
        out.append(f if s > 0 else (f[0], f[2], f[1]))
    head = (
        "ply\nformat binary_little_endian 1.0\ncomment a (2,3) torus knot, raggio example\n"
        f"element vertex {len(pos)}\nproperty float x\nproperty float y\nproperty float z\n"
        "property float nx\nproperty float ny\nproperty float nz\n"
        f"element face {len(out)}\nproperty list uchar uint vertex_indices\nend_header\n"
    )
    with open("knot.ply", "wb") as fh:
        fh.write(head.encode())
        for p, nv in zip(pos, nrm):
            fh.write(struct.pack("<6f", *p, *nv))
        for f in out:
            fh.write(struct.pack("<B3I", 3, *f))


def house():
    obj = """# A house of three groups, each with its own MTL material (raggio example).
mtllib house.mtl
# walls: the box [-1, 1] x [0, 1.2] x [-0.8, 0.8]
v -1 0 -0.8
v 1 0 -0.8
v 1 1.2 -0.8
v -1 1.2 -0.8
v -1 0 0.8
v 1 0 0.8
v 1 1.2 0.8
v -1 1.2 0.8
# roof: a ridge along x at height 2
v -1.15 1.2 -0.95
v 1.15 1.2 -0.95
v 1.15 1.2 0.95
v -1.15 1.2 0.95
v -1.15 2 0
v 1.15 2 0
# chimney: the box [0.4, 0.65] x [1.3, 2.3] x [-0.5, -0.25]
v 0.4 1.3 -0.5
v 0.65 1.3 -0.5
v 0.65 2.3 -0.5
v 0.4 2.3 -0.5
v 0.4 1.3 -0.25
v 0.65 1.3 -0.25
v 0.65 2.3 -0.25
v 0.4 2.3 -0.25
g walls
usemtl brick
f 5 6 7 8
f 2 1 4 3
f 1 5 8 4
f 6 2 3 7
f 1 2 6 5
g roof
usemtl tiles
f 12 11 14 13
f 10 9 13 14
f 9 12 13
f 11 10 14
f 9 10 11 12
g chimney
usemtl stone
f 19 20 21 22
f 16 15 18 17
f 15 19 22 18
f 20 16 17 21
f 22 21 17 18
"""
    mtl = """# Colours for house.obj (raggio example).
newmtl brick
Kd 0.8 0.45 0.3
newmtl tiles
Kd 0.35 0.15 0.12
newmtl stone
Kd 0.55 0.55 0.58
"""
    open("house.obj", "w").write(obj)
    open("house.mtl", "w").write(mtl)


knot()
house()

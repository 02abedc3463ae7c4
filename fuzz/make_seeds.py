#!/usr/bin/env python3
"""Writes the generated part of the fuzz corpora and the dictionaries (called by seed.sh).

    make_seeds.py REPO CORPUS_DIR DICT_DIR

Generated, all small: JSON versions of the repository's TOML scenes; ascii and binary PLY
and OBJ+MTL meshes with normals and uvs; PNG images of every colour type and bit depth the
loader reads; OpenEXR images (scanline, uncompressed and ZIP, half and float). The
dictionaries: the scene format's keys and words, from docs/scene-format.md (the
backquoted names), for TOML and JSON; and the keywords of NFF, PLY, OBJ/MTL, PNG and EXR.
Only the standard library is used, so the script runs anywhere the fuzzer does.
"""

import glob
import json
import os
import re
import struct
import sys
import tomllib
import zlib

MTL_SEPARATOR = b"\n#--- m.mtl ---\n"  # fuzz/src/harness.rs, MTL_SEPARATOR


def put(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


# --- meshes -----------------------------------------------------------------------------

CUBE_V = [(x, y, z) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
CUBE_F = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]


def ply_ascii(normals, uvs):
    props = ["property float x", "property float y", "property float z"]
    if normals:
        props += ["property float nx", "property float ny", "property float nz"]
    if uvs:
        props += ["property float u", "property float v"]
    lines = ["ply", "format ascii 1.0", "comment raggio fuzz seed",
             f"element vertex {len(CUBE_V)}", *props,
             f"element face {len(CUBE_F)}", "property list uchar int vertex_indices",
             "end_header"]
    for (x, y, z) in CUBE_V:
        row = [x, y, z]
        if normals:
            n = (x * x + y * y + z * z) ** 0.5
            row += [x / n, y / n, z / n]
        if uvs:
            row += [(x + 1) / 2, (y + 1) / 2]
        lines.append(" ".join(f"{v:g}" for v in row))
    for f in CUBE_F:
        lines.append(f"{len(f)} " + " ".join(map(str, f)))
    return "\n".join(lines) + "\n"


def ply_binary(endian, index_type):
    fmt = {"<": "binary_little_endian", ">": "binary_big_endian"}[endian]
    code = {"int": "i", "uint": "I", "ushort": "H"}[index_type]
    head = ("ply\nformat %s 1.0\nelement vertex %d\nproperty double x\nproperty double y\n"
            "property double z\nproperty uchar red\nelement face %d\n"
            "property list uchar %s vertex_indices\nend_header\n"
            % (fmt, len(CUBE_V), len(CUBE_F), index_type)).encode()
    body = b"".join(struct.pack(endian + "dddB", *v, 200) for v in CUBE_V)
    body += b"".join(struct.pack(endian + "B" + code * len(f), len(f), *f) for f in CUBE_F)
    return head + body


def obj_cube():
    lines = ["mtllib m.mtl", "o cube"]
    lines += [f"v {x} {y} {z}" for (x, y, z) in CUBE_V]
    lines += ["vt 0 0", "vt 1 0", "vt 1 1", "vt 0 1"]
    lines += ["vn 0 0 -1", "vn 0 0 1", "vn -1 0 0", "vn 1 0 0", "vn 0 -1 0", "vn 0 1 0"]
    for i, f in enumerate(CUBE_F):
        lines.append("usemtl " + ("red" if i < 3 else "blue"))
        lines.append("f " + " ".join(f"{v + 1}/{k + 1}/{i + 1}" for k, v in enumerate(f)))
    lines.append("g negative")
    lines.append("f -1 -2 -3")
    obj = "\n".join(lines) + "\n"
    mtl = "newmtl red\nKd 0.9 0.1 0.1\nKa 0 0 0\nNs 10\nd 1\nillum 2\nnewmtl blue\nKd 0.1 0.1 0.9\n"
    return obj.encode() + MTL_SEPARATOR + mtl.encode()


# --- images -----------------------------------------------------------------------------

def png(width, height, color_type, depth, pixel, palette=None):
    """A PNG whose every pixel is `pixel` (the raw sample bytes of one pixel)."""
    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    raw = b"".join(b"\0" + pixel * width for _ in range(height))
    out = b"\x89PNG\r\n\x1a\n"
    out += chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, depth, color_type, 0, 0, 0))
    if palette:
        out += chunk(b"PLTE", palette)
    out += chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")
    return out


def exr(width, height, channels, pixel_type, compression):
    """A scanline OpenEXR file (OpenEXR file layout, openexr.com), every channel a ramp.

    pixel_type 1 is half, 2 float; compression 0 none, 2 ZIPS (one line per block).
    """
    size = {1: 2, 2: 4}[pixel_type]

    def attr(name, kind, data):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(data)) + data

    chlist = b"".join(c.encode() + b"\0" + struct.pack("<iB3xii", pixel_type, 0, 1, 1)
                      for c in sorted(channels)) + b"\0"
    box = struct.pack("<iiii", 0, 0, width - 1, height - 1)
    header = (attr("channels", "chlist", chlist)
              + attr("compression", "compression", bytes([compression]))
              + attr("dataWindow", "box2i", box) + attr("displayWindow", "box2i", box)
              + attr("lineOrder", "lineOrder", b"\0")
              + attr("pixelAspectRatio", "float", struct.pack("<f", 1.0))
              + attr("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0))
              + attr("screenWindowWidth", "float", struct.pack("<f", 1.0)) + b"\0")
    magic = struct.pack("<ii", 20000630, 2)
    lines = []
    for y in range(height):
        data = b""
        for c in sorted(channels):
            for x in range(width):
                v = (x + y + 1) / (width + height)
                data += struct.pack("<e" if size == 2 else "<f", v)
        if compression == 2:
            # OpenEXR's zip predictor: bytes split into even and odd halves, then deltas.
            split = data[0::2] + data[1::2]
            delta = bytearray(split)
            for i in range(len(delta) - 1, 0, -1):
                delta[i] = (split[i] - split[i - 1] + 128 + 256) % 256
            packed = zlib.compress(bytes(delta))
            if len(packed) < len(data):
                data = packed
        lines.append(struct.pack("<ii", y, len(data)) + data)
    start = len(magic) + len(header) + 8 * height
    table, offset = b"", start
    for line in lines:
        table += struct.pack("<Q", offset)
        offset += len(line)
    return magic + header + table + b"".join(lines)


# --- dictionaries -----------------------------------------------------------------------

def words(repo):
    with open(os.path.join(repo, "docs/scene-format.md"), encoding="utf-8") as f:
        text = f.read()
    found = set(re.findall(r"`\"?([a-z][a-z0-9_]*)\"?`", text))
    found |= set(re.findall(r"\"([a-z][a-z0-9_]*)\"", text))
    return sorted(found)


def dictionary(entries):
    out = []
    for e in entries:
        b = e.encode() if isinstance(e, str) else e
        out.append('"' + "".join(chr(c) if 32 <= c < 127 and c not in (34, 92)
                                 else "\\x%02X" % c for c in b) + '"')
    return "\n".join(sorted(set(out))) + "\n"


def main():
    repo, corpus, dicts = sys.argv[1:4]
    # JSON versions of every TOML scene that parses as TOML.
    for path in sorted(glob.glob(os.path.join(repo, "scenes/**/*.toml"), recursive=True)):
        with open(path, "rb") as f:
            scene = tomllib.load(f)
        name = os.path.basename(path)[:-5] + ".json"
        put(os.path.join(corpus, "scene_json", name), json.dumps(scene, indent=1))
    put(os.path.join(corpus, "mesh_ply", "cube-ascii.ply"), ply_ascii(True, True))
    put(os.path.join(corpus, "mesh_ply", "cube-ascii-plain.ply"), ply_ascii(False, False))
    put(os.path.join(corpus, "mesh_ply", "cube-le.ply"), ply_binary("<", "int"))
    put(os.path.join(corpus, "mesh_ply", "cube-be.ply"), ply_binary(">", "ushort"))
    put(os.path.join(corpus, "mesh_obj", "cube.obj"), obj_cube())
    pngs = {
        "gray8": (0, 8, b"\x80", None), "gray16": (0, 16, b"\x80\x00", None),
        "rgb8": (2, 8, b"\xff\x80\x00", None), "rgb16": (2, 16, b"\xff\xff\x80\x00\x00\x00", None),
        "palette": (3, 8, b"\x01", b"\x00\x00\x00\xff\x00\x00"),
        "graya8": (4, 8, b"\x80\xff", None), "rgba8": (6, 8, b"\x10\x20\x30\xff", None),
        "rgba16": (6, 16, b"\x10\x00\x20\x00\x30\x00\xff\xff", None),
        "gray1": (0, 1, b"\xaa", None),
    }
    for name, (ct, depth, pixel, pal) in pngs.items():
        width = 8 if depth == 1 else 4
        put(os.path.join(corpus, "texture_png", name + ".png"),
            png(1 if depth == 1 else width, 2, ct, depth, pixel, pal))
    for channels in (["R", "G", "B"], ["R", "G", "B", "A"], ["Y"]):
        for pixel_type in (1, 2):
            for compression in (0, 2):
                name = "%s-%s-%s.exr" % ("".join(channels), {1: "half", 2: "float"}[pixel_type],
                                         {0: "none", 2: "zips"}[compression])
                put(os.path.join(corpus, "texture_exr", name),
                    exr(4, 2, channels, pixel_type, compression))
    keys = words(repo)
    put(os.path.join(dicts, "scene_toml.dict"),
        dictionary(keys + [k + " = " for k in keys] + ["[[objects]]", "[[lights]]", "[image]",
                   "[camera]", "[materials.", "[shapes.", "[integrator]", "[filter]",
                   "= [", "= {", "1e308", "-0.0", "nan", "inf", "\"\"\"", "'''"]))
    put(os.path.join(dicts, "scene_json.dict"),
        dictionary(['"%s"' % k for k in keys] + ['"%s": ' % k for k in keys]
                   + ["{", "}", "[", "]", ",", ":", "1e308", "-0.0", "true", "null", "\\u0000"]))
    put(os.path.join(dicts, "scene_nff.dict"),
        dictionary(["v\n", "from ", "at ", "up ", "angle ", "hither ", "resolution ", "b ",
                    "l ", "f ", "c ", "s ", "p ", "pp ", "\n", "1e308", "-1"]))
    put(os.path.join(dicts, "mesh_ply.dict"),
        dictionary(["ply\n", "format ascii 1.0\n", "format binary_little_endian 1.0\n",
                    "format binary_big_endian 1.0\n", "element ", "vertex", "face", "property ",
                    "list ", "uchar ", "char ", "short ", "ushort ", "int ", "uint ", "float ",
                    "double ", "int8 ", "uint8 ", "int32 ", "float32 ", "float64 ",
                    "vertex_indices", "vertex_index", "nx", "ny", "nz", "texture_u",
                    "comment ", "obj_info ", "end_header\n", "\xff\xff\xff\xff"]))
    put(os.path.join(dicts, "mesh_obj.dict"),
        dictionary(["v ", "vt ", "vn ", "f ", "o ", "g ", "s ", "usemtl ", "mtllib m.mtl",
                    "mtllib ", "newmtl ", "Kd ", "Ka ", "Ks ", "Ke ", "Ns ", "Ni ", "d ", "Tr ",
                    "illum ", "map_Kd ", "/", "//", "\n", MTL_SEPARATOR, "nan", "1e400", "-1"]))
    put(os.path.join(dicts, "texture_png.dict"),
        dictionary([b"IHDR", b"IDAT", b"IEND", b"PLTE", b"tRNS", b"gAMA", b"sRGB", b"iCCP",
                    b"acTL", b"fcTL", b"fdAT", b"\x89PNG\r\n\x1a\n", b"\xff\xff\xff\xff"]))
    put(os.path.join(dicts, "texture_exr.dict"),
        dictionary([b"v/1\x01", b"channels\0chlist\0", b"compression\0compression\0",
                    b"dataWindow\0box2i\0", b"displayWindow\0box2i\0", b"lineOrder\0lineOrder\0",
                    b"pixelAspectRatio\0float\0", b"screenWindowCenter\0v2f\0", b"tiles\0tiledesc\0",
                    b"screenWindowWidth\0float\0", b"type\0string\0", b"chunkCount\0int\0",
                    b"scanlineimage", b"tiledimage", b"R\0", b"G\0", b"B\0", b"A\0", b"Y\0",
                    b"\xff\xff\xff\x7f", b"\x00\x00\x01\x00"]))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""A probe of raggio with hostile inputs, family by family (issue 12).

    python3 tests/hostile/probe.py [path/to/raggio]      (default: target/release/raggio)

Every case is made on the fly in a temporary directory and run as a user would run it,
under a 2 GB address-space limit (`ulimit -v 2000000`) and a time limit. A case ends
cleanly when raggio does what a hardened tool does: a bad input gives one `error: …`
line naming the file and the key, exit code 2, within seconds, no stray file and no
panic; streams that cannot be written end as the issue says. The script prints one line
per case and closes with `probe: N passed, N failed`; it exits 1 when any case failed.

It needs a release build (the time limits are for one) and takes about a minute.
"""

import math
import os
import signal
import struct
import subprocess
import sys
import tempfile
import time
import zlib

ULIMIT_KB = 2_000_000
TIMEOUT = 20.0

RESULTS = []


def run(args, *, cwd, stdin=None, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        limit=True, timeout=TIMEOUT, shell_redirect=""):
    """Runs raggio with `args`, under the memory limit; returns (code, out, err, secs)."""
    quoted = " ".join("'" + a.replace("'", "'\\''") + "'" for a in args)
    pre = f"ulimit -v {ULIMIT_KB}; " if limit else ""
    cmd = f"{pre}exec {quoted} {shell_redirect}"
    start = time.monotonic()
    p = subprocess.Popen(["bash", "-c", cmd], cwd=cwd, stdin=stdin or subprocess.DEVNULL,
                         stdout=stdout, stderr=stderr, start_new_session=True)
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.communicate()
        return None, b"", b"", time.monotonic() - start
    return p.returncode, out or b"", err or b"", time.monotonic() - start


def record(family, name, ok, detail):
    RESULTS.append((family, name, ok, detail))
    print(f"{'ok  ' if ok else 'FAIL'} [{family}] {name}: {detail}", flush=True)


def stray(dirpath):
    return [f for f in os.listdir(dirpath) if f.startswith(".raggio-")]


def expect_error(family, name, args, cwd, *, within=TIMEOUT, must=(), must_not=()):
    """The case must end with exit 2 and exactly one `error:` line."""
    code, out, err, secs = run(args, cwd=cwd, timeout=max(within * 3, 5.0))
    text = err.decode("utf-8", "replace")
    lines = [l for l in text.splitlines() if l.strip()]
    problems = []
    if code is None:
        problems.append(f"hung (killed after {max(within * 3, 5.0):.0f} s)")
    elif code != 2:
        problems.append(f"exit {code}")
    if secs > within and code is not None:
        problems.append(f"took {secs:.1f} s (limit {within} s)")
    errs = [l for l in lines if l.startswith("error:")]
    if code is not None and len(errs) != 1:
        problems.append(f"{len(errs)} error lines")
    if "panicked" in text or "memory allocation" in text:
        problems.append("panic/abort text")
    if any(ord(c) < 32 and c not in "\n" for c in text):
        problems.append("raw control character on stderr")
    if len(text) > 2000:
        problems.append(f"{len(text)} bytes of message")
    for m in must:
        if m not in text:
            problems.append(f"message lacks {m!r}")
    for m in must_not:
        if m in text:
            problems.append(f"message says {m!r}")
    if stray(cwd):
        problems.append(f"stray files {stray(cwd)}")
    detail = "; ".join(problems) if problems else f"{secs:.2f} s: {errs[0][:140] if errs else ''}"
    record(family, name, not problems, detail)


def expect_clean(family, name, args, cwd, *, within=TIMEOUT):
    """The case may be accepted (exit 0) or refused (exit 2, one `error:` line), but must
    not crash, hang or abort."""
    code, out, err, secs = run(args, cwd=cwd, timeout=max(within * 3, 5.0))
    text = err.decode("utf-8", "replace")
    ok = (code == 0 or (code == 2 and text.startswith("error:"))) and secs <= within
    record(family, name, ok, f"exit {code} in {secs:.1f} s: {text.strip()[:140]}")


def write(d, name, data):
    path = os.path.join(d, name)
    with open(path, "wb" if isinstance(data, bytes) else "w") as f:
        f.write(data)
    return path


SCENE_HEAD = """[image]
width = 8
height = 6
samples = 1
[camera]
type = "pinhole"
eye = [0, 0, 5]
look_at = [0, 0, 0]
fov = 50
[[lights]]
type = "point"
position = [0, 5, 5]
intensity = 10
"""


def scene_with(obj, extra=""):
    return SCENE_HEAD + extra + "[[objects]]\n" + obj


SPHERE = 'type = "sphere"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = { type = "matte", color = [0.5, 0.5, 0.5] }\n'


# ---------------------------------------------------------------- file makers

def exr_claiming(width, height):
    """A scanline EXR whose header claims width × height pixels, with no pixel data."""
    def attr(name, typ, value):
        return name.encode() + b"\0" + typ.encode() + b"\0" + struct.pack("<i", len(value)) + value
    chans = b"".join(c + b"\0" + struct.pack("<iB3xii", 2, 0, 1, 1) for c in (b"B", b"G", b"R")) + b"\0"
    box = struct.pack("<iiii", 0, 0, width - 1, height - 1)
    header = (attr("channels", "chlist", chans) + attr("compression", "compression", b"\0")
              + attr("dataWindow", "box2i", box) + attr("displayWindow", "box2i", box)
              + attr("lineOrder", "lineOrder", b"\0")
              + attr("pixelAspectRatio", "float", struct.pack("<f", 1.0))
              + attr("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0))
              + attr("screenWindowWidth", "float", struct.pack("<f", 1.0)) + b"\0")
    data = b"\x76\x2f\x31\x01" + struct.pack("<I", 2) + header
    return data + struct.pack("<Q", len(data) + 8 * 16) * 16


def png_chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def png_zeros(width, height):
    """A real width × height RGB PNG of black pixels (it compresses to almost nothing)."""
    z = zlib.compressobj(9)
    row = bytes(1 + 3 * width)
    parts = [z.compress(row) for _ in range(height)]
    parts.append(z.flush())
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", ihdr) + png_chunk(b"IDAT", b"".join(parts))
            + png_chunk(b"IEND", b""))


def ply_claiming(vertices, faces):
    return (f"ply\nformat binary_little_endian 1.0\nelement vertex {vertices}\n"
            "property float x\nproperty float y\nproperty float z\n"
            f"element face {faces}\nproperty list uchar int vertex_indices\nend_header\n").encode()


# ---------------------------------------------------------------- the families

def family1(raggio, d):
    write(d, "huge.exr", exr_claiming(65536, 65536))
    write(d, "env-exr.toml", scene_with(SPHERE, '[[lights]]\ntype = "environment"\nimage = "huge.exr"\n'))
    expect_error(1, "EXR 65536² as environment map", [raggio, "check", "env-exr.toml"], d, within=3)
    tex = ('type = "sphere"\ncenter = [0, 0, 0]\nradius = 1\n'
           'material = { type = "matte", color = { type = "image", file = "%s" } }\n')
    write(d, "tex-exr.toml", scene_with(tex % "huge.exr"))
    expect_error(1, "EXR 65536² as image texture", [raggio, "check", "tex-exr.toml"], d, within=3)
    write(d, "big.png", png_zeros(13000, 13000))
    write(d, "tex-png.toml", scene_with(tex % "big.png"))
    expect_error(1, "PNG 13000² as image texture", [raggio, "check", "tex-png.toml"], d, within=5)
    write(d, "env-png.toml", scene_with(SPHERE, '[[lights]]\ntype = "environment"\nimage = "big.png"\n'))
    expect_error(1, "PNG 13000² as environment map", [raggio, "check", "env-png.toml"], d, within=5)
    grid = 'type = "mesh"\ngrid = [%d, %d]\nmaterial = { type = "matte", color = [1, 1, 1] }\n'
    write(d, "grid-max.toml", scene_with(grid % (16777216, 1)))
    code, _, err, secs = run([raggio, "check", "grid-max.toml"], cwd=d)
    ok = code == 0 or (code == 2 and err.decode().startswith("error:"))
    record(1, "grid = [16777216, 1] (documented maximum)", ok,
           f"exit {code} in {secs:.1f} s: {err.decode('utf-8', 'replace').strip()[:140]}")
    write(d, "grid-huge.toml", scene_with(grid % (1 << 20, 1 << 20)))
    expect_error(1, "grid = [2^20, 2^20]", [raggio, "check", "grid-huge.toml"], d, within=3)
    write(d, "huge.ply", ply_claiming(4_000_000_000, 4_000_000_000))
    write(d, "ply.toml", scene_with('type = "mesh"\nfile = "huge.ply"\nmaterial = { type = "matte", color = [1, 1, 1] }\n'))
    expect_error(1, "PLY header claiming 4·10⁹ vertices", [raggio, "check", "ply.toml"], d, within=3)
    junk = 50_000_000
    write(d, "junk.ply", ply_claiming(3, 1).replace(
        b"end_header", f"element junk {junk}\nproperty uchar a\nend_header".encode())
        + struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + bytes([3]) + struct.pack("<3i", 0, 1, 2)
        + bytes(junk))
    write(d, "junk.toml", scene_with('type = "mesh"\nfile = "junk.ply"\nmaterial = { type = "matte", color = [1, 1, 1] }\n'))
    expect_clean(1, "PLY with 5·10⁷ entries of an unread element", [raggio, "check", "junk.toml"], d, within=10)
    write(d, "m.mtl", "".join(f"newmtl m{i}\nKd 0.5 0.5 0.5\n" for i in range(50_000)))
    write(d, "many.obj", "mtllib m.mtl\n" * 20_000 + "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m1\nf 1 2 3\n")
    write(d, "many.toml", scene_with('type = "mesh"\nfile = "many.obj"\n'))
    expect_clean(1, "an MTL of 5·10⁴ materials named by 2·10⁴ mtllib lines", [raggio, "check", "many.toml"], d, within=5)
    write(d, "arr.toml", SCENE_HEAD + "x = [" + "0," * (8 * 1024 * 1024 - 200) + "0]\n")
    expect_error(1, "16 MiB one-line array (the scene cap)", [raggio, "check", "arr.toml"], d, within=10)
    write(d, "ok.toml", scene_with(SPHERE))
    expect_error(1, "render 16384×16384", [raggio, "render", "ok.toml", "-o", "big.pfm", "--width", "16384",
                                           "--height", "16384", "--quiet"], d, within=10,
                 must_not=("at most 268435456",))


def family2(raggio, d):
    fifo = os.path.join(d, "fifo")
    os.mkfifo(fifo)
    for ext in ("toml", "ply", "png", "exr", "mtl", "obj"):
        os.symlink("fifo", os.path.join(d, "fifo." + ext))
    expect_error(2, "FIFO as the scene", [raggio, "check", "fifo.toml"], d, within=3)
    write(d, "env-fifo.toml", scene_with(SPHERE, '[[lights]]\ntype = "environment"\nimage = "fifo.exr"\n'))
    expect_error(2, "FIFO as environment map", [raggio, "check", "env-fifo.toml"], d, within=3)
    write(d, "tex-fifo.toml", scene_with(
        'type = "sphere"\ncenter = [0, 0, 0]\nradius = 1\n'
        'material = { type = "matte", color = { type = "image", file = "fifo.png" } }\n'))
    expect_error(2, "FIFO as texture", [raggio, "check", "tex-fifo.toml"], d, within=3)
    write(d, "ply-fifo.toml", scene_with('type = "mesh"\nfile = "fifo.ply"\nmaterial = { type = "matte", color = [1, 1, 1] }\n'))
    expect_error(2, "FIFO as PLY", [raggio, "check", "ply-fifo.toml"], d, within=3)
    write(d, "mtl-fifo.obj", "mtllib fifo.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n")
    write(d, "mtl-fifo.toml", scene_with('type = "mesh"\nfile = "mtl-fifo.obj"\n'))
    expect_error(2, "FIFO as MTL", [raggio, "check", "mtl-fifo.toml"], d, within=3)
    os.symlink("/dev/zero", os.path.join(d, "zero.mtl"))
    write(d, "mtl-zero.obj", "mtllib zero.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n")
    write(d, "mtl-zero.toml", scene_with('type = "mesh"\nfile = "mtl-zero.obj"\n'))
    expect_error(2, "mtllib → /dev/zero", [raggio, "check", "mtl-zero.toml"], d, within=3)
    os.symlink("/dev/zero", os.path.join(d, "zero.toml"))
    expect_error(2, "/dev/zero as the scene", [raggio, "check", "zero.toml"], d, within=3)
    os.symlink("/dev/zero", os.path.join(d, "zero.nff"))
    expect_error(2, "/dev/zero as an NFF scene", [raggio, "check", "zero.nff"], d, within=3)
    os.mkdir(os.path.join(d, "dir.toml"))
    expect_error(2, "a directory as the scene", [raggio, "check", "dir.toml"], d, within=3)


def family3(raggio, d):
    write(d, "long-key.toml", SCENE_HEAD + "x" * 10_000_000 + " = 1\n")
    expect_error(3, "10 MB unknown key", [raggio, "check", "long-key.toml"], d, within=2)
    write(d, "long-array.toml", SCENE_HEAD + "[[objects]]\n" + SPHERE + "junk = [" + ", ".join(["1"] * 700_000) + "]\n")
    expect_error(3, "2 MB one-line array", [raggio, "check", "long-array.toml"], d, within=2)
    ops = ", ".join(["{ translate = [1, 0, 0] }", "{ rotate_x = 10 }"] * 50_000)
    write(d, "transform.toml", scene_with(SPHERE + f"transform = [{ops}]\n" + "bad_key = 1\n"))
    expect_error(3, "transform of 10^5 operations", [raggio, "check", "transform.toml"], d, within=2)
    keys = ", ".join(f'"k{i}": {i}' for i in range(100_000))
    write(d, "keys.json", '{"image": {"width": 4, "height": 4}, "objects": [], "x": {' + keys + "}}")
    expect_error(3, "JSON object of 100 000 keys", [raggio, "check", "keys.json"], d, within=2)
    mats = "".join(f'[materials.m{i}]\ntype = "matte"\ncolor = [1, 1, 1]\n' for i in range(100_000))
    obj = 'type = "sphere"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = "' + "q" * 1000 + '"\n'
    write(d, "materials.toml", SCENE_HEAD + mats + "[[objects]]\n" + obj)
    expect_error(3, "100 000 materials and a 1000-character typo", [raggio, "check", "materials.toml"], d, within=2)
    nested = "[image]\nwidth = 4\nheight = 4\n[[objects]]\n" + SPHERE.replace("radius = 1", "radius = " + "[" * 100_000 + "]" * 100_000)
    write(d, "nested.toml", nested)
    expect_error(3, "arrays nested 10^5 deep", [raggio, "check", "nested.toml"], d, within=2)


def family4(raggio, d):
    for name, text in [("newline", "a\nerror: forged"), ("escape", "a\x1b[31mred"), ("bell", "a\x07b")]:
        body = SPHERE.replace('material = { type = "matte", color = [0.5, 0.5, 0.5] }',
                              'material = "' + text.replace("\n", "\\n").replace("\x1b", "\\u001b").replace("\x07", "\\u0007") + '"')
        write(d, f"ctl-{name}.toml", scene_with(body))
        expect_error(4, f"material name with {name}", [raggio, "check", f"ctl-{name}.toml"], d, within=2)
    for name, value, must in [("1e309", "1e309", "radius"), ("2^70", str(2 ** 70), "radius"),
                              ("datetime", "1979-05-27T07:32:00Z", "radius")]:
        write(d, f"num-{name}.toml", scene_with(SPHERE.replace("radius = 1", f"radius = {value}")))
        expect_error(4, f"radius = {name}", [raggio, "check", f"num-{name}.toml"], d, within=2,
                     must=(must,), must_not=("invalid TOML: invalid number\n",))
    write(d, "scale.toml", scene_with(SPHERE + "transform = [{ scale = 1e300 }]\n"))
    expect_error(4, "scale = 1e300", [raggio, "check", "scale.toml"], d, within=2, must_not=("determinant",))
    write(d, "scales.toml", scene_with(SPHERE + "transform = [" + ", ".join(["{ scale = 1e30 }"] * 4) + "]\n"))
    expect_error(4, "four scales of 1e30", [raggio, "check", "scales.toml"], d, within=2,
                 must=("overflows",), must_not=("determinant ≈ 0",))
    write(d, "tri.toml", scene_with('type = "triangle"\nv0 = [0, 0, 0]\nv1 = [1e300, 0, 0]\nv2 = [0, 1e300, 0]\n'
                                    'material = { type = "matte", color = [1, 1, 1] }\n'))
    expect_error(4, "triangle at 1e300", [raggio, "check", "tri.toml"], d, within=2, must_not=("collinear",))
    write(d, "bad.nff", "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 40\nhither 1\nresolution 8 8\n\n\ns 0 0 0 big\n")
    expect_error(4, "NFF error on line 10", [raggio, "check", "bad.nff"], d, within=2, must=("bad.nff:10:",))
    write(d, "ok.toml", scene_with(SPHERE))
    expect_error(4, "--width/--height too large", [raggio, "render", "ok.toml", "-o", "x.png", "--width", "100000",
                                                   "--height", "100000"], d, within=2, must=("--width",))


def pfm_values(path):
    with open(path, "rb") as f:
        data = f.read()
    parts = data.split(b"\n", 3)
    w, h = map(int, parts[1].split())
    scale = float(parts[2])
    fmt = "<" if scale < 0 else ">"
    return struct.unpack(fmt + "f" * (3 * w * h), parts[3][: 12 * w * h])


def expect_error_or_finite(family, name, scene, d):
    code, _, err, secs = run([raggio_bin, "render", scene, "-o", "out.pfm", "--quiet"], cwd=d)
    if code == 2 and err.decode().startswith("error:"):
        record(family, name, True, f"refused: {err.decode().strip()[:140]}")
    elif code == 0:
        vals = pfm_values(os.path.join(d, "out.pfm"))
        bad = sum(1 for v in vals if not math.isfinite(v) or v < 0)
        record(family, name, bad == 0, f"rendered, {bad} non-finite or negative values")
        os.remove(os.path.join(d, "out.pfm"))
    else:
        record(family, name, False, f"exit {code}: {err.decode('utf-8', 'replace').strip()[:140]}")


def family5(raggio, d):
    write(d, "nan.mtl", "newmtl a\nKd nan -1 1e400\n")
    write(d, "nan.obj", "mtllib nan.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n")
    write(d, "mtl-nan.toml", scene_with('type = "mesh"\nfile = "nan.obj"\n'))
    expect_error(5, "MTL Kd nan -1 1e400", [raggio, "check", "mtl-nan.toml"], d, within=2, must=("nan.mtl",))
    glass = SPHERE.replace('{ type = "matte", color = [0.5, 0.5, 0.5] }', '{ type = "dielectric", ior = 1e300 }')
    write(d, "ior.toml", scene_with(glass, '[integrator]\ntype = "whitted"\n'))
    expect_error_or_finite(5, "dielectric ior = 1e300", "ior.toml", d)
    tiny = SPHERE.replace('{ type = "matte", color = [0.5, 0.5, 0.5] }', '{ type = "dielectric", ior = 1e-300 }')
    write(d, "ior-tiny.toml", scene_with(tiny, '[integrator]\ntype = "whitted"\n'))
    expect_error_or_finite(5, "dielectric ior = 1e-300", "ior-tiny.toml", d)
    huge = SPHERE.replace("radius = 1", "radius = 1e300")
    write(d, "huge-sphere.toml", scene_with(huge))
    expect_error_or_finite(5, "sphere of radius 1e300", "huge-sphere.toml", d)
    bright = SPHERE.replace("color = [0.5, 0.5, 0.5]", "color = [1e300, 1e300, 1e300]")
    write(d, "bright.toml", scene_with(bright))
    expect_error_or_finite(5, "colour 1e300", "bright.toml", d)


def family6(raggio, d):
    write(d, "scene.png", scene_with(SPHERE))
    before = open(os.path.join(d, "scene.png"), "rb").read()
    code, _, err, _ = run([raggio, "render", "scene.png", "-o", "scene.png", "--quiet"], cwd=d)
    after = open(os.path.join(d, "scene.png"), "rb").read()
    record(6, "OUT is the scene", code == 2 and before == after, f"exit {code}, scene {'kept' if before == after else 'OVERWRITTEN'}")
    write(d, "ok.toml", scene_with(SPHERE))
    os.mkdir(os.path.join(d, "out"))
    expect_error(6, "OUT with a trailing slash", [raggio, "render", "ok.toml", "-o", "out/x.png/", "--quiet",
                                                  "--width", "3000", "--height", "2000", "--samples", "16"],
                 d, within=1)
    write(d, "tex.png", png_zeros(4, 4))
    write(d, "tex.toml", scene_with('type = "sphere"\ncenter = [0, 0, 0]\nradius = 1\n'
                                    'material = { type = "matte", color = { type = "image", file = "tex.png" } }\n'))
    before = open(os.path.join(d, "tex.png"), "rb").read()
    code, _, err, _ = run([raggio, "render", "tex.toml", "-o", "tex.png", "--quiet"], cwd=d)
    after = open(os.path.join(d, "tex.png"), "rb").read()
    record(6, "OUT is a texture the scene reads", code == 2 and before == after, f"exit {code}")
    # Signals at many moments of a render that writes a large file: nothing may be left.
    write(d, "sig.toml", scene_with(SPHERE))
    leftovers = 0
    for i in range(12):
        p = subprocess.Popen([raggio, "render", "sig.toml", "-o", "sig.exr", "--width", "4000", "--height", "3000",
                              "--quiet"], cwd=d, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(0.05 + 0.1 * i)
        p.send_signal(signal.SIGINT if i % 2 else signal.SIGTERM)
        p.wait()
        leftovers += len(stray(d))
        for f in stray(d):
            os.remove(os.path.join(d, f))
    record(6, "SIGINT/SIGTERM at 12 moments", leftovers == 0, f"{leftovers} stray temporary files")


def family7(raggio, d):
    write(d, "ok.toml", scene_with(SPHERE))
    code, _, err, _ = run([raggio, "check", "ok.toml"], cwd=d, stdout=None, shell_redirect="> /dev/full")
    record(7, "check > /dev/full", code == 1 and b"panicked" not in err, f"exit {code}")
    p = subprocess.run(["bash", "-c", f"'{raggio}' check ok.toml | head -c0; echo ${{PIPESTATUS[0]}} >&2"],
                       cwd=d, capture_output=True)
    status = p.stderr.decode().strip().splitlines()[-1]
    record(7, "check | head -c0", status == "0" and b"panicked" not in p.stderr, f"exit {status}, stderr {p.stderr[:80]!r}")
    code, _, _, _ = run([raggio, "render", "ok.toml", "-o", "o.png"], cwd=d, stderr=None, shell_redirect="2>/dev/full")
    record(7, "render 2>/dev/full", code in (0, 1), f"exit {code}")
    code, _, _, _ = run([raggio, "check", "missing.toml"], cwd=d, stderr=None, shell_redirect="2>/dev/full")
    record(7, "missing scene, 2>/dev/full", code == 2, f"exit {code}")


def main():
    global raggio_bin
    raggio_bin = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "target/release/raggio")
    if not os.access(raggio_bin, os.X_OK):
        sys.exit(f"probe: no raggio binary at {raggio_bin} (cargo build --release -p raggio-cli)")
    for fam in (family1, family2, family3, family4, family5, family6, family7):
        with tempfile.TemporaryDirectory(prefix="raggio-probe-") as d:
            fam(raggio_bin, d)
    failed = sum(1 for r in RESULTS if not r[2])
    print(f"probe: {len(RESULTS) - failed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


raggio_bin = None
if __name__ == "__main__":
    main()

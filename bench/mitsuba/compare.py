#!/usr/bin/env python3
"""Render one raggio scene with raggio and with Mitsuba 3, and compare the images.

    bash bench/setup.sh                       # once: bench/.venv with mitsuba 3.9.1
    cargo build --release -p raggio-cli       # the raggio being measured
    bench/mitsuba/compare.py scenes/seed/multiple-objects.toml --spp 16 \\
        --width 1920 --height 1080 --runs 3 --diff bench/out/diff.png

Both renderers get the same scene: the raggio file as it is (with raggio's --width,
--height and --samples for the overrides), and the Mitsuba scene scenes.py builds from
it (flat scenes as the `albedo` AOV, matte scenes with the `direct` integrator). Images
are compared in linear float, top row first; raggio's PFM is read bottom row first, as
the format stores it.

Printed: mean absolute difference, RMSE and relative RMSE (‖r − m‖₂ / ‖m‖₂ over all
pixels and channels), the fraction of pixels whose largest channel differs by more than
1/255 after clamping both to [0, 1], each image's per-channel means; then the same for
each renderer against itself with another seed (the noise floor: a cross difference no
larger than these is noise), and the largest difference over the pixels that neither
renderer changes by more than 1/255 when reseeded ("stable pixels": the systematic part).

Timings, medians over --runs alternating runs: raggio's own render time (its summary
line) and its whole process; Mitsuba's `mi.render` after a warm-up render (the first,
cold call compiles the kernels and is shown apart) and a whole fresh process (Python
start, import, scene load, render, EXR write; Dr.Jit's kernel cache on disk is warm by
then).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import resource
import statistics
import struct
import subprocess
import sys
import time
import zlib
from pathlib import Path

HERE = Path(__file__).resolve().parent
BENCH = HERE.parent
REPO = BENCH.parent
VENV_PY = BENCH / ".venv" / "bin" / "python"
DEFAULT_LLVM = "/usr/lib/x86_64-linux-gnu/libLLVM-19.so"


def _reexec_in_venv() -> None:
    """Run under bench/.venv's Python when started by another interpreter."""
    try:
        import mitsuba  # noqa: F401
        import numpy  # noqa: F401
    except ImportError:
        # (The venv's python is a symlink to the system's: compare prefixes, not paths.)
        if VENV_PY.exists() and Path(sys.prefix).resolve() != VENV_PY.parent.parent.resolve():
            os.execv(str(VENV_PY), [str(VENV_PY), __file__, *sys.argv[1:]])
        sys.exit("compare.py: mitsuba is not installed; run `bash bench/setup.sh` first")


def _llvm_env() -> None:
    # Must be set before drjit is imported.
    if "DRJIT_LIBLLVM_PATH" not in os.environ:
        rec = BENCH / ".venv" / "llvm-path"
        path = rec.read_text().strip() if rec.exists() else DEFAULT_LLVM
        if Path(path).exists():
            os.environ["DRJIT_LIBLLVM_PATH"] = path


if __name__ == "__main__":
    _llvm_env()
    _reexec_in_venv()

import numpy as np  # noqa: E402

sys.path.insert(0, str(HERE))
import scenes  # noqa: E402


def warn(msg: str) -> None:
    print(f"warning: {msg}", file=sys.stderr)


# ---------------------------------------------------------------------------------------
# Mitsuba


def set_variant(mi, want: str) -> str:
    import drjit as dr

    try:
        mi.set_variant(want)
        if want.startswith("llvm"):
            x = dr.arange(mi.Float, 4) * 2  # JIT-compiles a kernel: needs libLLVM
            if np.array(x).sum() != 12:
                raise RuntimeError("the LLVM backend computed nonsense")
        return want
    except Exception as e:  # noqa: BLE001
        warn(f"Mitsuba variant {want} unusable ({e}); falling back to scalar_rgb "
             f"(slow: timings are not representative)")
        mi.set_variant("scalar_rgb")
        return "scalar_rgb"


def mitsuba_render(mi, scene, spp: int, seed: int) -> np.ndarray:
    img = mi.render(scene, spp=spp, seed=seed)
    a = np.array(img, dtype=np.float32)
    return a[..., :3]


def write_exr(mi, path: Path, img: np.ndarray) -> None:
    mi.Bitmap(np.ascontiguousarray(img, dtype=np.float32),
              pixel_format=mi.Bitmap.PixelFormat.RGB).write(str(path))


# ---------------------------------------------------------------------------------------
# Images


def read_pfm(path: Path) -> np.ndarray:
    """A PFM as float32 (H, W, 3), top row first (the file stores the bottom row first;
    a negative scale means little-endian)."""
    data = path.read_bytes()
    tokens, pos = [], 0
    while len(tokens) < 4:  # "PF", width, height, scale; then one whitespace byte
        while data[pos:pos + 1].isspace():
            pos += 1
        end = pos
        while end < len(data) and not data[end:end + 1].isspace():
            end += 1
        tokens.append(data[pos:end].decode("ascii"))
        pos = end
    pos += 1
    kind, w, h, scale = tokens[0], int(tokens[1]), int(tokens[2]), float(tokens[3])
    if kind not in ("PF", "Pf"):
        raise ValueError(f"{path}: not a PFM ({kind!r})")
    ch = 3 if kind == "PF" else 1
    dtype = "<f4" if scale < 0 else ">f4"
    a = np.frombuffer(data, dtype=dtype, count=w * h * ch, offset=pos).reshape(h, w, ch)
    a = a[::-1].astype(np.float32)
    return np.repeat(a, 3, axis=2) if ch == 1 else a


def write_png(path: Path, rgb8: np.ndarray) -> None:
    """A minimal 8-bit RGB PNG writer (no dependency beyond zlib)."""
    h, w, _ = rgb8.shape
    raw = b"".join(b"\x00" + rgb8[y].tobytes() for y in range(h))

    def chunk(t: bytes, body: bytes) -> bytes:
        return struct.pack(">I", len(body)) + t + body + struct.pack(">I", zlib.crc32(t + body))

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b"")
    path.write_bytes(png)


def diff_png(path: Path, r: np.ndarray, m: np.ndarray, scale: float) -> None:
    """False colour: red where raggio is brighter, blue where Mitsuba is, saturating at
    a channel-mean difference of `scale`, over the Mitsuba image as dim grey."""
    d = (r - m).mean(axis=2)
    t = np.clip(d / scale, -1.0, 1.0)
    grey = 0.25 * np.clip(m.mean(axis=2), 0, 1)
    out = np.stack([grey + (1 - grey) * np.maximum(t, 0),
                    grey * (1 - np.abs(t)),
                    grey + (1 - grey) * np.maximum(-t, 0)], axis=2)
    write_png(path, (np.clip(out, 0, 1) * 255 + 0.5).astype(np.uint8))


def _grow(mask: np.ndarray) -> np.ndarray:
    """mask, or any of a pixel's 8 neighbours in it."""
    out = mask.copy()
    h, w = mask.shape
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            out[max(-dy, 0):h + min(-dy, 0), max(-dx, 0):w + min(-dx, 0)] |= \
                mask[max(dy, 0):h + min(dy, 0), max(dx, 0):w + min(dx, 0)]
    return out


def _local_range(img: np.ndarray) -> np.ndarray:
    """The largest channel's max − min over each pixel's 3×3 neighbourhood."""
    h, w, _ = img.shape
    p = np.pad(img, ((1, 1), (1, 1), (0, 0)), mode="edge")
    win = np.stack([p[dy:dy + h, dx:dx + w] for dy in range(3) for dx in range(3)])
    return (win.max(axis=0) - win.min(axis=0)).max(axis=2)


def stable_mask(m0, m1, r0, r1, edge: float = 0.05) -> np.ndarray:
    """Pixels away from edges: neither renderer changes them or their 8 neighbours by
    more than 1/255 when reseeded, and their 3×3 neighbourhood spans at most `edge` in
    both images (an edge pixel can keep its value under a reseed by chance; a step
    between colours shows in the neighbourhood)."""
    unstable = ((np.abs(m1 - m0).max(axis=2) > 1 / 255)
                | (np.abs(r1 - r0).max(axis=2) > 1 / 255))
    return ~_grow(unstable) & (_local_range(m0) <= edge) & (_local_range(r0) <= edge)


def metrics(a: np.ndarray, b: np.ndarray) -> dict:
    """a against b (b the reference for the relative figures)."""
    d = a.astype(np.float64) - b.astype(np.float64)
    ca, cb = np.clip(a, 0, 1), np.clip(b, 0, 1)
    over = np.abs(ca - cb).max(axis=2) > 1.0 / 255.0
    rms_b = float(np.sqrt(np.mean(b.astype(np.float64) ** 2)))
    rmse = float(np.sqrt(np.mean(d * d)))
    return {
        "mad": float(np.mean(np.abs(d))),
        "rmse": rmse,
        "rel_rmse": rmse / rms_b if rms_b > 0 else float("nan"),
        "frac_over_1_255": float(over.mean()),
        "max_abs": float(np.abs(d).max()),
    }


def fmt_metrics(name: str, m: dict) -> str:
    return (f"  {name:<26} MAD {m['mad']:.3e}  RMSE {m['rmse']:.3e}  relRMSE "
            f"{m['rel_rmse']:.3e}  >1/255 {100 * m['frac_over_1_255']:6.3f} %  "
            f"max {m['max_abs']:.3e}")


# ---------------------------------------------------------------------------------------
# raggio


def raggio_cmd(binary: Path, scene: Path, out: Path, a, seed: int) -> list[str]:
    cmd = [str(binary), "render", str(scene), "-o", str(out), "--seed", str(seed)]
    if a.width:
        cmd += ["--width", str(a.width)]
    if a.height:
        cmd += ["--height", str(a.height)]
    if a.spp:
        cmd += ["--samples", str(a.spp)]
    if a.threads is not None:
        cmd += ["--threads", str(a.threads)]
    return cmd


def timed_child(cmd: list[str]) -> tuple[subprocess.CompletedProcess, float, float]:
    """Runs cmd; its wall time and CPU time (user + system, all its threads)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return p, wall, cpu


def run_raggio(cmd: list[str]) -> tuple[float, float | None, float]:
    """raggio's process wall time, its own render time (summary line), its CPU time."""
    p, wall, cpu = timed_child(cmd)
    if p.returncode != 0:
        sys.exit(f"raggio failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr}")
    return wall, summary_times(p.stderr)[1], cpu


def summary_times(stderr: str) -> tuple[float | None, float | None]:
    """The load and render times of raggio's summary line (`… spp, loaded in L s,
    rendered in R s; rays: …`); a raggio from before the load time was reported
    (`… spp, R s; rays: …`) gives (None, R)."""
    m = re.search(r"loaded in ([0-9.]+) s, rendered in ([0-9.]+) s; rays", stderr)
    if m:
        return float(m.group(1)), float(m.group(2))
    m = re.search(r", ([0-9.]+) s; rays", stderr)
    return None, (float(m.group(1)) if m else None)


def cpu_pressure() -> float | None:
    """The share of the last 10 s in which some runnable task waited for a CPU (PSI)."""
    try:
        some = Path("/proc/pressure/cpu").read_text().split("\n")[0]
        return float(some.split()[1].split("=")[1])
    except (OSError, IndexError, ValueError):
        return None


def wait_idle(limit_s: float, below: float = 5.0) -> None:
    """Waits (at most limit_s) until the CPU pressure's 10-s average is below `below` %,
    or, without PSI, the 1-minute load average below 0.5."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < limit_s:
        p = cpu_pressure()
        if (p is not None and p < below) or (p is None and os.getloadavg()[0] < 0.5):
            return
        time.sleep(2)
    warn(f"machine still busy after {limit_s:g} s ({cpu_load()}): timings will be noisy")


def cpu_load() -> str:
    """The load average and, where the kernel has it, the CPU pressure (PSI): what else
    the machine was doing, since timings on a shared 2-core machine depend on it."""
    la = os.getloadavg()
    out = f"load average {la[0]:.2f} {la[1]:.2f} {la[2]:.2f}"
    try:
        some = Path("/proc/pressure/cpu").read_text().split("\n")[0]
        out += f", CPU pressure avg10 {some.split()[1].split('=')[1]} %"
    except (OSError, IndexError):
        pass
    return out


# ---------------------------------------------------------------------------------------


def build_scene(a):
    raggio_scene = Path(a.scene)
    if raggio_scene.suffix.lower() == ".nff":
        sc = scenes.read_nff(raggio_scene)
        sc.set_resolution(a.width, a.height)
        if a.spp:
            sc.samples = a.spp
        return sc, raggio_scene
    doc = scenes.load(a.scene)
    if a.strip_ambient:
        doc, n = scenes.strip_ambient(doc)
        if n:
            # raggio reads JSON with the same schema: give it the stripped scene too.
            raggio_scene = a.out_dir / (Path(a.scene).stem + "-no-ambient.json")
            raggio_scene.write_text(json.dumps(doc, indent=1))
            warn(f"removed {n} ambient light(s) from both renderers' scene "
                 f"(raggio renders {raggio_scene})")
    sc = scenes.parse(doc, Path(a.scene).parent)
    sc.set_resolution(a.width, a.height)
    if a.spp:
        sc.samples = a.spp
    return sc, raggio_scene


def mitsuba_only(a) -> None:
    """The child process timed as Mitsuba's 'whole process': load, render once, write."""
    import mitsuba as mi

    set_variant(mi, a.variant)
    sc, _ = build_scene(a)
    d, _ = scenes.to_mitsuba(sc, mi, two_sided=a.two_sided)
    img = mitsuba_render(mi, mi.load_dict(d), sc.samples, a.seed)
    write_exr(mi, Path(a.mitsuba_only), img)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scene", type=Path)
    ap.add_argument("--spp", type=int, help="samples per pixel (default: the scene's)")
    ap.add_argument("--width", type=int, help="as raggio's --width (keeps the window width)")
    ap.add_argument("--height", type=int, help="as raggio's --height")
    ap.add_argument("--runs", type=int, default=1, help="timed runs of each renderer, "
                    "alternating (default 1); medians are reported")
    ap.add_argument("--variant", default="llvm_ad_rgb", help="Mitsuba variant "
                    "(default llvm_ad_rgb, falling back to scalar_rgb)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--threads", type=int, help="raggio's --threads (default: all cores)")
    ap.add_argument("--strip-ambient", action="store_true",
                    help="remove ambient lights (no Mitsuba equivalent) for both renderers")
    ap.add_argument("--two-sided", action="store_true",
                    help="wrap Mitsuba's diffuse in twosided, like raggio's matte")
    ap.add_argument("--no-noise", action="store_true",
                    help="skip the reseeded renders that measure each renderer's noise")
    ap.add_argument("--no-centre", action="store_true",
                    help="skip the deterministic 1-spp pixel-centre comparison")
    ap.add_argument("--wait-idle", type=float, default=0, metavar="S",
                    help="before timing, wait up to S seconds for the machine to be idle "
                    "(CPU pressure below 5 %%)")
    ap.add_argument("--no-process", action="store_true",
                    help="skip timing Mitsuba as a whole fresh process")
    ap.add_argument("--diff", type=Path, help="write a false-colour difference PNG here")
    ap.add_argument("--diff-scale", type=float, default=0.1,
                    help="channel-mean difference at which the PNG saturates (0.1)")
    ap.add_argument("--raggio", type=Path, default=REPO / "target" / "release" / "raggio")
    ap.add_argument("--out-dir", type=Path, default=BENCH / "out",
                    help="where the images go (default bench/out)")
    ap.add_argument("--json", type=Path, help="also write the figures as JSON here")
    ap.add_argument("--mitsuba-only", metavar="EXR", help=argparse.SUPPRESS)
    a = ap.parse_args()
    a.out_dir.mkdir(parents=True, exist_ok=True)

    if a.mitsuba_only:
        mitsuba_only(a)
        return
    if not a.raggio.exists():
        sys.exit(f"no raggio binary at {a.raggio}: cargo build --release -p raggio-cli")

    # raggio validates the scene (scenes.py trusts it): fail before rendering anything.
    chk = subprocess.run([str(a.raggio), "check", str(a.scene)], capture_output=True, text=True)
    if chk.returncode != 0:
        sys.exit(chk.stderr.strip() or f"raggio check {a.scene} failed")

    import drjit as dr
    import mitsuba as mi

    variant = set_variant(mi, a.variant)
    sc, raggio_scene = build_scene(a)
    try:
        d, notes = scenes.to_mitsuba(sc, mi, two_sided=a.two_sided)
    except scenes.Unsupported as e:
        sys.exit(f"compare.py: {a.scene}: {e}")
    for n in notes:
        warn(n)
    stem = f"{Path(a.scene).stem}-{sc.width}x{sc.height}-{sc.samples}spp"
    r_out = a.out_dir / f"{stem}-raggio.pfm"
    m_out = a.out_dir / f"{stem}-mitsuba.exr"
    ww, wh = sc.window
    print(f"{a.scene}: {scenes.mode(sc)}, {sc.width}×{sc.height} px of {sc.pixel_size:g} "
          f"(window {ww:g} × {wh:g}), {sc.samples} spp; Mitsuba {mi.__version__} "
          f"{variant} ({dr.thread_count()} threads), sampler {d['sensor']['sampler']}")

    t0 = time.perf_counter()
    m_scene = mi.load_dict(d)
    t_load = time.perf_counter() - t0
    t0 = time.perf_counter()
    m_img = mitsuba_render(mi, m_scene, sc.samples, a.seed)  # warm-up: compiles kernels
    t_cold = time.perf_counter() - t0
    write_exr(mi, m_out, m_img)

    r_cmd = raggio_cmd(a.raggio, raggio_scene, r_out, a, a.seed)
    r_walls, r_renders, r_cpus, m_renders, m_cpus, m_procs = [], [], [], [], [], []
    if a.wait_idle:
        wait_idle(a.wait_idle)
    load_before = cpu_load()
    child = [sys.executable, __file__, str(a.scene), "--variant", variant, "--seed",
             str(a.seed), "--out-dir", str(a.out_dir),
             "--mitsuba-only", str(a.out_dir / f"{stem}-mitsuba-process.exr")]
    for flag, val in (("--width", a.width), ("--height", a.height), ("--spp", a.spp)):
        if val:
            child += [flag, str(val)]
    if a.strip_ambient:
        child.append("--strip-ambient")
    if a.two_sided:
        child.append("--two-sided")
    for _ in range(max(a.runs, 1)):
        w, r, c = run_raggio(r_cmd)
        r_walls.append(w)
        r_cpus.append(c)
        if r is not None:
            r_renders.append(r)
        c0, t0 = time.process_time(), time.perf_counter()
        mitsuba_render(mi, m_scene, sc.samples, a.seed)
        m_renders.append(time.perf_counter() - t0)
        m_cpus.append(time.process_time() - c0)  # all of this process's threads
        if not a.no_process:
            p, w, _ = timed_child(child)
            m_procs.append(w)
            if p.returncode != 0:
                warn(f"Mitsuba process failed: {p.stderr.strip()}")
                a.no_process = True

    r_img = read_pfm(r_out)
    if r_img.shape != m_img.shape:
        sys.exit(f"image sizes differ: raggio {r_img.shape[1]}×{r_img.shape[0]}, "
                 f"Mitsuba {m_img.shape[1]}×{m_img.shape[0]}")

    res = {"scene": str(a.scene), "mode": scenes.mode(sc), "width": sc.width,
           "height": sc.height, "spp": sc.samples, "variant": variant}
    res["raggio_vs_mitsuba"] = metrics(r_img, m_img)
    res["mean_raggio"] = r_img.reshape(-1, 3).mean(axis=0).tolist()
    res["mean_mitsuba"] = m_img.reshape(-1, 3).mean(axis=0).tolist()
    print("agreement (raggio − Mitsuba, Mitsuba the reference):")
    print(fmt_metrics("raggio vs Mitsuba", res["raggio_vs_mitsuba"]))
    if not a.no_noise:
        m_img2 = mitsuba_render(mi, m_scene, sc.samples, a.seed + 1)
        r2_out = a.out_dir / f"{stem}-raggio-seed{a.seed + 1}.pfm"
        run_raggio(raggio_cmd(a.raggio, raggio_scene, r2_out, a, a.seed + 1))
        r_img2 = read_pfm(r2_out)
        res["mitsuba_noise"] = metrics(m_img2, m_img)
        res["raggio_noise"] = metrics(r_img2, r_img)
        print(fmt_metrics(f"Mitsuba seed {a.seed + 1} vs {a.seed}", res["mitsuba_noise"]))
        print(fmt_metrics(f"raggio seed {a.seed + 1} vs {a.seed}", res["raggio_noise"]))
        stable = stable_mask(m_img, m_img2, r_img, r_img2)
        dd = np.abs(r_img.astype(np.float64) - m_img).max(axis=2)
        res["stable_fraction"] = float(stable.mean())
        res["stable_max_abs"] = float(dd[stable].max()) if stable.any() else float("nan")
        res["stable_mean_abs"] = float(dd[stable].mean()) if stable.any() else float("nan")
        res["stable_over_1_255"] = float((dd[stable] > 1 / 255).mean()) if stable.any() else 0.0
        dm = np.abs(m_img2.astype(np.float64) - m_img).max(axis=2)
        drr = np.abs(r_img2.astype(np.float64) - r_img).max(axis=2)
        any_ = stable.any()
        res["stable_noise_max_abs"] = {
            "mitsuba": float(dm[stable].max()) if any_ else float("nan"),
            "raggio": float(drr[stable].max()) if any_ else float("nan")}
        print(f"  stable pixels {100 * res['stable_fraction']:.2f} %: max |Δ| "
              f"{res['stable_max_abs']:.3e}, mean {res['stable_mean_abs']:.3e}, "
              f"{100 * res['stable_over_1_255']:.3f} % over 1/255 (reseeded there: "
              f"Mitsuba max {res['stable_noise_max_abs']['mitsuba']:.3e}, raggio max "
              f"{res['stable_noise_max_abs']['raggio']:.3e})")
    if not a.no_centre:
        # Both renderers at one sample per pixel are deterministic (the pixel centre):
        # the sharpest check of the conventions; what differs here is geometry or
        # precision at an edge, not noise.
        import copy as _copy

        sc1 = _copy.copy(sc)
        sc1.samples = 1
        d1, _ = scenes.to_mitsuba(sc1, mi, two_sided=a.two_sided)
        m1 = mitsuba_render(mi, mi.load_dict(d1), 1, a.seed)
        a1 = argparse.Namespace(**{**vars(a), "spp": 1})
        r1_out = a.out_dir / f"{stem}-raggio-centre.pfm"
        run_raggio(raggio_cmd(a.raggio, raggio_scene, r1_out, a1, a.seed))
        r1 = read_pfm(r1_out)
        write_exr(mi, a.out_dir / f"{stem}-mitsuba-centre.exr", m1)
        dd = np.abs(r1.astype(np.float64) - m1).max(axis=2)
        big = dd > 1 / 255
        den = np.maximum(np.abs(m1.astype(np.float64)), 1e-3).max(axis=2)
        res["centre"] = {"pixels_over_1_255": int(big.sum()),
                         "max_abs_rest": float(dd[~big].max()) if (~big).any() else 0.0,
                         "max_rel_rest": float((dd / den)[~big].max()) if (~big).any() else 0.0,
                         "over_at": [[int(y), int(x)] for y, x in np.argwhere(big)[:20]]}
        c = res["centre"]
        print(f"  pixel centres (1 spp)    {c['pixels_over_1_255']} pixel(s) differ by > 1/255"
              + (f" (first at row, col {c['over_at'][0]})" if c["over_at"] else "")
              + f"; elsewhere max |Δ| {c['max_abs_rest']:.3e}, max relative "
              f"{c['max_rel_rest']:.3e}")
    print("  per-channel means        raggio  " + " ".join(f"{x:.6f}" for x in res["mean_raggio"])
          + "   Mitsuba " + " ".join(f"{x:.6f}" for x in res["mean_mitsuba"]))

    med = statistics.median
    res["timing"] = {
        "runs": max(a.runs, 1),
        "raggio_render_s": r_renders, "raggio_process_s": r_walls,
        "mitsuba_render_s": m_renders, "mitsuba_process_s": m_procs,
        "raggio_process_cpu_s": r_cpus, "mitsuba_render_cpu_s": m_cpus,
        "mitsuba_cold_render_s": t_cold, "mitsuba_load_dict_s": t_load,
        "load_before": load_before, "load_after": cpu_load(),
    }
    print(f"timing (median of {max(a.runs, 1)}, alternating; 'render' excludes start-up "
          f"and image writing):")
    if r_renders:
        print(f"  raggio   render {med(r_renders):.3f} s   process {med(r_walls):.3f} s "
              f"(CPU {med(r_cpus):.3f} s)   [{', '.join(f'{x:.3f}' for x in r_renders)}]")
    else:
        print(f"  raggio   process {med(r_walls):.3f} s (CPU {med(r_cpus):.3f} s)")
    line = (f"  Mitsuba  render {med(m_renders):.3f} s (CPU {med(m_cpus):.3f} s)   "
            + (f"process {med(m_procs):.3f} s   " if m_procs else "")
            + f"[{', '.join(f'{x:.3f}' for x in m_renders)}]; cold first render "
            f"{t_cold:.3f} s, load_dict {t_load:.3f} s")
    print(line)
    print(f"  machine: before, {load_before}; after, {res['timing']['load_after']}")
    print(f"images: {r_out}, {m_out}")
    if a.diff:
        a.diff.parent.mkdir(parents=True, exist_ok=True)
        diff_png(a.diff, r_img, m_img, a.diff_scale)
        print(f"difference: {a.diff} (red: raggio brighter, blue: Mitsuba brighter, "
              f"saturating at {a.diff_scale:g})")
    if a.json:
        a.json.write_text(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()

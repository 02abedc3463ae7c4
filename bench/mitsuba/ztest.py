#!/usr/bin/env python3
"""raggio against a high-spp Mitsuba 3 reference, pixel by pixel, as Mitsuba's own render
tests do (mitsuba3 src/render/tests/test_renders.py: a per-pixel Z-test against stored
mean and variance images, Šidák-corrected for the number of pixels), with the variance of
both sides (a Welch t-test).

    bash bench/setup.sh && cargo build --release -p raggio-cli
    bench/mitsuba/ztest.py                      # every case of refs/CASES.tsv whose
                                                #   scene raggio loads, stored references
    bench/mitsuba/ztest.py gold sky             # some of them
    bench/mitsuba/ztest.py --scene scenes/cornell-box.toml --width 64 --height 64 \\
        --spp 64 --renders 16 --ref-spp 4096 --ref-renders 16   # a fresh reference

The test, per pixel and colour channel: raggio renders the scene `renders` times with
seeds 1 … renders at `spp` each; the mean of those images is m_r, their sample variance
divided by `renders` the variance of m_r (s_r², ν_r = renders − 1 degrees of freedom).
The reference is Mitsuba's mean m_M over `ref_renders` renders of `ref_spp` (seeds 0 …),
with the variance of that mean s_M² from the same spread (ν_M = ref_renders − 1). Then

    t = |m_r − m_M| / √(s_r² + s_M²),   ν = (s_r² + s_M²)² / (s_r⁴/ν_r + s_M⁴/ν_M)

(Welch–Satterthwaite), and p = P(|T_ν| ≥ t) = I_{ν/(ν+t²)}(ν/2, ½). A pixel agrees when
all three channels have p ≥ α_c, α_c = 1 − (1 − α)^(1/N) with α = 0.01 and N = 3 · the
pixel count (Šidák: under agreement, at most a 1 % chance that any channel of the image
fails). A scene passes when at least 99.5 % of its pixels agree (the issue's criterion;
it leaves room for the few pixels where the two renderers' geometry differs on an edge).

Guards: a few renders can all miss a rare bright path and report a variance near 0, so
s_r² is at least the reference's per-sample variance over raggio's sample count
(Mitsuba's own test uses only the reference's variance); where both variances are 0
(a pixel that is constant in both: background, or an emitter seen directly), the means
must agree to float32 rounding (relative 1e-5, absolute 1e-7).

Exit status: 0 when every case ends as its `expect` column says (cornell-bright, a light
5 % too bright, must fail), 1 otherwise.
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
REFS = HERE / "refs"
ALPHA = 0.01
MIN_AGREE = 0.995
REL_TOL, ABS_TOL = 1e-5, 1e-7

VENV_PY = HERE.parent / ".venv" / "bin" / "python"
if (__name__ == "__main__" and VENV_PY.exists()
        and Path(sys.prefix).resolve() != VENV_PY.parent.parent.resolve()):
    # Mitsuba and numpy live in bench/.venv (bash bench/setup.sh).
    os.execv(str(VENV_PY), [str(VENV_PY), __file__, *sys.argv[1:]])
sys.path.insert(0, str(HERE))
import compare  # noqa: E402

compare._llvm_env()  # before drjit is imported

import numpy as np  # noqa: E402


# ---------------------------------------------------------------------------------------
# The cases


@dataclass
class Case:
    name: str
    scene: Path
    width: int
    height: int
    ref: str
    ref_spp: int | None
    ref_renders: int | None
    spp: int
    renders: int
    expect: str
    needs: str


def cases(path: Path = REFS / "CASES.tsv") -> list[Case]:
    out, header = [], None
    for line in path.read_text().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        f = line.split("\t")
        if header is None:
            header = f
            continue
        r = dict(zip(header, f))
        opt = (lambda s: None if s == "-" else int(s))
        out.append(Case(r["name"], REPO / r["scene"], int(r["width"]), int(r["height"]),
                        r["ref"], opt(r["ref_spp"]), opt(r["ref_renders"]), int(r["spp"]),
                        int(r["renders"]), r["expect"], r["needs"]))
    return out


# ---------------------------------------------------------------------------------------
# PFM (colour, little-endian, top row first in memory; the file is bottom row first)


def write_pfm(path: Path, img: np.ndarray) -> None:
    h, w, _ = img.shape
    data = np.ascontiguousarray(img[::-1], dtype="<f4").tobytes()
    path.write_bytes(f"PF\n{w} {h}\n-1.0\n".encode() + data)


def read_pfm(path: Path) -> np.ndarray:
    return compare.read_pfm(path)


def ref_paths(name: str) -> tuple[Path, Path]:
    """The stored reference: the mean image and the per-sample variance image."""
    return REFS / f"{name}-mean.pfm", REFS / f"{name}-var.pfm"


# ---------------------------------------------------------------------------------------
# The statistics


def _betacf(a: float, b: float, x: float) -> float:
    # The continued fraction of the incomplete beta function (modified Lentz; Numerical
    # Recipes 3rd ed. §6.4).
    tiny, qab, qap, qam = 1e-300, a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 300):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        de = d * c
        h *= de
        if abs(de - 1.0) < 1e-15:
            break
    return h


def betainc(a: float, b: float, x: float) -> float:
    """The regularised incomplete beta function I_x(a, b)."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    lbt = (math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x)
           + b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(lbt) * _betacf(a, b, x) / a
    return 1.0 - math.exp(lbt) * _betacf(b, a, 1.0 - x) / b


def t_two_sided_p(t: float, nu: float) -> float:
    """P(|T| ≥ t) for Student's t with ν degrees of freedom."""
    if not math.isfinite(t):
        return 0.0
    return betainc(0.5 * nu, 0.5, nu / (nu + t * t))


@dataclass
class Verdict:
    agree: float  # fraction of pixels that agree
    failed: int
    pixels: int
    alpha_c: float
    worst_p: float
    mean_r: list
    mean_m: list

    @property
    def passed(self) -> bool:
        return self.agree >= MIN_AGREE

    def line(self) -> str:
        return (f"{100 * self.agree:.2f} % of {self.pixels} pixels agree ({self.failed} fail "
                f"at α_c = {self.alpha_c:.2e}; smallest p {self.worst_p:.2e}); image means "
                f"raggio {' '.join(f'{x:.5f}' for x in self.mean_r)}, Mitsuba "
                f"{' '.join(f'{x:.5f}' for x in self.mean_m)}")


def welch_test(r_imgs: list[np.ndarray], spp: int, ref_mean: np.ndarray,
               ref_var_sample: np.ndarray, ref_n: int, ref_renders: int) -> Verdict:
    """The per-pixel test of the module docstring. r_imgs: raggio's renders (spp each);
    ref_var_sample: the reference's per-sample variance, ref_n its total sample count."""
    k = len(r_imgs)
    stack = np.stack([x.astype(np.float64) for x in r_imgs])
    m_r = stack.mean(axis=0)
    rv = stack.var(axis=0, ddof=1) / k
    rv = np.maximum(rv, ref_var_sample / (k * spp))
    mv = ref_var_sample.astype(np.float64) / ref_n
    m_m = ref_mean.astype(np.float64)
    n = m_r.size
    alpha_c = 1.0 - (1.0 - ALPHA) ** (1.0 / n)
    nu_r, nu_m = k - 1, ref_renders - 1
    p = np.ones(m_r.shape)
    flat_p = p.reshape(-1)
    for i, (a, b, va, vb) in enumerate(zip(m_r.reshape(-1), m_m.reshape(-1),
                                           rv.reshape(-1), mv.reshape(-1))):
        d = abs(a - b)
        v = va + vb
        if v <= 0.0:
            flat_p[i] = 1.0 if d <= REL_TOL * max(abs(a), abs(b)) + ABS_TOL else 0.0
            continue
        nu = v * v / (va * va / nu_r + vb * vb / nu_m)
        flat_p[i] = t_two_sided_p(d / math.sqrt(v), nu)
    bad = (p < alpha_c).any(axis=2)
    return Verdict(float(1.0 - bad.mean()), int(bad.sum()), int(bad.size), alpha_c,
                   float(p.min()), m_r.reshape(-1, 3).mean(axis=0).tolist(),
                   m_m.reshape(-1, 3).mean(axis=0).tolist())


# ---------------------------------------------------------------------------------------
# Rendering


def raggio_renders(binary: Path, scene: Path, width: int, height: int, spp: int,
                   renders: int, tmp: Path) -> list[np.ndarray]:
    """raggio's renders of the scene, seeds 1 … renders."""
    out = []
    for seed in range(1, renders + 1):
        f = tmp / f"r{seed}.pfm"
        cmd = [str(binary), "render", str(scene), "-o", str(f), "--seed", str(seed),
               "--width", str(width), "--height", str(height), "--samples", str(spp)]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"raggio failed: {' '.join(cmd)}\n{p.stderr.strip()}")
        out.append(read_pfm(f))
    return out


def mitsuba_reference(scene: Path, width: int, height: int, spp: int, renders: int,
                      variant: str = "llvm_ad_rgb") -> tuple[np.ndarray, np.ndarray]:
    """Mitsuba's mean over `renders` renders of `spp` samples (seeds 0 …) and the
    per-sample variance estimated from their spread (spp × their sample variance)."""
    import mitsuba as mi
    import scenes

    compare.set_variant(mi, variant)
    sc = scenes.read(scene)
    sc.set_resolution(width, height)
    sc.samples = spp
    d, notes = scenes.to_mitsuba(sc, mi, two_sided=True)
    for n in notes:
        compare.warn(n)
    # Independent samples: the reference's spread then estimates the variance exactly
    # (any sampler gives the same mean under the box filter).
    d["sensor"]["sampler"] = {"type": "independent", "sample_count": spp}
    m_scene = mi.load_dict(d)
    imgs = np.stack([compare.mitsuba_render(mi, m_scene, spp, seed).astype(np.float64)
                     for seed in range(renders)])
    return imgs.mean(axis=0), spp * imgs.var(axis=0, ddof=1)


def raggio_loads(binary: Path, scene: Path) -> tuple[bool, str]:
    p = subprocess.run([str(binary), "check", str(scene)], capture_output=True, text=True)
    return p.returncode == 0, p.stderr.strip()


# ---------------------------------------------------------------------------------------


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("names", nargs="*", help="cases of refs/CASES.tsv (default: all)")
    ap.add_argument("--raggio", type=Path, default=REPO / "target" / "release" / "raggio")
    ap.add_argument("--scene", type=Path, help="compare this scene against a fresh Mitsuba "
                    "reference instead of the stored ones")
    ap.add_argument("--width", type=int, default=64)
    ap.add_argument("--height", type=int, default=64)
    ap.add_argument("--spp", type=int, help="raggio's spp per render (default: the case's; "
                    "16 with --scene)")
    ap.add_argument("--renders", type=int, help="raggio's renders (default: the case's; "
                    "16 with --scene)")
    ap.add_argument("--ref-spp", type=int, default=1024, help="with --scene (1024)")
    ap.add_argument("--ref-renders", type=int, default=16, help="with --scene (16)")
    ap.add_argument("--variant", default="llvm_ad_rgb")
    a = ap.parse_args()
    if not a.raggio.exists():
        sys.exit(f"no raggio binary at {a.raggio}: cargo build --release -p raggio-cli")

    with tempfile.TemporaryDirectory(prefix="ztest-") as tmp:
        tmp = Path(tmp)
        if a.scene:
            spp, k = a.spp or 16, a.renders or 16
            mean, var = mitsuba_reference(a.scene, a.width, a.height, a.ref_spp,
                                          a.ref_renders, a.variant)
            imgs = raggio_renders(a.raggio, a.scene, a.width, a.height, spp, k, tmp)
            v = welch_test(imgs, spp, mean, var, a.ref_spp * a.ref_renders, a.ref_renders)
            print(f"{a.scene} {a.width}×{a.height}: raggio {k} × {spp} spp, Mitsuba "
                  f"{a.ref_renders} × {a.ref_spp} spp: {'pass' if v.passed else 'FAIL'}: "
                  f"{v.line()}")
            sys.exit(0 if v.passed else 1)

        ok = True
        table = {c.name: c for c in cases()}
        for c in table.values():
            if a.names and c.name not in a.names:
                continue
            loads, err = raggio_loads(a.raggio, c.scene)
            if not loads:
                print(f"{c.name}: skipped: raggio does not load {c.scene.relative_to(REPO)} "
                      f"(needs {c.needs}): {err.splitlines()[-1] if err else ''}")
                if c.needs == "-":
                    ok = False
                continue
            ref = table[c.ref]
            mean_f, var_f = ref_paths(ref.name)
            spp, k = a.spp or c.spp, a.renders or c.renders
            imgs = raggio_renders(a.raggio, c.scene, c.width, c.height, spp, k, tmp)
            v = welch_test(imgs, spp, read_pfm(mean_f), read_pfm(var_f),
                           ref.ref_spp * ref.ref_renders, ref.ref_renders)
            outcome = "pass" if v.passed else "fail"
            good = outcome == c.expect
            ok &= good
            print(f"{c.name}: {outcome} (expected {c.expect}{'' if good else ': WRONG'}): "
                  f"{v.line()}")
        sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()

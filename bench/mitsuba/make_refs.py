#!/usr/bin/env python3
"""Regenerates the stored Mitsuba references of bench/mitsuba/refs/ (see ztest.py).

    bash bench/setup.sh
    bench/mitsuba/make_refs.py                  # every case that has its own reference
    bench/mitsuba/make_refs.py gold sky         # some of them

For each case of refs/CASES.tsv whose `ref` is itself: Mitsuba 3.9.1 `llvm_ad_rgb`
renders the scene (mapped by scenes.py, diffuse surfaces two-sided as raggio's matte) at
the case's width × height `ref_renders` times, with seeds 0 … ref_renders − 1 and
`ref_spp` independent samples each, and writes NAME-mean.pfm (their mean) and
NAME-var.pfm (the per-sample variance, ref_spp × the sample variance of the renders'
means). The variance of the stored mean is NAME-var / (ref_spp · ref_renders). Mitsuba
alone: raggio need not load the scene (the references of scenes that need unmerged
features can be made before they merge).
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
VENV_PY = HERE.parent / ".venv" / "bin" / "python"
if (VENV_PY.exists()
        and Path(sys.prefix).resolve() != VENV_PY.parent.parent.resolve()):
    os.execv(str(VENV_PY), [str(VENV_PY), __file__, *sys.argv[1:]])
sys.path.insert(0, str(HERE))
import ztest  # noqa: E402  (sets DRJIT_LIBLLVM_PATH before Mitsuba is imported)


def main() -> None:
    names = sys.argv[1:]
    for c in ztest.cases():
        if c.ref != c.name or (names and c.name not in names):
            continue
        t0 = time.perf_counter()
        mean, var = ztest.mitsuba_reference(c.scene, c.width, c.height, c.ref_spp,
                                            c.ref_renders)
        mean_f, var_f = ztest.ref_paths(c.name)
        ztest.write_pfm(mean_f, mean.astype("float32"))
        ztest.write_pfm(var_f, var.astype("float32"))
        print(f"{c.name}: {c.width}×{c.height}, {c.ref_renders} × {c.ref_spp} spp in "
              f"{time.perf_counter() - t0:.1f} s; image mean "
              f"{' '.join(f'{x:.5f}' for x in mean.reshape(-1, 3).mean(axis=0))} -> "
              f"{mean_f.name}, {var_f.name}")


if __name__ == "__main__":
    main()

"""Embree (embreex 4.4.0.post1) on the mesh and rays that `cargo run --release -p raggio
--example mesh_rays -- --dump DIR` writes: the 1.3M-triangle icosphere, 2M coherent and
2M random rays. Prints build time and Mrays/s per wall second, per process-CPU second
and per this thread's CPU second (equal to the process figure when `run` is
single-threaded), medians of ROUNDS.

    /tmp/embree-venv/bin/python bench/embree_rays.py DIR [ROUNDS]
"""
import os
import sys
import time

import numpy as np
from embreex import rtcore_scene
from embreex.mesh_construction import TriangleMesh

d = sys.argv[1] if len(sys.argv) > 1 else "/tmp/mesh-rays"
rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 3
v = np.fromfile(os.path.join(d, "vertices.f32"), dtype=np.float32).reshape(-1, 3)
f = np.fromfile(os.path.join(d, "indices.u32"), dtype=np.uint32).reshape(-1, 3)
sets = {}
for name in ("coherent", "random"):
    r = np.fromfile(os.path.join(d, name + ".f32"), dtype=np.float32).reshape(-1, 6)
    sets[name] = (np.ascontiguousarray(r[:, :3]), np.ascontiguousarray(r[:, 3:]))

def med(x):
    return sorted(x)[len(x) // 2]

res = {k: [] for k in ("build", "coherent", "random")}
hits = {}
for _ in range(rounds):
    t, c = time.perf_counter(), time.process_time()
    scene = rtcore_scene.EmbreeScene()
    TriangleMesh(scene, v, f.astype(np.int32))
    # Embree builds lazily on the first query: time build + a one-ray query.
    scene.run(sets["random"][0][:1], sets["random"][1][:1])
    res["build"].append((time.perf_counter() - t, time.process_time() - c, 0.0))
    for name, (o, dirs) in sets.items():
        t, c, th = time.perf_counter(), time.process_time(), time.thread_time()
        prim = scene.run(o, dirs)
        res[name].append((time.perf_counter() - t, time.process_time() - c, time.thread_time() - th))
        hits[name] = int((prim >= 0).sum())
print("embree build ms (wall / process CPU): %.0f / %.0f" % (med([x[0] for x in res["build"]]) * 1e3, med([x[1] for x in res["build"]]) * 1e3))
for name in ("coherent", "random"):
    n = len(sets[name][0])
    w = med([x[0] for x in res[name]])
    p = med([x[1] for x in res[name]])
    th = med([x[2] for x in res[name]])
    print("embree %s: %.2f Mrays/s wall, %.2f per process-CPU s, %.2f per thread-CPU s; hits %d" % (name, n / w * 1e-6, n / p * 1e-6, n / th * 1e-6, hits[name]))
print("load average:", open("/proc/loadavg").read().strip())

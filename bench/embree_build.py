"""Embree's (embreex) build time on the mesh that `cargo run --release -p raggio --example
mesh_load -- --build 8 --dump DIR` writes (vertices `f32×3`, indices `u32×3`, little
endian). Embree builds lazily on the first query, so a one-ray query is timed with the
build, as bench/embree_rays.py does. Prints the median wall and process-CPU times of
ROUNDS builds.

    python bench/embree_build.py DIR [ROUNDS]
"""
import os
import sys
import time

import numpy as np
from embreex import rtcore_scene
from embreex.mesh_construction import TriangleMesh

d = sys.argv[1]
rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
v = np.fromfile(os.path.join(d, "vertices.f32"), dtype=np.float32).reshape(-1, 3)
f = np.fromfile(os.path.join(d, "indices.u32"), dtype=np.uint32).reshape(-1, 3).astype(np.int32)
o = np.array([[0.0, 0.0, 3.0]], dtype=np.float32)
dr = np.array([[0.0, 0.0, -1.0]], dtype=np.float32)
wall, cpu = [], []
for _ in range(rounds):
    t, c = time.perf_counter(), time.process_time()
    scene = rtcore_scene.EmbreeScene()
    TriangleMesh(scene, v, f)
    scene.run(o, dr)
    wall.append(time.perf_counter() - t)
    cpu.append(time.process_time() - c)
    del scene
med = lambda x: sorted(x)[len(x) // 2]
print("embree build of %d triangles: median %.3f s wall, %.3f s process CPU, of %d; all %s"
      % (len(f), med(wall), med(cpu), rounds, [round(x * 1e3) for x in wall]))
print("load average:", open("/proc/loadavg").read().strip())

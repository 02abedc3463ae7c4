"""Loading and rendering scenes in a loop does not grow the resident memory."""

import os

import numpy as np

import raggio


def rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def small_scene(i: int) -> dict:
    return {
        "image": {"width": 16, "height": 16, "pixel_size": 0.25, "samples": 2},
        "camera": {"type": "pinhole", "eye": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40},
        "materials": {"m": {"type": "matte", "color": [0.8, 0.5, 0.2], "ka": 0.2, "kd": 0.8}},
        "lights": [{"type": "point", "position": [2, 3, 4], "intensity": 20.0, "shadows": True}],
        "objects": [
            {"type": "sphere", "center": [0, 0, 0], "radius": 1 + (i % 7) * 0.01, "material": "m"},
            {"type": "mesh", "material": "m",
             "vertices": np.array([[-2, -1, -2], [2, -1, -2], [0, -1, 2]], dtype=np.float64),
             "faces": np.array([[0, 1, 2]])},
        ],
    }


def test_a_thousand_scenes_in_a_loop_keep_memory_flat(tmp_path):
    toml = tmp_path / "s.toml"
    toml.write_text(
        '[image]\nwidth = 16\nheight = 16\n[[objects]]\ntype = "sphere"\ncenter = [0, 0, 0]\n'
        'radius = 5\nmaterial = { type = "flat", color = [1, 1, 1] }\n'
    )

    def once(i):
        a = raggio.render(raggio.load_dict(small_scene(i)), threads=2)
        b = raggio.render(raggio.load_file(toml))
        assert a.shape == (16, 16, 3) and b.shape == (16, 16, 3)

    # Warm up: the allocator's arenas, numpy's caches, the thread pools' first stacks.
    for i in range(100):
        once(i)
    before = rss_bytes()
    for i in range(1000):
        once(i)
    growth = rss_bytes() - before
    print(f"\nRESULT memory_growth_1000_scenes_bytes={growth} ({growth / 2**20:.2f} MiB)")
    assert growth < 4 * 2**20, growth

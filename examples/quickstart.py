"""raggio for Python in one page: load a scene file, build one as a dict with a numpy
mesh, render both, write images. Run from any directory (the test suite runs it):

    python examples/quickstart.py
"""

import pathlib

import numpy as np

import raggio

ROOT = pathlib.Path(__file__).resolve().parents[1]

# 1. A scene file, rendered as the command renders it: a float32 (H, W, 3) array.
scene = raggio.load_file(ROOT / "scenes/seed/multiple-objects-lit.toml")
print(scene.summary())
image = raggio.render(scene, spp=4, seed=1, width=100)
print("multiple-objects-lit:", image.shape, image.dtype, "mean", float(image.mean()))

# 2. The same schema as a dict, with a mesh from numpy arrays: a pyramid.
vertices = np.array([[-1, 0, -1], [1, 0, -1], [1, 0, 1], [-1, 0, 1], [0, 1.4, 0]], dtype=np.float32)
faces = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4], [0, 2, 1], [0, 3, 2]])
pyramid = raggio.load_dict({
    "image": {"width": 160, "height": 120, "pixel_size": 0.025, "samples": 4},
    "camera": {"type": "pinhole", "eye": [2.5, 2.0, 4.0], "look_at": [0, 0.5, 0], "fov": 40},
    "materials": {
        "gold": {"type": "phong", "color": [1.0, 0.75, 0.3], "ka": 0.2, "kd": 0.6, "ks": 0.4, "exp": 30},
        "floor": {"type": "matte", "color": [0.6, 0.6, 0.65], "ka": 0.2, "kd": 0.8},
    },
    "lights": [
        {"type": "ambient", "intensity": 0.3},
        {"type": "point", "position": [4, 6, 5], "intensity": 60.0, "shadows": True},
    ],
    "objects": [
        {"type": "mesh", "vertices": vertices, "faces": faces, "smooth": False, "material": "gold"},
        {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor"},
    ],
})
image, layers = raggio.render(pyramid, aovs=["albedo", "depth"], progress=True)
print("pyramid:", image.shape, {k: v.shape for k, v in layers.items()})

# 3. Files, with the command's encoders: an sRGB PNG and a linear EXR.
raggio.write_image("quickstart.png", image)
raggio.write_image("quickstart.exr", image)

# 4. Errors name the key, as `raggio check` does.
try:
    raggio.load_dict({"image": {"width": 4, "height": 4, "samples": 0}})
except raggio.SceneError as e:
    print("SceneError:", e, "| key:", e.key)

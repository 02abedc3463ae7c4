"""raggio scene files → Mitsuba 3 scene dictionaries.

Reads the subset of raggio's scene format (docs: crates/raggio/src/scene/load/) that the
seed scenes use, with raggio's defaults, and builds the equivalent Mitsuba scene:

  raggio                               Mitsuba 3
  ------------------------------------ ---------------------------------------------------
  orthographic camera eye/look_at/up   `orthographic` sensor, to_world = look_at(eye,
  window W·s × H·s                       look_at, up) · scale(W·s/2, W·s/2, 1)  (*)
  box filter, mean of the samples      `hdrfilm`, rfilter `box`, rgb, float32
  1 sample: the pixel centre           `stratified`, sample_count 1, jitter false
  jittered n×n                         `stratified`, sample_count n², jitter true
  regular n×n                          `stratified`, sample_count n², jitter false
  random / non-square counts           `independent`
  sphere center/radius                 `sphere` center/radius
  plane point/normal                   `rectangle` scaled far beyond the scene, its +z
                                         turned to the normal (Mitsuba has no plane)
  mesh file (PLY, no transform)        `ply` filename, face_normals unless the file has
                                         vertex normals (raggio shades flat without them)
  flat colour (all materials flat)     integrator `aov` "albedo", `diffuse` reflectance =
                                         colour: the albedo image is the flat colour
  matte kd·cd (no ambient light)       `diffuse` reflectance = kd·cd, integrator `direct`
                                         (emitter_samples 1, bsdf_samples 0)
  point light, inverse-square          `point` position, intensity = colour·intensity
  directional light                    `directional` direction, irradiance =
                                         colour·intensity

(*) Mitsuba's orthographic sensor (src/sensors/orthographic.cpp with
    `orthographic_projection` in include/mitsuba/render/sensor.h) maps the film to
    x ∈ [-1, 1], y ∈ [-1/aspect, 1/aspect] of camera space, aspect = width/height,
    film column 0 at x = +1 and row 0 at y = +1/aspect; `look_at`'s camera +x is
    up × dir, the viewer's left, and +y is up. So a uniform scale of W·s/2 makes the film
    exactly raggio's window, with the same left/right and top/bottom.

What has no Mitsuba equivalent is refused with `Unsupported` (ambient light with ka > 0,
a non-black background, flat and matte materials in one scene, falloff = "none"), and
`strip_ambient` removes ambient lights from the raggio scene itself so that both
renderers can be given the same scene.
"""

from __future__ import annotations

import copy
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

EPSILON = 1e-6  # raggio's default `epsilon`


class Unsupported(Exception):
    """A scene feature that has no exact Mitsuba equivalent."""


# ---------------------------------------------------------------------------------------
# Reading raggio scenes (the keys the loader accepts, with its defaults)


def load(path: str | Path) -> dict:
    """The raw scene document: TOML, or JSON by the `.json` extension, as raggio does."""
    path = Path(path)
    if path.suffix.lower() == ".json":
        import json

        return json.loads(path.read_text())
    with open(path, "rb") as f:
        return tomllib.load(f)


def strip_ambient(doc: dict) -> tuple[dict, int]:
    """A copy of the document without ambient lights, and how many were removed."""
    doc = copy.deepcopy(doc)
    lights = doc.get("lights", [])
    kept = [l for l in lights if l.get("type") != "ambient"]
    if "lights" in doc:
        doc["lights"] = kept
    return doc, len(lights) - len(kept)


def _vec(v, default=None):
    if v is None:
        return default
    return [float(x) for x in v]


def _norm(v):
    n = math.sqrt(sum(x * x for x in v))
    if not (n > 0 and math.isfinite(n)):
        raise ValueError(f"zero or non-finite vector {v}")
    return [x / n for x in v]


def _round_half_away(x: float) -> int:
    # Rust's f64::round (Python's round() is round-half-even).
    return int(math.floor(x + 0.5)) if x >= 0 else -int(math.floor(-x + 0.5))


@dataclass
class Material:
    kind: str  # "flat" | "matte"
    color: list
    ka: float = 0.0
    kd: float = 1.0


@dataclass
class Scene:
    width: int
    height: int
    pixel_size: float
    samples: int
    sampler: str
    eye: list
    look_at: list
    up: list
    background: list
    epsilon: float
    ambient: list
    objects: list = field(default_factory=list)  # dicts with a Material in "material"
    lights: list = field(default_factory=list)
    materials: list = field(default_factory=list)

    @property
    def window(self) -> tuple[float, float]:
        return self.width * self.pixel_size, self.height * self.pixel_size

    def set_resolution(self, width: int | None, height: int | None) -> None:
        """raggio's `--width/--height` (Scene::set_resolution): keep the window's width
        and rescale the pixel size; the height follows the window's aspect unless given;
        with only a height, keep the window's height."""
        ww, wh = self.window
        if width is None and height is None:
            return
        if width is not None:
            s = ww / max(width, 1)
            h = height if height is not None else max(_round_half_away(wh / s), 1)
            w = width
        else:
            s = wh / max(height, 1)
            w = max(_round_half_away(ww / s), 1)
            h = height
        self.width, self.height, self.pixel_size = w, h, s

    def extent(self) -> float:
        """A length beyond which nothing of the scene or its view lies (for the size of
        the rectangles that stand in for planes, and the far clip)."""
        pts = [self.eye, self.look_at]
        r = math.hypot(*self.window)
        for o in self.objects:
            if o["type"] == "sphere":
                pts.append(o["center"])
                r = max(r, o["radius"])
            elif o["type"] == "mesh":
                pts += o["bounds"]
            else:
                pts.append(o["point"])
        for l in self.lights:
            if l["type"] == "point":
                pts.append(l["position"])
        far = max(max(abs(c) for c in p) for p in pts)
        return 2.0 * (far + r) + 1.0


def _material(m: dict) -> Material:
    kind = m["type"]
    if kind == "flat":
        return Material("flat", _vec(m["color"]))
    if kind == "matte":
        return Material(
            "matte", _vec(m["color"]), float(m.get("ka", 0.0)), float(m.get("kd", 1.0))
        )
    raise Unsupported(f"material type {kind!r}")


def ply_info(path: Path) -> tuple[list, bool]:
    """A PLY mesh's bounding box corners and whether it has vertex normals (for the
    scene's extent and Mitsuba's `face_normals`). Reads binary little-endian files whose
    first element is `vertex` with scalar properties only (what the benchmark writes);
    other layouts are refused with `Unsupported`."""
    import numpy as np

    data = path.read_bytes()
    end = data.find(b"end_header\n")
    if not data.startswith(b"ply") or end < 0:
        raise Unsupported(f"{path}: not a PLY file")
    header = data[:end].decode("ascii", "replace").splitlines()
    if "format binary_little_endian 1.0" not in header:
        raise Unsupported(f"{path}: only binary little-endian PLY is mapped to Mitsuba here")
    types = {"char": "i1", "uchar": "u1", "short": "<i2", "ushort": "<u2", "int": "<i4",
             "uint": "<u4", "float": "<f4", "double": "<f8", "int8": "i1", "uint8": "u1",
             "int16": "<i2", "uint16": "<u2", "int32": "<i4", "uint32": "<u4",
             "float32": "<f4", "float64": "<f8"}
    count, props, element = 0, [], None
    for line in header:
        w = line.split()
        if w[:1] == ["element"]:
            if element is None and w[1] != "vertex":
                raise Unsupported(f"{path}: the vertex element must come first")
            element = w[1]
            if element == "vertex":
                count = int(w[2])
        elif w[:1] == ["property"] and element == "vertex":
            if w[1] == "list":
                raise Unsupported(f"{path}: list property in the vertex element")
            props.append((w[2], types[w[1]]))
    names = [n for n, _ in props]
    if not {"x", "y", "z"} <= set(names):
        raise Unsupported(f"{path}: vertices without x, y, z")
    v = np.frombuffer(data, dtype=np.dtype(props), count=count, offset=end + len("end_header\n"))
    xyz = np.stack([v["x"], v["y"], v["z"]], axis=1).astype(np.float64)
    return [xyz.min(axis=0).tolist(), xyz.max(axis=0).tolist()], {"nx", "ny", "nz"} <= set(names)


def parse(doc: dict, base: Path | None = None) -> Scene:
    """A raggio scene document (as loaded by `load`) with raggio's defaults filled in.
    `base` is the directory that relative mesh file names are read from (the scene
    file's, as raggio does)."""
    img = doc["image"]
    cam = doc.get("camera", {})
    if cam.get("type", "orthographic") != "orthographic":
        raise Unsupported(f"camera type {cam.get('type')!r}")
    named = {k: _material(v) for k, v in doc.get("materials", {}).items()}
    sc = Scene(
        width=int(img["width"]),
        height=int(img["height"]),
        pixel_size=float(img.get("pixel_size", 1.0)),
        samples=int(img.get("samples", 1)),
        sampler=img.get("sampler", "jittered"),
        eye=_vec(cam.get("eye"), [0.0, 0.0, 100.0]),
        look_at=_vec(cam.get("look_at"), [0.0, 0.0, 0.0]),
        up=_vec(cam.get("up"), [0.0, 1.0, 0.0]),
        background=_vec(doc.get("background"), [0.0, 0.0, 0.0]),
        epsilon=float(doc.get("epsilon", EPSILON)),
        ambient=[0.0, 0.0, 0.0],
    )
    for l in doc.get("lights", []):
        color = _vec(l.get("color"), [1.0, 1.0, 1.0])
        k = float(l.get("intensity", 1.0))
        t = l["type"]
        if t == "ambient":
            sc.ambient = [a + c * k for a, c in zip(sc.ambient, color)]
        elif t == "point":
            sc.lights.append(
                dict(
                    type="point",
                    position=_vec(l["position"]),
                    radiance=[c * k for c in color],
                    falloff=l.get("falloff", "inverse_square"),
                    shadows=bool(l.get("shadows", True)),
                )
            )
        elif t == "directional":
            sc.lights.append(
                dict(
                    type="directional",
                    direction=_norm(_vec(l["direction"])),
                    irradiance=[c * k for c in color],
                    shadows=bool(l.get("shadows", True)),
                )
            )
        else:
            raise Unsupported(f"light type {t!r}")
    for o in doc["objects"]:
        m = o["material"]
        mat = named[m] if isinstance(m, str) else _material(m)
        t = o["type"]
        if t == "sphere":
            obj = dict(type="sphere", center=_vec(o["center"]), radius=float(o["radius"]))
        elif t == "plane":
            obj = dict(type="plane", point=_vec(o["point"]), normal=_norm(_vec(o["normal"])))
        elif t == "mesh":
            extra = set(o) - {"type", "file", "material"}
            if extra:
                raise Unsupported(f"mesh keys {sorted(extra)} (only file and material)")
            f = Path(o["file"])
            f = f if f.is_absolute() or base is None else Path(base) / f
            bounds, normals = ply_info(f)
            obj = dict(type="mesh", file=str(f.resolve()), bounds=bounds, normals=normals)
        else:
            raise Unsupported(f"object type {t!r}")
        obj["material"] = mat
        sc.objects.append(obj)
        if mat not in sc.materials:
            sc.materials.append(mat)
    return sc


def mode(sc: Scene) -> str:
    """"flat" when every material is flat (compared as Mitsuba's albedo AOV), "lit" when
    every material is matte (compared with Mitsuba's direct-lighting integrator)."""
    kinds = {m.kind for m in sc.materials}
    if kinds == {"flat"}:
        return "flat"
    if kinds == {"matte"}:
        return "lit"
    raise Unsupported("flat and matte materials in one scene (no single Mitsuba integrator)")


# ---------------------------------------------------------------------------------------
# Building the Mitsuba dictionary


def _perpendicular(n):
    # Any unit vector perpendicular to n (for the `up` of a look_at).
    a = [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0]
    c = [n[1] * a[2] - n[2] * a[1], n[2] * a[0] - n[0] * a[2], n[0] * a[1] - n[1] * a[0]]
    return _norm(c)


def sampler_dict(sc: Scene) -> tuple[dict, str | None]:
    """The Mitsuba sampler closest to raggio's pattern, and a note when not exact."""
    n = sc.samples
    if n == 1:
        # raggio: one sample is the pixel centre, whatever the pattern.
        return {"type": "stratified", "sample_count": 1, "jitter": False}, None
    root = math.isqrt(n)
    square = root * root == n
    if sc.sampler in ("jittered", "regular") and square:
        return {"type": "stratified", "sample_count": n, "jitter": sc.sampler == "jittered"}, None
    note = None
    if sc.sampler != "random":
        note = (f"{n} spp is not a square: Mitsuba's stratified sampler would round it, so "
                f"Mitsuba uses `independent` samples where raggio uses a "
                f"{sc.sampler} grid")
    return {"type": "independent", "sample_count": n}, note


def to_mitsuba(sc: Scene, mi, *, two_sided: bool = False) -> tuple[dict, list[str]]:
    """The Mitsuba scene dictionary for `sc` (Mitsuba's variant must be set), and notes.

    `two_sided` wraps every `diffuse` in `twosided`, as raggio's matte is two-sided; the
    seed scenes are seen from the front, so it should make no difference (compare.py's
    --two-sided checks that).
    """
    T = mi.ScalarTransform4f
    notes: list[str] = []
    m = mode(sc)
    if any(abs(c) > 0 for c in sc.background):
        raise Unsupported(f"background {sc.background} (Mitsuba's misses are black here)")
    if m == "lit" and any(c > 0 for c in sc.ambient) and any(x.ka > 0 for x in sc.materials):
        raise Unsupported("ambient light with ka > 0 has no Mitsuba equivalent "
                          "(use --strip-ambient, or a scene without ambient light)")
    for l in sc.lights:
        if l["type"] == "point" and l["falloff"] != "inverse_square":
            raise Unsupported('point light with falloff = "none"')
        if m == "lit" and not l["shadows"]:
            raise Unsupported("a light with shadows = false (Mitsuba always tests visibility)")

    extent = sc.extent()
    ww, _ = sc.window
    half = ww / 2.0
    sampler, note = sampler_dict(sc)
    if note:
        notes.append(note)
    d: dict = {
        "type": "scene",
        "sensor": {
            "type": "orthographic",
            "near_clip": sc.epsilon,
            "far_clip": 4.0 * extent,
            "to_world": T().look_at(origin=sc.eye, target=sc.look_at, up=sc.up)
            @ T().scale([half, half, 1.0]),
            "film": {
                "type": "hdrfilm",
                "width": sc.width,
                "height": sc.height,
                "rfilter": {"type": "box"},
                "pixel_format": "rgb",
                "component_format": "float32",
            },
            "sampler": sampler,
        },
    }
    if m == "flat":
        d["integrator"] = {"type": "aov", "aovs": "albedo:albedo"}
    else:
        d["integrator"] = {"type": "direct", "emitter_samples": 1, "bsdf_samples": 0}

    def bsdf(mat: Material) -> dict:
        k = 1.0 if mat.kind == "flat" else mat.kd
        rgb = [k * c for c in mat.color]
        if max(rgb) > 1.0:
            notes.append(f"reflectance {rgb} > 1: Mitsuba's diffuse clamps it to 1")
        b = {"type": "diffuse", "reflectance": {"type": "rgb", "value": rgb}}
        return {"type": "twosided", "bsdf": b} if two_sided else b

    # Big enough to cover all the plane that is seen or shadows anything; no bigger, as
    # Mitsuba intersects it in float32 in the rectangle's own frame and the error grows
    # with its size (1000 × this gave shadow acne over half the plane).
    plane_half = extent
    for i, o in enumerate(sc.objects):
        key = f"obj{i:03d}_{o['type']}"
        if o["type"] == "sphere":
            d[key] = {"type": "sphere", "center": o["center"], "radius": o["radius"],
                      "bsdf": bsdf(o["material"])}
        elif o["type"] == "mesh":
            d[key] = {"type": "ply", "filename": o["file"], "face_normals": not o["normals"],
                      "bsdf": bsdf(o["material"])}
        else:
            p, n = o["point"], o["normal"]
            to_world = T().look_at(origin=p, target=[a + b for a, b in zip(p, n)],
                                   up=_perpendicular(n)) @ T().scale([plane_half, plane_half, 1.0])
            d[key] = {"type": "rectangle", "to_world": to_world, "bsdf": bsdf(o["material"])}
    if m == "lit":
        for i, l in enumerate(sc.lights):
            key = f"light{i:03d}_{l['type']}"
            if l["type"] == "point":
                d[key] = {"type": "point", "position": l["position"],
                          "intensity": {"type": "rgb", "value": l["radiance"]}}
            else:
                d[key] = {"type": "directional", "direction": l["direction"],
                          "irradiance": {"type": "rgb", "value": l["irradiance"]}}
    elif sc.lights:
        notes.append("flat materials ignore the scene's lights (on both sides)")
    return d, notes


if __name__ == "__main__":  # a quick look: python scenes.py SCENE.toml
    import sys

    s = parse(load(sys.argv[1]), Path(sys.argv[1]).parent)
    print(s)
    print("mode:", mode(s), "window:", s.window, "extent:", s.extent())

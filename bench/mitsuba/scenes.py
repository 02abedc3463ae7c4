"""raggio scene files → Mitsuba 3 scene dictionaries.

Reads the subset of raggio's scene format (docs: crates/raggio/src/scene/load/) that the
seed scenes use, with raggio's defaults, and builds the equivalent Mitsuba scene:

  raggio                               Mitsuba 3
  ------------------------------------ ---------------------------------------------------
  orthographic camera eye/look_at/up   `orthographic` sensor, to_world = look_at(eye,
  window W·s × H·s                       look_at, up) · scale(W·s/2, W·s/2, 1)  (*)
  pinhole camera, `fov` (horizontal)   `perspective` sensor, fov_axis "x", the same fov;
    or `distance` d, `zoom` z            fov = 2·atan(W·s / (2·z·d))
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
  mesh file (OBJ without normals)      `obj` filename, face_normals
  rectangle p0, a, b                   `rectangle`, to_world = [a/2 | b/2 | n | centre]
  flat colour (all materials flat)     integrator `aov` "albedo", `diffuse` reflectance =
                                         colour: the albedo image is the flat colour
  matte kd·cd (no ambient light)       `diffuse` reflectance = kd·cd, integrator `direct`
                                         (emitter_samples 1, bsdf_samples 0)
  point light, inverse-square          `point` position, intensity = colour·intensity
  point light, no falloff, far away    `point`, intensity = colour·intensity·r², r the
                                         distance to the scene's box centre, only when
                                         r² varies by < FAR_LIGHT_TOLERANCE over the box
  area light, rectangle p0, a, b       `rectangle` as above with an `area` emitter,
                                         radiance = colour·intensity (one-sided, along
                                         a × b, as raggio's), a black BSDF
  every light sampled at each hit      `direct` emitter_samples 1: one light picked at
    (`samples` times an area light)      random per camera sample (the same expectation;
                                         fewer shadow rays with several lights)
  NFF file (`read_nff`)                 as raggio's import (docs/scene-format.md, *NFF
                                         import*): `v` a pinhole, `l` no-falloff point
                                         lights of intensity π/√n, `f` matte fills only,
                                         `s` spheres, `p` parallelograms only
  directional light                    `directional` direction, irradiance =
                                         colour·intensity

Physically based transport (issue 14; the names are Mitsuba 3's, so most map 1:1):

  [integrator] type = "path"           `path`, max_depth = raggio's + 1, rr_depth =
    max_depth (bounces), rr_depth        raggio's + 1 (**), hide_emitters false
  [integrator] type = "direct"         `direct`, emitter_samples and bsdf_samples as given
    emitter_samples, bsdf_samples
  area_lighting / whitted / raycast    `direct`, emitter_samples 1, bsdf_samples 0 (only
    with matte materials only            with matte: no secondary rays to follow)
  matte kd·cd                          `diffuse` reflectance = kd·cd (in `twosided` with
                                         two_sided, as raggio's matte is two-sided)
  dielectric (the book's) ior, ior_out `dielectric` int_ior = ior, ext_ior = ior_out (only
                                         without the phong part: kd = ks = 0, and white
                                         cf_in/cf_out: no absorption)
  conductor / roughconductor /         the Mitsuba plugin of the same name with the same
    roughdielectric / plastic            keys (material, eta, k, alpha, alpha_u, alpha_v,
                                         int_ior, ext_ior, specular_reflectance, …);
                                         distribution "ggx", sample_visible true
  object `emission = [r, g, b]`        an `area` emitter on the shape, radiance = the
                                         emission (one-sided, along the outward normal:
                                         raggio's front side), the object's own BSDF kept
  spot light position, look_at or      `spot`, to_world = look_at(position, target),
    direction, cutoff_angle,             intensity = colour·intensity (W/sr), cutoff_angle,
    beam_width                           beam_width (degrees, Mitsuba's defaults: 20 and
                                         3/4 of the cutoff) (***)
  environment, no image                `constant` radiance = colour·intensity
  environment `image` (.hdr, .exr)     `envmap` filename, scale = intensity (grey `color`
                                         only), to_world = rotate 180° about +y (****)

(**) raggio's `max_depth` counts bounces (scattering events after the camera ray's
    first hit): 1 is direct light only, 0 only what the camera sees emitting. Mitsuba's
    counts path vertices including the first hit's emitted radiance: 1 is only visible
    emitters, 2 direct light. So Mitsuba's = raggio's + 1 (pbrt-v4's `maxdepth` counts
    as raggio's: pbrt 5 = raggio 5 = Mitsuba 6); −1 (unbounded) stays −1. Russian
    roulette is unbiased, so rr_depth only changes the noise; it is shifted the same way.
(***) Mitsuba 3's `spot` (src/emitters/spot.cpp) falls off *linearly in the angle*
    between beam_width and cutoff_angle (measured on 3.9.1: 0.8 at 12° for beam 10°,
    cutoff 20°); pbrt-v4's `spot` uses a smoothstep in cos θ (0.94 there).
    They agree inside beam_width and outside cutoff_angle only: compare spots with
    beam_width = cutoff_angle, or expect a difference in the transition ring.
(****) raggio reads a lat-long map at u = ½ + atan2(x, −z)/2π, v = ½ + asin(y)/π (top
    row up); Mitsuba's `envmap` at u = atan2(x, −z)/2π, v = acos(y)/π of its local
    frame: the same rows, the columns half a turn apart, which a rotation by 180° about
    +y (x → −x, z → −z) undoes.

(*) Mitsuba's orthographic sensor (src/sensors/orthographic.cpp with
    `orthographic_projection` in include/mitsuba/render/sensor.h) maps the film to
    x ∈ [-1, 1], y ∈ [-1/aspect, 1/aspect] of camera space, aspect = width/height,
    film column 0 at x = +1 and row 0 at y = +1/aspect; `look_at`'s camera +x is
    up × dir, the viewer's left, and +y is up. So a uniform scale of W·s/2 makes the film
    exactly raggio's window, with the same left/right and top/bottom.

What has no Mitsuba equivalent is refused with `Unsupported` (ambient light with ka > 0,
a non-black background, flat and matte materials in one scene, falloff = "none" on a
light near the scene, area lights with the `raycast` integrator, which lights from the
light's centre only), and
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
# A no-falloff point light (NFF's) is given to Mitsuba as an inverse-square one scaled by
# r² at the scene's centre; over the scene's box r² may vary by at most this fraction.
FAR_LIGHT_TOLERANCE = 1e-3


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


@dataclass(eq=False)
class Material:
    kind: str  # "flat" | "matte" | "dielectric" | one of PB_MATERIALS
    color: list
    ka: float = 0.0
    kd: float = 1.0
    params: dict = field(default_factory=dict)  # the Mitsuba plugin's keys (PB_MATERIALS)


# The materials of issue 14, named and parameterised as Mitsuba 3's plugins: the keys
# each may have (passed to Mitsuba as they are, colours as rgb).
PB_MATERIALS = {
    "conductor": {"material", "eta", "k", "specular_reflectance"},
    "roughconductor": {"material", "eta", "k", "specular_reflectance", "alpha", "alpha_u",
                       "alpha_v", "distribution"},
    "roughdielectric": {"int_ior", "ext_ior", "alpha", "alpha_u", "alpha_v", "distribution",
                        "specular_reflectance", "specular_transmittance"},
    "plastic": {"diffuse_reflectance", "int_ior", "ext_ior", "nonlinear",
                "specular_reflectance"},
}
COLOUR_KEYS = {"eta", "k", "specular_reflectance", "specular_transmittance",
               "diffuse_reflectance"}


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
    camera: str = "orthographic"  # or "pinhole"
    fov: float | None = None  # pinhole: horizontal field of view in degrees, or
    distance: float | None = None  # the view-plane distance d
    zoom: float = 1.0  # and zoom
    integrator: str = "raycast"
    max_depth: int = 5  # raggio's: bounces (see the module docstring, (**))
    rr_depth: int = 5
    emitter_samples: int = 1  # `direct`
    bsdf_samples: int = 1

    def fov_x(self) -> float:
        """The pinhole's horizontal field of view in degrees (raggio's `fov`, or the
        one its view-plane distance gives the window)."""
        if self.fov is not None:
            return self.fov
        return math.degrees(2.0 * math.atan(self.window[0] / (2.0 * self.zoom * self.distance)))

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
        r = math.hypot(*self.window) if self.camera == "orthographic" else 0.0
        for o in self.objects:
            if o["type"] == "sphere":
                pts.append(o["center"])
                r = max(r, o["radius"])
            elif o["type"] == "mesh":
                pts += o["bounds"] or []
            elif o["type"] == "rectangle":
                pts += _corners(o)
            else:
                pts.append(o["point"])
        for l in self.lights:
            if l["type"] in ("point", "spot"):
                pts.append(l["position"])
            elif l["type"] == "area":
                pts += _corners(l)
        far = max(max(abs(c) for c in p) for p in pts)
        return 2.0 * (far + r) + 1.0

    def box(self) -> tuple[list, list] | None:
        """The bounding box of the scene's objects, or None when one is unbounded (a
        plane) or of unknown extent (an ASCII PLY, whose box is not read)."""
        pts = []
        for o in self.objects:
            if o["type"] == "sphere":
                c, rad = o["center"], o["radius"]
                pts += [[x - rad for x in c], [x + rad for x in c]]
            elif o["type"] == "mesh" and o["bounds"]:
                pts += o["bounds"]
            elif o["type"] == "rectangle":
                pts += _corners(o)
            else:
                return None
        if not pts:
            return None
        return [min(p[i] for p in pts) for i in range(3)], [max(p[i] for p in pts) for i in range(3)]


def _corners(o: dict) -> list:
    """The four corners of a parallelogram p0, p0 + a, p0 + b, p0 + a + b."""
    p, a, b = o["p0"], o["a"], o["b"]
    return [p, [x + y for x, y in zip(p, a)], [x + y for x, y in zip(p, b)],
            [x + y + z for x, y, z in zip(p, a, b)]]


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _material(m: dict) -> Material:
    kind = m["type"]
    if kind == "flat":
        return Material("flat", _vec(m["color"]))
    if kind == "matte":
        return Material(
            "matte", _vec(m["color"]), float(m.get("ka", 0.0)), float(m.get("kd", 1.0))
        )
    if kind == "dielectric":
        # The book's: a phong part (kd, ks default 0 as for `transparent`) and Fresnel
        # glass. Only the pure glass has a Mitsuba equivalent.
        if float(m.get("kd", 0.0)) > 0 or float(m.get("ks", 0.0)) > 0:
            raise Unsupported("a dielectric with a phong part (kd or ks > 0)")
        for key in ("cf_in", "cf_out"):
            if any(c != 1.0 for c in _vec(m.get(key), [1.0, 1.0, 1.0])):
                raise Unsupported(f"a dielectric with {key} (absorption) not white")
        return Material("dielectric", [1.0, 1.0, 1.0], params={
            "int_ior": float(m.get("ior", 1.5)), "ext_ior": float(m.get("ior_out", 1.0))})
    if kind in PB_MATERIALS:
        extra = set(m) - PB_MATERIALS[kind] - {"type"}
        if extra:
            raise Unsupported(f"{kind} keys {sorted(extra)}")
        if m.get("distribution", "ggx") != "ggx":
            raise Unsupported(f"{kind} distribution {m['distribution']!r} (only ggx)")
        params = {k: v for k, v in m.items() if k not in ("type", "distribution")}
        if kind.startswith("rough") and not {"alpha", "alpha_u", "alpha_v"} & set(params):
            params["alpha"] = 0.1  # raggio's default, and Mitsuba's
        return Material(kind, [1.0, 1.0, 1.0], params=params)
    raise Unsupported(f"material type {kind!r}")


def ply_info(path: Path) -> tuple[list | None, bool]:
    """A PLY mesh's bounding box corners and whether it has vertex normals (for the
    scene's extent and Mitsuba's `face_normals`). Reads binary little-endian files whose
    first element is `vertex` with scalar properties only (what the benchmark writes);
    of ASCII files only the header (no box); other layouts are refused with
    `Unsupported`."""
    import numpy as np

    with open(path, "rb") as f:
        head = f.read(65536)
    end = head.find(b"end_header")
    if not head.startswith(b"ply") or end < 0:
        raise Unsupported(f"{path}: not a PLY file (or a header beyond 64 KiB)")
    header = head[:end].decode("ascii", "replace").splitlines()
    vertex_props = []
    element = None
    for line in header:
        w = line.split()
        if w[:1] == ["element"]:
            element = w[1]
        elif w[:1] == ["property"] and element == "vertex":
            vertex_props.append(w[-1])
    normals = {"nx", "ny", "nz"} <= set(vertex_props)
    if "format ascii 1.0" in header:
        # Mitsuba reads ASCII PLY itself. Its box is not read here: parsing the text
        # would be timed as part of Mitsuba's process; the box only sizes the
        # rectangles standing in for planes (`Scene.box` is None).
        return None, normals
    if "format binary_little_endian 1.0" not in header:
        raise Unsupported(f"{path}: only ASCII and binary little-endian PLY are mapped here")
    data = path.read_bytes()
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


def obj_info(path: Path) -> tuple[list, bool]:
    """An OBJ mesh's bounding box corners and whether it has vertex normals (`vn`)."""
    vs, normals = [], False
    for line in path.read_text().splitlines():
        w = line.split()
        if w[:1] == ["v"]:
            vs.append([float(x) for x in w[1:4]])
        elif w[:1] == ["vn"]:
            normals = True
    if not vs:
        raise Unsupported(f"{path}: no vertices")
    return [[min(v[i] for v in vs) for i in range(3)], [max(v[i] for v in vs) for i in range(3)]], normals


def _point_light(position, radiance, falloff: str, shadows: bool) -> dict:
    return dict(type="point", position=position, radiance=radiance, falloff=falloff,
                shadows=shadows)


def parse(doc: dict, base: Path | None = None) -> Scene:
    """A raggio scene document (as loaded by `load`) with raggio's defaults filled in.
    `base` is the directory that relative mesh file names are read from (the scene
    file's, as raggio does)."""
    img = doc["image"]
    cam = doc.get("camera", {})
    camera = cam.get("type", "orthographic")
    if camera not in ("orthographic", "pinhole"):
        raise Unsupported(f"camera type {camera!r}")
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
        camera=camera,
        integrator=doc.get("integrator", {}).get("type", "raycast"),
    )
    integ = doc.get("integrator", {})
    sc.max_depth = int(integ.get("max_depth", 5))
    sc.rr_depth = int(integ.get("rr_depth", 5))
    sc.emitter_samples = int(integ.get("emitter_samples", 1))
    sc.bsdf_samples = int(integ.get("bsdf_samples", 1))
    if camera == "pinhole":
        if "fov" in cam:
            sc.fov = float(cam["fov"])
        else:
            sc.distance = float(cam.get("distance", 500.0))
            sc.zoom = float(cam.get("zoom", 1.0))
    for l in doc.get("lights", []):
        color = _vec(l.get("color"), [1.0, 1.0, 1.0])
        k = float(l.get("intensity", 1.0))
        t = l["type"]
        if t == "ambient":
            sc.ambient = [a + c * k for a, c in zip(sc.ambient, color)]
        elif t == "point":
            sc.lights.append(_point_light(_vec(l["position"]), [c * k for c in color],
                                          l.get("falloff", "inverse_square"),
                                          bool(l.get("shadows", True))))
        elif t == "area":
            shape = l["shape"]
            if shape.get("type") != "rectangle":
                raise Unsupported(f"area light shape {shape.get('type')!r} (only rectangle)")
            sc.lights.append(dict(type="area", p0=_vec(shape["p0"]), a=_vec(shape["a"]),
                                  b=_vec(shape["b"]), radiance=[c * k for c in color],
                                  samples=int(l.get("samples", 1)), shadows=True))
        elif t == "directional":
            sc.lights.append(
                dict(
                    type="directional",
                    direction=_norm(_vec(l["direction"])),
                    irradiance=[c * k for c in color],
                    shadows=bool(l.get("shadows", True)),
                )
            )
        elif t == "spot":
            pos = _vec(l["position"])
            if "look_at" in l:
                target = _vec(l["look_at"])
            else:
                target = [p + d for p, d in zip(pos, _norm(_vec(l["direction"])))]
            cutoff = float(l.get("cutoff_angle", 20.0))
            sc.lights.append(dict(type="spot", position=pos, target=target,
                                  intensity=[c * k for c in color], cutoff_angle=cutoff,
                                  beam_width=float(l.get("beam_width", 0.75 * cutoff)),
                                  shadows=True))
        elif t == "environment":
            img = l.get("image")
            if img is not None:
                f = Path(img)
                img = str((f if f.is_absolute() or base is None else Path(base) / f).resolve())
            sc.lights.append(dict(type="environment", image=img, color=color, scale=k,
                                  radiance=[c * k for c in color], shadows=True))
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
        elif t == "rectangle":
            obj = dict(type="rectangle", p0=_vec(o["p0"]), a=_vec(o["a"]), b=_vec(o["b"]))
        elif t == "mesh":
            extra = set(o) - {"type", "file", "material", "emission"}
            if extra:
                raise Unsupported(f"mesh keys {sorted(extra)} (only file, material and "
                                  "emission)")
            f = Path(o["file"])
            f = f if f.is_absolute() or base is None else Path(base) / f
            fmt = f.suffix.lower().lstrip(".")
            if fmt not in ("ply", "obj"):
                raise Unsupported(f"mesh file {f.name} (only .ply and .obj)")
            bounds, normals = ply_info(f) if fmt == "ply" else obj_info(f)
            obj = dict(type="mesh", file=str(f.resolve()), format=fmt, bounds=bounds,
                       normals=normals)
        else:
            raise Unsupported(f"object type {t!r}")
        obj["material"] = mat
        if "emission" in o:
            obj["emission"] = _vec(o["emission"])
        sc.objects.append(obj)
        if mat not in sc.materials:
            sc.materials.append(mat)
    return sc


def mode(sc: Scene) -> str:
    """"flat" when every material is flat (compared as Mitsuba's albedo AOV); "path" and
    "direct" for raggio's physically based integrators of those names (Mitsuba's `path`
    and `direct`); "lit" when every material is matte under one of the book's tracers
    (Mitsuba's `direct` with emitter samples only)."""
    kinds = {m.kind for m in sc.materials}
    if kinds == {"flat"}:
        return "flat"
    if "flat" in kinds:
        raise Unsupported("flat and other materials in one scene (no single Mitsuba "
                          "integrator)")
    if sc.integrator in ("path", "direct"):
        return sc.integrator
    if kinds == {"matte"}:
        return "lit"
    raise Unsupported(f"materials {sorted(kinds - {'matte'})} under {sc.integrator!r} (the "
                      "book's tracers are compared with matte materials only)")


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
    has_env = any(l["type"] == "environment" for l in sc.lights)
    if any(abs(c) > 0 for c in sc.background) and not has_env:
        raise Unsupported(f"background {sc.background} (Mitsuba's misses are black here)")
    if m != "flat" and any(c > 0 for c in sc.ambient) and any(x.ka > 0 for x in sc.materials):
        raise Unsupported("ambient light with ka > 0 has no Mitsuba equivalent "
                          "(use --strip-ambient, or a scene without ambient light)")
    for l in sc.lights:
        if m != "flat" and not l["shadows"]:
            raise Unsupported("a light with shadows = false (Mitsuba always tests visibility)")
        if l["type"] == "area" and m == "lit" and sc.integrator == "raycast":
            raise Unsupported("an area light under `raycast` (raggio lights from its centre)")

    extent = sc.extent()
    ww, _ = sc.window
    half = ww / 2.0
    sampler, note = sampler_dict(sc)
    if note:
        notes.append(note)
    look = T().look_at(origin=sc.eye, target=sc.look_at, up=sc.up)
    if sc.camera == "orthographic":
        sensor = {"type": "orthographic", "near_clip": sc.epsilon, "far_clip": 4.0 * extent,
                  "to_world": look @ T().scale([half, half, 1.0])}
    else:
        # Perspective: Mitsuba's fov along the film's x axis is raggio's horizontal one.
        # The near clip, a thousandth of the distance looked at, stays well above
        # float32's resolution of the projection; no bench scene has geometry that near
        # the eye. The far clip lies beyond everything, also the meshes whose box is not
        # read (ASCII PLY).
        sensor = {"type": "perspective", "fov": sc.fov_x(), "fov_axis": "x",
                  "near_clip": 1e-3 * math.dist(sc.eye, sc.look_at),
                  "far_clip": 1e3 * extent, "to_world": look}
    d: dict = {
        "type": "scene",
        "sensor": {
            **sensor,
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
    elif m == "path":
        # Module docstring (**): Mitsuba counts vertices, raggio bounces.
        shift = (lambda n: n + 1 if n >= 0 else -1)
        d["integrator"] = {"type": "path", "max_depth": shift(sc.max_depth),
                           "rr_depth": shift(sc.rr_depth), "hide_emitters": False}
    elif m == "direct":
        d["integrator"] = {"type": "direct", "emitter_samples": sc.emitter_samples,
                           "bsdf_samples": sc.bsdf_samples}
    else:
        # One emitter sample per camera sample: Mitsuba picks one light at random and
        # divides by the chance, raggio samples every light (`samples` times an area
        # light): the same expectation, and with several lights fewer shadow rays and
        # more noise on Mitsuba's side. Not emitter_samples = the number of lights:
        # Mitsuba 3.9.1's `direct` does not divide delta lights' samples by it (the
        # image of a point light comes out that many times too bright).
        d["integrator"] = {"type": "direct", "emitter_samples": 1, "bsdf_samples": 0}

    def bsdf(mat: Material) -> dict:
        if mat.kind == "dielectric":
            return {"type": "dielectric", **mat.params}
        if mat.kind in PB_MATERIALS:
            b = {"type": mat.kind}
            for key, v in mat.params.items():
                if key in COLOUR_KEYS and isinstance(v, list):
                    b[key] = {"type": "rgb", "value": [float(x) for x in v]}
                elif isinstance(v, (int, float)) and not isinstance(v, bool):
                    b[key] = float(v)
                else:
                    b[key] = v
            if mat.kind.startswith("rough"):
                # Visible-normal sampling (Heitz 2018), as raggio's; only the noise
                # depends on it.
                b.update(distribution="ggx", sample_visible=True)
            return b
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

    def emitter(o: dict) -> dict:
        # `emission`: radiance from the front (outward-normal) side, Mitsuba's area
        # emitter's one side; the object keeps its BSDF.
        if "emission" not in o:
            return {}
        return {"emitter": {"type": "area",
                            "radiance": {"type": "rgb", "value": o["emission"]}}}

    for i, o in enumerate(sc.objects):
        key = f"obj{i:03d}_{o['type']}"
        if o["type"] == "sphere":
            d[key] = {"type": "sphere", "center": o["center"], "radius": o["radius"],
                      "bsdf": bsdf(o["material"])}
        elif o["type"] == "mesh":
            d[key] = {"type": o["format"], "filename": o["file"],
                      "face_normals": not o["normals"], "bsdf": bsdf(o["material"])}
        elif o["type"] == "rectangle":
            d[key] = {"type": "rectangle", "to_world": _parallelogram(T, o),
                      "bsdf": bsdf(o["material"])}
        else:
            p, n = o["point"], o["normal"]
            to_world = T().look_at(origin=p, target=[a + b for a, b in zip(p, n)],
                                   up=_perpendicular(n)) @ T().scale([plane_half, plane_half, 1.0])
            d[key] = {"type": "rectangle", "to_world": to_world, "bsdf": bsdf(o["material"])}
        d[key].update(emitter(o))
    if m != "flat":
        for i, l in enumerate(sc.lights):
            key = f"light{i:03d}_{l['type']}"
            if l["type"] == "point":
                k = 1.0 if l["falloff"] == "inverse_square" else _far_light_scale(sc, l)
                d[key] = {"type": "point", "position": l["position"],
                          "intensity": {"type": "rgb", "value": [k * c for c in l["radiance"]]}}
            elif l["type"] == "area":
                # raggio adds the light's surface as an emissive object that reflects
                # nothing: Mitsuba's emitter shape, with a black BSDF.
                d[key] = {"type": "rectangle", "to_world": _parallelogram(T, l),
                          "emitter": {"type": "area",
                                      "radiance": {"type": "rgb", "value": l["radiance"]}},
                          "bsdf": {"type": "diffuse",
                                   "reflectance": {"type": "rgb", "value": [0.0, 0.0, 0.0]}}}
            elif l["type"] == "spot":
                # Module docstring (***): the falloff differs between beam_width and
                # cutoff_angle.
                axis = _norm([t - p for t, p in zip(l["target"], l["position"])])
                d[key] = {"type": "spot", "to_world": T().look_at(
                              origin=l["position"], target=l["target"],
                              up=_perpendicular(axis)),
                          "intensity": {"type": "rgb", "value": l["intensity"]},
                          "cutoff_angle": l["cutoff_angle"], "beam_width": l["beam_width"]}
                if l["beam_width"] < l["cutoff_angle"]:
                    notes.append("spot light with beam_width < cutoff_angle: Mitsuba's "
                                 "falloff is linear in the angle, raggio's pbrt-v4's "
                                 "smoothstep (they differ in the transition ring)")
            elif l["type"] == "environment":
                if l["image"] is None:
                    d[key] = {"type": "constant",
                              "radiance": {"type": "rgb", "value": l["radiance"]}}
                else:
                    c = l["color"]
                    if max(c) != min(c):
                        raise Unsupported("an environment image with a coloured `color` "
                                          "(Mitsuba's envmap has a scalar scale only)")
                    # Module docstring (****): half a turn about +y lines up the columns;
                    # the texels are resampled to Mitsuba's grid.
                    d[key] = {"type": "envmap", "bitmap": envmap_bitmap(mi, l["image"]),
                              "scale": l["scale"] * c[0],
                              "to_world": T().rotate([0.0, 1.0, 0.0], 180.0)}
            else:
                d[key] = {"type": "directional", "direction": l["direction"],
                          "irradiance": {"type": "rgb", "value": l["irradiance"]}}
    elif sc.lights:
        notes.append("flat materials ignore the scene's lights (on both sides)")
    return d, notes


def raggio_lookup(tex, u, v):
    """raggio's `ImageMap::lookup` (crates/raggio/src/texture/image.rs) on an (H, W, 3)
    array, top row first: bilinear between texel centres, u wrapping round, v (0 at the
    bottom) clamped, so that the half texel next to each pole is constant."""
    import numpy as np

    h, w, _ = tex.shape
    x = np.mod(u, 1.0) * w - 0.5
    y = (1.0 - np.clip(v, 0.0, 1.0)) * h - 0.5
    x0, y0 = np.floor(x), np.floor(y)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]
    xa, xb = np.mod(x0, w).astype(int), np.mod(x0 + 1, w).astype(int)
    ya, yb = np.clip(y0, 0, h - 1).astype(int), np.clip(y0 + 1, 0, h - 1).astype(int)
    top = tex[ya, xa] * (1 - fx) + tex[ya, xb] * fx
    bottom = tex[yb, xa] * (1 - fx) + tex[yb, xb] * fx
    return top * (1 - fy) + bottom * fy


def envmap_bitmap(mi, path: str):
    """The environment image as a bitmap whose lookup in Mitsuba's `envmap` is raggio's.

    Both interpolate bilinearly, u wrapping round, between grid points that lie, in
    Mitsuba 3.9.1's `envmap` (measured with `Emitter.eval`: a single lit texel), at
    u = (i + ½)/W, as raggio's, but at v = j/(H − 1), pole to pole, where raggio's lie at
    texel centres (j + ½)/H and are constant in the half texel next to each pole. Half a
    texel matters (a sun moves by 90°/H). So Mitsuba gets the columns as they are and
    2H + 1 rows at v = j/2H: that grid holds every line where raggio's function bends,
    and raggio's function is linear between them, so Mitsuba's bilinear interpolation of
    it is raggio's lookup exactly."""
    import numpy as np

    if Path(path).suffix.lower() not in (".hdr", ".exr"):
        raise Unsupported(f"environment image {Path(path).name} (only .hdr and .exr)")
    b = mi.Bitmap(path).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.Float32,
                                srgb_gamma=False)
    tex = np.array(b, dtype=np.float64)
    h, w, _ = tex.shape
    u = ((np.arange(w) + 0.5) / w)[None, :]
    v_mitsuba = (np.arange(2 * h + 1) / (2 * h))[:, None]  # 0 at the top (+y)
    out = raggio_lookup(np.maximum(tex, 0.0), u + 0 * v_mitsuba, 1.0 - v_mitsuba + 0 * u)
    return mi.Bitmap(np.ascontiguousarray(out, dtype=np.float32),
                     pixel_format=mi.Bitmap.PixelFormat.RGB)


def _parallelogram(T, o: dict):
    """Mitsuba's rectangle ([-1, 1]² in z = 0, normal +z) onto p0 + [0, 1]·a + [0, 1]·b,
    its normal along a × b (the side raggio's area light emits from)."""
    p, a, b = o["p0"], o["a"], o["b"]
    if abs(sum(x * y for x, y in zip(a, b))) > 1e-9 * math.hypot(*a) * math.hypot(*b):
        raise Unsupported("a parallelogram that is not a rectangle (Mitsuba's rectangle "
                          "shape assumes right angles for its area)")
    n = _norm(_cross(a, b))
    c = [pi + 0.5 * (ai + bi) for pi, ai, bi in zip(p, a, b)]
    m = [[0.5 * a[i], 0.5 * b[i], n[i], c[i]] for i in range(3)] + [[0.0, 0.0, 0.0, 1.0]]
    return T(m)


def _far_light_scale(sc: Scene, l: dict) -> float:
    """The r² that turns a no-falloff point light into Mitsuba's inverse-square one at
    the centre of the scene's box; Unsupported unless r² varies by less than
    FAR_LIGHT_TOLERANCE over the box (the light is far away: then both agree)."""
    box = sc.box()
    if box is None:
        raise Unsupported('falloff = "none" in a scene without a bounded box')
    lo, hi = box
    centre = [0.5 * (x + y) for x, y in zip(lo, hi)]
    half_diag = 0.5 * math.dist(lo, hi)
    r = math.dist(l["position"], centre)
    if not r > half_diag or (r / (r - half_diag)) ** 2 - 1.0 > FAR_LIGHT_TOLERANCE:
        raise Unsupported(f'falloff = "none" on a light {r:g} from a scene {half_diag:g} '
                          "in radius (Mitsuba's point lights fall off; place it farther)")
    return r * r


# ---------------------------------------------------------------------------------------
# NFF (Haines' SPD format), read as raggio imports it


def read_nff(path: str | Path) -> Scene:
    """An NFF file as raggio's import maps it (crates/raggio/src/scene/nff.rs and
    docs/scene-format.md, *NFF import*): `v` a pinhole camera whose image height
    subtends `angle` (pixel size 1, view-plane distance (vres/2)/tan(angle/2)), `b` the
    background, `l` point lights of intensity π/√n and no falloff, `f` fills (matte only:
    Ks = 0 and T = 0; other fills are Unsupported), `s` spheres, `p` polygons
    (parallelograms only: Mitsuba gets a rectangle). Cones and patches are Unsupported.
    1 sample per pixel, as raggio's import."""
    toks = []
    for line in Path(path).read_text().splitlines():
        toks += line.split("#", 1)[0].split()
    pos = 0

    def take(n: int) -> list:
        nonlocal pos
        pos += n
        return toks[pos - n:pos]

    def nums(n: int) -> list:
        return [float(x) for x in take(n)]

    view, background, lights, objects = {}, [0.0, 0.0, 0.0], [], []
    mat = Material("matte", [1.0, 1.0, 1.0], 0.0, 1.0)
    while pos < len(toks):
        t = take(1)[0]
        if t == "v":
            for _ in range(6):
                k = take(1)[0]
                view[k] = ([int(x) for x in take(2)] if k == "resolution"
                           else nums(1)[0] if k in ("angle", "hither") else nums(3))
        elif t == "b":
            background = nums(3)
        elif t == "l":
            p = nums(3)
            # An optional colour: three numbers before the next keyword.
            has_color = all(_is_number(x) for x in toks[pos:pos + 3]) and len(toks) >= pos + 3
            lights.append((p, nums(3) if has_color else [1.0, 1.0, 1.0]))
        elif t == "f":
            r, g, b, kd, ks, _shine, tr, _ior = nums(8)
            if ks > 0 or tr > 0:
                raise Unsupported("an NFF fill with Ks > 0 or T > 0 (raggio: reflective or "
                                  "transparent; Mitsuba's `direct` has no secondary rays)")
            mat = Material("matte", [r, g, b], 0.0, kd)
        elif t == "s":
            x, y, z, rad = nums(4)
            objects.append(dict(type="sphere", center=[x, y, z], radius=abs(rad), material=mat))
        elif t == "p":
            n = int(take(1)[0])
            vs = [nums(3) for _ in range(n)]
            e1 = [q - p for p, q in zip(vs[0], vs[1])]
            e3 = [q - p for p, q in zip(vs[0], vs[-1])]
            opposite = [p + a + b for p, a, b in zip(vs[0], e1, e3)]
            if n != 4 or math.dist(opposite, vs[2]) > 1e-9 * (1 + math.hypot(*e1)):
                raise Unsupported("an NFF polygon that is not a parallelogram")
            objects.append(dict(type="rectangle", p0=vs[0], a=e1, b=e3, material=mat))
        else:
            raise Unsupported(f"NFF entity {t!r}")
    w, h = view["resolution"]
    d = 0.5 * h / math.tan(math.radians(0.5 * view["angle"]))
    sc = Scene(width=w, height=h, pixel_size=1.0, samples=1, sampler="jittered",
               eye=view["from"], look_at=view["at"], up=view["up"], background=background,
               epsilon=EPSILON, ambient=[0.0, 0.0, 0.0], camera="pinhole", distance=d,
               integrator="whitted")
    k = math.pi / math.sqrt(len(lights)) if lights else 0.0
    sc.lights = [_point_light(p, [k * c for c in color], "none", True) for p, color in lights]
    sc.objects = objects
    for o in objects:
        if o["material"] not in sc.materials:
            sc.materials.append(o["material"])
    return sc


def _is_number(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


def read(path: str | Path, base: Path | None = None) -> Scene:
    """Any scene file raggio renders: NFF by its extension, else TOML or JSON."""
    path = Path(path)
    if path.suffix.lower() == ".nff":
        return read_nff(path)
    return parse(load(path), path.parent if base is None else base)


if __name__ == "__main__":  # a quick look: python scenes.py SCENE.toml
    import sys

    s = read(sys.argv[1])
    print(s)
    print("mode:", mode(s), "window:", s.window, "extent:", s.extent())

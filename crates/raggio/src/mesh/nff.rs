//! NFF, the Neutral File Format of Eric Haines' Standard Procedural Databases (SPD,
//! "A Proposal for Standard Graphics Environments", *IEEE CG&A* 7(11), 1987; format
//! description `nff.txt` of the SPD distribution), parsed into a neutral [`NffScene`].
//!
//! The format is a stream of whitespace-separated tokens; each entity starts with a
//! keyword: `v` (viewpoint block: `from`, `at`, `up`, `angle`, `hither`,
//! `resolution`), `b` background colour, `l` positional light `x y z [r g b]`, `f` fill
//! (`r g b Kd Ks Shine T index_of_refraction`, applying to the objects that follow),
//! `c` cone or cylinder (`base radius apex radius`), `s` sphere (`centre radius`), `p`
//! polygon (`n` then `n` vertices), `pp` polygonal patch (`n` then `n` vertex–normal
//! pairs) and `#` comments to the end of the line. Negative radii (which the format uses
//! for "only the inside is visible") are kept as given.
//!
//! Every error names its line and column; the parser never panics and never allocates
//! from a count in the file before the data is there.
//!
//! # Mapping onto raggio
//!
//! `raggio render scene.nff` imports a whole scene: the mapping (camera, lights,
//! fills to materials, shapes) is in `crate::scene`'s NFF module and documented in
//! `docs/scene-format.md`, *NFF import*. [`NffScene::polygon_mesh`] is not what the
//! import uses (it keeps polygons and patches of a fill apart, so patches stay smooth).

use super::{fan, MeshError, MeshReport, TriangleMesh};
use crate::scene::{MAX_MAGNITUDE, MIN_MAGNITUDE};
use std::fmt;

/// An NFF syntax or value error, with its 1-based position.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NffError {
    /// The line.
    pub line: usize,
    /// The column, in characters.
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for NffError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.message)
    }
}

impl std::error::Error for NffError {}

/// The viewpoint block `v`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NffView {
    /// The eye point.
    pub from: [f64; 3],
    /// The point looked at (the centre of the image).
    pub at: [f64; 3],
    /// The up direction.
    pub up: [f64; 3],
    /// The field of view in degrees, from the top to the bottom pixel row.
    pub angle: f64,
    /// The distance of the near (hither) plane from the eye.
    pub hither: f64,
    /// Image width and height in pixels.
    pub resolution: [u32; 2],
    /// The line and column of the `v` keyword, for messages about the view.
    pub at_keyword: (usize, usize),
}

/// A positional light `l`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NffLight {
    /// Its position.
    pub position: [f64; 3],
    /// Its colour, when given.
    pub color: Option<[f64; 3]>,
    /// The line and column of the `l` keyword, for messages about the light.
    pub at_keyword: (usize, usize),
}

/// A fill `f`: colour and shading parameters for the objects that follow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NffFill {
    /// The colour.
    pub color: [f64; 3],
    /// The diffuse coefficient.
    pub kd: f64,
    /// The specular coefficient (also the mirror reflectance).
    pub ks: f64,
    /// The Phong exponent.
    pub shine: f64,
    /// The transmittance.
    pub t: f64,
    /// The index of refraction.
    pub ior: f64,
    /// The line and column of the `f` keyword, for messages about the fill.
    pub at_keyword: (usize, usize),
}

/// The shapes of NFF.
#[derive(Clone, Debug, PartialEq)]
pub enum NffShape {
    /// `s`: a sphere.
    Sphere {
        /// Its centre.
        center: [f64; 3],
        /// Its radius (negative: inside visible).
        radius: f64,
    },
    /// `c`: a cone, or a cylinder when the radii are equal; open at both ends.
    Cone {
        /// The centre of the base.
        base: [f64; 3],
        /// The radius at the base.
        base_radius: f64,
        /// The centre of the apex end.
        apex: [f64; 3],
        /// The radius at the apex.
        apex_radius: f64,
    },
    /// `p`: a planar polygon.
    Polygon {
        /// Its vertices, in order.
        vertices: Vec<[f64; 3]>,
    },
    /// `pp`: a polygonal patch with a normal at each vertex.
    Patch {
        /// Its vertices, in order.
        vertices: Vec<[f64; 3]>,
        /// The normal at each vertex.
        normals: Vec<[f64; 3]>,
    },
}

/// An object with the fill in force when it was read.
#[derive(Clone, Debug, PartialEq)]
pub struct NffObject {
    /// Index into [`NffScene::fills`], `None` before the first `f`.
    pub fill: Option<usize>,
    /// The line of the object's keyword.
    pub line: usize,
    /// The column of the object's keyword.
    pub column: usize,
    /// The shape.
    pub shape: NffShape,
}

/// An NFF file, as read.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NffScene {
    /// The viewpoint, if the file has one.
    pub view: Option<NffView>,
    /// The background colour, if given.
    pub background: Option<[f64; 3]>,
    /// The line and column of the (last) `b` keyword.
    pub background_at: (usize, usize),
    /// The lights.
    pub lights: Vec<NffLight>,
    /// The fills, in file order.
    pub fills: Vec<NffFill>,
    /// The objects, in file order.
    pub objects: Vec<NffObject>,
}

/// A token with its position.
#[derive(Clone, Copy)]
struct Token<'a> {
    text: &'a str,
    line: usize,
    column: usize,
}

struct Tokens<'a> {
    tokens: Vec<Token<'a>>,
    next: usize,
    /// Where the input ends, for "unexpected end" errors.
    end: (usize, usize),
}

impl<'a> Tokens<'a> {
    /// Splits `src` into tokens in one pass, counting lines and columns as it goes (a
    /// column counted from the line's start for every token would be quadratic in a
    /// long line). Lines end at `\n`, `\r\n` or a lone `\r` (classic Mac OS files, the
    /// SPD's era); `#` starts a comment to the end of the line.
    fn new(src: &'a str) -> Tokens<'a> {
        let mut tokens = Vec::new();
        let (mut line, mut column) = (1, 1);
        // The byte and column where the current token began.
        let mut open: Option<(usize, usize)> = None;
        let mut comment = false;
        let mut after_cr = false;
        let mut close = |open: &mut Option<(usize, usize)>, end: usize, line: usize| {
            if let Some((start, col)) = open.take() {
                tokens.push(Token {
                    text: &src[start..end],
                    line,
                    column: col,
                });
            }
        };
        for (i, c) in src.char_indices() {
            if c == '\n' || c == '\r' {
                close(&mut open, i, line);
                comment = false;
                if !(c == '\n' && after_cr) {
                    line += 1;
                }
                column = 1;
                after_cr = c == '\r';
                continue;
            }
            after_cr = false;
            if !comment {
                if c == '#' {
                    close(&mut open, i, line);
                    comment = true;
                } else if c.is_whitespace() {
                    close(&mut open, i, line);
                } else if open.is_none() {
                    open = Some((i, column));
                }
            }
            column += 1;
        }
        close(&mut open, src.len(), line);
        // "Unexpected end" is reported at the start of the last line.
        let ends_in_newline = src.ends_with(['\n', '\r']);
        let last_line = if ends_in_newline { line - 1 } else { line };
        Tokens {
            tokens,
            next: 0,
            end: (last_line.max(1), 1),
        }
    }

    fn peek(&self) -> Option<Token<'a>> {
        self.tokens.get(self.next).copied()
    }

    fn error_at(&self, t: Option<Token<'_>>, message: impl Into<String>) -> NffError {
        let (line, column) = t.map_or(self.end, |t| (t.line, t.column));
        NffError {
            line,
            column,
            message: message.into(),
        }
    }

    fn take(&mut self, what: &str) -> Result<Token<'a>, NffError> {
        let t = self.peek();
        match t {
            Some(t) => {
                self.next += 1;
                Ok(t)
            }
            None => Err(self.error_at(None, format!("unexpected end of file: expected {what}"))),
        }
    }

    fn number(&mut self, what: &str) -> Result<f64, NffError> {
        let t = self.take(what)?;
        match t.text.parse::<f64>() {
            // The range of scene numbers (docs/scene-format.md), as for TOML and JSON.
            Ok(x) if x.is_finite() && x != 0.0 && !(MIN_MAGNITUDE..=MAX_MAGNITUDE).contains(&x.abs()) => {
                Err(self.error_at(
                    Some(t),
                    format!(
                        "expected {what} (0 or between {MIN_MAGNITUDE:e} and {MAX_MAGNITUDE:e} in magnitude), found {x:e}"
                    ),
                ))
            }
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(self.error_at(
                Some(t),
                format!("expected {what} (a finite number), found `{}`", t.text),
            )),
        }
    }

    fn vec3(&mut self, what: &str) -> Result<[f64; 3], NffError> {
        Ok([self.number(what)?, self.number(what)?, self.number(what)?])
    }

    fn count(&mut self, what: &str, min: u64) -> Result<u64, NffError> {
        let t = self.take(what)?;
        match t.text.parse::<u64>() {
            Ok(n) if n >= min && n <= u64::from(u32::MAX) => Ok(n),
            _ => Err(self.error_at(
                Some(t),
                format!(
                    "expected {what} (an integer from {min} to {}), found `{}`",
                    u32::MAX,
                    t.text
                ),
            )),
        }
    }

    fn keyword(&mut self, word: &str) -> Result<(), NffError> {
        let t = self.take(&format!("`{word}`"))?;
        if t.text == word {
            Ok(())
        } else {
            Err(self.error_at(Some(t), format!("expected `{word}`, found `{}`", t.text)))
        }
    }

    /// Whether the next token is a number (an optional light colour follows).
    fn number_follows(&self) -> bool {
        self.peek().is_some_and(|t| t.text.parse::<f64>().is_ok())
    }
}

/// Parses an NFF file's text.
pub fn parse_nff(src: &str) -> Result<NffScene, NffError> {
    let mut tk = Tokens::new(src);
    let mut scene = NffScene::default();
    while let Some(t) = tk.peek() {
        tk.next += 1;
        let fill = scene.fills.len().checked_sub(1);
        let mut object = |shape| {
            scene.objects.push(NffObject {
                fill,
                line: t.line,
                column: t.column,
                shape,
            })
        };
        match t.text {
            "v" => {
                tk.keyword("from")?;
                let from = tk.vec3("the eye point")?;
                tk.keyword("at")?;
                let at = tk.vec3("the look-at point")?;
                tk.keyword("up")?;
                let up = tk.vec3("the up vector")?;
                tk.keyword("angle")?;
                let at_angle = tk.peek();
                let angle = tk.number("the view angle")?;
                if !(angle > 0.0 && angle < 180.0) {
                    return Err(tk.error_at(at_angle, "the view angle must be in (0, 180) degrees"));
                }
                tk.keyword("hither")?;
                let at_hither = tk.peek();
                let hither = tk.number("the hither distance")?;
                if hither < 0.0 {
                    return Err(tk.error_at(at_hither, "the hither distance must be ≥ 0"));
                }
                tk.keyword("resolution")?;
                let w = tk.count("the image width", 1)? as u32;
                let h = tk.count("the image height", 1)? as u32;
                scene.view = Some(NffView {
                    from,
                    at,
                    up,
                    angle,
                    hither,
                    resolution: [w, h],
                    at_keyword: (t.line, t.column),
                });
            }
            "b" => {
                scene.background = Some(tk.vec3("a background colour component")?);
                scene.background_at = (t.line, t.column);
            }
            "l" => {
                let position = tk.vec3("a light position coordinate")?;
                let color = if tk.number_follows() {
                    Some(tk.vec3("a light colour component")?)
                } else {
                    None
                };
                scene.lights.push(NffLight {
                    position,
                    color,
                    at_keyword: (t.line, t.column),
                });
            }
            "f" => {
                let color = tk.vec3("a fill colour component")?;
                scene.fills.push(NffFill {
                    color,
                    kd: tk.number("Kd")?,
                    ks: tk.number("Ks")?,
                    shine: tk.number("Shine")?,
                    t: tk.number("T (transmittance)")?,
                    ior: tk.number("the index of refraction")?,
                    at_keyword: (t.line, t.column),
                });
            }
            "s" => {
                let center = tk.vec3("a sphere centre coordinate")?;
                let at_r = tk.peek();
                let radius = tk.number("the sphere radius")?;
                if radius == 0.0 {
                    return Err(tk.error_at(at_r, "the sphere radius must not be 0"));
                }
                object(NffShape::Sphere { center, radius });
            }
            "c" => {
                let base = tk.vec3("a cone base coordinate")?;
                let base_radius = tk.number("the base radius")?;
                let apex = tk.vec3("a cone apex coordinate")?;
                let apex_radius = tk.number("the apex radius")?;
                if base == apex {
                    return Err(tk.error_at(Some(t), "the cone's base and apex coincide"));
                }
                object(NffShape::Cone {
                    base,
                    base_radius,
                    apex,
                    apex_radius,
                });
            }
            "p" | "pp" => {
                let patch = t.text == "pp";
                let n = tk.count("the number of vertices", 3)?;
                // Grow as the data arrives: a hostile count cannot allocate.
                let mut vertices = Vec::new();
                let mut normals = Vec::new();
                for _ in 0..n {
                    vertices.push(tk.vec3("a vertex coordinate")?);
                    if patch {
                        normals.push(tk.vec3("a vertex normal component")?);
                    }
                }
                object(if patch {
                    NffShape::Patch { vertices, normals }
                } else {
                    NffShape::Polygon { vertices }
                });
            }
            other => {
                return Err(tk.error_at(Some(t), format!("unknown NFF entity `{other}`")));
            }
        }
    }
    Ok(scene)
}

impl NffScene {
    /// The polygons and patches drawn with fill `fill` as one triangle mesh (fans of the
    /// polygons, vertices not shared between polygons, as NFF does not share them).
    /// Vertex normals are kept when every such polygon is a patch. `None` when there is
    /// no polygon with that fill.
    pub fn polygon_mesh(
        &self,
        fill: Option<usize>,
    ) -> Option<Result<(TriangleMesh, MeshReport), MeshError>> {
        let polys: Vec<_> = self
            .objects
            .iter()
            .filter(|o| o.fill == fill)
            .filter_map(|o| match &o.shape {
                NffShape::Polygon { vertices } => Some((vertices, None)),
                NffShape::Patch { vertices, normals } => Some((vertices, Some(normals))),
                _ => None,
            })
            .collect();
        if polys.is_empty() {
            return None;
        }
        let smooth = polys.iter().all(|(_, n)| n.is_some());
        let narrow = |v: &[f64; 3]| v.map(|c| c as f32);
        let mut positions = Vec::new();
        let mut normals = Vec::new();
        let mut indices = Vec::new();
        let mut ring = Vec::new();
        for (verts, ns) in polys {
            ring.clear();
            for (k, v) in verts.iter().enumerate() {
                let Ok(i) = u32::try_from(positions.len()) else {
                    return Some(Err(MeshError::new("more than 2^32 − 1 vertices")));
                };
                ring.push(i);
                positions.push(narrow(v));
                if let (true, Some(ns)) = (smooth, ns) {
                    normals.push(narrow(&ns[k]));
                }
            }
            fan(&ring, &mut indices);
        }
        Some(TriangleMesh::new(
            positions,
            smooth.then_some(normals),
            None,
            indices,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = "# a tiny SPD-like scene
v
from 0 -5 1
at 0 0 0.5
up 0 0 1
angle 40
hither 1
resolution 64 48
b 0.1 0.2 0.3
l 1 2 3
l 4 5 6 0.5 0.5 0.5
f 1 0.75 0.33 0.8 0.2 10 0 1
c
0 0 0 0.5
0 0 1 0.25
s 0 0 2 0.5   # a sphere
f 0.5 0.5 0.5 1 0 0 0.5 1.5
p 4
-1 -1 0
1 -1 0
1 1 0
-1 1 0
pp 3
0 0 0 0 0 1
1 0 0 0 0 1
0 1 0 0 0 1
";

    #[test]
    fn parses_every_entity() {
        let s = parse_nff(SCENE).unwrap();
        let v = s.view.unwrap();
        assert_eq!(v.from, [0.0, -5.0, 1.0]);
        assert_eq!(v.at, [0.0, 0.0, 0.5]);
        assert_eq!(v.up, [0.0, 0.0, 1.0]);
        assert_eq!((v.angle, v.hither, v.resolution), (40.0, 1.0, [64, 48]));
        assert_eq!(s.background, Some([0.1, 0.2, 0.3]));
        assert_eq!(s.lights.len(), 2);
        assert_eq!(s.lights[0].color, None);
        assert_eq!(s.lights[1].color, Some([0.5; 3]));
        assert_eq!(s.fills.len(), 2);
        assert_eq!(s.fills[1].t, 0.5);
        assert_eq!(s.fills[1].ior, 1.5);
        assert_eq!(s.objects.len(), 4);
        assert_eq!(
            s.objects[0].shape,
            NffShape::Cone {
                base: [0.0; 3],
                base_radius: 0.5,
                apex: [0.0, 0.0, 1.0],
                apex_radius: 0.25
            }
        );
        assert_eq!(s.objects[0].fill, Some(0));
        assert_eq!(s.objects[1].line, 16);
        assert_eq!(s.objects[2].fill, Some(1));
        match &s.objects[3].shape {
            NffShape::Patch { vertices, normals } => {
                assert_eq!(vertices.len(), 3);
                assert_eq!(normals[2], [0.0, 0.0, 1.0]);
            }
            other => panic!("{other:?}"),
        }
        // The quad and the patch share fill 1: 2 + 1 triangles, no normals (mixed).
        let (m, _) = s.polygon_mesh(Some(1)).unwrap().unwrap();
        assert_eq!(m.triangle_count(), 3);
        assert!(m.normals().is_none());
        assert!(s.polygon_mesh(Some(0)).is_none());
    }

    #[test]
    fn errors_name_line_and_column() {
        let cases: [(&str, usize, usize, &str); 10] = [
            ("s 0 0 0 x", 1, 9, "sphere radius"),
            ("f 1 1 1 1 0 0 0 1\n  q 1", 2, 3, "unknown NFF entity"),
            ("s 0 0 0 0", 1, 9, "must not be 0"),
            ("p 2\n0 0 0\n1 0 0", 1, 3, "number of vertices"),
            ("p 4000000000\n0 0 0", 2, 1, "unexpected end"),
            ("p 3\n0 0 0\n1 0 0\n1 nan 0", 4, 3, "finite"),
            (
                "v\nfrom 0 0 0\nat 0 0 1\nup 0 1 0\nangle 190",
                5,
                7,
                "view angle",
            ),
            ("v\nfrom 0 0 0\nto 0 0 1", 3, 1, "expected `at`"),
            ("c 0 0 0 1 0 0 0 1", 1, 1, "coincide"),
            (
                "v\nfrom 0 0 0\nat 0 0 1\nup 0 1 0\nangle 45\nhither 0\nresolution 0 10",
                7,
                12,
                "image width",
            ),
        ];
        for (src, line, column, msg) in cases {
            let e = parse_nff(src).unwrap_err();
            assert_eq!((e.line, e.column), (line, column), "{src:?}: {e}");
            assert!(e.message.contains(msg), "{src:?}: {e}");
        }
    }

    #[test]
    fn lines_end_at_lf_crlf_and_cr() {
        let s = parse_nff("# c\r\ns 0 0 0 1\rs 1 1 1 1\n\n  s 2 2 2 2 # x\n").unwrap();
        let at: Vec<_> = s.objects.iter().map(|o| (o.line, o.column)).collect();
        assert_eq!(at, [(2, 1), (3, 1), (5, 3)]);
        let e = parse_nff("s 0 0 0 1\r\ns 0 0 0 x\r\n").unwrap_err();
        assert_eq!((e.line, e.column), (2, 9), "{e}");
        // Columns count characters.
        let e = parse_nff("s 0 0\u{a0}0 1 é").unwrap_err();
        assert_eq!((e.line, e.column), (1, 11), "{e}");
    }

    #[test]
    fn hostile_inputs_never_panic() {
        let inputs = [
            "",
            "#",
            "v",
            "l",
            "l 1 2 3 4",
            "pp 3 1 2 3",
            "f",
            "\u{feff}s 1 2 3 4",
            "s 1e400 0 0 1",
            "p -3",
            "p 3.5",
            "résolution",
            "s\t1\t2\t3\t4 ü",
        ];
        for src in inputs {
            let r = std::panic::catch_unwind(|| parse_nff(src));
            assert!(r.is_ok(), "{src:?} panicked");
        }
        assert!(parse_nff("").unwrap().objects.is_empty());
        assert!(parse_nff("l 1 2 3 4").is_err());
    }
}

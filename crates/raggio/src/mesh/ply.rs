//! PLY (Stanford polygon file format, Turk 1994) meshes, ascii and binary, read with
//! the `ply-rs-bw` crate.
//!
//! Read: element `vertex` with `x y z` (required), `nx ny nz` (optional, all three),
//! and uv as `u v`, `s t`, `texture_u texture_v` or `texture_s texture_t` (optional);
//! element `face` with the list `vertex_indices` (or `vertex_index`). Polygons are
//! triangulated as fans; faces of fewer than three vertices are counted as degenerate.
//! Other elements and properties are ignored.

use super::{fan, try_collect, MeshError, MeshReport, TriangleMesh};
use crate::input::{self, Kind};
use ply_rs_bw::parser::{Parser, Reader};
use ply_rs_bw::ply::{BeginList, DefaultElement, PropertyAccess, PropertyAccessResult};
use std::io::{BufReader, Read};
use std::path::Path;

/// Reads the PLY file at `path`, of at most [`crate::scene::DEFAULT_TRIANGLES`]
/// triangles (see [`load_ply_within`]).
pub fn load_ply(path: &Path) -> Result<(TriangleMesh, MeshReport), MeshError> {
    load_ply_within(path, crate::scene::DEFAULT_TRIANGLES)
}

/// [`load_ply`] refusing a file whose header claims more than `max_triangles` faces or
/// vertices, before its payload is read, or whose faces make more triangles. The file is
/// opened through [`crate::input`].
pub fn load_ply_within(
    path: &Path,
    max_triangles: u64,
) -> Result<(TriangleMesh, MeshReport), MeshError> {
    let mut f = input::open(path, Kind::MESH)
        .map_err(|e| MeshError::new(format!("cannot open {}: {e}", path.display())))?;
    read_ply_within(&mut f, max_triangles)
}

/// The uv property pairs recognised, in order of preference.
const UV_NAMES: [(&str, &str); 4] = [
    ("u", "v"),
    ("s", "t"),
    ("texture_u", "texture_v"),
    ("texture_s", "texture_t"),
];

/// One vertex as read: the crate's typed-element interface fills fixed fields, so a
/// 1.3M-triangle binary file reads without a hash map per vertex (the crate's
/// `DefaultElement`, which took 2.9 s in release for the benchmark's mesh).
#[derive(Clone, Copy, Debug, Default)]
struct Vertex {
    /// x y z nx ny nz, then the eight uv names of [`UV_NAMES`] in order.
    values: [f32; 14],
}

/// The slot in [`Vertex::values`] of a property.
fn slot(name: &str) -> Option<usize> {
    match name {
        "x" => Some(0),
        "y" => Some(1),
        "z" => Some(2),
        "nx" => Some(3),
        "ny" => Some(4),
        "nz" => Some(5),
        _ => UV_NAMES.iter().enumerate().find_map(|(i, (u, v))| {
            if name == *u {
                Some(6 + 2 * i)
            } else if name == *v {
                Some(7 + 2 * i)
            } else {
                None
            }
        }),
    }
}

impl Vertex {
    #[inline]
    fn set(&mut self, name: &str, x: f32) -> PropertyAccessResult {
        match slot(name) {
            Some(i) => {
                self.values[i] = x;
                PropertyAccessResult::Set
            }
            None => PropertyAccessResult::Ignored,
        }
    }
}

impl PropertyAccess for Vertex {
    fn new() -> Self {
        Vertex::default()
    }
    fn set_char(&mut self, n: &str, x: i8) -> PropertyAccessResult {
        self.set(n, f32::from(x))
    }
    fn set_uchar(&mut self, n: &str, x: u8) -> PropertyAccessResult {
        self.set(n, f32::from(x))
    }
    fn set_short(&mut self, n: &str, x: i16) -> PropertyAccessResult {
        self.set(n, f32::from(x))
    }
    fn set_ushort(&mut self, n: &str, x: u16) -> PropertyAccessResult {
        self.set(n, f32::from(x))
    }
    fn set_int(&mut self, n: &str, x: i32) -> PropertyAccessResult {
        self.set(n, x as f32)
    }
    fn set_uint(&mut self, n: &str, x: u32) -> PropertyAccessResult {
        self.set(n, x as f32)
    }
    fn set_float(&mut self, n: &str, x: f32) -> PropertyAccessResult {
        self.set(n, x)
    }
    /// Doubles are rounded to f32, the mesh's storage precision.
    fn set_double(&mut self, n: &str, x: f64) -> PropertyAccessResult {
        self.set(n, x as f32)
    }
}

/// One face as read: its vertex index list.
#[derive(Clone, Debug, Default)]
struct Face {
    indices: Vec<u32>,
    /// Signed index lists, checked for negatives afterwards.
    signed: Vec<i32>,
    /// Whether an index list was found, and whether it had a non-integer type.
    found: bool,
    bad: bool,
}

fn is_index_list(name: &str) -> bool {
    name == "vertex_indices" || name == "vertex_index"
}

impl Face {
    fn set_list<T: Copy>(&mut self, name: &str, v: &[T], to: impl Fn(T) -> Option<u32>) {
        if is_index_list(name) {
            self.found = true;
            self.indices.clear();
            for &x in v {
                match to(x) {
                    Some(i) => self.indices.push(i),
                    None => self.bad = true,
                }
            }
        }
    }
}

impl PropertyAccess for Face {
    fn new() -> Self {
        Face::default()
    }
    fn begin_list_uint(&mut self, name: &str, _len: usize) -> BeginList<'_, u32> {
        if is_index_list(name) {
            self.found = true;
            BeginList::Fill(&mut self.indices)
        } else {
            BeginList::UseSetter
        }
    }
    fn begin_list_int(&mut self, name: &str, _len: usize) -> BeginList<'_, i32> {
        if is_index_list(name) {
            self.found = true;
            BeginList::Fill(&mut self.signed)
        } else {
            BeginList::UseSetter
        }
    }
    fn set_list_uchar(&mut self, n: &str, v: Vec<u8>) -> PropertyAccessResult {
        self.set_list(n, &v, |x| Some(u32::from(x)));
        PropertyAccessResult::Set
    }
    fn set_list_ushort(&mut self, n: &str, v: Vec<u16>) -> PropertyAccessResult {
        self.set_list(n, &v, |x| Some(u32::from(x)));
        PropertyAccessResult::Set
    }
    fn set_list_char(&mut self, n: &str, v: Vec<i8>) -> PropertyAccessResult {
        self.set_list(n, &v, |x| u32::try_from(x).ok());
        PropertyAccessResult::Set
    }
    fn set_list_short(&mut self, n: &str, v: Vec<i16>) -> PropertyAccessResult {
        self.set_list(n, &v, |x| u32::try_from(x).ok());
        PropertyAccessResult::Set
    }
    fn set_list_float(&mut self, n: &str, _: Vec<f32>) -> PropertyAccessResult {
        self.bad |= is_index_list(n);
        PropertyAccessResult::Set
    }
    fn set_list_double(&mut self, n: &str, _: Vec<f64>) -> PropertyAccessResult {
        self.bad |= is_index_list(n);
        PropertyAccessResult::Set
    }
}

/// An element raggio does not read (anything but `vertex` and `face`): parsed past and
/// kept as nothing. A `DefaultElement` keeps a map of every property of every element,
/// about a hundred bytes each, so a 50 MB file of one-byte `junk` elements took more
/// than 2 GB and aborted under a 2 GB limit; a vector of this zero-sized type takes no
/// memory however long.
struct Skipped;

impl PropertyAccess for Skipped {
    fn new() -> Self {
        Skipped
    }
}

fn invalid(e: ply_rs_bw::parser::ParseError) -> MeshError {
    MeshError {
        line: e.line(),
        message: format!("invalid PLY: {e}"),
    }
}

/// Reads a PLY mesh from `source`, of at most [`crate::scene::DEFAULT_TRIANGLES`]
/// triangles.
pub fn read_ply<R: Read>(source: &mut R) -> Result<(TriangleMesh, MeshReport), MeshError> {
    read_ply_within(source, crate::scene::DEFAULT_TRIANGLES)
}

/// The error for a PLY file of more than `max` `what`s.
fn too_many(what: &str, n: impl std::fmt::Display, max: u64) -> MeshError {
    MeshError::new(format!(
        "the file has {n} {what}, over the triangle budget ({max})"
    ))
}

/// [`read_ply`] within a budget of `max_triangles` (see [`load_ply_within`]).
pub fn read_ply_within<R: Read>(
    source: &mut R,
    max_triangles: u64,
) -> Result<(TriangleMesh, MeshReport), MeshError> {
    let mut reader = Reader::new(BufReader::with_capacity(1 << 16, source));
    let header = Parser::<DefaultElement>::new()
        .read_header(&mut reader)
        .map_err(invalid)?;
    // The header's counts are untrusted: checked before the payload is read (ply-rs
    // grows its vectors as it reads rather than reserving the count, but a true count
    // over the budget would still fill them).
    for (name, what) in [("vertex", "vertices"), ("face", "faces")] {
        if let Some(def) = header.elements.get(name) {
            if def.count as u64 > max_triangles {
                return Err(too_many(what, def.count, max_triangles));
            }
        }
    }
    let vertex_def = header
        .elements
        .get("vertex")
        .ok_or_else(|| MeshError::new("PLY file has no `vertex` element"))?;
    let has = |k: &str| vertex_def.properties.contains_key(k);
    for k in ["x", "y", "z"] {
        if !has(k) {
            return Err(MeshError::new(format!(
                "the `vertex` element has no property `{k}`"
            )));
        }
    }
    let with_normals = has("nx") && has("ny") && has("nz");
    let uv = UV_NAMES.iter().position(|(a, b)| has(a) && has(b));
    let mut vertices: Vec<Vertex> = Vec::new();
    let mut faces: Vec<Face> = Vec::new();
    for (name, def) in &header.elements {
        match name.as_str() {
            "vertex" => {
                vertices = Parser::<Vertex>::new()
                    .read_payload_for_element(&mut reader, def, &header)
                    .map_err(invalid)?
            }
            "face" => {
                faces = Parser::<Face>::new()
                    .read_payload_for_element(&mut reader, def, &header)
                    .map_err(invalid)?
            }
            _ => {
                Parser::<Skipped>::new()
                    .read_payload_for_element(&mut reader, def, &header)
                    .map_err(invalid)?;
            }
        }
    }
    let positions = try_collect(
        vertices
            .iter()
            .map(|v| [v.values[0], v.values[1], v.values[2]]),
        "vertices",
    )?;
    let normals = match with_normals {
        true => Some(try_collect(
            vertices
                .iter()
                .map(|v| [v.values[3], v.values[4], v.values[5]]),
            "normals",
        )?),
        false => None,
    };
    let uvs = match uv {
        Some(k) => {
            let (u, v) = (6 + 2 * k, 7 + 2 * k);
            Some(try_collect(
                vertices.iter().map(|x| [x.values[u], x.values[v]]),
                "uvs",
            )?)
        }
        None => None,
    };
    drop(vertices);
    let mut indices = Vec::new();
    indices
        .try_reserve_exact(faces.len())
        .map_err(|_| MeshError::new(format!("out of memory for {} triangles", faces.len())))?;
    let mut short = 0;
    let mut signed = Vec::new();
    for (f, face) in faces.iter().enumerate() {
        if !face.found {
            return Err(MeshError::new(format!(
                "face {f}: no `vertex_indices` list"
            )));
        }
        let poly: &[u32] = if face.signed.is_empty() {
            &face.indices
        } else {
            signed.clear();
            for &i in &face.signed {
                match u32::try_from(i) {
                    Ok(i) => signed.push(i),
                    Err(_) => {
                        return Err(MeshError::new(format!(
                            "face {f}: `vertex_indices` is not a list of non-negative integers"
                        )))
                    }
                }
            }
            &signed
        };
        if face.bad {
            return Err(MeshError::new(format!(
                "face {f}: `vertex_indices` is not a list of non-negative integers"
            )));
        }
        if poly.len() < 3 {
            short += 1;
        }
        if (indices.len() + poly.len().saturating_sub(2)) as u64 > max_triangles {
            return Err(too_many(
                "triangles (the faces' fans)",
                format!("more than {max_triangles}"),
                max_triangles,
            ));
        }
        fan(poly, &mut indices);
    }
    drop(faces);
    let (mesh, mut report) = TriangleMesh::new(positions, normals, uvs, indices)?;
    report.degenerate += short;
    Ok((mesh, report))
}

#[cfg(test)]
mod tests {
    use super::*;

    const ASCII: &str = "ply
format ascii 1.0
comment a unit square, one quad and one triangle
element vertex 5
property float x
property float y
property float z
property float nx
property float ny
property float nz
property float u
property float v
element face 2
property list uchar int vertex_indices
end_header
0 0 0 0 0 1 0 0
1 0 0 0 0 1 1 0
1 1 0 0 0 1 1 1
0 1 0 0 0 1 0 1
0.5 2 0 0 0 1 0.5 2
4 0 1 2 3
3 3 2 4
";

    #[test]
    fn ascii_with_normals_uvs_and_a_quad() {
        let (m, r) = read_ply(&mut ASCII.as_bytes()).unwrap();
        assert_eq!(r.degenerate, 0);
        assert_eq!(m.indices(), &[[0, 1, 2], [0, 2, 3], [3, 2, 4]]);
        assert_eq!(m.positions()[4], [0.5, 2.0, 0.0]);
        assert_eq!(m.normals().unwrap()[1], [0.0, 0.0, 1.0]);
        assert_eq!(m.uvs().unwrap()[2], [1.0, 1.0]);
    }

    /// A binary file written byte by byte: double positions, uint indices, no normals.
    fn binary_with(big_endian: bool) -> Vec<u8> {
        let order = if big_endian { "big" } else { "little" };
        let mut b = format!(
            "ply\nformat binary_{order}_endian 1.0\nelement vertex 3\n\
property double x\nproperty double y\nproperty double z\n\
element face 1\nproperty list uchar uint vertex_indices\nend_header\n"
        )
        .into_bytes();
        for p in [[0.0f64, 0.0, 1.0], [2.0, 0.0, 1.0], [0.0, 3.0, 1.0]] {
            for c in p {
                b.extend_from_slice(&if big_endian {
                    c.to_be_bytes()
                } else {
                    c.to_le_bytes()
                });
            }
        }
        b.push(3);
        for i in [0u32, 1, 2] {
            b.extend_from_slice(&if big_endian {
                i.to_be_bytes()
            } else {
                i.to_le_bytes()
            });
        }
        b
    }

    fn binary() -> Vec<u8> {
        binary_with(false)
    }

    #[test]
    fn binary_big_endian() {
        let (m, _) = read_ply(&mut binary_with(true).as_slice()).unwrap();
        assert_eq!(
            m.positions(),
            &[[0.0, 0.0, 1.0], [2.0, 0.0, 1.0], [0.0, 3.0, 1.0]]
        );
        assert_eq!(m.indices(), &[[0, 1, 2]]);
    }

    #[test]
    fn binary_little_endian_via_a_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("tri.ply");
        std::fs::write(&path, binary()).unwrap();
        let (m, _) = load_ply(&path).unwrap();
        assert_eq!(m.triangle_count(), 1);
        assert_eq!(m.positions()[2], [0.0, 3.0, 1.0]);
        assert!(m.normals().is_none() && m.uvs().is_none());
        // ascii through a file too.
        let path = dir.path().join("sq.ply");
        std::fs::write(&path, ASCII).unwrap();
        assert_eq!(load_ply(&path).unwrap().0.triangle_count(), 3);
    }

    #[test]
    fn malformed_inputs_are_errors_not_panics() {
        let bad: Vec<Vec<u8>> = vec![
            b"".to_vec(),
            b"not a ply\n".to_vec(),
            b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n".to_vec(),
            // Index out of range.
            ASCII.replace("3 3 2 4", "3 3 2 9").into_bytes(),
            // Negative index.
            ASCII.replace("3 3 2 4", "3 3 2 -1").into_bytes(),
            // A non-number.
            ASCII.replace("0.5 2 0", "0.5 zz 0").into_bytes(),
            // No y.
            b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float z\nend_header\n1 2\n".to_vec(),
            // Huge counts, truncated payload.
            b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n\x00\x00".to_vec(),
            // NaN coordinate.
            ASCII.replace("0.5 2 0", "0.5 nan 0").into_bytes(),
            binary()[..binary().len() - 3].to_vec(),
        ];
        for (i, b) in bad.iter().enumerate() {
            let r = std::panic::catch_unwind(|| read_ply(&mut b.as_slice()));
            let r = r.unwrap_or_else(|_| panic!("input {i} panicked"));
            assert!(r.is_err(), "input {i} was accepted");
        }
        assert!(load_ply(Path::new("/nonexistent/x.ply")).is_err());
    }
}

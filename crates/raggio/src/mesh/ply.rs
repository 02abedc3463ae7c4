//! PLY (Stanford polygon file format, Turk 1994) meshes, ascii and binary, read with
//! the `ply-rs-bw` crate.
//!
//! Read: element `vertex` with `x y z` (required), `nx ny nz` (optional, all three),
//! and uv as `u v`, `s t`, `texture_u texture_v` or `texture_s texture_t` (optional);
//! element `face` with the list `vertex_indices` (or `vertex_index`). Polygons are
//! triangulated as fans; faces of fewer than three vertices are counted as degenerate.
//! Other elements and properties are ignored.
//!
//! The header is read by `ply-rs-bw`; the body by decoders of our own, the ascii one
//! in parallel ([`ascii`], [`binary`]), which accept exactly what the crate's reader
//! accepts and read the same values. Whatever they would not read the same way (any
//! malformed input, and a few legal but odd layouts, see [`layout`]) is read again by
//! the crate's sequential reader, which also words every error: an error names the
//! same line, whatever the number of threads.

mod ascii;
mod binary;
mod layout;

use super::{fan, try_collect, MeshError, MeshReport, TriangleMesh};
use crate::input::{self, Kind};
use ply_rs_bw::parser::{Parser, Reader};
use ply_rs_bw::ply::{BeginList, DefaultElement, Encoding, PropertyAccess, PropertyAccessResult};
use std::io::{BufReader, Read};
use std::path::Path;

/// Files longer than this are read as a stream by the sequential reader instead of
/// being held in memory whole for the parallel decoders: a file within the triangle
/// budget can still be long (elements raggio skips), and memory should follow the
/// triangles, not the file.
const IN_MEMORY_MAX: u64 = 512 * input::MIB;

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
    if f.len_hint() > IN_MEMORY_MAX {
        return read_sequential(&mut f, max_triangles);
    }
    let bytes = f
        .read_all()
        .map_err(|e| MeshError::new(format!("invalid PLY: {e}")))?;
    parse_ply_within(&bytes, max_triangles)
}

/// What the body decoders read: the vertex arrays (normals and uvs empty when the
/// mesh has none), the fans' triangles and the number of faces of fewer than three
/// vertices.
#[derive(Default, Debug)]
struct Decoded {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    uvs: Vec<[f32; 2]>,
    triangles: Vec<[u32; 3]>,
    short: usize,
}

/// The PLY file `bytes`, of at most `max_triangles` triangles (see
/// [`load_ply_within`]): decoded in parallel on the current rayon pool where the
/// decoders can, else by the sequential reader. The result, error or mesh, is the
/// sequential reader's, for any number of threads.
pub fn parse_ply_within(
    bytes: &[u8],
    max_triangles: u64,
) -> Result<(TriangleMesh, MeshReport), MeshError> {
    parse_in_chunks(bytes, max_triangles, ascii::CHUNK)
}

/// [`parse_ply_within`] with ascii chunks of about `chunk` bytes (the tests make them
/// tiny, so that small files cross many chunk boundaries).
fn parse_in_chunks(
    bytes: &[u8],
    max_triangles: u64,
    chunk: usize,
) -> Result<(TriangleMesh, MeshReport), MeshError> {
    match decode(bytes, max_triangles, chunk) {
        Some(r) => r,
        None => read_sequential(&mut &bytes[..], max_triangles),
    }
}

/// The parallel decoders' reading of `bytes`, `None` where the sequential reader must
/// read it.
fn decode(
    bytes: &[u8],
    max_triangles: u64,
    chunk: usize,
) -> Option<Result<(TriangleMesh, MeshReport), MeshError>> {
    let mut body = bytes;
    let header = Parser::<DefaultElement>::new()
        .read_header(&mut Reader::new(&mut body))
        .ok()?;
    for name in ["vertex", "face"] {
        if header
            .elements
            .get(name)
            .is_some_and(|def| def.count as u64 > max_triangles)
        {
            return None;
        }
    }
    let layout = layout::layout(&header)?;
    let d = match header.encoding {
        Encoding::Ascii => ascii::decode(body, &layout, chunk)?,
        Encoding::BinaryLittleEndian => binary::decode(body, &layout, false)?,
        Encoding::BinaryBigEndian => binary::decode(body, &layout, true)?,
    };
    if d.triangles.len() as u64 > max_triangles {
        return Some(Err(too_many(
            "triangles (the faces' fans)",
            format!("more than {max_triangles}"),
            max_triangles,
        )));
    }
    let normals = layout.normals.then_some(d.normals);
    let uvs = layout.uv.map(|_| d.uvs);
    Some(
        TriangleMesh::new(d.positions, normals, uvs, d.triangles).map(|(mesh, mut report)| {
            report.degenerate += d.short;
            (mesh, report)
        }),
    )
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
    // ply-rs's message starts with its own "Line N: ", which [`MeshError`] gives
    // already ("line 12: invalid PLY: Line 12: …", issue 15).
    let text = e.to_string();
    let message = match e.line() {
        Some(l) => text
            .strip_prefix(&format!("Line {l}: "))
            .unwrap_or(&text)
            .to_owned(),
        None => text,
    };
    MeshError {
        line: e.line(),
        message: format!("invalid PLY: {message}"),
        array: None,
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

/// [`read_ply`] within a budget of `max_triangles` (see [`load_ply_within`]): the
/// source is read whole, then parsed by [`parse_ply_within`].
pub fn read_ply_within<R: Read>(
    source: &mut R,
    max_triangles: u64,
) -> Result<(TriangleMesh, MeshReport), MeshError> {
    let mut bytes = Vec::new();
    source
        .read_to_end(&mut bytes)
        .map_err(|e| MeshError::new(format!("invalid PLY: {e}")))?;
    parse_ply_within(&bytes, max_triangles)
}

/// The sequential reader, `ply-rs-bw`'s, over a stream: the reference the parallel
/// decoders agree with, and the reader of every file they leave to it.
fn read_sequential<R: Read>(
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

    /// A deterministic stream for the generated files (64-bit LCG).
    struct Lcg(u64);

    impl Lcg {
        fn next(&mut self) -> u64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            self.0 >> 33
        }
        fn below(&mut self, n: u64) -> u64 {
            self.next() % n
        }
        fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
            &v[self.below(v.len() as u64) as usize]
        }
    }

    /// The scalar types as the header names them.
    const TYPES: [&str; 8] = [
        "char", "uchar", "short", "ushort", "int", "uint", "float", "double",
    ];

    /// A number for a property of type `ty`, sometimes out of its range or in a form
    /// its parser refuses.
    fn number(r: &mut Lcg, ty: &str) -> String {
        match r.below(20) {
            0 => r
                .pick(&[
                    "-1",
                    "300",
                    "1.5",
                    "+7",
                    "007",
                    "1e3",
                    "-0",
                    "70000",
                    "4294967296",
                ])
                .to_string(),
            _ => match ty {
                "float" | "double" => {
                    let m = r.below(2_000_000) as f64 / 1000.0 - 1000.0;
                    match r.below(4) {
                        0 => format!("{m}"),
                        1 => format!("{m:e}"),
                        2 => format!("{}", m as i64),
                        _ => format!("{m:.7}"),
                    }
                }
                _ => format!("{}", r.below(100)),
            },
        }
    }

    /// A random ascii PLY file: random vertex properties and types, faces of 0–6
    /// vertices, an element raggio skips, blanks, tabs and CRLF, with a few bytes now
    /// and then changed to something the grammar may refuse; and whether no byte was.
    fn random_ascii(seed: u64) -> (Vec<u8>, bool) {
        let mut r = Lcg(seed);
        let nv = r.below(12) as usize + 3;
        let nf = r.below(12) as usize;
        let nj = r.below(3) as usize;
        let mut props: Vec<(String, &str)> = vec![];
        let mut names = vec!["x", "y", "z"];
        if r.below(2) == 0 {
            names.extend(["nx", "ny", "nz"]);
        }
        if r.below(2) == 0 {
            names.extend(*r.pick(&[["u", "v"], ["s", "t"], ["texture_u", "texture_v"]]));
        }
        if r.below(2) == 0 {
            names.push("red");
        }
        for n in names {
            let ty = if r.below(4) == 0 {
                *r.pick(&TYPES)
            } else {
                "float"
            };
            props.push((n.to_string(), ty));
        }
        let index_ty = *r.pick(&["int", "uint", "uchar", "ushort", "short", "char"]);
        let count_ty = *r.pick(&["uchar", "int", "ushort"]);
        let eol = *r.pick(&["\n", "\n", "\r\n", "\r\n", " \n", "\t\r\n"]);
        let mut s = format!("ply{eol}format ascii 1.0{eol}comment generated{eol}");
        s += &format!("element vertex {nv}{eol}");
        for (n, t) in &props {
            s += &format!("property {t} {n}{eol}");
        }
        let face_first = r.below(4) == 0;
        let face_header = format!(
            "element face {nf}{eol}property uchar flags{eol}property list {count_ty} {index_ty} vertex_indices{eol}"
        );
        let junk_header = format!("element junk {nj}{eol}property list uchar float w{eol}");
        let mut body_v = String::new();
        for _ in 0..nv {
            let sep = *r.pick(&[" ", " ", "\t", "  "]);
            let lead = *r.pick(&["", "", " ", "\t"]);
            let vals: Vec<String> = props.iter().map(|(_, t)| number(&mut r, t)).collect();
            body_v += &format!("{lead}{}{eol}", vals.join(sep));
        }
        let mut body_f = String::new();
        for _ in 0..nf {
            let k = r.below(7);
            let mut v = vec![format!("{}", r.below(3)), format!("{k}")];
            for _ in 0..k {
                v.push(if r.below(300) == 0 {
                    number(&mut r, "int")
                } else {
                    format!("{}", r.below(nv as u64))
                });
            }
            body_f += &format!("{}{eol}", v.join(" "));
        }
        let mut body_j = String::new();
        for _ in 0..nj {
            body_j += &format!("2 0.5 -1e-3{eol}");
        }
        if face_first {
            s += &face_header;
            s += &format!("element vertex_extra 0{eol}");
        }
        if !face_first {
            s += &face_header;
        }
        s += &junk_header;
        s += &format!("end_header{eol}");
        // The header declares face before vertex only when face_first; the bodies
        // follow the header's order (vertex is declared first otherwise).
        let order: Vec<&String> = if face_first {
            vec![&body_f, &body_v, &body_j]
        } else {
            vec![&body_v, &body_f, &body_j]
        };
        if face_first {
            // Move the vertex element after the faces in the header.
            let vhead: String = std::iter::once(format!("element vertex {nv}{eol}"))
                .chain(props.iter().map(|(n, t)| format!("property {t} {n}{eol}")))
                .collect();
            s = s.replacen(&vhead, "", 1);
            s = s.replacen(&format!("element vertex_extra 0{eol}"), &vhead, 1);
        }
        for b in order {
            s += b;
        }
        if r.below(3) == 0 {
            s += "trailing text the reader never reaches\n";
        }
        let mut bytes = s.into_bytes();
        if r.below(4) == 0 {
            // The last line without its line break.
            while bytes.last().is_some_and(|b| b"\r\n".contains(b)) {
                bytes.pop();
            }
        }
        let mut intact = true;
        for _ in 0..r.below(3) {
            if r.below(3) == 0 && !bytes.is_empty() {
                let at = r.below(bytes.len() as u64) as usize;
                bytes[at] = *r.pick(b"x-.e+9 \t\r\n\xff");
                intact = false;
            }
        }
        (bytes, intact)
    }

    /// The parallel decoders and the sequential reader agree on `bytes`: the same mesh
    /// and report, or the same error (message and line), for chunks of `chunk` bytes on
    /// pools of one and three threads. With `generated`, the file is one the generators
    /// wrote as they meant to (no byte changed afterwards).
    fn agree(bytes: &[u8], chunk: usize, generated: bool) {
        let want = read_sequential(&mut &bytes[..], 1000);
        // Every layout the generators make is one the decoders take: a file the
        // sequential reader accepts must not have been left to it. A changed byte may
        // make a layout the decoders leave on purpose (a misspelt `vertex_indices` in a
        // header of no faces, which the sequential reader accepts).
        if generated && want.is_ok() {
            assert!(
                decode(bytes, 1000, chunk).is_some(),
                "left to the sequential reader: {}",
                String::from_utf8_lossy(bytes)
            );
        }
        for threads in [1, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let got = pool.install(|| parse_in_chunks(bytes, 1000, chunk));
            assert_eq!(
                got,
                want,
                "{threads} threads, chunks of {chunk}: {}",
                String::from_utf8_lossy(bytes)
            );
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(400))]

        /// Random ascii files, valid and broken, in chunks of one byte to a few lines.
        #[test]
        fn ascii_decoder_is_the_sequential_reader(seed in proptest::num::u64::ANY, chunk in 1usize..200) {
            let (bytes, intact) = random_ascii(seed);
            agree(&bytes, chunk, intact);
        }

        /// Random binary files of either byte order, whole or cut short anywhere.
        #[test]
        fn binary_decoder_is_the_sequential_reader(seed in proptest::num::u64::ANY) {
            let b = random_binary(seed);
            agree(&b, 64, true);
            let cut = (seed as usize) % (b.len() + 1);
            agree(&b[..cut], 64, true);
        }
    }

    /// A scalar of header type `ty` holding `v`, in the byte order `big`.
    fn put(out: &mut Vec<u8>, ty: &str, v: f64, big: bool) {
        macro_rules! push {
            ($x:expr) => {{
                let x = $x;
                out.extend_from_slice(&if big {
                    x.to_be_bytes()
                } else {
                    x.to_le_bytes()
                });
            }};
        }
        match ty {
            "char" => push!(v as i8),
            "uchar" => push!(v as u8),
            "short" => push!(v as i16),
            "ushort" => push!(v as u16),
            "int" => push!(v as i32),
            "uint" => push!(v as u32),
            "float" => push!(v as f32),
            _ => push!(v),
        }
    }

    /// A random binary PLY file: random vertex types, a vertex list now and then,
    /// faces of 0–6 vertices with a scalar before the list, a skipped element, and a
    /// negative index or count now and then.
    fn random_binary(seed: u64) -> Vec<u8> {
        let mut r = Lcg(seed);
        let big = r.below(2) == 0;
        let nv = r.below(10) as usize + 3;
        let nf = r.below(10) as usize;
        let mut names = vec!["x", "y", "z"];
        if r.below(2) == 0 {
            names.extend(["nx", "ny", "nz"]);
        }
        if r.below(2) == 0 {
            names.extend(["s", "t"]);
        }
        let props: Vec<(&str, &str)> = names
            .into_iter()
            .map(|n| {
                (
                    n,
                    if r.below(3) == 0 {
                        *r.pick(&TYPES)
                    } else {
                        "float"
                    },
                )
            })
            .collect();
        let vertex_list = r.below(4) == 0;
        let index_ty = *r.pick(&["int", "uint", "uchar", "ushort", "short", "char"]);
        let count_ty = *r.pick(&["uchar", "char", "int", "ushort"]);
        let order = if big { "big" } else { "little" };
        let mut h = format!("ply\nformat binary_{order}_endian 1.0\nelement vertex {nv}\n");
        for (n, t) in &props {
            h += &format!("property {t} {n}\n");
        }
        if vertex_list {
            h += "property list uchar short extra\n";
        }
        h += &format!(
            "element face {nf}\nproperty float quality\nproperty list {count_ty} {index_ty} vertex_indices\n\
             element junk 2\nproperty double w\nend_header\n"
        );
        let mut b = h.into_bytes();
        for _ in 0..nv {
            for (_, t) in &props {
                let v = r.below(2000) as f64 / 16.0 - 60.0;
                put(&mut b, t, v, big);
            }
            if vertex_list {
                let k = r.below(3);
                put(&mut b, "uchar", k as f64, big);
                for _ in 0..k {
                    put(&mut b, "short", -5.0, big);
                }
            }
        }
        for _ in 0..nf {
            put(&mut b, "float", 0.25, big);
            let k = r.below(7);
            put(
                &mut b,
                count_ty,
                if r.below(40) == 0 { -1.0 } else { k as f64 },
                big,
            );
            for _ in 0..k {
                let i = if r.below(40) == 0 {
                    -2.0
                } else {
                    r.below(nv as u64) as f64
                };
                put(&mut b, index_ty, i, big);
            }
        }
        for _ in 0..2 {
            put(&mut b, "double", 1.5, big);
        }
        b
    }

    /// A file of 5000 vertices with one bad number deep in it, under chunks much
    /// smaller than the file: the error names the bad line, as the sequential reader
    /// does, and a second bad number further on does not change that.
    #[test]
    fn an_error_deep_in_the_file_names_its_line() {
        let mut s = String::from(
            "ply\nformat ascii 1.0\nelement vertex 5000\nproperty float x\nproperty float y\n\
             property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n",
        );
        for k in 0..5000 {
            s += &format!("{k} {} 0.5\n", k % 7);
        }
        s += "3 0 1 2\n";
        let header_lines = 9;
        let good = s.clone();
        // Line 9 + 3001 holds vertex 3000; line 9 + 4500 vertex 4499.
        let s = s.replacen("3000 4 0.5\n", "3000 4 0..5\n", 1).replacen(
            "4499 5 0.5\n",
            "4499 x 0.5\n",
            1,
        );
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let e = pool
            .install(|| parse_in_chunks(s.as_bytes(), 10_000, 4096))
            .unwrap_err();
        assert_eq!(e.line, Some(header_lines + 3001), "{e}");
        assert!(e.to_string().contains("0..5"), "{e}");
        // The line is said once (ply-rs's own "Line N: " is dropped; issue 15).
        assert_eq!(e.to_string().matches("3010").count(), 1, "{e}");
        assert!(!e.to_string().contains("Line"), "{e}");
        assert_eq!(e, read_sequential(&mut s.as_bytes(), 10_000).unwrap_err());
        // The good file is decoded by the parallel decoder, not left to the
        // sequential reader, and agrees with it.
        let body = &good.as_bytes()[good.find("end_header\n").unwrap() + 11..];
        let mut header = good.as_bytes();
        let h = Parser::<DefaultElement>::new()
            .read_header(&mut Reader::new(&mut header))
            .unwrap();
        let layout = layout::layout(&h).unwrap();
        let d = ascii::decode(body, &layout, 4096).expect("decoded in parallel");
        assert_eq!(d.positions.len(), 5000);
        assert_eq!(d.positions[4499], [4499.0, 5.0, 0.5]);
        assert_eq!(
            parse_in_chunks(good.as_bytes(), 10_000, 4096),
            read_sequential(&mut good.as_bytes(), 10_000)
        );
    }

    /// CRLF line ends, tabs, blanks around the numbers, comments in the header, a last
    /// line without its line break, and a float that rounds differently through `f64`:
    /// all read as the sequential reader reads them.
    #[test]
    fn ascii_forms_the_grammar_allows() {
        let s =
            "ply\r\nformat ascii 1.0\r\ncomment one\r\nelement vertex 3\r\nproperty float x\r\n\
                 property double y\r\nproperty int z\r\nelement face 1\r\n\
                 property list uchar uint vertex_indices\r\nend_header\r\n\
                 \t2.000000119209289550781250000000001\t2.000000119209289550781250000000001 -3 \r\n1e0 0 0\r\n  +0 1 +0\r\n3 0 1 2";
        let (m, _) = parse_in_chunks(s.as_bytes(), 10, 1).unwrap();
        // Just above the midpoint of 2 and the next f32: a float rounds up; a double
        // rounds to the midpoint first and then to even, as the sequential reader's
        // `f64` parse and `as f32` do.
        assert_eq!(m.positions()[0], [2.000_000_2f32, 2.0, -3.0]);
        assert_eq!(
            (m, ()),
            (read_sequential(&mut s.as_bytes(), 10).unwrap().0, ())
        );
        // A lone CR inside a line, or a blank line where an element belongs, is the
        // sequential reader's error.
        for bad in [s.replace("1e0 0 0", "1e0\r0 0"), s.replace("1e0 0 0", "")] {
            let e = parse_in_chunks(bad.as_bytes(), 10, 1).unwrap_err();
            assert_eq!(e, read_sequential(&mut bad.as_bytes(), 10).unwrap_err());
        }
    }

    /// The dragon-sized case in miniature: a binary file decodes to what the sequential
    /// reader gives, in both byte orders.
    #[test]
    fn binary_decoder_reads_both_byte_orders() {
        for big in [false, true] {
            let b = binary_with(big);
            let body = &b[b.windows(11).position(|w| w == b"end_header\n").unwrap() + 11..];
            let mut header = b.as_slice();
            let h = Parser::<DefaultElement>::new()
                .read_header(&mut Reader::new(&mut header))
                .unwrap();
            let d = binary::decode(body, &layout::layout(&h).unwrap(), big).expect("decoded");
            assert_eq!(d.triangles, vec![[0, 1, 2]]);
            assert_eq!(
                parse_ply_within(&b, 10),
                read_sequential(&mut b.as_slice(), 10)
            );
        }
    }
}

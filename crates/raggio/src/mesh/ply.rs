//! PLY (Stanford polygon file format, Turk 1994) meshes, ascii and binary, read with
//! the `ply-rs-bw` crate.
//!
//! Read: element `vertex` with `x y z` (required), `nx ny nz` (optional, all three),
//! and uv as `u v`, `s t`, `texture_u texture_v` or `texture_s texture_t` (optional);
//! element `face` with the list `vertex_indices` (or `vertex_index`). Polygons are
//! triangulated as fans; faces of fewer than three vertices are counted as degenerate.
//! Other elements and properties are ignored.

use super::{fan, MeshError, MeshReport, TriangleMesh};
use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::{DefaultElement, Property};
use std::io::Read;
use std::path::Path;

/// Reads the PLY file at `path`.
pub fn load_ply(path: &Path) -> Result<(TriangleMesh, MeshReport), MeshError> {
    let mut f = std::fs::File::open(path)
        .map_err(|e| MeshError::new(format!("cannot open {}: {e}", path.display())))?;
    read_ply(&mut f)
}

/// Reads a PLY mesh from `source`.
pub fn read_ply<R: Read>(source: &mut R) -> Result<(TriangleMesh, MeshReport), MeshError> {
    let ply = Parser::<DefaultElement>::new()
        .read_ply(source)
        .map_err(|e| MeshError {
            line: e.line(),
            message: format!("invalid PLY: {e}"),
        })?;
    let vertices = ply
        .payload
        .get("vertex")
        .ok_or_else(|| MeshError::new("PLY file has no `vertex` element"))?;
    let uv_names = [
        ("u", "v"),
        ("s", "t"),
        ("texture_u", "texture_v"),
        ("texture_s", "texture_t"),
    ];
    let first = vertices.first();
    let has = |k: &str| first.is_some_and(|v| v.contains_key(k));
    let with_normals = has("nx") && has("ny") && has("nz");
    let uv_keys = uv_names.iter().find(|(a, b)| has(a) && has(b));
    let mut positions = Vec::with_capacity(vertices.len());
    let mut normals = Vec::new();
    let mut uvs = Vec::new();
    for (i, v) in vertices.iter().enumerate() {
        let get = |k: &str| -> Result<f32, MeshError> {
            v.get(k)
                .and_then(scalar)
                .ok_or_else(|| MeshError::new(format!("vertex {i}: no numeric property `{k}`")))
        };
        positions.push([get("x")?, get("y")?, get("z")?]);
        if with_normals {
            normals.push([get("nx")?, get("ny")?, get("nz")?]);
        }
        if let Some((a, b)) = uv_keys {
            uvs.push([get(a)?, get(b)?]);
        }
    }
    let mut indices = Vec::new();
    let mut short = 0;
    if let Some(faces) = ply.payload.get("face") {
        for (f, face) in faces.iter().enumerate() {
            let list = face
                .get("vertex_indices")
                .or_else(|| face.get("vertex_index"))
                .ok_or_else(|| MeshError::new(format!("face {f}: no `vertex_indices` list")))?;
            let poly = list.to_u32_list().ok_or_else(|| {
                MeshError::new(format!(
                    "face {f}: `vertex_indices` is not a list of non-negative integers"
                ))
            })?;
            if poly.len() < 3 {
                short += 1;
            }
            fan(&poly, &mut indices);
        }
    }
    let (mesh, mut report) = TriangleMesh::new(
        positions,
        with_normals.then_some(normals),
        uv_keys.map(|_| uvs),
        indices,
    )?;
    report.degenerate += short;
    Ok((mesh, report))
}

/// A scalar property as f32 (PLY's usual vertex precision; doubles are rounded).
fn scalar(p: &Property) -> Option<f32> {
    p.to_f32_lossy()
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

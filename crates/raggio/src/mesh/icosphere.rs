//! The icosphere: an icosahedron whose faces are split into four, level times, with the
//! new vertices pushed out onto the unit sphere. Level `k` has `20·4ᵏ` triangles and
//! `10·4ᵏ + 2` vertices (level 8: 1 310 720 triangles, the benchmark mesh).
//!
//! Edge midpoints are cached by their edge, so every vertex exists once and both
//! triangles of an edge index the same vertices: the mesh is closed and consistently
//! oriented (counter-clockwise seen from outside), which the watertightness tests need.

use super::{try_collect, try_vec, MeshError, TriangleMesh};
use crate::math::Vec3;
use std::collections::HashMap;

/// The deepest level [`icosphere`] builds (≈ 335M triangles; the vertex count
/// `10·4ᵏ + 2` still fits a `u32`).
pub const MAX_LEVEL: u32 = 12;

/// The unit icosphere at subdivision `level`, with unit vertex normals (the positions
/// themselves) and no uvs. Errors for `level > MAX_LEVEL`.
pub fn icosphere(level: u32) -> Result<TriangleMesh, MeshError> {
    if level > MAX_LEVEL {
        return Err(MeshError::new(format!(
            "icosphere level {level} is above the maximum {MAX_LEVEL}"
        )));
    }
    // The 12 vertices (±1, ±φ, 0) and their cyclic permutations, and the 20 faces
    // wound counter-clockwise from outside (after A. Kahler's widely used table).
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut verts: Vec<Vec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
    .collect();
    let mut faces: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..level {
        let oom = || MeshError::new(format!("out of memory for {} triangles", faces.len() * 4));
        let mut cache: HashMap<u64, u32> = HashMap::new();
        cache.try_reserve(faces.len() * 3 / 2).map_err(|_| oom())?;
        let mut next = try_vec(faces.len() * 4, "triangles")?;
        verts
            .try_reserve_exact(faces.len() * 3 / 2)
            .map_err(|_| oom())?;
        let mut mid = |a: u32, b: u32, verts: &mut Vec<Vec3>| -> u32 {
            let key = (u64::from(a.min(b)) << 32) | u64::from(a.max(b));
            *cache.entry(key).or_insert_with(|| {
                verts.push(((verts[a as usize] + verts[b as usize]) * 0.5).normalize());
                (verts.len() - 1) as u32
            })
        };
        for [a, b, c] in faces {
            let ab = mid(a, b, &mut verts);
            let bc = mid(b, c, &mut verts);
            let ca = mid(c, a, &mut verts);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        faces = next;
    }
    let positions = try_collect(
        verts.iter().map(|v| [v.x as f32, v.y as f32, v.z as f32]),
        "vertices",
    )?;
    drop(verts);
    let mut normals = try_vec(positions.len(), "normals")?;
    normals.extend_from_slice(&positions);
    let (mesh, _) = TriangleMesh::new(positions, Some(normals), None, faces)?;
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every undirected edge with the number of faces using it in each direction.
    fn edge_uses(m: &TriangleMesh) -> HashMap<(u32, u32), (u32, u32)> {
        let mut e: HashMap<(u32, u32), (u32, u32)> = HashMap::new();
        for &[a, b, c] in m.indices() {
            for (p, q) in [(a, b), (b, c), (c, a)] {
                let slot = e.entry((p.min(q), p.max(q))).or_default();
                if p < q {
                    slot.0 += 1;
                } else {
                    slot.1 += 1;
                }
            }
        }
        e
    }

    #[test]
    fn counts_euler_characteristic_and_closed_orientation() {
        for k in 0..=3 {
            let m = icosphere(k).unwrap();
            let f = m.triangle_count();
            let v = m.positions().len();
            assert_eq!(f, 20 * 4usize.pow(k));
            assert_eq!(v, 10 * 4usize.pow(k) + 2);
            let edges = edge_uses(&m);
            // V − E + F = 2 for a sphere.
            assert_eq!(v as i64 - edges.len() as i64 + f as i64, 2, "level {k}");
            // Every edge is shared by exactly two faces, traversed once each way.
            assert!(edges.values().all(|&u| u == (1, 1)), "level {k}");
            // No duplicated vertex positions.
            let mut seen = std::collections::HashSet::new();
            assert!(m
                .positions()
                .iter()
                .all(|p| seen.insert(p.map(f32::to_bits))));
        }
    }

    #[test]
    fn vertices_on_the_sphere_and_faces_wound_outward() {
        let m = icosphere(2).unwrap();
        for p in m.positions() {
            let r = Vec3::new(p[0].into(), p[1].into(), p[2].into()).length();
            assert!((r - 1.0).abs() < 1e-6);
        }
        for t in 0..m.triangle_count() {
            let [a, b, c] = m.vertices(t);
            assert!((b - a).cross(c - a).dot(m.centroid(t)) > 0.0, "face {t}");
        }
    }

    #[test]
    fn level_limit() {
        assert!(icosphere(MAX_LEVEL + 1).is_err());
    }
}

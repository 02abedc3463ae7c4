//! A rectangular grid of `nx × ny` quads over `[0, 1]²` in the plane z = 0, each split
//! into two triangles: `(nx + 1)(ny + 1)` shared vertices, `2·nx·ny` triangles, normal
//! +z and uv = (x, y). A flat test mesh with many interior edges and vertices.

use super::{try_vec, MeshError, TriangleMesh};

/// The grid of `nx × ny` cells. Errors for a zero size or more than 2³² − 1 vertices.
pub fn grid(nx: u32, ny: u32) -> Result<TriangleMesh, MeshError> {
    if nx == 0 || ny == 0 {
        return Err(MeshError::new("a grid needs at least one cell each way"));
    }
    let (w, h) = (u64::from(nx) + 1, u64::from(ny) + 1);
    if w.checked_mul(h).is_none_or(|n| n > u64::from(u32::MAX)) {
        return Err(MeshError::new("more than 2^32 − 1 vertices"));
    }
    let n = (w * h) as usize;
    let mut positions = try_vec(n, "vertices")?;
    let mut uvs = try_vec(n, "uvs")?;
    for j in 0..=ny {
        for i in 0..=nx {
            // i/nx in f64, then rounded once to f32.
            let (x, y) = (
                (f64::from(i) / f64::from(nx)) as f32,
                (f64::from(j) / f64::from(ny)) as f32,
            );
            positions.push([x, y, 0.0]);
            uvs.push([x, y]);
        }
    }
    let at = |i: u32, j: u32| j * (nx + 1) + i;
    let mut indices = try_vec(2 * nx as usize * ny as usize, "triangles")?;
    for j in 0..ny {
        for i in 0..nx {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            // Counter-clockwise seen from +z.
            indices.push([a, b, c]);
            indices.push([a, c, d]);
        }
    }
    let mut normals = try_vec(n, "normals")?;
    normals.resize(n, [0.0, 0.0, 1.0]);
    let (mesh, _) = TriangleMesh::new(positions, Some(normals), Some(uvs), indices)?;
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;
    use std::collections::HashMap;

    #[test]
    fn counts_euler_characteristic_and_edge_sharing() {
        let (nx, ny) = (7u32, 5u32);
        let m = grid(nx, ny).unwrap();
        let v = m.positions().len();
        let f = m.triangle_count();
        assert_eq!(v, 8 * 6);
        assert_eq!(f, 2 * 35);
        let mut uses: HashMap<(u32, u32), u32> = HashMap::new();
        for &[a, b, c] in m.indices() {
            for (p, q) in [(a, b), (b, c), (c, a)] {
                *uses.entry((p.min(q), p.max(q))).or_default() += 1;
            }
        }
        // A disc: V − E + F = 1.
        assert_eq!(v as i64 - uses.len() as i64 + f as i64, 1);
        // Boundary edges (2(nx + ny) of them) are used once, all others twice.
        let boundary = uses.values().filter(|&&u| u == 1).count();
        assert_eq!(boundary, 2 * (nx + ny) as usize);
        assert!(uses.values().all(|&u| u == 1 || u == 2));
        for t in 0..f {
            let [a, b, c] = m.vertices(t);
            assert!((b - a).cross(c - a).dot(Vec3::Z) > 0.0);
        }
    }

    #[test]
    fn zero_size_is_an_error() {
        assert!(grid(0, 3).is_err());
        assert!(grid(u32::MAX, u32::MAX).is_err());
    }
}

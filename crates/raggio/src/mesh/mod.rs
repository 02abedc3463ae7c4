//! Triangle meshes: shared vertex arrays, watertight intersection, procedural meshes and
//! the PLY, OBJ (+MTL) and NFF loaders.
//!
//! The scene uses it through [`crate::geometry::Mesh`] (`Geometry::Mesh`): a
//! [`TriangleMesh`] with its BVH over the triangles, traversed with one [`RayTri`] per
//! ray, the winner's surface from [`TriangleMesh::surface_at`]; the scene file's
//! `type = "mesh"` objects and the NFF import (`crate::scene`) build them.
//!
//! # Memory
//!
//! The budget is 64 bytes per triangle for mesh and BVH together. Vertices are
//! shared (a closed mesh has about half as many vertices as triangles) and stored as
//! `f32`, indices as `u32`: positions take 12 B per vertex, normals 12 B, uvs 8 B, and
//! each triangle 12 B of indices, so a closed mesh with normals and uvs costs about
//! 12 + (12 + 12 + 8)/2 = 28 B per triangle ([`TriangleMesh::memory_bytes`]), leaving
//! 36 B for the BVH (e.g. 32-byte f32-bounded nodes, ~1 node per triangle with leaves of
//! 2–4 triangles). Widening `f32` to `f64` is exact, and the intersection computes in
//! `f64`, so storage precision costs nothing in watertightness (see [`watertight`]);
//! it rounds the input coordinates to 24 bits, which is what PLY and OBJ files usually
//! carry anyway.

pub mod grid;
pub mod icosphere;
pub mod nff;
pub mod obj;
pub mod ply;
mod text;
pub mod watertight;

pub use watertight::{RayTri, TriHit};

use crate::hit::SurfacePoint;
use crate::math::{gamma, Aabb, Point3, Vec3};
use crate::ray::Ray;
use std::fmt;

/// Why a mesh could not be built or loaded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MeshError {
    /// The line of the input file at fault, when the format and the error give one.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
    /// Which of [`TriangleMesh::new`]'s arrays is at fault, when it is one of them: a
    /// caller that took the arrays from separate keys (the Python package's numpy
    /// meshes) names the key from it.
    pub array: Option<MeshArray>,
}

/// One of the arrays a [`TriangleMesh`] is built from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshArray {
    /// The vertex positions.
    Positions,
    /// The vertex normals.
    Normals,
    /// The vertex uvs.
    Uvs,
    /// The triangles' vertex indices.
    Indices,
}

impl MeshError {
    /// An error without a position.
    pub fn new(message: impl Into<String>) -> MeshError {
        MeshError {
            line: None,
            message: message.into(),
            array: None,
        }
    }

    /// An error in the array `array` of [`TriangleMesh::new`].
    fn in_array(array: MeshArray, message: impl Into<String>) -> MeshError {
        MeshError {
            array: Some(array),
            ..MeshError::new(message)
        }
    }
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "line {l}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for MeshError {}

/// An indexed triangle mesh with shared vertices.
///
/// Built only through [`TriangleMesh::new`], which validates it, so every index is in
/// range, every value finite and every triangle non-degenerate.
#[derive(Clone, Debug, PartialEq)]
pub struct TriangleMesh {
    positions: Vec<[f32; 3]>,
    normals: Option<Vec<[f32; 3]>>,
    uvs: Option<Vec<[f32; 2]>>,
    indices: Vec<[u32; 3]>,
}

/// What [`TriangleMesh::new`] dropped: triangles with a repeated vertex index or zero
/// area, which no ray can hit and which would only cost BVH space.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MeshReport {
    /// Triangles dropped as degenerate.
    pub degenerate: usize,
}

/// A hit on a mesh triangle, with what shading needs beyond [`SurfacePoint`].
///
/// `surface.normal` is the unit *geometric* normal (from the winding, `(p1 − p0) ×
/// (p2 − p0)`, flipped to the side of the shading normal when there is one, as pbrt-v4
/// §6.5.3 does), so that shadow-ray offsets and inside/outside tests use the true
/// surface; `shading_normal` is the interpolated vertex normal (Phong shading) or the
/// geometric one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshHit {
    /// Point, geometric normal, error bound, uv and local point.
    pub surface: SurfacePoint,
    /// The unit shading normal: interpolated vertex normals when the mesh has them.
    pub shading_normal: Vec3,
    /// The triangle hit.
    pub triangle: u32,
    /// The barycentrics of the hit point.
    pub barycentrics: [f64; 3],
}

#[inline]
fn widen(p: [f32; 3]) -> Vec3 {
    Vec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]))
}

impl TriangleMesh {
    /// Validates and builds a mesh.
    ///
    /// Errors: an index out of range, a non-finite position, normal or uv, a normal or
    /// uv array whose length differs from that of the positions, or more than `u32::MAX`
    /// vertices. Degenerate triangles (a repeated index, or zero area in f64) are
    /// dropped and counted in the report. A mesh with no triangle left is valid (and
    /// empty: [`TriangleMesh::bounds`] is `None`).
    pub fn new(
        positions: Vec<[f32; 3]>,
        normals: Option<Vec<[f32; 3]>>,
        uvs: Option<Vec<[f32; 2]>>,
        indices: Vec<[u32; 3]>,
    ) -> Result<(TriangleMesh, MeshReport), MeshError> {
        use rayon::prelude::*;
        if u32::try_from(positions.len()).is_err() {
            return Err(MeshError::in_array(
                MeshArray::Positions,
                "more than 2^32 − 1 vertices",
            ));
        }
        // Each check finds the first fault in order (`position_first`), so the message
        // is the same for any number of threads.
        let finite = |p: &[f32]| p.iter().all(|c| c.is_finite());
        if let Some(i) = positions.par_iter().position_first(|p| !finite(p)) {
            // A file's 1e300 is finite, but infinite once rounded to f32.
            return Err(MeshError::in_array(MeshArray::Positions, format!(
                "vertex {i}: position is not finite (vertices are 32-bit floats, at most {:e} in magnitude)",
                f32::MAX
            )));
        }
        if let Some(n) = &normals {
            if n.len() != positions.len() {
                return Err(MeshError::in_array(
                    MeshArray::Normals,
                    format!("{} normals for {} vertices", n.len(), positions.len()),
                ));
            }
            if let Some(i) = n.par_iter().position_first(|p| !finite(p)) {
                return Err(MeshError::in_array(
                    MeshArray::Normals,
                    format!("vertex {i}: normal is not finite"),
                ));
            }
        }
        if let Some(t) = &uvs {
            if t.len() != positions.len() {
                return Err(MeshError::in_array(
                    MeshArray::Uvs,
                    format!("{} uvs for {} vertices", t.len(), positions.len()),
                ));
            }
            if let Some(i) = t.par_iter().position_first(|p| !finite(p)) {
                return Err(MeshError::in_array(
                    MeshArray::Uvs,
                    format!("vertex {i}: uv is not finite"),
                ));
            }
        }
        let n = positions.len();
        let proper = |tri: &[u32; 3]| {
            if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
                return false;
            }
            let [a, b, c] = tri.map(|i| widen(positions[i as usize]));
            (b - a).cross(c - a).length_squared() != 0.0
        };
        // One pass over the triangles, in chunks whose results are joined in order: the
        // first chunk with an index out of range names the first such triangle, and
        // the kept triangles stay in file order.
        let pieces: Vec<Result<Vec<[u32; 3]>, usize>> = indices
            .par_chunks(TRIANGLES_PER_TASK)
            .enumerate()
            .map(|(c, chunk)| {
                let mut keep = Vec::with_capacity(chunk.len());
                for (k, tri) in chunk.iter().enumerate() {
                    if tri.iter().any(|&i| i as usize >= n) {
                        return Err(c * TRIANGLES_PER_TASK + k);
                    }
                    if proper(tri) {
                        keep.push(*tri);
                    }
                }
                Ok(keep)
            })
            .collect();
        let mut total = 0;
        for p in &pieces {
            match p {
                Ok(keep) => total += keep.len(),
                Err(f) => {
                    let bad = indices[*f]
                        .iter()
                        .find(|&&i| i as usize >= n)
                        .copied()
                        .unwrap_or(0);
                    return Err(MeshError::in_array(
                        MeshArray::Indices,
                        format!(
                        "triangle {f}: vertex index {bad} out of range (there are {n} vertices)"
                    ),
                    ));
                }
            }
        }
        let report = MeshReport {
            degenerate: indices.len() - total,
        };
        drop(indices);
        let mut kept = try_vec(total, "triangles")?;
        for keep in pieces.into_iter().flatten() {
            kept.extend_from_slice(&keep);
        }
        Ok((
            TriangleMesh {
                positions,
                normals,
                uvs,
                indices: kept,
            },
            report,
        ))
    }

    /// The vertex positions.
    pub fn positions(&self) -> &[[f32; 3]] {
        &self.positions
    }

    /// The vertex normals, if the mesh has them (not necessarily unit length).
    pub fn normals(&self) -> Option<&[[f32; 3]]> {
        self.normals.as_deref()
    }

    /// The vertex uvs, if the mesh has them.
    pub fn uvs(&self) -> Option<&[[f32; 2]]> {
        self.uvs.as_deref()
    }

    /// The triangles, as counter-clockwise (seen from outside) vertex index triples.
    pub fn indices(&self) -> &[[u32; 3]] {
        &self.indices
    }

    /// The number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }

    /// The three vertices of triangle `tri`, widened to f64.
    #[inline]
    pub fn vertices(&self, tri: usize) -> [Point3; 3] {
        self.indices[tri].map(|i| widen(self.positions[i as usize]))
    }

    /// The box around triangle `tri` (exact: the f32 corners widened).
    pub fn triangle_bounds(&self, tri: usize) -> Aabb {
        box_of(self.vertices(tri))
    }

    /// The centroid of triangle `tri`, the split key of a BVH builder.
    pub fn centroid(&self, tri: usize) -> Point3 {
        centroid_of(self.vertices(tri))
    }

    /// [`TriangleMesh::triangle_bounds`] and [`TriangleMesh::centroid`], reading the
    /// corners once.
    pub fn bounds_and_centroid(&self, tri: usize) -> (Aabb, Point3) {
        let v = self.vertices(tri);
        (box_of(v), centroid_of(v))
    }

    /// The box around all triangles, `None` when there are none.
    pub fn bounds(&self) -> Option<Aabb> {
        (0..self.indices.len())
            .map(|t| self.triangle_bounds(t))
            .reduce(|a, b| a.union(&b))
    }

    /// Heap bytes of the mesh's arrays (the figure the 64-bytes-per-triangle budget
    /// counts).
    pub fn memory_bytes(&self) -> usize {
        use std::mem::size_of;
        self.positions.len() * size_of::<[f32; 3]>()
            + self
                .normals
                .as_ref()
                .map_or(0, |n| n.len() * size_of::<[f32; 3]>())
            + self
                .uvs
                .as_ref()
                .map_or(0, |t| t.len() * size_of::<[f32; 2]>())
            + self.indices.len() * size_of::<[u32; 3]>()
    }

    /// The nearest hit of `ray` in `[t_min, t_max]` over all triangles, by brute force:
    /// the reference for a BVH and the benchmark's baseline.
    pub fn intersect_brute(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<(u32, TriHit)> {
        let rt = RayTri::new(ray)?;
        let mut best = None;
        let mut t_max = t_max;
        for tri in 0..self.indices.len() {
            let [a, b, c] = self.vertices(tri);
            if let Some(h) = rt.intersect(a, b, c, t_min, t_max) {
                t_max = h.t;
                best = Some((tri as u32, h));
            }
        }
        best
    }

    /// Whether any triangle is hit in `[t_min, t_max]` (the shadow-ray query).
    pub fn occludes_brute(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        let Some(rt) = RayTri::new(ray) else {
            return false;
        };
        (0..self.indices.len()).any(|tri| {
            let [a, b, c] = self.vertices(tri);
            rt.intersect(a, b, c, t_min, t_max).is_some()
        })
    }

    /// The surface at a hit on triangle `tri` with barycentrics `hit.b`.
    ///
    /// The point is interpolated from the vertices rather than computed as `o + t d`,
    /// which bounds its error by γ₇ Σ|bᵢ pᵢ| independently of `t` (pbrt-v4 §6.8.4).
    /// uv is interpolated from the vertex uvs or, without them, is the barycentric
    /// parameterisation `(b1 + b2, b2)` of pbrt-v4's default uvs (0,0), (1,0), (1,1).
    ///
    /// Inlined, so that a caller keeping only [`MeshHit::surface`] builds it in place
    /// rather than copying it out of the whole record.
    #[inline]
    pub fn surface_at(&self, _ray: &Ray, tri: u32, hit: &TriHit) -> MeshHit {
        let idx = self.indices[tri as usize];
        let [p0, p1, p2] = idx.map(|i| widen(self.positions[i as usize]));
        let [b0, b1, b2] = hit.b;
        let point = p0 * b0 + p1 * b1 + p2 * b2;
        let error = ((p0 * b0).abs() + (p1 * b1).abs() + (p2 * b2).abs()) * gamma(7);
        // Non-degenerate by construction, so the cross product is non-zero.
        let mut normal = (p1 - p0).cross(p2 - p0).normalize();
        let shading_normal = match &self.normals {
            Some(ns) => {
                let [n0, n1, n2] = idx.map(|i| widen(ns[i as usize]));
                match (n0 * b0 + n1 * b1 + n2 * b2).try_normalize() {
                    Some(ns) => {
                        if normal.dot(ns) < 0.0 {
                            normal = -normal;
                        }
                        ns
                    }
                    None => normal,
                }
            }
            None => normal,
        };
        let uv = match &self.uvs {
            Some(t) => {
                let [t0, t1, t2] = idx.map(|i| t[i as usize].map(f64::from));
                [
                    t0[0] * b0 + t1[0] * b1 + t2[0] * b2,
                    t0[1] * b0 + t1[1] * b1 + t2[1] * b2,
                ]
            }
            None => [b1 + b2, b2],
        };
        MeshHit {
            surface: SurfacePoint {
                point,
                normal,
                shading_normal,
                error,
                uv,
                local: point,
            },
            shading_normal,
            triangle: tri,
            barycentrics: hit.b,
        }
    }

    /// Appends `other`'s triangles and vertices, offsetting its indices (used to merge
    /// OBJ groups that share a material). Normals and uvs survive only when both have
    /// them.
    pub(crate) fn append(&mut self, other: TriangleMesh) -> Result<(), MeshError> {
        if u32::try_from(self.positions.len() + other.positions.len()).is_err() {
            return Err(MeshError::in_array(
                MeshArray::Positions,
                "more than 2^32 − 1 vertices",
            ));
        }
        let base = self.positions.len() as u32;
        self.positions.extend_from_slice(&other.positions);
        self.normals = match (self.normals.take(), other.normals) {
            (Some(mut a), Some(b)) => {
                a.extend(b);
                Some(a)
            }
            _ => None,
        };
        self.uvs = match (self.uvs.take(), other.uvs) {
            (Some(mut a), Some(b)) => {
                a.extend(b);
                Some(a)
            }
            _ => None,
        };
        self.indices
            .extend(other.indices.iter().map(|t| t.map(|i| i + base)));
        Ok(())
    }
}

/// Triangles validated per parallel task in [`TriangleMesh::new`].
const TRIANGLES_PER_TASK: usize = 1 << 14;

/// An empty vector with room for `n` items, or the error that memory ran out for the
/// `n` `what`s: the big arrays of a mesh are reserved this way, so that a mesh within the
/// budget but beyond the memory available is an error, not an abort.
pub(crate) fn try_vec<T>(n: usize, what: &str) -> Result<Vec<T>, MeshError> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| MeshError::new(format!("out of memory for {n} {what}")))?;
    Ok(v)
}

/// The items of `iter` in a vector reserved with [`try_vec`].
pub(crate) fn try_collect<T>(
    iter: impl ExactSizeIterator<Item = T>,
    what: &str,
) -> Result<Vec<T>, MeshError> {
    let mut v = try_vec(iter.len(), what)?;
    v.extend(iter);
    Ok(v)
}

/// Triangulates polygon `poly` (vertex indices in order) as a fan from its first vertex,
/// which is exact for the convex polygons PLY, OBJ and NFF files hold.
pub(crate) fn fan(poly: &[u32], out: &mut Vec<[u32; 3]>) {
    for k in 1..poly.len().saturating_sub(1) {
        out.push([poly[0], poly[k], poly[k + 1]]);
    }
}

/// The box around a triangle's corners.
#[inline]
fn box_of([a, b, c]: [Point3; 3]) -> Aabb {
    Aabb::new(a, a).include(b).include(c)
}

/// A triangle's centroid.
#[inline]
fn centroid_of([a, b, c]: [Point3; 3]) -> Point3 {
    (a + b + c) / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad() -> (Vec<[f32; 3]>, Vec<[u32; 3]>) {
        (
            vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0],
            ],
            vec![[0, 1, 2], [0, 2, 3]],
        )
    }

    #[test]
    fn validation_rejects_bad_input() {
        let (p, _) = quad();
        let e = TriangleMesh::new(p.clone(), None, None, vec![[0, 1, 4]]).unwrap_err();
        assert!(e.message.contains("out of range"), "{e}");
        let mut q = p.clone();
        q[1][2] = f32::NAN;
        assert!(TriangleMesh::new(q, None, None, vec![[0, 1, 2]]).is_err());
        assert!(TriangleMesh::new(p.clone(), Some(vec![[0.0; 3]; 3]), None, vec![]).is_err());
        assert!(
            TriangleMesh::new(p.clone(), None, Some(vec![[f32::INFINITY, 0.0]; 4]), vec![])
                .is_err()
        );
    }

    /// Across the parallel tasks' chunks: the first bad triangle in order is the one
    /// named, and the kept triangles keep their order, on one thread or three.
    #[test]
    fn validation_in_parallel_reports_the_first_fault_in_order() {
        let n = 3 * TRIANGLES_PER_TASK + 17;
        let positions: Vec<[f32; 3]> = (0..n + 2)
            .map(|k| [k as f32, (k % 5) as f32, 0.0])
            .collect();
        let mut tris: Vec<[u32; 3]> = (0..n as u32).map(|k| [k, k + 1, k + 2]).collect();
        // Degenerate: a repeated index, and three collinear points (k % 5 steps by 1).
        tris[5] = [5, 5, 6];
        let pool = |t| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap()
        };
        let build = |t, tris: Vec<[u32; 3]>| {
            pool(t).install(|| TriangleMesh::new(positions.clone(), None, None, tris))
        };
        let (one, r1) = build(1, tris.clone()).unwrap();
        let (three, r3) = build(3, tris.clone()).unwrap();
        assert_eq!((&one, r1), (&three, r3));
        assert!(r1.degenerate >= 1);
        assert!(
            one.indices().windows(2).all(|w| w[0][0] < w[1][0]),
            "order kept"
        );
        tris[2 * TRIANGLES_PER_TASK + 3][1] = n as u32 + 9;
        tris[TRIANGLES_PER_TASK + 1][2] = n as u32 + 7;
        for t in [1, 3] {
            let e = build(t, tris.clone()).unwrap_err();
            let f = TRIANGLES_PER_TASK + 1;
            assert_eq!(
                e.message,
                format!(
                    "triangle {f}: vertex index {} out of range (there are {} vertices)",
                    n + 7,
                    n + 2
                )
            );
        }
    }

    #[test]
    fn degenerate_triangles_are_dropped_and_counted() {
        let (mut p, mut i) = quad();
        p.push([2.0, 0.0, 0.0]); // collinear with 0 and 1
        i.push([0, 0, 1]);
        i.push([0, 1, 4]);
        let (m, r) = TriangleMesh::new(p, None, None, i).unwrap();
        assert_eq!(r.degenerate, 2);
        assert_eq!(m.triangle_count(), 2);
        assert_eq!(
            m.bounds(),
            Some(Aabb::new(Vec3::ZERO, Vec3::new(1.0, 1.0, 0.0)))
        );
        assert_eq!(m.centroid(0), Vec3::new(2.0, 1.0, 0.0) / 3.0);
    }

    #[test]
    fn surface_point_normals_uv_and_error() {
        let (p, i) = quad();
        let normals = vec![
            [0.0, 0.0, 2.0],
            [1.0, 0.0, 1.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, 1.0],
        ];
        let uvs = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let (m, _) = TriangleMesh::new(p.clone(), Some(normals), Some(uvs), i.clone()).unwrap();
        let ray = Ray::new(Vec3::new(0.75, 0.25, 1.0), Vec3::new(0.0, 0.0, -1.0));
        let (tri, h) = m.intersect_brute(&ray, 1e-9, f64::INFINITY).unwrap();
        assert_eq!(tri, 0);
        assert_eq!(h.t, 1.0);
        let s = m.surface_at(&ray, tri, &h);
        assert_eq!(s.surface.point, Vec3::new(0.75, 0.25, 0.0));
        assert_eq!(s.surface.normal, Vec3::Z);
        assert_eq!(s.surface.uv, [0.75, 0.25]);
        // b = (0.25, 0.5, 0.25): n = 0.25(0,0,2) + 0.5(1,0,1) + 0.25(0,0,1) = (0.5, 0, 1.25).
        let expected = Vec3::new(0.5, 0.0, 1.25).normalize();
        assert!((s.shading_normal - expected).length() < 1e-15);
        // The true point lies within the error bound.
        let e = s.surface.error;
        assert!(e.x >= 0.0 && e.x < 1e-14 && (s.surface.point.x - 0.75).abs() <= e.x);
        // Without normals and uvs: the geometric normal and the default uv.
        let (m, _) = TriangleMesh::new(p, None, None, i).unwrap();
        let s = m.surface_at(&ray, tri, &h);
        assert_eq!(s.shading_normal, Vec3::Z);
        assert_eq!(s.surface.uv, [0.75, 0.25]);
    }

    #[test]
    fn geometric_normal_follows_the_shading_side() {
        let (p, i) = quad();
        let (m, _) = TriangleMesh::new(p, Some(vec![[0.0, 0.0, -1.0]; 4]), None, i).unwrap();
        let ray = Ray::new(Vec3::new(0.75, 0.25, 1.0), Vec3::new(0.0, 0.0, -1.0));
        let (tri, h) = m.intersect_brute(&ray, 1e-9, f64::INFINITY).unwrap();
        let s = m.surface_at(&ray, tri, &h);
        assert_eq!(s.surface.normal, -Vec3::Z);
        assert_eq!(s.shading_normal, -Vec3::Z);
    }

    #[test]
    fn nearest_of_two_layers_and_occlusion() {
        let p = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 1.0],
            [0.0, 1.0, 1.0],
        ];
        let (m, _) = TriangleMesh::new(p, None, None, vec![[0, 1, 2], [3, 4, 5]]).unwrap();
        let ray = Ray::new(Vec3::new(0.2, 0.2, 3.0), Vec3::new(0.0, 0.0, -1.0));
        let (tri, h) = m.intersect_brute(&ray, 0.0, f64::INFINITY).unwrap();
        assert_eq!((tri, h.t), (1, 2.0));
        assert!(m.occludes_brute(&ray, 0.0, 2.5));
        assert!(!m.occludes_brute(&ray, 0.0, 1.5));
    }

    #[test]
    fn fan_triangulates_polygons() {
        let mut out = vec![];
        fan(&[4, 5, 6, 7, 8], &mut out);
        assert_eq!(out, vec![[4, 5, 6], [4, 6, 7], [4, 7, 8]]);
        fan(&[1, 2], &mut out);
        assert_eq!(out.len(), 3);
    }

    #[test]
    fn append_offsets_indices() {
        let (p, i) = quad();
        let (mut a, _) = TriangleMesh::new(p.clone(), None, None, i.clone()).unwrap();
        let (b, _) = TriangleMesh::new(p, None, None, i).unwrap();
        a.append(b).unwrap();
        assert_eq!(a.indices()[2], [4, 5, 6]);
        assert_eq!(a.positions().len(), 8);
    }
}

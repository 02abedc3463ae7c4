//! The memory budgets of a scene load: texels of images and triangles of meshes, checked
//! against the sizes files claim before anything is allocated for them
//! (`docs/scene-format.md`, *Limits*).
//!
//! The budgets are the caller's (the CLI's `--max-texels` and `--max-triangles`), never
//! the scene's: their point is that a hostile file cannot make the loader allocate more
//! than the user allowed, so a file cannot raise them.

use super::Warning;
use crate::texture::ImageMap;
use std::cell::RefCell;
use std::collections::{HashMap, HashSet};
use std::path::PathBuf;
use std::sync::Arc;

/// The default texel budget: 2²⁵ texels, one 8192 × 4096 environment map (12 bytes a
/// texel in memory, 15 while an 8-bit PNG is decoded).
pub const DEFAULT_TEXELS: u64 = 1 << 25;

/// The default triangle budget: 2²² triangles (an icosphere of level 8 has 1 310 720, a
/// `grid = [2048, 1024]` 4 194 304). A mesh with its hierarchy takes about 64 bytes a
/// triangle, and building it about twice that for a moment: at this budget, a mesh and
/// an image at the texel budget load together within a 2 GB address space.
pub const DEFAULT_TRIANGLES: u64 = 1 << 22;

/// What a scene load may allocate for the images and meshes it reads, over the whole
/// scene (every image texture and environment map, every distinct mesh).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// The most texels of all images together.
    pub texels: u64,
    /// The most triangles of all meshes together (and the most vertices of one mesh).
    pub triangles: u64,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            texels: DEFAULT_TEXELS,
            triangles: DEFAULT_TRIANGLES,
        }
    }
}

/// What a load has used of its [`Limits`] so far, and the files it has read.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct Usage {
    pub(crate) texels: u64,
    pub(crate) triangles: u64,
    pub(crate) inputs: Vec<PathBuf>,
    /// What the readers found worth a warning (a missing MTL library), in order.
    pub(crate) warnings: Vec<Warning>,
    /// `inputs` as a set, so that a file named many times is recorded once in O(1).
    seen: HashSet<PathBuf>,
    /// The images loaded, by canonical path: a file that many materials name is decoded
    /// once, shared, and counted once against the texel budget.
    pub(crate) images: ImageCache,
}

/// Loaded images by canonical path. Not part of a load's identity: two usages that
/// differ only in what they cached compare equal.
#[derive(Clone, Debug, Default)]
pub(crate) struct ImageCache(pub(crate) HashMap<PathBuf, Arc<ImageMap>>);

impl PartialEq for ImageCache {
    fn eq(&self, _: &ImageCache) -> bool {
        true
    }
}

impl Eq for ImageCache {}

/// The budgets of one load and what has been used of them.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct Budget {
    pub(crate) limits: Limits,
    pub(crate) usage: RefCell<Usage>,
    /// Who is told of each file read (the CLI's spinner), if anyone.
    pub(crate) reporter: super::Reporter,
}

impl Budget {
    /// Texels left to the images still to load.
    pub(crate) fn texels_left(&self) -> u64 {
        self.limits
            .texels
            .saturating_sub(self.usage.borrow().texels)
    }

    /// Triangles left to the meshes still to load.
    pub(crate) fn triangles_left(&self) -> u64 {
        self.limits
            .triangles
            .saturating_sub(self.usage.borrow().triangles)
    }

    /// Counts `n` texels as used.
    pub(crate) fn use_texels(&self, n: u64) {
        let mut u = self.usage.borrow_mut();
        u.texels = u.texels.saturating_add(n);
    }

    /// Counts `n` triangles as used.
    pub(crate) fn use_triangles(&self, n: u64) {
        let mut u = self.usage.borrow_mut();
        u.triangles = u.triangles.saturating_add(n);
    }

    /// Records a warning for [`Scene::warnings`](super::Scene).
    pub(crate) fn warn(&self, w: Warning) {
        self.usage.borrow_mut().warnings.push(w);
    }

    /// Records that the load reads `path`.
    pub(crate) fn read(&self, path: PathBuf) {
        let mut u = self.usage.borrow_mut();
        if u.seen.insert(path.clone()) {
            self.report(super::LoadStep::Reading(&path));
            u.inputs.push(path);
        }
    }

    /// Tells the reporter, if any, what the load does next.
    pub(crate) fn report(&self, step: super::LoadStep<'_>) {
        if let Some(f) = &self.reporter.0 {
            f(step);
        }
    }

    /// The advice that ends a texel-budget error.
    pub(crate) fn texel_advice(&self) -> String {
        advice(
            "texel",
            self.limits.texels,
            self.usage.borrow().texels,
            "--max-texels",
        )
    }

    /// The advice that ends a triangle-budget error.
    pub(crate) fn triangle_advice(&self) -> String {
        advice(
            "triangle",
            self.limits.triangles,
            self.usage.borrow().triangles,
            "--max-triangles",
        )
    }
}

fn advice(what: &str, limit: u64, used: u64, flag: &str) -> String {
    let by = if what == "texel" { "images" } else { "meshes" };
    if used > 0 {
        format!("{used} of the {limit} {what}s of the budget are used by earlier {by}; raise it with {flag} N")
    } else {
        format!("raise the {what} budget with {flag} N")
    }
}

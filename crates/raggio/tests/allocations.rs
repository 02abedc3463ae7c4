//! Sampling and shading allocate nothing per ray (issue 3): every example scene (one
//! per feature family) renders with the same number of heap allocations at 1 and at
//! 16 samples per pixel at the same image size, so that the only difference is the
//! number of rays (16×).
//!
//! This file is its own test binary with a single test, so no other test allocates
//! concurrently; the counting allocator counts every thread's allocations.

use raggio::render::{render, Flow, RenderOptions, DEFAULT_TILE_SIZE};
use raggio::scene::Scene;
use std::alloc::{GlobalAlloc, Layout, System};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The system allocator, counting allocations.
struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is forwarded unchanged to the system allocator; counting is an
// atomic increment. `GlobalAlloc` is an unsafe trait, so counting allocations needs
// this one `unsafe` block (in a test binary, not in the library).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract is passed on as is.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made while rendering `scene` at `spp` samples per pixel on one thread.
fn allocations(scene: &Scene, spp: u32) -> usize {
    let mut scene = scene.clone();
    scene.set_samples(spp).unwrap();
    let options = RenderOptions {
        threads: 1,
        ..RenderOptions::default()
    };
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let rendered = render(&scene, &options, &|_| Flow::Continue).unwrap();
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    drop(rendered);
    after - before
}

#[test]
fn rendering_allocates_nothing_per_ray() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut files: Vec<PathBuf> = ["seed", "book"]
        .iter()
        .flat_map(|d| std::fs::read_dir(root.join(d)).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 20, "{} scenes", files.len());
    let mut checked = 0;
    for file in &files {
        let mut scene = Scene::load(file).unwrap();
        // Small and fixed: the same tiles at both sample counts.
        scene.set_resolution(Some(40), Some(30)).unwrap();
        // The first render may set up lazily initialised runtime state; measure after.
        allocations(&scene, 1);
        let one = allocations(&scene, 1);
        let many = allocations(&scene, 16);
        // Each rayon job has its own sample buffer (grown to the sample count in a few
        // doublings) and its own tile buffer, and how rayon splits the tiles into jobs
        // varies from run to run: allow four allocations per tile. One allocation per
        // ray would add the 15 × 40 × 30 = 18 000 extra rays.
        // The film's tiles: a stereo film is two views and a gap wide.
        let tile = DEFAULT_TILE_SIZE as usize;
        let (w, h) = scene.film_size();
        let tiles = (w as usize).div_ceil(tile) * (h as usize).div_ceil(tile);
        assert!(
            many.abs_diff(one) <= 4 * tiles,
            "{}: {one} allocations at 1 spp, {many} at 16 spp",
            file.display()
        );
        checked += 1;
    }
    assert_eq!(checked, files.len());
}

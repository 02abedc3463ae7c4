//! Fuzz target `mesh_ply`: see `raggio_fuzz::harness::Target::MeshPly`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use raggio_fuzz::harness::{run, Target};

fuzz_target!(|data: &[u8]| {
    run(Target::MeshPly, raggio_fuzz::process_dir(), data);
});

//! Fuzz target `mesh_obj`: see `raggio_fuzz::harness::Target::MeshObj`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use raggio_fuzz::harness::{run, Target};

fuzz_target!(|data: &[u8]| {
    run(Target::MeshObj, raggio_fuzz::process_dir(), data);
});

//! Fuzz target `scene_nff`: see `raggio_fuzz::harness::Target::SceneNff`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use raggio_fuzz::harness::{run, Target};

fuzz_target!(|data: &[u8]| {
    run(Target::SceneNff, raggio_fuzz::process_dir(), data);
});

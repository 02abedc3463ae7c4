//! Fuzz target `scene_toml`: see `raggio_fuzz::harness::Target::SceneToml`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use raggio_fuzz::harness::{run, Target};

fuzz_target!(|data: &[u8]| {
    run(Target::SceneToml, raggio_fuzz::process_dir(), data);
});

//! Fuzz target `scene_json`: see `raggio_fuzz::harness::Target::SceneJson`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use raggio_fuzz::harness::{run, Target};

fuzz_target!(|data: &[u8]| {
    run(Target::SceneJson, raggio_fuzz::process_dir(), data);
});

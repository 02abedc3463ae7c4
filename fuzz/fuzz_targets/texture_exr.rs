//! Fuzz target `texture_exr`: see `raggio_fuzz::harness::Target::TextureExr`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use raggio_fuzz::harness::{run, Target};

fuzz_target!(|data: &[u8]| {
    run(Target::TextureExr, raggio_fuzz::process_dir(), data);
});

//! Fuzz target `texture_png`: see `raggio_fuzz::harness::Target::TexturePng`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use raggio_fuzz::harness::{run, Target};

fuzz_target!(|data: &[u8]| {
    run(Target::TexturePng, raggio_fuzz::process_dir(), data);
});

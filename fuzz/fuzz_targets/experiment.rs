//! Experiment YAML → run list: any input must give a value or an error, never a panic.
#![no_main]
use chaingrasp::Experiment;
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    // Model paths resolve against the shipped models, so valid files expand fully.
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/experiments");
    if let Ok(e) = Experiment::from_yaml(text, Path::new("fuzz.yaml"), &base) {
        let _ = e.fingerprint();
    }
});

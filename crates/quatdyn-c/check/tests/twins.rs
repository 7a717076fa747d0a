//! The `_f` functions of the C ABI are generated from the `_d` ones: src/single.rs must be what this test makes
//! of src/lib.rs today — each `_d` entry point with f64 → f32, QdInertiaD → QdInertiaF, QdInsD → QdInsF and the name's `_d` →
//! `_f`, the same generic `impls` call inside. `QUATDYN_BLESS=1` rewrites it (`make c-header`, which then
//! regenerates the header from both).

use std::path::Path;

mod common;

/// The `_d` entry points of lib.rs, from `#[no_mangle]` to the closing brace at column 0.
fn double_entry_points(lib: &str) -> Vec<String> {
    let lines: Vec<&str> = lib.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let is_double = lines[i] == "#[no_mangle]"
            && lines.get(i + 1).is_some_and(|l| l.starts_with("pub ") && l.contains(" fn qd_") && l.contains("_d("));
        if !is_double {
            i += 1;
            continue;
        }
        let end = (i + 1..lines.len()).find(|&k| lines[k] == "}").expect("an entry point without its closing brace");
        out.push(lines[i + 1..=end].join("\n"));
        i = end + 1;
    }
    out
}

fn single_twin(double: &str) -> (String, String) {
    let signature = double.lines().next().unwrap();
    let name_d = signature.split(" fn ").nth(1).unwrap().split('(').next().unwrap();
    let name_f = format!("{}_f", name_d.strip_suffix("_d").unwrap());
    let body = double
        .replace(&format!("fn {name_d}("), &format!("fn {name_f}("))
        .replace("f64", "f32")
        .replace("QdInertiaD", "QdInertiaF")
        .replace("QdInsD", "QdInsF");
    (name_d.to_string(), body)
}

fn generate(lib: &str) -> String {
    let mut s = String::from(
        "//! Generated from the `_d` entry points of lib.rs by check/tests/twins.rs; do not edit. Regenerate with\n\
         //! `make c-header`. Each `_f` function is its `_d` twin at f32: the same generic `impls` function.\n\n\
         #![allow(clippy::missing_safety_doc, clippy::too_many_arguments)]\n\n\
         use crate::impls::{self, status};\n\
         use crate::{QdInertiaF, QdInsF, QdStatus};\n\
         use core::ffi::c_char;\n",
    );
    for double in double_entry_points(lib) {
        let (name_d, body) = single_twin(&double);
        s.push_str(&format!("\n/// {name_d} in single precision.\n#[no_mangle]\n{body}\n"));
    }
    s
}

#[test]
fn committed_single_precision_twins_are_current() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let lib = std::fs::read_to_string(crate_dir.join("src/lib.rs")).unwrap();
    let generated = generate(&lib);
    assert!(generated.matches("#[no_mangle]").count() >= 25, "found too few _d entry points in src/lib.rs");
    common::committed_is_current(&crate_dir.join("src/single.rs"), generated.as_bytes(), "src/single.rs");
}

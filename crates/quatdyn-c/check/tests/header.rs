//! The committed include/quatdyn.h must be what cbindgen makes of src/lib.rs today. `QUATDYN_BLESS=1` rewrites
//! it (`make c-header`).

use std::path::Path;

mod common;

#[test]
fn committed_header_is_current() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml")).unwrap();
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_crate(crate_dir)
        .with_config(config)
        .generate()
        .expect("cbindgen could not read src/lib.rs")
        .write(&mut generated);
    common::committed_is_current(&crate_dir.join("include/quatdyn.h"), &generated, "include/quatdyn.h");
}

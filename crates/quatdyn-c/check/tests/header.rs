//! The committed include/quatdyn.h must be what cbindgen makes of src/lib.rs today. `QUATDYN_BLESS=1` rewrites
//! it (`make c-header`).

use std::path::Path;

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
    let path = crate_dir.join("include/quatdyn.h");
    if std::env::var_os("QUATDYN_BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
        return;
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(committed == generated, "include/quatdyn.h is stale: run `make c-header` and commit it");
}

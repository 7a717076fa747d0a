//! What the generated-file tests share: a committed file must equal what is generated from the sources today;
//! `QUATDYN_BLESS=1` rewrites it instead (`make c-header`).

use std::path::Path;

/// Compares `path` with `generated`, or writes it under `QUATDYN_BLESS`; `what` names the file in the failure.
pub fn committed_is_current(path: &Path, generated: &[u8], what: &str) {
    if std::env::var_os("QUATDYN_BLESS").is_some() {
        std::fs::write(path, generated).unwrap();
        return;
    }
    let committed = std::fs::read(path).unwrap_or_default();
    assert!(committed == generated, "{what} is stale: run `make c-header` and commit it");
}

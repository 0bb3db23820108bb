//! The committed C header is what cbindgen makes of this crate now (the settings in
//! `cbindgen.toml`): an ABI change without its header fails here, in the fast tier.
//!
//! `WAYLAY_WRITE_HEADER=1 cargo test -p waylay-ffi --test header` writes the new header instead.

use std::path::Path;

#[test]
fn the_committed_header_is_what_cbindgen_generates() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let header = crate_dir.join("include/waylay.h");
    let bindings = cbindgen::generate(crate_dir).expect("cbindgen reads crates/ffi");
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    if std::env::var_os("WAYLAY_WRITE_HEADER").is_some() {
        std::fs::write(&header, &generated).unwrap();
        return;
    }
    let committed = std::fs::read(&header).unwrap();
    assert!(
        committed == generated,
        "{} is stale: `WAYLAY_WRITE_HEADER=1 cargo test -p waylay-ffi --test header` rewrites it",
        header.display()
    );
}

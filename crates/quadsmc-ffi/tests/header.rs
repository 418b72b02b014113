//! The committed C header `include/quadsmc.h` is what cbindgen generates
//! from this crate with `cbindgen.toml`: regenerated here into a string
//! and compared, so that a change of the ABI without its header fails
//! `cargo test`. `QUADSMC_BLESS=1` rewrites the header instead.

#![allow(clippy::expect_used)]

use std::path::Path;

#[test]
fn the_committed_header_is_cbindgens() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config =
        cbindgen::Config::from_file(crate_dir.join("cbindgen.toml")).expect("cbindgen.toml parses");
    let bindings = cbindgen::Builder::new()
        .with_crate(crate_dir)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header");
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let generated = String::from_utf8(generated).expect("the header is UTF-8");
    let header = crate_dir.join("../../include/quadsmc.h");
    if std::env::var_os("QUADSMC_BLESS").is_some() {
        std::fs::write(&header, &generated).expect("include/quadsmc.h is writable");
        return;
    }
    let committed = std::fs::read_to_string(&header).unwrap_or_default();
    assert!(
        committed == generated,
        "include/quadsmc.h is not what cbindgen generates from crates/quadsmc-ffi: \
         regenerate it with QUADSMC_BLESS=1 cargo test -p quadsmc-ffi --test header"
    );
}

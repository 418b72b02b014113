//! Shared by the test files that drive the `quadsmc` binary.
#![allow(clippy::expect_used)]

/// Runs `quadsmc` with `args`: (exit code, stdout, stderr).
pub fn quadsmc(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_quadsmc"))
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

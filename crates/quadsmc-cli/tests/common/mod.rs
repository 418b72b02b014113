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

/// Sends `child` the signal `signal` (`kill -s` names it: "INT" is what
/// Ctrl-C sends) once a file in `dir` holds more than `bytes` (the output
/// is streaming), or after 20 s.
#[cfg(unix)]
#[allow(dead_code)] // each test binary uses a part of this module
pub fn signal_once_writing(
    child: &std::process::Child,
    signal: &str,
    dir: &std::path::Path,
    bytes: u64,
) {
    use std::time::{Duration, Instant};
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(20) {
        let busy = std::fs::read_dir(dir)
            .map(|entries| {
                entries
                    .flatten()
                    .any(|e| e.metadata().is_ok_and(|m| m.len() > bytes))
            })
            .unwrap_or(false);
        if busy {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let status = std::process::Command::new("kill")
        .args(["-s", signal, &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(status.success(), "kill -s {signal} failed");
}

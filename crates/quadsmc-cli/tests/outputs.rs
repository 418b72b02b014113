//! Output files are checked before anything runs and written whole or not
//! at all (`quadsmc_sim::output`).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::quadsmc;

use std::path::{Path, PathBuf};

/// A fresh directory for one test.
fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("quadsmc-out-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The names of the files in `d`.
fn files(d: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn an_existing_output_is_kept_unless_forced() {
    let d = dir("exists");
    let path = d.join("trace.csv");
    std::fs::write(&path, "old").unwrap();
    let p = path.to_str().unwrap();
    let (code, _, err) = quadsmc(&["run", "paper", "--duration", "0.01", "--out", p]);
    assert_eq!(code, 2);
    assert_eq!(
        err.trim(),
        format!("quadsmc: `{p}` exists: pass --force to overwrite it")
    );
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
    let (code, _, err) = quadsmc(&["run", "paper", "--duration", "0.01", "--out", p, "--force"]);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read_to_string(&path)
        .unwrap()
        .starts_with("t [s],"));
    assert_eq!(files(&d), ["trace.csv"], "no temporary file is left");
}

#[test]
fn paths_are_checked_before_the_simulation_and_parents_made() {
    let d = dir("paths");
    // A directory where a file must go, for run, compare and montecarlo.
    std::fs::create_dir_all(d.join("taken/pc.csv")).unwrap();
    std::fs::create_dir_all(d.join("mc/montecarlo.csv")).unwrap();
    let cases = [
        (vec!["run", "paper", "--out"], d.join("taken/pc.csv")),
        (vec!["compare", "paper", "--out"], d.join("taken")),
        (
            vec!["montecarlo", "paper", "--runs", "2", "--out"],
            d.join("mc"),
        ),
    ];
    for (args, out) in cases {
        let out = out.to_str().unwrap().to_string();
        let mut all = args.clone();
        all.push(&out);
        let (code, _, err) = quadsmc(&all);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.contains("is a directory, not a file"),
            "{args:?}: {err}"
        );
    }
    // Missing parents are made, by every subcommand alike.
    let nested = d.join("a/b/trace.csv");
    let (code, _, err) = quadsmc(&[
        "run",
        "paper",
        "--duration",
        "0.01",
        "--out",
        nested.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(nested.is_file());
}

/// A write that fails midway (a file-size limit, as a full disk) leaves
/// the old file whole and no temporary file: the trace of the paper's run
/// is about 10 MB, the limit 64 KB.
#[test]
fn a_failed_write_leaves_the_old_file_and_no_partial_one() {
    let d = dir("full");
    let path = d.join("trace.csv");
    std::fs::write(&path, "old").unwrap();
    // `trap "" XFSZ`: the limit makes write() fail with EFBIG instead of
    // killing the process; the ignored signal passes through exec.
    let script = format!(
        "trap '' XFSZ; ulimit -f 64; exec {} run paper --out {} --force",
        env!("CARGO_BIN_EXE_quadsmc"),
        path.display()
    );
    let out = std::process::Command::new("sh")
        .args(["-c", &script])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains(&format!("cannot write `{}`", path.display())),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
    assert_eq!(files(&d), ["trace.csv"], "no temporary file is left");
}

/// An output gets the permissions of any new file (0666 less the umask),
/// not the temporary file's private 0600.
#[cfg(unix)]
#[test]
fn outputs_are_created_like_any_new_file() {
    use std::os::unix::fs::PermissionsExt;
    let d = dir("mode");
    let plain = d.join("plain");
    std::fs::File::create(&plain).unwrap();
    let out = d.join("trace.csv");
    let (code, _, err) = quadsmc(&[
        "run",
        "paper",
        "--duration",
        "0.01",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode(&out), mode(&plain));
}

/// Ctrl-C (SIGINT) while `run --out` streams its trace: exit 130, the
/// output not written and no temporary file left beside it.
#[cfg(unix)]
#[test]
fn sigint_during_a_streamed_trace_leaves_no_file() {
    a_signal_during_a_streamed_trace_leaves_no_file("INT", 130);
}

/// SIGTERM (`kill`, a batch scheduler) stops it as Ctrl-C does: 143.
#[cfg(unix)]
#[test]
fn sigterm_during_a_streamed_trace_leaves_no_file() {
    a_signal_during_a_streamed_trace_leaves_no_file("TERM", 143);
}

#[cfg(unix)]
fn a_signal_during_a_streamed_trace_leaves_no_file(signal: &str, code: i32) {
    let d = dir(&format!("sig{signal}"));
    let out = d.join("hour.csv");
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_quadsmc"))
        .args(["run", "paper", "--duration", "3600", "--out"])
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    common::signal_once_writing(&child, signal, &d, 65_536);
    let result = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(code), "{err}");
    assert_eq!(
        err.trim(),
        format!("quadsmc: interrupted: nothing written to {}", out.display())
    );
    assert_eq!(
        files(&d),
        Vec::<String>::new(),
        "no output and no temporary file"
    );
}

/// Issue 28, item 6: a symlink is followed and its target replaced
/// atomically (the link stays a link); a FIFO and a character device are
/// written in place, never replaced by a regular file.
#[cfg(unix)]
#[test]
fn special_files_are_written_in_place_and_links_followed() {
    use std::os::unix::fs::FileTypeExt;
    let d = dir("special");
    let target = d.join("target.csv");
    std::fs::write(&target, "old").unwrap();
    let link = d.join("link.csv");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let run = |out: &Path| {
        quadsmc(&[
            "run",
            "paper",
            "--duration",
            "0.01",
            "--force",
            "--out",
            out.to_str().unwrap(),
        ])
    };
    let (code, _, err) = run(&link);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(std::fs::read_to_string(&target)
        .unwrap()
        .starts_with("t [s],"));
    // A dangling link: its target is made.
    let dangling = d.join("dangling.csv");
    std::os::unix::fs::symlink(d.join("made.csv"), &dangling).unwrap();
    let (code, _, err) = run(&dangling);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read_to_string(d.join("made.csv"))
        .unwrap()
        .starts_with("t [s],"));

    // A FIFO: a reader gets the whole trace; it is still a FIFO after.
    let fifo = d.join("pipe.csv");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let (code, _, err) = run(&fifo);
    assert_eq!(code, 0, "{err}");
    let text = reader.join().unwrap();
    assert!(
        text.starts_with("t [s],") && text.lines().count() == 1 + 11,
        "{text}"
    );
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());

    // /dev/null through a link: still the character device, and `compare`
    // writes its five files through a directory of them.
    let null = d.join("null.csv");
    std::os::unix::fs::symlink("/dev/null", &null).unwrap();
    let (code, _, err) = run(&null);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());
    assert_eq!(
        files(&d),
        [
            "dangling.csv",
            "link.csv",
            "made.csv",
            "null.csv",
            "pipe.csv",
            "target.csv"
        ]
    );
}

/// Issue 28, item 6: `compare --out` writes all its files or none: a run
/// that fails (here a trace that cannot be written, a FIFO nobody reads
/// being replaced by a directory is not possible, so a full device) leaves
/// the others unwritten.
#[cfg(target_os = "linux")]
#[test]
fn compare_writes_all_of_its_files_or_none() {
    let d = dir("all-or-none");
    // pc.csv is /dev/full: its trace cannot be written.
    std::os::unix::fs::symlink("/dev/full", d.join("pc.csv")).unwrap();
    let (code, _, err) = quadsmc(&["compare", "paper", "--force", "--out", d.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("pc.csv"), "{err}");
    assert_eq!(files(&d), ["pc.csv"], "no other trace, no summary.json");
    std::fs::remove_file(d.join("pc.csv")).unwrap();
    // Every file is written, PX4's diverged flight's too (exit 1 names it).
    let (code, _, err) = quadsmc(&["compare", "paper", "--out", d.to_str().unwrap()]);
    assert_eq!((code, err.trim()), (1, "quadsmc: px4 diverged"));
    assert_eq!(
        files(&d),
        [
            "asmc.csv",
            "bsmc.csv",
            "pc.csv",
            "px4.csv",
            "sbc.csv",
            "se3.csv",
            "summary.json"
        ]
    );
}

/// Block devices are refused.
#[cfg(unix)]
#[test]
fn a_block_device_is_refused() {
    let Some(block) = ["/dev/loop0", "/dev/sda", "/dev/vda", "/dev/nvme0n1"]
        .into_iter()
        .find(|p| Path::new(p).exists())
    else {
        return; // no block device to point at (a container)
    };
    let d = dir("block");
    let link = d.join("disk.csv");
    std::os::unix::fs::symlink(block, &link).unwrap();
    let (code, _, err) = quadsmc(&[
        "run",
        "paper",
        "--duration",
        "0.01",
        "--force",
        "--out",
        link.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("is a block device: not written"), "{err}");
}

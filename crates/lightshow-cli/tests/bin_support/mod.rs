//! What the tests of the `lightshow` binary share: running it, scratch folders, and
//! checking failures.
#![allow(dead_code)] // each test file uses a subset

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the binary with `args` and extra environment variables (never a device override).
pub fn lightshow(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_lightshow"));
    command.args(args).env_remove("LIGHTSHOW_DEVICE");
    for (k, v) in env {
        command.env(k, v);
    }
    command.output().expect("the lightshow binary runs")
}

pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lightshow-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// The directory holds nothing at all: no output, no temporary.
pub fn assert_empty(dir: &Path) {
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(left.is_empty(), "files left behind: {left:?}");
}

pub fn assert_fails_with(output: &Output, needle: &str) {
    assert!(
        !output.status.success(),
        "expected failure, got success; stderr: {}",
        stderr(output)
    );
    assert!(
        stderr(output).contains(needle),
        "stderr lacks `{needle}`:\n{}",
        stderr(output)
    );
}

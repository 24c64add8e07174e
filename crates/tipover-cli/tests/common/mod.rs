//! What the end-to-end tests of the `tipover` binary share: the repository
//! root they run in, the binary run there, its output as text.
// Each test file is its own crate and uses some of these.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// The repository root (the commands' paths are relative to it).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `tipover args`, run from the repository root.
pub fn tipover(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tipover"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

/// Bytes that must be UTF-8, as text.
pub fn text(b: &[u8]) -> String {
    String::from_utf8(b.to_vec()).unwrap()
}

/// The standard output, as text.
pub fn stdout(o: &Output) -> String {
    text(&o.stdout)
}

/// The standard error, as text.
pub fn stderr(o: &Output) -> String {
    text(&o.stderr)
}

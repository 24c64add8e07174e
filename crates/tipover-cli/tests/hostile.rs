//! Hostile elevation files through the command line: an error naming the
//! file with exit code 2, never a panic nor the memory a header asks for.

use std::path::PathBuf;
use std::process::{Command, Output};

mod common;
use common::root;

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tipover-cli-hostile-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `tipover args` under a limit of `limit_kb` of address space (the
/// shell's ulimit -v), from the repository root.
fn tipover_limited(limit_kb: u64, args: &[&str]) -> Output {
    Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {limit_kb} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_tipover"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

fn refused(o: &Output, words: &[&str]) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for w in words {
        assert!(err.contains(w), "{w:?} not in {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

/// Half a gigabyte: less than the 1.6 GB of heights the hostile headers
/// ask for, plenty for the program itself.
const LIMIT_KB: u64 = 500_000;

#[test]
fn a_65_byte_grid_claiming_20000_by_20000_cells_fails_under_a_memory_limit() {
    let d = tmp("asc");
    let dem = d.join("huge.asc");
    std::fs::write(
        &dem,
        "ncols 20000\nnrows 20000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n",
    )
    .unwrap();
    let path = d.join("p.csv");
    std::fs::write(&path, "x,y\n1,1\n2,2\n").unwrap();
    let o = tipover_limited(
        LIMIT_KB,
        &[
            "path",
            "--vehicle",
            "vehicles/mazzetto2013-conventional.toml",
            "--dem",
            dem.to_str().unwrap(),
            "--path",
            path.to_str().unwrap(),
        ],
    );
    refused(&o, &["huge.asc", "20000 x 20000", "the file has 65 bytes"]);
}

#[test]
fn a_sample_dem_with_a_sample_format_of_no_values_is_refused_by_riskmap() {
    let mut bytes = std::fs::read(root().join("docs/sample-dem/hillside.tif")).unwrap();
    // The SampleFormat entry of the first directory (little-endian TIFF):
    // its count, 4 bytes after the tag, set to 0.
    let u16_at = |b: &[u8], o: usize| u16::from_le_bytes([b[o], b[o + 1]]);
    let ifd = u32::from_le_bytes(bytes[4..8].try_into().unwrap()) as usize;
    let entry = (0..u16_at(&bytes, ifd) as usize)
        .map(|k| ifd + 2 + 12 * k)
        .find(|&e| u16_at(&bytes, e) == 339)
        .unwrap();
    bytes[entry + 4..entry + 8].copy_from_slice(&0u32.to_le_bytes());
    let d = tmp("sf");
    let dem = d.join("count0.tif");
    std::fs::write(&dem, &bytes).unwrap();
    let out = d.join("map.tif");
    let o = tipover_limited(
        LIMIT_KB,
        &[
            "riskmap",
            "--vehicle",
            "vehicles/mazzetto2013-conventional.toml",
            "--dem",
            dem.to_str().unwrap(),
            "--output",
            out.to_str().unwrap(),
        ],
    );
    refused(&o, &["count0.tif", "SampleFormat"]);
}

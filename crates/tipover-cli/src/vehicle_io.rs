//! Reading vehicle files, with the file's name in every error.

use std::io::Read;
use std::path::Path;

use anyhow::{anyhow, bail, Context, Result};
use tipover::file::{parse_vehicle, VehicleFile};

/// Largest vehicle file read, bytes (1 MiB): a vehicle file is a few hundred
/// bytes; this keeps `--vehicle /dev/zero` or a wrong file from filling memory.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// Read and check the vehicle in `path`.
pub fn load(path: &Path) -> Result<VehicleFile> {
    let text = read_text(path, "vehicle file")?;
    parse(&path.display().to_string(), &text)
}

/// The text of a small regular file: at most [`MAX_FILE_BYTES`], UTF-8.
/// Devices, pipes and folders are refused before anything is read.
pub fn read_text(path: &Path, what: &str) -> Result<String> {
    let meta = std::fs::metadata(path)
        .with_context(|| format!("cannot read {what} {}", path.display()))?;
    if !meta.is_file() {
        bail!(
            "cannot read {what} {}: it is not a regular file (a folder, device or pipe)",
            path.display()
        );
    }
    if meta.len() > MAX_FILE_BYTES {
        bail!(
            "cannot read {what} {}: it has {} bytes, more than the limit of {MAX_FILE_BYTES} bytes (1 MiB)",
            path.display(),
            meta.len()
        );
    }
    let file = std::fs::File::open(path)
        .with_context(|| format!("cannot read {what} {}", path.display()))?;
    // The file may grow between the check and the read: read one byte past
    // the limit at most.
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .with_context(|| format!("cannot read {what} {}", path.display()))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        bail!(
            "cannot read {what} {}: it is longer than the limit of {MAX_FILE_BYTES} bytes (1 MiB)",
            path.display()
        );
    }
    String::from_utf8(bytes).map_err(|_| {
        anyhow!(
            "cannot read {what} {}: it is not UTF-8 text",
            path.display()
        )
    })
}

/// Check the vehicle in `text`, naming it `origin` in errors.
pub fn parse(origin: &str, text: &str) -> Result<VehicleFile> {
    parse_vehicle(text).map_err(|e| anyhow!("{origin}: {e}"))
}

/// `e`, from computing `what` for the vehicle read from `path`, with the
/// file named and, where a joint's height is the cause, the field to change.
pub fn explain(path: &Path, file: &VehicleFile, what: &str, e: anyhow::Error) -> anyhow::Error {
    use tipover::support::stability::StabilityError;
    use tipover::vehicle::Vehicle;
    let no_edge = e
        .chain()
        .any(|c| matches!(c.downcast_ref(), Some(StabilityError::NoEdgeOfClass(_))));
    let joint = match &file.vehicle {
        Vehicle::Conventional(c) => c
            .spec()
            .front_axle
            .pivot
            .map(|p| ("front_axle.pivot.height_m", "pivot", p.height_m)),
        Vehicle::Articulated(a) => a
            .spec()
            .roll_joint
            .map(|j| ("roll_joint.height_m", "roll joint", j.height_m)),
    };
    match joint {
        Some((field, joint, height_m)) if no_edge => anyhow!(
            "{}: {what}: {e:#}: `{field}` = {height_m} m: with the {joint} this high the \
             vehicle tips sideways about the {joint} at every heading before it can tip \
             forward or backward; a lower `{field}` gives the missing edge",
            path.display()
        ),
        _ => anyhow!("{}: {what}: {e:#}", path.display()),
    }
}

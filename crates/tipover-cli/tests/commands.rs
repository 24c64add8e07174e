//! The command line's commands do not import each other: what they share
//! is in the crate's own modules (`args`, `figures`, `html`, `output`, ...).

use std::path::Path;

#[test]
fn no_command_imports_another() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/commands");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.file_name().unwrap() == "mod.rs" {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        // A module's own tests may use `super::`; nothing before them may.
        let code = text.split("#[cfg(test)]").next().unwrap();
        for (n, line) in code.lines().enumerate() {
            assert!(
                !line.contains("crate::commands") && !line.contains("super::"),
                "{}:{}: a command imports another: {line}",
                path.display(),
                n + 1
            );
        }
        seen += 1;
    }
    assert!(seen >= 11, "{seen} commands");
}

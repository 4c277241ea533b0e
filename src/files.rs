//! Files in and out, guarded: inputs must be regular files of a bounded size (so `/dev/zero` or
//! a pipe is refused rather than read until memory runs out), and an output must never be one
//! of the command's inputs (checked by file identity, so `./s.xml` and `s.xml` are the same).

use std::io::Read;
use std::path::{Path, PathBuf};

/// The largest plan file read (bytes): a plan of a million actions on a scene of ten objects is
/// about 500 MB of JSON; anything larger is not a plan nudge wrote.
pub const MAX_PLAN_BYTES: u64 = 1 << 30;
/// The largest config (TOML) file read: a config is a few dozen lines.
pub const MAX_CONFIG_BYTES: u64 = 1 << 20;
/// The largest scene file (MJCF) accepted: a scene of thousands of bodies is a few MB.
pub const MAX_SCENE_BYTES: u64 = 64 << 20;
/// The largest `model.json` read.
pub const MAX_MODEL_JSON_BYTES: u64 = 1 << 20;

#[derive(Debug, thiserror::Error)]
pub enum FileError {
    #[error("{path}: cannot read the {what}: {source}")]
    Io { path: PathBuf, what: &'static str, source: std::io::Error },
    #[error("{path}: not a regular file, so not a {what} (a directory, device or pipe)")]
    NotRegular { path: PathBuf, what: &'static str },
    #[error("{path}: {size} bytes is larger than the largest {what} nudge reads ({limit} bytes)")]
    TooLarge { path: PathBuf, what: &'static str, size: u64, limit: u64 },
    #[error("{path}: not UTF-8 text, so not a {what}")]
    NotText { path: PathBuf, what: &'static str },
    #[error("{out}: the output is the same file as the {what} {input}; refusing to overwrite an input")]
    OutputIsInput { out: PathBuf, input: PathBuf, what: &'static str },
    #[error("{path}: the output is a directory; give a file name")]
    OutputIsDirectory { path: PathBuf },
    #[error("{path}: cannot write here: the folder {folder} does not exist")]
    NoFolder { path: PathBuf, folder: PathBuf },
    #[error("{path}: the {what} is written as {format}; give a file name ending in {}", .extensions.iter().map(|e| format!(".{e}")).collect::<Vec<_>>().join(" or "))]
    WrongExtension { path: PathBuf, what: &'static str, format: &'static str, extensions: &'static [&'static str] },
}

/// Checks that an output's extension (case-insensitive) says the format it is written in, so
/// that `--picture fig.png` never holds SVG bytes. `what` and `format` name the output and its
/// format in the error ("the plan is written as JSON").
///
/// # Errors
/// [`FileError::WrongExtension`] when the name ends in none of `extensions`.
pub fn check_extension(out: &Path, what: &'static str, format: &'static str, extensions: &'static [&'static str]) -> Result<(), FileError> {
    let ext = out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if ext.as_deref().is_some_and(|e| extensions.contains(&e)) {
        Ok(())
    } else {
        Err(FileError::WrongExtension { path: out.into(), what, format, extensions })
    }
}

/// Checks that `path` is a regular file of at most `limit` bytes (`what` names it in errors).
pub fn check_input(path: &Path, what: &'static str, limit: u64) -> Result<u64, FileError> {
    let meta = std::fs::metadata(path).map_err(|source| FileError::Io { path: path.into(), what, source })?;
    if !meta.is_file() {
        return Err(FileError::NotRegular { path: path.into(), what });
    }
    if meta.len() > limit {
        return Err(FileError::TooLarge { path: path.into(), what, size: meta.len(), limit });
    }
    Ok(meta.len())
}

/// Reads a regular file of at most `limit` bytes (never more, even if it grows meanwhile).
pub fn read_bytes(path: &Path, what: &'static str, limit: u64) -> Result<Vec<u8>, FileError> {
    let size = check_input(path, what, limit)?;
    let file = std::fs::File::open(path).map_err(|source| FileError::Io { path: path.into(), what, source })?;
    let mut bytes = Vec::with_capacity(size as usize);
    file.take(limit + 1).read_to_end(&mut bytes).map_err(|source| FileError::Io { path: path.into(), what, source })?;
    if bytes.len() as u64 > limit {
        return Err(FileError::TooLarge { path: path.into(), what, size: bytes.len() as u64, limit });
    }
    Ok(bytes)
}

/// [`read_bytes`] as UTF-8 text.
pub fn read_text(path: &Path, what: &'static str, limit: u64) -> Result<String, FileError> {
    String::from_utf8(read_bytes(path, what, limit)?).map_err(|_| FileError::NotText { path: path.into(), what })
}

/// Whether two paths name the same existing file (device and inode).
fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        _ => false,
    }
}

/// Checks, before any work starts, that `out` can be written: not a directory, its folder
/// exists, and it is none of `inputs` (each with what it is, for the message).
pub fn check_output(out: &Path, inputs: &[(&Path, &'static str)]) -> Result<(), FileError> {
    if out.is_dir() {
        return Err(FileError::OutputIsDirectory { path: out.into() });
    }
    let folder = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !folder.is_dir() {
        return Err(FileError::NoFolder { path: out.into(), folder });
    }
    for (input, what) in inputs {
        if same_file(out, input) {
            return Err(FileError::OutputIsInput { out: out.into(), input: input.to_path_buf(), what });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("nudge-files-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn devices_directories_and_oversized_files_are_refused() {
        assert!(matches!(read_text(Path::new("/dev/zero"), "plan", MAX_PLAN_BYTES), Err(FileError::NotRegular { .. })));
        let dir = temp("refused");
        assert!(matches!(read_text(&dir, "config", MAX_CONFIG_BYTES), Err(FileError::NotRegular { .. })));
        let big = dir.join("big.toml");
        std::fs::write(&big, vec![b'#'; 2000]).unwrap();
        assert!(matches!(read_text(&big, "config", 1000), Err(FileError::TooLarge { size: 2000, limit: 1000, .. })));
        assert_eq!(read_text(&big, "config", 2000).unwrap().len(), 2000);
        std::fs::write(&big, [0xff, 0xfe]).unwrap();
        assert!(matches!(read_text(&big, "config", 2000), Err(FileError::NotText { .. })));
        let e = read_text(&dir.join("missing.toml"), "config", 10).unwrap_err().to_string();
        assert!(e.contains("missing.toml") && e.contains("cannot read the config"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_output_that_is_an_input_by_another_name_is_refused() {
        let dir = temp("identity");
        let scene = dir.join("s.xml");
        std::fs::write(&scene, "<mujoco/>").unwrap();
        let other_name = dir.join(".").join("s.xml");
        let e = check_output(&other_name, &[(&scene, "scene")]).unwrap_err();
        assert!(matches!(e, FileError::OutputIsInput { .. }), "{e}");
        std::os::unix::fs::symlink(&scene, dir.join("link.xml")).unwrap();
        assert!(check_output(&dir.join("link.xml"), &[(&scene, "scene")]).is_err());
        assert!(check_output(&dir.join("plan.json"), &[(&scene, "scene")]).is_ok());
        assert!(matches!(check_output(&dir, &[]), Err(FileError::OutputIsDirectory { .. })));
        assert!(matches!(check_output(&dir.join("no/such/p.json"), &[]), Err(FileError::NoFolder { .. })));
        assert!(check_output(Path::new("plan.json"), &[]).is_ok());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

//! Where a URDF's mesh `filename` points. ROS resolves `package://NAME/...` with its package
//! index; nudge has none, so it looks, in order, at the folders given with `--package
//! NAME=DIR`, at `ROS_PACKAGE_PATH` (a folder `NAME` inside one of its entries, or an entry that
//! is itself named `NAME`), and at the URDF's own folder and its ancestors (a URDF usually
//! lives inside its package, `NAME/urdf/robot.urdf`). urdf-rs's own `expand_package_path`
//! is not used: it runs `rospack` and panics when that fails.

use std::path::{Path, PathBuf};

/// The file a mesh `filename` names, resolved against the URDF's folder `base`.
///
/// # Errors
/// A message naming what was looked for (the caller names the URDF and the element).
pub fn resolve(filename: &str, base: &Path, packages: &[(String, PathBuf)]) -> Result<PathBuf, String> {
    let path = if let Some(rest) = filename.strip_prefix("package://") {
        let (name, inner) = rest.split_once('/').ok_or_else(|| format!("'{filename}': a package URI is package://NAME/PATH"))?;
        let root = find_package(name, base, packages).ok_or_else(|| {
            format!("'{filename}': package '{name}' not found (give it with --package {name}=DIR, or set ROS_PACKAGE_PATH)")
        })?;
        root.join(inner)
    } else if let Some(abs) = filename.strip_prefix("file://") {
        PathBuf::from(abs)
    } else if filename.contains("://") {
        return Err(format!("'{filename}': only package://, file:// and file paths are read (nudge fetches nothing from the network)"));
    } else {
        base.join(filename)
    };
    if !path.is_file() {
        return Err(format!("'{filename}': {} does not exist", path.display()));
    }
    Ok(path)
}

fn find_package(name: &str, base: &Path, packages: &[(String, PathBuf)]) -> Option<PathBuf> {
    if let Some((_, dir)) = packages.iter().find(|(n, _)| n == name) {
        return Some(dir.clone());
    }
    if let Some(paths) = std::env::var_os("ROS_PACKAGE_PATH") {
        for entry in std::env::split_paths(&paths) {
            if entry.join(name).is_dir() {
                return Some(entry.join(name));
            }
            if entry.file_name().is_some_and(|n| n == name) && entry.is_dir() {
                return Some(entry);
            }
        }
    }
    let base = base.canonicalize().unwrap_or_else(|_| base.to_path_buf());
    base.ancestors().find(|a| a.file_name().is_some_and(|n| n == name)).map(Path::to_path_buf)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn package_uris_resolve_from_flags_and_from_the_urdfs_own_package() {
        let root = std::env::temp_dir().join(format!("nudge-package-{}", std::process::id()));
        let pkg = root.join("my_robot");
        std::fs::create_dir_all(pkg.join("urdf")).unwrap();
        std::fs::create_dir_all(pkg.join("meshes")).unwrap();
        std::fs::write(pkg.join("meshes/a.stl"), b"x").unwrap();
        let urdf_dir = pkg.join("urdf");
        let want = pkg.canonicalize().unwrap().join("meshes/a.stl");
        assert_eq!(resolve("package://my_robot/meshes/a.stl", &urdf_dir, &[]).unwrap(), want);
        assert_eq!(resolve("package://other/meshes/a.stl", &root, &[("other".into(), pkg.clone())]).unwrap(), pkg.join("meshes/a.stl"));
        assert_eq!(resolve("../meshes/a.stl", &urdf_dir, &[]).unwrap(), urdf_dir.join("../meshes/a.stl"));
        assert!(resolve("package://nowhere/a.stl", &urdf_dir, &[]).unwrap_err().contains("package 'nowhere' not found"));
        assert!(resolve("package://my_robot/meshes/b.stl", &urdf_dir, &[]).unwrap_err().contains("does not exist"));
        assert!(resolve("https://example.com/a.stl", &urdf_dir, &[]).unwrap_err().contains("network"));
        let _ = std::fs::remove_dir_all(&root);
    }
}

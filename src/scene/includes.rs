//! Every file a scene is made of besides itself: its `<include>`s (recursively) and the asset
//! files they name (meshes, skins, height fields, textures), each with the sha256 of its bytes,
//! so that a plan can record them and a replay can refuse a scene whose parts changed.
//!
//! Paths resolve as MuJoCo 3.17 resolves them: an include's `file` relative to the folder of
//! the top-level scene file (at every depth); an asset's `file` relative to that folder joined
//! with the `<compiler>`'s `meshdir` (meshes, skins, height fields) or `texturedir` (textures),
//! each defaulting to `assetdir`. Absolute paths stay as they are.

use super::SceneError;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One file of a scene: its path relative to the scene file's folder (as written in the MJCF,
/// with the compiler's asset folder in front for assets) and the sha256 of its bytes.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SceneFile {
    pub file: String,
    pub sha256: String,
}

/// Include depth at which the search stops; MuJoCo reports deeper cycles itself.
const MAX_DEPTH: usize = 16;

/// The asset folders of `<compiler>` (relative to the scene's folder).
#[derive(Default, Clone)]
struct AssetDirs {
    asset: Option<String>,
    mesh: Option<String>,
    texture: Option<String>,
}

impl AssetDirs {
    fn mesh_dir(&self) -> Option<&str> {
        self.mesh.as_deref().or(self.asset.as_deref())
    }
    fn texture_dir(&self) -> Option<&str> {
        self.texture.as_deref().or(self.asset.as_deref())
    }
}

/// The files `scene` includes, in the order MuJoCo meets them, each once.
///
/// # Errors
/// A file that cannot be read or is not well-formed XML (named in the error), as MuJoCo would
/// refuse it too.
pub fn included_files(scene: &Path) -> Result<Vec<SceneFile>, SceneError> {
    let folder = scene.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut found: Vec<String> = Vec::new();
    let mut dirs = AssetDirs::default();
    walk(scene, &folder, 0, &mut found, &mut dirs)?;
    let mut files: Vec<SceneFile> = Vec::new();
    for file in found {
        let path = folder.join(&file);
        let sha256 = crate::plan::sha256_file(&path).map_err(|source| SceneError::Io { path: path.clone(), source })?;
        files.push(SceneFile { file, sha256 });
    }
    Ok(files)
}

/// Reads one MJCF file and collects its includes (walked into) and asset files.
fn walk(path: &Path, folder: &Path, depth: usize, found: &mut Vec<String>, dirs: &mut AssetDirs) -> Result<(), SceneError> {
    let bytes = std::fs::read(path).map_err(|source| SceneError::Io { path: path.into(), source })?;
    let parser = xml::reader::EventReader::new(bytes.as_slice());
    let mut assets: Vec<(String, String)> = Vec::new();
    for event in parser {
        let event = event.map_err(|e| SceneError::Compile { path: path.into(), message: format!("not well-formed XML: {e}") })?;
        let xml::reader::XmlEvent::StartElement { name, attributes, .. } = event else { continue };
        let attr = |key: &str| attributes.iter().find(|a| a.name.local_name == key).map(|a| a.value.clone());
        match name.local_name.as_str() {
            "include" => {
                let Some(file) = attr("file") else { continue };
                if found.contains(&file) || depth >= MAX_DEPTH {
                    continue;
                }
                found.push(file.clone());
                walk(&folder.join(&file), folder, depth + 1, found, dirs)?;
            }
            "compiler" => {
                dirs.asset = attr("assetdir").or(dirs.asset.take());
                dirs.mesh = attr("meshdir").or(dirs.mesh.take());
                dirs.texture = attr("texturedir").or(dirs.texture.take());
            }
            kind @ ("mesh" | "skin" | "hfield" | "texture") => {
                if let Some(file) = attr("file") {
                    assets.push((kind.to_string(), file));
                }
            }
            _ => {}
        }
    }
    for (kind, file) in assets {
        let dir = if kind == "texture" { dirs.texture_dir() } else { dirs.mesh_dir() };
        let joined = match dir {
            Some(d) if !Path::new(&file).is_absolute() => PathBuf::from(d).join(&file).to_string_lossy().into_owned(),
            _ => file,
        };
        if !found.contains(&joined) {
            found.push(joined);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn includes_resolve_from_the_scene_folder_at_every_depth_and_assets_from_meshdir() {
        let dir = std::env::temp_dir().join(format!("nudge-includes-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("parts/meshes")).unwrap();
        std::fs::write(dir.join("scene.xml"), r#"<mujoco><compiler meshdir="parts/meshes"/><include file="parts/a.xml"/><!-- <include file="commented.xml"/> --></mujoco>"#).unwrap();
        // Nested: b.xml is named relative to the scene's folder, not to parts/.
        std::fs::write(dir.join("parts/a.xml"), r#"<mujocoinclude><include file="parts/b.xml"/><asset><mesh name="m" file="blade.stl"/></asset></mujocoinclude>"#).unwrap();
        std::fs::write(dir.join("parts/b.xml"), "<mujocoinclude/>").unwrap();
        std::fs::write(dir.join("parts/meshes/blade.stl"), "solid").unwrap();
        let files = included_files(&dir.join("scene.xml")).unwrap();
        let names: Vec<&str> = files.iter().map(|f| f.file.as_str()).collect();
        assert_eq!(names, ["parts/a.xml", "parts/b.xml", "parts/meshes/blade.stl"]);
        assert_eq!(files[1].sha256, crate::plan::sha256_file(&dir.join("parts/b.xml")).unwrap());
        std::fs::remove_file(dir.join("parts/b.xml")).unwrap();
        let err = included_files(&dir.join("scene.xml")).unwrap_err().to_string();
        assert!(err.contains("b.xml"), "{err}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

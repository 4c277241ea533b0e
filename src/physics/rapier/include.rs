//! `<include>` expansion for rapier3d-mjcf, whose parser takes only included files with a
//! `<mujoco>` root, while nudge's shared parts use MuJoCo's `<mujocoinclude>` root too. Each
//! `<include file="F"/>` is replaced by F's children (its root element's content), recursively;
//! as MuJoCo does, F is resolved against the folder of the top-level scene file.

use super::super::EngineError;
use std::path::Path;

/// Deeper nesting is refused (a file that includes itself would never end).
const MAX_DEPTH: usize = 8;

/// The scene file's text with every include expanded.
///
/// # Errors
/// [`EngineError::RapierLoad`] naming the include that cannot be read or has no root element.
pub fn expand(scene: &Path) -> Result<String, EngineError> {
    let folder = scene.parent().unwrap_or(Path::new("."));
    let text = read(scene, scene)?;
    expand_text(scene, folder, &text, 0)
}

fn read(scene: &Path, file: &Path) -> Result<String, EngineError> {
    std::fs::read_to_string(file).map_err(|e| EngineError::RapierLoad { path: scene.into(), element: format!("<include file=\"{}\">", file.display()), message: e.to_string() })
}

fn expand_text(scene: &Path, folder: &Path, text: &str, depth: usize) -> Result<String, EngineError> {
    let text = strip_comments(text);
    let mut out = String::with_capacity(text.len());
    let mut rest = text.as_str();
    while let Some(start) = rest.find("<include") {
        out.push_str(&rest[..start]);
        let tail = &rest[start..];
        let end = tail.find("/>").map(|e| e + 2).ok_or_else(|| bad(scene, tail, "an <include> element that does not end in />"))?;
        let element = &tail[..end];
        let file = attribute(element, "file").ok_or_else(|| bad(scene, element, "an <include> without a file attribute"))?;
        if depth >= MAX_DEPTH {
            return Err(bad(scene, element, &format!("includes nested deeper than {MAX_DEPTH} levels")));
        }
        let included = read(scene, &folder.join(file))?;
        let body = root_content(&strip_comments(&included)).ok_or_else(|| bad(scene, element, "the included file has no root element"))?;
        out.push_str(&expand_text(scene, folder, &body, depth + 1)?);
        rest = &tail[end..];
    }
    out.push_str(rest);
    Ok(out)
}

fn bad(scene: &Path, element: &str, message: &str) -> EngineError {
    let element: String = element.chars().take(80).collect();
    EngineError::RapierLoad { path: scene.into(), element: element.replace('\n', " "), message: message.into() }
}

fn strip_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find("<!--") {
        out.push_str(&rest[..i]);
        rest = rest[i..].find("-->").map_or("", |j| &rest[i + j + 3..]);
    }
    out.push_str(rest);
    out
}

/// The value of `name="..."` in an element's text.
fn attribute<'a>(element: &'a str, name: &str) -> Option<&'a str> {
    let key = format!("{name}=\"");
    let at = element.find(&key)? + key.len();
    let len = element[at..].find('"')?;
    Some(&element[at..at + len])
}

/// What lies between the root element's start and end tags (without an `<?xml?>` prolog).
fn root_content(text: &str) -> Option<String> {
    let mut rest = text.trim_start();
    if rest.starts_with("<?") {
        rest = &rest[rest.find("?>")? + 2..];
    }
    let open = rest.find('<')?;
    let open_end = open + rest[open..].find('>')?;
    if rest[..open_end].ends_with('/') {
        return Some(String::new());
    }
    let close = rest.rfind("</")?;
    (close > open_end).then(|| rest[open_end + 1..close].to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mujocoinclude_root_is_replaced_by_its_children() {
        assert_eq!(root_content("<?xml version=\"1.0\"?>\n<mujocoinclude>\n  <option timestep=\"0.002\"/>\n</mujocoinclude>\n").unwrap().trim(), "<option timestep=\"0.002\"/>");
        assert_eq!(root_content("<mujoco/>").unwrap(), "");
        assert_eq!(attribute("<include file=\"../mjcf/table.xml\"/>", "file"), Some("../mjcf/table.xml"));
    }

    #[test]
    fn shipped_scenes_expand_without_includes_left() {
        let scene = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/push_one.xml"));
        let text = expand(scene).unwrap();
        assert!(!text.contains("<include") && !text.contains("mujocoinclude") && text.contains("robot_vx"), "{text}");
    }
}

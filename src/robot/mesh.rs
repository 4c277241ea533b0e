//! Vertices of a mesh file (binary or ASCII STL, Wavefront OBJ). MuJoCo collides with a mesh's
//! convex hull, so the vertices are all the importer needs: it writes them into the MJCF's
//! `<mesh vertex=...>`, and MuJoCo builds the same hull from them as from the file.

use std::path::Path;

/// The largest mesh file read: a pusher's collision mesh is a few thousand triangles.
pub const MAX_MESH_BYTES: u64 = 64 << 20;

/// The distinct vertices of a mesh file in the order they first appear, in the file's units.
/// They stay `f32`, as the file stores them (STL) and MuJoCo keeps them (`mesh_vert`).
///
/// # Errors
/// A message (the caller names the file and the element): unreadable, an unknown format, a
/// malformed file, or fewer than four vertices (no volume, so no hull).
pub fn read_vertices(path: &Path) -> Result<Vec<[f32; 3]>, String> {
    let bytes = crate::files::read_bytes(path, "mesh", MAX_MESH_BYTES).map_err(|e| e.to_string())?;
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).unwrap_or_default();
    let raw = match ext.as_str() {
        "stl" => stl_vertices(&bytes),
        "obj" => obj_vertices(&bytes),
        _ => Err(format!("{}: only STL and OBJ meshes are read (MuJoCo's formats for collision; convert this one)", path.display())),
    }
    .map_err(|m| if m.starts_with(&path.display().to_string()) { m } else { format!("{}: {m}", path.display()) })?;
    let mut seen = std::collections::HashSet::new();
    let unique: Vec<[f32; 3]> = raw.into_iter().filter(|v| seen.insert(v.map(f32::to_bits))).collect();
    if let Some(v) = unique.iter().find(|v| v.iter().any(|x| !x.is_finite())) {
        return Err(format!("{}: a vertex is not finite ({v:?})", path.display()));
    }
    if unique.len() < 4 {
        return Err(format!("{}: {} distinct vertices; a collision mesh needs at least 4 (a volume)", path.display(), unique.len()));
    }
    Ok(unique)
}

/// Binary STL when the size matches the triangle count in its header, else ASCII STL.
fn stl_vertices(bytes: &[u8]) -> Result<Vec<[f32; 3]>, String> {
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if n.checked_mul(50).and_then(|b| b.checked_add(84)) == Some(bytes.len()) {
            let f = |o: usize| f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]);
            let mut out = Vec::with_capacity(3 * n);
            for t in 0..n {
                let base = 84 + 50 * t + 12; // after the facet normal
                for k in 0..3 {
                    let o = base + 12 * k;
                    out.push([f(o), f(o + 4), f(o + 8)]);
                }
            }
            return Ok(out);
        }
    }
    let text = std::str::from_utf8(bytes).map_err(|_| "neither a binary STL (its size does not match its triangle count) nor ASCII STL".to_string())?;
    if !text.trim_start().starts_with("solid") {
        return Err("neither a binary STL (its size does not match its triangle count) nor ASCII STL (no 'solid')".into());
    }
    text.lines()
        .map(str::trim)
        .filter(|l| l.starts_with("vertex"))
        .enumerate()
        .map(|(i, l)| three(&l["vertex".len()..]).ok_or_else(|| format!("ASCII STL vertex {} is not three numbers: '{l}'", i + 1)))
        .collect()
}

fn obj_vertices(bytes: &[u8]) -> Result<Vec<[f32; 3]>, String> {
    let text = std::str::from_utf8(bytes).map_err(|_| "an OBJ file must be text".to_string())?;
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.starts_with("v ") || l.starts_with("v\t"))
        .map(|(i, l)| three(&l[1..]).ok_or_else(|| format!("OBJ line {}: a vertex needs three numbers: '{}'", i + 1, l.trim())))
        .collect()
}

/// The first three numbers of a line (an OBJ vertex may carry a w or a colour after them).
fn three(rest: &str) -> Option<[f32; 3]> {
    let mut it = rest.split_whitespace().map(str::parse::<f32>);
    Some([it.next()?.ok()?, it.next()?.ok()?, it.next()?.ok()?])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_and_ascii_stl_and_obj_give_the_same_distinct_vertices() {
        let dir = std::env::temp_dir().join(format!("nudge-mesh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let v: [[f32; 3]; 4] = [[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]];
        let tris = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
        let mut bin = vec![0u8; 80];
        bin.extend_from_slice(&(tris.len() as u32).to_le_bytes());
        let mut ascii = String::from("solid t\n");
        for t in tris {
            bin.extend_from_slice(&[0u8; 12]);
            ascii += "facet normal 0 0 0\nouter loop\n";
            for k in t {
                for x in v[k] {
                    bin.extend_from_slice(&x.to_le_bytes());
                }
                ascii += &format!("vertex {} {} {}\n", v[k][0], v[k][1], v[k][2]);
            }
            bin.extend_from_slice(&[0u8; 2]);
            ascii += "endloop\nendfacet\n";
        }
        ascii += "endsolid t\n";
        let obj: String = v.iter().map(|p| format!("v {} {} {}\n", p[0], p[1], p[2])).collect::<String>() + "f 1 3 2\nf 1 2 4\n";
        std::fs::write(dir.join("b.stl"), bin).unwrap();
        std::fs::write(dir.join("a.stl"), ascii).unwrap();
        std::fs::write(dir.join("m.obj"), obj).unwrap();
        let sorted = |mut x: Vec<[f32; 3]>| {
            x.sort_by(|a, b| a.partial_cmp(b).unwrap());
            x
        };
        for f in ["b.stl", "a.stl", "m.obj"] {
            assert_eq!(sorted(read_vertices(&dir.join(f)).unwrap()), sorted(v.to_vec()), "{f}");
        }
        // Each vertex once, in the order of first appearance (triangle 0 is 0, 2, 1).
        assert_eq!(read_vertices(&dir.join("b.stl")).unwrap(), vec![v[0], v[2], v[1], v[3]]);
        std::fs::write(dir.join("m.dae"), "<COLLADA/>").unwrap();
        assert!(read_vertices(&dir.join("m.dae")).unwrap_err().contains("only STL and OBJ"));
        std::fs::write(dir.join("flat.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\n").unwrap();
        assert!(read_vertices(&dir.join("flat.obj")).unwrap_err().contains("at least 4"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}

//! Compiling an MJCF file with MuJoCo and reading the compiled model's arrays.

use super::SceneError;
use mujoco_rs::mujoco_c as ffi;
use mujoco_rs::prelude::MjModel;
use std::ffi::{CStr, CString};
use std::path::Path;

thread_local! {
    static WARNINGS: std::cell::RefCell<Vec<String>> = const { std::cell::RefCell::new(Vec::new()) };
}

unsafe extern "C" fn capture_warning(message: *const std::os::raw::c_char) {
    if message.is_null() {
        return;
    }
    // SAFETY: MuJoCo passes a NUL-terminated message.
    let text = unsafe { CStr::from_ptr(message) }.to_string_lossy().trim().to_string();
    WARNINGS.with(|w| w.borrow_mut().push(text));
}

/// The scene last compiled, named by MuJoCo's fatal-error handler.
static LAST_SCENE: std::sync::Mutex<Option<std::path::PathBuf>> = std::sync::Mutex::new(None);

/// MuJoCo's fatal errors (an arena too small for the scene, "mj_stackAlloc: out of memory", and
/// the like) must not return into MuJoCo, whose state is then undefined. Instead of MuJoCo's
/// default (a three-line `ERROR:` on stdout, MUJOCO_LOG.TXT in the current folder, exit 1),
/// nudge prints one line naming the scene and exits with 2 (bad input: the scene asks for more
/// than MuJoCo can give it).
unsafe extern "C" fn fatal_error(message: *const std::os::raw::c_char) {
    let text = if message.is_null() { String::new() } else { one_line(&unsafe { CStr::from_ptr(message) }.to_string_lossy()) };
    let scene = LAST_SCENE.lock().ok().and_then(|s| s.clone()).map(|p| format!("{}: ", p.display())).unwrap_or_default();
    eprintln!("nudge: error: {scene}MuJoCo failed: {text}");
    std::process::exit(2);
}

/// Routes MuJoCo's warnings into a per-thread buffer instead of stderr and MUJOCO_LOG.TXT:
/// compile warnings become [`SceneError::CompileWarning`], and simulation warnings are read
/// from `mjData.warning` by the propagator. Installs the fatal-error handler ([`fatal_error`]).
/// Idempotent.
pub fn capture_mujoco_warnings() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    // SAFETY: set once, before any other thread could read them through MuJoCo; the warning
    // handler is thread-safe (thread-local buffer), the error handler never returns.
    ONCE.call_once(|| unsafe {
        ffi::mju_user_warning = Some(capture_warning);
        ffi::mju_user_error = Some(fatal_error);
    });
}

/// Takes the warnings MuJoCo raised on this thread since the last call.
pub fn take_warnings() -> Vec<String> {
    WARNINGS.with(|w| std::mem::take(&mut *w.borrow_mut()))
}

/// MuJoCo's messages span lines ("Element 'x', line 10"); one line reads better in an error.
fn one_line(message: &str) -> String {
    message.lines().map(str::trim).filter(|l| !l.is_empty()).collect::<Vec<_>>().join("; ")
}

/// Compiles `path`, turning MuJoCo's compile errors and warnings into [`SceneError`]s.
///
/// mujoco-rs's loader drops the warning text that MuJoCo leaves in its error buffer when the
/// model still compiles, so the XML is compiled here through the C API to see it. The compiled
/// model is then handed to mujoco-rs as its binary (MJB) image, a copy of the compiled arrays:
/// the scene is compiled once (MuJoCo's compile time grows with the square of the body count).
pub fn compile(path: &Path) -> Result<MjModel, SceneError> {
    let text = path.to_str().ok_or_else(|| SceneError::BadPath { path: path.into() })?;
    let c_path = CString::new(text).map_err(|_| SceneError::BadPath { path: path.into() })?;
    crate::files::check_input(path, "scene", crate::files::MAX_SCENE_BYTES)?;
    capture_mujoco_warnings();
    if let Ok(mut last) = LAST_SCENE.lock() {
        *last = Some(path.to_path_buf());
    }
    take_warnings();
    let mut buffer = vec![0 as std::os::raw::c_char; 4096];
    // MuJoCo's parser and compiler both take time about quadratic in the bodies (10,000 take
    // minutes): count `<body` tags in the text first, then the parsed bodies exactly.
    let tags = count_body_tags(path, path.parent().unwrap_or(Path::new(".")), 0);
    if tags > MAX_BODIES {
        return Err(SceneError::TooManyBodies { path: path.into(), bodies: tags, limit: MAX_BODIES });
    }
    if let Some(bodies) = count_bodies(&c_path) {
        if bodies > MAX_BODIES {
            take_warnings();
            return Err(SceneError::TooManyBodies { path: path.into(), bodies, limit: MAX_BODIES });
        }
    }
    // SAFETY: c_path is NUL-terminated, the buffer outlives the call and its length is passed.
    let raw = unsafe { ffi::mj_loadXML(c_path.as_ptr(), std::ptr::null(), buffer.as_mut_ptr(), buffer.len() as i32) };
    // SAFETY: MuJoCo NUL-terminates what it writes; the buffer starts zeroed.
    let message = one_line(&unsafe { CStr::from_ptr(buffer.as_ptr()) }.to_string_lossy());
    let mut warnings = take_warnings();
    if raw.is_null() {
        return Err(SceneError::Compile { path: path.into(), message });
    }
    if !message.is_empty() {
        warnings.insert(0, message);
    }
    if !warnings.is_empty() {
        // SAFETY: raw came from mj_loadXML and is not used after this.
        unsafe { ffi::mj_deleteModel(raw) };
        return Err(SceneError::CompileWarning { path: path.into(), message: one_line(&warnings.join("\n")) });
    }
    // SAFETY: raw is a valid compiled model; the image buffer has the size MuJoCo asks for, and
    // raw is deleted once, after the image is written.
    let image = unsafe {
        let size = ffi::mj_sizeModel(raw);
        let mut image = vec![0u8; size as usize];
        ffi::mj_saveModel(raw, std::ptr::null(), image.as_mut_ptr() as *mut std::os::raw::c_void, size);
        ffi::mj_deleteModel(raw);
        image
    };
    let model = MjModel::from_buffer(&image).map_err(|e| SceneError::Compile { path: path.into(), message: one_line(&e.to_string()) });
    take_warnings();
    model
}

/// The most bodies a scene may have (the world body not counted). nudge's scenes have a few
/// dozen; MuJoCo compiles 1,000 free boxes in about a second and 3,000 in about 12 s on this
/// project's 2-core machines (BENCHMARKS.md §7), and every propagation steps every body.
pub const MAX_BODIES: usize = 1000;

/// `<body` tags outside comments in `path` and the files it includes (their paths relative to
/// the scene's folder `folder`, as MuJoCo resolves them), at most 8 levels deep; unreadable files count
/// nothing (the parser reports them). A quick upper-bound check before MuJoCo parses the scene.
fn count_body_tags(path: &Path, folder: &Path, depth: usize) -> usize {
    let Ok(text) = std::fs::read_to_string(path) else { return 0 };
    let mut plain = String::with_capacity(text.len());
    let mut rest = text.as_str();
    while let Some(i) = rest.find("<!--") {
        plain.push_str(&rest[..i]);
        rest = rest[i..].find("-->").map_or("", |j| &rest[i + j + 3..]);
    }
    plain.push_str(rest);
    let mut n = plain.matches("<body").count();
    if depth < 8 {
        for piece in plain.split("<include").skip(1) {
            let attrs = piece.split('>').next().unwrap_or("");
            let file = attrs.split("file=").nth(1).and_then(|v| {
                let quote = v.chars().next()?;
                v[quote.len_utf8()..].split(quote).next()
            });
            if let Some(file) = file {
                n += count_body_tags(&folder.join(file), folder, depth + 1);
            }
            if n > MAX_BODIES {
                break;
            }
        }
    }
    n
}

/// The bodies of the MJCF file (includes and all), from MuJoCo's parser without compiling;
/// `None` when it does not parse (the compiler then says why).
fn count_bodies(c_path: &CStr) -> Option<usize> {
    let mut buffer = vec![0 as std::os::raw::c_char; 1024];
    // SAFETY: c_path is NUL-terminated; the buffer outlives the call and its length is passed;
    // the spec is only walked, then deleted once.
    unsafe {
        let spec = ffi::mj_parseXML(c_path.as_ptr(), std::ptr::null(), buffer.as_mut_ptr(), buffer.len() as i32);
        if spec.is_null() {
            return None;
        }
        let mut n = 0usize;
        let mut element = ffi::mjs_firstElement(spec, ffi::mjtObj::mjOBJ_BODY);
        while !element.is_null() {
            n += 1;
            element = ffi::mjs_nextElement(spec, element);
        }
        ffi::mj_deleteSpec(spec);
        // The world body is an element of the spec too.
        Some(n.saturating_sub(1))
    }
}

/// Read-only views of the compiled model's arrays.
pub struct ModelView<'a> {
    pub m: &'a ffi::mjModel,
}

macro_rules! array {
    ($name:ident, $field:ident, $ty:ty, $count:ident, $stride:expr) => {
        pub fn $name(&self, i: usize) -> &'a [$ty] {
            assert!(i < self.m.$count as usize, concat!(stringify!($name), " index out of range"));
            // SAFETY: MuJoCo allocates $count * stride entries for this array.
            unsafe { std::slice::from_raw_parts(self.m.$field.add(i * $stride), $stride) }
        }
    };
}

impl<'a> ModelView<'a> {
    pub fn new(model: &'a MjModel) -> Self {
        ModelView { m: model.ffi() }
    }
    pub fn nbody(&self) -> usize {
        self.m.nbody as usize
    }
    pub fn ngeom(&self) -> usize {
        self.m.ngeom as usize
    }
    pub fn nsite(&self) -> usize {
        self.m.nsite as usize
    }
    pub fn nu(&self) -> usize {
        self.m.nu as usize
    }
    pub fn nkey(&self) -> usize {
        self.m.nkey as usize
    }
    pub fn npair(&self) -> usize {
        self.m.npair as usize
    }
    pub fn nnumeric(&self) -> usize {
        self.m.nnumeric as usize
    }
    pub fn ntext(&self) -> usize {
        self.m.ntext as usize
    }
    /// The values of `<custom><numeric>` element `i`.
    pub fn numeric_data(&self, i: usize) -> &'a [f64] {
        assert!(i < self.nnumeric());
        // SAFETY: numeric i holds numeric_size[i] values from numeric_adr[i] in numeric_data.
        unsafe {
            let adr = *self.m.numeric_adr.add(i) as usize;
            let size = *self.m.numeric_size.add(i) as usize;
            std::slice::from_raw_parts(self.m.numeric_data.add(adr), size)
        }
    }
    /// The vertices of mesh `i` in the mesh's own frame (MuJoCo re-centres a mesh at its
    /// centroid and aligns it with its principal axes; `geom_pos`/`geom_quat` put it back).
    pub fn mesh_vertices(&self, i: usize) -> Vec<[f64; 3]> {
        assert!(i < self.m.nmesh as usize);
        // SAFETY: mesh i owns mesh_vertnum[i] vertices (3 floats each) from mesh_vertadr[i].
        unsafe {
            let adr = *self.m.mesh_vertadr.add(i) as usize;
            let n = *self.m.mesh_vertnum.add(i) as usize;
            let v = std::slice::from_raw_parts(self.m.mesh_vert.add(3 * adr), 3 * n);
            v.chunks_exact(3).map(|c| [c[0] as f64, c[1] as f64, c[2] as f64]).collect()
        }
    }

    /// Points whose convex hull is geom `g`'s shape or its bounding box, in the frame of the
    /// body that carries it (full 3-D rotation: a mesh's principal-axes frame may swap axes).
    pub fn geom_hull_points(&self, g: usize) -> Vec<[f64; 3]> {
        let local: Vec<[f64; 3]> = if self.geom_type(g)[0] == ffi::mjtGeom::mjGEOM_MESH as i32 && self.geom_dataid(g)[0] >= 0 {
            self.mesh_vertices(self.geom_dataid(g)[0] as usize)
        } else {
            let a = self.geom_aabb(g);
            box_corners([a[0], a[1], a[2]], [a[3], a[4], a[5]])
        };
        let (p, q) = (self.geom_pos(g), self.geom_quat(g));
        local.iter().map(|v| {
            let r = rotate(q, *v);
            [p[0] + r[0], p[1] + r[1], p[2] + r[2]]
        }).collect()
    }

    /// The string of `<custom><text>` element `i`.
    pub fn text_data(&self, i: usize) -> String {
        assert!(i < self.ntext());
        // SAFETY: text i is a NUL-terminated string from text_adr[i] in text_data.
        unsafe { CStr::from_ptr(self.m.text_data.add(*self.m.text_adr.add(i) as usize)).to_string_lossy().into_owned() }
    }
    array!(body_parent, body_parentid, i32, nbody, 1);
    array!(body_root, body_rootid, i32, nbody, 1);
    array!(body_jntnum, body_jntnum, i32, nbody, 1);
    array!(body_jntadr, body_jntadr, i32, nbody, 1);
    array!(body_pos, body_pos, f64, nbody, 3);
    array!(body_quat, body_quat, f64, nbody, 4);
    array!(body_subtreemass, body_subtreemass, f64, nbody, 1);
    array!(jnt_type, jnt_type, i32, njnt, 1);
    array!(jnt_axis, jnt_axis, f64, njnt, 3);
    array!(jnt_pos, jnt_pos, f64, njnt, 3);
    array!(jnt_qposadr, jnt_qposadr, i32, njnt, 1);
    array!(jnt_dofadr, jnt_dofadr, i32, njnt, 1);
    array!(geom_type, geom_type, i32, ngeom, 1);
    array!(geom_body, geom_bodyid, i32, ngeom, 1);
    array!(geom_contype, geom_contype, i32, ngeom, 1);
    array!(geom_conaffinity, geom_conaffinity, i32, ngeom, 1);
    array!(geom_condim, geom_condim, i32, ngeom, 1);
    array!(geom_priority, geom_priority, i32, ngeom, 1);
    array!(geom_size, geom_size, f64, ngeom, 3);
    array!(geom_pos, geom_pos, f64, ngeom, 3);
    array!(geom_quat, geom_quat, f64, ngeom, 4);
    array!(geom_aabb, geom_aabb, f64, ngeom, 6);
    array!(geom_friction, geom_friction, f64, ngeom, 3);
    array!(geom_dataid, geom_dataid, i32, ngeom, 1);
    array!(site_type, site_type, i32, nsite, 1);
    array!(site_body, site_bodyid, i32, nsite, 1);
    array!(site_size, site_size, f64, nsite, 3);
    array!(site_pos, site_pos, f64, nsite, 3);
    array!(site_quat, site_quat, f64, nsite, 4);
    array!(actuator_trntype, actuator_trntype, i32, nu, 1);
    array!(actuator_trnid, actuator_trnid, i32, nu, 2);
    array!(actuator_gainprm, actuator_gainprm, f64, nu, ffi::mjNGAIN as usize);
    array!(actuator_biasprm, actuator_biasprm, f64, nu, ffi::mjNBIAS as usize);
    array!(actuator_ctrllimited, actuator_ctrllimited, bool, nu, 1);
    array!(actuator_ctrlrange, actuator_ctrlrange, f64, nu, 2);
    array!(actuator_forcelimited, actuator_forcelimited, bool, nu, 1);
    array!(actuator_forcerange, actuator_forcerange, f64, nu, 2);
    array!(dof_damping, dof_damping, f64, nv, 1);
    array!(pair_geom1, pair_geom1, i32, npair, 1);
    array!(pair_geom2, pair_geom2, i32, npair, 1);
    array!(pair_friction, pair_friction, f64, npair, 5);
    array!(pair_dim, pair_dim, i32, npair, 1);

    pub fn key_qpos(&self, k: usize) -> &'a [f64] {
        let nq = self.m.nq as usize;
        assert!(k < self.nkey());
        // SAFETY: nkey * nq entries.
        unsafe { std::slice::from_raw_parts(self.m.key_qpos.add(k * nq), nq) }
    }
    pub fn key_qvel(&self, k: usize) -> &'a [f64] {
        let nv = self.m.nv as usize;
        assert!(k < self.nkey());
        // SAFETY: nkey * nv entries.
        unsafe { std::slice::from_raw_parts(self.m.key_qvel.add(k * nv), nv) }
    }
    pub fn qpos0(&self) -> &'a [f64] {
        // SAFETY: nq entries.
        unsafe { std::slice::from_raw_parts(self.m.qpos0, self.m.nq as usize) }
    }

    fn name_at(&self, adr: *mut i32, i: usize) -> String {
        // SAFETY: adr arrays index into the NUL-separated `names` buffer.
        unsafe {
            let start = *adr.add(i) as usize;
            CStr::from_ptr(self.m.names.add(start)).to_string_lossy().into_owned()
        }
    }
    pub fn body_name(&self, i: usize) -> String {
        self.name_at(self.m.name_bodyadr, i)
    }
    pub fn jnt_name(&self, i: usize) -> String {
        self.name_at(self.m.name_jntadr, i)
    }
    pub fn geom_name(&self, i: usize) -> String {
        self.name_at(self.m.name_geomadr, i)
    }
    pub fn site_name(&self, i: usize) -> String {
        self.name_at(self.m.name_siteadr, i)
    }
    pub fn actuator_name(&self, i: usize) -> String {
        self.name_at(self.m.name_actuatoradr, i)
    }
    pub fn key_name(&self, i: usize) -> String {
        self.name_at(self.m.name_keyadr, i)
    }
    pub fn numeric_name(&self, i: usize) -> String {
        self.name_at(self.m.name_numericadr, i)
    }
    pub fn text_name(&self, i: usize) -> String {
        self.name_at(self.m.name_textadr, i)
    }

    /// A readable label for a geom: its name, or `geom #i` when it has none.
    pub fn geom_label(&self, i: usize) -> String {
        let n = self.geom_name(i);
        if n.is_empty() {
            format!("geom #{i}")
        } else {
            format!("geom '{n}'")
        }
    }
}

/// Rotates `v` by the unit quaternion `q` (w, x, y, z).
pub fn rotate(q: &[f64], v: [f64; 3]) -> [f64; 3] {
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    // v + 2w (u x v) + 2 u x (u x v), u = (x, y, z)
    let t = [2.0 * (y * v[2] - z * v[1]), 2.0 * (z * v[0] - x * v[2]), 2.0 * (x * v[1] - y * v[0])];
    [v[0] + w * t[0] + (y * t[2] - z * t[1]), v[1] + w * t[1] + (z * t[0] - x * t[2]), v[2] + w * t[2] + (x * t[1] - y * t[0])]
}

/// The eight corners of the box with centre `c` and half-sizes `h`.
pub fn box_corners(c: [f64; 3], h: [f64; 3]) -> Vec<[f64; 3]> {
    let mut out = Vec::with_capacity(8);
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                out.push([c[0] + sx * h[0], c[1] + sy * h[1], c[2] + sz * h[2]]);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn body_tags_are_counted_outside_comments_and_through_includes_without_panicking() {
        let dir = std::env::temp_dir().join(format!("nudge-body-tags-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("part.xml"), "<mujoco><body/><body/></mujoco>").unwrap();
        let cases = [
            ("<mujoco><worldbody><body/><!-- <body/> --><body></body></worldbody></mujoco>", 2),
            ("<mujoco><worldbody><include file=\"part.xml\"/><include file='part.xml'/></worldbody></mujoco>", 4),
            // Broken or hostile text: no panic, a count all the same.
            ("<mujoco><include file=é part.xml\"/><include file=\"missing.xml\"/><include/><include file=", 0),
            ("<body<!-- unterminated <body", 1),
        ];
        for (i, (text, want)) in cases.iter().enumerate() {
            let path = dir.join(format!("s{i}.xml"));
            std::fs::write(&path, text).unwrap();
            assert_eq!(count_body_tags(&path, &dir, 0), *want, "{text}");
        }
        // An include cycle ends at the depth bound.
        std::fs::write(dir.join("cycle.xml"), "<mujoco><body/><include file=\"cycle.xml\"/></mujoco>").unwrap();
        assert_eq!(count_body_tags(&dir.join("cycle.xml"), &dir, 0), 9);
        let _ = std::fs::remove_dir_all(&dir);
    }
}

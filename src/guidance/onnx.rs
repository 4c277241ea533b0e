//! Learned guidance: the generator and policy networks trained in `train/` and exported to
//! ONNX, run through ONNX Runtime (`ort`, loaded at run time from the library that
//! `scripts/setup.sh` installs, or from `NUDGE_ORT_DYLIB` / `ORT_DYLIB_PATH`).
//!
//! The graphs take raw physical inputs in the object's frame (normalisation is inside them):
//! generator `z (B, latent)`, `cond (B, 7) = (dx, dy, dyaw, half_x, half_y, mass, friction)` ->
//! `pose (B, 4) = (x, y, cos yaw, sin yaw)`; policy `obs (B, 11) = (x, y, cos, sin of the robot,
//! dx, dy, dyaw, half_x, half_y, mass, friction)` -> `action (B, 4) = (vx, vy, vyaw, duration)`.
//!
//! The networks were trained for desired displacements up to the range that model.json records
//! (`desired_displacement_range`: about one push, e.g. 0.29 m and 0.5 rad). The planner's
//! desired object states lie anywhere in the workspace, with any yaw, so the desired
//! displacement is brought into that range before it goes in: the translation is shortened
//! along its direction and the rotation clamped, like an RRT's step size. Outside the range
//! the networks would extrapolate, and what they return there is not what they learned.

use super::{ActionLimits, Command, Generator, ObjectQuery, Policy};
use crate::geometry::Pose2;
use crate::guidance::simple::standard_normal;
use crate::scene::Scene;
use ort::session::Session;
use ort::value::Tensor;
use rand::RngCore;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

pub const MODEL_FORMAT: &str = "nudge-model/1";

#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    #[error("{path}: no trained model here (expected model.json, generator.onnx, policy.onnx; train one with train/train.py)")]
    Missing { path: PathBuf },
    #[error("{path}: {message}")]
    Invalid { path: PathBuf, message: String },
    #[error("{path}: the model was trained for another robot ('{model_robot}', signature {model_signature:.12}...), the scene's robot has signature {scene_signature:.12}...")]
    WrongRobot { path: PathBuf, model_robot: String, model_signature: String, scene_signature: String },
    #[error("ONNX Runtime cannot be loaded from {path}: {message} (run scripts/setup.sh, or set NUDGE_ORT_DYLIB)")]
    Runtime { path: PathBuf, message: String },
    #[error("{path}: ONNX Runtime: {message}")]
    Onnx { path: PathBuf, message: String },
}

/// What model.json says about one network file.
struct NetworkSpec {
    file: PathBuf,
    inputs: Vec<(String, usize)>,
    output: (String, usize),
}

/// The robot a model folder was trained for.
pub struct ModelInfo {
    pub dir: PathBuf,
    pub robot: String,
    pub signature: String,
    pub latent: usize,
}

fn ort_library() -> PathBuf {
    std::env::var_os("NUDGE_ORT_DYLIB").or_else(|| std::env::var_os("ORT_DYLIB_PATH")).map(PathBuf::from).unwrap_or_else(|| PathBuf::from(env!("NUDGE_DEFAULT_ORT_DYLIB")))
}

fn environment() -> Result<&'static ort::environment::Environment, ModelError> {
    static ENV: OnceLock<Result<ort::environment::Environment, String>> = OnceLock::new();
    let path = ort_library();
    let env = ENV.get_or_init(|| {
        if !path.exists() {
            return Err("the file does not exist".into());
        }
        ort::init_from(&path).map_err(|e| e.to_string())?.with_name("nudge").build().map_err(|e| e.to_string())
    });
    env.as_ref().map_err(|message| ModelError::Runtime { path: path.clone(), message: message.clone() })
}

fn invalid(path: &Path, message: impl Into<String>) -> ModelError {
    ModelError::Invalid { path: path.to_path_buf(), message: message.into() }
}

fn network_spec(json: &serde_json::Value, key: &str, dir: &Path, path: &Path) -> Result<NetworkSpec, ModelError> {
    let n = json.get("files").and_then(|f| f.get(key)).ok_or_else(|| invalid(path, format!("files.{key} is missing")))?;
    let file = n.get("file").and_then(|f| f.as_str()).ok_or_else(|| invalid(path, format!("files.{key}.file is missing")))?;
    let width = |t: &serde_json::Value, what: &str| -> Result<(String, usize), ModelError> {
        let name = t.get("name").and_then(|x| x.as_str()).ok_or_else(|| invalid(path, format!("files.{key}: a {what} without a name")))?;
        let w = t.get("shape").and_then(|s| s.get(1)).and_then(|w| w.as_u64()).ok_or_else(|| invalid(path, format!("files.{key}: {what} '{name}' needs shape [batch, N]")))?;
        Ok((name.to_string(), w as usize))
    };
    let inputs = n.get("inputs").and_then(|i| i.as_array()).ok_or_else(|| invalid(path, format!("files.{key}.inputs is missing")))?;
    let outputs = n.get("outputs").and_then(|i| i.as_array()).ok_or_else(|| invalid(path, format!("files.{key}.outputs is missing")))?;
    let output = width(outputs.first().ok_or_else(|| invalid(path, format!("files.{key} has no output")))?, "output")?;
    Ok(NetworkSpec { file: dir.join(file), inputs: inputs.iter().map(|i| width(i, "input")).collect::<Result<_, _>>()?, output })
}

fn open_session(spec: &NetworkSpec) -> Result<Session, ModelError> {
    let env = environment()?;
    if !spec.file.exists() {
        return Err(ModelError::Missing { path: spec.file.clone() });
    }
    let onnx = |e: ort::Error| ModelError::Onnx { path: spec.file.clone(), message: e.to_string() };
    let builder = Session::builder(env).map_err(onnx)?;
    // One thread per session: the planners parallelise over trials, not inside a query.
    let mut builder = builder.with_intra_threads(1).map_err(|e| ModelError::Onnx { path: spec.file.clone(), message: e.to_string() })?;
    let session = builder.commit_from_file(&spec.file).map_err(onnx)?;
    check_signature(&session, spec)?;
    Ok(session)
}

/// The graph has the inputs and the output that model.json names, each with a dynamic first
/// (batch) dimension: the planner asks for `generator_tries` states at once, the evaluation for
/// hundreds, and a query that does not fit must not be the first to find out.
fn check_signature(session: &Session, spec: &NetworkSpec) -> Result<(), ModelError> {
    let bad = |message: String| ModelError::Onnx { path: spec.file.clone(), message };
    let names = |outlets: &[ort::value::Outlet]| outlets.iter().map(|o| o.name().to_string()).collect::<Vec<_>>();
    let check = |outlets: &[ort::value::Outlet], name: &str, what: &str| -> Result<(), ModelError> {
        let o = outlets.iter().find(|o| o.name() == name).ok_or_else(|| bad(format!("the graph has no {what} named '{name}' (model.json names it; the graph's are {:?})", names(outlets))))?;
        if let Some(first) = o.dtype().tensor_shape().and_then(|s| s.first().copied()) {
            if first > 0 {
                return Err(bad(format!("the batch dimension of {what} '{name}' is fixed at {first}; it must be dynamic")));
            }
        }
        Ok(())
    };
    for (name, _) in &spec.inputs {
        check(session.inputs(), name, "input")?;
    }
    check(session.outputs(), &spec.output.0, "output")
}

/// Reads model.json of a model folder (no networks loaded).
pub fn read_info(dir: &Path) -> Result<(ModelInfo, serde_json::Value), ModelError> {
    let path = dir.join("model.json");
    if !path.exists() {
        return Err(ModelError::Missing { path: dir.to_path_buf() });
    }
    let prefix = format!("{}: ", path.display());
    let text = crate::files::read_text(&path, "model.json", crate::files::MAX_MODEL_JSON_BYTES).map_err(|e| invalid(&path, e.to_string().trim_start_matches(&prefix).to_string()))?;
    let json: serde_json::Value = serde_json::from_str(&text).map_err(|e| invalid(&path, format!("not JSON: {e}")))?;
    let format = json.get("format").and_then(|f| f.as_str()).unwrap_or("");
    if format != MODEL_FORMAT {
        return Err(invalid(&path, format!("format is '{format}', expected '{MODEL_FORMAT}'")));
    }
    let robot = json.pointer("/robot/name").and_then(|r| r.as_str()).unwrap_or("").to_string();
    let signature = json.pointer("/data/meta/robot_signature").and_then(|r| r.as_str()).unwrap_or("").to_string();
    let latent = json.pointer("/generator/latent_dim").and_then(|l| l.as_u64()).unwrap_or(0) as usize;
    Ok((ModelInfo { dir: dir.to_path_buf(), robot, signature, latent }, json))
}

/// Finds the model folder under `models_root` trained for the scene's robot (by signature).
pub fn find_for_robot(models_root: &Path, scene: &Scene) -> Option<PathBuf> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(models_root).ok()?.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.is_dir()).collect();
    dirs.sort();
    dirs.into_iter().find(|d| read_info(d).is_ok_and(|(i, _)| i.signature == scene.robot.signature))
}

/// The largest desired displacement the networks were trained for (`None`: no limit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisplacementRange {
    pub max_translation: f64,
    pub max_rotation: f64,
}

impl DisplacementRange {
    /// Reads `desired_displacement_range` of model.json; a model without it is used unclamped.
    fn from_json(json: &serde_json::Value, path: &Path) -> Result<Option<DisplacementRange>, ModelError> {
        let Some(r) = json.get("desired_displacement_range") else { return Ok(None) };
        let get = |k: &str| r.get(k).and_then(serde_json::Value::as_f64).filter(|v| v.is_finite() && *v > 0.0);
        match (get("max_translation_m"), get("max_rotation_rad")) {
            (Some(max_translation), Some(max_rotation)) => Ok(Some(DisplacementRange { max_translation, max_rotation })),
            _ => Err(invalid(path, "desired_displacement_range needs positive max_translation_m and max_rotation_rad")),
        }
    }

    /// The displacement shortened along its direction and its rotation clamped into the range.
    pub fn clamp(&self, d: Pose2) -> Pose2 {
        let len = d.x.hypot(d.y);
        let s = if len > self.max_translation { self.max_translation / len } else { 1.0 };
        Pose2::new(d.x * s, d.y * s, d.yaw.clamp(-self.max_rotation, self.max_rotation))
    }
}

pub struct LearnedGenerator {
    session: Session,
    spec: NetworkSpec,
    latent: usize,
    range: Option<DisplacementRange>,
}

pub struct LearnedPolicy {
    session: Session,
    spec: NetworkSpec,
    range: Option<DisplacementRange>,
}

/// Loads the generator and policy of a model folder, checking that it was trained for the
/// scene's robot and that the tensors have the documented widths.
///
/// # Errors
/// A missing folder or file, a malformed model.json, another robot, wrong tensor shapes, or
/// ONNX Runtime refusing a file.
pub fn load(dir: &Path, scene: &Scene) -> Result<(LearnedGenerator, LearnedPolicy), ModelError> {
    let (info, json) = read_info(dir)?;
    let path = dir.join("model.json");
    if info.signature != scene.robot.signature {
        return Err(ModelError::WrongRobot { path, model_robot: info.robot, model_signature: info.signature, scene_signature: scene.robot.signature.clone() });
    }
    let gen = network_spec(&json, "generator", dir, &path)?;
    let pol = network_spec(&json, "policy", dir, &path)?;
    let latent = gen.inputs.iter().find(|(n, _)| n == "z").map(|(_, w)| *w).ok_or_else(|| invalid(&path, "the generator needs an input 'z'"))?;
    if info.latent != 0 && info.latent != latent {
        return Err(invalid(&path, format!("generator.latent_dim {} differs from input z's width {latent}", info.latent)));
    }
    let expect = |spec: &NetworkSpec, inputs: &[(&str, usize)], output: usize, what: &str| -> Result<(), ModelError> {
        let got: Vec<(&str, usize)> = spec.inputs.iter().map(|(n, w)| (n.as_str(), *w)).collect();
        if got != inputs || spec.output.1 != output {
            return Err(invalid(&path, format!("{what}: expected inputs {inputs:?} and an output of width {output}, model.json says {got:?} -> {}", spec.output.1)));
        }
        Ok(())
    };
    expect(&gen, &[("z", latent), ("cond", 7)], 4, "generator")?;
    expect(&pol, &[("obs", 11)], 4, "policy")?;
    let range = DisplacementRange::from_json(&json, &path)?;
    let generator = LearnedGenerator { session: open_session(&gen)?, spec: gen, latent, range };
    let policy = LearnedPolicy { session: open_session(&pol)?, spec: pol, range };
    // Dry runs catch graphs whose real shapes disagree with model.json, and, at two batch
    // sizes, graphs whose batch dimension is fixed (the planner asks for `generator_tries`
    // states at once, the evaluation for hundreds): such a graph is refused here, not at the
    // first query that does not fit.
    let mut g = generator;
    let mut p = policy;
    for n in [1, 3] {
        // ONNX Runtime's messages span lines; one line reads better in an error.
        let batch = |m: String| format!("{} (at batch size {n}: the batch dimension must be dynamic)", m.split_whitespace().collect::<Vec<_>>().join(" "));
        g.run(&[0.0; 7], n, &mut rand_chacha::ChaCha8Rng::seed_from_u64_const(0)).map_err(|m| ModelError::Onnx { path: g.spec.file.clone(), message: batch(m) })?;
        p.run(&vec![[0.0; 11]; n]).map_err(|m| ModelError::Onnx { path: p.spec.file.clone(), message: batch(m) })?;
    }
    Ok((g, p))
}

trait SeedConst {
    fn seed_from_u64_const(s: u64) -> Self;
}
impl SeedConst for rand_chacha::ChaCha8Rng {
    fn seed_from_u64_const(s: u64) -> Self {
        <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(s)
    }
}

fn condition(q: &ObjectQuery, range: Option<DisplacementRange>) -> [f32; 7] {
    let d = q.object.relative(&q.desired);
    let d = range.map_or(d, |r| r.clamp(d));
    let p = q.properties;
    [d.x as f32, d.y as f32, d.yaw as f32, p.half_extents[0] as f32, p.half_extents[1] as f32, p.mass as f32, p.friction as f32]
}

impl LearnedGenerator {
    /// Runs the generator on `n` latent samples for one condition; poses in the object frame.
    fn run(&mut self, cond: &[f32; 7], n: usize, rng: &mut dyn RngCore) -> Result<Vec<Pose2>, String> {
        let z: Vec<f32> = (0..n * self.latent).map(|_| standard_normal(rng) as f32).collect();
        let c: Vec<f32> = (0..n).flat_map(|_| cond.iter().copied()).collect();
        let z = Tensor::from_array(([n, self.latent], z)).map_err(|e| e.to_string())?;
        let c = Tensor::from_array(([n, 7usize], c)).map_err(|e| e.to_string())?;
        let out = self.session.run(ort::inputs!["z" => z, "cond" => c]).map_err(|e| e.to_string())?;
        let (shape, data) = out.get(self.spec.output.0.as_str()).ok_or_else(|| format!("the graph has no output named '{}' (model.json names it)", self.spec.output.0))?.try_extract_tensor::<f32>().map_err(|e| e.to_string())?;
        if shape.len() != 2 || shape[0] as usize != n || shape[1] != 4 {
            return Err(format!("output shape {shape:?}, expected [{n}, 4]"));
        }
        Ok(data.chunks(4).map(|r| Pose2::new(r[0] as f64, r[1] as f64, (r[3] as f64).atan2(r[2] as f64))).collect())
    }
}

impl Generator for LearnedGenerator {
    fn sample(&mut self, query: &ObjectQuery, rng: &mut dyn RngCore) -> Pose2 {
        self.sample_many(query, 1, rng)[0]
    }
    fn sample_many(&mut self, query: &ObjectQuery, n: usize, rng: &mut dyn RngCore) -> Vec<Pose2> {
        let cond = condition(query, self.range);
        match self.run(&cond, n.max(1), rng) {
            Ok(local) => local.iter().map(|l| query.object.compose(l)).collect(),
            // The dry runs at load time checked the graph at two batch sizes (so its batch
            // dimension is dynamic); a failure here is not input-driven.
            Err(e) => panic!("generator {} failed at run time: {e}", self.spec.file.display()),
        }
    }
    fn name(&self) -> &str {
        "learned"
    }
}

impl LearnedPolicy {
    fn run(&mut self, obs: &[[f32; 11]]) -> Result<Vec<[f64; 4]>, String> {
        let n = obs.len();
        let flat: Vec<f32> = obs.iter().flat_map(|o| o.iter().copied()).collect();
        let t = Tensor::from_array(([n, 11usize], flat)).map_err(|e| e.to_string())?;
        let out = self.session.run(ort::inputs!["obs" => t]).map_err(|e| e.to_string())?;
        let (shape, data) = out.get(self.spec.output.0.as_str()).ok_or_else(|| format!("the graph has no output named '{}' (model.json names it)", self.spec.output.0))?.try_extract_tensor::<f32>().map_err(|e| e.to_string())?;
        if shape.len() != 2 || shape[0] as usize != n || shape[1] != 4 {
            return Err(format!("output shape {shape:?}, expected [{n}, 4]"));
        }
        Ok(data.chunks(4).map(|r| [r[0] as f64, r[1] as f64, r[2] as f64, r[3] as f64]).collect())
    }
}

impl Policy for LearnedPolicy {
    fn action(&mut self, robot: &Pose2, q: &ObjectQuery, limits: &ActionLimits) -> Command {
        let r = q.object.relative(robot);
        let c = condition(q, self.range);
        let obs = [r.x as f32, r.y as f32, r.yaw.cos() as f32, r.yaw.sin() as f32, c[0], c[1], c[2], c[3], c[4], c[5], c[6]];
        let out = match self.run(&[obs]) {
            Ok(o) => o[0],
            Err(e) => panic!("policy {} failed at run time: {e}", self.spec.file.display()),
        };
        let v = q.object.rotate_out([out[0], out[1]]);
        Command { ctrl: limits.clamp_velocity([v[0], v[1], out[2]]), duration: limits.clamp_duration(out[3]) }
    }
    fn name(&self) -> &str {
        "learned"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_far_displacement_is_shortened_along_its_direction_and_its_rotation_clamped() {
        let r = DisplacementRange { max_translation: 0.3, max_rotation: 0.5 };
        let c = r.clamp(Pose2::new(1.2, -1.6, 2.5));
        assert!((c.x.hypot(c.y) - 0.3).abs() < 1e-12);
        assert!((c.y.atan2(c.x) - (-1.6f64).atan2(1.2)).abs() < 1e-12);
        assert_eq!(c.yaw, 0.5);
        assert_eq!(r.clamp(Pose2::new(0.0, 0.0, -3.0)).yaw, -0.5);
        // within the range, nothing changes
        let inside = Pose2::new(0.1, 0.2, -0.3);
        assert_eq!(r.clamp(inside), inside);
    }

    #[test]
    fn the_range_is_read_from_model_json_and_a_broken_one_is_refused() {
        let p = Path::new("model.json");
        let ok = serde_json::json!({"desired_displacement_range": {"max_translation_m": 0.25, "max_rotation_rad": 0.4}});
        assert_eq!(DisplacementRange::from_json(&ok, p).unwrap(), Some(DisplacementRange { max_translation: 0.25, max_rotation: 0.4 }));
        assert_eq!(DisplacementRange::from_json(&serde_json::json!({}), p).unwrap(), None);
        let bad = serde_json::json!({"desired_displacement_range": {"max_translation_m": -1.0, "max_rotation_rad": 0.4}});
        let e = DisplacementRange::from_json(&bad, p).unwrap_err().to_string();
        assert!(e.contains("model.json") && e.contains("max_translation_m"), "{e}");
    }
}

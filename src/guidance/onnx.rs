//! Learned guidance: the generator and policy networks trained in `train/` and exported to
//! ONNX, run through ONNX Runtime (`ort`, loaded at run time from the library that
//! `scripts/setup.sh` installs, or from `NUDGE_ORT_DYLIB` / `ORT_DYLIB_PATH`).
//!
//! The graphs take raw physical inputs in the object's frame (normalisation is inside them):
//! generator `z (B, latent)`, `cond (B, 7) = (dx, dy, dyaw, half_x, half_y, mass, friction)` ->
//! `pose (B, 4) = (x, y, cos yaw, sin yaw)`; policy `obs (B, 11) = (x, y, cos, sin of the robot,
//! dx, dy, dyaw, half_x, half_y, mass, friction)` -> `action (B, 4) = (vx, vy, vyaw, duration)`.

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
    builder.commit_from_file(&spec.file).map_err(onnx)
}

/// Reads model.json of a model folder (no networks loaded).
pub fn read_info(dir: &Path) -> Result<(ModelInfo, serde_json::Value), ModelError> {
    let path = dir.join("model.json");
    if !path.exists() {
        return Err(ModelError::Missing { path: dir.to_path_buf() });
    }
    let text = std::fs::read_to_string(&path).map_err(|e| invalid(&path, format!("cannot read: {e}")))?;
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

pub struct LearnedGenerator {
    session: Session,
    spec: NetworkSpec,
    latent: usize,
}

pub struct LearnedPolicy {
    session: Session,
    spec: NetworkSpec,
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
    let generator = LearnedGenerator { session: open_session(&gen)?, spec: gen, latent };
    let policy = LearnedPolicy { session: open_session(&pol)?, spec: pol };
    // A dry run catches graphs whose real shapes disagree with model.json.
    let mut g = generator;
    let mut p = policy;
    g.run(&[0.0; 7], 2, &mut rand_chacha::ChaCha8Rng::seed_from_u64_const(0)).map_err(|m| ModelError::Onnx { path: g.spec.file.clone(), message: m })?;
    p.run(&[[0.0; 11]]).map_err(|m| ModelError::Onnx { path: p.spec.file.clone(), message: m })?;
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

fn condition(q: &ObjectQuery) -> [f32; 7] {
    let d = q.object.relative(&q.desired);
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
        let (shape, data) = out[self.spec.output.0.as_str()].try_extract_tensor::<f32>().map_err(|e| e.to_string())?;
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
        let cond = condition(query);
        match self.run(&cond, n.max(1), rng) {
            Ok(local) => local.iter().map(|l| query.object.compose(l)).collect(),
            // The dry run at load time checked the graph; a failure here is not input-driven.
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
        let (shape, data) = out[self.spec.output.0.as_str()].try_extract_tensor::<f32>().map_err(|e| e.to_string())?;
        if shape.len() != 2 || shape[0] as usize != n || shape[1] != 4 {
            return Err(format!("output shape {shape:?}, expected [{n}, 4]"));
        }
        Ok(data.chunks(4).map(|r| [r[0] as f64, r[1] as f64, r[2] as f64, r[3] as f64]).collect())
    }
}

impl Policy for LearnedPolicy {
    fn action(&mut self, robot: &Pose2, q: &ObjectQuery, limits: &ActionLimits) -> Command {
        let r = q.object.relative(robot);
        let c = condition(q);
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

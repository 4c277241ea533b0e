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
use crate::guidance::simple::{standard_normal, SimpleGenerator, SimplePolicy};
use crate::scene::PhysicalProperties;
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
#[derive(Clone)]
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
        return Err(invalid(&spec.file, "the file does not exist (model.json lists it)"));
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

/// The object properties a model was trained on (model.json's `nu_ranges`): half-extents,
/// mass and floor friction, each a closed range, widened at both ends by half its width.
/// Far outside it the networks extrapolate badly: measured in planning, movable_wall's
/// 0.46 m wall (half-extent 0.23 m against the data's 0.03-0.08) made learned guidance 1.7x
/// slower than handing the wall to the simple pair. Just outside they still help: abc's
/// 0.2 m box (half-extent 0.1 m) planned faster with the networks than with the simple pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain {
    pub half_x: [f64; 2],
    pub half_y: [f64; 2],
    pub mass: [f64; 2],
    pub friction: [f64; 2],
}

impl Domain {
    /// How far outside a range a value may lie and still count as inside, relative to the
    /// range's width (see the type's comment for the measurements behind it).
    const SLACK: f64 = 0.5;

    fn from_json(json: &serde_json::Value, path: &Path) -> Result<Option<Domain>, ModelError> {
        let Some(r) = json.get("nu_ranges") else { return Ok(None) };
        let range = |k: &str| -> Result<[f64; 2], ModelError> {
            let get = |b: &str| r.pointer(&format!("/{k}/{b}")).and_then(serde_json::Value::as_f64).filter(|v| v.is_finite());
            match (get("min"), get("max")) {
                (Some(lo), Some(hi)) if lo <= hi => Ok([lo, hi]),
                _ => Err(invalid(path, format!("nu_ranges.{k} needs finite min <= max"))),
            }
        };
        Ok(Some(Domain { half_x: range("half_x")?, half_y: range("half_y")?, mass: range("mass_kg")?, friction: range("friction")? }))
    }

    /// What of `p` lies outside the domain, e.g. "half_y 0.230 m (trained 0.030-0.080)";
    /// empty when all of it is inside.
    pub fn outside(&self, p: &PhysicalProperties) -> Vec<String> {
        let mut out = Vec::new();
        for (name, unit, v, r) in [("half_x", " m", p.half_extents[0], self.half_x), ("half_y", " m", p.half_extents[1], self.half_y), ("mass", " kg", p.mass, self.mass), ("friction", "", p.friction, self.friction)] {
            let slack = Self::SLACK * (r[1] - r[0]);
            if v < r[0] - slack || v > r[1] + slack {
                out.push(format!("{name} {v:.3}{unit} (trained {:.3}-{:.3})", r[0], r[1]));
            }
        }
        out
    }

    pub fn contains(&self, p: &PhysicalProperties) -> bool {
        self.outside(p).is_empty()
    }
}

/// One line per object of `scene` outside the domain of the model in `dir` (empty when the
/// model records no domain or every object is inside).
///
/// # Errors
/// model.json cannot be read or its `nu_ranges` are malformed.
pub fn objects_outside_domain(dir: &Path, scene: &Scene) -> Result<Vec<String>, ModelError> {
    let (_, json) = read_info(dir)?;
    let Some(domain) = Domain::from_json(&json, &dir.join("model.json"))? else { return Ok(Vec::new()) };
    Ok(scene
        .objects
        .iter()
        .filter_map(|o| {
            let why = domain.outside(&o.properties);
            (!why.is_empty()).then(|| format!("object '{}' lies outside the learned model's training range ({}): the simple generator and policy stand in for the networks", o.name, why.join(", ")))
        })
        .collect())
}

/// The learned generator: the conditional GAN (Eq. 6-7), and optionally a selection step
/// that draws more GAN samples than asked for and keeps those with a low expected distance
/// L_theta (Eq. 2) under the forward models and the policy.
pub struct LearnedGenerator {
    session: Session,
    spec: NetworkSpec,
    latent: usize,
    range: Option<DisplacementRange>,
    scorer: Option<Scorer>,
    selection: Option<Selection>,
    domain: Option<Domain>,
    /// Whether objects outside `domain` go to `fallback` (off: the GAN answers for any object).
    guard: bool,
    /// Serves objects outside `domain`.
    fallback: SimpleGenerator,
}

/// How the learned generator picks its states among the GAN's proposals. A state is scored
/// with the DPG policy's own action from it (not the refined one: scoring 16 states x 49
/// candidates would cost a dozen times more).
///
/// The GAN was trained to mimic MCMC samples of p(x_r) ∝ exp(-L_theta(x_r)/T), and it does so
/// loosely (its samples' mean L is a third higher than the MCMC's, and the states it proposes
/// are often too far from the object for one push). Drawing `proposals` samples (at least 3n)
/// and keeping `n` of them with probability ∝ exp(-L/temperature) (Gumbel top-k, without replacement)
/// moves the samples towards that target at the cost of one batched pass of the policy and
/// the two forward models. `temperature` 0 keeps the `n` lowest. With `prior`, the simple
/// generator's state without its noise (centred behind the object, facing the push) is one
/// more proposal: where the cGAN's states are weak (a plain box, a cylinder) the forward models
/// can pick the hand-made one, and where they are strong (a sliding or heavy box) they need not.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Selection {
    pub proposals: usize,
    pub temperature: f64,
    pub prior: bool,
}

impl Selection {
    /// The shipped setting (BENCHMARKS.md, "Learned guidance": measured against others).
    pub const DEFAULT: Selection = Selection { proposals: 16, temperature: 1e-3, prior: false };

    /// The setting a search's parameters ask for (`selection_proposals`, `selection_temperature`,
    /// `selection_prior`).
    pub fn of(params: &crate::planner::PlannerParams) -> Selection {
        Selection { proposals: params.selection_proposals as usize, temperature: params.selection_temperature, prior: params.selection_prior }
    }
}

/// f_mu and f_sigma2 with the weights of Eq. (2): the expected distance of actions.
struct ForwardModels {
    mu: Session,
    mu_spec: NetworkSpec,
    sigma2: Session,
    sigma2_spec: NetworkSpec,
    /// The weights w of Eq. (2) on (x, y, yaw), from model.json's `distance_weights`.
    weights: [f64; 3],
}

impl ForwardModels {
    /// Σ_j w_j (σ²_j + (μ_j − goal_j)²) for each row of `x` (12 columns: robot x, y, cos, sin;
    /// nu; action), all in the object's frame.
    fn expected_distance(&mut self, x: Vec<f32>, goal: [f32; 3]) -> Result<Vec<f64>, String> {
        let mu = run_single(&mut self.mu, &self.mu_spec, x.clone(), 12, 3).map_err(|e| format!("{}: {e}", self.mu_spec.file.display()))?;
        let sigma2 = run_single(&mut self.sigma2, &self.sigma2_spec, x, 12, 3).map_err(|e| format!("{}: {e}", self.sigma2_spec.file.display()))?;
        Ok(mu
            .chunks(3)
            .zip(sigma2.chunks(3))
            .map(|(m, v)| (0..3).map(|j| self.weights[j] * (v[j] as f64 + (m[j] as f64 - goal[j] as f64).powi(2))).sum())
            .collect())
    }
}

/// The forward models and a second copy of the policy: what scoring a robot state by Eq. (2)
/// needs.
struct Scorer {
    policy: Session,
    policy_spec: NetworkSpec,
    forward: ForwardModels,
}

/// Runs a network with one input of `width` columns on `rows` (row-major) and returns its
/// output of `out` columns, row-major.
fn run_single(session: &mut Session, spec: &NetworkSpec, rows: Vec<f32>, width: usize, out: usize) -> Result<Vec<f32>, String> {
    let n = rows.len() / width;
    let t = Tensor::from_array(([n, width], rows)).map_err(|e| e.to_string())?;
    let input = spec.inputs[0].0.as_str();
    let outputs = session.run(ort::inputs![input => t]).map_err(|e| e.to_string())?;
    let (shape, data) = outputs.get(spec.output.0.as_str()).ok_or_else(|| format!("the graph has no output named '{}' (model.json names it)", spec.output.0))?.try_extract_tensor::<f32>().map_err(|e| e.to_string())?;
    if shape.len() != 2 || shape[0] as usize != n || shape[1] as usize != out {
        return Err(format!("output shape {shape:?}, expected [{n}, {out}]"));
    }
    Ok(data.to_vec())
}

impl Scorer {
    /// L_theta for robot states `local` (object frame) under condition `cond` (the desired
    /// displacement and nu), with the policy's action from each: Σ_j w_j (σ²_j + (μ_j − d_j)²).
    fn expected_distance(&mut self, cond: &[f32; 7], local: &[Pose2]) -> Result<Vec<f64>, String> {
        let robot = |r: &Pose2| [r.x as f32, r.y as f32, r.yaw.cos() as f32, r.yaw.sin() as f32];
        let obs: Vec<f32> = local.iter().flat_map(|r| robot(r).into_iter().chain(cond.iter().copied())).collect();
        let actions = run_single(&mut self.policy, &self.policy_spec, obs, 11, 4).map_err(|e| format!("{}: {e}", self.policy_spec.file.display()))?;
        let x: Vec<f32> = local.iter().zip(actions.chunks(4)).flat_map(|(r, u)| robot(r).into_iter().chain(cond[3..].iter().copied()).chain(u.iter().copied())).collect();
        self.forward.expected_distance(x, [cond[0], cond[1], cond[2]])
    }
}

/// Indices of `n` of the candidates with losses `loss`, drawn without replacement with
/// probability ∝ exp(-loss / temperature) (Gumbel top-k), best key first; temperature 0 (or a
/// loss that is not finite) ranks by loss alone, ties by index.
pub fn select_low_loss(loss: &[f64], temperature: f64, n: usize, rng: &mut dyn RngCore) -> Vec<usize> {
    use rand::Rng;
    let mut keyed: Vec<(f64, usize)> = loss
        .iter()
        .enumerate()
        .map(|(i, &l)| {
            let l = if l.is_finite() { l } else { f64::INFINITY };
            if temperature > 0.0 {
                let u: f64 = rng.gen_range(f64::MIN_POSITIVE..1.0);
                (-l / temperature - (-u.ln()).ln(), i)
            } else {
                (-l, i)
            }
        })
        .collect();
    keyed.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    keyed.into_iter().take(n).map(|(_, i)| i).collect()
}

pub struct LearnedPolicy {
    session: Session,
    spec: NetworkSpec,
    range: Option<DisplacementRange>,
    /// With `guard` on, objects outside it get the simple policy's action.
    domain: Option<Domain>,
    guard: bool,
    /// With refinement on, the forward models that score the candidate actions.
    forward: Option<ForwardModels>,
    refine: bool,
    /// The action range the networks were trained on (model.json `action_limits`): the
    /// candidates stay inside it.
    speed_max: f64,
    duration: [f64; 2],
}

/// Candidate actions around the policy's `u` (object frame: vx, vy, vyaw, duration) for a robot
/// at `robot` (object frame) and an object to go to `goal` (x, y): the policy's own action first,
/// then its direction, that direction turned by ±0.15 rad, and the line from the robot to the
/// goal, each at 100 and 60 % of `speed_max` for 6 durations spread over `duration`; all
/// keep the policy's turning rate.
///
/// Why: measured under the forward models (BENCHMARKS.md, "Learned guidance"), the 64 x 64 DPG
/// policy stops short of the optimum of Eq. (2) — from behind a box it drives at half speed
/// where a full-speed push of the right length has a third of its expected distance — so the
/// planner asks the same models to compare it with these neighbours and takes the best.
pub fn refinement_candidates(u: [f64; 4], robot: [f64; 2], goal: [f64; 2], speed_max: f64, duration: [f64; 2]) -> Vec<[f64; 4]> {
    let mut out = vec![u];
    let own = if u[0].hypot(u[1]) > 1e-9 { u[1].atan2(u[0]) } else { (goal[1] - robot[1]).atan2(goal[0] - robot[0]) };
    let aim = (goal[1] - robot[1]).atan2(goal[0] - robot[0]);
    for heading in [own, own + 0.15, own - 0.15, aim] {
        for fraction in [1.0, 0.6] {
            let v = speed_max * fraction;
            for k in 0..6 {
                let d = duration[0] + (duration[1] - duration[0]) * (k as f64 + 1.0) / 6.0;
                out.push([v * heading.cos(), v * heading.sin(), u[2], d]);
            }
        }
    }
    out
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
    let pol_for_scorer = pol.clone();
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
    let domain = Domain::from_json(&json, &path)?;
    let fallback = SimpleGenerator::new(scene.robot.push_face);
    let generator = LearnedGenerator { session: open_session(&gen)?, spec: gen, latent, range, scorer: None, selection: None, domain, guard: false, fallback };
    let limits = json.get("action_limits");
    let speed_max = limits.and_then(|l| l.get("speed_max_m_s")).and_then(serde_json::Value::as_f64).filter(|v| v.is_finite() && *v > 0.0).unwrap_or(0.6);
    let duration = match limits.and_then(|l| l.get("duration_s")).and_then(|d| d.as_array()).map(|d| d.iter().filter_map(serde_json::Value::as_f64).collect::<Vec<_>>()) {
        Some(d) if d.len() == 2 && d[0].is_finite() && d[1].is_finite() && 0.0 < d[0] && d[0] < d[1] => [d[0], d[1]],
        _ => [0.05, 0.6],
    };
    let policy = LearnedPolicy { session: open_session(&pol)?, spec: pol, range, domain, guard: false, forward: open_forward(&json, dir, &path)?, refine: false, speed_max, duration };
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
    g.scorer = open_scorer(&json, dir, &path, &pol_for_scorer)?;
    Ok((g, p))
}

/// The forward models of a model folder whose model.json lists both (`None` when it lists
/// neither), checked by a dry run at two batch sizes.
fn open_forward(json: &serde_json::Value, dir: &Path, path: &Path) -> Result<Option<ForwardModels>, ModelError> {
    let listed = |k: &str| json.get("files").and_then(|f| f.get(k)).is_some();
    if !listed("forward_mu") && !listed("forward_sigma2") {
        return Ok(None);
    }
    let mu_spec = network_spec(json, "forward_mu", dir, path)?;
    let sigma2_spec = network_spec(json, "forward_sigma2", dir, path)?;
    for (spec, what) in [(&mu_spec, "forward_mu"), (&sigma2_spec, "forward_sigma2")] {
        if spec.inputs.len() != 1 || spec.inputs[0].1 != 12 || spec.output.1 != 3 {
            return Err(invalid(path, format!("{what}: expected one input of width 12 and an output of width 3")));
        }
    }
    let weights = match json.get("distance_weights").and_then(|w| w.as_array()) {
        Some(w) if w.len() == 3 && w.iter().all(|v| v.as_f64().is_some_and(|v| v.is_finite() && v >= 0.0)) && w.iter().any(|v| v.as_f64().is_some_and(|v| v > 0.0)) => [0, 1, 2].map(|j| w[j].as_f64().unwrap_or(0.0)),
        Some(_) => return Err(invalid(path, "distance_weights must be three finite weights >= 0, not all 0")),
        // The trainer's default (train/README.md, "Distance weights").
        None => [1.0, 1.0, 0.01],
    };
    let mut forward = ForwardModels { mu: open_session(&mu_spec)?, mu_spec, sigma2: open_session(&sigma2_spec)?, sigma2_spec, weights };
    for n in [1, 3] {
        let row = [-0.1f32, 0.0, 1.0, 0.0, 0.05, 0.05, 0.2, 0.4, 0.3, 0.0, 0.0, 0.3];
        forward.expected_distance(row.repeat(n), [0.1, 0.0, 0.0]).map_err(|m| invalid(path, format!("the forward models at batch size {n}: {}", m.split_whitespace().collect::<Vec<_>>().join(" "))))?;
    }
    Ok(Some(forward))
}

/// The generator's scorer: the forward models and a second session of the policy.
fn open_scorer(json: &serde_json::Value, dir: &Path, path: &Path, policy: &NetworkSpec) -> Result<Option<Scorer>, ModelError> {
    let Some(forward) = open_forward(json, dir, path)? else { return Ok(None) };
    Ok(Some(Scorer { policy: open_session(policy)?, policy_spec: policy.clone(), forward }))
}

impl LearnedPolicy {
    /// Turns refinement on (the best of the policy's action and its neighbours under the
    /// forward models) or off (the DPG policy's action as it is).
    ///
    /// # Errors
    /// Refinement asked of a model without forward models.
    pub fn set_refinement(&mut self, on: bool) -> Result<(), String> {
        if on && self.forward.is_none() {
            return Err(format!("{}: the model has no forward models (files.forward_mu, files.forward_sigma2), so its policy cannot be refined; use the dpg policy", self.spec.file.display()));
        }
        self.refine = on;
        Ok(())
    }

    /// Hands objects outside the model's training range to the simple policy (on), or lets the
    /// network answer for any object (off, the default: the paper's policy).
    pub fn set_guard(&mut self, on: bool) {
        self.guard = on;
    }
}

impl LearnedGenerator {
    /// Turns the selection step on (`Some`) or off (`None`: the GAN's samples as they come).
    ///
    /// # Errors
    /// Selection asked of a model without forward models.
    pub fn set_selection(&mut self, selection: Option<Selection>) -> Result<(), String> {
        if selection.is_some() && self.scorer.is_none() {
            return Err(format!("{}: the model has no forward models (files.forward_mu, files.forward_sigma2), so its generator cannot select; use the gan generator", self.spec.file.display()));
        }
        self.selection = selection;
        Ok(())
    }

    /// Hands objects outside the model's training range to the simple generator (on), or lets
    /// the GAN answer for any object (off, the default: the paper's generator).
    pub fn set_guard(&mut self, on: bool) {
        self.guard = on;
    }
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
        if self.guard && self.domain.is_some_and(|d| !d.contains(query.properties)) {
            return self.fallback.sample_many(query, n, rng);
        }
        let cond = condition(query, self.range);
        let n = n.max(1);
        // The planner asks for `generator_tries` (5) and gets the best of `proposals` (16); a
        // larger ask (the evaluation's figure draws 300) keeps the same ratio, about 1 in 3.
        let drawn = match self.selection {
            Some(sel) => sel.proposals.max(3 * n),
            None => n,
        };
        // The dry runs at load time checked every graph at two batch sizes (so their batch
        // dimensions are dynamic); a failure here is not input-driven.
        let mut local = match self.run(&cond, drawn, rng) {
            Ok(local) => local,
            Err(e) => panic!("generator {} failed at run time: {e}", self.spec.file.display()),
        };
        if self.selection.is_some_and(|s| s.prior) {
            local.push(query.object.relative(&self.fallback.centred(query)));
        }
        let chosen: Vec<usize> = match (self.selection, self.scorer.as_mut()) {
            (Some(sel), Some(scorer)) if local.len() > n => match scorer.expected_distance(&cond, &local) {
                Ok(loss) => {
                    select_low_loss(&loss, sel.temperature, n, rng)
                }
                Err(e) => panic!("generator selection failed at run time: {e}"),
            },
            _ => (0..n).collect(),
        };
        chosen.iter().map(|&i| query.object.compose(&local[i])).collect()
    }
    fn name(&self) -> &str {
        "learned"
    }
}

impl LearnedPolicy {
    fn run(&mut self, obs: &[[f32; 11]]) -> Result<Vec<[f64; 4]>, String> {
        let flat: Vec<f32> = obs.iter().flat_map(|o| o.iter().copied()).collect();
        let out = run_single(&mut self.session, &self.spec, flat, 11, 4)?;
        Ok(out.chunks(4).map(|r| [r[0] as f64, r[1] as f64, r[2] as f64, r[3] as f64]).collect())
    }
}

impl Policy for LearnedPolicy {
    fn action(&mut self, robot: &Pose2, q: &ObjectQuery, limits: &ActionLimits) -> Command {
        if self.guard && self.domain.is_some_and(|d| !d.contains(q.properties)) {
            return SimplePolicy.action(robot, q, limits);
        }
        let r = q.object.relative(robot);
        let c = condition(q, self.range);
        let obs = [r.x as f32, r.y as f32, r.yaw.cos() as f32, r.yaw.sin() as f32, c[0], c[1], c[2], c[3], c[4], c[5], c[6]];
        let out = match self.run(&[obs]) {
            Ok(o) => o[0],
            Err(e) => panic!("policy {} failed at run time: {e}", self.spec.file.display()),
        };
        // The command the robot runs for an object-frame action, inside the call's limits, and
        // whether the limits left it as it was.
        let command = |u: &[f64; 4]| {
            let v = q.object.rotate_out([u[0], u[1]]);
            let world = [v[0], v[1], u[2]];
            let cmd = Command { ctrl: limits.clamp_velocity(world), duration: limits.clamp_duration(u[3]) };
            (cmd, cmd.ctrl == world && cmd.duration == u[3])
        };
        if let (true, Some(forward)) = (self.refine, self.forward.as_mut()) {
            // Each candidate is scored as it will run: where the limits cut it, the cut action.
            let candidates: Vec<([f64; 4], Command)> = refinement_candidates(out, [r.x, r.y], [c[0] as f64, c[1] as f64], self.speed_max, self.duration)
                .into_iter()
                .map(|u| match command(&u) {
                    (cmd, true) => (u, cmd),
                    (cmd, false) => {
                        let l = q.object.rotate_into([cmd.ctrl[0], cmd.ctrl[1]]);
                        ([l[0], l[1], cmd.ctrl[2], cmd.duration], cmd)
                    }
                })
                .collect();
            let x: Vec<f32> = candidates.iter().flat_map(|(u, _)| obs[..4].iter().copied().chain(c[3..].iter().copied()).chain(u.iter().map(|&v| v as f32))).collect();
            return match forward.expected_distance(x, [c[0], c[1], c[2]]) {
                Ok(loss) => {
                    let best = loss.iter().enumerate().fold(0, |b, (i, l)| if *l < loss[b] { i } else { b });
                    candidates[best].1
                }
                Err(e) => panic!("policy refinement failed at run time: {e}"),
            };
        }
        command(&out).0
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
    fn selection_keeps_the_lowest_losses_at_zero_temperature_and_prefers_them_above_it() {
        use rand::SeedableRng;
        let loss = [0.5, 0.1, f64::NAN, 0.3, 0.1, 0.9];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        assert_eq!(select_low_loss(&loss, 0.0, 3, &mut rng), vec![1, 4, 3], "ties by index, NaN last");
        assert_eq!(select_low_loss(&loss, 0.0, 10, &mut rng).len(), loss.len(), "never more than there are");
        // Above zero: drawn without replacement, low losses far more often first.
        let mut first = [0usize; 6];
        for _ in 0..2000 {
            let pick = select_low_loss(&loss, 0.1, 2, &mut rng);
            assert_eq!(pick.len(), 2);
            assert_ne!(pick[0], pick[1]);
            first[pick[0]] += 1;
        }
        assert_eq!(first[2], 0, "a NaN loss is never preferred");
        assert!(first[1] + first[4] > 1400 && first[5] < 100, "{first:?}");
        // One seed, one choice.
        let a = select_low_loss(&loss, 0.1, 3, &mut rand_chacha::ChaCha8Rng::seed_from_u64(9));
        assert_eq!(a, select_low_loss(&loss, 0.1, 3, &mut rand_chacha::ChaCha8Rng::seed_from_u64(9)));
    }

    #[test]
    fn refinement_candidates_start_with_the_policys_action_and_stay_in_the_trained_range() {
        let u = [0.3, 0.0, 0.2, 0.6];
        let c = refinement_candidates(u, [-0.09, 0.0], [0.2, 0.0], 0.6, [0.05, 0.6]);
        assert_eq!(c.len(), 49);
        assert_eq!(c[0], u, "the policy's own action comes first, so it wins ties");
        for v in &c[1..] {
            assert!(v[0].hypot(v[1]) <= 0.6 + 1e-12 && (0.05..=0.6 + 1e-12).contains(&v[3]), "{v:?}");
            assert_eq!(v[2], u[2], "the turning rate is the policy's");
        }
        assert!(c.iter().any(|v| (v[0] - 0.6).abs() < 1e-12 && v[1].abs() < 1e-12), "a full-speed push along the policy's direction is among them");
        // A policy that does not move aims along the line to the goal.
        let still = refinement_candidates([0.0, 0.0, 0.0, 0.3], [0.0, -0.1], [0.0, 0.2], 0.6, [0.05, 0.6]);
        assert!(still[1][0].abs() < 1e-12 && still[1][1] > 0.0, "{:?}", still[1]);
    }

    #[test]
    fn the_domain_names_what_lies_outside_it() {
        let p = Path::new("model.json");
        let json = serde_json::json!({"nu_ranges": {"half_x": {"min": 0.03, "max": 0.08}, "half_y": {"min": 0.03, "max": 0.08}, "mass_kg": {"min": 0.05, "max": 1.0}, "friction": {"min": 0.05, "max": 1.0}}});
        let d = Domain::from_json(&json, p).unwrap().unwrap();
        let mut props = PhysicalProperties { mass: 0.2, friction: 0.5, half_extents: [0.05, 0.05], shape: crate::scene::ShapeKind::Box };
        assert!(d.contains(&props));
        props.half_extents = [0.025, 0.23];
        props.mass = 2.0;
        let why = d.outside(&props);
        assert_eq!(why.len(), 2, "half_x 0.025 lies within the slack: {why:?}");
        assert!(why[0].starts_with("half_y 0.230 m (trained 0.030-0.080)"), "{why:?}");
        assert!(why[1].starts_with("mass 2.000 kg (trained 0.050-1.000)"), "{why:?}");
        props.mass = 0.2;
        // Within the slack (half the range's width) beyond the recorded extremes counts as
        // inside: abc's 0.2 m box, half-extent 0.1.
        props.half_extents = [0.1, 0.05];
        assert!(d.contains(&props));
        props.half_extents = [0.106, 0.05];
        assert!(!d.contains(&props));
        assert_eq!(Domain::from_json(&serde_json::json!({}), p).unwrap(), None);
        let bad = serde_json::json!({"nu_ranges": {"half_x": {"min": 0.08, "max": 0.03}}});
        assert!(Domain::from_json(&bad, p).unwrap_err().to_string().contains("nu_ranges.half_x"));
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

/// model.json of a model folder and every network file it lists (`files.*.file`), each with
/// the sha256 of its bytes, paths relative to the folder: what a plan records of the models
/// that guided it.
///
/// # Errors
/// model.json cannot be read or is malformed, or a file it lists cannot be read.
pub fn model_files(dir: &Path) -> Result<Vec<crate::scene::SceneFile>, ModelError> {
    let (_, json) = read_info(dir)?;
    let path = dir.join("model.json");
    let mut names = vec!["model.json".to_string()];
    if let Some(files) = json.get("files").and_then(|f| f.as_object()) {
        for spec in files.values() {
            if let Some(file) = spec.get("file").and_then(|f| f.as_str()) {
                if !names.iter().any(|n| n == file) {
                    names.push(file.to_string());
                }
            }
        }
    }
    names
        .into_iter()
        .map(|file| {
            let sha256 = crate::plan::sha256_file(&dir.join(&file)).map_err(|e| invalid(&path, format!("cannot read {file}, which it lists: {e}")))?;
            Ok(crate::scene::SceneFile { file, sha256 })
        })
        .collect()
}

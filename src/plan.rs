//! The plan file (`nudge-plan/1`, guide part 2): reading, writing and replaying.

use crate::geometry::Pose2;
use crate::physics::{Action, Engine, EngineKind, PhysicsOverrides, RestState};
use crate::scene::{Scene, SceneFile};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

pub const FORMAT: &str = "nudge-plan/1";

#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    #[error("{path}: cannot read the plan: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{path}: not a nudge-plan/1 file: {message}")]
    Parse { path: PathBuf, message: String },
    #[error("{path}: format is '{found}', this nudge reads only '{FORMAT}'")]
    Format { path: PathBuf, found: String },
    #[error("{path}: the scene {scene} changed since the plan was made (sha256 {found}, plan says {expected})")]
    SceneChanged { path: PathBuf, scene: PathBuf, expected: String, found: String },
    #[error("{path}: the file {file} that the scene includes changed since the plan was made (sha256 {found}, plan says {expected})")]
    IncludeChanged { path: PathBuf, file: PathBuf, expected: String, found: String },
    #[error("{path}: cannot read the file {file} that the scene included when the plan was made: {source}")]
    IncludeMissing { path: PathBuf, file: PathBuf, source: std::io::Error },
    #[error("{path}: cannot read the scene {scene} that the plan names: {source}")]
    SceneMissing { path: PathBuf, scene: PathBuf, source: std::io::Error },
    #[error("{path}: {message}")]
    Inconsistent { path: PathBuf, message: String },
    /// A plan replayed or cross-checked by an engine other than the one named.
    #[error("{path}: the plan was made with engine '{plan}', not '{engine}' (replay it with the engine that made it; nudge crosscheck compares engines)")]
    EngineMismatch { path: PathBuf, plan: EngineKind, engine: EngineKind },
    #[error("{path}: cannot write the plan: {source}")]
    Write { path: PathBuf, source: std::io::Error },
    #[error(transparent)]
    File(#[from] crate::files::FileError),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActionKind {
    Transit,
    Transfer,
    Random,
}

impl ActionKind {
    /// The name plans use (`transit`, `transfer`, `random`), also in messages.
    pub fn name(self) -> &'static str {
        match self {
            ActionKind::Transit => "transit",
            ActionKind::Transfer => "transfer",
            ActionKind::Random => "random",
        }
    }
}

/// One action of a plan and the rest state it led to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanAction {
    pub kind: ActionKind,
    pub ctrl: [f64; 3],
    pub push_steps: u32,
    pub settle_steps: u32,
    pub qpos: Vec<f64>,
    pub robot: Pose2,
    pub objects: BTreeMap<String, Pose2>,
}

/// A nudge-plan/1 file. `stats` is free-form (each planner writes what it measured).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    pub format: String,
    pub scene: PathBuf,
    pub scene_sha256: String,
    pub mujoco_version: String,
    /// The engine that made the plan; absent (MuJoCo) in every plan before engines were named.
    #[serde(default, skip_serializing_if = "EngineKind::is_default")]
    pub engine: EngineKind,
    /// That engine's version, for engines other than MuJoCo (whose is `mujoco_version`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine_version: Option<String>,
    pub physics_overrides: PhysicsOverrides,
    pub timestep: f64,
    pub algorithm: String,
    pub guidance: String,
    pub seed: u64,
    pub solved: bool,
    pub stats: serde_json::Value,
    pub start_qpos: Vec<f64>,
    pub actions: Vec<PlanAction>,
    /// Every file the scene includes (MJCF includes and the asset files they name), relative
    /// to the scene's folder, with its sha256: a replay refuses the plan when one changed.
    /// Absent in plans of nudge before 0.2 and for scenes that include nothing.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub scene_includes: Vec<SceneFile>,
    /// The learned-model folder the search queried and its files' sha256; absent when no
    /// learned network was queried (simple guidance, or an algorithm that asks none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub models: Option<ModelsUsed>,
}

/// Where the learned networks of a plan came from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelsUsed {
    /// The model folder, relative to the plan file's folder (like `scene`).
    pub folder: PathBuf,
    /// model.json and every network file it lists, relative to the folder, with sha256.
    pub files: Vec<SceneFile>,
}

/// sha256 of a file's bytes, lower-case hex.
pub fn sha256_file(path: &Path) -> std::io::Result<String> {
    let bytes = std::fs::read(path)?;
    Ok(Sha256::digest(&bytes).iter().map(|b| format!("{b:02x}")).collect())
}

/// The path of `scene` as seen from the folder of `plan` (how plans store it), falling back to
/// the absolute scene path when there is no relative route (another drive, say).
pub fn scene_path_for_plan(scene: &Path, plan: &Path) -> PathBuf {
    let abs = |p: &Path| -> Option<PathBuf> {
        let p = if p.is_absolute() { p.to_path_buf() } else { std::env::current_dir().ok()?.join(p) };
        Some(normalize(&p))
    };
    let (Some(scene_abs), Some(plan_abs)) = (abs(scene), abs(plan)) else { return scene.to_path_buf() };
    let plan_dir = plan_abs.parent().map(Path::to_path_buf).unwrap_or_default();
    let s: Vec<_> = scene_abs.components().collect();
    let d: Vec<_> = plan_dir.components().collect();
    let common = s.iter().zip(&d).take_while(|(a, b)| a == b).count();
    if common == 0 {
        return scene_abs;
    }
    let mut rel = PathBuf::new();
    for _ in common..d.len() {
        rel.push("..");
    }
    for c in &s[common..] {
        rel.push(c.as_os_str());
    }
    rel
}

/// Removes `.` and resolves `..` lexically (no file-system access, so the plan need not exist).
fn normalize(p: &Path) -> PathBuf {
    use std::path::Component;
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other.as_os_str()),
        }
    }
    out
}

/// [`normalize`] for a relative path: `a/../b` is `b`, and leading `..` are kept.
fn normalize_relative(p: &Path) -> PathBuf {
    use std::path::Component;
    let mut parts: Vec<Component> = Vec::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(parts.last(), Some(Component::Normal(_))) => {
                parts.pop();
            }
            other => parts.push(other),
        }
    }
    parts.iter().map(|c| c.as_os_str()).collect()
}

#[cfg(feature = "mujoco")]
pub use crate::physics::mujoco_version;

impl PlanAction {
    pub fn new(kind: ActionKind, action: &Action, settle_steps: u32, end: &RestState, names: &[String]) -> Self {
        PlanAction {
            kind,
            ctrl: action.ctrl,
            push_steps: action.push_steps,
            settle_steps,
            qpos: end.qpos.clone(),
            robot: end.robot,
            objects: names.iter().cloned().zip(end.objects.iter().copied()).collect(),
        }
    }
}

// Making a new plan names the linked MuJoCo (and the engine's version).
#[cfg(feature = "mujoco")]
impl Plan {
    /// A plan of no actions yet for `scene`, to be written to `out`: the fields that say where
    /// it comes from are filled (the scene's sha256 and those of every file it includes), the
    /// run's are empty.
    ///
    /// # Errors
    /// The scene or a file it includes cannot be read.
    pub fn for_scene(scene: &Path, out: &Path, physics_overrides: PhysicsOverrides, timestep: f64, start_qpos: Vec<f64>) -> Result<Plan, crate::Error> {
        let sha = sha256_file(scene).map_err(|e| crate::Error::Io { path: scene.into(), message: e.to_string() })?;
        let includes = crate::scene::included_files(scene)?;
        Ok(Plan { scene_includes: includes, ..Plan::new(scene, out, sha, physics_overrides, timestep, start_qpos) })
    }

    /// A plan of no actions yet for `scene` (its bytes hashed to `scene_sha256`; no includes
    /// recorded), to be written to `out`: the fields that say where it comes from are filled,
    /// the run's are empty.
    pub fn new(scene: &Path, out: &Path, scene_sha256: String, physics_overrides: PhysicsOverrides, timestep: f64, start_qpos: Vec<f64>) -> Plan {
        Plan {
            format: FORMAT.into(),
            scene: scene_path_for_plan(scene, out),
            scene_sha256,
            mujoco_version: mujoco_version(),
            engine: EngineKind::Mujoco,
            engine_version: None,
            physics_overrides,
            timestep,
            algorithm: String::new(),
            guidance: String::new(),
            seed: 0,
            solved: false,
            stats: serde_json::Value::Null,
            start_qpos,
            actions: Vec::new(),
            scene_includes: Vec::new(),
            models: None,
        }
    }

    /// The plan as made by `engine`: its name, and its version unless it is MuJoCo (whose
    /// version every plan carries as `mujoco_version`).
    pub fn with_engine(mut self, engine: EngineKind) -> Plan {
        self.engine = engine;
        self.engine_version = (!engine.is_default()).then(|| engine.version());
        self
    }
}

impl Plan {
    /// Checks that `engine` is the one that made the plan (exact replays need it).
    pub fn check_engine(&self, plan_path: &Path, engine: EngineKind) -> Result<(), PlanError> {
        if self.engine != engine {
            return Err(PlanError::EngineMismatch { path: plan_path.into(), plan: self.engine, engine });
        }
        Ok(())
    }

    /// Reads a plan file.
    ///
    /// # Errors
    /// Unreadable file, malformed JSON, or another format version.
    pub fn read(path: &Path) -> Result<Plan, PlanError> {
        let text = crate::files::read_text(path, "plan", crate::files::MAX_PLAN_BYTES)?;
        let value: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| PlanError::Parse { path: path.into(), message: e.to_string() })?;
        if let Some(f) = value.get("format").and_then(|f| f.as_str()) {
            if f != FORMAT {
                return Err(PlanError::Format { path: path.into(), found: f.to_string() });
            }
        }
        let plan: Plan = serde_json::from_value(value).map_err(|e| PlanError::Parse { path: path.into(), message: e.to_string() })?;
        Ok(plan)
    }

    /// Writes the plan as pretty JSON (atomically: a temporary file renamed into place).
    ///
    /// # Errors
    /// The file cannot be written.
    pub fn write(&self, path: &Path) -> Result<(), PlanError> {
        let text = serde_json::to_string_pretty(self).expect("plans serialise");
        let tmp = path.with_extension("json.partial");
        let werr = |source| PlanError::Write { path: path.into(), source };
        std::fs::write(&tmp, text + "\n").map_err(werr)?;
        std::fs::rename(&tmp, path).map_err(|source| PlanError::Write { path: path.into(), source })
    }

    /// The scene file the plan refers to: `scene` is relative to the plan file's folder (as
    /// nudge writes it); for plans written by hand, a path relative to the current folder is
    /// tried second.
    pub fn resolve_scene(&self, plan_path: &Path) -> PathBuf {
        if self.scene.is_absolute() {
            return self.scene.clone();
        }
        let beside = plan_path.parent().map(|d| d.join(&self.scene)).unwrap_or_else(|| self.scene.clone());
        if beside.exists() || !self.scene.exists() {
            beside
        } else {
            self.scene.clone()
        }
    }

    /// Checks that no action has more steps than a valid action can have (its push at most
    /// [`MAX_PUSH_SECONDS`], its settling at most [`MAX_SETTLE_SECONDS`], at `timestep`), so
    /// that a doctored step count cannot make a replay or an animation run for hours.
    pub fn check_step_counts(&self, plan_path: &Path, timestep: f64) -> Result<(), PlanError> {
        let most = |seconds: f64| (seconds / timestep).ceil() as u64 + 1;
        for (i, a) in self.actions.iter().enumerate() {
            for (field, steps, seconds) in [("push_steps", a.push_steps, MAX_PUSH_SECONDS), ("settle_steps", a.settle_steps, MAX_SETTLE_SECONDS)] {
                if steps as u64 > most(seconds) {
                    return Err(PlanError::Inconsistent {
                        path: plan_path.into(),
                        message: format!("actions[{i}].{field} is {steps}, more than {seconds} s at the timestep {timestep} s ({} steps) that any action may last", most(seconds)),
                    });
                }
            }
        }
        Ok(())
    }

    /// Checks that the scene file is the one the plan was made in, and every file it included
    /// then (`scene_includes`, relative to the scene's folder) too.
    pub fn check_scene(&self, plan_path: &Path, scene_path: &Path) -> Result<(), PlanError> {
        let found = sha256_file(scene_path).map_err(|source| PlanError::SceneMissing { path: plan_path.into(), scene: scene_path.into(), source })?;
        if found != self.scene_sha256 {
            return Err(PlanError::SceneChanged { path: plan_path.into(), scene: scene_path.into(), expected: self.scene_sha256.clone(), found });
        }
        let folder = scene_path.parent().unwrap_or(Path::new(""));
        for inc in &self.scene_includes {
            let file = folder.join(&inc.file);
            // Named in errors as a user would write it (`mjcf/table.xml`, not `scenes/../mjcf/table.xml`).
            let shown = if file.is_absolute() { normalize(&file) } else { normalize_relative(&file) };
            let found = sha256_file(&file).map_err(|source| PlanError::IncludeMissing { path: plan_path.into(), file: shown.clone(), source })?;
            if found != inc.sha256 {
                return Err(PlanError::IncludeChanged { path: plan_path.into(), file: shown, expected: inc.sha256.clone(), found });
            }
        }
        Ok(())
    }
}

/// How one action replayed.
#[derive(Clone, Debug, Serialize)]
pub struct ReplayedAction {
    pub index: usize,
    pub kind: ActionKind,
    pub max_qpos_deviation: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct ReplayReport {
    pub actions: Vec<ReplayedAction>,
    pub max_qpos_deviation: f64,
    /// Every target in its goal at the end.
    pub solved: bool,
    pub final_robot: Pose2,
    pub final_objects: Vec<Pose2>,
}

/// Checks that the plan's vectors fit the scene and its numbers are finite and bounded.
///
/// # Errors
/// [`PlanError::Inconsistent`] naming the first field that does not fit.
pub fn check_fits(plan: &Plan, plan_path: &Path, scene: &Scene) -> Result<(), PlanError> {
    let bad = |message: String| PlanError::Inconsistent { path: plan_path.into(), message };
    if plan.start_qpos.len() != scene.nq {
        return Err(bad(format!("start_qpos has {} entries, the scene's model has nq = {}", plan.start_qpos.len(), scene.nq)));
    }
    if let Some(i) = plan.start_qpos.iter().position(|x| !x.is_finite()) {
        return Err(bad(format!("start_qpos[{i}] is not finite")));
    }
    plan.check_step_counts(plan_path, scene.timestep)?;
    for (i, a) in plan.actions.iter().enumerate() {
        if a.qpos.len() != scene.nq {
            return Err(bad(format!("actions[{i}].qpos has {} entries, the scene's model has nq = {}", a.qpos.len(), scene.nq)));
        }
        if a.ctrl.iter().any(|c| !c.is_finite()) {
            return Err(bad(format!("actions[{i}].ctrl is not finite")));
        }
    }
    Ok(())
}

/// Re-simulates a plan in `engine` exactly as any client following guide part 2 would: reset,
/// set `start_qpos` with zero velocity (MuJoCo: `mj_forward`), then per action `push_steps`
/// steps with `ctrl` and `settle_steps` steps with zero control (no rest detection, no validity
/// checks). Only the engine that made the plan reproduces it; the caller checks that.
///
/// # Errors
/// A plan whose vectors do not fit the scene's model.
pub fn replay(plan: &Plan, plan_path: &Path, scene: &Scene, engine: &mut dyn Engine) -> Result<ReplayReport, PlanError> {
    check_fits(plan, plan_path, scene)?;
    let sim = engine;
    let mut state = sim.start_state(scene, &plan.start_qpos);
    let mut report = Vec::new();
    let mut max_dev: f64 = 0.0;
    for (i, a) in plan.actions.iter().enumerate() {
        state = sim.run_open_loop(&state, a.ctrl, a.push_steps, a.settle_steps);
        let dev = state.qpos.iter().zip(&a.qpos).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        let dev = if dev.is_nan() { f64::INFINITY } else { dev };
        max_dev = max_dev.max(dev);
        report.push(ReplayedAction { index: i, kind: a.kind, max_qpos_deviation: dev });
    }
    Ok(ReplayReport {
        actions: report,
        max_qpos_deviation: max_dev,
        solved: scene.is_goal(&state.objects),
        final_robot: state.robot,
        final_objects: state.objects,
    })
}

/// The longest push an action may have (s): `nudge simulate` takes durations up to 60 s.
pub const MAX_PUSH_SECONDS: f64 = 60.0;
/// The longest settling an action may have (s): the largest `--t-max`.
pub const MAX_SETTLE_SECONDS: f64 = 600.0;

/// A replayed qpos must match the plan's to this (guide part 2).
pub const REPLAY_TOLERANCE: f64 = 1e-9;

/// Objects moved by more than this between two rest states make an action a transfer (m, rad).
pub const MOVED_TOLERANCE: f64 = 1e-3;

/// True when any object moved by more than [`MOVED_TOLERANCE`] in position or yaw.
pub fn objects_moved(before: &[Pose2], after: &[Pose2]) -> bool {
    before.iter().zip(after).any(|(a, b)| a.position_distance(b) > MOVED_TOLERANCE || crate::geometry::wrap_angle(a.yaw - b.yaw).abs() > MOVED_TOLERANCE)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scene_paths_are_stored_relative_to_the_plan() {
        let cwd = std::env::current_dir().unwrap();
        assert_eq!(scene_path_for_plan(Path::new("scenes/a.xml"), Path::new("plan.json")), PathBuf::from("scenes/a.xml"));
        assert_eq!(scene_path_for_plan(Path::new("scenes/a.xml"), Path::new("out/p.json")), PathBuf::from("../scenes/a.xml"));
        assert_eq!(scene_path_for_plan(&cwd.join("scenes/a.xml"), Path::new("./out/x/../p.json")), PathBuf::from("../scenes/a.xml"));
    }

    #[test]
    fn objects_moved_uses_the_tolerance() {
        let a = [Pose2::new(0.0, 0.0, 0.0)];
        assert!(!objects_moved(&a, &[Pose2::new(0.0005, 0.0, 0.0)]));
        assert!(objects_moved(&a, &[Pose2::new(0.002, 0.0, 0.0)]));
        assert!(objects_moved(&a, &[Pose2::new(0.0, 0.0, 0.01)]));
    }
}

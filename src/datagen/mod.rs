//! Training data for the learned guidance: robot-object interactions in an obstacle-free world
//! (one robot, one object with random shape, mass and floor friction), each propagated through
//! the same MuJoCo bridge as the planner, recorded in the object's initial frame.
//!
//! Sampling (documented ranges, `Ranges::default()`):
//! - shape: a box (probability 0.6) with half-extents in [0.03, 0.08] m, else a cylinder of
//!   radius [0.03, 0.07] m; half-height 0.03 m;
//! - mass log-uniform in [0.05, 1.0] kg; sliding friction log-uniform in [0.05, 1.0] (covers
//!   the shipped scenes and sliding objects);
//! - robot: at a random bearing around the object, its pushing face 0–0.25 m from the object's
//!   edge, facing the object within N(0, 0.6 rad) (20% of samples: uniform yaw), not touching it;
//! - action: 70% aimed at the object (direction within N(0, 0.4 rad), speed in [0.1, 0.6] m/s),
//!   30% uniform over the velocity limits; yaw rate uniform over its limits, scaled by 0.3 for
//!   aimed actions; duration uniform in [0.05, 0.6] s (`Ranges::duration`, `--duration-range`).
//!
//! Samples come in tasks of `chunk` samples that share one object (one compiled model); task k
//! draws from ChaCha8(seed) on stream k, so the file depends on the seed, not on the threads.
//!
//! **Shards.** With a [`Shard`] other than the whole job, a run makes only a contiguous range
//! of tasks ([`Shard::range`] of the task count) and records the shard in its `meta`
//! (`"shard": {"index", "count", "tasks": [first, end), "total_tasks"}`); [`merge`] joins the
//! shards of one job into the file one run would have written, byte for byte.

pub mod npz;

use crate::geometry::{wrap_angle, Pose2};
use crate::guidance::simple::standard_normal;
use crate::physics::{mujoco_engine, Action, Contact, PropagationSettings, Propagator, RestState};
use crate::shard::Shard;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

#[derive(Clone, Debug, Serialize)]
pub struct Ranges {
    pub box_probability: f64,
    pub box_half_extent: [f64; 2],
    pub cylinder_radius: [f64; 2],
    pub half_height: f64,
    pub mass: [f64; 2],
    pub friction: [f64; 2],
    pub robot_gap: [f64; 2],
    pub duration: [f64; 2],
}

impl Default for Ranges {
    fn default() -> Self {
        Ranges {
            box_probability: 0.6,
            box_half_extent: [0.03, 0.08],
            cylinder_radius: [0.03, 0.07],
            half_height: 0.03,
            mass: [0.05, 1.0],
            friction: [0.05, 1.0],
            robot_gap: [0.0, 0.25],
            duration: [0.05, 0.6],
        }
    }
}

#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DatagenError {
    #[error("{path}: {message}")]
    Robot { path: PathBuf, message: String },
    #[error(transparent)]
    Scene(#[from] crate::scene::SceneError),
    #[error("{path}: cannot write the data: {source}")]
    Write { path: PathBuf, source: std::io::Error },
    /// A file `datagen merge` cannot join: not a nudge data shard, or not of the same job.
    #[error("{path}: {message}")]
    Merge { path: PathBuf, message: String },
}

/// Samples per task (one object, one compiled model) unless `--chunk` says otherwise.
pub const DEFAULT_CHUNK: usize = 50;

pub struct DatagenSettings {
    pub robot: PathBuf,
    /// The actuators include (default: `robot_actuators.xml` beside the robot's folder).
    pub actuators: Option<PathBuf>,
    pub samples: usize,
    pub seed: u64,
    pub threads: usize,
    pub chunk: usize,
    pub ranges: Ranges,
    /// The part of the tasks to make ([`Shard::WHOLE`] for all of them).
    pub shard: Shard,
}

impl DatagenSettings {
    /// The tasks of the whole job, and the range of them this shard makes.
    pub fn tasks(&self) -> (usize, std::ops::Range<usize>) {
        let tasks = self.samples.div_ceil(self.chunk.max(1));
        (tasks, self.shard.range(tasks))
    }

    /// The samples this shard asks for (every sample of its tasks).
    pub fn shard_samples(&self) -> usize {
        let chunk = self.chunk.max(1);
        let (_, range) = self.tasks();
        (range.end * chunk).min(self.samples) - (range.start * chunk).min(self.samples)
    }
}

/// One task's rows.
#[derive(Default)]
struct Rows {
    x_r: Vec<f64>,
    nu: Vec<f64>,
    u: Vec<f64>,
    dx_o: Vec<f64>,
    valid: Vec<bool>,
}

fn log_uniform(rng: &mut ChaCha8Rng, r: [f64; 2]) -> f64 {
    (rng.gen_range(r[0].ln()..=r[1].ln())).exp()
}

/// The shared parts an obstacle-free world is made of: `table.xml`, the robot include and the
/// actuators include (absolute paths).
#[derive(Clone, Debug)]
pub struct WorldParts {
    pub table: PathBuf,
    pub robot: PathBuf,
    pub actuators: PathBuf,
}

impl WorldParts {
    /// Finds the parts for a robot include: `table.xml` in the nearest folder above the robot's
    /// that holds one (`mjcf/` for `mjcf/robots/gripper.xml` and for an imported
    /// `mjcf/robots/urdf/spatula.xml`), and, unless given, the actuators: `NAME.actuators.xml`
    /// beside the robot when there is one (what `nudge robot import` writes), else
    /// `robot_actuators.xml` beside `table.xml`.
    ///
    /// # Errors
    /// A robot or actuators file that cannot be read, or missing shared parts.
    pub fn for_robot(robot: &Path, actuators: Option<&Path>) -> Result<WorldParts, DatagenError> {
        let abs = robot.canonicalize().map_err(|e| DatagenError::Robot { path: robot.to_path_buf(), message: format!("cannot read the robot: {e}") })?;
        let above = abs.parent().and_then(Path::parent).map(Path::to_path_buf).unwrap_or_default();
        let folder = above.ancestors().find(|f| f.join("table.xml").is_file()).map(Path::to_path_buf).unwrap_or(above);
        let table = folder.join("table.xml");
        let own = crate::robot::writer::actuators_path(&abs);
        let actuators = match actuators {
            Some(a) => a.canonicalize().map_err(|e| DatagenError::Robot { path: a.to_path_buf(), message: format!("cannot read the actuators: {e}") })?,
            None if own.is_file() => own,
            None => folder.join("robot_actuators.xml"),
        };
        for f in [&table, &actuators] {
            if !f.exists() {
                return Err(DatagenError::Robot { path: robot.to_path_buf(), message: format!("expected the shared part {} beside the robots folder", f.display()) });
            }
        }
        Ok(WorldParts { table, robot: abs, actuators })
    }

    /// Compiles the robot with one object (`object_geom`, an MJCF `<geom>` of class "object")
    /// at the origin, on an open floor; `tag` keeps temporary file names apart.
    ///
    /// # Errors
    /// The temporary file cannot be written, or the world does not compile.
    pub fn build(&self, object_geom: &str, tag: &str) -> Result<crate::scene::LoadedScene, DatagenError> {
        self.build_with(object_geom, "", tag)
    }

    /// [`build`](Self::build) with more of the world: `extra` is MJCF placed in `<worldbody>`
    /// after the object (walls, other objects).
    ///
    /// # Errors
    /// The temporary file cannot be written, or the world does not compile.
    pub fn build_with(&self, object_geom: &str, extra: &str, tag: &str) -> Result<crate::scene::LoadedScene, DatagenError> {
        self.with_world_file(object_geom, extra, tag, |file| Ok(crate::scene::load(file)?))
    }

    /// Writes the world of [`build_with`](Self::build_with) to a temporary scene file, runs
    /// `open` on its path (to compile it, or to load it in more than one engine) and removes the
    /// file again, whatever `open` returned.
    ///
    /// # Errors
    /// The temporary file cannot be written, or what `open` returns.
    pub fn with_world_file<T, E: From<DatagenError>>(&self, object_geom: &str, extra: &str, tag: &str, open: impl FnOnce(&Path) -> Result<T, E>) -> Result<T, E> {
        let xml = world_xml(&self.table, &self.robot, &self.actuators, object_geom, extra);
        let file = std::env::temp_dir().join(format!("nudge-world-{}-{tag}.xml", std::process::id()));
        std::fs::write(&file, xml).map_err(|source| DatagenError::Write { path: file.clone(), source })?;
        let opened = open(&file);
        let _ = std::fs::remove_file(&file);
        opened
    }
}

/// A robot include is either a body for `<worldbody>` (the gripper, the disk) or, when it
/// needs assets such as meshes (the claw), a top-level include with its own `<asset>` and
/// `<worldbody>` sections.
pub fn is_top_level_include(robot: &Path) -> bool {
    std::fs::read_to_string(robot).is_ok_and(|text| without_xml_comments(&text).contains("<worldbody"))
}

/// `text` with its `<!-- ... -->` comments removed (an unclosed comment runs to the end).
fn without_xml_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find("<!--") {
        out.push_str(&rest[..i]);
        rest = match rest[i..].find("-->") {
            Some(j) => &rest[i + j + 3..],
            None => "",
        };
    }
    out.push_str(rest);
    out
}

fn world_xml(table: &Path, robot: &Path, actuators: &Path, object_geom: &str, extra: &str) -> String {
    let include = format!(r#"<include file="{}"/>"#, robot.display());
    let (inside, top) = if is_top_level_include(robot) { (String::new(), include) } else { (include, String::new()) };
    format!(
        r#"<mujoco model="datagen">
  <include file="{table}"/>
  {top}
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1" contype="1" conaffinity="1"/>
    <site name="workspace" type="box" pos="0 0 0.001" size="3 3 0.001"/>
    {inside}
    <body name="object" pos="0 0 0">
      <freejoint/>
      {object_geom}
    </body>
    {extra}
  </worldbody>
  <include file="{actuators}"/>
</mujoco>
"#,
        table = table.display(),
        actuators = actuators.display()
    )
}

/// The two shapes datagen's objects have.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ObjectClass {
    Box,
    Cylinder,
}

impl ObjectClass {
    pub const ALL: [ObjectClass; 2] = [ObjectClass::Box, ObjectClass::Cylinder];

    pub fn name(self) -> &'static str {
        match self {
            ObjectClass::Box => "box",
            ObjectClass::Cylinder => "cylinder",
        }
    }
}

/// One task's object: its class and its MJCF `<geom>` (class "object").
#[derive(Clone, Debug)]
pub struct ObjectDraw {
    pub class: ObjectClass,
    pub geom: String,
}

/// The random generator of task `task` of a job of `seed` (ChaCha8 on stream `task`).
pub fn task_rng(seed: u64, task: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(task as u64);
    rng
}

/// A task's object (module docs): mass, friction, then the shape, drawn in that order.
pub fn draw_object(rng: &mut ChaCha8Rng, r: &Ranges) -> ObjectDraw {
    let mass = log_uniform(rng, r.mass);
    let friction = log_uniform(rng, r.friction);
    if rng.gen_bool(r.box_probability) {
        let (hx, hy) = (rng.gen_range(r.box_half_extent[0]..=r.box_half_extent[1]), rng.gen_range(r.box_half_extent[0]..=r.box_half_extent[1]));
        ObjectDraw { class: ObjectClass::Box, geom: format!(r#"<geom class="object" type="box" size="{hx} {hy} {}" mass="{mass}" friction="{friction} 0.005 0.0001"/>"#, r.half_height) }
    } else {
        let rad = rng.gen_range(r.cylinder_radius[0]..=r.cylinder_radius[1]);
        ObjectDraw { class: ObjectClass::Cylinder, geom: format!(r#"<geom class="object" type="cylinder" size="{rad} {}" mass="{mass}" friction="{friction} 0.005 0.0001"/>"#, r.half_height) }
    }
}

/// The start configuration of an obstacle-free world: the scene's, with the object at the
/// origin resting on the floor.
pub fn world_start_qpos(scene: &crate::scene::Scene, r: &Ranges) -> Vec<f64> {
    let mut qpos = scene.start_qpos.clone();
    qpos[scene.objects[0].qpos_adr + 2] = r.half_height;
    qpos
}

/// One sample's push: the robot's pose near the object, the state it starts from, the action.
#[derive(Clone, Debug)]
pub struct PushDraw {
    pub robot: Pose2,
    pub start: RestState,
    pub action: Action,
}

/// One sample (module docs): a robot pose near the object that `sim` finds free of it (up to
/// 50 tries, written into `qpos`), then the action; `None`, with nothing more drawn, when no
/// try is free.
pub fn draw_push(rng: &mut ChaCha8Rng, r: &Ranges, scene: &crate::scene::Scene, sim: &mut dyn Propagator, qpos: &mut [f64]) -> Option<PushDraw> {
    let props = scene.objects[0].properties;
    let limits = scene.robot.velocity_limits;
    let mut robot = Pose2::default();
    let mut start = None;
    for _ in 0..50 {
        let bearing: f64 = rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI);
        let dir = [bearing.cos(), bearing.sin()];
        let extent = props.half_extents[0] * dir[0].abs() + props.half_extents[1] * dir[1].abs();
        let dist = extent + scene.robot.push_face + rng.gen_range(r.robot_gap[0]..=r.robot_gap[1]);
        let facing = bearing + std::f64::consts::PI;
        let yaw = if rng.gen_bool(0.2) { rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI) } else { facing + 0.6 * standard_normal(rng) };
        robot = Pose2::new(dist * dir[0], dist * dir[1], wrap_angle(yaw));
        scene.set_robot_pose(&robot, qpos);
        let s = sim.start_state(scene, qpos);
        if sim.robot_contact(&s, &robot) == Contact::Free {
            start = Some(s);
            break;
        }
    }
    let start = start?;
    let ctrl = if rng.gen_bool(0.7) {
        let heading = (-robot.y).atan2(-robot.x) + 0.4 * standard_normal(rng);
        let speed = rng.gen_range(0.1..=0.6);
        let yaw_rate = 0.3 * rng.gen_range(limits[2][0]..=limits[2][1]);
        crate::guidance::ActionLimits { velocity: limits, duration: r.duration }.clamp_velocity([speed * heading.cos(), speed * heading.sin(), yaw_rate])
    } else {
        [rng.gen_range(limits[0][0]..=limits[0][1]), rng.gen_range(limits[1][0]..=limits[1][1]), rng.gen_range(limits[2][0]..=limits[2][1])]
    };
    let action = Action::from_duration(ctrl, rng.gen_range(r.duration[0]..=r.duration[1]), scene.timestep);
    Some(PushDraw { robot, start, action })
}

/// The samples of task `task` (every task has `chunk` of them but the last).
pub fn task_samples(samples: usize, chunk: usize, task: usize) -> usize {
    chunk.min(samples - task * chunk)
}

/// One task's rows and the signature of the robot as compiled.
fn run_task(settings: &DatagenSettings, parts: &WorldParts, task: usize, count: usize) -> Result<(Rows, String), DatagenError> {
    let r = &settings.ranges;
    let mut rng = task_rng(settings.seed, task);
    let object = draw_object(&mut rng, r);
    let loaded = parts.build(&object.geom, &format!("datagen-{task}"))?;
    let scene = loaded.scene.clone();
    let props = scene.objects[0].properties;
    let mut sim = mujoco_engine(&loaded, PropagationSettings::default());
    let mut qpos = world_start_qpos(&scene, r);
    let dt = scene.timestep;
    let mut rows = Rows::default();
    for _ in 0..count {
        let Some(PushDraw { robot, start, action }) = draw_push(&mut rng, r, &scene, sim.as_mut(), &mut qpos) else { continue };
        let ctrl = action.ctrl;
        let p = sim.propagate(&start, &action);
        rows.x_r.extend_from_slice(&[robot.x, robot.y, robot.yaw]);
        rows.nu.extend_from_slice(&[props.half_extents[0], props.half_extents[1], props.mass, props.friction]);
        rows.u.extend_from_slice(&[ctrl[0], ctrl[1], ctrl[2], action.duration(dt)]);
        match p.outcome {
            Ok(end) => {
                let o = start.objects[0].relative(&end.objects[0]);
                rows.dx_o.extend_from_slice(&[o.x, o.y, o.yaw]);
                rows.valid.push(true);
            }
            Err(_) => {
                rows.dx_o.extend_from_slice(&[0.0; 3]);
                rows.valid.push(false);
            }
        }
    }
    Ok((rows, scene.robot.signature.clone()))
}

/// What was written.
pub struct DatagenReport {
    pub samples: usize,
    pub valid: usize,
    pub interrupted: bool,
}

/// The most samples one `datagen` run makes: the rows are held in memory (about 100 bytes
/// each) until the file is written, so this is about 2 GB.
pub const MAX_SAMPLES: usize = 20_000_000;

/// Generates the data set and writes it as `.npz` (see `train/README.md` for the layout).
///
/// # Errors
/// A robot file that is missing or breaks the conventions, or an unwritable output.

pub fn generate(settings: &DatagenSettings, out: &Path, stop: &AtomicBool, on_progress: &(dyn Fn(usize) + Sync)) -> Result<DatagenReport, DatagenError> {
    let parts = WorldParts::for_robot(&settings.robot, settings.actuators.as_deref())?;
    let robot = parts.robot.clone();
    let chunk = settings.chunk.max(1);
    let (total_tasks, range) = settings.tasks();
    let tasks = range.len();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Rows>>> = Mutex::new((0..tasks).map(|_| None).collect());
    let signature: Mutex<String> = Mutex::new(String::new());
    let first_error: Mutex<Option<DatagenError>> = Mutex::new(None);
    std::thread::scope(|s| {
        for _ in 0..settings.threads.max(1) {
            s.spawn(|| loop {
                if stop.load(Ordering::Relaxed) || first_error.lock().expect("lock").is_some() {
                    break;
                }
                let j = next.fetch_add(1, Ordering::Relaxed);
                if j >= tasks {
                    break;
                }
                // Task k of the whole job: its stream and its size do not depend on the shard.
                let k = range.start + j;
                let count = task_samples(settings.samples, chunk, k);
                match run_task(settings, &parts, k, count) {
                    Ok((rows, sig)) => {
                        results.lock().expect("lock")[j] = Some(rows);
                        *signature.lock().expect("lock") = sig;
                        on_progress(done.fetch_add(count, Ordering::Relaxed) + count);
                    }
                    Err(e) => {
                        *first_error.lock().expect("lock") = Some(e);
                        break;
                    }
                }
            });
        }
    });
    if let Some(e) = first_error.into_inner().expect("lock") {
        return Err(e);
    }
    // Keep the finished prefix of tasks, so an interrupted run is still a valid file.
    let mut all = Rows::default();
    let mut interrupted = false;
    for r in results.into_inner().expect("lock") {
        match r {
            Some(r) => {
                all.x_r.extend(r.x_r);
                all.nu.extend(r.nu);
                all.u.extend(r.u);
                all.dx_o.extend(r.dx_o);
                all.valid.extend(r.valid);
            }
            None => {
                interrupted = true;
                break;
            }
        }
    }
    let n = all.valid.len();
    let mut meta = serde_json::json!({
        "format": "nudge-data/1",
        "robot": settings.robot.display().to_string(),
        "robot_name": robot.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
        "robot_sha256": crate::plan::sha256_file(&robot).unwrap_or_default(),
        "robot_signature": signature.into_inner().expect("lock"),
        "ranges": settings.ranges,
        "mujoco_version": crate::plan::mujoco_version(),
        "seed": settings.seed,
        "samples": n,
        "requested_samples": settings.samples,
        "chunk": chunk,
        "interrupted": interrupted,
        "nudge_version": env!("CARGO_PKG_VERSION"),
        "frames": "x_r, u (velocity) and dx_o are in the object's initial body frame",
    });
    if !settings.shard.is_whole() {
        // Only shards carry it (a whole run's file is as it always was); `merge` removes it.
        meta["shard"] = serde_json::json!({
            "index": settings.shard.index + 1,
            "count": settings.shard.count,
            "tasks": [range.start, range.end],
            "total_tasks": total_tasks,
        });
    }
    let arrays = [
        npz::Array::f64("x_r", &[n, 3], &all.x_r),
        npz::Array::f64("nu", &[n, 4], &all.nu),
        npz::Array::f64("u", &[n, 4], &all.u),
        npz::Array::f64("dx_o", &[n, 3], &all.dx_o),
        npz::Array::bool("valid", &all.valid),
        npz::Array::string("meta", &meta.to_string()),
    ];
    write_npz(out, &arrays)?;
    Ok(DatagenReport { samples: n, valid: all.valid.iter().filter(|v| **v).count(), interrupted })
}

/// Writes the arrays to `out` through a `.npz.partial` file renamed into place.
fn write_npz(out: &Path, arrays: &[npz::Array]) -> Result<(), DatagenError> {
    let werr = |source| DatagenError::Write { path: out.to_path_buf(), source };
    let tmp = out.with_extension("npz.partial");
    let file = std::fs::File::create(&tmp).map_err(werr)?;
    let mut w = std::io::BufWriter::new(file);
    npz::write(&mut w, arrays).map_err(werr)?;
    std::io::Write::flush(&mut w).map_err(werr)?;
    drop(w);
    std::fs::rename(&tmp, out).map_err(werr)
}

/// The arrays of a data file, in the order `generate` writes them, with their row widths
/// (0 for the 1-d `valid`).
const COLUMNS: [(&str, &str, usize); 5] = [("x_r", "<f8", 3), ("nu", "<f8", 4), ("u", "<f8", 4), ("dx_o", "<f8", 3), ("valid", "|b1", 0)];

/// The largest data file `merge` reads (the most samples, `MAX_SAMPLES`, take about 2 GB).
const MAX_DATA_FILE: u64 = 4 << 30;

/// One shard read back: its arrays (the five columns, then `meta`), rows, meta and shard.
struct ShardFile {
    path: PathBuf,
    arrays: Vec<npz::Array>,
    rows: usize,
    meta: serde_json::Map<String, serde_json::Value>,
    index: usize,
    count: usize,
    tasks: [usize; 2],
    total_tasks: usize,
}

fn read_shard(path: &Path) -> Result<ShardFile, DatagenError> {
    let bad = |message: String| DatagenError::Merge { path: path.to_path_buf(), message };
    let bytes = crate::files::read_bytes(path, "data shard", MAX_DATA_FILE).map_err(|e| bad(e.to_string().trim_start_matches(&format!("{}: ", path.display())).to_string()))?;
    let arrays = npz::read(&bytes).map_err(|m| bad(format!("not a nudge data file: {m}")))?;
    let names: Vec<&str> = arrays.iter().map(|a| a.name.as_str()).collect();
    let want: Vec<&str> = COLUMNS.iter().map(|c| c.0).chain(["meta"]).collect();
    if names != want {
        return Err(bad(format!("not a nudge data file: arrays {names:?}, expected {want:?}")));
    }
    let rows = arrays[4].shape.first().copied().unwrap_or(0);
    for (a, (name, descr, width)) in arrays.iter().zip(COLUMNS) {
        let shape: Vec<usize> = if width == 0 { vec![rows] } else { vec![rows, width] };
        if a.descr != descr || a.shape != shape {
            return Err(bad(format!("array {name}: dtype {} shape {:?}, expected {descr} {shape:?}", a.descr, a.shape)));
        }
    }
    let text = arrays[5].text().map_err(|m| bad(format!("array meta: {m}")))?;
    let meta: serde_json::Map<String, serde_json::Value> = serde_json::from_str(&text).map_err(|e| bad(format!("array meta is not a JSON object: {e}")))?;
    if meta.get("format").and_then(|v| v.as_str()) != Some("nudge-data/1") {
        return Err(bad("meta: not a nudge-data/1 file".into()));
    }
    if meta.get("interrupted") != Some(&serde_json::Value::Bool(false)) {
        return Err(bad("an interrupted shard (Ctrl-C): make it again before merging".into()));
    }
    if meta.get("samples").and_then(|v| v.as_u64()) != Some(rows as u64) {
        return Err(bad(format!("meta: samples is {}, the arrays have {rows} rows", meta.get("samples").map(|v| v.to_string()).unwrap_or_else(|| "missing".into()))));
    }
    let Some(shard) = meta.get("shard") else {
        return Err(bad("not a shard (written without --shard or a Slurm array): nothing to merge".into()));
    };
    let field = |name: &str| -> Result<usize, DatagenError> {
        shard.get(name).and_then(|v| v.as_u64()).and_then(|v| usize::try_from(v).ok()).ok_or_else(|| bad(format!("meta: shard.{name} is missing or not a count")))
    };
    let (index, count, total_tasks) = (field("index")?, field("count")?, field("total_tasks")?);
    let tasks = match shard.get("tasks").and_then(|v| v.as_array()).map(|t| t.iter().map(|v| v.as_u64().and_then(|v| usize::try_from(v).ok())).collect::<Option<Vec<usize>>>()) {
        Some(Some(t)) if t.len() == 2 => [t[0], t[1]],
        _ => return Err(bad("meta: shard.tasks is not [first, end)".into())),
    };
    if index == 0 || index > count {
        return Err(bad(format!("meta: shard {index}/{count}")));
    }
    Ok(ShardFile { path: path.to_path_buf(), arrays, rows, meta, index, count, tasks, total_tasks })
}

/// What `merge` wrote.
pub struct MergeReport {
    pub shards: usize,
    pub samples: usize,
    pub valid: usize,
}

/// Joins the shards of one datagen job (files written with `--shard K/N` or from a Slurm
/// array, every K of 1..=N once, any order) into `out`: the file one run with the same
/// settings writes, byte for byte (rows in task order, `meta` without `shard`).
///
/// # Errors
/// [`DatagenError::Merge`] naming the file: not a nudge data shard, interrupted, of another
/// job (any setting in `meta` differs, or the shard count), a shard given twice or missing;
/// [`DatagenError::Write`] for the output.
pub fn merge(inputs: &[PathBuf], out: &Path) -> Result<MergeReport, DatagenError> {
    let Some(first) = inputs.first() else {
        return Err(DatagenError::Merge { path: out.to_path_buf(), message: "no shards to merge".into() });
    };
    let mut shards: Vec<ShardFile> = Vec::with_capacity(inputs.len());
    for path in inputs {
        let s = read_shard(path)?;
        let bad = |message: String| DatagenError::Merge { path: path.clone(), message };
        if let Some(f) = shards.first() {
            if (s.count, s.total_tasks) != (f.count, f.total_tasks) {
                return Err(bad(format!("shard {}/{} of {} tasks, but {} is shard {}/{} of {} tasks: not the same job", s.index, s.count, s.total_tasks, f.path.display(), f.index, f.count, f.total_tasks)));
            }
            // Every setting but the shard's own share must agree (an empty shard has no signature).
            let differs = f.meta.keys().chain(s.meta.keys()).find(|k| {
                !matches!(k.as_str(), "shard" | "samples") && !(k.as_str() == "robot_signature" && (f.rows == 0 || s.rows == 0)) && f.meta.get(*k) != s.meta.get(*k)
            });
            if let Some(k) = differs {
                let show = |m: &serde_json::Map<String, serde_json::Value>| m.get(k).map(|v| v.to_string()).unwrap_or_else(|| "missing".into());
                return Err(bad(format!("meta {k} is {}, but {} in {}: not the same job", show(&s.meta), show(&f.meta), f.path.display())));
            }
        }
        if let Some(twin) = shards.iter().find(|o| o.index == s.index) {
            return Err(bad(format!("shard {}/{} is given twice (also {})", s.index, s.count, twin.path.display())));
        }
        let want = Shard { index: s.index - 1, count: s.count }.range(s.total_tasks);
        if s.tasks != [want.start, want.end] {
            return Err(bad(format!("meta: shard {}/{} holds tasks {:?}, expected [{}, {})", s.index, s.count, s.tasks, want.start, want.end)));
        }
        shards.push(s);
    }
    let count = shards[0].count;
    if let Some(missing) = (1..=count).find(|k| !shards.iter().any(|s| s.index == *k)) {
        return Err(DatagenError::Merge { path: first.clone(), message: format!("shard {missing}/{count} is missing ({} of {count} shards given)", shards.len()) });
    }
    shards.sort_by_key(|s| s.index);
    let rows: usize = shards.iter().map(|s| s.rows).sum();
    let mut meta = shards[0].meta.clone();
    meta.remove("shard");
    meta.insert("samples".into(), rows.into());
    if let Some(sig) = shards.iter().find(|s| s.rows > 0).and_then(|s| s.meta.get("robot_signature")) {
        meta.insert("robot_signature".into(), sig.clone());
    }
    let mut arrays: Vec<npz::Array> = COLUMNS
        .iter()
        .enumerate()
        .map(|(i, (name, descr, width))| npz::Array {
            name: name.to_string(),
            descr: descr.to_string(),
            shape: if *width == 0 { vec![rows] } else { vec![rows, *width] },
            data: shards.iter().flat_map(|s| s.arrays[i].data.iter().copied()).collect(),
        })
        .collect();
    let valid = arrays[4].data.iter().filter(|b| **b != 0).count();
    arrays.push(npz::Array::string("meta", &serde_json::Value::Object(meta).to_string()));
    write_npz(out, &arrays)?;
    Ok(MergeReport { shards: shards.len(), samples: rows, valid })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_robot_include_is_top_level_only_when_it_has_a_worldbody_outside_comments() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf/robots");
        assert!(is_top_level_include(&root.join("claw.xml")));
        assert!(!is_top_level_include(&root.join("gripper.xml")), "gripper.xml names <worldbody> only in a comment");
        assert!(!is_top_level_include(&root.join("disk.xml")));
        assert_eq!(without_xml_comments("a<!-- b -->c<!-- d"), "ac");
    }
}

//! `crosscheck pushes`: single pushes from datagen's distribution (the same objects, robot
//! poses and actions `nudge datagen` draws, task by task from the same random streams), each
//! run in MuJoCo with the world's own contact model (the reference, as datagen runs it) and in
//! another engine or under other physics; per object class, how far the object's rest poses
//! are apart, how often the two agree on validity, and how their rest times differ.

use crate::bench::report::{median, quantile};
use crate::datagen::{self, ObjectClass, Ranges, WorldParts};
use crate::geometry::wrap_angle;
use crate::physics::{describe_physics, mujoco_engine, open_engine, Action, EngineError, EngineKind, PhysicsOverrides, PropagationSettings};
use serde::Serialize;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// What to measure.
#[derive(Clone, Debug)]
pub struct PushSettings {
    /// The robot include and, optionally, its actuators (as `nudge datagen` takes them).
    pub robot: PathBuf,
    pub actuators: Option<PathBuf>,
    pub samples: usize,
    pub seed: u64,
    /// Samples per object (datagen's `--chunk`): with datagen's, the pushes are datagen's.
    pub chunk: usize,
    pub threads: usize,
    pub ranges: Ranges,
    /// The other run: its engine, its contact overrides (the datagen world's object is
    /// `object`), its rest detection.
    pub against: EngineKind,
    pub overrides: PhysicsOverrides,
    pub settings: PropagationSettings,
}

/// One push in both runs.
#[derive(Clone, Debug, Serialize)]
pub struct PushPair {
    pub class: ObjectClass,
    pub valid_reference: bool,
    pub valid_other: bool,
    /// Distance of the object's rest positions (x, y), m, and |yaw difference|, rad (when
    /// valid in both).
    pub position_m: Option<f64>,
    pub yaw_rad: Option<f64>,
    /// Valid in both, and the object moved more than [`MOVED_M`] in either.
    pub moved: bool,
    /// Time to rest after the push, s (when valid there).
    pub rest_time_reference_s: Option<f64>,
    pub rest_time_other_s: Option<f64>,
}

/// A push moved the object when it ends more than this far (m) from where it started.
pub const MOVED_M: f64 = 0.001;

/// The median and 90th percentile of a difference (linear interpolation between order
/// statistics); `None` when no push was valid in both runs.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Spread {
    pub median: f64,
    pub p90: f64,
}

fn spread(values: &[f64]) -> Option<Spread> {
    Some(Spread { median: median(values.iter().copied())?, p90: quantile(values.iter().copied(), 0.9)? })
}

/// The pushes of one object class (or of all, `class` "all").
#[derive(Clone, Debug, Serialize)]
pub struct ClassSummary {
    pub class: String,
    pub samples: usize,
    pub valid_reference: usize,
    pub valid_other: usize,
    /// The fraction of pushes the two runs call alike (both valid or both invalid); `None`
    /// without pushes.
    pub validity_agreement: Option<f64>,
    pub both_valid: usize,
    /// Over the pushes valid in both.
    pub position_m: Option<Spread>,
    pub yaw_rad: Option<Spread>,
    /// The pushes valid in both that moved the object in either run, and the differences over
    /// them (many of datagen's pushes never reach the object).
    pub moved: usize,
    pub moved_position_m: Option<Spread>,
    pub moved_yaw_rad: Option<Spread>,
    /// |rest time there - rest time in the reference|, s.
    pub rest_time_abs_diff_s: Option<Spread>,
    /// The mean of (rest time there - rest time in the reference), s: negative when the other
    /// run comes to rest sooner.
    pub rest_time_mean_diff_s: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct PushReport {
    pub robot: String,
    pub seed: u64,
    pub requested_samples: usize,
    /// The engine and physics of the reference run (datagen's).
    pub reference: EngineKind,
    pub against: EngineKind,
    /// The other run's physics flags; empty for the world's own contact model.
    pub physics: String,
    /// Box, cylinder, then all.
    pub classes: Vec<ClassSummary>,
}

fn summarise(class: &str, pairs: &[&PushPair]) -> ClassSummary {
    let both: Vec<&&PushPair> = pairs.iter().filter(|p| p.position_m.is_some()).collect();
    let position: Vec<f64> = both.iter().filter_map(|p| p.position_m).collect();
    let yaw: Vec<f64> = both.iter().filter_map(|p| p.yaw_rad).collect();
    let moved: Vec<&&&PushPair> = both.iter().filter(|p| p.moved).collect();
    let rest: Vec<f64> = both.iter().filter_map(|p| Some(p.rest_time_other_s? - p.rest_time_reference_s?)).collect();
    let agree = pairs.iter().filter(|p| p.valid_reference == p.valid_other).count();
    ClassSummary {
        class: class.to_string(),
        samples: pairs.len(),
        valid_reference: pairs.iter().filter(|p| p.valid_reference).count(),
        valid_other: pairs.iter().filter(|p| p.valid_other).count(),
        validity_agreement: (!pairs.is_empty()).then(|| agree as f64 / pairs.len() as f64),
        both_valid: both.len(),
        position_m: spread(&position),
        yaw_rad: spread(&yaw),
        moved: moved.len(),
        moved_position_m: spread(&moved.iter().filter_map(|p| p.position_m).collect::<Vec<_>>()),
        moved_yaw_rad: spread(&moved.iter().filter_map(|p| p.yaw_rad).collect::<Vec<_>>()),
        rest_time_abs_diff_s: spread(&rest.iter().map(|d| d.abs()).collect::<Vec<_>>()),
        rest_time_mean_diff_s: (!rest.is_empty()).then(|| rest.iter().sum::<f64>() / rest.len() as f64),
    }
}

/// One task's pushes: its object compiled for both runs, each sample drawn as datagen draws it
/// (robot poses checked free in the reference), then propagated in both.
fn run_task(s: &PushSettings, parts: &WorldParts, task: usize, count: usize) -> Result<Vec<PushPair>, crate::Error> {
    let r = &s.ranges;
    let mut rng = datagen::task_rng(s.seed, task);
    let object = datagen::draw_object(&mut rng, r);
    let (reference, other_scene, mut other) = parts.with_world_file(&object.geom, "", &format!("crosscheck-{task}"), |file| {
        let reference = crate::scene::load(file)?;
        let loaded = crate::open_scene(file, &s.overrides)?;
        let engine = open_engine(s.against, &loaded, &s.overrides, s.settings).map_err(|e| match e {
            // The world file is a temporary one: name the robot the user gave.
            EngineError::RapierLoad { element, message, .. } => EngineError::RapierLoad { path: s.robot.clone(), element, message },
            e => e,
        })?;
        Ok::<_, crate::Error>((reference, loaded.scene.clone(), engine))
    })?;
    let scene = reference.scene.clone();
    let mut sim = mujoco_engine(&reference, PropagationSettings::default());
    let mut qpos = datagen::world_start_qpos(&scene, r);
    let (dt, dt_other) = (scene.timestep, other_scene.timestep);
    let mut pairs = Vec::with_capacity(count);
    for _ in 0..count {
        let Some(draw) = datagen::draw_push(&mut rng, r, &scene, sim.as_mut(), &mut qpos) else { continue };
        let a = sim.propagate(&draw.start, &draw.action);
        let from = other.start_state(&other_scene, &qpos);
        let b = other.propagate(&from, &Action::from_duration(draw.action.ctrl, draw.action.duration(dt), dt_other));
        let (ea, eb) = (a.outcome.as_ref().ok(), b.outcome.as_ref().ok());
        let (position_m, yaw_rad, moved) = match (ea, eb) {
            (Some(x), Some(y)) => {
                let moved = draw.start.objects[0].position_distance(&x.objects[0]).max(from.objects[0].position_distance(&y.objects[0])) > MOVED_M;
                (Some(x.objects[0].position_distance(&y.objects[0])), Some(wrap_angle(x.objects[0].yaw - y.objects[0].yaw).abs()), moved)
            }
            _ => (None, None, false),
        };
        pairs.push(PushPair {
            class: object.class,
            valid_reference: ea.is_some(),
            valid_other: eb.is_some(),
            position_m,
            yaw_rad,
            moved,
            rest_time_reference_s: ea.map(|_| a.settle_steps as f64 * dt),
            rest_time_other_s: eb.map(|_| b.settle_steps as f64 * dt_other),
        });
    }
    Ok(pairs)
}

/// Measures the pushes, tasks in parallel on `threads` workers; the report does not depend on
/// the thread count.
///
/// # Errors
/// The robot's files (as `nudge datagen` reports them), an override the world cannot take
/// (`--object-friction` of anything but `object`), an engine that cannot load the robot.
pub fn measure(s: &PushSettings) -> Result<(PushReport, Vec<PushPair>), crate::Error> {
    let parts = WorldParts::for_robot(&s.robot, s.actuators.as_deref())?;
    let chunk = s.chunk.max(1);
    let tasks = s.samples.div_ceil(chunk);
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let results: Mutex<Vec<Option<Result<Vec<PushPair>, crate::Error>>>> = Mutex::new((0..tasks).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..s.threads.clamp(1, tasks.max(1)) {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                if k >= tasks || failed.load(Ordering::Relaxed) {
                    break;
                }
                let r = run_task(s, &parts, k, datagen::task_samples(s.samples, chunk, k));
                if r.is_err() {
                    failed.store(true, Ordering::Relaxed);
                }
                results.lock().expect("lock")[k] = Some(r);
            });
        }
    });
    let mut pairs = Vec::new();
    for r in results.into_inner().expect("lock").into_iter().flatten() {
        pairs.extend(r?);
    }
    let mut classes: Vec<ClassSummary> = ObjectClass::ALL.iter().map(|c| summarise(c.name(), &pairs.iter().filter(|p| p.class == *c).collect::<Vec<_>>())).collect();
    classes.push(summarise("all", &pairs.iter().collect::<Vec<_>>()));
    let report = PushReport {
        robot: s.robot.display().to_string(),
        seed: s.seed,
        requested_samples: s.samples,
        reference: EngineKind::Mujoco,
        against: s.against,
        physics: describe_physics(&s.overrides, &s.settings),
        classes,
    };
    Ok((report, pairs))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pair(class: ObjectClass, valid: (bool, bool), position: f64, rest: (f64, f64)) -> PushPair {
        let both = valid.0 && valid.1;
        PushPair {
            class,
            valid_reference: valid.0,
            valid_other: valid.1,
            position_m: both.then_some(position),
            yaw_rad: both.then_some(position / 10.0),
            moved: both && position > 0.02,
            rest_time_reference_s: valid.0.then_some(rest.0),
            rest_time_other_s: valid.1.then_some(rest.1),
        }
    }

    #[test]
    fn a_summary_counts_agreement_over_all_pushes_and_spreads_over_pushes_valid_in_both() {
        let pairs = [
            pair(ObjectClass::Box, (true, true), 0.01, (0.2, 0.1)),
            pair(ObjectClass::Box, (true, true), 0.03, (0.2, 0.3)),
            pair(ObjectClass::Box, (true, false), 9.0, (0.2, 0.0)),
            pair(ObjectClass::Box, (false, false), 9.0, (0.0, 0.0)),
        ];
        let s = summarise("box", &pairs.iter().collect::<Vec<_>>());
        assert_eq!((s.samples, s.valid_reference, s.valid_other, s.both_valid), (4, 3, 2, 2));
        assert_eq!(s.validity_agreement, Some(0.75));
        assert_eq!(s.moved, 1);
        assert_eq!(s.moved_position_m, Some(Spread { median: 0.03, p90: 0.03 }));
        let p = s.position_m.unwrap();
        assert!((p.median - 0.02).abs() < 1e-12 && (p.p90 - 0.028).abs() < 1e-12, "{p:?}");
        assert!((s.rest_time_abs_diff_s.unwrap().median - 0.1).abs() < 1e-12);
        assert!(s.rest_time_mean_diff_s.unwrap().abs() < 1e-12, "-0.1 and +0.1 average to 0");
        let none = summarise("cylinder", &[]);
        assert_eq!((none.samples, none.validity_agreement), (0, None));
        assert!(none.position_m.is_none() && none.rest_time_mean_diff_s.is_none());
    }
}

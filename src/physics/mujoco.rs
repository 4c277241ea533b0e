//! The MuJoCo bridge: one `MjData` per propagator over a model shared read-only.

use super::{Action, Contact, Engine, EngineKind, InvalidAction, Propagation, PropagationSettings, Propagator, RestState, StepCounters};
use crate::geometry::Pose2;
use crate::scene::{LoadedScene, Scene};
use mujoco_rs::mujoco_c as ffi;
use mujoco_rs::prelude::{MjData, MjModel};
use std::sync::Arc;

const STATE_SPEC: u32 = ffi::mjtState::mjSTATE_INTEGRATION as u32;
/// `tree_asleep` of a fully awake tree: -(1 + mjMINAWAKE), as `mj_resetData` sets it.
const TREE_AWAKE: i32 = -(1 + ffi::mjMINAWAKE as i32);

extern "C" {
    /// MuJoCo's own update of the sleep arrays (`tree_awake`, `body_awake`, the awake index
    /// lists and their counts) from `tree_asleep`. libmujoco 3.17.0 exports it, but its headers
    /// do not declare it, so neither does mujoco-rs; `mj_resetData` and every wake call it.
    fn mj_updateSleep(m: *const ffi::mjModel, d: *mut ffi::mjData);
}
const WARNING_NAMES: [&str; 7] = ["inertia", "contactfull", "cnstrfull", "badqpos", "badqvel", "badqacc", "badctrl"];

#[derive(Clone, Copy, PartialEq, Eq)]
enum GeomRole {
    Other,
    Robot,
    Obstacle,
    Object(u16),
}

/// The version string of the linked MuJoCo library.
pub fn mujoco_version() -> String {
    // SAFETY: MuJoCo returns a static NUL-terminated string.
    unsafe { std::ffi::CStr::from_ptr(ffi::mj_versionString()) }.to_string_lossy().into_owned()
}

pub struct MujocoPropagator {
    scene: Arc<Scene>,
    data: MjData<Arc<MjModel>>,
    roles: Vec<GeomRole>,
    settings: PropagationSettings,
    settle_limit: u32,
    /// `mj_stateSize(mjSTATE_INTEGRATION)`; a saved state has `ntree` more entries when the
    /// model sleeps (below).
    state_size: usize,
    /// Island sleeping is on (`mjENBL_SLEEP`): the saved state then carries `tree_asleep`.
    sleep: bool,
    /// Bodies checked against the workspace each step: (body id, label).
    tracked_bodies: Vec<(usize, String)>,
    pub counters: StepCounters,
}

impl MujocoPropagator {
    pub fn new(loaded: &LoadedScene, settings: PropagationSettings) -> Self {
        crate::scene::mjcf::capture_mujoco_warnings();
        let model = loaded.model.clone();
        let scene = loaded.scene.clone();
        let mut roles = vec![GeomRole::Other; model.ffi().ngeom as usize];
        for &g in &scene.robot.geoms {
            roles[g] = GeomRole::Robot;
        }
        for o in &scene.obstacles {
            roles[o.geom] = GeomRole::Obstacle;
        }
        for (i, o) in scene.objects.iter().enumerate() {
            for &g in &o.geoms {
                roles[g] = GeomRole::Object(i as u16);
            }
        }
        // SAFETY: a valid model.
        let state_size = unsafe { ffi::mj_stateSize(model.ffi(), STATE_SPEC as i32) } as usize;
        let sleep = model.ffi().opt.enableflags & ffi::mjtEnableBit::mjENBL_SLEEP as i32 != 0;
        let timestep = model.ffi().opt.timestep;
        let settle_limit = (settings.t_max / timestep).round().max(1.0) as u32;
        let mut tracked_bodies = vec![(scene.robot.body, "the robot".to_string())];
        tracked_bodies.extend(scene.objects.iter().map(|o| (o.body, format!("object '{}'", o.name))));
        MujocoPropagator {
            data: MjData::new(model),
            scene,
            roles,
            settings,
            settle_limit,
            state_size,
            sleep,
            tracked_bodies,
            counters: StepCounters::default(),
        }
    }

    pub fn scene(&self) -> &Arc<Scene> {
        &self.scene
    }
    pub fn settings(&self) -> &PropagationSettings {
        &self.settings
    }
    pub fn settle_limit(&self) -> u32 {
        self.settle_limit
    }
    /// The model's step size, seconds (the scene's timestep).
    pub fn timestep(&self) -> f64 {
        self.data.model().ffi().opt.timestep
    }

    /// The start state exactly as a replaying client builds it: reset, set qpos with zero
    /// velocity, `mj_forward`.
    pub fn start_state(&mut self, qpos: &[f64]) -> RestState {
        let (m, d) = self.raw();
        // SAFETY: valid model/data pair; qpos has nq entries (checked by the caller's scene).
        unsafe {
            ffi::mj_resetData(m, d);
            std::ptr::copy_nonoverlapping(qpos.as_ptr(), (*d).qpos, qpos.len().min((*m).nq as usize));
            ffi::mj_forward(m, d);
        }
        self.capture()
    }

    fn raw(&mut self) -> (*const ffi::mjModel, *mut ffi::mjData) {
        let m = self.data.model().ffi() as *const ffi::mjModel;
        // SAFETY: MjData owns the pointer; we only use it while `self` is borrowed mutably.
        let d = unsafe { self.data.ffi_mut() as *mut ffi::mjData };
        (m, d)
    }

    fn qpos(&self) -> &[f64] {
        let d = self.data.ffi();
        // SAFETY: nq entries.
        unsafe { std::slice::from_raw_parts(d.qpos, self.scene.nq) }
    }
    fn qvel(&self) -> &[f64] {
        let d = self.data.ffi();
        // SAFETY: nv entries.
        unsafe { std::slice::from_raw_parts(d.qvel, self.scene.nv) }
    }

    /// Whether island sleeping is on for this model (`mjENBL_SLEEP`).
    pub fn sleeps(&self) -> bool {
        self.sleep
    }

    fn ntree(&self) -> usize {
        self.data.model().ffi().ntree as usize
    }

    fn saved_size(&self) -> usize {
        self.state_size + if self.sleep { self.ntree() } else { 0 }
    }

    /// Captures the current integration state and poses. With sleeping on, the state also
    /// carries `tree_asleep` (MuJoCo's sleep state, which `mjSTATE_INTEGRATION` leaves out;
    /// small integers, exact as f64).
    pub fn capture(&mut self) -> RestState {
        let mut integration = vec![0.0; self.saved_size()];
        let (n, ntree, sleep) = (self.state_size, self.ntree(), self.sleep);
        let (m, d) = self.raw();
        // SAFETY: the buffer has mj_stateSize entries, then ntree more when sleeping.
        unsafe {
            ffi::mj_getState(m, d, integration.as_mut_ptr(), STATE_SPEC as i32);
            if sleep {
                for (k, v) in integration[n..].iter_mut().enumerate().take(ntree) {
                    *v = *(*d).tree_asleep.add(k) as f64;
                }
            }
        }
        let qpos = self.qpos().to_vec();
        RestState { robot: self.scene.robot_pose(&qpos), objects: self.scene.object_poses(&qpos), integration, qpos }
    }

    /// Restores a saved state, bit exact: the next steps are those that followed the state
    /// when it was captured, whatever this `MjData` computed in between.
    ///
    /// With sleeping on, that takes more than `mj_setState`. MuJoCo keeps a sleeping body's
    /// positions, geom frames and inertia from the last step it was awake and compares them
    /// with its qpos to notice that it was moved; here they come from whatever state this
    /// `MjData` held before. So the state is first set with every tree awake and `mj_forward`
    /// recomputes all of them from the restored qpos, then the saved `tree_asleep` goes back
    /// and `mj_updateSleep` rebuilds the awake lists from it.
    pub fn restore(&mut self, state: &RestState) {
        self.restore_awake(state);
        if self.sleep {
            let (n, ntree) = (self.state_size, self.ntree());
            let (m, d) = self.raw();
            // SAFETY: the saved state has ntree entries after the integration state; tree_asleep
            // has ntree entries.
            unsafe {
                for k in 0..ntree {
                    *(*d).tree_asleep.add(k) = state.integration[n + k] as i32;
                }
                mj_updateSleep(m, d);
            }
        }
    }

    /// Restores the integration state with every tree awake and, when the model sleeps, every
    /// derived quantity recomputed (`mj_forward`): for static queries, which must see every
    /// body's contacts, and as the first half of [`Self::restore`].
    fn restore_awake(&mut self, state: &RestState) {
        assert_eq!(state.integration.len(), self.saved_size(), "state from another model");
        let (ntree, sleep) = (self.ntree(), self.sleep);
        let (m, d) = self.raw();
        // SAFETY: the buffer has at least mj_stateSize entries for this model; tree_asleep has
        // ntree entries.
        unsafe {
            ffi::mj_setState(m, d, state.integration.as_ptr(), STATE_SPEC as i32);
            if sleep {
                for k in 0..ntree {
                    *(*d).tree_asleep.add(k) = TREE_AWAKE;
                }
                mj_updateSleep(m, d);
                ffi::mj_forward(m, d);
                // mj_forward reads the state but may leave warm-start data behind: set it again.
                ffi::mj_setState(m, d, state.integration.as_ptr(), STATE_SPEC as i32);
            }
        }
    }

    /// Open-loop re-simulation (replay): `push_steps` steps with `ctrl`, then `settle_steps`
    /// with zero control, no rest detection and no validity checks.
    pub fn run_open_loop(&mut self, from: &RestState, ctrl: [f64; 3], push_steps: u32, settle_steps: u32) -> RestState {
        self.run_open_loop_with(from, ctrl, push_steps, settle_steps, |_| {})
    }

    /// As [`Self::run_open_loop`], calling `on_step` with qpos after every step (for animation).
    pub fn run_open_loop_with(&mut self, from: &RestState, ctrl: [f64; 3], push_steps: u32, settle_steps: u32, mut on_step: impl FnMut(&[f64])) -> RestState {
        self.restore(from);
        self.set_ctrl(ctrl);
        for _ in 0..push_steps {
            self.step();
            on_step(self.qpos());
        }
        self.set_ctrl([0.0; 3]);
        for _ in 0..settle_steps {
            self.step();
            on_step(self.qpos());
        }
        self.capture()
    }

    fn warning_counts(&self) -> [i32; 7] {
        let d = self.data.ffi();
        std::array::from_fn(|i| d.warning[i].number)
    }

    /// Checks the contacts and workspace after a step (MuJoCo's contacts and body poses then
    /// describe the state the step started from).
    fn check_step(&self, step: u32, warnings_before: &[i32; 7]) -> Option<InvalidAction> {
        let d = self.data.ffi();
        let now = self.warning_counts();
        if let Some(i) = (0..7).find(|&i| now[i] > warnings_before[i]) {
            return Some(InvalidAction::MujocoWarning { warning: WARNING_NAMES[i].into(), step });
        }
        // SAFETY: ncon valid contacts.
        let contacts = unsafe { std::slice::from_raw_parts(d.contact, d.ncon as usize) };
        for c in contacts {
            if c.exclude != 0 {
                continue;
            }
            let (a, b) = (c.geom[0] as usize, c.geom[1] as usize);
            let (ra, rb) = (self.roles[a], self.roles[b]);
            if (ra == GeomRole::Robot && rb == GeomRole::Obstacle) || (rb == GeomRole::Robot && ra == GeomRole::Obstacle) {
                let g = if ra == GeomRole::Obstacle { a } else { b };
                return Some(InvalidAction::RobotHitObstacle { obstacle: self.obstacle_label(g), step });
            }
            if !self.scene.object_obstacle_contact {
                if let Some((i, g)) = self.object_obstacle_pair(a, b) {
                    let object = self.scene.objects[i as usize].name.clone();
                    return Some(InvalidAction::ObjectHitObstacle { object, obstacle: self.obstacle_label(g), step });
                }
            }
        }
        // SAFETY: nbody * 3 entries.
        let xpos = unsafe { std::slice::from_raw_parts(d.xpos, 3 * self.data.model().ffi().nbody as usize) };
        for (body, label) in &self.tracked_bodies {
            let (x, y) = (xpos[3 * body], xpos[3 * body + 1]);
            if !self.scene.workspace.contains(x, y) {
                return Some(InvalidAction::LeftWorkspace { body: label.clone(), step });
            }
        }
        None
    }

    /// The (object, obstacle) pairs in contact at `state` (a static query: restore, `mj_forward`).
    pub fn object_obstacle_contacts(&mut self, state: &RestState) -> Vec<(String, String)> {
        // Every body awake: a sleeping object's contacts with a static obstacle are not computed.
        self.restore_awake(state);
        let (m, d) = self.raw();
        // SAFETY: valid model/data pair.
        unsafe { ffi::mj_forward(m, d) };
        let d = self.data.ffi();
        // SAFETY: ncon valid contacts.
        let contacts = unsafe { std::slice::from_raw_parts(d.contact, d.ncon as usize) };
        let mut pairs = Vec::new();
        for c in contacts.iter().filter(|c| c.exclude == 0) {
            if let Some((i, g)) = self.object_obstacle_pair(c.geom[0] as usize, c.geom[1] as usize) {
                let entry = (self.scene.objects[i as usize].name.clone(), self.obstacle_label(g));
                if !pairs.contains(&entry) {
                    pairs.push(entry);
                }
            }
        }
        pairs
    }

    /// (object index, obstacle geom) when geoms `a` and `b` are a movable object's and a static
    /// obstacle's, in either order.
    fn object_obstacle_pair(&self, a: usize, b: usize) -> Option<(u16, usize)> {
        match (self.roles[a], self.roles[b]) {
            (GeomRole::Object(i), GeomRole::Obstacle) => Some((i, b)),
            (GeomRole::Obstacle, GeomRole::Object(i)) => Some((i, a)),
            _ => None,
        }
    }

    fn obstacle_label(&self, geom: usize) -> String {
        match self.scene.obstacles.iter().find(|o| o.geom == geom) {
            Some(o) if !o.name.is_empty() => format!("'{}'", o.name),
            _ => format!("geom #{geom}"),
        }
    }

    fn set_ctrl(&mut self, ctrl: [f64; 3]) {
        let acts = self.scene.robot.actuators;
        let d = self.raw().1;
        // SAFETY: nu entries; actuator ids are < nu.
        unsafe {
            for k in 0..3 {
                *(*d).ctrl.add(acts[k]) = ctrl[k];
            }
        }
    }

    fn step(&mut self) {
        let (m, d) = self.raw();
        // SAFETY: valid model/data pair.
        unsafe { ffi::mj_step(m, d) };
        self.counters.mj_steps += 1;
    }

    fn at_rest(&self) -> bool {
        let threshold = self.settings.rest_velocity;
        self.qvel().iter().all(|v| v.abs() < threshold)
    }

    fn finite(&self) -> bool {
        self.qpos().iter().all(|x| x.is_finite()) && self.qvel().iter().all(|x| x.is_finite())
    }
}

impl Propagator for MujocoPropagator {
    fn propagate(&mut self, from: &RestState, action: &Action) -> Propagation {
        self.counters.propagations += 1;
        self.restore(from);
        let warnings = self.warning_counts();
        self.set_ctrl(action.ctrl);
        let mut invalid = None;
        for k in 0..action.push_steps {
            self.step();
            if let Some(why) = self.check_step(k, &warnings) {
                invalid = Some(why);
                break;
            }
            if !self.finite() {
                invalid = Some(InvalidAction::NonFinite { step: k });
                break;
            }
        }
        if let Some(why) = invalid {
            return Propagation { push_steps: action.push_steps, settle_steps: 0, outcome: Err(why) };
        }
        self.set_ctrl([0.0; 3]);
        let mut settle = 0;
        loop {
            if self.at_rest() {
                break;
            }
            if settle >= self.settle_limit {
                return Propagation {
                    push_steps: action.push_steps,
                    settle_steps: settle,
                    outcome: Err(InvalidAction::NoRest { settle_limit: self.settle_limit }),
                };
            }
            self.step();
            self.counters.settle_steps += 1;
            settle += 1;
            let step = action.push_steps + settle - 1;
            if let Some(why) = self.check_step(step, &warnings) {
                return Propagation { push_steps: action.push_steps, settle_steps: settle, outcome: Err(why) };
            }
            if !self.finite() {
                return Propagation { push_steps: action.push_steps, settle_steps: settle, outcome: Err(InvalidAction::NonFinite { step }) };
            }
        }
        let end = self.capture();
        // The last step's checks saw the state before it; check the rest poses themselves too.
        let ws = self.scene.workspace;
        let step = action.push_steps + settle;
        if !ws.contains(end.robot.x, end.robot.y) {
            return Propagation { push_steps: action.push_steps, settle_steps: settle, outcome: Err(InvalidAction::LeftWorkspace { body: "the robot".into(), step }) };
        }
        if let Some(i) = end.objects.iter().position(|p| !ws.contains(p.x, p.y)) {
            let body = format!("object '{}'", self.scene.objects[i].name);
            return Propagation { push_steps: action.push_steps, settle_steps: settle, outcome: Err(InvalidAction::LeftWorkspace { body, step }) };
        }
        Propagation { push_steps: action.push_steps, settle_steps: settle, outcome: Ok(end) }
    }

    fn robot_contact(&mut self, at: &RestState, robot: &Pose2) -> Contact {
        self.counters.collision_queries += 1;
        if !self.scene.workspace.contains(robot.x, robot.y) {
            return Contact::OutsideWorkspace;
        }
        let mut qpos = at.qpos.clone();
        self.scene.set_robot_pose(robot, &mut qpos);
        let (m, d) = self.raw();
        // SAFETY: valid pair; qpos has nq entries. Only position-dependent stages are run, and
        // the next propagate restores the full state, so this leaves nothing behind.
        unsafe {
            std::ptr::copy_nonoverlapping(qpos.as_ptr(), (*d).qpos, qpos.len());
            ffi::mj_kinematics(m, d);
            ffi::mj_collision(m, d);
        }
        let dd = self.data.ffi();
        // SAFETY: ncon valid contacts.
        let contacts = unsafe { std::slice::from_raw_parts(dd.contact, dd.ncon as usize) };
        let mut result = Contact::Free;
        for c in contacts {
            if c.exclude != 0 {
                continue;
            }
            let (ra, rb) = (self.roles[c.geom[0] as usize], self.roles[c.geom[1] as usize]);
            let other = match (ra, rb) {
                (GeomRole::Robot, o) | (o, GeomRole::Robot) => o,
                _ => continue,
            };
            match other {
                GeomRole::Obstacle => {
                    let g = if ra == GeomRole::Obstacle { c.geom[0] } else { c.geom[1] } as usize;
                    return Contact::Obstacle(self.obstacle_label(g));
                }
                GeomRole::Object(i) => result = Contact::Object(i as usize),
                _ => {}
            }
        }
        result
    }

    fn start_state(&mut self, _scene: &Scene, qpos: &[f64]) -> RestState {
        MujocoPropagator::start_state(self, qpos)
    }

    fn counters(&self) -> StepCounters {
        self.counters
    }

    fn set_counters(&mut self, counters: StepCounters) {
        self.counters = counters;
    }

    fn settle_limit(&self) -> u32 {
        self.settle_limit
    }
}

impl Engine for MujocoPropagator {
    fn kind(&self) -> EngineKind {
        EngineKind::Mujoco
    }

    fn settings(&self) -> &PropagationSettings {
        &self.settings
    }

    fn run_open_loop_with(&mut self, from: &RestState, ctrl: [f64; 3], push_steps: u32, settle_steps: u32, on_step: &mut dyn FnMut(&[f64])) -> RestState {
        MujocoPropagator::run_open_loop_with(self, from, ctrl, push_steps, settle_steps, on_step)
    }

    fn object_obstacle_contacts(&mut self, state: &RestState) -> Vec<(String, String)> {
        MujocoPropagator::object_obstacle_contacts(self, state)
    }
}

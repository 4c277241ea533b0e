//! The planner against a toy propagator that needs no physics library: a bulldozer world in
//! which the robot moves exactly as commanded and pushes the one box ahead of it, keeping it
//! at contact distance. It checks that the planner works through the `Propagator` trait alone:
//! it solves, its plan re-propagates to the same rest states, and the same seed gives the same
//! plan.

use super::{plan, Algorithm, GoalSampleTarget, Guidance, PlanResult, PlannerParams, Silent};
use crate::geometry::Pose2;
use crate::guidance::simple::{SimpleGenerator, SimplePolicy};
use crate::physics::{Action, InvalidAction, Propagation, Propagator, RestState, StepCounters};
use crate::scene::{footprint::SceneShapes, Object, ObjectJoints, PhysicalProperties, Region, Robot, RobotDrive, Scene, ShapeKind};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// Robot centre to box centre when they touch, m (push face 0.12 m + half the box, 0.05 m).
const CONTACT: f64 = 0.17;

fn toy_scene() -> Arc<Scene> {
    let start_qpos = vec![0.0, 0.0, 0.0, 0.4, 0.0, 0.03, 1.0, 0.0, 0.0, 0.0];
    let robot = Robot {
        body: 1,
        qpos: [0, 1, 2],
        dof: [0, 1, 2],
        actuators: [0, 1, 2],
        velocity_limits: [[-0.6, 0.6], [-0.6, 0.6], [-1.4, 1.4]],
        origin: [0.0, 0.0, 0.035],
        geoms: vec![0],
        half_extents: [0.07, 0.085],
        bbox_center: [0.05, 0.0],
        push_face: 0.12,
        signature: String::new(),
        drive: RobotDrive::default(),
        mass: 1.0,
    };
    let object = Object {
        name: "box".into(),
        body: 2,
        joints: ObjectJoints::Free,
        qpos_adr: 3,
        nq: 7,
        dof_adr: 3,
        nv: 6,
        geoms: vec![1],
        origin: [0.4, 0.0],
        yaw0: 0.0,
        properties: PhysicalProperties { mass: 0.2, friction: 0.4, half_extents: [0.05, 0.05], shape: ShapeKind::Box },
        goal: Some(Region::Disc { center: [0.8, 0.1], radius: 0.1 }),
    };
    let mut scene = Scene {
        path: "toy.xml".into(),
        model_name: "toy".into(),
        timestep: 0.01,
        robot,
        objects: vec![object],
        obstacles: Vec::new(),
        shapes: SceneShapes::default(),
        warnings: Vec::new(),
        floors: Vec::new(),
        workspace: Region::Rect { frame: Pose2::new(0.5, 0.0, 0.0), half: [1.0, 0.6] },
        object_obstacle_contact: true,
        planner_defaults: Vec::new(),
        start_source: "test".into(),
        start_robot: Pose2::default(),
        start_objects: Vec::new(),
        start_qpos,
        nq: 10,
        nv: 9,
        nu: 3,
    };
    scene.start_robot = scene.robot_pose(&scene.start_qpos);
    scene.start_objects = scene.object_poses(&scene.start_qpos);
    Arc::new(scene)
}

/// The bulldozer world (module docs); a step is one timestep of the push.
struct Bulldozer {
    scene: Arc<Scene>,
    counters: StepCounters,
}

impl Propagator for Bulldozer {
    fn propagate(&mut self, from: &RestState, action: &Action) -> Propagation {
        self.counters.propagations += 1;
        self.counters.mj_steps += action.push_steps as u64;
        let t = action.push_steps as f64 * self.scene.timestep;
        let r = from.robot;
        let robot = Pose2::new(r.x + action.ctrl[0] * t, r.y + action.ctrl[1] * t, crate::geometry::wrap_angle(r.yaw + action.ctrl[2] * t));
        let mut qpos = from.qpos.clone();
        self.scene.set_robot_pose(&robot, &mut qpos);
        let b = from.objects[0];
        let (dx, dy) = (b.x - robot.x, b.y - robot.y);
        let d = dx.hypot(dy);
        if d < CONTACT && d > 0.0 {
            let pushed = Pose2::new(robot.x + dx / d * CONTACT, robot.y + dy / d * CONTACT, b.yaw);
            self.scene.objects[0].set_pose_in_qpos(&pushed, &mut qpos);
        }
        let end = RestState::from_qpos(&self.scene, &qpos);
        let ws = self.scene.workspace;
        let outcome = if !ws.contains(end.robot.x, end.robot.y) {
            Err(InvalidAction::LeftWorkspace { body: "the robot".into(), step: action.push_steps })
        } else if !ws.contains(end.objects[0].x, end.objects[0].y) {
            Err(InvalidAction::LeftWorkspace { body: "object 'box'".into(), step: action.push_steps })
        } else {
            Ok(end)
        };
        Propagation { push_steps: action.push_steps, settle_steps: 0, outcome }
    }

    fn counters(&self) -> StepCounters {
        self.counters
    }

    fn set_counters(&mut self, counters: StepCounters) {
        self.counters = counters;
    }
}

/// Slice-rrt with simple guidance on the bulldozer world.
fn run_toy(seed: u64, params: &PlannerParams) -> PlanResult {
    let scene = toy_scene();
    let mut sim = Bulldozer { scene: scene.clone(), counters: StepCounters::default() };
    let mut generator = SimpleGenerator::new(scene.robot.push_face);
    let mut policy = SimplePolicy;
    let stop = AtomicBool::new(false);
    let guidance = Guidance { name: "simple".into(), generator: &mut generator, policy: &mut policy };
    plan(Algorithm::SliceRrt, &scene, &mut sim, guidance, params, seed, &stop, &mut Silent)
}

fn plan_toy(seed: u64) -> (bool, Vec<(Action, Vec<f64>)>) {
    let result = run_toy(seed, &PlannerParams { iterations: 2000, time_limit_s: 0.0, shortcut_time_s: 0.0, ..Default::default() });
    (result.solved, result.actions.iter().map(|s| (s.action, s.end.qpos.clone())).collect())
}

#[test]
fn the_planner_solves_a_toy_world_through_the_propagator_trait_alone() {
    let (solved, actions) = plan_toy(1);
    assert!(solved, "slice-rrt with simple guidance solves the bulldozer world");
    assert!(!actions.is_empty());
    // The plan's rest states follow from its actions.
    let scene = toy_scene();
    let mut sim = Bulldozer { scene: scene.clone(), counters: StepCounters::default() };
    let mut state = sim.start_state(&scene, &scene.start_qpos);
    for (action, qpos) in &actions {
        state = sim.propagate(&state, action).outcome.expect("every planned action is valid");
        assert_eq!(&state.qpos, qpos);
    }
    assert!(scene.is_goal(&state.objects));
    assert_eq!(plan_toy(1).1, actions, "one seed, one plan");
}

#[test]
fn a_plan_says_what_moved_the_box_on_its_way() {
    let result = run_toy(1, &PlannerParams { iterations: 2000, time_limit_s: 0.0, shortcutters: "none".into(), ..Default::default() });
    assert!(result.solved);
    let moves = result.stats.first_solution_object_moves.expect("a searched plan counts its moves");
    // Unshortened, the plan is the first solution: every action that moved the box is counted once.
    let mut before = toy_scene().start_objects.clone();
    let mut moved = 0;
    for s in &result.actions {
        moved += usize::from(crate::plan::objects_moved(&before, &s.end.objects));
        before = s.end.objects.clone();
    }
    assert!(moved > 0, "the box had to move to reach its goal");
    assert_eq!(moves.transfers + moves.transits + moves.random, moved, "{moves:?}");
}

#[test]
fn a_goal_sample_moves_a_target_unless_goal_sample_target_is_choice() {
    // RANDOMCHOICE always picks the robot here, so only a goal sample under `any` or `unsolved`
    // can ask the generator for a manipulation state of the box.
    let base = PlannerParams { iterations: 30, time_limit_s: 0.0, shortcutters: "none".into(), goal_bias: 1.0, robot_bias: 1.0, target_bias: 0.0, p_rand: 0.0, ..Default::default() };
    let algorithm1 = run_toy(3, &base);
    assert_eq!(algorithm1.stats.generator_queries, 0, "RANDOMCHOICE chose the robot every time");
    for rule in [GoalSampleTarget::Any, GoalSampleTarget::Unsolved] {
        let moved = run_toy(3, &PlannerParams { goal_sample_target: rule, ..base.clone() });
        assert_eq!(moved.stats.generator_queries, moved.stats.iterations, "{rule:?}: every goal sample moves the box");
    }
}

#[test]
fn unsolved_moves_only_the_targets_not_yet_in_their_goal() {
    // A second target already in its goal: `any` draws it too, `unsolved` never does.
    let mut scene = (*toy_scene()).clone();
    let mut placed = scene.objects[0].clone();
    placed.name = "placed".into();
    placed.goal = Some(Region::Disc { center: [0.0, 0.4], radius: 0.1 });
    scene.objects.push(placed);
    let scene = Arc::new(scene);
    let arrangement = [Pose2::new(0.4, 0.0, 0.0), Pose2::new(0.0, 0.4, 0.0)];
    let mut sim = Bulldozer { scene: scene.clone(), counters: StepCounters::default() };
    let (mut generator, mut policy) = (SimpleGenerator::new(scene.robot.push_face), SimplePolicy);
    let params = PlannerParams::default();
    let guidance = Guidance { name: "simple".into(), generator: &mut generator, policy: &mut policy };
    let mut ex = super::Explorer::new(&scene, &mut sim, guidance, &params, 5);
    let draws = |ex: &mut super::Explorer, rule| (0..200).map(|_| ex.goal_target(&arrangement, rule).unwrap()).collect::<std::collections::BTreeSet<usize>>();
    assert_eq!(draws(&mut ex, GoalSampleTarget::Unsolved), [0].into(), "only the box is outside its goal");
    assert_eq!(draws(&mut ex, GoalSampleTarget::Any), [0, 1].into(), "any target");
    let both_placed = [Pose2::new(0.8, 0.1, 0.0), Pose2::new(0.0, 0.4, 0.0)];
    assert!(ex.goal_target(&both_placed, GoalSampleTarget::Unsolved).is_some(), "every target in its goal: any of them");
}

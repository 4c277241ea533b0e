//! Whole-bridge tests on the shipped scenes: determinism, plausible pushes, contact overrides.

use nudge::physics::{Action, MujocoPropagator, PhysicsOverrides, PropagationSettings, Propagator};
use std::path::Path;

fn open(path: &str) -> nudge::scene::LoadedScene {
    nudge::open_scene(Path::new(path), &PhysicsOverrides::default()).expect("shipped scene loads")
}

#[test]
fn restore_then_propagate_twice_is_bit_identical() {
    let loaded = open("scenes/push_one.xml");
    let mut sim = MujocoPropagator::new(&loaded, PropagationSettings::default());
    let start = sim.start_state(&loaded.scene.start_qpos);
    let action = Action::from_duration([0.4, 0.05, 0.3], 1.2, sim.timestep());
    let a = sim.propagate(&start, &action);
    let b = sim.propagate(&start, &action);
    let (ea, eb) = (a.outcome.expect("valid"), b.outcome.expect("valid"));
    assert_eq!(a.settle_steps, b.settle_steps);
    assert_eq!(ea.integration, eb.integration, "full integration states differ");
    // And from a fresh MjData.
    let mut other = MujocoPropagator::new(&loaded, PropagationSettings::default());
    let c = other.propagate(&start, &action).outcome.expect("valid");
    assert_eq!(ea.integration, c.integration);
}

fn open_with(path: &str, overrides: &PhysicsOverrides) -> nudge::scene::LoadedScene {
    nudge::open_scene(Path::new(path), overrides).expect("shipped scene loads")
}

fn propagate_from_start(loaded: &nudge::scene::LoadedScene, settings: PropagationSettings, ctrl: [f64; 3], duration: f64) -> nudge::physics::Propagation {
    let mut sim = MujocoPropagator::new(loaded, settings);
    let start = sim.start_state(&loaded.scene.start_qpos);
    let action = Action::from_duration(ctrl, duration, sim.timestep());
    sim.propagate(&start, &action)
}

#[test]
fn a_valid_propagation_ends_at_rest() {
    let loaded = open("scenes/push_one.xml");
    let (nq, nv) = (loaded.scene.nq, loaded.scene.nv);
    let p = propagate_from_start(&loaded, PropagationSettings::default(), [0.3, 0.0, 0.0], 2.0);
    let end = p.outcome.expect("valid push");
    assert!(p.settle_steps > 0);
    // mjSTATE_INTEGRATION starts with time, qpos, qvel.
    assert_eq!(&end.integration[1..1 + nq], &end.qpos[..], "state layout: time, qpos, qvel, ...");
    let qvel = &end.integration[1 + nq..1 + nq + nv];
    assert!(qvel.iter().all(|v| v.abs() < PropagationSettings::default().rest_velocity), "not at rest: qvel {qvel:?}");
    let time = end.integration[0];
    let steps = (p.push_steps + p.settle_steps) as f64;
    assert!((time - steps * 0.002).abs() < 1e-9, "time {time} after {steps} steps");
}

#[test]
fn no_rest_within_t_max_makes_the_action_invalid() {
    let loaded = open("scenes/push_one.xml");
    let settings = PropagationSettings { t_max: 0.004, ..Default::default() };
    let p = propagate_from_start(&loaded, settings, [0.3, 0.0, 0.0], 2.0);
    assert_eq!(p.outcome.unwrap_err(), nudge::physics::InvalidAction::NoRest { settle_limit: 2 });
    assert_eq!(p.settle_steps, 2);
}

#[test]
fn driving_into_the_wall_is_invalid_and_names_it() {
    let loaded = open("scenes/two_boxes_wall.xml");
    let p = propagate_from_start(&loaded, PropagationSettings::default(), [0.5, 0.0, 0.0], 3.0);
    match p.outcome {
        Err(nudge::physics::InvalidAction::RobotHitObstacle { obstacle, step }) => {
            assert_eq!(obstacle, "'wall'");
            // Fingers reach x = 0.12 in the robot frame; the wall's face is at x = 0.77.
            assert!(step > 500 && step < 1500, "hit at step {step}");
        }
        other => panic!("expected a wall hit, got {other:?}"),
    }
}

#[test]
fn leaving_the_workspace_is_invalid() {
    let loaded = open("scenes/push_one.xml");
    let p = propagate_from_start(&loaded, PropagationSettings::default(), [-0.5, 0.0, 0.0], 3.0);
    assert!(matches!(&p.outcome, Err(nudge::physics::InvalidAction::LeftWorkspace { body, .. }) if body == "the robot"), "{:?}", p.outcome);
    // Pushing the box ahead of the robot: the box's centre crosses x = 1.5 first.
    let p = propagate_from_start(&loaded, PropagationSettings::default(), [0.6, 0.0, 0.0], 5.0);
    assert!(matches!(&p.outcome, Err(nudge::physics::InvalidAction::LeftWorkspace { body, .. }) if body == "object 'box'"), "{:?}", p.outcome);
}

#[test]
fn robot_contact_tells_free_poses_from_obstacles_objects_and_the_outside() {
    use nudge::geometry::Pose2;
    use nudge::physics::Contact;
    let loaded = open("scenes/two_boxes_wall.xml");
    let mut sim = MujocoPropagator::new(&loaded, PropagationSettings::default());
    let start = sim.start_state(&loaded.scene.start_qpos);
    assert_eq!(sim.robot_contact(&start, &Pose2::new(0.0, 0.0, 0.0)), Contact::Free);
    // Fingers span x 0.72..0.82 at y = +-0.073: inside the wall (x 0.77..0.83, |y| <= 0.25).
    assert_eq!(sim.robot_contact(&start, &Pose2::new(0.7, 0.0, 0.0)), Contact::Obstacle("'wall'".into()));
    // The palm (x 0.28..0.32) overlaps the light box (x 0.30..0.40 around y = 0.3).
    assert_eq!(sim.robot_contact(&start, &Pose2::new(0.3, 0.3, 0.0)), Contact::Object(0));
    assert_eq!(sim.robot_contact(&start, &Pose2::new(0.3, -0.25, 0.0)), Contact::Object(1));
    assert_eq!(sim.robot_contact(&start, &Pose2::new(2.0, 0.0, 0.0)), Contact::OutsideWorkspace);
    // The static query leaves nothing behind: propagation from the start is unchanged.
    let action = Action::from_duration([0.3, 0.0, 0.0], 1.0, sim.timestep());
    let a = sim.propagate(&start, &action).outcome.expect("valid");
    let mut fresh = MujocoPropagator::new(&loaded, PropagationSettings::default());
    let b = fresh.propagate(&start, &action).outcome.expect("valid");
    assert_eq!(a.integration, b.integration);
}

#[test]
fn object_friction_override_reaches_the_scene_properties_and_the_push() {
    let base = open("scenes/push_one.xml");
    assert_eq!(base.scene.objects[0].properties.friction, 0.4);
    let mut o = PhysicsOverrides::default();
    o.object_friction.insert("box".into(), 0.05);
    let slippery = open_with("scenes/push_one.xml", &o);
    assert_eq!(slippery.scene.objects[0].properties.friction, 0.05);
    let a = propagate_from_start(&base, PropagationSettings::default(), [0.3, 0.05, 0.2], 2.0).outcome.expect("valid");
    let b = propagate_from_start(&slippery, PropagationSettings::default(), [0.3, 0.05, 0.2], 2.0).outcome.expect("valid");
    assert!(a.objects[0].position_distance(&b.objects[0]) > 1e-2, "{:?} vs {:?}", a.objects[0], b.objects[0]);
    o.object_friction.insert("nosuch".into(), 0.3);
    assert!(nudge::open_scene(Path::new("scenes/push_one.xml"), &o).is_err(), "unknown object names are refused");
}

/// (ctrl, push_steps, settle_steps, qpos at rest) of each action, propagated by nudge.
fn propagate_chain(loaded: &nudge::scene::LoadedScene, actions: &[([f64; 3], f64)]) -> Vec<([f64; 3], u32, u32, Vec<f64>)> {
    let mut sim = MujocoPropagator::new(loaded, PropagationSettings::default());
    let mut state = sim.start_state(&loaded.scene.start_qpos);
    let mut out = Vec::new();
    for &(ctrl, duration) in actions {
        let p = sim.propagate(&state, &Action::from_duration(ctrl, duration, sim.timestep()));
        let end = p.outcome.expect("valid action");
        out.push((ctrl, p.push_steps, p.settle_steps, end.qpos.clone()));
        state = end;
    }
    out
}

/// Replays like any MuJoCo client following guide part 2, without nudge: compile the scene
/// with plain MuJoCo, apply `tweak` to the mjModel, reset, set start_qpos, mj_forward, then
/// push_steps steps with ctrl and settle_steps steps with zero ctrl per action, comparing qpos.
fn replay_like_a_third_party(path: &str, start_qpos: &[f64], chain: &[([f64; 3], u32, u32, Vec<f64>)], tweak: impl FnOnce(&mut mujoco_rs::mujoco_c::mjModel)) -> f64 {
    use mujoco_rs::mujoco_c as ffi;
    let mut model = mujoco_rs::prelude::MjModel::from_xml(path).expect("plain MuJoCo compiles the scene");
    // SAFETY: plain field writes before any mjData exists.
    tweak(unsafe { model.ffi_mut() });
    let m = model.ffi() as *const ffi::mjModel;
    let mut worst: f64 = 0.0;
    // SAFETY: a valid model; the data is deleted before the model goes out of scope; the
    // vectors have nq and nu entries.
    unsafe {
        let (nq, nu) = ((*m).nq as usize, (*m).nu as usize);
        assert_eq!(nu, 3, "a plan's ctrl is the whole control vector");
        let d = ffi::mj_makeData(m);
        ffi::mj_resetData(m, d);
        std::ptr::copy_nonoverlapping(start_qpos.as_ptr(), (*d).qpos, nq);
        ffi::mj_forward(m, d);
        for (ctrl, push, settle, qpos) in chain {
            std::ptr::copy_nonoverlapping(ctrl.as_ptr(), (*d).ctrl, 3);
            for _ in 0..*push {
                ffi::mj_step(m, d);
            }
            for k in 0..3 {
                *(*d).ctrl.add(k) = 0.0;
            }
            for _ in 0..*settle {
                ffi::mj_step(m, d);
            }
            let got = std::slice::from_raw_parts((*d).qpos, nq);
            worst = got.iter().zip(qpos).map(|(a, b)| (a - b).abs()).fold(worst, f64::max);
        }
        ffi::mj_deleteData(d);
    }
    worst
}

const CHAIN: [([f64; 3], f64); 3] = [([0.3, 0.0, 0.0], 2.0), ([0.2, 0.1, 0.3], 1.0), ([-0.2, 0.0, 0.0], 0.5)];

#[test]
fn a_third_party_mujoco_client_replays_nudge_propagations_to_1e_9() {
    let loaded = open("scenes/push_one.xml");
    let chain = propagate_chain(&loaded, &CHAIN);
    let dev = replay_like_a_third_party("scenes/push_one.xml", &loaded.scene.start_qpos, &chain, |_| {});
    assert!(dev <= 1e-9, "largest qpos deviation {dev:e}");
}

#[test]
fn a_third_party_client_applying_the_documented_override_fields_replays_to_1e_9() {
    // The overrides.rs table: cone -> opt.cone; condim, torsional_friction, rolling_friction ->
    // geom_condim, geom_friction[1], geom_friction[2] of plane and object geoms;
    // object_friction -> geom_friction[0] of the object's geoms.
    use mujoco_rs::mujoco_c as ffi;
    let overrides = PhysicsOverrides {
        cone: Some("elliptic".into()),
        condim: Some(6),
        torsional_friction: Some(0.05),
        rolling_friction: Some(0.01),
        object_friction: [("box".to_string(), 0.2)].into_iter().collect(),
        ..Default::default()
    };
    let loaded = open_with("scenes/push_one.xml", &overrides);
    let chain = propagate_chain(&loaded, &CHAIN);
    let by_hand = |m: &mut ffi::mjModel| {
        let id = |name: &str| {
            let c = std::ffi::CString::new(name).unwrap();
            // SAFETY: a valid model and a NUL-terminated name.
            let g = unsafe { ffi::mj_name2id(m as *const _, ffi::mjtObj::mjOBJ_GEOM as i32, c.as_ptr()) };
            assert!(g >= 0, "no geom {name}");
            g as usize
        };
        let (floor, block) = (id("floor"), id("box_geom"));
        m.opt.cone = ffi::mjtCone::mjCONE_ELLIPTIC as i32;
        // SAFETY: geom ids < ngeom; geom_condim has ngeom entries, geom_friction 3 * ngeom.
        unsafe {
            for g in [floor, block] {
                *m.geom_condim.add(g) = 6;
                *m.geom_friction.add(3 * g + 1) = 0.05;
                *m.geom_friction.add(3 * g + 2) = 0.01;
            }
            *m.geom_friction.add(3 * block) = 0.2;
        }
    };
    let dev = replay_like_a_third_party("scenes/push_one.xml", &loaded.scene.start_qpos, &chain, by_hand);
    assert!(dev <= 1e-9, "with the overrides applied by hand: largest qpos deviation {dev:e}");
    // And the overrides matter: without them the same actions end elsewhere.
    let plain = replay_like_a_third_party("scenes/push_one.xml", &loaded.scene.start_qpos, &chain, |_| {});
    assert!(plain > 1e-6, "the overrides changed nothing ({plain:e})");
}

// ---------------------------------------------------------------------------------------------
// Island sleeping (`--sleep on`, `mjENBL_SLEEP`)

const CLUTTER: &str = "scenes/clutter/clutter_08.xml";

fn sleeping() -> PhysicsOverrides {
    PhysicsOverrides { sleep: Some(true), ..Default::default() }
}

/// Pushes through the target and the first clutter boxes, then away from them, so that some
/// boxes fall asleep while others are pushed.
const CLUTTER_CHAIN: [([f64; 3], f64); 5] = [([0.4, 0.0, 0.0], 1.2), ([0.3, 0.1, 0.0], 0.6), ([0.0, 0.3, 0.5], 0.5), ([-0.3, -0.2, 0.0], 0.8), ([0.4, 0.0, -0.4], 0.6)];

/// The number of sleeping trees in a saved state (its last `ntree` entries are `tree_asleep`).
fn asleep(state: &nudge::physics::RestState, ntree: usize) -> usize {
    state.integration[state.integration.len() - ntree..].iter().filter(|&&t| t >= 0.0).count()
}

/// MuJoCo's kinematic trees: the robot's and one per free object.
fn ntree(loaded: &nudge::scene::LoadedScene) -> usize {
    1 + loaded.scene.objects.len()
}

#[test]
fn with_sleep_restores_are_bit_exact_whatever_the_mjdata_ran_in_between() {
    let loaded = open_with(CLUTTER, &sleeping());
    let mut sim = MujocoPropagator::new(&loaded, PropagationSettings::default());
    assert!(sim.sleeps());
    let start = sim.start_state(&loaded.scene.start_qpos);
    // Walk the chain; every state along it is restored and propagated again below.
    let mut states = vec![start.clone()];
    for &(ctrl, duration) in &CLUTTER_CHAIN {
        let p = sim.propagate(states.last().unwrap(), &Action::from_duration(ctrl, duration, sim.timestep()));
        states.push(p.outcome.expect("valid action"));
    }
    assert!(states.iter().skip(1).any(|s| asleep(s, ntree(&loaded)) > 0), "no box ever fell asleep: the test would prove nothing");
    let probe = Action::from_duration([0.2, -0.1, 0.2], 0.4, sim.timestep());
    for (i, s) in states.iter().enumerate() {
        let a = sim.propagate(s, &probe);
        // Something else in between, from another state, so the MjData holds other bodies' frames.
        let _ = sim.propagate(&states[(i + 2) % states.len()], &Action::from_duration([-0.3, 0.2, 0.0], 0.3, sim.timestep()));
        let b = sim.propagate(s, &probe);
        let mut fresh = MujocoPropagator::new(&loaded, PropagationSettings::default());
        let c = fresh.propagate(s, &probe);
        assert_eq!((a.push_steps, a.settle_steps), (b.push_steps, b.settle_steps), "state {i}");
        assert_eq!((a.push_steps, a.settle_steps), (c.push_steps, c.settle_steps), "state {i}");
        let (ea, eb, ec) = (a.outcome.expect("valid"), b.outcome.expect("valid"), c.outcome.expect("valid"));
        assert_eq!(ea.integration, eb.integration, "state {i}: restore after other work differs");
        assert_eq!(ea.integration, ec.integration, "state {i}: a fresh MjData differs");
    }
}

/// As `propagate_chain`, under `overrides`, propagating an unrelated action from the start
/// between any two actions of the chain (so every restore follows other work).
fn propagate_chain_interrupted(loaded: &nudge::scene::LoadedScene, actions: &[([f64; 3], f64)]) -> (Vec<([f64; 3], u32, u32, Vec<f64>)>, usize) {
    let mut sim = MujocoPropagator::new(loaded, PropagationSettings::default());
    let start = sim.start_state(&loaded.scene.start_qpos);
    let mut state = start.clone();
    let mut out = Vec::new();
    let mut most_asleep = 0;
    for &(ctrl, duration) in actions {
        let p = sim.propagate(&state, &Action::from_duration(ctrl, duration, sim.timestep()));
        let end = p.outcome.expect("valid action");
        out.push((ctrl, p.push_steps, p.settle_steps, end.qpos.clone()));
        if sim.sleeps() {
            most_asleep = most_asleep.max(asleep(&end, ntree(loaded)));
        }
        state = end;
        let _ = sim.propagate(&start, &Action::from_duration([0.1, 0.3, -0.5], 0.3, sim.timestep()));
    }
    (out, most_asleep)
}

#[test]
fn a_sleeping_plan_replays_exactly_in_a_client_that_sets_the_sleep_flag_and_not_without_it() {
    use mujoco_rs::mujoco_c as ffi;
    let loaded = open_with(CLUTTER, &sleeping());
    let (chain, most_asleep) = propagate_chain_interrupted(&loaded, &CLUTTER_CHAIN);
    assert!(most_asleep > 0, "no box fell asleep");
    let with_flag = |m: &mut ffi::mjModel| m.opt.enableflags |= ffi::mjtEnableBit::mjENBL_SLEEP as i32;
    let dev = replay_like_a_third_party(CLUTTER, &loaded.scene.start_qpos, &chain, with_flag);
    assert_eq!(dev, 0.0, "a client that sets mjENBL_SLEEP (the plan's physics_overrides) replays the sleeping plan bit for bit");
    // Replayed without sleeping, the same actions end elsewhere: replay reports the deviation.
    let without = replay_like_a_third_party(CLUTTER, &loaded.scene.start_qpos, &chain, |_| {});
    assert!(without > 1e-9, "sleeping changed nothing ({without:e}): the setting would not need recording");
}

#[test]
fn without_sleep_the_clutter_scenes_replay_exactly_too() {
    let loaded = open(CLUTTER);
    let (chain, _) = propagate_chain_interrupted(&loaded, &CLUTTER_CHAIN);
    assert_eq!(replay_like_a_third_party(CLUTTER, &loaded.scene.start_qpos, &chain, |_| {}), 0.0);
}

#[test]
fn sleep_off_overrides_a_scene_that_enables_it() {
    // A scene may enable sleeping itself (MuJoCo's <flag sleep="enable"/>); --sleep off wins.
    let text = std::fs::read_to_string(CLUTTER).unwrap().replace("<worldbody>", "<option><flag sleep=\"enable\"/></option>\n  <worldbody>");
    let dir = std::env::temp_dir().join(format!("nudge-sleep-scene-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("scenes/clutter")).unwrap();
    let _ = std::fs::remove_dir_all(dir.join("mjcf"));
    std::os::unix::fs::symlink(std::fs::canonicalize("mjcf").unwrap(), dir.join("mjcf")).unwrap();
    let path = dir.join("scenes/clutter/sleepy.xml");
    std::fs::write(&path, text).unwrap();
    let own = nudge::open_scene(&path, &PhysicsOverrides::default()).expect("loads");
    assert!(MujocoPropagator::new(&own, PropagationSettings::default()).sleeps(), "the scene's own flag");
    let off = nudge::open_scene(&path, &PhysicsOverrides { sleep: Some(false), ..Default::default() }).expect("loads");
    assert!(!MujocoPropagator::new(&off, PropagationSettings::default()).sleeps(), "--sleep off");
    let _ = std::fs::remove_dir_all(&dir);
}

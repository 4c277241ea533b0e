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

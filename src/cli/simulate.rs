use super::{EngineArg, Outcome, PhysicsArgs};
use clap::Args;
use nudge::physics::{open_engine, Action};
use nudge::plan::{self, ActionKind, Plan, PlanAction};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// The MJCF scene file.
    pub scene: PathBuf,
    /// An action "vx,vy,vyaw,duration": world-frame velocity (m/s, m/s, rad/s) held for
    /// duration seconds. Repeat for a sequence.
    #[arg(long = "action", value_name = "VX,VY,VYAW,DURATION", required = true, allow_hyphen_values = true)]
    pub actions: Vec<String>,
    /// Where to write the plan (nudge-plan/1 JSON).
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub engine: EngineArg,
    #[command(flatten)]
    pub physics: PhysicsArgs,
}

fn parse_action(text: &str, limits: &[[f64; 2]; 3]) -> Result<([f64; 3], f64), nudge::Error> {
    let bad = |m: String| nudge::Error::Usage(format!("--action '{text}': {m}"));
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 4 {
        return Err(bad("expected 4 comma-separated numbers vx,vy,vyaw,duration".into()));
    }
    let mut v = [0.0f64; 4];
    for (x, p) in v.iter_mut().zip(&parts) {
        *x = p.parse().map_err(|_| bad(format!("'{p}' is not a number")))?;
        if !x.is_finite() {
            return Err(bad(format!("'{p}' is not finite")));
        }
    }
    let names = ["vx", "vy", "vyaw"];
    for k in 0..3 {
        if v[k] < limits[k][0] || v[k] > limits[k][1] {
            return Err(bad(format!("{} = {} is outside the robot's velocity limits [{}, {}]", names[k], v[k], limits[k][0], limits[k][1])));
        }
    }
    if !(v[3] > 0.0 && v[3] <= 60.0) {
        return Err(bad(format!("duration must be in (0, 60] seconds, got {}", v[3])));
    }
    Ok(([v[0], v[1], v[2]], v[3]))
}

pub fn run(args: SimulateArgs) -> Result<Outcome, nudge::Error> {
    nudge::files::check_output(&args.out, &[(&args.scene, "scene")])?;
    nudge::files::check_extension(&args.out, "plan", "JSON", &["json"])?;
    let engine = args.engine.kind()?;
    let overrides = args.physics.overrides()?;
    let settings = args.physics.settings()?;
    let loaded = nudge::open_scene(&args.scene, &overrides)?;
    let scene = loaded.scene.clone();
    let parsed: Vec<_> = args.actions.iter().map(|a| parse_action(a, &scene.robot.velocity_limits)).collect::<Result<_, _>>()?;
    // Hashed before the simulation, so that an unreadable include fails before any work.
    let provenance = Plan::for_scene(&args.scene, &args.out, overrides.clone(), loaded.scene.timestep, scene.start_qpos.clone())?;

    let mut sim = open_engine(engine, &loaded, &overrides, settings)?;
    let mut state = sim.start_state(&scene, &scene.start_qpos);
    let names: Vec<String> = scene.objects.iter().map(|o| o.name.clone()).collect();
    let mut actions = Vec::new();
    let mut failure = None;
    for (i, (ctrl, duration)) in parsed.iter().enumerate() {
        let action = Action::from_duration(*ctrl, *duration, scene.timestep);
        let p = sim.propagate(&state, &action);
        match p.outcome {
            Ok(end) => {
                let kind = if plan::objects_moved(&state.objects, &end.objects) { ActionKind::Transfer } else { ActionKind::Transit };
                eprintln!(
                    "action {i}: {} ctrl ({:.3}, {:.3}, {:.3}) for {} + {} settle steps; robot at ({:.3}, {:.3}, {:.3})",
                    kind.name(),
                    ctrl[0], ctrl[1], ctrl[2], p.push_steps, p.settle_steps, end.robot.x, end.robot.y, end.robot.yaw
                );
                actions.push(PlanAction::new(kind, &action, p.settle_steps, &end, &names));
                state = end;
            }
            Err(why) => {
                failure = Some(format!("action {i} is invalid: {why}; the plan holds the {i} actions before it"));
                break;
            }
        }
    }
    let solved = scene.is_goal(&state.objects);
    let plan = Plan {
        algorithm: "hand-given".into(),
        guidance: "none".into(),
        solved,
        stats: serde_json::json!({
            "propagations": sim.counters().propagations,
            "mj_steps": sim.counters().mj_steps,
        }),
        actions,
        ..provenance.with_engine(engine)
    };
    plan.write(&args.out)?;
    eprintln!("wrote {} ({} actions, {})", args.out.display(), plan.actions.len(), if solved { "every target in its goal" } else { "not every target in its goal" });
    Ok(match failure {
        Some(f) => Outcome::Failure(f),
        None => Outcome::Success,
    })
}

use super::Outcome;
use clap::Args;
use nudge::physics::PhysicsOverrides;
use nudge::plan::Plan;
use nudge::render::{self, RenderOptions};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// A scene (.xml) or a plan (.json).
    pub input: PathBuf,
    /// The picture: .svg, .png, or .gif (an animation re-simulated from a plan).
    #[arg(long)]
    pub out: PathBuf,
    /// Width in pixels (PNG, GIF; the SVG's nominal size).
    #[arg(long, default_value_t = RenderOptions::default().width_px)]
    pub width: u32,
    /// GIF: a frame every N simulation steps.
    #[arg(long, default_value_t = RenderOptions::default().frame_every_steps)]
    pub frame_every: u32,
    /// GIF: frames per second.
    #[arg(long, default_value_t = RenderOptions::default().fps)]
    pub fps: u32,
    /// A title above the picture.
    #[arg(long)]
    pub title: Option<String>,
}

pub fn run(args: RenderArgs) -> Result<Outcome, nudge::Error> {
    let opts = RenderOptions { width_px: args.width, frame_every_steps: args.frame_every, fps: args.fps, title: args.title.clone() };
    let is_plan = args.input.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
    nudge::files::check_output(&args.out, &[(&args.input, if is_plan { "plan" } else { "scene" })])?;
    if is_plan {
        let plan = Plan::read(&args.input)?;
        let scene = plan.resolve_scene(&args.input);
        nudge::files::check_output(&args.out, &[(&scene, "scene")])?;
        plan.check_scene(&args.input, &scene)?;
        // The plan's own physics, so that an animation re-simulates what was planned.
        let loaded = nudge::open_scene(&scene, &plan.physics_overrides).map_err(|e| match e {
            nudge::Error::Override(o) => nudge::Error::from(nudge::plan::PlanError::Inconsistent { path: args.input.clone(), message: format!("physics_overrides: {o}") }),
            other => other,
        })?;
        // A broken plan is the plan's fault, not the picture's: name the plan.
        render::check_plan(&loaded, &plan, &args.input)?;
        plan.check_step_counts(&args.input, loaded.scene.timestep)?;
        render::render_plan(&loaded, &plan, &args.out, &opts)?;
    } else {
        let loaded = nudge::open_scene(&args.input, &PhysicsOverrides::default())?;
        render::render_scene(&loaded, &args.out, &opts)?;
    }
    eprintln!("wrote {}", args.out.display());
    Ok(Outcome::Success)
}

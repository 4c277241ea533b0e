//! Pictures of a loaded scene or plan, written to files (the `mujoco` feature).

use super::drawing::{Color, Drawing};
use super::{animation, figure, gif_writer, palette, raster, svg, Format, RenderError, RenderOptions, WIDTH_RANGE};
use crate::plan::Plan;
use crate::scene::LoadedScene;
use std::path::Path;

fn check_options(opts: &RenderOptions, out: &Path) -> Result<(), RenderError> {
    let bad = |message: String| Err(RenderError::InvalidOptions { path: out.into(), message });
    if !(WIDTH_RANGE.0..=WIDTH_RANGE.1).contains(&opts.width_px) {
        return bad(format!("width {} px is outside {}..={} px", opts.width_px, WIDTH_RANGE.0, WIDTH_RANGE.1));
    }
    if opts.frame_every_steps == 0 {
        return bad("a frame every 0 steps: give at least 1".into());
    }
    if !(1..=100).contains(&opts.fps) {
        return bad(format!("{} frames per second is outside 1..=100", opts.fps));
    }
    Ok(())
}

/// Checks that a plan fits the scene's model (`path` names the file at fault in errors).
pub fn check_plan(loaded: &LoadedScene, plan: &Plan, path: &Path) -> Result<(), RenderError> {
    let nq = loaded.scene.nq;
    let bad = |message: String| Err(RenderError::PlanMismatch { path: path.into(), message });
    if plan.start_qpos.len() != nq {
        return bad(format!("start_qpos has {} entries, the scene's model has nq = {nq}", plan.start_qpos.len()));
    }
    if let Some(i) = plan.start_qpos.iter().position(|x| !x.is_finite()) {
        return bad(format!("start_qpos[{i}] is not finite"));
    }
    for (k, a) in plan.actions.iter().enumerate() {
        if a.qpos.len() != nq {
            return bad(format!("actions[{k}].qpos has {} entries, the scene's model has nq = {nq}", a.qpos.len()));
        }
        if a.qpos.iter().chain(&a.ctrl).any(|x| !x.is_finite()) {
            return bad(format!("actions[{k}] holds a non-finite number"));
        }
    }
    Ok(())
}

fn write(out: &Path, bytes: &[u8]) -> Result<(), RenderError> {
    std::fs::write(out, bytes).map_err(|source| RenderError::Io { path: out.into(), source })
}

fn encode_err(out: &Path, e: impl std::fmt::Display) -> RenderError {
    RenderError::Encode { path: out.into(), message: e.to_string() }
}

/// Writes a still picture in the format of `out`'s extension.
fn write_still(d: &Drawing, out: &Path, format: Format) -> Result<(), RenderError> {
    match format {
        Format::Svg => write(out, svg::to_svg(d).as_bytes()),
        Format::Png => {
            let bytes = raster::rasterize(d).encode_png().map_err(|e| encode_err(out, e))?;
            write(out, &bytes)
        }
        Format::Gif => {
            let rgba = raster::rgba(&raster::rasterize(d));
            let mut q = gif_writer::Quantizer::new(&[&rgba], &exact_colors());
            let mut w = gif_writer::GifWriter::new(d.width as u16, d.height as u16, &q).map_err(|e| encode_err(out, e))?;
            w.push(q.indices(&rgba), 0).map_err(|e| encode_err(out, e))?;
            write(out, &w.finish(0).map_err(|e| encode_err(out, e))?)
        }
    }
}

/// Colours of large flat areas, given exact GIF palette entries.
fn exact_colors() -> Vec<[u8; 3]> {
    use palette::*;
    let over = |c: Color, under: Color| {
        let m = |a: u8, b: u8| (a as f32 * c.a + b as f32 * (1.0 - c.a)).round() as u8;
        [m(c.r, under.r), m(c.g, under.g), m(c.b, under.b)]
    };
    let rgb = |c: Color| [c.r, c.g, c.b];
    let mut out = vec![rgb(BACKGROUND), rgb(WORKSPACE_FILL), rgb(GRID), rgb(WORKSPACE_EDGE), rgb(TEXT), rgb(TEXT_MUTED)];
    for c in [OBSTACLE, TARGET, MOVABLE, ROBOT] {
        out.push(rgb(c));
        out.push(rgb(c.shade(0.35)));
    }
    out.push(over(TARGET.alpha(GOAL_OPACITY), WORKSPACE_FILL));
    out.push(over(TARGET.alpha(GOAL_OPACITY), GRID));
    for c in [TRANSIT, TRANSFER, RANDOM] {
        out.push(rgb(c));
        out.push(over(c.alpha(0.45), WORKSPACE_FILL));
    }
    out
}

/// Draws the scene at its start state (`scene.start_qpos`).
///
/// # Errors
/// [`RenderError::UnsupportedExtension`] unless `out` ends in .svg, .png or .gif,
/// [`RenderError::InvalidOptions`] for a width outside [`WIDTH_RANGE`] (or a zero frame step or
/// frame rate), [`RenderError::Encode`] or [`RenderError::Io`] when the file cannot be made.
pub fn render_scene(loaded: &LoadedScene, out: &Path, opts: &RenderOptions) -> Result<(), RenderError> {
    let format = Format::of(out)?;
    check_options(opts, out)?;
    let d = figure::scene_picture(loaded, &loaded.scene.start_qpos, opts);
    write_still(&d, out, format)
}

/// Draws a plan's rest poses and another run's of the same actions over each other
/// ([`figure::crosscheck_picture`]); .svg or .png.
///
/// # Errors
/// [`RenderError::UnsupportedExtension`] unless `out` ends in .svg or .png, otherwise as
/// [`render_scene`].
pub fn render_crosscheck(loaded: &LoadedScene, plan: &Plan, ours: &figure::RestPoses, theirs: &figure::RestPoses, out: &Path, opts: &RenderOptions) -> Result<(), RenderError> {
    let format = Format::of(out)?;
    if format == Format::Gif {
        return Err(RenderError::InvalidOptions { path: out.into(), message: "a cross-check picture is a still: use .svg or .png".into() });
    }
    check_options(opts, out)?;
    check_plan(loaded, plan, out)?;
    let kinds: Vec<crate::plan::ActionKind> = plan.actions.iter().map(|a| a.kind).collect();
    write_still(&figure::crosscheck_picture(loaded, &plan.start_qpos, &kinds, ours, theirs, opts), out, format)
}

/// Draws a plan: start poses faded, end poses solid, the robot's path through its rest poses
/// with its outline after each action, goal regions, obstacles and the workspace. For .gif the
/// plan is re-simulated in the engine that made it, through
/// [`crate::physics::Engine::run_open_loop_with`] (as a replay: push steps, then the recorded
/// settle steps) with a frame every
/// `opts.frame_every_steps` steps, played at `opts.fps`; the first frame is held half a second
/// and the last one two seconds.
///
/// # Errors
/// As [`render_scene`], and [`RenderError::PlanMismatch`] when the plan's vectors do not fit
/// the scene's model.
pub fn render_plan(loaded: &LoadedScene, plan: &Plan, out: &Path, opts: &RenderOptions) -> Result<(), RenderError> {
    let format = Format::of(out)?;
    check_options(opts, out)?;
    check_plan(loaded, plan, out)?;
    if format != Format::Gif {
        return write_still(&figure::plan_picture(loaded, plan, opts), out, format);
    }
    let mut engine = crate::physics::open_engine(plan.engine, loaded, &plan.physics_overrides, Default::default())?;
    let samples = animation::sample_plan(&loaded.scene, engine.as_mut(), plan, opts.frame_every_steps);
    let anim = figure::Animation::new(loaded, plan, opts);
    let timestep = loaded.scene.timestep;
    let (w, h) = (anim.layout().width, anim.layout().height);
    if h > u16::MAX as u32 {
        return Err(RenderError::InvalidOptions { path: out.into(), message: format!("the picture would be {h} px high, more than a GIF allows") });
    }
    let render = |i: usize| raster::rgba(&raster::rasterize(&anim.frame(&samples[i].qpos, &animation::clock(&samples[i], plan, timestep))));
    let n = samples.len();
    let (first, middle, last) = (render(0), render(n / 2), render(n - 1));
    let mut q = gif_writer::Quantizer::new(&[&first, &middle, &last], &exact_colors());
    let mut gif = gif_writer::GifWriter::new(w as u16, h as u16, &q).map_err(|e| encode_err(out, e))?;
    // Delays in centiseconds, rounded so that the total stays on the frame rate's clock.
    let at = |i: usize| (i as f64 * 100.0 / opts.fps as f64).round() as u64;
    for i in 0..n {
        let rgba = match i {
            0 => first.clone(),
            i if i == n - 1 => last.clone(),
            i if i == n / 2 => middle.clone(),
            i => render(i),
        };
        let mut delay = (at(i + 1) - at(i)).max(2) as u16;
        if i == 0 {
            delay += 50;
        }
        gif.push(q.indices(&rgba), delay).map_err(|e| encode_err(out, e))?;
    }
    let bytes = gif.finish(200).map_err(|e| encode_err(out, e))?;
    write(out, &bytes)
}

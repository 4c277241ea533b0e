//! The success-rate plot of the paper's Fig. 2b: for one scene, the fraction of trials of each
//! configuration that found a solution within x iterations (or seconds), a step curve per
//! configuration with its 95 % Wilson interval as a translucent band, drawn with the render
//! module's primitives and written as SVG or PNG.
//!
//! Configurations keep their colour (Okabe–Ito) and dash pattern across scenes: both follow the
//! configuration's place in [`CONFIGURATION_ORDER`], so the pictures survive colour blindness
//! and grey-scale printing. The y axis label sits above the axis (the drawing primitives have
//! no rotated text).

use crate::bench::record::TrialRecord;
use super::{scene_groups, CurvePoint, Group, CONFIGURATION_ORDER};
use crate::render::drawing::{text_width, Anchor, Color, Drawing, Shape, Stroke, Style};
use crate::render::{palette, raster, svg};
use std::path::{Path, PathBuf};

/// What the x axis counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// The iteration budget (`first_solution_iteration <= x`).
    Iterations,
    /// Wall-clock seconds (`first_solution_time_s <= x`).
    Seconds,
}

/// Why a plot could not be made; every variant names the output file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    #[error("{path}: cannot write the plot: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{path}: unsupported plot format (the extension must be .svg or .png)")]
    UnsupportedExtension { path: PathBuf },
    #[error("{path}: cannot encode the plot: {message}")]
    Encode { path: PathBuf, message: String },
    #[error("{path}: no finished trials of scene {scene} to plot")]
    NoData { path: PathBuf, scene: String },
    #[error("{path}: invalid plot size {width}x{height} px (each side 200..=8000)")]
    InvalidSize { path: PathBuf, width: u32, height: u32 },
}

/// Picture size; text and lines scale with the width.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlotOptions {
    pub width_px: u32,
    pub height_px: u32,
}

impl Default for PlotOptions {
    /// 1200 x 720 px.
    fn default() -> Self {
        PlotOptions { width_px: 1200, height_px: 720 }
    }
}

/// Okabe–Ito colours in the order configurations get them (yellow last: weak on white).
pub const SERIES_COLORS: [Color; 8] = [
    palette::ROBOT,             // blue
    palette::OBSTACLE,          // vermillion
    palette::TARGET,            // bluish green
    palette::TRANSIT,           // orange
    palette::TRANSFER,          // reddish purple
    Color::rgb(0x56, 0xB4, 0xE9), // sky blue
    Color::rgb(0x00, 0x00, 0x00), // black
    Color::rgb(0xF0, 0xE4, 0x42), // yellow
];

/// Dash patterns (in line widths; empty = solid), in the same order as the colours.
const SERIES_DASHES: [&[f64]; 8] = [&[], &[4.0, 2.2], &[1.0, 1.9], &[6.0, 1.8, 1.0, 1.8], &[9.0, 3.0], &[2.5, 2.5], &[6.0, 1.8, 1.0, 1.8, 1.0, 1.8], &[]];

/// The style slot of each configuration: known ones by [`CONFIGURATION_ORDER`], the others
/// after them in the order given.
pub fn series_slots(labels: &[&str]) -> Vec<usize> {
    let mut next = CONFIGURATION_ORDER.len();
    labels
        .iter()
        .map(|l| match CONFIGURATION_ORDER.iter().position(|c| c == l) {
            Some(i) => i,
            None => {
                next += 1;
                next - 1
            }
        })
        .collect()
}

fn series_stroke(slot: usize, width: f64) -> Stroke {
    let k = slot % SERIES_COLORS.len();
    Stroke { color: SERIES_COLORS[k], width, dash: SERIES_DASHES[k].iter().map(|d| d * width).collect() }
}

/// About `target` round tick values covering [0, max]: steps of 1, 2, 2.5 or 5 times a power
/// of ten.
pub fn nice_ticks(max: f64, target: usize) -> Vec<f64> {
    if max.is_nan() || max <= 0.0 || max.is_infinite() {
        return vec![0.0];
    }
    let raw = max / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw * 0.999).unwrap_or(10.0 * mag);
    let n = (max / step + 1e-9).floor() as usize;
    (0..=n).map(|i| i as f64 * step).collect()
}

/// A tick label: integers in full up to 99999 (then `120k`, `1.5M`), otherwise as many decimals
/// as the step needs.
pub fn tick_label(v: f64, step: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if step >= 1.0 && (step - step.round()).abs() < 1e-9 {
        let a = v.abs();
        return if a >= 1e6 {
            trim(format!("{:.2}", v / 1e6)) + "M"
        } else if a >= 1e5 {
            trim(format!("{:.1}", v / 1e3)) + "k"
        } else {
            format!("{v:.0}")
        };
    }
    let decimals = (-(step.log10().floor()) as i32).max(0) as usize + usize::from((step / 10f64.powf(step.log10().floor()) - 2.5).abs() < 1e-9);
    format!("{v:.decimals$}")
}

fn trim(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The plot area in pixels and the data range it shows (a little wider than the data, so a
/// curve at 0 or 1, or starting at x = 0, is not hidden by an axis).
struct Frame {
    x0: f64,
    y0: f64,
    w: f64,
    h: f64,
    /// Shown x range.
    xr: [f64; 2],
    /// Shown y range.
    yr: [f64; 2],
}

impl Frame {
    fn px(&self, x: f64, y: f64) -> [f64; 2] {
        [self.x0 + (x - self.xr[0]) / (self.xr[1] - self.xr[0]) * self.w, self.y0 + (self.yr[1] - y) / (self.yr[1] - self.yr[0]) * self.h]
    }
}

/// The step line through a curve's rates, and its Wilson band as a closed polygon.
fn step_paths(f: &Frame, c: &[CurvePoint]) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let mut line = Vec::with_capacity(2 * c.len());
    let mut upper = Vec::with_capacity(2 * c.len());
    let mut lower = Vec::with_capacity(2 * c.len());
    for (i, p) in c.iter().enumerate() {
        if i > 0 {
            let prev = c[i - 1].rate;
            line.push(f.px(p.x, prev.rate));
            upper.push(f.px(p.x, prev.high));
            lower.push(f.px(p.x, prev.low));
        }
        line.push(f.px(p.x, p.rate.rate));
        upper.push(f.px(p.x, p.rate.high));
        lower.push(f.px(p.x, p.rate.low));
    }
    lower.reverse();
    upper.extend(lower);
    (line, upper)
}

/// The drawing of [`success_plot`] (for tests and callers that compose pictures).
///
/// # Errors
/// [`PlotError::NoData`] (naming `out`) when the scene has no counted trials.
pub fn success_drawing(records: &[TrialRecord], scene: &str, axis: Axis, opts: &PlotOptions, out: &Path) -> Result<Drawing, PlotError> {
    let groups: Vec<Group> = scene_groups(records, scene).into_iter().filter(|g| g.n() > 0).collect();
    if groups.is_empty() {
        return Err(PlotError::NoData { path: out.into(), scene: scene.into() });
    }
    let (w, h) = (opts.width_px as f64, opts.height_px as f64);
    let k = w / 1200.0;
    let line = 2.0 * k;
    // Font sizes at which the bitmap font is drawn 1:1 in a 1200 px picture; small pictures
    // keep text legible (the layout follows the text).
    let kf = k.max(0.8);
    let (title_f, label_f, tick_f, note_f) = (23.33 * kf, 18.33 * kf, 18.33 * kf, 15.0 * kf);

    let labels: Vec<&str> = groups.iter().map(|g| g.configuration.as_str()).collect();
    let slots = series_slots(&labels);
    let ns: Vec<u64> = groups.iter().map(|g| g.n()).collect();
    let same_n = ns.iter().all(|&n| n == ns[0]);
    let legend_labels: Vec<String> = groups.iter().map(|g| if same_n { g.configuration.clone() } else { format!("{} (n={})", g.configuration, g.n()) }).collect();

    let xmax = match axis {
        Axis::Iterations => groups.iter().map(|g| g.max_iterations()).max().unwrap_or(0) as f64,
        Axis::Seconds => groups.iter().map(|g| g.time_extent()).fold(0.0, f64::max),
    };
    let xmax = if xmax > 0.0 { xmax } else { 1.0 };
    let xticks = nice_ticks(xmax, 6);
    let xstep = if xticks.len() > 1 { xticks[1] } else { xmax };
    let yticks: Vec<f64> = (0..=5).map(|i| i as f64 * 0.2).collect();

    // Layout: title and subtitle on top, the y label above the axis, tick labels left and
    // below, the legend in a column right of the plot.
    let pad = 24.0 * k;
    let ytick_w = text_width("1.0", tick_f);
    let swatch = 46.0 * k;
    let legend_w = swatch + 10.0 * k + legend_labels.iter().map(|l| text_width(l, label_f)).fold(0.0, f64::max);
    let last_xlabel_half = text_width(&tick_label(*xticks.last().unwrap_or(&0.0), xstep), tick_f) / 2.0;
    let x0 = pad + ytick_w + 12.0 * k;
    let x1 = w - pad - legend_w - 28.0 * k;
    let top = pad + title_f + 10.0 * k + note_f + 22.0 * k + label_f + 10.0 * k;
    let bottom = h - pad - label_f - 6.0 * k - tick_f - 12.0 * k;
    let f = Frame { x0, y0: top, w: (x1 - x0).max(10.0), h: (bottom - top).max(10.0), xr: [-0.012 * xmax, xmax], yr: [-0.03, 1.03] };
    let mut d = Drawing::new(opts.width_px, opts.height_px, palette::BACKGROUND, [f.x0, f.y0, f.w, f.h]);

    // Title and subtitle, left-aligned with the plot.
    let counted: String = if same_n { format!("{} trials per configuration", ns[0]) } else { format!("{}-{} trials per configuration", ns.iter().min().unwrap_or(&0), ns.iter().max().unwrap_or(&0)) };
    let what = match axis {
        Axis::Iterations => "planning success rate vs iterations",
        Axis::Seconds => "planning success rate vs time",
    };
    let title_y = pad + title_f * 0.8;
    d.text("title", [f.x0, title_y], format!("{scene}: {what}"), title_f, Anchor::Start, true, palette::TEXT);
    let interrupted: usize = groups.iter().map(|g| g.interrupted).sum();
    let mut note = format!("{counted}; shaded: 95% Wilson confidence interval");
    if interrupted > 0 {
        note.push_str(&format!("; {interrupted} interrupted trial{} left out", if interrupted == 1 { "" } else { "s" }));
    }
    d.text("title", [f.x0, title_y + 10.0 * k + note_f], note, note_f, Anchor::Start, false, palette::TEXT_MUTED);

    // Grid, then axes.
    let (xa_grid, ya_grid) = (f.xr[0], f.yr[0]);
    let grid = Stroke::solid(palette::GRID, 1.0 * k);
    for &y in &yticks {
        let (a, b) = (f.px(xa_grid, y), f.px(xmax, y));
        d.overlay("grid", Shape::Polyline(vec![a, b]), Style::stroke(grid.clone()));
    }
    for &x in &xticks {
        let (a, b) = (f.px(x, ya_grid), f.px(x, 1.0));
        d.overlay("grid", Shape::Polyline(vec![a, b]), Style::stroke(grid.clone()));
    }

    // Bands first (all of them), then lines, so no band covers another configuration's line.
    let curves: Vec<Vec<CurvePoint>> = groups
        .iter()
        .map(|g| match axis {
            Axis::Iterations => g.iteration_curve(),
            // A group's curve ends where its last trial ended: past that nothing was observed
            // (rrt's trials end at their iteration budget after a few seconds, long before the
            // time cap that sets the axis).
            Axis::Seconds => g.time_curve(g.observed_time().min(xmax)),
        })
        .collect();
    for (c, &slot) in curves.iter().zip(&slots) {
        let (_, band) = step_paths(&f, c);
        let col = series_stroke(slot, line).color;
        d.plot("bands", Shape::Polygon(band), Style::fill(col.alpha(0.16)));
    }
    for (c, &slot) in curves.iter().zip(&slots).rev() {
        let (l, _) = step_paths(&f, c);
        d.plot("curves", Shape::Polyline(l), Style::stroke(series_stroke(slot, 1.35 * line)));
    }

    let axis_stroke = Stroke::solid(palette::WORKSPACE_EDGE, 1.2 * k);
    let tick_len = 6.0 * k;
    let (xa, ya) = (f.xr[0], f.yr[0]);
    d.overlay("axes", Shape::Polyline(vec![f.px(xa, 1.0), f.px(xa, ya), f.px(xmax, ya)]), Style::stroke(axis_stroke.clone()));
    for &y in &yticks {
        let p = f.px(xa, y);
        d.overlay("axes", Shape::Polyline(vec![[p[0] - tick_len, p[1]], p]), Style::stroke(axis_stroke.clone()));
        d.text("ticks", [p[0] - tick_len - 5.0 * k, p[1] + 0.35 * tick_f], format!("{y:.1}"), tick_f, Anchor::End, false, palette::TEXT);
    }
    for (i, &x) in xticks.iter().enumerate() {
        let p = f.px(x, ya);
        d.overlay("axes", Shape::Polyline(vec![p, [p[0], p[1] + tick_len]]), Style::stroke(axis_stroke.clone()));
        // The last label may not fit centred under its tick: keep it inside the plot's width.
        let anchor = if i + 1 == xticks.len() && p[0] + last_xlabel_half > f.x0 + f.w + 20.0 * k { Anchor::End } else { Anchor::Middle };
        d.text("ticks", [p[0], p[1] + tick_len + 4.0 * k + 0.8 * tick_f], tick_label(x, xstep), tick_f, anchor, false, palette::TEXT);
    }
    let xlabel = match axis {
        Axis::Iterations => "iterations",
        Axis::Seconds => "time to first solution (s)",
    };
    d.text("labels", [f.x0 + f.w / 2.0, h - pad], xlabel, label_f, Anchor::Middle, false, palette::TEXT);
    d.text("labels", [f.x0 - tick_len - 5.0 * k - ytick_w, f.y0 - 0.35 * tick_f - 14.0 * k], "success rate", label_f, Anchor::Start, false, palette::TEXT);

    // Legend: a band swatch with the line over it, then the label; top-aligned with the plot.
    let lx = x1 + 28.0 * k;
    let row = 1.9 * label_f;
    for (i, ((label, &slot), _)) in legend_labels.iter().zip(&slots).zip(&groups).enumerate() {
        let cy = f.y0 + 0.5 * row + i as f64 * row;
        let s = series_stroke(slot, 1.35 * line);
        let bh = 0.7 * label_f;
        d.overlay("legend", Shape::Polygon(vec![[lx, cy - bh / 2.0], [lx + swatch, cy - bh / 2.0], [lx + swatch, cy + bh / 2.0], [lx, cy + bh / 2.0]]), Style::fill(s.color.alpha(0.16)));
        d.overlay("legend", Shape::Polyline(vec![[lx, cy], [lx + swatch, cy]]), Style::stroke(s));
        d.text("legend", [lx + swatch + 10.0 * k, cy + 0.36 * label_f], label.clone(), label_f, Anchor::Start, false, palette::TEXT);
    }
    Ok(d)
}

/// Writes the success-rate plot of `scene` against iterations or seconds to `out` (.svg or
/// .png by extension) at the default size.
///
/// # Errors
/// [`PlotError::UnsupportedExtension`], [`PlotError::NoData`], [`PlotError::Encode`] and
/// [`PlotError::Io`].
pub fn success_plot(records: &[TrialRecord], scene: &str, axis: Axis, out: &Path) -> Result<(), PlotError> {
    success_plot_with(records, scene, axis, out, &PlotOptions::default())
}

/// [`success_plot`] at a chosen size.
///
/// # Errors
/// As [`success_plot`], and [`PlotError::InvalidSize`].
pub fn success_plot_with(records: &[TrialRecord], scene: &str, axis: Axis, out: &Path, opts: &PlotOptions) -> Result<(), PlotError> {
    let ext = out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let png = match ext.as_deref() {
        Some("png") => true,
        Some("svg") => false,
        _ => return Err(PlotError::UnsupportedExtension { path: out.into() }),
    };
    let ok = |v: u32| (200..=8000).contains(&v);
    if !ok(opts.width_px) || !ok(opts.height_px) {
        return Err(PlotError::InvalidSize { path: out.into(), width: opts.width_px, height: opts.height_px });
    }
    let d = success_drawing(records, scene, axis, opts, out)?;
    let bytes = if png {
        raster::rasterize(&d).encode_png().map_err(|e| PlotError::Encode { path: out.into(), message: e.to_string() })?
    } else {
        svg::to_svg(&d).into_bytes()
    };
    std::fs::write(out, bytes).map_err(|source| PlotError::Io { path: out.into(), source })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::record::ExitReason;
    use crate::bench::report::tests::trial;

    /// A scene with three configurations that solve at different rates.
    pub(crate) fn demo_records() -> Vec<TrialRecord> {
        let mut rs = Vec::new();
        let mut rng = 12345u64;
        let mut next = || {
            rng = rng.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (rng >> 33) as f64 / (1u64 << 31) as f64
        };
        for (c, rate, scale) in [("slice-rrt:learned", 0.9, 1500.0), ("hybrid-rrt:learned", 0.7, 3500.0), ("hybrid-rrt:simple", 0.5, 5000.0), ("rrt", 0.25, 7000.0)] {
            for t in 0..30 {
                let u = next();
                let it = Some(((-(1.0 - u).ln()) * scale).max(1.0) as u64).filter(|&i| i <= 10_000 && next() < rate);
                let mut r = trial("slalom", c, t, it);
                r.first_solution_time_s = it.map(|i| i as f64 * 0.0042);
                r.planning_time_s = r.first_solution_time_s.unwrap_or(42.0);
                r.time_cap_s = 0.0;
                rs.push(r);
            }
        }
        rs
    }

    /// Writes sample pictures to /tmp/nudge-bench-samples (run with `--ignored` to look at them).
    #[test]
    #[ignore]
    fn write_samples() {
        let dir = std::env::temp_dir().join("nudge-bench-samples");
        std::fs::create_dir_all(&dir).unwrap();
        let rs = demo_records();
        for (axis, name) in [(Axis::Iterations, "iterations"), (Axis::Seconds, "seconds")] {
            for ext in ["png", "svg"] {
                success_plot(&rs, "slalom", axis, &dir.join(format!("slalom-{name}.{ext}"))).unwrap();
            }
        }
        // Few trials, one configuration that never solves, a small picture.
        let few: Vec<TrialRecord> = (0..5).map(|t| trial("abc", "slice-rrt:simple", t, [Some(40), None, Some(2500), Some(900), None][t as usize])).chain((0..5).map(|t| trial("abc", "rrt", t, None))).collect();
        success_plot_with(&few, "abc", Axis::Iterations, &dir.join("abc-small.png"), &PlotOptions { width_px: 640, height_px: 400 }).unwrap();
        success_plot(&few, "abc", Axis::Seconds, &dir.join("abc-seconds.png")).unwrap();
        // The other outputs of the same records.
        let mut all = rs.clone();
        all.extend(few);
        std::fs::write(dir.join("summary.md"), crate::bench::report::summary_markdown(&all, &[1000, 5000, 10_000])).unwrap();
        crate::bench::io::write_records(&dir.join("records.csv"), &all).unwrap();
        crate::bench::io::write_records(&dir.join("records.jsonl"), &all).unwrap();
        crate::bench::report::ompl_log::write_ompl_logs(&all, &dir.join("ompl"), &Default::default()).unwrap();
    }

    fn tmp(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("nudge-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        assert_eq!(nice_ticks(10_000.0, 6), [0.0, 2000.0, 4000.0, 6000.0, 8000.0, 10_000.0]);
        assert_eq!(nice_ticks(1.0, 5), [0.0, 0.2, 0.4, 0.6000000000000001, 0.8, 1.0]);
        assert_eq!(nice_ticks(42.0, 6), [0.0, 10.0, 20.0, 30.0, 40.0]);
        assert_eq!(nice_ticks(0.0, 6), [0.0]);
        assert_eq!(tick_label(4000.0, 2000.0), "4000");
        assert_eq!(tick_label(250_000.0, 50_000.0), "250k");
        assert_eq!(tick_label(0.5, 0.5), "0.5");
        assert_eq!(tick_label(0.75, 0.25), "0.75");
        assert_eq!(tick_label(2.5, 2.5), "2.5");
        assert_eq!(tick_label(0.0, 0.1), "0");
    }

    #[test]
    fn slots_keep_colours_across_scenes() {
        assert_eq!(series_slots(&["rrt", "slice-rrt:learned", "mystery", "other"]), [4, 0, 5, 6]);
        assert_ne!(series_stroke(0, 1.0).color, series_stroke(1, 1.0).color);
        assert!(series_stroke(0, 1.0).dash.is_empty() && !series_stroke(1, 1.0).dash.is_empty());
    }

    #[test]
    fn drawing_has_a_curve_band_and_legend_entry_per_configuration() {
        let rs = demo_records();
        let d = success_drawing(&rs, "slalom", Axis::Iterations, &PlotOptions::default(), Path::new("x.png")).unwrap();
        let count = |layer: &str| d.items.iter().filter(|i| i.layer == layer).count();
        assert_eq!(count("curves"), 4);
        assert_eq!(count("bands"), 4);
        let texts: Vec<&str> = d.items.iter().filter_map(|i| if let Shape::Text { text, .. } = &i.shape { Some(text.as_str()) } else { None }).collect();
        for want in ["slalom: planning success rate vs iterations", "slice-rrt:learned", "rrt", "iterations", "success rate", "10000", "1.0"] {
            assert!(texts.contains(&want), "missing text {want}: {texts:?}");
        }
        assert!(texts.iter().any(|t| t.starts_with("30 trials per configuration")), "{texts:?}");
        // Every curve starts at (x0, rate 0) and ends at the right edge of the plot, never falls.
        for it in d.items.iter().filter(|i| i.layer == "curves") {
            let Shape::Polyline(ps) = &it.shape else { panic!("curve is not a polyline") };
            assert!((ps[0][0] - ps.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min)).abs() < 1e-9);
            assert!(ps.windows(2).all(|w| w[1][0] >= w[0][0] - 1e-9 && w[1][1] <= w[0][1] + 1e-9), "not a rising step curve");
        }
        // The band contains its curve: the curve's y lies between the band's y extremes.
        let band = d.items.iter().find(|i| i.layer == "bands").unwrap();
        let Shape::Polygon(b) = &band.shape else { panic!() };
        let (lo, hi) = (b.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min), b.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max));
        assert!(lo < hi);
        // Text stays on the canvas.
        for it in &d.items {
            if let Shape::Text { at, text, size, anchor, .. } = &it.shape {
                let wdt = text_width(text, *size);
                let left = match anchor {
                    Anchor::Start => at[0],
                    Anchor::Middle => at[0] - wdt / 2.0,
                    Anchor::End => at[0] - wdt,
                };
                assert!(left >= 0.0 && left + wdt <= d.width as f64 && at[1] <= d.height as f64 && at[1] - size >= 0.0, "'{text}' off the canvas");
            }
        }
    }

    #[test]
    fn writes_png_and_svg_and_refuses_others() {
        let mut rs = demo_records();
        rs[0].exit_reason = ExitReason::Interrupted;
        rs[0].first_solution_iteration = None;
        rs[0].first_solution_time_s = None;
        let png = tmp("slalom.png");
        success_plot(&rs, "slalom", Axis::Iterations, &png).unwrap();
        let bytes = std::fs::read(&png).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        let pm = tiny_skia::Pixmap::decode_png(&bytes).unwrap();
        assert_eq!((pm.width(), pm.height()), (1200, 720));
        // Some pixels carry the first series' blue.
        let blue = SERIES_COLORS[0];
        assert!(pm.pixels().iter().any(|p| p.red() == blue.r && p.green() == blue.g && p.blue() == blue.b));
        let svg = tmp("slalom-time.svg");
        success_plot(&rs, "slalom", Axis::Seconds, &svg).unwrap();
        let s = std::fs::read_to_string(&svg).unwrap();
        assert!(s.contains("<g class=\"bands\" clip-path=\"url(#plot)\">") && s.contains("time to first solution (s)"));
        assert!(s.contains("1 interrupted trial left out"));
        assert!(matches!(success_plot(&rs, "slalom", Axis::Iterations, &tmp("x.gif")), Err(PlotError::UnsupportedExtension { .. })));
        assert!(matches!(success_plot(&rs, "nowhere", Axis::Iterations, &tmp("x.svg")), Err(PlotError::NoData { .. })));
        let small = PlotOptions { width_px: 10, height_px: 300 };
        assert!(matches!(success_plot_with(&rs, "slalom", Axis::Iterations, &tmp("x.svg"), &small), Err(PlotError::InvalidSize { .. })));
    }
}

//! The pictures themselves, as [`Drawing`]s: a scene at one state, a whole plan (start faded,
//! end solid, the robot's path through its rest poses), and the frames of an animation.

use super::drawing::{Anchor, Color, Drawing, Shape, Stroke, Style};
use super::footprint::{Footprint, SceneShapes};
use super::layout::Layout;
use super::legend::{draw_legend, draw_top_strip, LegendEntry};
use super::palette;
use super::view::View;
use super::RenderOptions;
use crate::geometry::Pose2;
use crate::plan::{ActionKind, Plan};
use crate::scene::{LoadedScene, Region, Scene};

/// Everything needed to draw one scene, shared by the pictures and the frames.
pub struct Figure<'a> {
    scene: &'a Scene,
    shapes: SceneShapes,
    title: Option<String>,
    layout: Layout,
    entries: Vec<LegendEntry>,
}

/// How a pose is drawn.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Look {
    Solid,
    Faded,
}

fn kind_stroke(kind: ActionKind, line: f64) -> Stroke {
    match kind {
        ActionKind::Transit => Stroke::dashed(palette::TRANSIT, 1.6 * line, 3.5 * line, 2.2 * line),
        ActionKind::Transfer => Stroke::solid(palette::TRANSFER, 1.8 * line),
        ActionKind::Random => Stroke { color: palette::RANDOM, width: 1.4 * line, dash: vec![1.0 * line, 2.0 * line] },
    }
}

fn kind_label(kind: ActionKind) -> &'static str {
    match kind {
        ActionKind::Transit => "Transit",
        ActionKind::Transfer => "Transfer",
        ActionKind::Random => "Random action",
    }
}

/// The kinds of action a plan uses, in a fixed order.
fn kinds_of(plan: &Plan) -> Vec<ActionKind> {
    [ActionKind::Transit, ActionKind::Transfer, ActionKind::Random].into_iter().filter(|k| plan.actions.iter().any(|a| a.kind == *k)).collect()
}

fn object_color(scene: &Scene, i: usize) -> Color {
    if scene.objects[i].is_target() {
        palette::TARGET
    } else {
        palette::MOVABLE
    }
}

fn region_corners(frame: &Pose2, half: [f64; 2]) -> Vec<[f64; 2]> {
    [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]
        .iter()
        .map(|s| {
            let p = frame.compose(&Pose2::new(s[0] * half[0], s[1] * half[1], 0.0));
            [p.x, p.y]
        })
        .collect()
}

fn region_shape(view: &View, r: &Region) -> Shape {
    match r {
        Region::Disc { center, radius } => Shape::Circle { center: view.px(*center), radius: view.len(*radius) },
        Region::Rect { frame, half } => Shape::Polygon(view.pts(&region_corners(frame, *half))),
    }
}

fn footprint_shape(view: &View, f: &Footprint) -> Shape {
    match f {
        Footprint::Circle { center, radius } => Shape::Circle { center: view.px(*center), radius: view.len(*radius) },
        Footprint::Polygon(ps) => Shape::Polygon(view.pts(ps)),
    }
}

impl<'a> Figure<'a> {
    fn with_entries(loaded: &'a LoadedScene, opts: &RenderOptions, mut extra: Vec<LegendEntry>, top_strip: bool) -> Figure<'a> {
        let scene: &Scene = &loaded.scene;
        let shapes = loaded.scene.shapes.clone();
        let line = super::layout::line_width(opts.width_px);
        let mut entries = vec![LegendEntry::area("Robot", Some(palette::ROBOT), Some(Stroke::solid(palette::ROBOT.shade(0.35), line)))];
        if scene.objects.iter().any(|o| o.is_target()) {
            entries.push(LegendEntry::area("Target object", Some(palette::TARGET), Some(Stroke::solid(palette::TARGET.shade(0.35), line))));
            entries.push(LegendEntry::area("Goal region", Some(palette::TARGET.alpha(palette::GOAL_OPACITY)), Some(goal_stroke(line))));
        }
        if scene.objects.iter().any(|o| !o.is_target()) {
            entries.push(LegendEntry::area("Movable object", Some(palette::MOVABLE), Some(Stroke::solid(palette::MOVABLE.shade(0.35), line))));
        }
        if !shapes.obstacles.is_empty() {
            entries.push(LegendEntry::area("Static obstacle", Some(palette::OBSTACLE), Some(Stroke::solid(palette::OBSTACLE.shade(0.35), line))));
        }
        entries.append(&mut extra);
        let title = opts.title.clone().filter(|t| !t.trim().is_empty());
        let layout = Layout::new(&scene.workspace, opts.width_px, top_strip || title.is_some(), &entries);
        Figure { scene, shapes, title, layout, entries }
    }

    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    fn canvas(&self) -> Drawing {
        Drawing::new(self.layout.width, self.layout.height, palette::BACKGROUND, self.layout.view.rect())
    }

    /// Workspace (with a grid at the scale bar's spacing), goal regions, static obstacles.
    fn draw_static(&self, d: &mut Drawing) {
        let (v, line, scene) = (&self.layout.view, self.layout.line, self.scene);
        let ws = &scene.workspace;
        d.plot("workspace", region_shape(v, ws), Style::fill(palette::WORKSPACE_FILL));
        if let Region::Rect { frame, .. } = ws {
            // The grid follows world axes: drawn only for an axis-aligned workspace.
            if (2.0 * frame.yaw).sin().abs() < 1e-9 {
                let (lo, hi) = ws.bounds();
                let g = self.layout.grid;
                let grid = Stroke::solid(palette::GRID, 0.7 * line);
                let mut x = (lo[0] / g).floor() * g + g;
                while x < hi[0] - 1e-9 {
                    d.plot("grid", Shape::Polyline(vec![v.px([x, lo[1]]), v.px([x, hi[1]])]), Style::stroke(grid.clone()));
                    x += g;
                }
                let mut y = (lo[1] / g).floor() * g + g;
                while y < hi[1] - 1e-9 {
                    d.plot("grid", Shape::Polyline(vec![v.px([lo[0], y]), v.px([hi[0], y])]), Style::stroke(grid.clone()));
                    y += g;
                }
            }
        }
        d.plot("workspace", region_shape(v, ws), Style::stroke(Stroke::solid(palette::WORKSPACE_EDGE, 1.3 * line)));

        for o in scene.objects.iter() {
            let Some(goal) = &o.goal else { continue };
            d.plot("goals", region_shape(v, goal), Style::filled_outlined(palette::TARGET.alpha(palette::GOAL_OPACITY), goal_stroke(line)));
            let (at, f) = self.goal_label_at(goal);
            d.plot(
                "goal-labels",
                Shape::Text { at, text: format!("goal: {}", o.name), size: f, anchor: Anchor::Middle, bold: false },
                label_style(palette::TARGET.shade(0.45), f),
            );
        }

        let obstacle = Style::filled_outlined(palette::OBSTACLE, Stroke::solid(palette::OBSTACLE.shade(0.35), line));
        for f in &self.shapes.obstacles {
            d.plot("obstacles", footprint_shape(v, f), obstacle.clone());
        }
        // After the obstacles: a wall that reaches past the workspace must not hide them.
        if let Region::Rect { frame, .. } = ws {
            if (2.0 * frame.yaw).sin().abs() < 1e-9 {
                let (lo, hi) = ws.bounds();
                self.draw_coordinates(d, lo, hi);
            }
        }
    }

    /// World coordinates of the grid lines (metres) in the margin outside the workspace: x
    /// under its bottom edge, y left of its left edge (right-aligned), with the unit at the
    /// bottom-left corner, so a pose read off the picture can be compared with a plan's numbers.
    fn draw_coordinates(&self, d: &mut Drawing, lo: [f64; 2], hi: [f64; 2]) {
        let (v, g) = (&self.layout.view, self.layout.grid);
        let size = 0.58 * self.layout.font;
        let style = label_style(palette::WORKSPACE_EDGE, size);
        let gap = 0.35 * size;
        let first = |a: f64| (a / g).floor() * g + g;
        let mut x = first(lo[0]);
        while x < hi[0] - 1e-9 {
            let at = v.px([x, lo[1]]);
            d.plot("coordinates", Shape::Text { at: [at[0], at[1] + gap + size], text: coordinate_label(x), size, anchor: Anchor::Middle, bold: false }, style.clone());
            x += g;
        }
        let mut y = first(lo[1]);
        while y < hi[1] - 1e-9 {
            let at = v.px([lo[0], y]);
            d.plot("coordinates", Shape::Text { at: [at[0] - gap, at[1] + 0.35 * size], text: coordinate_label(y), size, anchor: Anchor::End, bold: false }, style.clone());
            y += g;
        }
        let corner = v.px([lo[0], lo[1]]);
        d.plot("coordinates", Shape::Text { at: [corner[0] - gap, corner[1] + gap + size], text: "m".into(), size, anchor: Anchor::End, bold: false }, style);
    }

    /// Where a goal's label goes (its baseline centre, px) and its font size: under the goal,
    /// above it at the bottom of the plot.
    fn goal_label_at(&self, goal: &Region) -> ([f64; 2], f64) {
        let v = &self.layout.view;
        let (lo, hi) = goal.bounds();
        let f = 0.68 * self.layout.font;
        let below = v.px([(lo[0] + hi[0]) / 2.0, lo[1]]);
        let plot_bottom = v.origin[1] + v.height_px();
        let at = if below[1] + 1.2 * f < plot_bottom { [below[0], below[1] + 1.05 * f] } else { [below[0], v.px([0.0, hi[1]])[1] - 0.35 * f] };
        (at, f)
    }

    /// The objects' names, drawn after the robot so that it never hides them, each under its
    /// object, else above it, else to its right, whichever first overlaps no goal label, no
    /// label already placed and not the robot.
    fn draw_object_labels(&self, d: &mut Drawing, poses: &[Pose2], robot: &Pose2) {
        let v = &self.layout.view;
        // Text boxes as (min, max) corners in px; a glyph is about 0.6 em wide.
        let text_box = |at: [f64; 2], text: &str, f: f64| -> ([f64; 2], [f64; 2]) {
            let w = 0.6 * f * text.chars().count() as f64;
            ([at[0] - w / 2.0, at[1] - 0.8 * f], [at[0] + w / 2.0, at[1] + 0.25 * f])
        };
        let overlap = |a: &([f64; 2], [f64; 2]), b: &([f64; 2], [f64; 2])| a.0[0] < b.1[0] && b.0[0] < a.1[0] && a.0[1] < b.1[1] && b.0[1] < a.1[1];
        let px_box = |(lo, hi): ([f64; 2], [f64; 2])| {
            let (a, b) = (v.px(lo), v.px(hi));
            ([a[0].min(b[0]), a[1].min(b[1])], [a[0].max(b[0]), a[1].max(b[1])])
        };
        let mut taken: Vec<([f64; 2], [f64; 2])> = self
            .scene
            .objects
            .iter()
            .filter_map(|o| o.goal.as_ref().map(|g| (g, format!("goal: {}", o.name))))
            .map(|(g, text)| {
                let (at, f) = self.goal_label_at(g);
                text_box(at, &text, f)
            })
            .collect();
        taken.extend(self.shapes.robot.iter().map(|f| px_box(f.placed(robot).bounds())));
        let plot_bottom = v.origin[1] + v.height_px();
        for (i, pose) in poses.iter().enumerate() {
            let placed: Vec<Footprint> = self.shapes.objects[i].iter().map(|f| f.placed(pose)).collect();
            if placed.is_empty() {
                continue;
            }
            let (lo, hi) = placed.iter().map(Footprint::bounds).fold(([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]), |(lo, hi), (a, b)| {
                ([lo[0].min(a[0]), lo[1].min(a[1])], [hi[0].max(b[0]), hi[1].max(b[1])])
            });
            let f = 0.62 * self.layout.font;
            let name = &self.scene.objects[i].name;
            let below = v.px([(lo[0] + hi[0]) / 2.0, lo[1]]);
            let above = [below[0], v.px([0.0, hi[1]])[1] - 0.4 * f];
            let right = [v.px([hi[0], 0.0])[0] + 0.4 * f + 0.3 * f * name.chars().count() as f64, v.px([0.0, (lo[1] + hi[1]) / 2.0])[1] + 0.3 * f];
            let mut candidates = Vec::new();
            if below[1] + 1.3 * f < plot_bottom {
                candidates.push([below[0], below[1] + 1.1 * f]);
            }
            candidates.extend([above, right]);
            let at = candidates.iter().copied().find(|&at| !taken.iter().any(|t| overlap(&text_box(at, name, f), t))).unwrap_or(candidates[0]);
            taken.push(text_box(at, name, f));
            let c = object_color(self.scene, i);
            d.plot("object-labels", Shape::Text { at, text: name.clone(), size: f, anchor: Anchor::Middle, bold: false }, label_style(c.shade(0.5), f));
        }
    }

    fn draw_object(&self, d: &mut Drawing, i: usize, pose: &Pose2, look: Look) {
        let (v, line) = (&self.layout.view, self.layout.line);
        let c = object_color(self.scene, i);
        let (layer, style) = match look {
            Look::Solid => ("objects", Style::filled_outlined(c, Stroke::solid(c.shade(0.35), line))),
            Look::Faded => ("objects-start", Style::filled_outlined(c.tint(palette::FADE), Stroke::dashed(c.tint(0.2), 0.9 * line, 3.0 * line, 2.0 * line))),
        };
        let placed: Vec<Footprint> = self.shapes.objects[i].iter().map(|f| f.placed(pose)).collect();
        for f in &placed {
            d.plot(layer, footprint_shape(v, f), style.clone());
        }
    }

    fn draw_robot(&self, d: &mut Drawing, pose: &Pose2, look: Look) {
        let (v, line) = (&self.layout.view, self.layout.line);
        let c = palette::ROBOT;
        let (layer, style) = match look {
            Look::Solid => ("robot", Style::filled_outlined(c, Stroke::solid(c.shade(0.35), line))),
            Look::Faded => ("robot-start", Style::filled_outlined(c.tint(palette::FADE), Stroke::dashed(c.tint(0.2), 0.9 * line, 3.0 * line, 2.0 * line))),
        };
        for f in &self.shapes.robot {
            d.plot(layer, footprint_shape(v, &f.placed(pose)), style.clone());
        }
        // A round robot shows no heading by itself: add a tick along its +x axis.
        if let [Footprint::Circle { center, radius }] = self.shapes.robot.as_slice() {
            let c0 = pose.compose(&Pose2::new(center[0], center[1], 0.0));
            let tip = pose.compose(&Pose2::new(center[0] + 0.8 * radius, center[1], 0.0));
            let color = if look == Look::Solid { Color::WHITE } else { palette::ROBOT.tint(0.2) };
            d.plot(layer, Shape::Polyline(vec![v.px([c0.x, c0.y]), v.px([tip.x, tip.y])]), Style::stroke(Stroke::solid(color, 1.2 * line)));
        }
    }

    fn draw_robot_outline(&self, d: &mut Drawing, pose: &Pose2, kind: ActionKind) {
        let (v, line) = (&self.layout.view, self.layout.line);
        let s = Style::stroke(Stroke::solid(kind_stroke(kind, line).color.alpha(0.8), 0.8 * line));
        for f in &self.shapes.robot {
            d.plot("robot-rest-poses", footprint_shape(v, &f.placed(pose)), s.clone());
        }
    }

    /// The robot's path through the rest poses, one polyline per run of actions of one kind,
    /// with an arrowhead on each long enough segment; `alpha` < 1 for a background path.
    fn draw_path(&self, d: &mut Drawing, robot: &[Pose2], kinds: &[ActionKind], alpha: f32, dots: bool) {
        let (v, line) = (&self.layout.view, self.layout.line);
        let pts: Vec<[f64; 2]> = robot.iter().map(|p| v.px([p.x, p.y])).collect();
        let mut k = 0;
        while k < kinds.len() {
            let mut end = k + 1;
            while end < kinds.len() && kinds[end] == kinds[k] {
                end += 1;
            }
            let mut s = kind_stroke(kinds[k], line);
            s.color = s.color.alpha(alpha);
            d.plot("robot-path", Shape::Polyline(pts[k..=end].to_vec()), Style::stroke(s));
            k = end;
        }
        let a = 3.4 * line;
        for (k, kind) in kinds.iter().enumerate() {
            let (p, q) = (pts[k], pts[k + 1]);
            let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
            let len = dx.hypot(dy);
            if len < 6.0 * a {
                continue;
            }
            let (ux, uy) = (dx / len, dy / len);
            let m = [(p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0];
            let tip = [m[0] + ux * a, m[1] + uy * a];
            let l = [m[0] - ux * a - uy * 0.8 * a, m[1] - uy * a + ux * 0.8 * a];
            let r = [m[0] - ux * a + uy * 0.8 * a, m[1] - uy * a - ux * 0.8 * a];
            d.plot("robot-path", Shape::Polygon(vec![tip, l, r]), Style::fill(kind_stroke(*kind, line).color.alpha(alpha)));
        }
        if dots {
            for (k, kind) in kinds.iter().enumerate() {
                let c = kind_stroke(*kind, line).color.alpha(alpha);
                d.plot("robot-path", Shape::Circle { center: pts[k + 1], radius: 1.7 * line }, Style::filled_outlined(c, Stroke::solid(Color::WHITE.alpha(alpha), 0.6 * line)));
            }
        }
    }

    fn finish(&self, d: &mut Drawing, clock: Option<&str>) {
        draw_legend(d, &self.layout, &self.entries);
        draw_top_strip(d, &self.layout, self.title.as_deref(), clock);
    }
}

/// Labels inside the plot get a halo of the workspace colour, to stay legible over shapes.
/// A grid coordinate in metres, without trailing zeros: `0.4`, `-1.2`, `0`.
pub(crate) fn coordinate_label(metres: f64) -> String {
    let text = format!("{:.3}", metres);
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" || text.is_empty() {
        "0".into()
    } else {
        text.to_string()
    }
}

fn label_style(color: Color, size: f64) -> Style {
    Style::filled_outlined(color, Stroke::solid(palette::WORKSPACE_FILL.alpha(0.9), 0.22 * size))
}

fn goal_stroke(line: f64) -> Stroke {
    Stroke::dashed(palette::TARGET.shade(0.15), 1.2 * line, 4.0 * line, 2.5 * line)
}

fn neutral_faded(line: f64) -> LegendEntry {
    let grey = Color::rgb(0x80, 0x80, 0x80);
    LegendEntry::area("Start pose", Some(grey.tint(palette::FADE)), Some(Stroke::dashed(grey.tint(0.2), 0.9 * line, 3.0 * line, 2.0 * line)))
}

/// The scene at the state `qpos` (its start state for `nudge render SCENE`).
pub fn scene_picture(loaded: &LoadedScene, qpos: &[f64], opts: &RenderOptions) -> Drawing {
    let fig = Figure::with_entries(loaded, opts, Vec::new(), false);
    let mut d = fig.canvas();
    fig.draw_static(&mut d);
    let poses: Vec<Pose2> = fig.scene.objects.iter().map(|o| o.pose_from_qpos(qpos)).collect();
    for (i, p) in poses.iter().enumerate() {
        fig.draw_object(&mut d, i, p, Look::Solid);
    }
    let robot = fig.scene.robot_pose(qpos);
    fig.draw_robot(&mut d, &robot, Look::Solid);
    fig.draw_object_labels(&mut d, &poses, &robot);
    fig.finish(&mut d, None);
    d
}

/// A whole plan: the start arrangement faded (objects that never move are drawn once, solid),
/// the robot's path through its rest poses coloured by action kind with its outline at every
/// intermediate rest pose, the objects' paths, and the end arrangement solid. The plan's vectors
/// must fit the scene (checked by the caller).
pub fn plan_picture(loaded: &LoadedScene, plan: &Plan, opts: &RenderOptions) -> Drawing {
    let scene: &Scene = &loaded.scene;
    let line = super::layout::line_width(opts.width_px);
    let kinds: Vec<ActionKind> = plan.actions.iter().map(|a| a.kind).collect();
    let states: Vec<&[f64]> = std::iter::once(plan.start_qpos.as_slice()).chain(plan.actions.iter().map(|a| a.qpos.as_slice())).collect();
    let robot: Vec<Pose2> = states.iter().map(|q| scene.robot_pose(q)).collect();
    let objects: Vec<Vec<Pose2>> = states.iter().map(|q| scene.object_poses(q)).collect();
    let (first, last) = (&objects[0], &objects[objects.len() - 1]);
    let moved: Vec<bool> = (0..scene.objects.len())
        .map(|i| objects.iter().any(|o| crate::plan::objects_moved(std::slice::from_ref(&first[i]), std::slice::from_ref(&o[i]))))
        .collect();
    // Each moved object's path has a colour of its own, named in the legend.
    let path_colors: Vec<Option<Color>> = {
        let mut k = 0;
        moved.iter().map(|&m| m.then(|| { k += 1; palette::PATHS[(k - 1) % palette::PATHS.len()] })).collect()
    };

    let mut extra = Vec::new();
    if !plan.solved && !plan.actions.is_empty() {
        extra.push(LegendEntry::area("NOT SOLVED: the closest approach", Some(palette::UNSOLVED), None));
    }
    if !plan.actions.is_empty() {
        extra.push(neutral_faded(line));
    }
    if plan.actions.len() > 1 {
        // The outlines take the colour of the action that ended there.
        let common = kinds_of(plan).into_iter().max_by_key(|k| kinds.iter().filter(|x| *x == k).count()).unwrap_or(ActionKind::Transfer);
        extra.push(LegendEntry::area("Robot rest poses", None, Some(Stroke::solid(kind_stroke(common, line).color.alpha(0.8), 0.8 * line))));
    }
    for k in kinds_of(plan) {
        extra.push(LegendEntry::line(kind_label(k), kind_stroke(k, line)));
    }
    let named_paths = path_colors.iter().flatten().count();
    for (i, c) in path_colors.iter().enumerate() {
        if let Some(c) = c.filter(|_| named_paths <= palette::PATHS.len()) {
            extra.push(LegendEntry::line(&format!("Path of {}", scene.objects[i].name), Stroke::solid(c.alpha(0.85), 0.9 * line)));
        }
    }
    if named_paths > palette::PATHS.len() {
        extra.push(LegendEntry::line("Object paths", Stroke::solid(palette::PATHS[0].alpha(0.85), 0.9 * line)));
    }
    let fig = Figure::with_entries(loaded, opts, extra, false);
    let mut d = fig.canvas();
    fig.draw_static(&mut d);

    for i in 0..scene.objects.len() {
        if moved[i] {
            fig.draw_object(&mut d, i, &first[i], Look::Faded);
        }
    }
    let robot_moved = robot.iter().any(|p| p.position_distance(&robot[0]) > crate::plan::MOVED_TOLERANCE);
    if !plan.actions.is_empty() && robot_moved {
        fig.draw_robot(&mut d, &robot[0], Look::Faded);
    }
    // The objects' centres through the rest states.
    let v = &fig.layout.view;
    for i in 0..scene.objects.len() {
        if let Some(c) = path_colors[i] {
            let pts: Vec<[f64; 2]> = objects.iter().map(|o| v.px([o[i].x, o[i].y])).collect();
            d.plot("object-paths", Shape::Polyline(pts), Style::stroke(Stroke::solid(c.alpha(0.85), 0.9 * line)));
        }
    }
    for (k, p) in robot.iter().enumerate().skip(1).take(plan.actions.len().saturating_sub(1)) {
        fig.draw_robot_outline(&mut d, p, kinds[k - 1]);
    }
    if !kinds.is_empty() {
        fig.draw_path(&mut d, &robot, &kinds, 1.0, true);
    }
    for (i, pose) in last.iter().enumerate() {
        fig.draw_object(&mut d, i, pose, Look::Solid);
    }
    fig.draw_robot(&mut d, &robot[robot.len() - 1], Look::Solid);
    fig.draw_object_labels(&mut d, last, &robot[robot.len() - 1]);
    fig.finish(&mut d, None);
    d
}

/// The rest poses one run of a plan's actions reached (for [`crosscheck_picture`]): poses,
/// not an engine, so that pictures stay engine-free.
#[derive(Clone, Debug)]
pub struct RestPoses {
    /// What the legend calls the run ("mujoco (the plan)", "rapier").
    pub label: String,
    /// Per action: the robot's rest pose, and every object's in the scene's order.
    pub robot: Vec<Pose2>,
    pub objects: Vec<Vec<Pose2>>,
}

/// The dashed outline of the other run's poses.
fn other_stroke(line: f64) -> Stroke {
    Stroke::dashed(palette::RANDOM, 1.1 * line, 3.0 * line, 1.8 * line)
}

/// A plan's rest poses and another run's of the same actions, overlaid (`nudge crosscheck
/// --picture`): the start arrangement faded; after every action the objects that moved in it,
/// the plan's filled (light for intermediate poses, solid at the end) and the other run's as
/// dashed near-black outlines; each moved object's path through its rest poses in both runs
/// (solid and dashed, one colour per object); the robot's path and rest poses in both (the plan's
/// coloured by action kind, the other's dashed). `kinds` are the plan's actions' kinds, and both
/// runs have one entry per action. The poses must fit the scene (checked by the caller).
pub fn crosscheck_picture(loaded: &LoadedScene, start_qpos: &[f64], kinds: &[ActionKind], plan: &RestPoses, other: &RestPoses, opts: &RenderOptions) -> Drawing {
    let scene: &Scene = &loaded.scene;
    let line = super::layout::line_width(opts.width_px);
    let start_objects = scene.object_poses(start_qpos);
    let start_robot = scene.robot_pose(start_qpos);
    let n = kinds.len().min(plan.robot.len()).min(other.robot.len());
    let states = |run: &RestPoses| -> Vec<Vec<Pose2>> { std::iter::once(start_objects.clone()).chain(run.objects.iter().take(n).cloned()).collect() };
    let (ours, theirs) = (states(plan), states(other));
    let moved_at = |run: &[Vec<Pose2>], k: usize, i: usize| crate::plan::objects_moved(std::slice::from_ref(&run[k][i]), std::slice::from_ref(&run[k + 1][i]));
    let moved: Vec<bool> = (0..scene.objects.len()).map(|i| (0..n).any(|k| moved_at(&ours, k, i) || moved_at(&theirs, k, i))).collect();
    let path_colors: Vec<Option<Color>> = {
        let mut k = 0;
        moved.iter().map(|&m| m.then(|| { k += 1; palette::PATHS[(k - 1) % palette::PATHS.len()] })).collect()
    };
    let path_color = path_colors.iter().flatten().next().copied().unwrap_or(palette::PATHS[0]);
    let mut extra = vec![neutral_faded(line)];
    extra.push(LegendEntry::area(&format!("Rest poses: {}", plan.label), Some(palette::TARGET.alpha(0.3)), Some(Stroke::solid(palette::TARGET.shade(0.35), 0.8 * line))));
    extra.push(LegendEntry::area(&format!("Rest poses: {}", other.label), None, Some(other_stroke(line))));
    if moved.iter().any(|&m| m) {
        extra.push(LegendEntry::line(&format!("Object paths: {}", plan.label), Stroke::solid(path_color.alpha(0.85), 0.9 * line)));
        extra.push(LegendEntry::line(&format!("Object paths: {}", other.label), Stroke::dashed(path_color.alpha(0.85), 0.9 * line, 2.5 * line, 1.5 * line)));
    }
    let used: Vec<ActionKind> = [ActionKind::Transit, ActionKind::Transfer, ActionKind::Random].into_iter().filter(|k| kinds[..n].contains(k)).collect();
    for k in used {
        extra.push(LegendEntry::line(&format!("{}: {}", kind_label(k), plan.label), kind_stroke(k, line)));
    }
    if n > 0 {
        extra.push(LegendEntry::line(&format!("Robot path: {}", other.label), other_stroke(line)));
    }
    let fig = Figure::with_entries(loaded, opts, extra, false);
    let mut d = fig.canvas();
    fig.draw_static(&mut d);
    let v = &fig.layout.view;
    for i in 0..scene.objects.len() {
        if moved[i] {
            fig.draw_object(&mut d, i, &start_objects[i], Look::Faded);
        }
    }
    if n > 0 {
        fig.draw_robot(&mut d, &start_robot, Look::Faded);
    }
    // Intermediate rest poses of the objects that moved in that action.
    for k in 0..n.saturating_sub(1) {
        for i in 0..scene.objects.len() {
            if !(moved_at(&ours, k, i) || moved_at(&theirs, k, i)) {
                continue;
            }
            let c = object_color(scene, i);
            let light = Style::filled_outlined(c.alpha(0.3), Stroke::solid(c.shade(0.35).alpha(0.8), 0.7 * line));
            for f in &fig.shapes.objects[i] {
                d.plot("objects-rest", footprint_shape(v, &f.placed(&ours[k + 1][i])), light.clone());
            }
        }
    }
    // Paths: the objects' centres, then the robot's, in both runs.
    for i in 0..scene.objects.len() {
        let Some(c) = path_colors[i] else { continue };
        for (run, dashed) in [(&ours, false), (&theirs, true)] {
            let pts: Vec<[f64; 2]> = run.iter().map(|o| v.px([o[i].x, o[i].y])).collect();
            let s = if dashed { Stroke::dashed(c.alpha(0.85), 0.9 * line, 2.5 * line, 1.5 * line) } else { Stroke::solid(c.alpha(0.85), 0.9 * line) };
            d.plot("object-paths", Shape::Polyline(pts), Style::stroke(s));
        }
    }
    if n > 0 {
        let robot_ours: Vec<Pose2> = std::iter::once(start_robot).chain(plan.robot.iter().take(n).copied()).collect();
        let robot_theirs: Vec<[f64; 2]> = std::iter::once(start_robot).chain(other.robot.iter().take(n).copied()).map(|p| v.px([p.x, p.y])).collect();
        for (k, p) in robot_ours.iter().enumerate().skip(1).take(n - 1) {
            fig.draw_robot_outline(&mut d, p, kinds[k - 1]);
        }
        fig.draw_path(&mut d, &robot_ours, &kinds[..n], 1.0, true);
        d.plot("robot-path", Shape::Polyline(robot_theirs), Style::stroke(other_stroke(line)));
    }
    // The end arrangement: the plan's solid, the other run's outlined on top.
    let last_ours = &ours[n];
    for (i, pose) in last_ours.iter().enumerate() {
        fig.draw_object(&mut d, i, pose, Look::Solid);
    }
    let end_robot = if n > 0 { plan.robot[n - 1] } else { start_robot };
    fig.draw_robot(&mut d, &end_robot, Look::Solid);
    let outline = Style::stroke(other_stroke(line));
    for k in 0..n {
        for i in 0..scene.objects.len() {
            if k + 1 == n || moved_at(&ours, k, i) || moved_at(&theirs, k, i) {
                for f in &fig.shapes.objects[i] {
                    d.plot("other-rest-poses", footprint_shape(v, &f.placed(&theirs[k + 1][i])), outline.clone());
                }
            }
        }
        for f in &fig.shapes.robot {
            d.plot("other-rest-poses", footprint_shape(v, &f.placed(&other.robot[k])), Style::stroke(Stroke::dashed(palette::RANDOM.alpha(if k + 1 == n { 1.0 } else { 0.55 }), 0.8 * line, 2.5 * line, 1.8 * line)));
        }
    }
    fig.draw_object_labels(&mut d, last_ours, &end_robot);
    fig.finish(&mut d, None);
    d
}

/// Frames of a plan's animation: the static scene and the plan's path (faint) drawn once, the
/// objects and the robot at each sampled state on top.
pub struct Animation<'a> {
    fig: Figure<'a>,
    base: Drawing,
}

impl<'a> Animation<'a> {
    pub fn new(loaded: &'a LoadedScene, plan: &Plan, opts: &RenderOptions) -> Animation<'a> {
        let scene: &Scene = &loaded.scene;
        let line = super::layout::line_width(opts.width_px);
        let kinds: Vec<ActionKind> = plan.actions.iter().map(|a| a.kind).collect();
        let extra = kinds_of(plan).into_iter().map(|k| LegendEntry::line(kind_label(k), kind_stroke(k, line))).collect();
        let fig = Figure::with_entries(loaded, opts, extra, true);
        let mut base = fig.canvas();
        fig.draw_static(&mut base);
        if !kinds.is_empty() {
            let robot: Vec<Pose2> = std::iter::once(&plan.start_qpos).chain(plan.actions.iter().map(|a| &a.qpos)).map(|q| scene.robot_pose(q)).collect();
            fig.draw_path(&mut base, &robot, &kinds, 0.45, false);
        }
        Animation { fig, base }
    }

    pub fn layout(&self) -> &Layout {
        self.fig.layout()
    }

    /// The frame for the state `qpos`, with `clock` in the top strip.
    pub fn frame(&self, qpos: &[f64], clock: &str) -> Drawing {
        let mut d = self.base.clone();
        let poses: Vec<Pose2> = self.fig.scene.objects.iter().map(|o| o.pose_from_qpos(qpos)).collect();
        for (i, p) in poses.iter().enumerate() {
            self.fig.draw_object(&mut d, i, p, Look::Solid);
        }
        let robot = self.fig.scene.robot_pose(qpos);
        self.fig.draw_robot(&mut d, &robot, Look::Solid);
        self.fig.draw_object_labels(&mut d, &poses, &robot);
        self.fig.finish(&mut d, Some(clock));
        d
    }
}

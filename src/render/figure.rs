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
            let (lo, hi) = goal.bounds();
            let f = 0.68 * self.layout.font;
            let below = v.px([(lo[0] + hi[0]) / 2.0, lo[1]]);
            let plot_bottom = v.origin[1] + v.height_px();
            let at = if below[1] + 1.2 * f < plot_bottom { [below[0], below[1] + 1.05 * f] } else { [below[0], v.px([0.0, hi[1]])[1] - 0.35 * f] };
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
        if look == Look::Solid && !placed.is_empty() {
            // The name under the object (above it at the bottom of the plot).
            let (lo, hi) = placed.iter().map(Footprint::bounds).fold(([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]), |(lo, hi), (a, b)| {
                ([lo[0].min(a[0]), lo[1].min(a[1])], [hi[0].max(b[0]), hi[1].max(b[1])])
            });
            let f = 0.62 * self.layout.font;
            let below = v.px([(lo[0] + hi[0]) / 2.0, lo[1]]);
            let plot_bottom = v.origin[1] + v.height_px();
            let at = if below[1] + 1.3 * f < plot_bottom { [below[0], below[1] + 1.1 * f] } else { [below[0], v.px([0.0, hi[1]])[1] - 0.4 * f] };
            let name = &self.scene.objects[i].name;
            d.plot("object-labels", Shape::Text { at, text: name.clone(), size: f, anchor: Anchor::Middle, bold: false }, label_style(c.shade(0.5), f));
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
    for (i, o) in fig.scene.objects.iter().enumerate() {
        fig.draw_object(&mut d, i, &o.pose_from_qpos(qpos), Look::Solid);
    }
    fig.draw_robot(&mut d, &fig.scene.robot_pose(qpos), Look::Solid);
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
    let mut extra = Vec::new();
    if !plan.actions.is_empty() {
        extra.push(neutral_faded(line));
    }
    if plan.actions.len() > 1 {
        extra.push(LegendEntry::area("Rest poses", None, Some(Stroke::solid(palette::TEXT_MUTED, 0.8 * line))));
    }
    for k in kinds_of(plan) {
        extra.push(LegendEntry::line(kind_label(k), kind_stroke(k, line)));
    }
    let fig = Figure::with_entries(loaded, opts, extra, false);
    let mut d = fig.canvas();
    fig.draw_static(&mut d);

    let states: Vec<&[f64]> = std::iter::once(plan.start_qpos.as_slice()).chain(plan.actions.iter().map(|a| a.qpos.as_slice())).collect();
    let robot: Vec<Pose2> = states.iter().map(|q| scene.robot_pose(q)).collect();
    let objects: Vec<Vec<Pose2>> = states.iter().map(|q| scene.object_poses(q)).collect();
    let (first, last) = (&objects[0], &objects[objects.len() - 1]);
    let moved: Vec<bool> = (0..scene.objects.len())
        .map(|i| objects.iter().any(|o| crate::plan::objects_moved(std::slice::from_ref(&first[i]), std::slice::from_ref(&o[i]))))
        .collect();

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
        if moved[i] {
            let pts: Vec<[f64; 2]> = objects.iter().map(|o| v.px([o[i].x, o[i].y])).collect();
            let c = object_color(scene, i).shade(0.25);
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
        for (i, o) in self.fig.scene.objects.iter().enumerate() {
            self.fig.draw_object(&mut d, i, &o.pose_from_qpos(qpos), Look::Solid);
        }
        self.fig.draw_robot(&mut d, &self.fig.scene.robot_pose(qpos), Look::Solid);
        self.fig.finish(&mut d, Some(clock));
        d
    }
}

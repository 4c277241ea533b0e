//! The carry shortcutter: re-synthesises the whole plan as trap-and-carry moves along the
//! object paths of the solution the search found.
//!
//! A search's solution gets each object where it has to go, but by many short, hedged pushes
//! with the robot turning between them. Its object paths are still worth having: they find
//! the way round the obstacles. This shortcutter keeps them and replaces the robot's part:
//! 1. The plan is split into *episodes*: runs of actions in which one object is the one that
//!    moves most (robot-only actions in between belong to the run). Episodes whose object moves
//!    less than `shortcut_tolerance` in all are dropped.
//! 2. For each episode, the generator (and, when its state does not work, the simple geometric
//!    one) is asked for a manipulation state that pushes the
//!    object towards the episode's last waypoint (the goal's centre for a target's last
//!    episode), and the robot steers there by a route that touches no object on the way
//!    (straight, or through a stand-off pose behind the grasp and at most one via pose).
//! 3. The robot then carries the object from waypoint to waypoint (its poses after each action
//!    of the run that moved it), furthest reachable first, by straight robot-only lines that
//!    keep the object's place relative to the robot, at the robot's yaw or turned to face the
//!    way the object goes. A line counts when the object ends within `shortcut_tolerance` of
//!    the waypoint. When no waypoint ahead is reachable (a corner the grasp cannot take), the
//!    robot grasps anew for the waypoints ahead, a few times at most.
//!
//! The episodes are carried one object at a time first (each object along all its waypoints,
//! in the order of the objects' last episodes, so a plan that moves objects back and forth
//! becomes one carry per object); if that fails, episode by episode as the plan has them.
//! Before any of these, where a movable obstacle lies across a target's straight way to its
//! goal, the target is carried through it off centre (either end first), so that the obstacle
//! swings aside as the target passes, and failing that the obstacle is carried off the way
//! first (see [`through_obstacles_off_centre`] and [`obstacles_off_the_way`]). After the
//! search's own paths, where walls or other objects stand in a target's straight way, each
//! target goes by a route of its own round them ([`routed_to_goals`]): where the search pushed
//! two objects as a stack, neither has a path of its own to follow.
//!
//! The new plan replaces the old one only when every target ends in its goal and it is an
//! improvement ([`super::is_improvement`]). A robot that cannot carry (a disk pushing a box)
//! simply never gets there, and the plan stays as it was.

use super::object_route::{object_route, straight_hits_obstacle};
use super::{correct_line, furthest_first, is_improvement, line_is_clear, line_is_free, steer_line, transit, Budget, Touch};
use crate::geometry::Pose2;
use crate::physics::{Contact, RestState};
use crate::planner::context::Search;
use crate::planner::tree::EdgeStep;

/// An object counts as moved by an action when it moved more than this (m).
const MOVED: f64 = 0.005;
/// The most actions one straight carry line may take.
const MOST_PER_LINE: usize = 8;
/// The most actions one straight line of a transit may take: a way back across the table, to
/// the next object, can be 3 m long.
const MOST_PER_TRANSIT_LINE: usize = 16;

/// A run of the plan in which object `object` is the one that moves.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Episode {
    pub object: usize,
    /// The object's positions after each action of the run that moved it, in order.
    pub waypoints: Vec<[f64; 2]>,
}

/// Splits a plan into episodes (see the module doc).
pub(crate) fn episodes(start: &RestState, actions: &[EdgeStep], min_travel: f64) -> Vec<Episode> {
    let mut out: Vec<Episode> = Vec::new();
    let mut before = start;
    for a in actions {
        let mover = before.objects.iter().zip(&a.end.objects).map(|(p, q)| p.position_distance(q)).enumerate().filter(|&(_, d)| d > MOVED).fold(None, |best: Option<(usize, f64)>, (i, d)| if best.map_or(true, |b| d > b.1) { Some((i, d)) } else { best });
        if let Some((t, _)) = mover {
            let p = a.end.objects[t];
            match out.last_mut() {
                Some(e) if e.object == t => e.waypoints.push([p.x, p.y]),
                _ => out.push(Episode { object: t, waypoints: vec![[p.x, p.y]] }),
            }
        }
        before = &a.end;
    }
    // Incidental nudges are not worth reproducing; dropping them may join two runs of one object.
    let start_of = |i: usize, out: &[Episode]| -> [f64; 2] {
        let t = out[i].object;
        out[..i].iter().rev().find(|e| e.object == t).map_or([start.objects[t].x, start.objects[t].y], |e| *e.waypoints.last().expect("non-empty"))
    };
    let mut kept: Vec<Episode> = Vec::new();
    for i in 0..out.len() {
        let from = start_of(i, &out);
        let to = *out[i].waypoints.last().expect("non-empty");
        if (to[0] - from[0]).hypot(to[1] - from[1]) < min_travel {
            continue;
        }
        match kept.last_mut() {
            Some(e) if e.object == out[i].object => e.waypoints.extend_from_slice(&out[i].waypoints),
            _ => kept.push(out[i].clone()),
        }
    }
    kept
}

/// One episode per object, in the order of the objects' last episodes, each along all its
/// waypoints: a plan that moves objects back and forth, or in turns, becomes one carry per
/// object (the furthest-first carry then skips what it can).
pub(crate) fn by_object(episodes: &[Episode]) -> Vec<Episode> {
    let mut order: Vec<usize> = Vec::new();
    for e in episodes.iter().rev() {
        if !order.contains(&e.object) {
            order.push(e.object);
        }
    }
    order.reverse();
    order.into_iter().map(|t| Episode { object: t, waypoints: episodes.iter().filter(|e| e.object == t).flat_map(|e| e.waypoints.iter().copied()).collect() }).collect()
}

/// Re-synthesises the plan, one object at a time first (see [`by_object`]), then, if that
/// fails, episode by episode as the plan has them. Returns (lines tried, 1 if a new plan was
/// accepted).
pub fn run(search: &mut Search, start: &RestState, actions: &mut Vec<EdgeStep>, budget: &mut Budget) -> (u32, u32) {
    let mut episodes = episodes(start, actions, search.params.shortcut_tolerance);
    // A target's last episode ends at its goal's centre (after the plan's own last waypoint).
    for (t, object) in search.scene.clone().targets() {
        if let (Some(goal), Some(last)) = (object.goal, episodes.iter_mut().rev().find(|e| e.object == t)) {
            last.waypoints.push(goal.center());
        }
    }
    let merged = by_object(&episodes);
    let direct = straight_to_goals(search, start, &dependency_order(search, start, &merged));
    let mut reversed = direct.clone();
    reversed.reverse();
    // Where a movable obstacle lies across a target's straight path: through it off centre
    // (either end first), else carried off the path first.
    let [through_left, through_right] = [1.0, -1.0].map(|side| through_obstacles_off_centre(search, start, &direct, side));
    let off_the_way = obstacles_off_the_way(search, start, &direct);
    let routed = routed_to_goals(search, start, &direct);
    // Where a target's straight way to its goal runs into a wall, the orders built on the
    // straight ways cannot land it: they are not tried, and their budget goes to the others.
    let walled = search.scene.targets().any(|(t, _)| straight_path(search, start, t).is_some_and(|(a, b)| straight_hits_obstacle(&search.scene, t, a, b)));
    let straight_orders = if walled { Vec::new() } else { vec![through_left, through_right, off_the_way, direct.clone()] };
    let mut tried = 0u32;
    let mut orders: Vec<Vec<Episode>> = Vec::new();
    for order in straight_orders.into_iter().chain([merged, routed.clone(), episodes]).chain((!walled).then_some(reversed)) {
        if !order.is_empty() && !orders.contains(&order) {
            orders.push(order);
        }
    }
    for order in orders {
        let legs = order == routed;
        if let Some(new) = synthesise(search, start, &order, legs, budget, &mut tried) {
            if is_improvement(&new, actions, search.params.plan_cost) {
                *actions = new;
                return (tried, 1);
            }
        }
        if budget.exhausted(search) {
            break;
        }
    }
    (tried, 0)
}

/// The episodes with every target's waypoints replaced by its goal's centre: on an open table
/// the search's object paths only wander, and a carry straight to the goal is what it needs.
/// The straight line is cut into waypoints `STRAIGHT_SPACING` apart, so that an object that
/// lags behind the grasp over a long line (a heavy one) still gets there in shorter lines.
fn straight_to_goals(search: &Search, start: &RestState, episodes: &[Episode]) -> Vec<Episode> {
    episodes
        .iter()
        .map(|e| match search.scene.objects[e.object].goal {
            Some(goal) => Episode { object: e.object, waypoints: straight_waypoints([start.objects[e.object].x, start.objects[e.object].y], goal.center()) },
            None => e.clone(),
        })
        .collect()
}

/// The targets of the direct order, nearest the robot first, each carried to its goal by its
/// own way round the walls and the other objects ([`object_route`]: the others where they lie
/// when its turn comes, the targets carried before it in their goals), one episode a leg, in
/// straight pieces at most `STRAIGHT_SPACING` long. Empty when every such way is the straight
/// one (then the direct order is the same) or some target has no way.
fn routed_to_goals(search: &Search, start: &RestState, direct: &[Episode]) -> Vec<Episode> {
    // The routes go round the other objects, so any order will do: the object nearest the
    // robot first saves a transit (the sort is stable, so ties keep the direct order).
    let mut nearest_first: Vec<&Episode> = direct.iter().collect();
    nearest_first.sort_by(|a, b| start.robot.position_distance(&start.objects[a.object]).total_cmp(&start.robot.position_distance(&start.objects[b.object])));
    let mut places = start.objects.clone();
    let mut out = Vec::new();
    let mut bends = false;
    for e in nearest_first {
        let Some((from, goal)) = straight_path(search, start, e.object) else { continue };
        let Some(corners) = object_route(&search.scene, &places, e.object, goal) else { return Vec::new() };
        bends |= corners.len() > 1;
        // One episode a leg, so that each grasp faces the leg it carries along.
        let mut at = from;
        for c in corners {
            out.push(Episode { object: e.object, waypoints: straight_waypoints(at, c) });
            at = c;
        }
        places[e.object] = Pose2::new(goal[0], goal[1], places[e.object].yaw);
    }
    if bends { out } else { Vec::new() }
}

/// The direct order with every movable obstacle that lies across a target's straight path to
/// its goal carried off it first: straight across the path to the nearer side, by as little as
/// clears it by `CLEARANCE`, keeping its centre inside the workspace. Empty when no obstacle is
/// in the way.
fn obstacles_off_the_way(search: &Search, start: &RestState, direct: &[Episode]) -> Vec<Episode> {
    let margin = 0.03;
    let paths: Vec<([f64; 2], [f64; 2])> = direct.iter().filter_map(|e| straight_path(search, start, e.object)).collect();
    let mut out: Vec<Episode> = Vec::new();
    for (j, object) in search.scene.objects.iter().enumerate() {
        if object.goal.is_some() {
            continue;
        }
        let o = start.objects[j];
        // The first target path that the obstacle's footprint lies across.
        let blocked = paths.iter().filter_map(|&(a, b)| across_path(o, object.properties.half_extents, a, b)).find(|x| x.2 > -CLEARANCE && x.1 < CLEARANCE);
        let Some((_, lo, hi, _, n)) = blocked else { continue };
        // The shift along the normal that puts the footprint clear of the path, the nearer way.
        let shift = [CLEARANCE + margin - lo, -(CLEARANCE + margin + hi)].into_iter().min_by(|a, b| a.abs().total_cmp(&b.abs())).expect("two sides");
        let to = [o.x + shift * n[0], o.y + shift * n[1]];
        if !search.scene.workspace.contains_within(to[0], to[1], margin) {
            continue;
        }
        out.push(Episode { object: j, waypoints: straight_waypoints([o.x, o.y], to) });
    }
    if out.is_empty() {
        return out;
    }
    out.extend(direct.iter().filter(|e| search.scene.objects[e.object].goal.is_some()).cloned());
    out
}

/// A target's straight way from where it starts to its goal's centre (`None` for an object
/// without a goal).
fn straight_path(search: &Search, start: &RestState, t: usize) -> Option<([f64; 2], [f64; 2])> {
    search.scene.objects[t].goal.map(|g| ([start.objects[t].x, start.objects[t].y], g.center()))
}

/// The straight line from `from` to `to` as waypoints at most `STRAIGHT_SPACING` apart
/// (`to` last).
fn straight_waypoints(from: [f64; 2], to: [f64; 2]) -> Vec<[f64; 2]> {
    let n = ((to[0] - from[0]).hypot(to[1] - from[1]) / STRAIGHT_SPACING).ceil().max(1.0) as usize;
    (1..=n).map(|k| k as f64 / n as f64).map(|f| [from[0] + f * (to[0] - from[0]), from[1] + f * (to[1] - from[1])]).collect()
}

/// The direct order with every target whose straight path crosses a movable obstacle sent
/// through it off centre instead: to a point before the obstacle and one past it, both shifted
/// across the path by half the obstacle's extent across it (`side` +1 or -1: which way), then to
/// its goal. A target that hits a long obstacle near one end turns it aside as it passes
/// (movable_wall: the wall swings into the pocket's side), where one that hits it square
/// pushes it ahead. Empty when no target path crosses an obstacle.
fn through_obstacles_off_centre(search: &Search, start: &RestState, direct: &[Episode], side: f64) -> Vec<Episode> {
    let mut changed = false;
    // The obstacles' own episodes are left out: the targets move them.
    let out: Vec<Episode> = direct
        .iter()
        .filter_map(|e| straight_path(search, start, e.object).map(|path| (e, path)))
        .map(|(e, (a, b))| {
            // The first obstacle across the path, by its footprint's extent along and across it.
            let crossing = search.scene.objects.iter().enumerate().filter(|(j, o)| *j != e.object && o.goal.is_none()).filter_map(|(j, o)| across_path(start.objects[j], o.properties.half_extents, a, b)).filter(|x| x.2 > -CLEARANCE && x.1 < CLEARANCE).min_by(|x, y| x.0[0].total_cmp(&y.0[0]));
            let Some(([first, last], lo, hi, u, n)) = crossing else { return e.clone() };
            let shift = 0.5 * (lo + hi) + side * 0.25 * (hi - lo);
            let at = |along: f64| [a[0] + along * u[0] + shift * n[0], a[1] + along * u[1] + shift * n[1]];
            let vias = [at((first - CLEARANCE).max(0.0)), at(last + CLEARANCE)];
            if vias.iter().any(|v| !search.scene.workspace.contains_within(v[0], v[1], 0.03)) {
                return e.clone();
            }
            changed = true;
            let mut waypoints = straight_waypoints(a, vias[0]);
            waypoints.extend(straight_waypoints(vias[0], vias[1]));
            waypoints.extend(straight_waypoints(vias[1], b));
            Episode { object: e.object, waypoints }
        })
        .collect();
    if changed { out } else { Vec::new() }
}

/// Where an object's footprint (pose `o`, half-extents `h`) lies relative to the path from `a`
/// to `b`: its extent along the path ([first, last], m from `a`), its extent across it (lo, hi,
/// m to the left), and the path's unit direction and left normal. `None` when it lies wholly
/// before or after the path (more than `CLEARANCE`), or the path has no length.
fn across_path(o: Pose2, h: [f64; 2], a: [f64; 2], b: [f64; 2]) -> Option<([f64; 2], f64, f64, [f64; 2], [f64; 2])> {
    let len = (b[0] - a[0]).hypot(b[1] - a[1]);
    if len < 1e-9 {
        return None;
    }
    let (u, n) = ([(b[0] - a[0]) / len, (b[1] - a[1]) / len], [-(b[1] - a[1]) / len, (b[0] - a[0]) / len]);
    let corners = [[h[0], h[1]], [-h[0], h[1]], [h[0], -h[1]], [-h[0], -h[1]]].map(|c| o.rotate_out(c)).map(|c| [o.x + c[0] - a[0], o.y + c[1] - a[1]]);
    let along = corners.map(|c| c[0] * u[0] + c[1] * u[1]);
    let across = corners.map(|c| c[0] * n[0] + c[1] * n[1]);
    let min = |v: [f64; 4]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let max = |v: [f64; 4]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (first, last) = (min(along), max(along));
    (last > -CLEARANCE && first < len + CLEARANCE).then_some(([first, last], min(across), max(across), u, n))
}

/// How near an object's straight path to its goal another object may lie before one blocks the
/// other (m): an object's half-width plus the gripper's, about.
const CLEARANCE: f64 = 0.15;

/// The episodes reordered so that no target is carried straight to its goal through a place
/// that another target holds: X goes before Y when Y's goal lies on X's straight path (Y, put
/// there first, would be in the way) or X's start lies on Y's path (X, left there, would be).
/// Otherwise the order stays as it was; with a cycle, the order is returned unchanged.
fn dependency_order(search: &Search, start: &RestState, episodes: &[Episode]) -> Vec<Episode> {
    let path = |t: usize| straight_path(search, start, t);
    let near = |p: [f64; 2], (a, b): ([f64; 2], [f64; 2])| crate::geometry::point_segment_distance(p, a, b) < CLEARANCE;
    let n = episodes.len();
    // before[i][j]: episode i must come before episode j.
    let before = |i: usize, j: usize| -> bool {
        let (x, y) = (episodes[i].object, episodes[j].object);
        match (path(x), path(y)) {
            (Some(px), Some(py)) if x != y => near(py.1, px) || near(px.0, py),
            _ => false,
        }
    };
    let mut placed = vec![false; n];
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        // The first episode (in the present order) that no unplaced episode must precede.
        let Some(i) = (0..n).find(|&i| !placed[i] && (0..n).all(|j| placed[j] || j == i || !before(j, i))) else {
            return episodes.to_vec();
        };
        placed[i] = true;
        out.push(episodes[i].clone());
    }
    out
}

/// Spacing of the waypoints of a straight carry to the goal (m).
const STRAIGHT_SPACING: f64 = 0.25;

/// Carries the episodes' objects in turn from the start state; the plan, if every target ends
/// in its goal.
fn synthesise(search: &mut Search, start: &RestState, episodes: &[Episode], legs: bool, budget: &mut Budget, tried: &mut u32) -> Option<Vec<EdgeStep>> {
    let mut new: Vec<EdgeStep> = Vec::new();
    let mut cur = start.clone();
    let mut holding = None;
    for episode in episodes {
        if search.scene.is_goal(&cur.objects) {
            break;
        }
        let style = match (legs, holding == Some(episode.object)) {
            (false, _) => Style::Alone,
            (true, false) => Style::FirstLeg,
            (true, true) => Style::NextLeg,
        };
        let r = carry_episode(search, &mut cur, &mut new, episode, style, budget, tried);
        r?;
        holding = Some(episode.object);
    }
    // A target that a later carry nudged out of its goal is carried back, straight to the goal.
    for _ in 0..2 {
        let outside: Vec<(usize, [f64; 2])> = search.scene.targets().filter_map(|(t, o)| o.goal.filter(|g| !g.contains(cur.objects[t].x, cur.objects[t].y)).map(|g| (t, g.center()))).collect();
        for (t, centre) in outside {
            if search.scene.is_goal(&cur.objects) {
                break;
            }
            let back = Episode { object: t, waypoints: vec![centre] };
            let r = carry_episode(search, &mut cur, &mut new, &back, Style::Alone, budget, tried);
            r?;
        }
    }
    search.scene.is_goal(&cur.objects).then_some(new)
}

/// How an episode is carried.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Style {
    /// On its own: grasped first, each line kept only if it lands.
    Alone,
    /// The first leg of a route ([`routed_to_goals`]): grasped first, and a line that leaves a
    /// heavy object lagging short of its waypoint gets one more line.
    FirstLeg,
    /// A later leg of the same object's route: goes on from the grasp the robot has, turning
    /// about the object to face the leg where it must ([`pivot`]), as a first leg otherwise.
    NextLeg,
}

/// Most grasps per episode (a grasp is tried anew when the present one reaches no further
/// waypoint).
const MOST_GRASPS: usize = 6;
/// Offsets (m) of a waypoint across the direction of travel, tried in turn: the search's object
/// path may hug an obstacle that the object passes but the robot carrying it does not.
const SHIFTS: [f64; 5] = [0.0, 0.05, -0.05, 0.1, -0.1];
/// How far the robot backs off from an object, and stands off a grasp before closing in (m).
const STAND_OFF: f64 = 0.12;

/// Carries the episode's object along its waypoints, grasping it anew (at most `MOST_GRASPS`
/// times) when the present grasp reaches no further waypoint. A grasp that reaches nothing is
/// taken back before the next is tried.
fn carry_episode(search: &mut Search, cur: &mut RestState, new: &mut Vec<EdgeStep>, episode: &Episode, style: Style, budget: &mut Budget, tried: &mut u32) -> Option<()> {
    let m = episode.waypoints.len();
    let mut reached = 0; // waypoints passed
    let mut grasps = 0;
    // Grasps already tried from the present state (the next grasp skips them).
    let mut tried_here = 0;
    let mut fresh: Option<(RestState, usize)> = None; // the state and plan length before a grasp that has not carried yet
    // A robot that already has the object right before its push face (the start state of
    // most scenes, or where the last episode left it) tries carrying from there first.
    let mut need_grasp = style != Style::NextLeg && !in_hand(search, cur, episode.object);
    // The state and plan length before a pivot that has not carried yet (at most one a leg:
    // only at its start, `reached == 0`).
    let mut pivoted: Option<(RestState, usize)> = None;
    while reached < m && !search.scene.is_goal(&cur.objects) {
        if need_grasp {
            if grasps == MOST_GRASPS {
                return None;
            }
            grasps += 1;
            fresh = Some((cur.clone(), new.len()));
            let g = grasp(search, cur, new, episode, reached, tried_here, budget, tried);
            g?;
            tried_here += 1;
        }
        match carry_step(search, cur, episode, reached, style != Style::Alone, budget, tried) {
            Some((chain, w)) => {
                advance(cur, new, chain);
                reached = w;
                need_grasp = false;
                tried_here = 0;
                fresh = None;
                pivoted = None;
            }
            None => {
                // A corner between two legs that the held object cannot take in one line:
                // turn the grasp about it to face the next leg first (once), before letting go.
                if style == Style::NextLeg && reached == 0 && pivoted.is_none() && !need_grasp {
                    let before = (cur.clone(), new.len());
                    if let Some(chain) = pivot(search, cur, episode, reached, budget, tried) {
                        advance(cur, new, chain);
                        pivoted = Some(before);
                        continue;
                    }
                }
                for (state, len) in [pivoted.take(), fresh.take()].into_iter().flatten() {
                    *cur = state;
                    new.truncate(len);
                }
                need_grasp = true;
            }
        }
    }
    Some(())
}

/// Whether object `t` lies right before the robot's push face: 2 cm further ahead, the robot
/// would touch it.
fn in_hand(search: &mut Search, cur: &RestState, t: usize) -> bool {
    let ahead = cur.robot.compose(&Pose2::new(0.02, 0.0, 0.0));
    matches!(search.sim.robot_contact(cur, &ahead), Contact::Object(i) if i == t)
}

/// Goes to a manipulation state for the waypoints after `reached`: for the furthest three of
/// them in turn, the simple geometric grasp behind the object and the generator's state, each
/// by a route that touches no object on the way (see [`route`]). The first `skip` grasps that
/// work are passed over (they were tried before from here).
#[allow(clippy::too_many_arguments)]
fn grasp(search: &mut Search, cur: &mut RestState, new: &mut Vec<EdgeStep>, episode: &Episode, reached: usize, mut skip: usize, budget: &mut Budget, tried: &mut u32) -> Option<()> {
    let t = episode.object;
    let m = episode.waypoints.len();
    for w in furthest_first(reached + 1, m).into_iter().take(3) {
        let aim = episode.waypoints[w - 1];
        let desired = Pose2::new(aim[0], aim[1], cur.objects[t].yaw);
        let behind = behind(search, cur, t, &desired);
        let generated = search.generate(cur, t, &desired);
        for pose in [behind, generated] {
            if budget.exhausted(search) {
                return None;
            }
            *tried += 1;
            let r = route(search, cur, t, &pose);
            let Some(route) = r else { continue };
            let f = follow(search, cur, &route);
            let Some(chain) = f else { continue };
            let end = chain.last().map_or_else(|| cur.clone(), |s| s.end.clone());
            // The approach may settle the object into the grasp, but must not push it away
            // nor move any other object.
            let tol = search.params.shortcut_tolerance;
            let undisturbed = end.objects.iter().zip(&cur.objects).enumerate().all(|(i, (a, b))| a.position_distance(b) <= if i == t { tol } else { 2.0 * super::STEER_REACH.0 });
            if !undisturbed {
                continue;
            }
            if skip > 0 {
                skip -= 1;
                continue;
            }
            advance(cur, new, chain);
            return Some(());
        }
    }
    None
}

/// A route for the robot alone from where it is in `cur` to grasp pose `grasp` of object
/// `object`: poses to steer through in turn. No line touches an object, except that the first
/// may leave the object the robot touches now (it held it) and the last, at most `STAND_OFF`
/// long, may touch `object` (a grasp square behind a box that has turned overlaps its corner,
/// and closing in turns the box square against the push face). Tried in order, each straight
/// or, failing that, round the objects and walls by [`transit::route`]: to the grasp when it is
/// that near; to a stand-off pose `STAND_OFF` (or
/// half that, near the workspace's edge) behind the grasp and closing in along its facing; each
/// also after first backing off `STAND_OFF` straight back (out of a grasp the robot holds now).
/// `None` when none is free.
fn route(search: &mut Search, cur: &RestState, object: usize, grasp: &Pose2) -> Option<Vec<Pose2>> {
    let start = cur.robot;
    let back_off = start.compose(&Pose2::new(-STAND_OFF, 0.0, 0.0));
    let leaving = match search.sim.robot_contact(cur, &start) {
        Contact::Object(i) => Touch::Only(i),
        _ => Touch::Nothing,
    };
    let closing = Touch::Only(object);
    // Near the workspace's edge a full stand-off may lie outside it: then a half one.
    let stand_offs = [STAND_OFF, 0.5 * STAND_OFF].map(|d| grasp.compose(&Pose2::new(-d, 0.0, 0.0)));
    let backed_off = line_is_free(search, cur, &start, &back_off, leaving);
    for straight_only in [true, false] {
        for from_back_off in [false, true] {
            if from_back_off && !backed_off {
                continue;
            }
            let (from, first, prefix) = if from_back_off { (back_off, Touch::Nothing, vec![back_off]) } else { (start, leaving, vec![]) };
            // Closing in touches the object only over a stand-off's length (further away, a
            // line that may touch it would push it before the grasp).
            let mut targets: Vec<(Pose2, Option<Pose2>)> = Vec::new();
            if from.position_distance(grasp) <= STAND_OFF {
                targets.push((*grasp, None));
            }
            targets.extend(stand_offs.iter().map(|s| (*s, Some(*grasp))));
            for (to, then) in targets {
                if then.is_some_and(|g| !line_is_free(search, cur, &to, &g, closing)) {
                    continue;
                }
                let last = if then.is_some() { Touch::Nothing } else { closing };
                let found = if straight_only {
                    line_is_free(search, cur, &from, &to, transit::combine(first, last)).then(|| vec![to])
                } else {
                    transit::route(search, cur, &from, &to, transit::Ends { first, last })
                };
                if let Some(mut lines) = found {
                    lines.extend(then);
                    let mut out = prefix.clone();
                    out.extend(lines);
                    return Some(out);
                }
            }
        }
    }
    None
}

/// The simple generator's manipulation state without its spread: right behind object `t`,
/// facing `desired` (the geometric grasp, tried when the search's generator's does not work).
fn behind(search: &Search, cur: &RestState, t: usize, desired: &Pose2) -> Pose2 {
    let mut simple = crate::guidance::simple::SimpleGenerator::new(search.scene.robot.push_face);
    simple.lateral_sd = 0.0;
    simple.yaw_sd = 0.0;
    let props = search.scene.objects[t].properties;
    let query = crate::guidance::ObjectQuery { object: cur.objects[t], desired: *desired, properties: &props };
    // No spread, so no random numbers are drawn (the stream is left as it was).
    crate::guidance::Generator::sample(&mut simple, &query, &mut rand::rngs::mock::StepRng::new(0, 0))
}

/// Steers through the poses of `route` in turn; `None` when a line is blocked or invalid.
fn follow(search: &mut Search, from: &RestState, route: &[Pose2]) -> Option<Vec<EdgeStep>> {
    let mut chain: Vec<EdgeStep> = Vec::new();
    let mut at = from.clone();
    for (k, pose) in route.iter().enumerate() {
        // Only the grasp itself needs to be hit to the millimetre.
        let part = steer_line(search, &at, pose, MOST_PER_TRANSIT_LINE, k + 1 == route.len())?;
        if let Some(s) = part.last() {
            at = s.end.clone();
        }
        chain.extend(part);
    }
    Some(chain)
}

/// One carry line from the present grasp: to the furthest waypoint after `reached` that the
/// object gets within `shortcut_tolerance` of (or that puts every target in its goal), at the
/// robot's yaw or turned towards the waypoint; failing that, to the waypoints shifted across
/// the direction of travel (`SHIFTS`). With `lag`, a line that leaves the object more than
/// half the way there but short gets one more. A line that lets the object glide past its aim
/// or drift aside is aimed again, off by its miss, at most `RE_AIMS` times. Returns the line
/// and the waypoint's number.
fn carry_step(search: &mut Search, cur: &RestState, episode: &Episode, reached: usize, lag: bool, budget: &mut Budget, tried: &mut u32) -> Option<(Vec<EdgeStep>, usize)> {
    let t = episode.object;
    let o = cur.objects[t];
    let tol = search.params.shortcut_tolerance;
    // A line that takes the object as far as its aim or further and misses (it glides on past,
    // or drifts aside), rather than falling short, is aimed again; once one has, an invalid
    // line (a gliding object run into a wall, or off the table) is tried half as far. Short
    // misses (a heavy object lagging, a blocked one) are never aimed again.
    let mut glides = false;
    for shift in SHIFTS {
        for w in furthest_first(reached + 1, episode.waypoints.len()) {
            let point = episode.waypoints[w - 1];
            let heading = (point[1] - o.y).atan2(point[0] - o.x);
            let target = [point[0] - shift * heading.sin(), point[1] + shift * heading.cos()];
            let along = |p: [f64; 2]| (p[0] - o.x) * heading.cos() + (p[1] - o.y) * heading.sin();
            for yaw in [cur.robot.yaw, facing(cur, t, point)] {
                // The physics measures the glide or the drift; nothing models it.
                let mut aim = target;
                for attempt in 0..=RE_AIMS {
                    if budget.exhausted(search) {
                        return None;
                    }
                    match carry_line(search, cur, episode, w, target, aim, yaw, lag, tried) {
                        Line::Landed(chain) => return Some((chain, w)),
                        Line::Missed(p) => {
                            let far_enough = along(p) > along(aim) - tol;
                            glides |= far_enough;
                            // A miss no nearer the waypoint than the object started (it glides
                            // further than the whole line) is not one to aim out of.
                            let nearer = (p[0] - target[0]).hypot(p[1] - target[1]) < (o.x - target[0]).hypot(o.y - target[1]) - tol;
                            if !far_enough || !nearer || attempt == RE_AIMS {
                                break;
                            }
                            aim = [aim[0] + target[0] - p[0], aim[1] + target[1] - p[1]];
                        }
                        Line::Invalid if glides && attempt < RE_AIMS => aim = [0.5 * (aim[0] + o.x), 0.5 * (aim[1] + o.y)],
                        Line::Invalid | Line::Blocked => break,
                    }
                }
            }
        }
    }
    None
}

/// How many times a carry line whose sliding object misses its waypoint is aimed again
/// ([`carry_step`]).
const RE_AIMS: usize = 2;

/// What one carry line did.
enum Line {
    /// The object landed at the waypoint (or every target in its goal): the line's actions.
    Landed(Vec<EdgeStep>),
    /// The object came to rest here, not at the waypoint.
    Missed([f64; 2]),
    /// A propagation was invalid.
    Invalid,
    /// The robot's line is blocked, or the line knocked a placed target out of its goal.
    Blocked,
}

/// The carry line that would put object `t`, held where it is, at `aim` (at robot yaw `yaw`),
/// judged by where the object lands against `target`, the `w`-th waypoint shifted (see
/// [`carry_step`]).
#[allow(clippy::too_many_arguments)]
fn carry_line(search: &mut Search, cur: &RestState, episode: &Episode, w: usize, target: [f64; 2], aim: [f64; 2], yaw: f64, lag: bool, tried: &mut u32) -> Line {
    let t = episode.object;
    let o = cur.objects[t];
    let point = episode.waypoints[w - 1];
    let scene = search.scene.clone();
    let to = carry_pose(cur, t, aim, yaw);
    if !line_is_clear(search, cur, &to) {
        return Line::Blocked;
    }
    *tried += 1;
    let Some(mut chain) = steer_line(search, cur, &to, MOST_PER_LINE, false).filter(|c| !c.is_empty()) else { return Line::Invalid };
    let mut end = chain.last().expect("not empty").end.clone();
    let tol = search.params.shortcut_tolerance;
    let off = |p: Pose2| (p.x - target[0]).hypot(p.y - target[1]);
    // A heavy object lags behind the grasp until it rests against the palm: one more line from
    // where it came to rest carries it the rest of the way.
    let lagging = off(end.objects[t]) > tol && off(end.objects[t]) < 0.5 * off(o);
    let mut line_end = to;
    if lag && lagging && chain.len() + 1 < MOST_PER_LINE {
        let again = carry_pose(&end, t, aim, yaw);
        if line_is_clear(search, &end, &again) {
            if let Some(more) = steer_line(search, &end, &again, MOST_PER_LINE - chain.len(), false) {
                if let Some(s) = more.last() {
                    end = s.end.clone();
                }
                chain.extend(more);
                line_end = again;
            }
        }
    }
    // A target's last waypoint is its goal's centre: anywhere in the goal will do, off its
    // edge (where carrying the next object could nudge it out).
    let lands = |end: &RestState| {
        let p = end.objects[t];
        let in_goal = w == episode.waypoints.len() && scene.objects[t].goal.is_some_and(|g| g.center() == point && g.contains_within(p.x, p.y, tol));
        off(p) <= tol || in_goal || scene.is_goal(&end.objects)
    };
    // Only a line whose object falls short gets the robot's correcting line.
    let mut landed = lands(&end);
    if !landed {
        if correct_line(search, &mut chain, &line_end, MOST_PER_LINE).is_none() {
            return Line::Invalid;
        }
        end = chain.last().expect("a steered line").end.clone();
        landed = lands(&end);
    }
    if knocks_out(search, cur, &end, t) {
        return Line::Blocked;
    }
    if landed { Line::Landed(chain) } else { Line::Missed([end.objects[t].x, end.objects[t].y]) }
}

/// The robot yaw at which object `t`, held where it is in the grasp, faces the way to `point`:
/// the heading to the point less the object's bearing in the robot's frame.
fn facing(cur: &RestState, t: usize, point: [f64; 2]) -> f64 {
    let o = cur.objects[t];
    let rel = cur.robot.relative(&o);
    crate::geometry::wrap_angle((point[1] - o.y).atan2(point[0] - o.x) - rel.y.atan2(rel.x))
}

/// Turns the robot about the object it holds, keeping the object where it is, to face the way
/// from the object to the waypoint after `reached`; `None` when the turn is slight, blocked, or
/// moves the object more than `shortcut_tolerance`.
fn pivot(search: &mut Search, cur: &RestState, episode: &Episode, reached: usize, budget: &mut Budget, tried: &mut u32) -> Option<Vec<EdgeStep>> {
    let t = episode.object;
    let o = cur.objects[t];
    let yaw = facing(cur, t, episode.waypoints[reached]);
    if crate::geometry::wrap_angle(yaw - cur.robot.yaw).abs() < 0.1 || budget.exhausted(search) {
        return None;
    }
    let to = carry_pose(cur, t, [o.x, o.y], yaw);
    if !line_is_clear(search, cur, &to) {
        return None;
    }
    *tried += 1;
    // The turn need not end to the millimetre: the next line starts from where it rests.
    let chain = steer_line(search, cur, &to, MOST_PER_LINE, false)?;
    let end = chain.last()?.end.objects[t];
    (end.position_distance(&o) <= search.params.shortcut_tolerance).then_some(chain)
}

/// Whether going from `before` to `after` took a target other than `t` out of its goal (a carry
/// line that brushes an object already placed).
fn knocks_out(search: &Search, before: &RestState, after: &RestState, t: usize) -> bool {
    search.scene.targets().any(|(i, o)| i != t && o.goal.is_some_and(|g| g.contains(before.objects[i].x, before.objects[i].y) && !g.contains(after.objects[i].x, after.objects[i].y)))
}

/// The robot pose at yaw `yaw` that puts object `t` at `point` if the object keeps its present
/// place relative to the robot.
fn carry_pose(cur: &RestState, t: usize, point: [f64; 2], yaw: f64) -> Pose2 {
    let rel = cur.robot.relative(&cur.objects[t]);
    let at = Pose2::new(0.0, 0.0, yaw).rotate_out([rel.x, rel.y]);
    Pose2::new(point[0] - at[0], point[1] - at[1], yaw)
}

fn advance(cur: &mut RestState, new: &mut Vec<EdgeStep>, chain: Vec<EdgeStep>) {
    if let Some(s) = chain.last() {
        *cur = s.end.clone();
    }
    new.extend(chain);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::Action;
    use crate::plan::ActionKind;

    fn state(robot: [f64; 2], objects: &[[f64; 2]]) -> RestState {
        RestState { integration: vec![], qpos: vec![], robot: Pose2::new(robot[0], robot[1], 0.0), objects: objects.iter().map(|p| Pose2::new(p[0], p[1], 0.0)).collect() }
    }

    fn edge(end: RestState) -> EdgeStep {
        EdgeStep { action: Action { ctrl: [0.0; 3], push_steps: 1 }, kind: ActionKind::Transit, intended: ActionKind::Transit, settle_steps: 0, end }
    }

    #[test]
    fn episodes_follow_the_object_that_moves_and_skip_transits_and_nudges() {
        let start = state([0.0, 0.0], &[[0.1, 0.0], [1.0, 1.0]]);
        let plan = vec![
            edge(state([0.1, 0.0], &[[0.2, 0.0], [1.0, 1.0]])),   // push object 0
            edge(state([0.1, 0.5], &[[0.2, 0.0], [1.0, 1.0]])),   // transit
            edge(state([0.2, 0.5], &[[0.3, 0.1], [1.0, 1.0]])),   // push object 0 again
            edge(state([0.9, 1.0], &[[0.3, 0.1], [1.01, 1.0]])),  // nudges object 1 by 1 cm
            edge(state([0.9, 1.5], &[[0.3, 0.1], [1.0, 1.4]])),   // pushes object 1
        ];
        let e = episodes(&start, &plan, 0.05);
        assert_eq!(e.len(), 2, "{e:?}");
        assert_eq!(e[0], Episode { object: 0, waypoints: vec![[0.2, 0.0], [0.3, 0.1]] });
        assert_eq!(e[1].object, 1);
        assert_eq!(e[1].waypoints.last(), Some(&[1.0, 1.4]));
        // A 1 cm nudge alone is no episode.
        assert_eq!(episodes(&plan[2].end, &plan[3..4], 0.05), vec![]);
    }

    #[test]
    fn by_object_orders_objects_by_their_last_episode_and_joins_their_waypoints() {
        let e = |object: usize, w: &[[f64; 2]]| Episode { object, waypoints: w.to_vec() };
        let plan = [e(0, &[[1.0, 0.0]]), e(1, &[[5.0, 0.0]]), e(0, &[[2.0, 0.0], [3.0, 0.0]]), e(2, &[[9.0, 0.0]]), e(1, &[[6.0, 0.0]])];
        assert_eq!(by_object(&plan), vec![e(0, &[[1.0, 0.0], [2.0, 0.0], [3.0, 0.0]]), e(2, &[[9.0, 0.0]]), e(1, &[[5.0, 0.0], [6.0, 0.0]])]);
        assert_eq!(by_object(&plan[..1]), plan[..1].to_vec());
    }

    #[test]
    fn an_obstacle_across_the_way_is_measured_along_and_across_the_path() {
        // A bar 0.05 x 0.46 m standing across a path along +x, 1 m ahead, centred on it.
        let bar = Pose2::new(1.0, 0.25, 0.0);
        let ([first, last], lo, hi, u, n) = across_path(bar, [0.025, 0.23], [-0.3, 0.25], [1.35, 0.25]).unwrap();
        assert!((first - 1.275).abs() < 1e-12 && (last - 1.325).abs() < 1e-12, "{first} {last}");
        assert!((lo + 0.23).abs() < 1e-12 && (hi - 0.23).abs() < 1e-12, "{lo} {hi}");
        assert_eq!((u, n), ([1.0, 0.0], [0.0, 1.0]));
        // Turned a quarter turn it lies along the path, 0.05 m wide across it.
        let turned = Pose2::new(1.0, 0.25, std::f64::consts::FRAC_PI_2);
        let (_, lo, hi, _, _) = across_path(turned, [0.025, 0.23], [-0.3, 0.25], [1.35, 0.25]).unwrap();
        assert!((lo + 0.025).abs() < 1e-9 && (hi - 0.025).abs() < 1e-9, "{lo} {hi}");
        // Behind the start or past the end it is not on the way; a path of no length has no way.
        assert!(across_path(Pose2::new(-1.0, 0.25, 0.0), [0.025, 0.23], [-0.3, 0.25], [1.35, 0.25]).is_none());
        assert!(across_path(Pose2::new(2.0, 0.25, 0.0), [0.025, 0.23], [-0.3, 0.25], [1.35, 0.25]).is_none());
        assert!(across_path(bar, [0.025, 0.23], [0.0, 0.0], [0.0, 0.0]).is_none());
    }

    #[test]
    fn the_carry_pose_keeps_the_object_where_it_is_relative_to_the_robot() {
        let mut cur = state([1.0, 1.0], &[[1.1, 1.0]]);
        cur.robot.yaw = std::f64::consts::FRAC_PI_2;
        cur.objects[0] = Pose2::new(1.0, 1.1, 0.3);
        let to = carry_pose(&cur, 0, [2.0, 3.0], cur.robot.yaw);
        assert!((to.yaw - cur.robot.yaw).abs() < 1e-12);
        let rel = cur.robot.relative(&cur.objects[0]);
        let p = to.compose(&rel);
        assert!((p.x - 2.0).abs() < 1e-12 && (p.y - 3.0).abs() < 1e-12, "{p:?}");
        // Turned: the object is still where the grasp holds it.
        let turned = carry_pose(&cur, 0, [2.0, 3.0], 0.4);
        let q = turned.compose(&Pose2::new(rel.x, rel.y, 0.0));
        assert!((q.x - 2.0).abs() < 1e-12 && (q.y - 3.0).abs() < 1e-12 && (turned.yaw - 0.4).abs() < 1e-12, "{q:?}");
    }

    /// The tests that search a shipped scene, loaded through MuJoCo.
    #[cfg(feature = "mujoco")]
    mod scenes {
        use super::*;

        #[test]
        fn a_carry_line_whose_sliding_object_glides_past_is_aimed_again_and_lands() {
            // The paper's slippery box (0.01 kg, friction 0.05) glides on by 0.1-0.3 m after
            // the robot stops: aimed at the waypoint, it overshoots it.
            with_search("tests/fixtures/slide_one.xml", |search, start| {
                let o = start.objects[0];
                let waypoint = [o.x + 0.4, o.y];
                let episode = Episode { object: 0, waypoints: vec![waypoint] };
                let mut budget = Budget::new(search, 1_000_000, 0.0);
                let (mut cur, mut new, mut tried) = (start.clone(), Vec::new(), 0);
                grasp(search, &mut cur, &mut new, &episode, 0, 0, &mut budget, &mut tried).expect("a grasp behind the box");
                let aimed = carry_pose(&cur, 0, waypoint, cur.robot.yaw);
                let once = steer_line(search, &cur, &aimed, MOST_PER_LINE, false).expect("a valid line");
                let glided = once.last().unwrap().end.objects[0];
                assert!(glided.x > waypoint[0] + search.params.shortcut_tolerance, "the box glides past: {glided:?}");
                let (line, reached) = carry_step(search, &cur, &episode, 0, false, &mut budget, &mut tried).expect("a line that lands");
                assert_eq!(reached, 1);
                let p = line.last().unwrap().end.objects[0];
                assert!((p.x - waypoint[0]).hypot(p.y - waypoint[1]) <= search.params.shortcut_tolerance, "{p:?}");
            });
        }

        /// Calls `f` with a fresh search (simple guidance, seed 1) of `scene` and its start state.
        fn with_search(scene: &str, f: impl FnOnce(&mut Search, &RestState)) {
            use crate::guidance::simple::{SimpleGenerator, SimplePolicy};
            use crate::physics::MujocoPropagator;
            use crate::planner::{Guidance, PlannerParams};
            let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
            let loaded = crate::open_scene(&root.join(scene), &Default::default()).unwrap();
            let mut sim = MujocoPropagator::new(&loaded, Default::default());
            let (mut generator, mut policy) = (SimpleGenerator::new(loaded.scene.robot.push_face), SimplePolicy);
            let params = PlannerParams::default();
            let stop = std::sync::atomic::AtomicBool::new(false);
            let guidance = Guidance { name: "simple".into(), generator: &mut generator, policy: &mut policy };
            let mut search = Search::new(&loaded.scene, &mut sim, guidance, &params, 1, &stop);
            let start = search.tree.nodes[0].state.clone();
            f(&mut search, &start);
        }

        #[test]
        fn targets_are_carried_before_the_ones_whose_goals_lie_on_their_way() {
            with_search("scenes/abc.xml", |search, start| {
                // abc: cylinder_b's goal lies on the straight paths of box_a and wide_box_c, so it goes last.
                let e = |object: usize| Episode { object, waypoints: vec![[0.0, 0.0]] };
                let order = |episodes: Vec<Episode>| dependency_order(search, start, &episodes).iter().map(|e| e.object).collect::<Vec<_>>();
                assert_eq!(order(vec![e(1), e(0), e(2)]), vec![0, 2, 1]);
                assert_eq!(order(vec![e(2), e(1), e(0)]), vec![2, 0, 1]);
                // The straight episodes go to the goal in waypoints at most STRAIGHT_SPACING apart.
                let direct = straight_to_goals(search, start, &[e(0)]);
                let w = &direct[0].waypoints;
                assert_eq!(*w.last().unwrap(), search.scene.objects[0].goal.unwrap().center());
                let mut from = [start.objects[0].x, start.objects[0].y];
                for p in w {
                    assert!((p[0] - from[0]).hypot(p[1] - from[1]) <= STRAIGHT_SPACING + 1e-12);
                    from = *p;
                }
            });
        }

        #[test]
        fn a_target_goes_through_a_movable_obstacle_off_centre_or_the_obstacle_goes_off_the_way() {
            with_search("scenes/movable_wall.xml", |search, start| {
                let (boxed, wall) = (0, 1);
                // The search's plan moved the wall too: its episode is left out, the box moves it.
                let plan = vec![Episode { object: wall, waypoints: vec![[1.05, 0.25]] }, Episode { object: boxed, waypoints: vec![[0.5, 0.3]] }];
                let direct = straight_to_goals(search, start, &plan);
                for side in [1.0, -1.0] {
                    let through = through_obstacles_off_centre(search, start, &direct, side);
                    assert_eq!(through.len(), 1, "{through:?}");
                    let w = &through[0].waypoints;
                    assert_eq!(*w.last().unwrap(), search.scene.objects[boxed].goal.unwrap().center());
                    // Before and past the wall (x 0.975..1.025) the box is a quarter of the wall's
                    // length (0.46 m) off its centre line, on the side asked for.
                    let near_wall: Vec<&[f64; 2]> = w.iter().filter(|p| (0.8..=1.2).contains(&p[0])).collect();
                    assert!(!near_wall.is_empty(), "{w:?}");
                    for p in near_wall {
                        assert!((p[1] - (0.25 + side * 0.115)).abs() < 1e-9, "{p:?}");
                    }
                    let mut from = [start.objects[boxed].x, start.objects[boxed].y];
                    for p in w {
                        assert!((p[0] - from[0]).hypot(p[1] - from[1]) <= STRAIGHT_SPACING + 1e-12);
                        from = *p;
                    }
                }
                // Off the way: the wall first, straight across the box's path to clear it by CLEARANCE
                // (the nearer side; both are 0.41 m away, and the first is taken), then the box.
                let off = off_the_way_objects(&obstacles_off_the_way(search, start, &direct));
                assert_eq!(off, vec![wall, boxed]);
                let moved = *obstacles_off_the_way(search, start, &direct)[0].waypoints.last().unwrap();
                assert!((moved[0] - 1.0).abs() < 1e-9 && ((moved[1] - 0.25).abs() - (CLEARANCE + 0.03 + 0.23)).abs() < 1e-9, "{moved:?}");
                // With no target in the order, nothing is in anyone's way.
                let only_wall = [Episode { object: wall, waypoints: vec![[1.05, 0.25]] }];
                assert!(through_obstacles_off_centre(search, start, &only_wall, 1.0).is_empty());
                assert!(obstacles_off_the_way(search, start, &only_wall).is_empty());
            });
        }

        #[test]
        fn targets_whose_straight_way_is_blocked_get_routes_of_their_own_one_episode_a_leg() {
            with_search("scenes/dual_slalom.xml", |search, start| {
                let (boxed, cylinder) = (0, 1);
                let e = |object: usize| Episode { object, waypoints: vec![[0.0, 0.0]] };
                // The cylinder comes first in the direct order; the box, nearer the robot, goes first.
                let direct = straight_to_goals(search, start, &[e(cylinder), e(boxed)]);
                let routed = routed_to_goals(search, start, &direct);
                let objects: Vec<usize> = routed.iter().map(|e| e.object).collect();
                let legs_of = |t: usize| objects.iter().filter(|&&o| o == t).count();
                assert_eq!(objects[0], boxed, "{objects:?}");
                assert!(legs_of(boxed) >= 3 && legs_of(cylinder) >= 3, "two walls to pass, each: {objects:?}");
                assert!(objects.windows(2).filter(|w| w[0] != w[1]).count() == 1, "each object's legs in one run: {objects:?}");
                // Each object's last leg ends at its goal's centre, and every leg is cut into pieces
                // at most STRAIGHT_SPACING long.
                for t in [boxed, cylinder] {
                    let legs: Vec<&Episode> = routed.iter().filter(|e| e.object == t).collect();
                    assert_eq!(*legs.last().unwrap().waypoints.last().unwrap(), search.scene.objects[t].goal.unwrap().center());
                    let mut from = [start.objects[t].x, start.objects[t].y];
                    for p in legs.iter().flat_map(|e| e.waypoints.iter()) {
                        assert!((p[0] - from[0]).hypot(p[1] - from[1]) <= STRAIGHT_SPACING + 1e-12);
                        from = *p;
                    }
                }
            });
            // On an open table every way is straight: no routed order.
            with_search("scenes/push_one.xml", |search, start| {
                let direct = straight_to_goals(search, start, &[Episode { object: 0, waypoints: vec![[0.0, 0.0]] }]);
                assert!(routed_to_goals(search, start, &direct).is_empty());
            });
        }

        #[test]
        fn a_carry_line_whose_object_lands_is_one_straight_line_without_a_correction() {
            with_search("scenes/push_one.xml", |search, start| {
                let episode = Episode { object: 0, waypoints: vec![[0.7, 0.0], [1.0, 0.0]] };
                let mut budget = Budget::new(search, 1_000_000, 0.0);
                let (mut cur, mut new, mut tried) = (start.clone(), Vec::new(), 0);
                grasp(search, &mut cur, &mut new, &episode, 0, 0, &mut budget, &mut tried).expect("a grasp behind the box");
                let (line, reached) = carry_step(search, &cur, &episode, 0, false, &mut budget, &mut tried).expect("a carry line");
                assert_eq!(reached, 2, "the goal's centre, the furthest waypoint, in one line");
                let end = &line.last().unwrap().end;
                assert!(search.scene.is_goal(&end.objects), "{:?}", end.objects);
                // The robot lags behind its command, more so with the box: a correcting action
                // would have a control of its own.
                assert!(line.len() >= 2 && line.iter().all(|s| s.action.ctrl == line[0].action.ctrl), "{:?}", line.iter().map(|s| s.action.ctrl).collect::<Vec<_>>());
            });
        }

        fn off_the_way_objects(order: &[Episode]) -> Vec<usize> {
            order.iter().map(|e| e.object).collect()
        }
    }
}

//! The colours of every picture: the Okabe–Ito palette (distinguishable with the common forms of
//! colour blindness) plus neutral greys. Paths are told apart by dash pattern as well as colour.

use super::drawing::Color;

/// Okabe–Ito vermillion: static obstacles.
pub const OBSTACLE: Color = Color::rgb(0xD5, 0x5E, 0x00);
/// Okabe–Ito bluish green: target objects and their goal regions.
pub const TARGET: Color = Color::rgb(0x00, 0x9E, 0x73);
/// Blue-grey: movable objects that are not targets.
pub const MOVABLE: Color = Color::rgb(0x7B, 0x8D, 0x9E);
/// Okabe–Ito blue: the robot.
pub const ROBOT: Color = Color::rgb(0x00, 0x72, 0xB2);
/// Okabe–Ito orange: transit actions (the robot moves alone), drawn dashed.
pub const TRANSIT: Color = Color::rgb(0xE6, 0x9F, 0x00);
/// Okabe–Ito reddish purple: transfer actions (objects move), drawn solid.
pub const TRANSFER: Color = Color::rgb(0xCC, 0x79, 0xA7);
/// Near black: random actions, drawn dotted.
pub const RANDOM: Color = Color::rgb(0x33, 0x33, 0x33);
/// The mark of an unsolved plan.
pub const UNSOLVED: Color = Color::rgb(0xC0, 0x1C, 0x28);
/// One colour per object path (cycled): dark, distinct from each other and from the kinds'.
pub const PATHS: [Color; 6] = [
    Color::rgb(0x00, 0x5E, 0x45),
    Color::rgb(0x56, 0x3D, 0x7C),
    Color::rgb(0x8C, 0x51, 0x0A),
    Color::rgb(0x1F, 0x4E, 0x79),
    Color::rgb(0x7A, 0x1F, 0x3D),
    Color::rgb(0x4D, 0x4D, 0x4D),
];

pub const BACKGROUND: Color = Color::WHITE;
/// Inside of the workspace.
pub const WORKSPACE_FILL: Color = Color::rgb(0xF3, 0xF3, 0xF1);
pub const WORKSPACE_EDGE: Color = Color::rgb(0x4D, 0x4D, 0x4D);
pub const GRID: Color = Color::rgb(0xE2, 0xE2, 0xDF);
pub const TEXT: Color = Color::rgb(0x22, 0x22, 0x22);
pub const TEXT_MUTED: Color = Color::rgb(0x66, 0x66, 0x66);

/// How far faded (start) poses are mixed with white.
pub const FADE: f64 = 0.62;
/// Fill opacity of goal regions.
pub const GOAL_OPACITY: f32 = 0.18;

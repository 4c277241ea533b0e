//! The drawing description both backends render: a canvas in pixels (x right, y down) holding
//! an ordered list of primitives (polygon, circle, polyline, text), each with a style, a layer
//! name (an SVG group) and a flag that clips it to the plot area.

/// An sRGB colour with straight (not premultiplied) alpha in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Color {
    pub r: u8,
    pub g: u8,
    pub b: u8,
    pub a: f32,
}

impl Color {
    pub const WHITE: Color = Color::rgb(255, 255, 255);
    pub const BLACK: Color = Color::rgb(0, 0, 0);

    pub const fn rgb(r: u8, g: u8, b: u8) -> Color {
        Color { r, g, b, a: 1.0 }
    }

    /// The same colour with opacity `a`.
    pub const fn alpha(self, a: f32) -> Color {
        Color { a, ..self }
    }

    /// Mixed with white: `t = 0` keeps the colour, `t = 1` is white (opaque tints for faded
    /// poses, so overlapping parts do not darken each other).
    pub fn tint(self, t: f64) -> Color {
        let m = |c: u8| (c as f64 + (255.0 - c as f64) * t).round().clamp(0.0, 255.0) as u8;
        Color { r: m(self.r), g: m(self.g), b: m(self.b), a: self.a }
    }

    /// Mixed with black: `t = 0` keeps the colour, `t = 1` is black.
    pub fn shade(self, t: f64) -> Color {
        let m = |c: u8| (c as f64 * (1.0 - t)).round().clamp(0.0, 255.0) as u8;
        Color { r: m(self.r), g: m(self.g), b: m(self.b), a: self.a }
    }

    /// `#rrggbb` (alpha is written separately as an opacity).
    pub fn hex(&self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
    }
}

/// An outline: colour, width in pixels and an optional dash pattern (on, off, ... in pixels).
#[derive(Clone, Debug, PartialEq)]
pub struct Stroke {
    pub color: Color,
    pub width: f64,
    pub dash: Vec<f64>,
}

impl Stroke {
    pub fn solid(color: Color, width: f64) -> Stroke {
        Stroke { color, width, dash: Vec::new() }
    }
    pub fn dashed(color: Color, width: f64, on: f64, off: f64) -> Stroke {
        Stroke { color, width, dash: vec![on, off] }
    }
}

/// Fill and outline of a primitive; for text `fill` is the text colour and `stroke` a halo
/// drawn behind the glyphs.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Style {
    pub fill: Option<Color>,
    pub stroke: Option<Stroke>,
}

impl Style {
    pub fn fill(color: Color) -> Style {
        Style { fill: Some(color), stroke: None }
    }
    pub fn stroke(stroke: Stroke) -> Style {
        Style { fill: None, stroke: Some(stroke) }
    }
    pub fn filled_outlined(fill: Color, stroke: Stroke) -> Style {
        Style { fill: Some(fill), stroke: Some(stroke) }
    }
}

/// Horizontal alignment of text at its anchor point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    Start,
    Middle,
    End,
}

/// One primitive, in pixel coordinates.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A closed polygon.
    Polygon(Vec<[f64; 2]>),
    Circle { center: [f64; 2], radius: f64 },
    /// An open polyline (never filled).
    Polyline(Vec<[f64; 2]>),
    /// A single line of text; `at` is on the baseline, `size` is the font size (em) in pixels.
    Text { at: [f64; 2], text: String, size: f64, anchor: Anchor, bold: bool },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    pub shape: Shape,
    pub style: Style,
    /// What the primitive belongs to ("obstacles", "robot", "legend", ...): an SVG group.
    pub layer: &'static str,
    /// Clipped to [`Drawing::clip`] (the plot area) when true.
    pub clipped: bool,
}

/// A whole picture: canvas size, background, plot clip rectangle and primitives in paint order.
#[derive(Clone, Debug, PartialEq)]
pub struct Drawing {
    pub width: u32,
    pub height: u32,
    pub background: Color,
    /// The plot area (x, y, width, height) in pixels.
    pub clip: [f64; 4],
    pub items: Vec<Item>,
}

impl Drawing {
    pub fn new(width: u32, height: u32, background: Color, clip: [f64; 4]) -> Drawing {
        Drawing { width, height, background, clip, items: Vec::new() }
    }

    /// Adds a primitive clipped to the plot area.
    pub fn plot(&mut self, layer: &'static str, shape: Shape, style: Style) {
        self.items.push(Item { shape, style, layer, clipped: true });
    }

    /// Adds a primitive outside the plot clip (legend, title, scale bar).
    pub fn overlay(&mut self, layer: &'static str, shape: Shape, style: Style) {
        self.items.push(Item { shape, style, layer, clipped: false });
    }

    /// Adds a line of text outside the plot clip.
    #[allow(clippy::too_many_arguments)]
    pub fn text(&mut self, layer: &'static str, at: [f64; 2], text: impl Into<String>, size: f64, anchor: Anchor, bold: bool, color: Color) {
        self.overlay(layer, Shape::Text { at, text: text.into(), size, anchor, bold }, Style::fill(color));
    }
}

/// Estimated advance of a text line in pixels (0.6 em a character: exact for the raster
/// backend's monospaced font, a little generous for SVG sans-serif), for layout.
pub fn text_width(text: &str, size: f64) -> f64 {
    text.chars().count() as f64 * 0.6 * size
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tint_and_shade_reach_white_and_black() {
        let c = Color::rgb(0, 114, 178);
        assert_eq!(c.tint(1.0), Color::WHITE);
        assert_eq!(c.shade(1.0), Color::BLACK);
        assert_eq!(c.tint(0.0), c);
        assert_eq!(c.hex(), "#0072b2");
    }
}

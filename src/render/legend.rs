//! Annotations outside the plot: the legend (a swatch and a label per kind of thing shown), the
//! scale bar and the top strip (title, animation clock).

use super::drawing::{Anchor, Color, Drawing, Shape, Stroke, Style};
use super::layout::Layout;
use super::palette;
use super::view::length_label;

/// What a legend entry's swatch looks like.
#[derive(Clone, Debug, PartialEq)]
pub enum Swatch {
    /// A small rectangle.
    Area { fill: Option<Color>, stroke: Option<Stroke> },
    /// A short line.
    Line { stroke: Stroke },
}

#[derive(Clone, Debug, PartialEq)]
pub struct LegendEntry {
    pub label: String,
    pub swatch: Swatch,
}

impl LegendEntry {
    pub fn area(label: &str, fill: Option<Color>, stroke: Option<Stroke>) -> LegendEntry {
        LegendEntry { label: label.into(), swatch: Swatch::Area { fill, stroke } }
    }
    pub fn line(label: &str, stroke: Stroke) -> LegendEntry {
        LegendEntry { label: label.into(), swatch: Swatch::Line { stroke } }
    }
}

/// Draws the legend entries and the scale bar where the layout put them.
pub fn draw_legend(d: &mut Drawing, layout: &Layout, entries: &[LegendEntry]) {
    let f = layout.legend_font();
    let (sw, gap) = (layout.swatch_width(), layout.swatch_gap());
    // Text baseline a little below the row centre (cap height is about 0.7 em).
    let baseline = |cy: f64| cy + 0.36 * f;

    // Scale bar: a bar with end ticks, the length to its right.
    let [x, cy] = layout.scale_bar;
    let len = layout.scale_bar_px();
    let s = Stroke::solid(palette::TEXT, 1.4 * layout.line);
    let tick = 0.35 * f;
    d.overlay("scale-bar", Shape::Polyline(vec![[x, cy - tick], [x, cy + tick * 0.6], [x + len, cy + tick * 0.6], [x + len, cy - tick]]), Style::stroke(s));
    d.text("scale-bar", [x + len + gap, baseline(cy)], length_label(layout.grid), f, Anchor::Start, false, palette::TEXT);

    for (e, &[x, cy]) in entries.iter().zip(&layout.legend) {
        match &e.swatch {
            Swatch::Area { fill, stroke } => {
                let h = 0.8 * f;
                let r = vec![[x, cy - h / 2.0], [x + sw, cy - h / 2.0], [x + sw, cy + h / 2.0], [x, cy + h / 2.0]];
                d.overlay("legend", Shape::Polygon(r), Style { fill: *fill, stroke: stroke.clone() });
            }
            Swatch::Line { stroke } => {
                d.overlay("legend", Shape::Polyline(vec![[x, cy], [x + sw, cy]]), Style::stroke(stroke.clone()));
            }
        }
        d.text("legend", [x + sw + gap, baseline(cy)], e.label.clone(), f, Anchor::Start, false, palette::TEXT);
    }
}

/// The top strip: the title (centred, or left when there is a clock) and the clock (right).
pub fn draw_top_strip(d: &mut Drawing, layout: &Layout, title: Option<&str>, clock: Option<&str>) {
    let Some(y) = layout.top_baseline else { return };
    let f = 1.05 * layout.font;
    if let Some(t) = title {
        if clock.is_some() {
            d.text("title", [layout.edges[0], y], t, f, Anchor::Start, true, palette::TEXT);
        } else {
            d.text("title", [(layout.edges[0] + layout.edges[1]) / 2.0, y], t, f, Anchor::Middle, true, palette::TEXT);
        }
    }
    if let Some(c) = clock {
        d.text("clock", [layout.edges[1], y], c, 0.9 * layout.font, Anchor::End, false, palette::TEXT_MUTED);
    }
}

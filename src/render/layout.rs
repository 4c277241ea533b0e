//! Where everything goes on the canvas: sizes that scale with the picture width, the plot area
//! (the workspace plus a margin, one scale for x and y), an optional strip on top for the title
//! and the animation clock, and the legend rows below the plot with the scale bar first.

use super::drawing::text_width;
use super::legend::LegendEntry;
use super::view::{length_label, nice_length, View};
use crate::scene::Region;

/// Font size as a fraction of the picture width: 25 px in a 1200 px picture, about 7.5 pt
/// when it is printed 5 in wide.
const FONT_PER_WIDTH: f64 = 1.0 / 48.0;
/// Base line width as a fraction of the picture width.
const LINE_PER_WIDTH: f64 = 1.0 / 520.0;

/// The base line width of a picture `width_px` wide.
pub fn line_width(width_px: u32) -> f64 {
    (width_px as f64 * LINE_PER_WIDTH).max(0.75)
}

#[derive(Clone, Debug)]
pub struct Layout {
    pub width: u32,
    pub height: u32,
    /// Base font size (em), pixels.
    pub font: f64,
    /// Base line width, pixels.
    pub line: f64,
    pub pad: f64,
    pub view: View,
    /// Baseline of the top strip (title left or centred, clock right), when there is one.
    pub top_baseline: Option<f64>,
    /// Spacing of the background grid and length of the scale bar, metres.
    pub grid: f64,
    /// Left end (x, centre y) of the scale bar, pixels.
    pub scale_bar: [f64; 2],
    /// Per legend entry: left end of its swatch (x, centre y), pixels.
    pub legend: Vec<[f64; 2]>,
    /// The workspace's left and right edges (x, pixels): the legend and the top strip align
    /// with them.
    pub edges: [f64; 2],
}

impl Layout {
    pub fn swatch_width(&self) -> f64 {
        1.7 * self.font
    }
    pub fn swatch_gap(&self) -> f64 {
        0.45 * self.font
    }
    pub fn legend_font(&self) -> f64 {
        0.82 * self.font
    }
    pub fn scale_bar_px(&self) -> f64 {
        self.view.len(self.grid)
    }

    /// Lays out a picture `width_px` wide of the workspace with these legend entries.
    pub fn new(workspace: &Region, width_px: u32, top_strip: bool, entries: &[LegendEntry]) -> Layout {
        let w = width_px as f64;
        let font = (w * FONT_PER_WIDTH).max(8.0);
        let line = line_width(width_px);
        let pad = 0.9 * font;

        let (lo, hi) = workspace.bounds();
        let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-3);
        let margin = (0.035 * span).max(0.02);
        let (min, max) = ([lo[0] - margin, lo[1] - margin], [hi[0] + margin, hi[1] + margin]);

        let strip = if top_strip { 2.0 * font } else { 0.0 };
        let top_baseline = top_strip.then_some(pad + 1.25 * font);
        let view = View::fit_width(min, max, [pad, pad + strip], w - 2.0 * pad);
        let grid = nice_length((max[0] - min[0]) / 8.0);

        // Legend rows below the plot: the scale bar, then the entries, wrapping at the width.
        let legend_font = 0.82 * font;
        let row_h = 1.75 * font;
        let spacing = 1.5 * font;
        let (swatch_w, swatch_gap) = (1.7 * font, 0.45 * font);
        let top = pad + strip + view.height_px() + 0.55 * font;
        // Aligned with the workspace's edges.
        let left = view.px([lo[0], 0.0])[0];
        let right = view.px([hi[0], 0.0])[0];
        let mut x = left;
        let mut row = 0usize;
        let center = |row: usize| top + (row as f64 + 0.5) * row_h;
        let bar_w = view.len(grid) + swatch_gap + text_width(&length_label(grid), legend_font);
        let scale_bar = [x, center(0)];
        x += bar_w + spacing;
        let mut legend = Vec::with_capacity(entries.len());
        for e in entries {
            let item_w = swatch_w + swatch_gap + text_width(&e.label, legend_font);
            if x + item_w > right && x > left {
                row += 1;
                x = left;
            }
            legend.push([x, center(row)]);
            x += item_w + spacing;
        }
        let height = (top + (row as f64 + 1.0) * row_h + 0.45 * pad).ceil();
        Layout { width: width_px, height: height as u32, font, line, pad, view, top_baseline, grid, scale_bar, legend, edges: [left, right] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Pose2;
    use crate::render::legend::Swatch;

    #[test]
    fn plot_keeps_the_workspace_aspect_and_legend_wraps() {
        let ws = Region::Rect { frame: Pose2::new(0.5, 0.0, 0.0), half: [1.0, 0.6] };
        let entries: Vec<LegendEntry> =
            (0..12).map(|i| LegendEntry { label: format!("entry number {i}"), swatch: Swatch::Line { stroke: crate::render::drawing::Stroke::solid(crate::render::drawing::Color::BLACK, 1.0) } }).collect();
        let l = Layout::new(&ws, 1200, false, &entries);
        let v = &l.view;
        assert!((v.width_px() / v.height_px() - (2.0 + 2.0 * 0.07) / (1.2 + 2.0 * 0.07)).abs() < 1e-9);
        assert_eq!(l.width, 1200);
        // Every entry inside the canvas, several rows used.
        assert!(l.legend.iter().all(|p| p[0] >= 0.0 && p[0] < 1200.0 && p[1] < l.height as f64));
        assert!(l.legend.last().unwrap()[1] > l.legend[0][1]);
        assert_eq!(l.grid, 0.2);
    }
}

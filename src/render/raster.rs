//! The raster backend: a [`Drawing`] painted with `tiny-skia` (anti-aliased), for PNG files and
//! GIF frames. Text uses the compiled-in bitmap font of [`super::font`] (monospaced, printable
//! ASCII), so the pictures look the same on every machine.

use super::drawing::{Color, Drawing, Shape, Stroke};
use super::font;
use tiny_skia::{FillRule, LineCap, LineJoin, Mask, Paint, PathBuilder, Pixmap, Rect, StrokeDash, Transform};

fn paint(c: Color) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(c.r, c.g, c.b, (c.a.clamp(0.0, 1.0) * 255.0).round() as u8);
    p.anti_alias = true;
    p
}

fn skia_stroke(s: &Stroke, closed: bool) -> tiny_skia::Stroke {
    let mut st = tiny_skia::Stroke { width: s.width as f32, ..Default::default() };
    st.line_join = if closed { LineJoin::Miter } else { LineJoin::Round };
    st.line_cap = if closed || s.dash.is_empty() { LineCap::Round } else { LineCap::Butt };
    st.miter_limit = 4.0;
    if s.dash.len() >= 2 && s.dash.len() % 2 == 0 {
        st.dash = StrokeDash::new(s.dash.iter().map(|&d| d as f32).collect(), 0.0);
    }
    st
}

fn poly_path(ps: &[[f64; 2]], close: bool) -> Option<tiny_skia::Path> {
    let mut b = PathBuilder::new();
    let (first, rest) = ps.split_first()?;
    b.move_to(first[0] as f32, first[1] as f32);
    for p in rest {
        b.line_to(p[0] as f32, p[1] as f32);
    }
    if close {
        b.close();
    }
    b.finish()
}

/// Paints the drawing into a new pixmap of its size.
///
/// # Panics
/// Never for sizes the public API accepts (a zero-sized canvas is refused before this).
pub fn rasterize(d: &Drawing) -> Pixmap {
    let mut pm = Pixmap::new(d.width.max(1), d.height.max(1)).expect("canvas size is validated");
    let bg = d.background;
    pm.fill(tiny_skia::Color::from_rgba8(bg.r, bg.g, bg.b, (bg.a * 255.0).round() as u8));
    let mut clip = Mask::new(pm.width(), pm.height()).expect("same size as the canvas");
    if let Some(r) = Rect::from_xywh(d.clip[0] as f32, d.clip[1] as f32, d.clip[2] as f32, d.clip[3] as f32) {
        clip.fill_path(&PathBuilder::from_rect(r), FillRule::Winding, true, Transform::identity());
    }
    for item in &d.items {
        let mask = if item.clipped { Some(&clip) } else { None };
        let (path, closed) = match &item.shape {
            Shape::Polygon(ps) => (poly_path(ps, true), true),
            Shape::Polyline(ps) => (poly_path(ps, false), false),
            Shape::Circle { center, radius } => (PathBuilder::from_circle(center[0] as f32, center[1] as f32, *radius as f32), true),
            Shape::Text { at, text, size, anchor, bold } => {
                if let Some(h) = &item.style.stroke {
                    // A halo: the text in the halo colour around a small circle.
                    let r = h.width / 2.0;
                    for k in 0..8 {
                        let t = k as f64 * std::f64::consts::FRAC_PI_4;
                        let p = [at[0] + r * t.cos(), at[1] + r * t.sin()];
                        font::draw_text(&mut pm, p, text, *size, *anchor, *bold, h.color, mask);
                    }
                }
                if let Some(c) = item.style.fill {
                    font::draw_text(&mut pm, *at, text, *size, *anchor, *bold, c, mask);
                }
                continue;
            }
        };
        let Some(path) = path else { continue };
        if closed {
            if let Some(f) = item.style.fill {
                pm.fill_path(&path, &paint(f), FillRule::Winding, Transform::identity(), mask);
            }
        }
        if let Some(s) = &item.style.stroke {
            if s.width > 0.0 {
                pm.stroke_path(&path, &paint(s.color), &skia_stroke(s, closed), Transform::identity(), mask);
            }
        }
    }
    pm
}

/// Straight-alpha RGBA bytes of a pixmap.
pub fn rgba(pm: &Pixmap) -> Vec<u8> {
    pm.clone().take_demultiplied()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::drawing::Style;

    #[test]
    fn clipped_items_stay_inside_the_plot() {
        let mut d = Drawing::new(100, 100, Color::WHITE, [0.0, 0.0, 50.0, 100.0]);
        d.plot("x", Shape::Polygon(vec![[0.0, 0.0], [100.0, 0.0], [100.0, 100.0], [0.0, 100.0]]), Style::fill(Color::BLACK));
        d.overlay("y", Shape::Circle { center: [75.0, 75.0], radius: 10.0 }, Style::fill(Color::rgb(255, 0, 0)));
        let pm = rasterize(&d);
        assert_eq!(pm.pixel(25, 50).unwrap().red(), 0);
        assert_eq!(pm.pixel(75, 20).unwrap().red(), 255, "the clipped square leaked");
        let c = pm.pixel(75, 75).unwrap();
        assert_eq!((c.red(), c.green()), (255, 0));
    }
}

//! The SVG backend: a [`Drawing`] as hand-written SVG 1.1 text. Each run of primitives of one
//! layer becomes a `<g class="LAYER">` (so a figure can be restyled in an editor), axis-aligned
//! rectangles are written as `<rect>`, and text uses a sans-serif font.

use super::drawing::{Anchor, Color, Drawing, Item, Shape, Style};
use std::fmt::Write;

/// A number with at most three decimals, without trailing zeros.
fn num(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

fn escape(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            '&' => "&amp;".into(),
            '<' => "&lt;".into(),
            '>' => "&gt;".into(),
            '"' => "&quot;".into(),
            c if (c as u32) < 0x20 => " ".into(),
            c => c.to_string(),
        })
        .collect()
}

fn color_attrs(out: &mut String, what: &str, c: Option<Color>) {
    match c {
        None => {
            let _ = write!(out, " {what}=\"none\"");
        }
        Some(c) => {
            let _ = write!(out, " {what}=\"{}\"", c.hex());
            if c.a < 1.0 {
                let _ = write!(out, " {what}-opacity=\"{}\"", num((c.a as f64 * 1000.0).round() / 1000.0));
            }
        }
    }
}

fn style_attrs(out: &mut String, style: &Style, closed: bool) {
    color_attrs(out, "fill", if closed { style.fill } else { None });
    match &style.stroke {
        None => out.push_str(" stroke=\"none\""),
        Some(s) => {
            color_attrs(out, "stroke", Some(s.color));
            let _ = write!(out, " stroke-width=\"{}\"", num(s.width));
            if !s.dash.is_empty() {
                let d: Vec<String> = s.dash.iter().map(|&v| num(v)).collect();
                let _ = write!(out, " stroke-dasharray=\"{}\"", d.join(" "));
            }
            out.push_str(if closed { " stroke-linejoin=\"miter\"" } else { " stroke-linejoin=\"round\"" });
            if !closed {
                out.push_str(if s.dash.is_empty() { " stroke-linecap=\"round\"" } else { " stroke-linecap=\"butt\"" });
            }
        }
    }
}

fn points(ps: &[[f64; 2]]) -> String {
    ps.iter().map(|p| format!("{},{}", num(p[0]), num(p[1]))).collect::<Vec<_>>().join(" ")
}

/// The rectangle (x, y, w, h) of an axis-aligned 4-corner polygon.
fn as_rect(ps: &[[f64; 2]]) -> Option<[f64; 4]> {
    if ps.len() != 4 {
        return None;
    }
    let xs: Vec<f64> = ps.iter().map(|p| p[0]).collect();
    let ys: Vec<f64> = ps.iter().map(|p| p[1]).collect();
    let (x0, x1) = (xs.iter().copied().fold(f64::INFINITY, f64::min), xs.iter().copied().fold(f64::NEG_INFINITY, f64::max));
    let (y0, y1) = (ys.iter().copied().fold(f64::INFINITY, f64::min), ys.iter().copied().fold(f64::NEG_INFINITY, f64::max));
    let on_edge = |v: f64, a: f64, b: f64| (v - a).abs() < 1e-6 || (v - b).abs() < 1e-6;
    let corners_ok = ps.iter().all(|p| on_edge(p[0], x0, x1) && on_edge(p[1], y0, y1));
    // Consecutive corners must share an x or a y (no bow-tie).
    let edges_ok = (0..4).all(|i| {
        let (a, b) = (ps[i], ps[(i + 1) % 4]);
        ((a[0] - b[0]).abs() < 1e-6) != ((a[1] - b[1]).abs() < 1e-6)
    });
    (corners_ok && edges_ok).then_some([x0, y0, x1 - x0, y1 - y0])
}

fn item(out: &mut String, it: &Item) {
    match &it.shape {
        Shape::Polygon(ps) => {
            if let Some(r) = as_rect(ps) {
                let _ = write!(out, "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"", num(r[0]), num(r[1]), num(r[2]), num(r[3]));
            } else {
                let _ = write!(out, "<polygon points=\"{}\"", points(ps));
            }
            style_attrs(out, &it.style, true);
        }
        Shape::Polyline(ps) => {
            let _ = write!(out, "<polyline points=\"{}\"", points(ps));
            style_attrs(out, &it.style, false);
        }
        Shape::Circle { center, radius } => {
            let _ = write!(out, "<circle cx=\"{}\" cy=\"{}\" r=\"{}\"", num(center[0]), num(center[1]), num(*radius));
            style_attrs(out, &it.style, true);
        }
        Shape::Text { at, text, size, anchor, bold } => {
            let anchor = match anchor {
                Anchor::Start => "start",
                Anchor::Middle => "middle",
                Anchor::End => "end",
            };
            let _ = write!(out, "<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"{anchor}\"", num(at[0]), num(at[1]), num(*size));
            if *bold {
                out.push_str(" font-weight=\"bold\"");
            }
            color_attrs(out, "fill", Some(it.style.fill.unwrap_or(Color::BLACK)));
            if let Some(h) = &it.style.stroke {
                color_attrs(out, "stroke", Some(h.color));
                let _ = write!(out, " stroke-width=\"{}\" stroke-linejoin=\"round\" paint-order=\"stroke\"", num(h.width));
            }
            let _ = writeln!(out, ">{}</text>", escape(text));
            return;
        }
    }
    out.push_str("/>\n");
}

/// The drawing as a standalone SVG document.
pub fn to_svg(d: &Drawing) -> String {
    let mut out = String::new();
    let (w, h) = (d.width, d.height);
    let _ = writeln!(out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"Helvetica, Arial, 'DejaVu Sans', sans-serif\">"
    );
    let c = d.clip;
    let _ = writeln!(out, "<defs><clipPath id=\"plot\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath></defs>", num(c[0]), num(c[1]), num(c[2]), num(c[3]));
    let mut bg = String::new();
    color_attrs(&mut bg, "fill", Some(d.background));
    let _ = writeln!(out, "<rect class=\"background\" x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\"{bg}/>");
    let mut open: Option<(&str, bool)> = None;
    for it in &d.items {
        let key = (it.layer, it.clipped);
        if open != Some(key) {
            if open.is_some() {
                out.push_str("</g>\n");
            }
            let clip = if it.clipped { " clip-path=\"url(#plot)\"" } else { "" };
            let _ = writeln!(out, "<g class=\"{}\"{clip}>", escape(it.layer));
            open = Some(key);
        }
        item(&mut out, it);
    }
    if open.is_some() {
        out.push_str("</g>\n");
    }
    out.push_str("</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::drawing::Stroke;

    #[test]
    fn rectangles_circles_text_and_groups() {
        let mut d = Drawing::new(100, 50, Color::WHITE, [0.0, 0.0, 100.0, 50.0]);
        d.plot("workspace", Shape::Polygon(vec![[10.0, 10.0], [90.0, 10.0], [90.0, 40.0], [10.0, 40.0]]), Style::fill(Color::rgb(1, 2, 3)));
        d.plot("goals", Shape::Circle { center: [50.0, 25.0], radius: 5.0 }, Style::stroke(Stroke::dashed(Color::BLACK.alpha(0.5), 1.0, 4.0, 2.0)));
        d.plot("robot", Shape::Polygon(vec![[0.0, 0.0], [5.0, 1.0], [2.0, 6.0]]), Style::fill(Color::BLACK));
        d.text("legend", [1.0, 2.0], "a < b & c", 12.0, Anchor::Middle, true, Color::BLACK);
        let s = to_svg(&d);
        assert!(s.contains("<g class=\"workspace\" clip-path=\"url(#plot)\">\n<rect x=\"10\" y=\"10\" width=\"80\" height=\"30\" fill=\"#010203\""), "{s}");
        assert!(s.contains("<circle cx=\"50\" cy=\"25\" r=\"5\" fill=\"none\" stroke=\"#000000\" stroke-opacity=\"0.5\" stroke-width=\"1\" stroke-dasharray=\"4 2\""), "{s}");
        assert!(s.contains("<polygon points=\"0,0 5,1 2,6\""), "{s}");
        assert!(s.contains(">a &lt; b &amp; c</text>"), "{s}");
        assert_eq!(s.matches("<g ").count(), s.matches("</g>").count());
    }

    #[test]
    fn rotated_squares_stay_polygons() {
        assert!(as_rect(&[[0.0, 1.0], [1.0, 0.0], [2.0, 1.0], [1.0, 2.0]]).is_none());
        assert!(as_rect(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]).is_none());
        assert_eq!(as_rect(&[[0.0, 0.0], [0.0, 2.0], [1.0, 2.0], [1.0, 0.0]]), Some([0.0, 0.0, 1.0, 2.0]));
    }
}

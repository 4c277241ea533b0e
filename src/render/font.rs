//! Text for the raster backend: the pre-rasterised Noto Sans Mono glyphs of the
//! `noto-sans-mono-bitmap` crate (compiled in, so no system font is needed), scaled to the
//! requested size. Printable ASCII only; other characters are drawn as `?`.

use super::drawing::{Anchor, Color};
use noto_sans_mono_bitmap::{get_raster, get_raster_width, FontWeight, RasterHeight};
use tiny_skia::{FilterQuality, Mask, Pixmap, PixmapPaint, PremultipliedColorU8, Transform};

/// The compiled-in raster heights, with the row of their baseline (measured on 'H').
const RASTERS: [(RasterHeight, f64); 4] =
    [(RasterHeight::Size16, 13.0), (RasterHeight::Size20, 16.0), (RasterHeight::Size24, 19.0), (RasterHeight::Size32, 25.0)];

/// Noto Sans Mono advances every glyph by 0.6 em.
const ADVANCE_EM: f64 = 0.6;

fn pick(size: f64, bold: bool) -> (RasterHeight, f64, f64, FontWeight) {
    let weight = if bold { FontWeight::Bold } else { FontWeight::Regular };
    let em = |h: RasterHeight| get_raster_width(weight, h) as f64 / ADVANCE_EM;
    // The smallest raster at least as large as asked (downscaling keeps glyphs sharp), else the
    // largest one scaled up.
    let (h, base) = RASTERS.iter().copied().find(|&(h, _)| em(h) >= size * 0.97).unwrap_or(RASTERS[RASTERS.len() - 1]);
    (h, base, em(h), weight)
}

/// Draws one line of text with its baseline at `at` (pixels).
#[allow(clippy::too_many_arguments)]
pub fn draw_text(pixmap: &mut Pixmap, at: [f64; 2], text: &str, size: f64, anchor: Anchor, bold: bool, color: Color, mask: Option<&Mask>) {
    if text.is_empty() || size.is_nan() || size <= 0.0 || color.a <= 0.0 {
        return;
    }
    let (height, baseline, em, weight) = pick(size, bold);
    let cell = get_raster_width(weight, height);
    let rows = height.val();
    let chars: Vec<char> = text.chars().map(|c| if (' '..='~').contains(&c) { c } else { '?' }).collect();
    let Some(mut glyphs) = Pixmap::new((cell * chars.len()) as u32, rows as u32) else { return };
    let width = glyphs.width() as usize;
    let pixels = glyphs.pixels_mut();
    for (i, &c) in chars.iter().enumerate() {
        let Some(r) = get_raster(c, weight, height) else { continue };
        for (y, row) in r.rows().enumerate() {
            for (x, &v) in row.iter().enumerate() {
                if v == 0 {
                    continue;
                }
                let a = v as f32 / 255.0 * color.a;
                let pm = |c: u8| (c as f32 * a).round() as u8;
                if let Some(p) = PremultipliedColorU8::from_rgba(pm(color.r), pm(color.g), pm(color.b), (a * 255.0).round() as u8) {
                    pixels[y * width + i * cell + x] = p;
                }
            }
        }
    }
    let k = size / em;
    let advance = chars.len() as f64 * cell as f64 * k;
    let x0 = match anchor {
        Anchor::Start => at[0],
        Anchor::Middle => at[0] - advance / 2.0,
        Anchor::End => at[0] - advance,
    };
    let y0 = at[1] - baseline * k;
    let exact = (k - 1.0).abs() < 1e-6;
    let (x0, y0) = if exact { (x0.round(), y0.round()) } else { (x0, y0) };
    let paint = PixmapPaint { quality: if exact { FilterQuality::Nearest } else { FilterQuality::Bicubic }, ..PixmapPaint::default() };
    let t = Transform::from_row(k as f32, 0.0, 0.0, k as f32, x0 as f32, y0 as f32);
    pixmap.draw_pixmap(0, 0, glyphs.as_ref(), &paint, t, mask);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_leaves_ink_above_the_baseline_only_for_capitals() {
        let mut p = Pixmap::new(200, 60).unwrap();
        p.fill(tiny_skia::Color::WHITE);
        draw_text(&mut p, [10.0, 40.0], "HELLO", 20.0, Anchor::Start, false, Color::BLACK, None);
        let dark = |y: u32| (0..200).any(|x| p.pixel(x, y).unwrap().red() < 128);
        assert!(dark(35), "no ink in the capitals");
        assert!(!dark(43), "ink below the baseline");
        assert!(!dark(15), "ink far above the cap height");
        // 5 glyphs of 0.6 em: ink ends near x = 10 + 60.
        let last = (0..200).rev().find(|&x| (0..60).any(|y| p.pixel(x, y).unwrap().red() < 128)).unwrap();
        assert!((60..=72).contains(&last), "text ends at {last}");
    }
}

//! Animated GIF encoding: one global palette (NeuQuant over sample frames, plus the exact
//! colours of large flat areas), and each frame written as only the rectangle that changed,
//! with unchanged pixels transparent, so long plans stay small.

use color_quant::NeuQuant;
use std::collections::HashMap;

/// Palette index kept for "unchanged since the previous frame".
const TRANSPARENT: u8 = 255;

/// Maps straight-alpha RGBA pixels to a fixed palette of at most 255 colours.
pub struct Quantizer {
    palette: Vec<[u8; 3]>,
    cache: HashMap<[u8; 3], u8>,
}

impl Quantizer {
    /// Trains on sample frames (RGBA bytes); `exact` colours get entries of their own.
    pub fn new(samples: &[&[u8]], exact: &[[u8; 3]]) -> Quantizer {
        let mut exact: Vec<[u8; 3]> = exact.to_vec();
        exact.dedup();
        exact.truncate(64);
        let learned = 255 - exact.len();
        let mut pixels = Vec::new();
        for s in samples {
            // Every other pixel is plenty for training and halves the work.
            for px in s.chunks_exact(8) {
                pixels.extend_from_slice(&[px[0], px[1], px[2], 255]);
            }
        }
        if pixels.is_empty() {
            pixels.extend_from_slice(&[255, 255, 255, 255]);
        }
        let nq = NeuQuant::new(10, learned, &pixels);
        let mut palette: Vec<[u8; 3]> = exact.clone();
        palette.extend(nq.color_map_rgb().chunks_exact(3).map(|c| [c[0], c[1], c[2]]));
        let cache = exact.iter().enumerate().map(|(i, &c)| (c, i as u8)).collect();
        Quantizer { palette, cache }
    }

    /// The palette as GIF wants it: 256 RGB triples (the last one is the transparent slot).
    pub fn gif_palette(&self) -> Vec<u8> {
        let mut out: Vec<u8> = self.palette.iter().flatten().copied().collect();
        out.resize(256 * 3, 255);
        out
    }

    fn index(&mut self, c: [u8; 3]) -> u8 {
        if let Some(&i) = self.cache.get(&c) {
            return i;
        }
        let d = |p: &[u8; 3]| {
            let (dr, dg, db) = (p[0] as i32 - c[0] as i32, p[1] as i32 - c[1] as i32, p[2] as i32 - c[2] as i32);
            2 * dr * dr + 4 * dg * dg + 3 * db * db
        };
        let best = (0..self.palette.len()).min_by_key(|&i| d(&self.palette[i])).unwrap_or(0) as u8;
        self.cache.insert(c, best);
        best
    }

    /// Palette indices of an RGBA frame.
    pub fn indices(&mut self, rgba: &[u8]) -> Vec<u8> {
        rgba.chunks_exact(4).map(|p| self.index([p[0], p[1], p[2]])).collect()
    }
}

/// Writes frames one at a time, merging identical consecutive frames into a longer delay.
pub struct GifWriter {
    encoder: gif::Encoder<Vec<u8>>,
    width: usize,
    height: usize,
    previous: Option<Vec<u8>>,
    pending: Option<gif::Frame<'static>>,
}

impl GifWriter {
    pub fn new(width: u16, height: u16, quantizer: &Quantizer) -> Result<GifWriter, gif::EncodingError> {
        let mut encoder = gif::Encoder::new(Vec::new(), width, height, &quantizer.gif_palette())?;
        encoder.set_repeat(gif::Repeat::Infinite)?;
        Ok(GifWriter { encoder, width: width as usize, height: height as usize, previous: None, pending: None })
    }

    /// Adds a frame (palette indices, full canvas) shown for `delay` centiseconds.
    pub fn push(&mut self, indices: Vec<u8>, delay: u16) -> Result<(), gif::EncodingError> {
        assert_eq!(indices.len(), self.width * self.height, "frame of the wrong size");
        let frame = match &self.previous {
            None => Some(gif::Frame {
                width: self.width as u16,
                height: self.height as u16,
                buffer: indices.clone().into(),
                delay,
                ..gif::Frame::default()
            }),
            Some(prev) => changed_rect(prev, &indices, self.width).map(|(x0, y0, x1, y1)| {
                let mut buf = Vec::with_capacity((x1 - x0) * (y1 - y0));
                for y in y0..y1 {
                    for x in x0..x1 {
                        let i = y * self.width + x;
                        buf.push(if indices[i] == prev[i] { TRANSPARENT } else { indices[i] });
                    }
                }
                gif::Frame {
                    left: x0 as u16,
                    top: y0 as u16,
                    width: (x1 - x0) as u16,
                    height: (y1 - y0) as u16,
                    buffer: buf.into(),
                    transparent: Some(TRANSPARENT),
                    dispose: gif::DisposalMethod::Keep,
                    delay,
                    ..gif::Frame::default()
                }
            }),
        };
        match frame {
            None => {
                if let Some(p) = &mut self.pending {
                    p.delay = p.delay.saturating_add(delay);
                }
            }
            Some(f) => {
                if let Some(p) = self.pending.take() {
                    self.encoder.write_frame(&p)?;
                }
                self.pending = Some(f);
                self.previous = Some(indices);
            }
        }
        Ok(())
    }

    /// Holds the last frame `hold` centiseconds longer and returns the file's bytes.
    pub fn finish(mut self, hold: u16) -> Result<Vec<u8>, gif::EncodingError> {
        if let Some(mut p) = self.pending.take() {
            p.delay = p.delay.saturating_add(hold);
            self.encoder.write_frame(&p)?;
        }
        self.encoder.into_inner()
    }
}

/// The bounding rectangle (x0, y0, x1, y1), exclusive ends, of the pixels that differ.
fn changed_rect(a: &[u8], b: &[u8], width: usize) -> Option<(usize, usize, usize, usize)> {
    let rows: Vec<usize> = (0..a.len() / width).filter(|&y| a[y * width..(y + 1) * width] != b[y * width..(y + 1) * width]).collect();
    let (&y0, &y1) = (rows.first()?, rows.last()?);
    let mut x0 = width;
    let mut x1 = 0;
    for y in y0..=y1 {
        let (ra, rb) = (&a[y * width..(y + 1) * width], &b[y * width..(y + 1) * width]);
        if let Some(first) = (0..width).find(|&x| ra[x] != rb[x]) {
            x0 = x0.min(first);
            x1 = x1.max((0..width).rev().find(|&x| ra[x] != rb[x]).unwrap_or(first) + 1);
        }
    }
    Some((x0, y0, x1, y1 + 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_colours_map_to_themselves() {
        let white = [255u8, 255, 255, 255].repeat(100);
        let mut q = Quantizer::new(&[&white], &[[255, 255, 255], [0, 114, 178]]);
        assert_eq!(q.indices(&[255, 255, 255, 255, 0, 114, 178, 255]), vec![0, 1]);
        assert_eq!(q.gif_palette().len(), 768);
    }

    #[test]
    fn only_the_changed_rectangle_is_written() {
        assert_eq!(changed_rect(&[0, 0, 0, 0, 0, 0], &[0, 0, 0, 0, 1, 0], 3), Some((1, 1, 2, 2)));
        assert_eq!(changed_rect(&[1, 2], &[1, 2], 2), None);
    }
}

//! Top-down pictures of a scene or a plan, in world x-y (x right, y up), cropped to the
//! workspace plus a margin: SVG (vector, for papers), PNG and animated GIF.
//!
//! What is drawn: the workspace (with a light grid at the scale bar's spacing); static obstacles
//! in vermillion by their true footprints (boxes rotated by their pose, cylinders and spheres as
//! discs, capsules as stadiums); movable objects by their collision geoms' footprints at their
//! planning pose, targets bluish green, other objects blue-grey; goal regions as translucent
//! fills with a dashed outline and a `goal: NAME` label; the robot by its geoms' footprints. A
//! plan also shows its start arrangement faded, the robot's path through the rest poses (transit
//! dashed orange, transfer solid purple, random dotted black, with arrowheads), thin robot
//! outlines at every intermediate rest pose, the objects' paths and the end arrangement solid.
//! Below the plot are a scale bar and a legend; an optional title sits on top. The colours are
//! the Okabe–Ito palette, and paths differ by dash pattern too, so the pictures survive colour
//! blindness and grey-scale printing.
//!
//! One drawing description ([`drawing::Drawing`]: polygons, circles, polylines, text) is
//! rendered by two backends: hand-written SVG ([`svg`]) and `tiny-skia` ([`raster`]) for PNG and
//! GIF frames. Raster text uses a compiled-in bitmap font (Noto Sans Mono, printable ASCII), so
//! no system font is needed and pictures are identical on every machine; SVG text names
//! Helvetica/Arial/DejaVu Sans and is laid out for a 0.6 em advance.

pub mod animation;
pub mod drawing;
mod error;
#[cfg(feature = "mujoco")]
pub mod figure;
pub mod font;
pub use crate::scene::footprint;
pub mod gif_writer;
pub mod layout;
pub mod legend;
pub mod palette;
pub mod raster;
pub mod svg;
pub mod view;

// Pictures of a loaded scene, and their files (the `mujoco` feature).
#[cfg(feature = "mujoco")]
mod output;

pub use error::RenderError;
#[cfg(feature = "mujoco")]
pub use output::{check_plan, render_crosscheck, render_plan, render_scene};

use std::path::Path;

/// Picture settings. The height follows from the workspace's aspect ratio and the legend.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// Width of the picture in pixels (SVG: its nominal size; text and lines scale with it).
    pub width_px: u32,
    /// GIF: one frame every this many simulation steps of the re-simulated plan.
    pub frame_every_steps: u32,
    /// GIF: frames per second of playback.
    pub fps: u32,
    /// A title drawn above the plot.
    pub title: Option<String>,
}

impl Default for RenderOptions {
    /// 1200 px wide, a GIF frame every 25 steps at 20 fps (real time for a 2 ms timestep).
    fn default() -> Self {
        RenderOptions { width_px: 1200, frame_every_steps: 25, fps: 20, title: None }
    }
}

/// Smallest and largest accepted `width_px`.
pub const WIDTH_RANGE: (u32, u32) = (200, 8000);

/// The output formats, chosen by the file's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Svg,
    Png,
    Gif,
}

impl Format {
    /// The format of `path` from its extension (case-insensitive).
    ///
    /// # Errors
    /// [`RenderError::UnsupportedExtension`] for anything but .svg, .png and .gif.
    pub fn of(path: &Path) -> Result<Format, RenderError> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("svg") => Ok(Format::Svg),
            Some("png") => Ok(Format::Png),
            Some("gif") => Ok(Format::Gif),
            _ => Err(RenderError::UnsupportedExtension { path: path.into() }),
        }
    }
}

#[cfg(test)]
#[cfg(feature = "mujoco")]
mod tests;

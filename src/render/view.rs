//! World x-y (metres, y up) to pixels (y down): a uniform scale onto the plot rectangle.

/// A world rectangle mapped onto a pixel rectangle with one scale for both axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// World bounds shown: (min x, min y), (max x, max y).
    pub min: [f64; 2],
    pub max: [f64; 2],
    /// Top-left pixel of the plot area.
    pub origin: [f64; 2],
    /// Pixels per metre.
    pub scale: f64,
}

impl View {
    /// Maps `min..max` onto a plot `width_px` wide whose top-left corner is `origin`.
    pub fn fit_width(min: [f64; 2], max: [f64; 2], origin: [f64; 2], width_px: f64) -> View {
        let scale = width_px / (max[0] - min[0]);
        View { min, max, origin, scale }
    }

    /// Pixel height of the plot area.
    pub fn height_px(&self) -> f64 {
        (self.max[1] - self.min[1]) * self.scale
    }
    pub fn width_px(&self) -> f64 {
        (self.max[0] - self.min[0]) * self.scale
    }

    /// A world point in pixels.
    pub fn px(&self, p: [f64; 2]) -> [f64; 2] {
        [self.origin[0] + (p[0] - self.min[0]) * self.scale, self.origin[1] + (self.max[1] - p[1]) * self.scale]
    }

    pub fn pts(&self, ps: &[[f64; 2]]) -> Vec<[f64; 2]> {
        ps.iter().map(|&p| self.px(p)).collect()
    }

    /// A world length in pixels.
    pub fn len(&self, metres: f64) -> f64 {
        metres * self.scale
    }

    /// The plot rectangle (x, y, width, height) in pixels.
    pub fn rect(&self) -> [f64; 4] {
        [self.origin[0], self.origin[1], self.width_px(), self.height_px()]
    }
}

/// The largest "nice" length (1, 2 or 5 times a power of ten) not above `target`.
pub fn nice_length(target: f64) -> f64 {
    if !target.is_finite() || target <= 0.0 {
        return 1.0;
    }
    let p = 10f64.powf(target.log10().floor());
    [5.0, 2.0, 1.0].into_iter().map(|m| m * p).find(|&l| l <= target * (1.0 + 1e-9)).unwrap_or(p)
}

/// A length as a label: "5 mm", "10 cm", "2 m".
pub fn length_label(metres: f64) -> String {
    let fmt = |v: f64| {
        if (v - v.round()).abs() < 1e-9 {
            format!("{}", v.round() as i64)
        } else {
            format!("{v:.1}")
        }
    };
    if metres >= 1.0 - 1e-9 {
        format!("{} m", fmt(metres))
    } else if metres >= 0.01 - 1e-12 {
        format!("{} cm", fmt(metres * 100.0))
    } else {
        format!("{} mm", fmt(metres * 1000.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn world_y_up_maps_to_pixel_y_down() {
        let v = View::fit_width([-1.0, 0.0], [1.0, 1.0], [10.0, 20.0], 200.0);
        assert_eq!(v.scale, 100.0);
        assert_eq!(v.px([-1.0, 1.0]), [10.0, 20.0]);
        assert_eq!(v.px([1.0, 0.0]), [210.0, 120.0]);
        assert_eq!(v.height_px(), 100.0);
    }

    #[test]
    fn nice_lengths_and_labels() {
        assert_eq!(nice_length(0.3), 0.2);
        assert_eq!(nice_length(0.1), 0.1);
        assert_eq!(nice_length(0.07), 0.05);
        assert_eq!(nice_length(2.4), 2.0);
        assert_eq!(length_label(0.1), "10 cm");
        assert_eq!(length_label(0.005), "5 mm");
        assert_eq!(length_label(2.0), "2 m");
    }
}

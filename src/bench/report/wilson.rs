//! The Wilson score interval of a binomial proportion (E. B. Wilson, "Probable inference, the
//! law of succession, and statistical inference", J. Am. Stat. Assoc. 22(158):209-212, 1927),
//! the interval the paper's Fig. 2b shades around its success-rate curves.
//!
//! With `p = successes / n`, the interval is the set of true proportions `π` for which the
//! normal score test does not reject, `(p - π)² ≤ z² π (1 - π) / n`; its two roots are
//!
//! ```text
//!            p + z²/(2n)          z           ┌ p (1 - p)     z²  ┐ ½
//! centre = ------------- ,  half = --------- · │ --------- + ---- │
//!            1 + z²/n             1 + z²/n    └     n        4n² ┘
//! ```
//!
//! and `(centre - half, centre + half)`. Unlike the Wald interval `p ± z√(p(1-p)/n)` it never
//! leaves [0, 1] and does not collapse to a point at 0 or n successes: at 0 successes it is
//! `[0, z²/(n + z²)]`, at n successes `[n/(n + z²), 1]`.

/// The two-sided 95 % normal quantile, Φ⁻¹(0.975).
pub const Z95: f64 = 1.959963984540054;

/// The Wilson score interval `(low, high)` for `successes` out of `n` trials at normal quantile
/// `z` (use [`Z95`] for 95 %). Exactly 0 at 0 successes and exactly 1 at `n`; `(0, 1)` when
/// `n == 0` (no trials carry no information).
///
/// # Panics
/// If `successes > n`, or `z` is negative or not finite.
pub fn wilson_interval(successes: u64, n: u64, z: f64) -> (f64, f64) {
    assert!(successes <= n, "wilson_interval: {successes} successes out of {n} trials");
    assert!(z.is_finite() && z >= 0.0, "wilson_interval: z = {z}");
    if n == 0 {
        return (0.0, 1.0);
    }
    let nf = n as f64;
    let p = successes as f64 / nf;
    let z2 = z * z;
    let denom = 1.0 + z2 / nf;
    let centre = (p + z2 / (2.0 * nf)) / denom;
    let half = z / denom * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt();
    let low = if successes == 0 { 0.0 } else { (centre - half).max(0.0) };
    let high = if successes == n { 1.0 } else { (centre + half).min(1.0) };
    (low, high)
}

/// The Wilson 95 % interval ([`Z95`]).
pub fn wilson95(successes: u64, n: u64) -> (f64, f64) {
    wilson_interval(successes, n, Z95)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: (f64, f64), b: (f64, f64), tol: f64) -> bool {
        (a.0 - b.0).abs() < tol && (a.1 - b.1).abs() < tol
    }

    #[test]
    fn known_values() {
        // Values from the closed form, checked independently (Python, same formula) and against
        // the special cases z²/(n+z²) and n/(n+z²).
        let cases: [(u64, u64, f64, (f64, f64)); 7] = [
            (0, 10, Z95, (0.0, 0.277533)),
            (5, 10, Z95, (0.236593, 0.763407)),
            (10, 10, Z95, (0.722467, 1.0)),
            (81, 263, 1.96, (0.255288, 0.366211)),
            (3, 20, Z95, (0.052369, 0.360419)),
            (1, 1, Z95, (0.206549, 1.0)),
            (0, 1, Z95, (0.0, 0.793451)),
        ];
        for (s, n, z, want) in cases {
            let got = wilson_interval(s, n, z);
            assert!(close(got, want, 5e-7), "{s}/{n} z={z}: got {got:?}, want {want:?}");
        }
    }

    #[test]
    fn ends_are_exact_and_closed_forms_hold() {
        for n in [1u64, 2, 7, 10, 100, 10_000] {
            let z2 = Z95 * Z95;
            let (lo, hi) = wilson95(0, n);
            assert_eq!(lo, 0.0);
            assert!((hi - z2 / (n as f64 + z2)).abs() < 1e-12, "n={n}: {hi}");
            let (lo, hi) = wilson95(n, n);
            assert_eq!(hi, 1.0);
            assert!((lo - n as f64 / (n as f64 + z2)).abs() < 1e-12, "n={n}: {lo}");
        }
        assert_eq!(wilson95(0, 0), (0.0, 1.0));
    }

    #[test]
    fn bounds_are_the_roots_of_the_score_test() {
        // (p - π)² = z² π (1 - π) / n at both ends, and p lies inside.
        for (s, n) in [(1u64, 3u64), (4, 9), (17, 40), (99, 100), (250, 1000)] {
            let p = s as f64 / n as f64;
            let (lo, hi) = wilson95(s, n);
            assert!(lo < p && p < hi);
            for pi in [lo, hi] {
                let lhs = (p - pi).powi(2);
                let rhs = Z95 * Z95 * pi * (1.0 - pi) / n as f64;
                assert!((lhs - rhs).abs() < 1e-12, "{s}/{n} at {pi}: {lhs} vs {rhs}");
            }
        }
    }

    #[test]
    fn symmetric_and_shrinking() {
        let (a, b) = wilson95(3, 10);
        let (c, d) = wilson95(7, 10);
        assert!((a - (1.0 - d)).abs() < 1e-12 && (b - (1.0 - c)).abs() < 1e-12);
        let w = |n: u64| {
            let (lo, hi) = wilson95(n / 2, n);
            hi - lo
        };
        assert!(w(10) > w(100) && w(100) > w(1000));
        // z = 0 collapses to the point estimate.
        assert_eq!(wilson_interval(3, 10, 0.0), (0.3, 0.3));
    }

    #[test]
    #[should_panic]
    fn more_successes_than_trials_panics() {
        wilson95(11, 10);
    }
}

//! Latency of guidance queries, as the planner makes them: the generator's `sample_many` for
//! batch sizes 1, the planner's `generator_tries`, 64 and 256 (per call and per sample), and
//! the policy's `action` (one query, batch 1, as the planner asks it).
//!
//! The conditions are random but seeded: object poses in a 2 m square with uniform yaw,
//! desired displacements up to 0.3 m in a uniform direction with a rotation in ±0.5 rad (the
//! range the learned networks are trained for), and physical properties drawn from the datagen
//! ranges (`crate::datagen::Ranges::default()`). Every guidance meets the same conditions.
//! Each (guidance, query, batch) is warmed up first, then called `queries` times, each call
//! timed on its own; the rows give the median and mean of those times.

use crate::datagen::Ranges;
use crate::geometry::Pose2;
use crate::guidance::{ActionLimits, Generator, ObjectQuery, Policy};
use crate::scene::{PhysicalProperties, ShapeKind};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::time::Instant;

/// What to measure.
#[derive(Clone, Debug)]
pub struct LatencySettings {
    /// Timed calls per (guidance, query, batch).
    pub queries: usize,
    /// Untimed calls before them.
    pub warmup: usize,
    /// Generator batch sizes.
    pub batches: Vec<usize>,
    pub seed: u64,
}

impl LatencySettings {
    /// Batch sizes 1, `generator_tries` (the planner's batch), 64 and 256; warm-up of a tenth
    /// of the timed calls (at least 3).
    pub fn new(queries: usize, seed: u64, generator_tries: usize) -> Self {
        let mut batches = vec![1, generator_tries, 64, 256];
        batches.sort_unstable();
        batches.dedup();
        LatencySettings { queries, warmup: (queries / 10).max(3), batches, seed }
    }
}

/// One measured configuration. Times in microseconds.
#[derive(Clone, Debug, Serialize)]
pub struct LatencyRow {
    pub guidance: String,
    /// `generator` or `policy`.
    pub query: String,
    /// Samples per call (1 for the policy).
    pub batch: usize,
    /// Timed calls.
    pub calls: usize,
    pub median_us_per_call: f64,
    pub mean_us_per_call: f64,
    pub median_us_per_sample: f64,
    pub mean_us_per_sample: f64,
}

/// One guidance condition: the object, where it should go, its properties, and a robot pose
/// behind it for the policy.
#[derive(Clone, Copy, Debug)]
struct Condition {
    object: Pose2,
    desired: Pose2,
    properties: PhysicalProperties,
    robot: Pose2,
}

fn log_uniform(rng: &mut ChaCha8Rng, r: [f64; 2]) -> f64 {
    rng.gen_range(r[0].ln()..=r[1].ln()).exp()
}

fn conditions(n: usize, seed: u64) -> Vec<Condition> {
    let r = Ranges::default();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pi = std::f64::consts::PI;
    (0..n)
        .map(|_| {
            let (half_extents, shape) = if rng.gen_bool(r.box_probability) {
                ([rng.gen_range(r.box_half_extent[0]..=r.box_half_extent[1]), rng.gen_range(r.box_half_extent[0]..=r.box_half_extent[1])], ShapeKind::Box)
            } else {
                let rad = rng.gen_range(r.cylinder_radius[0]..=r.cylinder_radius[1]);
                ([rad, rad], ShapeKind::Cylinder)
            };
            let properties = PhysicalProperties { mass: log_uniform(&mut rng, r.mass), friction: log_uniform(&mut rng, r.friction), half_extents, shape };
            let object = Pose2::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0), rng.gen_range(-pi..pi));
            let (bearing, dist) = (rng.gen_range(-pi..pi), rng.gen_range(0.0..0.3));
            let desired = Pose2::new(object.x + dist * f64::cos(bearing), object.y + dist * f64::sin(bearing), object.yaw + rng.gen_range(-0.5..0.5));
            // The robot 5-25 cm behind the object along the push, roughly facing it.
            let back = half_extents[0].max(half_extents[1]) + rng.gen_range(0.05..0.25);
            let robot = Pose2::new(object.x - back * bearing.cos(), object.y - back * bearing.sin(), bearing + rng.gen_range(-0.3..0.3));
            Condition { object, desired, properties, robot }
        })
        .collect()
}

/// Median and mean of durations in seconds, in microseconds.
fn summary(times: &mut [f64]) -> (f64, f64) {
    times.sort_by(f64::total_cmp);
    let n = times.len();
    let median = if n % 2 == 1 { times[n / 2] } else { 0.5 * (times[n / 2 - 1] + times[n / 2]) };
    (median * 1e6, times.iter().sum::<f64>() / n as f64 * 1e6)
}

fn row(guidance: &str, query: &str, batch: usize, times: &mut [f64]) -> LatencyRow {
    let (median, mean) = summary(times);
    LatencyRow {
        guidance: guidance.to_string(),
        query: query.to_string(),
        batch,
        calls: times.len(),
        median_us_per_call: median,
        mean_us_per_call: mean,
        median_us_per_sample: median / batch as f64,
        mean_us_per_sample: mean / batch as f64,
    }
}

/// Times `generator` on `settings.batches` and `policy` on single queries, for every named
/// guidance; rows in the order guidance, generator batches, policy.
///
/// # Panics
/// `settings.queries` or a batch size is 0.
pub fn measure(guidances: &mut [(String, Box<dyn Generator + Send>, Box<dyn Policy + Send>)], limits: &ActionLimits, settings: &LatencySettings) -> Vec<LatencyRow> {
    assert!(settings.queries > 0 && settings.batches.iter().all(|b| *b > 0), "at least one query of at least one sample");
    let conds = conditions(settings.queries.max(settings.warmup).min(4096), settings.seed);
    let at = |i: usize| &conds[i % conds.len()];
    let mut rows = Vec::new();
    for (gi, (name, generator, policy)) in guidances.iter_mut().enumerate() {
        let mut rng = ChaCha8Rng::seed_from_u64(settings.seed ^ 0x9e37_79b9_7f4a_7c15);
        rng.set_stream(gi as u64);
        let mut sink = 0.0;
        for &batch in &settings.batches {
            let mut times = Vec::with_capacity(settings.queries);
            for i in 0..settings.warmup + settings.queries {
                let c = at(i);
                let query = ObjectQuery { object: c.object, desired: c.desired, properties: &c.properties };
                let t = Instant::now();
                let samples = generator.sample_many(&query, batch, &mut rng);
                let dt = t.elapsed().as_secs_f64();
                assert_eq!(samples.len(), batch, "{name} generator: {} samples for a batch of {batch}", samples.len());
                sink += samples[0].x;
                if i >= settings.warmup {
                    times.push(dt);
                }
            }
            rows.push(row(name, "generator", batch, &mut times));
        }
        let mut times = Vec::with_capacity(settings.queries);
        for i in 0..settings.warmup + settings.queries {
            let c = at(i);
            let query = ObjectQuery { object: c.object, desired: c.desired, properties: &c.properties };
            let t = Instant::now();
            let command = policy.action(&c.robot, &query, limits);
            let dt = t.elapsed().as_secs_f64();
            sink += command.duration;
            if i >= settings.warmup {
                times.push(dt);
            }
        }
        rows.push(row(name, "policy", 1, &mut times));
        std::hint::black_box(sink);
    }
    rows
}

/// The Markdown table: one line per guidance, query and batch size.
pub fn table(rows: &[LatencyRow]) -> String {
    let mut s = String::from("| guidance | query | batch | calls | median µs/call | mean µs/call | median µs/sample | mean µs/sample |\n|---|---|---:|---:|---:|---:|---:|---:|\n");
    for r in rows {
        s += &format!(
            "| {} | {} | {} | {} | {:.2} | {:.2} | {:.3} | {:.3} |\n",
            r.guidance, r.query, r.batch, r.calls, r.median_us_per_call, r.mean_us_per_call, r.median_us_per_sample, r.mean_us_per_sample
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::datagen::WorldParts;
    use crate::guidance::{self, eval};
    use crate::planner::PlannerParams;
    use std::path::Path;

    #[test]
    fn every_guidance_gets_a_row_per_batch_and_a_policy_row_with_positive_times() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let parts = WorldParts::for_robot(&root.join("mjcf/robots/gripper.xml"), None).unwrap();
        let scene = parts.build(eval::CLASSES[0].1, "bench-guidance-test").unwrap().scene;
        let fixture = root.join("tests/fixtures/model_tiny");
        let mut guidances = Vec::new();
        for name in ["learned", "simple"] {
            let (g, p) = guidance::build(name, &scene, Some(&fixture), &root.join("models"), guidance::onnx::Selection::DEFAULT).unwrap();
            guidances.push((name.to_string(), g, p));
        }
        let params = PlannerParams::default();
        let limits = ActionLimits { velocity: scene.robot.velocity_limits, duration: [params.min_duration, params.max_duration] };
        let settings = LatencySettings::new(20, 3, params.generator_tries as usize);
        assert_eq!(settings.batches, vec![1, params.generator_tries as usize, 64, 256]);
        let rows = measure(&mut guidances, &limits, &settings);
        let mut expected = Vec::new();
        for g in ["learned", "simple"] {
            for b in &settings.batches {
                expected.push((g.to_string(), "generator".to_string(), *b));
            }
            expected.push((g.to_string(), "policy".to_string(), 1));
        }
        let got: Vec<(String, String, usize)> = rows.iter().map(|r| (r.guidance.clone(), r.query.clone(), r.batch)).collect();
        assert_eq!(got, expected);
        for r in &rows {
            assert_eq!(r.calls, 20);
            for v in [r.median_us_per_call, r.mean_us_per_call, r.median_us_per_sample, r.mean_us_per_sample] {
                assert!(v.is_finite() && v > 0.0, "{r:?}");
            }
            assert!((r.median_us_per_sample * r.batch as f64 - r.median_us_per_call).abs() <= 1e-9 * r.median_us_per_call, "{r:?}");
        }
        // A batch of 256 network samples costs more per call than a single one.
        let learned = |b: usize| rows.iter().find(|r| r.guidance == "learned" && r.query == "generator" && r.batch == b).unwrap().median_us_per_call;
        assert!(learned(256) > learned(1), "{rows:?}");
        let t = table(&rows);
        assert_eq!(t.lines().count(), 2 + rows.len(), "{t}");
        assert!(t.contains("| learned | generator | 256 | 20 |"), "{t}");
    }

    #[test]
    fn conditions_lie_in_the_documented_ranges_and_follow_the_seed() {
        let r = Ranges::default();
        let a = conditions(200, 7);
        for c in &a {
            let p = c.properties;
            assert!(p.mass >= r.mass[0] && p.mass <= r.mass[1] && p.friction >= r.friction[0] && p.friction <= r.friction[1], "{p:?}");
            assert!(p.half_extents.iter().all(|h| (0.03..=0.08).contains(h)), "{p:?}");
            assert!(c.object.position_distance(&c.desired) < 0.3);
        }
        let b = conditions(200, 7);
        assert!(a.iter().zip(&b).all(|(x, y)| x.object == y.object && x.desired == y.desired && x.properties.mass == y.properties.mass));
        assert!(conditions(1, 8)[0].object != a[0].object);
    }

    #[test]
    fn the_median_of_an_even_count_is_the_middle_pair_mean() {
        let (median, mean) = summary(&mut [4e-6, 1e-6, 3e-6, 2e-6]);
        assert!((median - 2.5).abs() < 1e-9 && (mean - 2.5).abs() < 1e-9);
        let (median, _) = summary(&mut [5e-6, 1e-6, 2e-6]);
        assert!((median - 2.0).abs() < 1e-9);
    }
}

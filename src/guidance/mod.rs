//! Guidance for transfer actions: a [`Generator`] of robot manipulation states and a
//! [`Policy`] of robot actions, both conditioned on the object's physical properties.
//! [`simple`] holds the paper's hand-made pair; learned ones plug into the same traits.

#[cfg(feature = "mujoco")]
pub mod eval;
pub mod onnx;
pub mod simple;

use crate::scene::Scene;

use crate::geometry::Pose2;
use crate::scene::PhysicalProperties;
use rand::RngCore;

/// The limits an action must respect: the robot's velocity limits and the duration range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActionLimits {
    /// (min, max) of vx, vy (m/s) and vyaw (rad/s), from the actuators' ctrlrange.
    pub velocity: [[f64; 2]; 3],
    /// (min, max) action duration, seconds.
    pub duration: [f64; 2],
}

impl ActionLimits {
    /// Clamps a velocity command into the limits, scaling the translation uniformly so that
    /// the direction is kept.
    pub fn clamp_velocity(&self, v: [f64; 3]) -> [f64; 3] {
        let mut scale: f64 = 1.0;
        for k in 0..2 {
            let lim = if v[k] >= 0.0 { self.velocity[k][1] } else { -self.velocity[k][0] };
            if v[k].abs() > lim {
                scale = scale.min(lim / v[k].abs());
            }
        }
        let yaw = v[2].clamp(self.velocity[2][0], self.velocity[2][1]);
        [v[0] * scale, v[1] * scale, yaw]
    }
    pub fn clamp_duration(&self, d: f64) -> f64 {
        d.clamp(self.duration[0], self.duration[1])
    }
}

/// A robot action before discretisation: world-frame velocity and duration in seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command {
    pub ctrl: [f64; 3],
    pub duration: f64,
}

/// What a guidance query is about: one object, where it is and where it should go.
#[derive(Clone, Copy, Debug)]
pub struct ObjectQuery<'a> {
    pub object: Pose2,
    pub desired: Pose2,
    pub properties: &'a PhysicalProperties,
}

/// Proposes robot states from which object `query.object` can be pushed towards
/// `query.desired` in one action (the paper's QUERYGENERATOR). World frame in, world frame out.
pub trait Generator {
    fn sample(&mut self, query: &ObjectQuery, rng: &mut dyn RngCore) -> Pose2;

    /// Several samples for one query (learned generators batch them in one network call).
    fn sample_many(&mut self, query: &ObjectQuery, n: usize, rng: &mut dyn RngCore) -> Vec<Pose2> {
        (0..n).map(|_| self.sample(query, rng)).collect()
    }

    fn name(&self) -> &str;
}

/// The action that pushes the object towards its desired state from robot state `robot`
/// (the paper's QUERYPOLICY). Deterministic.
pub trait Policy {
    fn action(&mut self, robot: &Pose2, query: &ObjectQuery, limits: &ActionLimits) -> Command;

    fn name(&self) -> &str;
}

/// Where learned models live by default: `models/` of the nudge checkout (compile time), or
/// `NUDGE_MODELS`.
pub fn default_models_root() -> std::path::PathBuf {
    std::env::var_os("NUDGE_MODELS").map(Into::into).unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models"))
}

/// Which guidance `nudge plan` uses when none is named: learned when a model folder for the
/// scene's robot exists under `models_root`, else simple.
pub fn default_name(scene: &Scene, models_root: &std::path::Path) -> &'static str {
    if onnx::find_for_robot(models_root, scene).is_some() {
        "learned"
    } else {
        "simple"
    }
}

/// The guidance names every command accepts: the two pairs, and `GENERATOR/POLICY` mixes.
/// Generators: `simple`, `learned` (the GAN's proposals, selected by the forward models;
/// objects far outside the training range go to the simple generator), `gan` (the GAN's
/// samples as they come, for any object: the paper's generator); policies: `simple`, `learned`
/// (the DPG network's action refined under the forward models, the same range rule), `dpg`
/// (the network's action as it comes: the paper's policy). The mixes tell which half of a
/// pair makes a difference.
pub const NAMES: [&str; 11] = ["simple", "learned", "gan/dpg", "gan/learned", "learned/dpg", "learned/simple", "gan/simple", "simple/learned", "simple/dpg", "simple/simple", "learned/learned"];

/// Splits a guidance name into (generator, policy) kinds: `simple` -> (simple, simple),
/// `gan/learned` -> (gan, learned).
///
/// # Errors
/// A name that is not one of [`NAMES`].
pub fn parse_name(name: &str) -> Result<(&str, &str), String> {
    let (g, p) = name.split_once('/').unwrap_or((name, name));
    let generator = ["simple", "learned", "gan"].contains(&g) && (name.contains('/') || g != "gan");
    let policy = ["simple", "learned", "dpg"].contains(&p) && (name.contains('/') || p != "dpg");
    if generator && policy {
        Ok((g, p))
    } else {
        Err(format!("guidance '{name}': expected simple, learned or GENERATOR/POLICY (generator simple, learned or gan; policy simple, learned or dpg)"))
    }
}

/// Builds the named guidance for a scene's robot ([`NAMES`]): `simple`, or `learned` from
/// `models` (a model folder) or else the folder under `models_root` trained for this robot, or
/// a `GENERATOR/POLICY` mix. `selection` is the learned generator's choice among the cGAN's
/// states (`learned` only; `gan` takes them as they come).
///
/// # Errors
/// An unknown name, or learned guidance whose models are missing, broken or for another robot.
pub fn build(name: &str, scene: &Scene, models: Option<&std::path::Path>, models_root: &std::path::Path, selection: onnx::Selection) -> Result<(Box<dyn Generator + Send>, Box<dyn Policy + Send>), String> {
    let (generator_kind, policy_kind) = parse_name(name)?;
    let learned = if generator_kind != "simple" || policy_kind != "simple" {
        let dir = match models {
            Some(d) => d.to_path_buf(),
            None => onnx::find_for_robot(models_root, scene).ok_or_else(|| {
                format!("--guidance {name}: no model under {} was trained for this scene's robot (train one: README, \"Learned guidance\")", models_root.display())
            })?,
        };
        Some(onnx::load(&dir, scene).map_err(|e| e.to_string())?)
    } else {
        None
    };
    let (learned_generator, learned_policy) = match learned {
        Some((g, p)) => (Some(g), Some(p)),
        None => (None, None),
    };
    let generator: Box<dyn Generator + Send> = match learned_generator.filter(|_| generator_kind != "simple") {
        Some(mut g) => {
            g.set_selection((generator_kind == "learned").then_some(selection))?;
            g.set_guard(generator_kind == "learned");
            Box::new(g)
        }
        None => Box::new(simple::SimpleGenerator::new(scene.robot.push_face)),
    };
    let policy: Box<dyn Policy + Send> = match learned_policy.filter(|_| policy_kind != "simple") {
        Some(mut p) => {
            p.set_refinement(policy_kind == "learned")?;
            p.set_guard(policy_kind == "learned");
            Box::new(p)
        }
        None => Box::new(simple::SimplePolicy),
    };
    Ok((generator, policy))
}

/// The model folder the named guidance loads its networks from: `models` when given, else the
/// folder under `models_root` trained for the scene's robot; `None` for guidance with no
/// learned half (`simple`) or an unknown name.
pub fn model_folder(name: &str, scene: &Scene, models: Option<&std::path::Path>, models_root: &std::path::Path) -> Option<std::path::PathBuf> {
    let (generator, policy) = parse_name(name).ok()?;
    if generator == "simple" && policy == "simple" {
        return None;
    }
    match models {
        Some(d) => Some(d.to_path_buf()),
        None => onnx::find_for_robot(models_root, scene),
    }
}

/// The guidance a finished search used, for its plan: `name` when the search asked the
/// generator or the policy anything, else `none` (rrt asks neither, nor does a search that
/// never needed a transfer).
pub fn used_name(name: &str, generator_queries: u64, policy_queries: u64) -> String {
    if generator_queries + policy_queries == 0 {
        "none".to_string()
    } else {
        name.to_string()
    }
}

/// What a user should know about the named guidance on this scene: one line per object that
/// lies outside the learned model's training range (and so gets the simple pair where the
/// guidance says `learned`). Empty when neither half is `learned`, or when the model cannot be
/// found (`build` reports that).
pub fn notes(name: &str, scene: &Scene, models: Option<&std::path::Path>, models_root: &std::path::Path) -> Vec<String> {
    let Ok((generator, policy)) = parse_name(name) else { return Vec::new() };
    if generator != "learned" && policy != "learned" {
        return Vec::new();
    }
    let dir = match models {
        Some(d) => Some(d.to_path_buf()),
        None => onnx::find_for_robot(models_root, scene),
    };
    dir.and_then(|d| onnx::objects_outside_domain(&d, scene).ok()).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn guidance_names_split_into_generator_and_policy() {
        assert_eq!(parse_name("simple").unwrap(), ("simple", "simple"));
        assert_eq!(parse_name("learned").unwrap(), ("learned", "learned"));
        assert_eq!(parse_name("learned/simple").unwrap(), ("learned", "simple"));
        assert_eq!(parse_name("simple/learned").unwrap(), ("simple", "learned"));
        assert_eq!(parse_name("gan/learned").unwrap(), ("gan", "learned"));
        assert_eq!(parse_name("gan/dpg").unwrap(), ("gan", "dpg"));
        for bad in ["", "mpc", "gan", "dpg", "learned/", "/simple", "learned/gan", "dpg/learned", "simple/learned/simple", "Learned"] {
            assert!(parse_name(bad).is_err(), "{bad}");
        }
        for n in NAMES {
            assert!(parse_name(n).is_ok());
        }
    }
}

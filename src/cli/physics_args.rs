use clap::Args;
use nudge::physics::overrides::{parse_numbers, parse_object_friction};
use nudge::physics::{EngineKind, PhysicsOverrides, PropagationSettings};
use std::collections::BTreeMap;

/// Contact-model overrides applied to the compiled scene (recorded in plans) and the
/// propagation settings.
#[derive(Args, Debug, Clone, Default)]
pub struct PhysicsArgs {
    /// Friction cone: pyramidal or elliptic.
    #[arg(long, value_name = "CONE")]
    pub cone: Option<String>,
    /// Ratio of frictional to normal constraint impedance (opt.impratio, >= 1).
    #[arg(long)]
    pub impratio: Option<f64>,
    /// Noslip solver iterations (opt.noslip_iterations).
    #[arg(long)]
    pub noslip_iterations: Option<i32>,
    /// Simulation timestep, seconds.
    #[arg(long)]
    pub timestep: Option<f64>,
    /// Integrator: euler, rk4, implicit or implicitfast.
    #[arg(long)]
    pub integrator: Option<String>,
    /// Contact dimensionality of object-floor contacts: 3 (sliding), 4 (+torsional), 6 (+rolling).
    #[arg(long)]
    pub condim: Option<i32>,
    /// Torsional friction of object and floor geoms (used with condim 4 or 6).
    #[arg(long)]
    pub torsional_friction: Option<f64>,
    /// Rolling friction of object and floor geoms (used with condim 6).
    #[arg(long)]
    pub rolling_friction: Option<f64>,
    /// Sliding friction of one object's geoms, NAME=MU (repeatable).
    #[arg(long, value_name = "NAME=MU")]
    pub object_friction: Vec<String>,
    /// Contact solref of every geom: TIMECONST,DAMPRATIO.
    #[arg(long, value_name = "A,B")]
    pub solref: Option<String>,
    /// Contact solimp of every geom: DMIN,DMAX,WIDTH,MIDPOINT,POWER.
    #[arg(long, value_name = "A,B,C,D,E")]
    pub solimp: Option<String>,
    /// MuJoCo's island sleeping: on or off (default: the scene's own, off unless it sets
    /// `<flag sleep="enable"/>`). Bodies at rest stop being simulated until something touches
    /// them: faster in clutter, slightly different outcomes; recorded in plans.
    #[arg(long, value_name = "on|off")]
    pub sleep: Option<String>,
    /// Velocity below which a body may fall asleep (opt.sleep_tolerance; MuJoCo's default 1e-3).
    #[arg(long)]
    pub sleep_tolerance: Option<f64>,
    /// Rest threshold: the scene is at rest when every |qvel| is below this.
    #[arg(long, default_value_t = PropagationSettings::default().rest_velocity)]
    pub rest_velocity: f64,
    /// t_max: the longest wait for rest after an action, seconds.
    #[arg(long, default_value_t = PropagationSettings::default().t_max)]
    pub t_max: f64,
}

impl PhysicsArgs {
    pub fn overrides(&self) -> Result<PhysicsOverrides, nudge::Error> {
        let mut object_friction = BTreeMap::new();
        for text in &self.object_friction {
            let (name, mu) = parse_object_friction(text)?;
            object_friction.insert(name, mu);
        }
        let o = PhysicsOverrides {
            cone: self.cone.clone(),
            impratio: self.impratio,
            noslip_iterations: self.noslip_iterations,
            timestep: self.timestep,
            integrator: self.integrator.clone(),
            condim: self.condim,
            torsional_friction: self.torsional_friction,
            rolling_friction: self.rolling_friction,
            object_friction,
            solref: self.solref.as_deref().map(|s| parse_numbers::<2>("solref", s)).transpose()?,
            solimp: self.solimp.as_deref().map(|s| parse_numbers::<5>("solimp", s)).transpose()?,
            sleep: self.sleep.as_deref().map(parse_on_off).transpose()?,
            sleep_tolerance: self.sleep_tolerance,
        };
        o.validate()?;
        Ok(o)
    }

    pub fn settings(&self) -> Result<PropagationSettings, nudge::Error> {
        if !(self.rest_velocity.is_finite() && self.rest_velocity > 0.0) {
            return Err(nudge::Error::Usage(format!("--rest-velocity must be positive, got {}", self.rest_velocity)));
        }
        if !(self.t_max.is_finite() && self.t_max > 0.0 && self.t_max <= 600.0) {
            return Err(nudge::Error::Usage(format!("--t-max must be in (0, 600] seconds, got {}", self.t_max)));
        }
        Ok(PropagationSettings { rest_velocity: self.rest_velocity, t_max: self.t_max })
    }
}

/// `on` or `off` of `--sleep`.
fn parse_on_off(text: &str) -> Result<bool, nudge::Error> {
    match text {
        "on" => Ok(true),
        "off" => Ok(false),
        _ => Err(nudge::Error::Usage(format!("--sleep {text}: expected on or off"))),
    }
}

/// Which engine a command simulates in.
#[derive(Args, Debug, Clone)]
pub struct EngineArg {
    /// The physics engine: mujoco or rapier.
    #[arg(long = "engine", value_name = "ENGINE", default_value = "mujoco")]
    pub name: String,
}

impl EngineArg {
    pub fn kind(&self) -> Result<EngineKind, nudge::Error> {
        parse_engine("--engine", &self.name)
    }
}

/// An engine name, or a usage error naming the flag and the engines there are.
pub fn parse_engine(flag: &str, name: &str) -> Result<EngineKind, nudge::Error> {
    EngineKind::from_name(name).ok_or_else(|| {
        let known: Vec<&str> = EngineKind::ALL.iter().map(|e| e.name()).collect();
        nudge::Error::Usage(format!("{flag} {name}: unknown engine (expected {})", known.join(" or ")))
    })
}

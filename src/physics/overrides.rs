//! Contact-model settings changed on the command line, applied to the compiled model.
//!
//! Each field maps to plain `mjModel` fields so that any MuJoCo client can apply the same
//! physics from a plan's `physics_overrides` (README, "Physics overrides"):
//!
//! | key | mjModel fields |
//! |---|---|
//! | `cone` | `opt.cone` (`pyramidal` / `elliptic`) |
//! | `impratio` | `opt.impratio` |
//! | `noslip_iterations` | `opt.noslip_iterations` |
//! | `timestep` | `opt.timestep` |
//! | `integrator` | `opt.integrator` (`euler`, `rk4`, `implicit`, `implicitfast`) |
//! | `condim` | `geom_condim` of every plane geom and every object geom |
//! | `torsional_friction` | `geom_friction[1]` of every plane geom and every object geom |
//! | `rolling_friction` | `geom_friction[2]` of every plane geom and every object geom |
//! | `object_friction` | `geom_friction[0]` of each named object's geoms |
//! | `solref` | `geom_solref` of every geom |
//! | `solimp` | `geom_solimp` of every geom |
//! | `sleep` | the `mjENBL_SLEEP` bit of `opt.enableflags` (island sleeping, on or off) |
//! | `sleep_tolerance` | `opt.sleep_tolerance` |

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

#[cfg(feature = "mujoco")]
mod apply;

#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum OverrideError {
    #[error("--{flag}: {message}")]
    Invalid { flag: &'static str, message: String },
    #[error("--object-friction: the scene has no movable object '{0}'")]
    UnknownObject(String),
}

/// The contact-model settings to change; `None` keeps the scene's value.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhysicsOverrides {
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub cone: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub impratio: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub noslip_iterations: Option<i32>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub timestep: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub integrator: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub condim: Option<i32>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub torsional_friction: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub rolling_friction: Option<f64>,
    #[serde(skip_serializing_if = "BTreeMap::is_empty", default)]
    pub object_friction: BTreeMap<String, f64>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub solref: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub solimp: Option<[f64; 5]>,
    /// MuJoCo's island sleeping (`mjENBL_SLEEP`): `true` turns it on, `false` off (also in a
    /// scene that enables it with `<flag sleep="enable"/>`).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub sleep: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub sleep_tolerance: Option<f64>,
}

fn invalid(flag: &'static str, message: impl Into<String>) -> OverrideError {
    OverrideError::Invalid { flag, message: message.into() }
}

fn positive(flag: &'static str, x: f64) -> Result<f64, OverrideError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(invalid(flag, format!("must be a positive number, got {x}")))
    }
}

fn non_negative(flag: &'static str, x: f64) -> Result<f64, OverrideError> {
    if x.is_finite() && x >= 0.0 {
        Ok(x)
    } else {
        Err(invalid(flag, format!("must be a non-negative number, got {x}")))
    }
}

/// Parses `NAME=MU` of `--object-friction`.
pub fn parse_object_friction(text: &str) -> Result<(String, f64), OverrideError> {
    let (name, mu) = text.split_once('=').ok_or_else(|| invalid("object-friction", format!("expected NAME=MU, got '{text}'")))?;
    let mu: f64 = mu.trim().parse().map_err(|_| invalid("object-friction", format!("'{mu}' is not a number")))?;
    Ok((name.trim().to_string(), non_negative("object-friction", mu)?))
}

/// Parses a comma-separated list of exactly N numbers.
pub fn parse_numbers<const N: usize>(flag: &'static str, text: &str) -> Result<[f64; N], OverrideError> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != N {
        return Err(invalid(flag, format!("expected {N} comma-separated numbers, got '{text}'")));
    }
    let mut out = [0.0f64; N];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = p.parse().map_err(|_| invalid(flag, format!("'{p}' is not a number")))?;
        if !o.is_finite() {
            return Err(invalid(flag, format!("'{p}' is not finite")));
        }
    }
    Ok(out)
}

impl PhysicsOverrides {
    /// The command-line flags that select these settings, in a fixed order (`--cone elliptic
    /// --object-friction box=0.25`); empty when nothing is overridden.
    pub fn flags(&self) -> Vec<String> {
        let mut flags: Vec<String> = Vec::new();
        let o = self;
        let numbers = |v: &[f64]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(",");
        let optional: [(&str, Option<String>); 12] = [
            ("cone", o.cone.clone()),
            ("impratio", o.impratio.map(|v| v.to_string())),
            ("noslip-iterations", o.noslip_iterations.map(|v| v.to_string())),
            ("timestep", o.timestep.map(|v| v.to_string())),
            ("integrator", o.integrator.clone()),
            ("condim", o.condim.map(|v| v.to_string())),
            ("torsional-friction", o.torsional_friction.map(|v| v.to_string())),
            ("rolling-friction", o.rolling_friction.map(|v| v.to_string())),
            ("solref", o.solref.map(|v| numbers(&v))),
            ("solimp", o.solimp.map(|v| numbers(&v))),
            ("sleep", o.sleep.map(|on| if on { "on" } else { "off" }.to_string())),
            ("sleep-tolerance", o.sleep_tolerance.map(|v| v.to_string())),
        ];
        for (flag, value) in optional {
            if let Some(v) = value {
                flags.push(format!("--{flag} {v}"));
            }
        }
        for (name, mu) in &o.object_friction {
            flags.push(format!("--object-friction {name}={mu}"));
        }
        flags
    }

    pub fn is_empty(&self) -> bool {
        *self == PhysicsOverrides::default()
    }

    /// Checks every value's range (without a model).
    pub fn validate(&self) -> Result<(), OverrideError> {
        if let Some(c) = &self.cone {
            if c != "pyramidal" && c != "elliptic" {
                return Err(invalid("cone", format!("must be pyramidal or elliptic, got '{c}'")));
            }
        }
        if let Some(x) = self.impratio {
            if !(x.is_finite() && x >= 1.0) {
                return Err(invalid("impratio", format!("must be at least 1, got {x}")));
            }
        }
        if let Some(n) = self.noslip_iterations {
            if !(0..=1000).contains(&n) {
                return Err(invalid("noslip-iterations", format!("must be in 0..=1000, got {n}")));
            }
        }
        if let Some(t) = self.timestep {
            positive("timestep", t)?;
            if t > crate::scene::MAX_TIMESTEP {
                return Err(invalid("timestep", format!("{t} s is too coarse for contact (at most {})", crate::scene::MAX_TIMESTEP)));
            }
            if t < crate::scene::MIN_TIMESTEP {
                return Err(invalid("timestep", format!("{t} s is too fine: every action would take billions of steps (at least {})", crate::scene::MIN_TIMESTEP)));
            }
        }
        if let Some(i) = &self.integrator {
            check_integrator(i)?;
        }
        if let Some(c) = self.condim {
            if ![1, 3, 4, 6].contains(&c) {
                return Err(invalid("condim", format!("must be 1, 3, 4 or 6, got {c}")));
            }
        }
        if let Some(x) = self.torsional_friction {
            non_negative("torsional-friction", x)?;
        }
        if let Some(x) = self.rolling_friction {
            non_negative("rolling-friction", x)?;
        }
        for (_, &mu) in &self.object_friction {
            non_negative("object-friction", mu)?;
        }
        if let Some(s) = self.solref {
            // solref is (timeconst, dampratio) when positive, (-stiffness, -damping) when negative.
            if !((s[0] > 0.0 && s[1] > 0.0) || (s[0] < 0.0 && s[1] <= 0.0)) {
                return Err(invalid("solref", "must be TIMECONST,DAMPRATIO (both positive) or -STIFFNESS,-DAMPING (both negative)"));
            }
        }
        if let Some(s) = self.solimp {
            if !(0.0 < s[0] && s[0] < 1.0 && 0.0 < s[1] && s[1] < 1.0 && s[2] > 0.0 && (0.0..=1.0).contains(&s[3]) && s[4] >= 1.0) {
                return Err(invalid("solimp", "must be DMIN,DMAX,WIDTH,MIDPOINT,POWER with 0<dmin,dmax<1, width>0, 0<=midpoint<=1, power>=1"));
            }
        }
        if let Some(x) = self.sleep_tolerance {
            positive("sleep-tolerance", x)?;
        }
        Ok(())
    }
}

/// The integrators `--integrator` accepts (MuJoCo's names).
const INTEGRATORS: [&str; 4] = ["euler", "rk4", "implicit", "implicitfast"];

fn check_integrator(name: &str) -> Result<(), OverrideError> {
    if INTEGRATORS.contains(&name) {
        return Ok(());
    }
    Err(invalid("integrator", format!("must be euler, rk4, implicit or implicitfast, got '{name}'")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_object_friction() {
        assert_eq!(parse_object_friction("box=0.3").unwrap(), ("box".to_string(), 0.3));
        assert!(parse_object_friction("box").is_err());
        assert!(parse_object_friction("box=-1").is_err());
        assert!(parse_object_friction("box=abc").is_err());
    }

    #[test]
    fn parses_number_lists() {
        assert_eq!(parse_numbers::<2>("solref", "0.02, 1").unwrap(), [0.02, 1.0]);
        assert!(parse_numbers::<2>("solref", "0.02").is_err());
        assert!(parse_numbers::<2>("solref", "0.02,nan").is_err());
    }

    #[test]
    fn validates_ranges() {
        let ok = PhysicsOverrides { cone: Some("elliptic".into()), condim: Some(6), impratio: Some(10.0), ..Default::default() };
        assert!(ok.validate().is_ok());
        for bad in [
            PhysicsOverrides { cone: Some("round".into()), ..Default::default() },
            PhysicsOverrides { condim: Some(5), ..Default::default() },
            PhysicsOverrides { impratio: Some(0.5), ..Default::default() },
            PhysicsOverrides { timestep: Some(0.0), ..Default::default() },
            PhysicsOverrides { integrator: Some("leapfrog".into()), ..Default::default() },
            PhysicsOverrides { solref: Some([0.02, -1.0]), ..Default::default() },
            PhysicsOverrides { solimp: Some([0.9, 0.95, 0.001, 0.5, 0.5]), ..Default::default() },
            PhysicsOverrides { sleep_tolerance: Some(0.0), ..Default::default() },
            PhysicsOverrides { sleep_tolerance: Some(f64::NAN), ..Default::default() },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }

    #[test]
    fn sleep_is_a_flag_and_a_key() {
        let o = PhysicsOverrides { sleep: Some(true), sleep_tolerance: Some(0.0005), ..Default::default() };
        assert!(o.validate().is_ok());
        assert_eq!(o.flags(), vec!["--sleep on".to_string(), "--sleep-tolerance 0.0005".to_string()]);
        assert_eq!(serde_json::to_string(&o).unwrap(), r#"{"sleep":true,"sleep_tolerance":0.0005}"#);
        assert_eq!(PhysicsOverrides { sleep: Some(false), ..Default::default() }.flags(), vec!["--sleep off".to_string()]);
    }

    #[test]
    fn empty_overrides_serialise_to_empty_object() {
        assert_eq!(serde_json::to_string(&PhysicsOverrides::default()).unwrap(), "{}");
    }
}

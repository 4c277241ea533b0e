//! Applying [`PhysicsOverrides`] to a compiled MuJoCo model (the `mujoco` feature).

use super::{check_integrator, OverrideError, PhysicsOverrides};
use crate::scene::Scene;
use mujoco_rs::mujoco_c as ffi;
use mujoco_rs::prelude::MjModel;

impl PhysicsOverrides {
    /// Applies the overrides to a compiled model of `scene`.
    ///
    /// # Errors
    /// A value out of range, or an object name the scene does not have.
    pub fn apply(&self, model: &mut MjModel, scene: &Scene) -> Result<(), OverrideError> {
        self.validate()?;
        for name in self.object_friction.keys() {
            if scene.object_index(name).is_none() {
                return Err(OverrideError::UnknownObject(name.clone()));
            }
        }
        // SAFETY: we only write within the arrays' documented sizes, before any MjData exists.
        let m = unsafe { model.ffi_mut() };
        if let Some(c) = &self.cone {
            m.opt.cone = if c == "elliptic" { ffi::mjtCone::mjCONE_ELLIPTIC as i32 } else { ffi::mjtCone::mjCONE_PYRAMIDAL as i32 };
        }
        if let Some(x) = self.impratio {
            m.opt.impratio = x;
        }
        if let Some(n) = self.noslip_iterations {
            m.opt.noslip_iterations = n;
        }
        if let Some(t) = self.timestep {
            m.opt.timestep = t;
        }
        if let Some(i) = &self.integrator {
            m.opt.integrator = integrator_code(i)?;
        }
        if let Some(on) = self.sleep {
            let bit = ffi::mjtEnableBit::mjENBL_SLEEP as i32;
            m.opt.enableflags = if on { m.opt.enableflags | bit } else { m.opt.enableflags & !bit };
        }
        if let Some(x) = self.sleep_tolerance {
            m.opt.sleep_tolerance = x;
        }
        let contact_geoms: Vec<usize> = scene.floors.iter().copied().chain(scene.objects.iter().flat_map(|o| o.geoms.iter().copied())).collect();
        unsafe {
            for &g in &contact_geoms {
                if let Some(c) = self.condim {
                    *m.geom_condim.add(g) = c;
                }
                if let Some(x) = self.torsional_friction {
                    *m.geom_friction.add(3 * g + 1) = x;
                }
                if let Some(x) = self.rolling_friction {
                    *m.geom_friction.add(3 * g + 2) = x;
                }
            }
            for (name, &mu) in &self.object_friction {
                let o = &scene.objects[scene.object_index(name).expect("checked above")];
                for &g in &o.geoms {
                    *m.geom_friction.add(3 * g) = mu;
                }
            }
            for g in 0..m.ngeom as usize {
                if let Some(s) = self.solref {
                    *m.geom_solref.add(2 * g) = s[0];
                    *m.geom_solref.add(2 * g + 1) = s[1];
                }
                if let Some(s) = self.solimp {
                    for k in 0..5 {
                        *m.geom_solimp.add(5 * g + k) = s[k];
                    }
                }
            }
        }
        Ok(())
    }
}

/// MuJoCo's code of an integrator name.
fn integrator_code(name: &str) -> Result<i32, OverrideError> {
    check_integrator(name)?;
    Ok(match name {
        "euler" => ffi::mjtIntegrator::mjINT_EULER as i32,
        "rk4" => ffi::mjtIntegrator::mjINT_RK4 as i32,
        "implicit" => ffi::mjtIntegrator::mjINT_IMPLICIT as i32,
        "implicitfast" => ffi::mjtIntegrator::mjINT_IMPLICITFAST as i32,
        _ => unreachable!("check_integrator accepts only the four names"),
    })
}

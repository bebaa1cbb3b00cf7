//! Fuselage aerodynamics from the thesis's coefficient tables (section 2-5).
//!
//! Corrections to the PDF text: eq. 2-79 reads Yfus = ½ρSsVF²·Cxf(βF); a side force needs an
//! odd function of sideslip, so the normal-force table Czf(βF) is used (its shape is the same
//! flat-plate-like curve). Moments are about the aerodynamic reference point (STA 345.5,
//! WL 234.0), transferred to the CG. The rolling moment is neglected, as in the thesis.

use nalgebra::Vector3;

use super::loads::Loads;
use super::params::FuselageParams;

/// Fuselage results.
#[derive(Debug, Clone, Copy, Default)]
pub struct FuselageOutput {
    /// Loads about the CG, body axes.
    pub loads: Loads,
    /// Incidence αF including rotor downwash (rad).
    pub alpha: f64,
    /// Sideslip βF (rad).
    pub beta: f64,
}

/// Fuselage model.
#[derive(Debug, Clone)]
pub struct Fuselage {
    p: FuselageParams,
}

impl Fuselage {
    /// Builds the model.
    pub fn new(p: FuselageParams) -> Self {
        Self { p }
    }

    /// Evaluates the fuselage at CG air velocity `v` (body, m/s) with main-rotor downwash
    /// `downwash` = λ0 ΩR (m/s, + down).
    pub fn evaluate(&self, v: Vector3<f64>, density: f64, downwash: f64) -> FuselageOutput {
        let p = &self.p;
        // eq. 2-74…2-76: the downwash only adds when the rotor pushes air down.
        let w = v.z - p.downwash_factor * downwash.max(0.0);
        let vf2 = v.x * v.x + v.y * v.y + w * w;
        if vf2 < 1e-12 {
            return FuselageOutput::default();
        }
        let vf = vf2.sqrt();
        let alpha = w.atan2(v.x);
        let beta = (v.y / vf).clamp(-1.0, 1.0).asin();
        let q = 0.5 * density * vf2;
        let force = Vector3::new(
            q * p.plan_area * p.cx.eval(alpha),
            q * p.side_area * p.cz.eval(beta),
            q * p.plan_area * p.cz.eval(alpha),
        );
        let moment = Vector3::new(
            0.0,
            q * p.plan_area * p.length * p.cm.eval(alpha),
            q * p.side_area * p.length * p.cn.eval(beta),
        );
        let at_ref = Loads::at_point(force, p.ref_body);
        FuselageOutput {
            loads: Loads {
                force,
                moment: at_ref.moment + moment,
            },
            alpha,
            beta,
        }
    }
}

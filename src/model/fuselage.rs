//! Fuselage aerodynamics from the thesis's coefficient tables (section 2-5).
//!
//! Corrections to the PDF text: eq. 2-79 reads Yfus = ½ρSsVF²·Cxf(βF); a side force needs an
//! odd function of sideslip, so the normal-force table Czf(βF) is used (its shape is the same
//! flat-plate-like curve). Moments are about the aerodynamic reference point (STA 345.5,
//! WL 234.0), transferred to the CG. The rolling moment is neglected, as in the thesis.
//!
//! Two optional additions, each when the parameter file gives it, are reported with the
//! fuselage's loads: a drag at the main-rotor hub, and GenHel's main-rotor downwash correction
//! terms (CR-166309 p. 5.10-19, [`crate::model::DownwashCorrection`]), Sikorsky's empirical
//! side force and rolling and pitching moments for the wake's swirl on the empennage.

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
        let mut out = self.tables(v, density, downwash);
        // The hub drag: one area whatever the flow's direction, in the CG's air velocity with
        // no downwash (both assumptions; the file's comment says what the area is). Skipped
        // when the file gives none, which keeps such a model's numbers as they were, bit for bit.
        if p.hub_drag_area > 0.0 {
            let hub = Loads::at_point(-0.5 * density * p.hub_drag_area * v.norm() * v, p.hub_body);
            out.loads = out.loads + hub;
        }
        // GenHel's downwash correction terms (CR-166309 p. 5.10-19): coefficients against
        // the fuselage's sideslip (GenHel's BETAWF, which its fuselage module hands on; here
        // the tables' βF) times the free-stream dynamic pressure, at the CG. Skipped, as the
        // hub drag is, when the file gives none.
        if let Some(c) = &p.downwash_correction {
            let q = 0.5 * density * v.norm_squared();
            let b = out.beta;
            out.loads = out.loads
                + Loads {
                    force: Vector3::new(0.0, q * c.side.eval(b), 0.0),
                    moment: Vector3::new(q * c.roll.eval(b), q * c.pitch.eval(b), 0.0),
                };
        }
        out
    }

    /// The thesis's coefficient tables alone.
    fn tables(&self, v: Vector3<f64>, density: f64, downwash: f64) -> FuselageOutput {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::HelicopterParams;

    #[test]
    fn the_hub_drag_opposes_the_air_velocity_and_pitches_the_nose_up() {
        let params = HelicopterParams::uh60a().fuselage;
        let without = Fuselage::new(params.clone());
        let f = 1.065;
        let with = Fuselage::new(FuselageParams {
            hub_drag_area: f,
            ..params.clone()
        });
        // 120 kt with some sideslip and climb, 5,250 ft air.
        let (v, rho) = (Vector3::new(61.0, 4.0, -3.0), 1.0474);
        let (a, b) = (without.evaluate(v, rho, 2.0), with.evaluate(v, rho, 2.0));
        let drag = -0.5 * rho * f * v.norm() * v;
        let extra_force = b.loads.force - a.loads.force;
        let extra_moment = b.loads.moment - a.loads.moment;
        assert!(
            (extra_force - drag).norm() < 1e-9,
            "{extra_force:?} vs {drag:?}"
        );
        assert!(
            (extra_moment - params.hub_body.cross(&drag)).norm() < 1e-9,
            "{extra_moment:?}"
        );
        // Drag above the CG pitches the nose up: about D x 1.72 m here.
        assert!(extra_moment.y > 0.9 * drag.norm() * 1.6, "{extra_moment:?}");
        // Where the downwash cancels the table's flow (no table loads), the hub still drags.
        let (still, rho0) = (Vector3::new(0.0, 0.0, 3.0), 1.225);
        let c = with.evaluate(still, rho0, 3.0);
        assert!(
            (c.loads.force.z + 0.5 * rho0 * f * 9.0).abs() < 1e-9,
            "{:?}",
            c.loads
        );
    }

    #[test]
    fn the_downwash_correction_adds_genhels_loads_at_the_cg() {
        // uh60a-ballin.toml's terms as loaded (SI), against GenHel's printed forms in ft^2 and
        // ft^3 (CR-166309 p. 5.10-19) evaluated by hand.
        let with = HelicopterParams::from_toml_str(crate::model::UH60A_BALLIN_TOML, "ballin")
            .expect("bundled file")
            .fuselage;
        assert!(with.downwash_correction.is_some());
        let without = FuselageParams {
            downwash_correction: None,
            ..with.clone()
        };
        let (a, b) = (Fuselage::new(without), Fuselage::new(with));
        let (ft2, ft3) = (crate::io::units::M2_PER_FT2, crate::io::units::M3_PER_FT3);
        let rho = 1.0474;
        // 140 kt at -4, 0, +3 and +12 deg of sideslip, no downwash: the tables' beta is the
        // velocity's own sideslip.
        for beta_deg in [-4.0_f64, 0.0, 3.0, 12.0] {
            let speed = 72.0;
            let bt = beta_deg.to_radians();
            let v = Vector3::new(speed * bt.cos(), speed * bt.sin(), 0.0);
            let q = 0.5 * rho * speed * speed;
            let (x, y) = (a.evaluate(v, rho, 0.0), b.evaluate(v, rho, 0.0));
            assert!((y.beta - bt).abs() < 1e-12);
            let roll = if beta_deg <= 0.0 {
                -(70.0 + 1.17 * beta_deg)
            } else {
                -(70.0 + 5.54 * beta_deg)
            };
            let pitch = if beta_deg < 0.0 {
                (38.9 * beta_deg).max(-292.0)
            } else {
                (51.9 * beta_deg).min(390.0)
            };
            let df = y.loads.force - x.loads.force;
            let dm = y.loads.moment - x.loads.moment;
            let want_f = Vector3::new(0.0, -19.45 * ft2 * q, 0.0);
            let want_m = Vector3::new(roll * ft3 * q, pitch * ft3 * q, 0.0);
            assert!(
                (df - want_f).norm() < 1e-9 * q,
                "{beta_deg}: {df:?} vs {want_f:?}"
            );
            assert!(
                (dm - want_m).norm() < 1e-9 * q,
                "{beta_deg}: {dm:?} vs {want_m:?}"
            );
        }
        // In still air there is no free-stream dynamic pressure: nothing is added.
        let still = Vector3::zeros();
        assert_eq!(
            a.evaluate(still, rho, 10.0).loads,
            b.evaluate(still, rho, 10.0).loads
        );
    }
}

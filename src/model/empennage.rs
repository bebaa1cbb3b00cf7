//! Empennage: horizontal stabilator and vertical fin (thesis section 2-6), with the UH-60
//! stabilator schedule (TM-85890 Fig. 10) as an option.
//!
//! Both surfaces use the thesis's saturated-sine normal-force law C = a0 sin α, limited to
//! ±C_max (Loftin). Corrections to the PDF text: eq. 2-89 is written so that positive
//! incidence (air from below) lifts the tail (force −z); eq. 2-91 uses atan2 of the local
//! velocities, which equals the thesis's arcsine for u > 0 and stays defined in reverse flow.

use nalgebra::Vector3;

use super::loads::Loads;
use super::params::{FinParams, TailplaneParams};

/// Half-width of the smooth edge of the wake window (rad): the downwash on the tailplane is
/// blended in over χ1 ± 2° and χ2 ± 2° instead of switching, which keeps trim Newton and the
/// finite-difference linearisation well posed.
const WAKE_EDGE: f64 = 2.0 * std::f64::consts::PI / 180.0;

/// The main rotor's wake skew χ = atan2(µ, λ0 − µz) from the shaft, kept as its two flow
/// components: the empennage takes the arctangent only where the wash depends on it (inside
/// the wake window, or with a wash table), which saves an atan2 per evaluation in hover and
/// at 100 kt (README, Benchmarks) and gives the same bits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WakeSkew {
    /// The in-plane flow µ (≥ 0).
    pub in_plane: f64,
    /// The flow through the disc λ0 − µz (+ down).
    pub through: f64,
}

impl WakeSkew {
    /// The skew from an angle χ (rad): its (sin, cos). `angle` returns χ to about an ulp.
    pub fn from_angle(chi: f64) -> Self {
        let (in_plane, through) = chi.sin_cos();
        Self { in_plane, through }
    }

    /// χ (rad), 0 in hover, π/2 edgewise.
    pub fn angle(self) -> f64 {
        self.in_plane.atan2(self.through)
    }

    /// Whether χ < `bound` for sure: `bound` = (sin, cos) of an angle in (0, π) set a margin
    /// inside the real limit. The cross product's sign is that of sin(angle − χ) for µ ≥ 0
    /// (as the rotor gives it: a norm over ΩR); its rounding (about 1e-16 of the flow) is far
    /// inside a 1e-9 rad margin, for flows above the subnormal range (below it, about
    /// 1e-308, the rounding is absolute: the rotor's flows are never there unless exactly 0,
    /// where the test is exact). NaN: false.
    fn below(self, (s, c): (f64, f64)) -> bool {
        self.through * s > self.in_plane * c
    }

    /// Whether χ > `bound` for sure (as `below`).
    fn above(self, (s, c): (f64, f64)) -> bool {
        self.through * s < self.in_plane * c
    }
}

/// Inputs of the empennage.
#[derive(Debug, Clone, Copy)]
pub struct EmpennageInputs {
    /// CG velocity relative to the air, body axes (m/s).
    pub velocity_body: Vector3<f64>,
    /// Angular velocity, body axes (rad/s).
    pub angular_velocity_body: Vector3<f64>,
    /// Air density (kg/m³).
    pub density: f64,
    /// Main-rotor downwash λ0 ΩR (m/s, + down).
    pub main_rotor_downwash: f64,
    /// Main-rotor wake skew χ, as its two flow components.
    pub wake_skew: WakeSkew,
    /// Equivalent airspeed (m/s), for the stabilator schedule.
    pub equivalent_airspeed: f64,
    /// Collective stick (% of travel), for the stabilator schedule.
    pub collective_pct: f64,
}

/// Empennage results.
#[derive(Debug, Clone, Copy, Default)]
pub struct EmpennageOutput {
    /// Tailplane loads about the CG.
    pub tailplane: Loads,
    /// Fin loads about the CG.
    pub fin: Loads,
    /// Stabilator incidence used (rad, + trailing edge down).
    pub stabilator_incidence: f64,
    /// sin α of the tailplane (α = incidence + atan2(w, u)): the normal-force law needs only
    /// the sine, expanded from the velocity's direction cosines without atan2.
    pub tailplane_sin_alpha: f64,
    /// sin β of the fin (β = β0 + atan2(v, u)), the same way.
    pub fin_sin_beta: f64,
}

/// sin(a + atan2(y, x)) from (sin a, cos a) and the direction cosines of (x, y): the sine of
/// the sum, without the arctangent (atan2(0, 0) = 0, as in libm).
fn sin_of_sum((sa, ca): (f64, f64), x: f64, y: f64) -> f64 {
    let r = (x * x + y * y).sqrt(); // no overflow at airspeeds; hypot is several times slower
    if r == 0.0 {
        // atan2(±0, +0) = ±0; atan2(±0, −0) = ±π: the sine of a + π is −sin a.
        return if x.is_sign_negative() { -sa } else { sa };
    }
    sa * (x / r) + ca * (y / r)
}

/// Tailplane and fin.
#[derive(Debug, Clone)]
pub struct Empennage {
    tp: TailplaneParams,
    fin: FinParams,
    /// Wake-window limits χ1, χ2 (eq. 2-88).
    chi: (f64, f64),
    /// (sin, cos) of the angles beyond which the window's weight is 0 for sure (χ1 − edge and
    /// χ2 + edge, each 1e-9 rad further out); `None` where that angle is outside (0, π), which
    /// χ = atan2(µ ≥ 0, ·) cannot cross.
    wash_off: [Option<(f64, f64)>; 2],
    /// (sin, cos) of the fixed stabilator incidence and of the fin's zero-lift sideslip.
    tp_incidence_sc: (f64, f64),
    fin_sideslip_sc: (f64, f64),
    /// (sin, cos) of the schedule's two limits: the scheduled incidence sits on one of them
    /// in hover and at low speed (39° trailing edge down), and a stored pair is the same bits
    /// as the `sin_cos` of the same angle.
    tp_limits_sc: [(f64, f64); 2],
}

impl Empennage {
    /// Builds the model; `hub_body` and `radius` of the main rotor set the wake window.
    pub fn new(tp: TailplaneParams, fin: FinParams, hub_body: Vector3<f64>, radius: f64) -> Self {
        let l_tp = hub_body.x - tp.ac_body.x; // hub-to-tailplane distance aft (m)
        let h = tp.ac_body.z - hub_body.z; // tailplane below the hub (m)
        let chi = ((l_tp - radius).atan2(h), l_tp.atan2(h));
        let margin = 1e-9;
        let bound = |a: f64| (a > 0.0 && a < std::f64::consts::PI).then(|| a.sin_cos());
        let wash_off = [
            bound(chi.0 - WAKE_EDGE - margin),
            bound(chi.1 + WAKE_EDGE + margin),
        ];
        let tp_incidence_sc = tp.incidence.sin_cos();
        let fin_sideslip_sc = fin.zero_lift_sideslip.sin_cos();
        let tp_limits_sc = [tp.incidence_min.sin_cos(), tp.incidence_max.sin_cos()];
        Self {
            tp,
            fin,
            chi,
            wash_off,
            tp_incidence_sc,
            fin_sideslip_sc,
            tp_limits_sc,
        }
    }

    /// Wake-window limits (χ1, χ2) in rad.
    pub fn wake_window(&self) -> (f64, f64) {
        self.chi
    }

    /// The UH-60 stabilator schedule (TM-85890 Fig. 10 as coded in S2 `stabSched.jl`), rad.
    /// The lateral-acceleration term (at most 0.0433·30·0.13 = 0.17°) is left out: it would
    /// make the loads depend on the accelerations they produce (an algebraic loop).
    pub fn scheduled_incidence(&self, veq: f64, q: f64, collective_pct: f64) -> f64 {
        let veq_kt = veq / crate::io::units::MPS_PER_KT;
        let q_deg = q.to_degrees();
        let c = collective_pct;
        let deg = 42.0 + 0.16 * q_deg
            - (veq_kt - 30.0).clamp(0.0, 50.0)
                * (0.67 + 0.003286 * ((70.0 - c).clamp(0.0, 20.0) + (50.0 - c).clamp(0.0, 50.0)))
            - 0.1119 * (veq_kt - 80.0).clamp(0.0, 67.0);
        deg.to_radians()
            .clamp(self.tp.incidence_min, self.tp.incidence_max)
    }

    /// Fraction of the downwash factor applied at wake skew χ (0 outside χ1…χ2).
    fn wake_weight(&self, chi: f64) -> f64 {
        let ramp = |x: f64| ((x + WAKE_EDGE) / (2.0 * WAKE_EDGE)).clamp(0.0, 1.0);
        ramp(chi - self.chi.0) * ramp(self.chi.1 - chi)
    }

    /// `wake_weight` of the skew, without its arctangent where the skew is clear of the
    /// window's edges (the weight is then 0.0, as `wake_weight` computes it: a ramp's
    /// argument is negative by more than its rounding, so it clamps to +0).
    fn wake_weight_of(&self, skew: WakeSkew) -> f64 {
        let [low, high] = self.wash_off;
        if low.is_some_and(|b| skew.below(b)) || high.is_some_and(|b| skew.above(b)) {
            return 0.0;
        }
        self.wake_weight(skew.angle())
    }

    /// Evaluates both surfaces.
    pub fn evaluate(&self, inp: &EmpennageInputs) -> EmpennageOutput {
        let (incidence, incidence_sc) = if self.tp.schedule {
            let i = self.scheduled_incidence(
                inp.equivalent_airspeed,
                inp.angular_velocity_body.y,
                inp.collective_pct,
            );
            let sc = if i == self.tp.incidence_max {
                self.tp_limits_sc[1]
            } else if i == self.tp.incidence_min {
                self.tp_limits_sc[0]
            } else {
                i.sin_cos()
            };
            (i, sc)
        } else {
            (self.tp.incidence, self.tp_incidence_sc)
        };
        // Tailplane (eq. 2-84…2-89, 2-95, 2-97).
        let mut v = inp.velocity_body + inp.angular_velocity_body.cross(&self.tp.ac_body);
        let k = match &self.tp.downwash_table {
            Some(table) => table.eval(inp.wake_skew.angle()),
            None => self.tp.downwash_factor * self.wake_weight_of(inp.wake_skew),
        };
        v.z -= k * inp.main_rotor_downwash;
        let v2 = v.x * v.x + v.z * v.z;
        let sin_alpha = sin_of_sum(incidence_sc, v.x, v.z);
        let cn = (self.tp.lift_slope * sin_alpha).clamp(-self.tp.cl_max, self.tp.cl_max);
        let z = -0.5 * inp.density * self.tp.dynamic_pressure_ratio * self.tp.area * v2 * cn;
        let tailplane = Loads::at_point(Vector3::new(0.0, 0.0, z), self.tp.ac_body);

        // Fin (eq. 2-91…2-94, 2-96, 2-98).
        let vf = inp.velocity_body + inp.angular_velocity_body.cross(&self.fin.ac_body);
        let vf2 = vf.x * vf.x + vf.y * vf.y;
        let sin_beta = sin_of_sum(self.fin_sideslip_sc, vf.x, vf.y);
        let cy = (self.fin.lift_slope * sin_beta).clamp(-self.fin.cl_max, self.fin.cl_max);
        let y = -0.5 * inp.density * self.fin.dynamic_pressure_ratio * self.fin.area * vf2 * cy;
        let fin = Loads::at_point(Vector3::new(0.0, y, 0.0), self.fin.ac_body);
        EmpennageOutput {
            tailplane,
            fin,
            stabilator_incidence: incidence,
            tailplane_sin_alpha: sin_alpha,
            fin_sin_beta: sin_beta,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::HelicopterParams;
    use crate::model::params::Table1;

    fn empennage(table: Option<Table1>, factor: f64) -> Empennage {
        let p = HelicopterParams::uh60a();
        let tp = TailplaneParams {
            downwash_table: table,
            downwash_factor: factor,
            schedule: false,
            ..p.tailplane.clone()
        };
        Empennage::new(
            tp,
            p.fin.clone(),
            p.main_rotor.hub_body,
            p.main_rotor.radius,
        )
    }

    fn at(e: &Empennage, chi_deg: f64, downwash: f64) -> f64 {
        e.evaluate(&EmpennageInputs {
            velocity_body: Vector3::new(40.0, 0.0, 1.0),
            angular_velocity_body: Vector3::zeros(),
            density: 1.1,
            main_rotor_downwash: downwash,
            wake_skew: WakeSkew::from_angle(chi_deg.to_radians()),
            equivalent_airspeed: 40.0,
            collective_pct: 50.0,
        })
        .tailplane
        .force
        .z
    }

    #[test]
    fn the_wake_weight_without_its_arctangent_is_the_same_bits() {
        // Clear of the window's edges the weight is 0 without an atan2; it must be the bits
        // `wake_weight` gives at the angle, across the edges (to 1e-12 rad of each, where
        // the margin decides), at flows from 1e-6 to 10 and in reverse flow.
        let e = empennage(None, 1.8);
        let (chi1, chi2) = e.wake_window();
        let mut angles: Vec<f64> = (0..=3600)
            .map(|i| i as f64 * std::f64::consts::PI / 3600.0)
            .collect();
        for edge in [
            chi1 - WAKE_EDGE,
            chi1 + WAKE_EDGE,
            chi2 - WAKE_EDGE,
            chi2 + WAKE_EDGE,
        ] {
            for k in -40i32..=40 {
                angles.push(edge + k as f64 * 1e-12 * 10f64.powi(k.abs() / 4));
            }
        }
        let mut zeros = 0;
        for &chi in &angles {
            for scale in [1e-6, 0.05, 0.3, 10.0] {
                let (s, c) = chi.sin_cos();
                let skew = WakeSkew {
                    in_plane: (scale * s).abs(),
                    through: scale * c,
                };
                let exact = e.wake_weight(skew.angle());
                assert_eq!(
                    e.wake_weight_of(skew).to_bits(),
                    exact.to_bits(),
                    "χ {chi}, ×{scale}"
                );
                zeros += usize::from(exact == 0.0);
            }
        }
        // Most angles are clear of the window (weight 0); its middle has the whole weight.
        assert!(zeros > 4 * 2000, "{zeros}");
        assert!(e.wake_weight_of(WakeSkew::from_angle(0.5 * (chi1 + chi2))) == 1.0);
        // NaN flows reach the arctangent (and come out NaN), as before.
        let nan = WakeSkew {
            in_plane: f64::NAN,
            through: 0.1,
        };
        assert!(e.wake_weight_of(nan).is_nan());
    }

    #[test]
    fn a_wash_table_replaces_the_wake_window() {
        let table = Table1 {
            x: vec![0.0, 100f64.to_radians()],
            y: vec![0.5, 1.5],
        };
        let with = empennage(Some(table.clone()), 1.8);
        let window = empennage(None, 1.0);
        let (chi1, chi2) = window.wake_window();
        // Inside the window (factor 1 there), the table's factor times the downwash is the
        // same wash, to the bit.
        let mid = 0.5 * (chi1 + chi2).to_degrees();
        let k = table.eval(WakeSkew::from_angle(mid.to_radians()).angle());
        assert_eq!(at(&with, mid, 3.0), at(&window, mid, k * 3.0));
        // Beyond the window the thesis's model has no wash; the table still washes the tail
        // (air from above: less lift, so less upward force, z less negative).
        let beyond = chi2.to_degrees() + 6.0;
        assert_eq!(at(&window, beyond, 3.0), at(&window, beyond, 0.0));
        assert!(at(&with, beyond, 3.0) > at(&with, beyond, 0.0) + 1.0);
        // Without a table the file's factor and the window act as before.
        let plain = empennage(None, 1.8);
        assert_eq!(at(&plain, mid, 3.0), at(&window, mid, 1.8 * 3.0));
    }

    #[test]
    fn the_schedule_at_its_limits_gives_the_fixed_incidence_to_the_bit() {
        // The scheduled incidence at a limit takes a stored (sin, cos): the same loads as the
        // same incidence fixed (whose pair `new` works out), at both limits.
        let p = HelicopterParams::uh60a();
        // Hover at 20 % collective sits at 39° trailing edge down; 80 m/s with the collective down
        // at −8° (the schedule's 42 − 45 − 7.5°).
        let cases = [
            (0.0, 20.0, p.tailplane.incidence_max),
            (80.0, 0.0, p.tailplane.incidence_min),
        ];
        for (veq, collective_pct, limit) in cases {
            let scheduled = Empennage::new(
                TailplaneParams {
                    schedule: true,
                    ..p.tailplane.clone()
                },
                p.fin.clone(),
                p.main_rotor.hub_body,
                p.main_rotor.radius,
            );
            let fixed = Empennage::new(
                TailplaneParams {
                    schedule: false,
                    incidence: limit,
                    ..p.tailplane.clone()
                },
                p.fin.clone(),
                p.main_rotor.hub_body,
                p.main_rotor.radius,
            );
            let inp = EmpennageInputs {
                velocity_body: Vector3::new(veq, 0.3, 2.0),
                angular_velocity_body: Vector3::new(0.01, -0.02, 0.0),
                density: 1.1,
                main_rotor_downwash: 10.0,
                wake_skew: WakeSkew::from_angle(0.1),
                equivalent_airspeed: veq,
                collective_pct,
            };
            let (a, b) = (scheduled.evaluate(&inp), fixed.evaluate(&inp));
            assert_eq!(a.stabilator_incidence, limit, "at {veq} m/s");
            assert_eq!(
                a.tailplane_sin_alpha.to_bits(),
                b.tailplane_sin_alpha.to_bits()
            );
            assert_eq!(a.tailplane.force, b.tailplane.force);
            assert_eq!(a.tailplane.moment, b.tailplane.moment);
        }
    }
}

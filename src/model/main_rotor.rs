//! Main rotor: flapping (quasi-steady closed form, or multiblade flap states with their
//! accelerations), inflow (Newton–Raphson uniform inflow, or Pitt–Peters states with their
//! rates), ground effect, hub loads.
//!
//! Thesis section 2-3 (after Padfield, *Helicopter Flight Dynamics*, ch. 3). Conventions:
//! hub axes are body axes rotated by the forward shaft tilt γs about y; hub/wind axes are hub
//! axes rotated about the shaft by the sideslip ψw so that x points along the in-plane hub
//! velocity. The rotor turns anticlockwise seen from above (UH-60, Padfield); azimuth ψ is zero
//! over the tail (downwind in wind axes) and 90° on the advancing (starboard) side.
//! β1c > 0 tilts the disc forward, β1s > 0 tilts it to port; θ1s < 0 tilts it forward.
//!
//! Corrections to the PDF text of the thesis, each checked by derivation (see the tests):
//! * eq. 2-29…2-31 (flapping) are the centre-spring, zero-rate special case; the general
//!   quasi-steady solution below keeps λβ² (hub stiffness), the p̄, q̄ rate terms, λ1c, λ1s and
//!   the µ² terms (Padfield eq. 3.66ff.).
//! * eq. 2-15…2-24 (in-plane force coefficients): the extracted F1s(2), F1c(2) are garbled. The
//!   harmonic averages here were regenerated symbolically from the same blade-element
//!   assumptions (linear lift, uniform + first-harmonic inflow, constant δ, small angles):
//!   the forces are exact for that model and reduce to Padfield's F-terms.
//! * eq. 2-38/2-39 need Kβ ≠ 0: the thesis's statement that the UH-60 has Kβ = 0 ignores the
//!   flap-hinge offset e = 0.381 m; with λβ² = 1 + e Mβ/Iβ the hub moment is 214 kN m/rad and
//!   it is what makes the hover attitude ≈ 5° nose-up instead of ≈ 14°.
//! * eq. 2-47 (torque-tilt pitching moment): the sign is + (M = +Q β1s/2); the moment of the
//!   blade drag forces about the hub is Q (−β1c/2, +β1s/2, 1) in hub axes.
//! * eq. 2-57/2-58 (ground effect): the thrust-ratio form T_IGE/T_OGE = 1/(1 − (R/4z)²) is
//!   applied as λ_IGE = λ_OGE (1 − (R/4z)² / (1 + (µ/λ)²)) (Cheeseman & Bennett, forward-speed
//!   form); the exponent 3/2 in the extracted text is an artefact.

use nalgebra::Vector3;

use super::compressibility::CompressibilityDrag;
use super::empennage::WakeSkew;
use super::loads::Loads;
use super::params::{MainRotorParams, Table1};

/// Lowest hub height ratio z/R the ground-effect formula is evaluated at (it is singular at 1/4).
const MIN_GROUND_HEIGHT_RATIO: f64 = 0.35;
/// Convergence tolerance on λ0.
const INFLOW_TOL: f64 = 1e-12;
/// Newton iterations before the bracketing fallback.
const INFLOW_MAX_ITER: usize = 60;
/// Floor on the Pitt–Peters mass-flow parameters V_T and V_m (≈ 0.2 λ_hover): in vortex-ring
/// descent through = λ0 − µz → 0 and V_m can change sign; the floor keeps the inflow finite
/// and stable there [A].
const PITT_PETERS_MIN_MASS_FLOW: f64 = 0.01;

/// What the main rotor needs from the executive.
#[derive(Debug, Clone, Copy)]
pub struct MainRotorInputs {
    /// CG velocity relative to the air, body axes (m/s).
    pub velocity_body: Vector3<f64>,
    /// Angular velocity, body axes (rad/s).
    pub angular_velocity_body: Vector3<f64>,
    /// Root collective θ0 (rad).
    pub theta0: f64,
    /// Longitudinal cyclic θ1s (rad), hub axes.
    pub theta1s: f64,
    /// Lateral cyclic θ1c (rad), hub axes.
    pub theta1c: f64,
    /// Air density (kg/m³).
    pub density: f64,
    /// Air temperature (K): the speed of sound of the compressibility drag (unused without
    /// it).
    pub temperature: f64,
    /// Height of the hub above the ground below it (m); `f64::INFINITY` out of ground effect.
    pub hub_height_above_ground: f64,
    /// Starting guess for λ0 (the previous solution; Newton inflow only).
    pub lambda0_guess: f64,
    /// Rotor speed Ω (rad/s).
    pub omega: f64,
    /// Multiblade flap states: β0, β1c, β1s (rad) and their rates (rad/s), hub axes;
    /// `None`: the quasi-steady closed form.
    pub flap: Option<([f64; 3], [f64; 3])>,
    /// Pitt–Peters inflow states λ0 ΩR, λ1s ΩR, λ1c ΩR (m/s), hub axes; `None`: Newton
    /// uniform inflow with the rate and wake-skew gradients.
    pub inflow: Option<[f64; 3]>,
}

/// Everything the main rotor computed, for loads, displays and recording.
#[derive(Debug, Clone, Copy, Default)]
pub struct MainRotorOutput {
    /// Loads about the CG, body axes.
    pub loads: Loads,
    /// Thrust T (N), along the shaft.
    pub thrust: f64,
    /// Thrust coefficient CT.
    pub ct: f64,
    /// Shaft torque Q (N m).
    pub torque: f64,
    /// Shaft power Q Ω (W).
    pub power: f64,
    /// Uniform inflow λ0 (normalised by ΩR), ground effect included.
    pub lambda0: f64,
    /// Advance ratio µ.
    pub mu: f64,
    /// Normal velocity µz.
    pub mu_z: f64,
    /// Coning β0 (rad).
    pub beta0: f64,
    /// Longitudinal flapping β1c (rad), hub axes, + forward.
    pub beta1c: f64,
    /// Lateral flapping β1s (rad), hub axes, + to port.
    pub beta1s: f64,
    /// Ground-effect inflow factor λ_IGE/λ_OGE (1 out of ground effect).
    pub ground_effect_factor: f64,
    /// Newton iterations used; 0 when the fallback solved the inflow or the inflow is a state.
    pub inflow_iterations: u32,
    /// The quasi-steady (closed-form) flapping β0, β1c, β1s (rad), hub axes, at this inflow:
    /// the steady state of the flap states.
    pub flap_quasi_steady: [f64; 3],
    /// Flap accelerations β̈0, β̈1c, β̈1s (rad/s²), hub axes (zero when quasi-steady).
    pub flap_acceleration: [f64; 3],
    /// Pitt–Peters inflow rates (m/s², hub axes; zero for the Newton inflow).
    pub inflow_rate: [f64; 3],
    /// Elastic tip twist θ_tip (rad, + nose up; zero without dynamic twist).
    pub tip_twist: f64,
}

impl MainRotorOutput {
    /// The wake skew χ = atan2(µ, λ0 − µz) from the shaft (0 in hover), as its two flow
    /// components (`WakeSkew::angle` gives the angle).
    pub fn wake_skew(&self) -> WakeSkew {
        WakeSkew {
            in_plane: self.mu,
            through: self.lambda0 - self.mu_z,
        }
    }
}

/// 1/3 and 1/6 as factors: the harmonic averages below divide by 3 and 6 about forty times
/// per evaluation, and a multiplication costs a fraction of a division (results move by at
/// most an ulp per term).
const THIRD: f64 = 1.0 / 3.0;
const SIXTH: f64 = 1.0 / 6.0;

/// The advancing side's drag rise (module `compressibility`) as increments of `cq2` and of the
/// drag in `cx2`: ΔCQ/σ and ΔCH/σ in the normalisation of the closed form's δ terms
/// (cq2 = 2 CQ/(a0 s), cx2 likewise); zero below the onset. Kept out of line: the step of a
/// file without the table pays only the `Option` test.
#[inline(never)]
fn compressibility_terms(
    c: &CompressibilityDrag,
    mu: f64,
    omega_r: f64,
    temperature: f64,
    lift_slope: f64,
) -> (f64, f64) {
    let mach_tip = omega_r / super::atmosphere::speed_of_sound(temperature);
    let (dq, dh) = c.coefficients(mu, mach_tip);
    (2.0 * dq / lift_slope, 2.0 * dh / lift_slope)
}

/// The dynamic twist's κ = θ_tip / CT (rad): K(V_eq) times the blade's share of the thrust
/// per unit CT, ρ π R² (ΩR)² / Nb. K is scheduled on the equivalent airspeed (J-GenHel's
/// `Veq`). Kept out of line: the step of a file without the option pays only the `Option`
/// test.
#[inline(never)]
fn twist_per_ct(
    d: &TwistLaw,
    inp: &MainRotorInputs,
    omega_r: f64,
    radius: f64,
    blades: f64,
) -> f64 {
    let v_eq = inp.velocity_body.norm() * (inp.density / super::RHO0).sqrt();
    d.gain.eval(v_eq) * inp.density * omega_r * omega_r * std::f64::consts::PI * radius * radius
        / blades
}

/// Main-rotor model: quasi-steady or with flap and inflow states (supplied by the caller).
#[derive(Debug, Clone)]
pub struct MainRotor {
    p: MainRotorParams,
    /// Hub axes from body axes: (cos γs, sin γs); x_h = (c, 0, s), z_h = (−s, 0, c).
    tilt: (f64, f64),
    /// The compressibility drag's integrals, when the file gives a Δcd(M) table.
    compressibility: Option<CompressibilityDrag>,
    /// The dynamic twist's gain table and linear equivalent, when the file gives one.
    dynamic_twist: Option<TwistLaw>,
}

/// The dynamic twist as the rotor evaluates it.
#[derive(Debug, Clone)]
struct TwistLaw {
    /// K (rad/N) against airspeed (m/s).
    gain: Table1,
    /// Root offset and linear twist per unit of tip twist.
    alpha: f64,
    beta: f64,
}

impl MainRotor {
    /// Builds the model from its parameters.
    pub fn new(p: MainRotorParams) -> Self {
        let tilt = (p.shaft_tilt.cos(), p.shaft_tilt.sin());
        let compressibility = p
            .compressibility_drag
            .as_ref()
            .map(CompressibilityDrag::new);
        let dynamic_twist = p.dynamic_twist.as_ref().map(|d| {
            let (alpha, beta) = d.linear_equivalent();
            TwistLaw {
                gain: d.gain.clone(),
                alpha,
                beta,
            }
        });
        Self {
            p,
            tilt,
            compressibility,
            dynamic_twist,
        }
    }

    /// Parameters.
    pub fn params(&self) -> &MainRotorParams {
        &self.p
    }

    /// Body vector → hub axes.
    fn to_hub(&self, v: Vector3<f64>) -> Vector3<f64> {
        let (c, s) = self.tilt;
        Vector3::new(c * v.x + s * v.z, v.y, -s * v.x + c * v.z)
    }

    /// Hub vector → body axes.
    fn to_body(&self, v: Vector3<f64>) -> Vector3<f64> {
        let (c, s) = self.tilt;
        Vector3::new(c * v.x - s * v.z, v.y, s * v.x + c * v.z)
    }

    /// Evaluates the rotor for one set of inputs.
    pub fn evaluate(&self, inp: &MainRotorInputs) -> MainRotorOutput {
        let p = &self.p;
        let omega = inp.omega;
        let omega_r = omega * p.radius;
        let v_hub = self.to_hub(inp.velocity_body + inp.angular_velocity_body.cross(&p.hub_body));
        let w_hub = self.to_hub(inp.angular_velocity_body);
        let mu = (v_hub.x * v_hub.x + v_hub.y * v_hub.y).sqrt() / omega_r;
        let mu_z = v_hub.z / omega_r;
        // Wind-axis rotation ψw (eq. 2-25): x_w along the in-plane hub velocity.
        let (sw, cw) = if mu > 1e-9 {
            let inv = 1.0 / (mu * omega_r);
            (v_hub.y * inv, v_hub.x * inv)
        } else {
            (0.0, 1.0)
        };
        let rot =
            |s_comp: f64, c_comp: f64| (cw * s_comp + sw * c_comp, -sw * s_comp + cw * c_comp);
        // Inverse of `rot`: wind-axis (sin, cos) pair → hub axes.
        let unrot =
            |s_comp: f64, c_comp: f64| (cw * s_comp - sw * c_comp, sw * s_comp + cw * c_comp);
        let (pw, qw) = rot(w_hub.x / omega, w_hub.y / omega);
        let (th1sw, th1cw) = rot(inp.theta1s, inp.theta1c);
        let a0s = p.lift_slope * p.solidity;
        let (th0, thtw) = (inp.theta0, p.twist);
        let mu2 = mu * mu;
        let z_ratio = inp.hub_height_above_ground / p.radius;
        let ge = GroundEffect::new(p.ground_effect, z_ratio, mu);
        // Per-rev flap rates d = β̇/Ω in wind axes (zero when quasi-steady).
        let flap_w = inp.flap.map(|(b, r)| {
            let (b1sw, b1cw) = rot(b[2], b[1]);
            let (d1sw, d1cw) = rot(r[2] / omega, r[1] / omega);
            ([b[0], b1cw, b1sw], [r[0] / omega, d1cw, d1sw])
        });
        let (d0, d1c, d1s) = flap_w.map_or((0.0, 0.0, 0.0), |(_, d)| (d[0], d[1], d[2]));

        // First-harmonic inflow in wind axes: the Pitt–Peters states, or (Newton) the rate
        // terms of eq. 2-32/2-33 now and the wake-skew gradient once λ0 is known.
        let (l1sw, l1cw) = match inp.inflow {
            Some(v) => rot(v[1] / omega_r, v[2] / omega_r),
            None => (p.inflow_rate_factor * pw, p.inflow_rate_factor * qw),
        };
        let ws = pw - l1sw;
        // CT(λ0) is linear in λ0 (eq. 2-54): CT = ct_at_zero − (a0 s / 4) λ0 (both divided by
        // the dynamic twist's factor below, when the file has it); λ1c does not
        // enter CT. With flap states, the flap-rate terms −d0/3 − µ d1s/4 join Padfield's t0
        // (regenerated symbolically from the same blade-element integrals as the forces below).
        let mut f0_no_lambda = th0 * (1.0 * THIRD + 0.5 * mu2)
            + 0.5 * mu * (th1sw + 0.5 * ws)
            + 0.5 * mu_z
            + 0.25 * (1.0 + mu2) * thtw;
        if flap_w.is_some() {
            f0_no_lambda -= d0 * THIRD + 0.25 * mu * d1s;
        }
        let mut ct_at_zero = 0.5 * a0s * f0_no_lambda;
        let mut ct_slope = 0.25 * a0s;
        // Dynamic twist: θ_tip = κ CT, as the linear distribution (α, β) θ_tip that has the
        // mode shape's r² and r³ moments. CT is linear in θ0 and θtw, so CT = CT_rigid +
        // ½ a0 s w κ CT with w its (α, β)-weight in f0: the exact solution divides CT_rigid's
        // two coefficients by 1 − ½ a0 s w κ (≥ 1: κ ≤ 0, the file's gains are ≤ 0; a positive
        // gain set in code can make it 0, and the step then refuses the non-finite state).
        // κ (rad of tip twist per unit CT) is 0 without the option: one number stays live
        // across the inflow solution.
        let mut kappa = 0.0;
        if let Some(d) = &self.dynamic_twist {
            kappa = twist_per_ct(d, inp, omega_r, p.radius, p.blades);
            let w = d.alpha * (THIRD + 0.5 * mu2) + d.beta * 0.25 * (1.0 + mu2);
            let scale = 1.0 / (1.0 - 0.5 * a0s * w * kappa);
            ct_at_zero *= scale;
            ct_slope *= scale;
        }
        let (lambda0, iters, l1cw) = match inp.inflow {
            Some(v) => (v[0] / omega_r, 0, l1cw),
            None => {
                let (lambda0, iters) = solve_inflow(
                    InflowProblem {
                        ct_at_zero,
                        ct_slope,
                        mu,
                        mu_z,
                        ground: ge,
                        damping: p.inflow_damping,
                    },
                    inp.lambda0_guess,
                );
                let through = lambda0 - mu_z;
                // Wake-skew longitudinal inflow gradient (Coleman: λ1c = λ0 tan(χ/2), χ ≤ 90°),
                // with tan(χ/2) = µ / (√(µ² + λ²) + λ) for λ ≥ 0 and 1 (χ = 90°) beyond.
                let l1cw = if p.inflow_skew_gradient {
                    let tan_half = if through > 0.0 {
                        mu / ((mu * mu + through * through).sqrt() + through)
                    } else {
                        1.0
                    };
                    l1cw + lambda0 * tan_half.min(1.0)
                } else {
                    l1cw
                };
                (lambda0, iters, l1cw)
            }
        };
        let lz = mu_z - lambda0;
        let through = lambda0 - mu_z; // inflow through the disc, + down
        let wc = qw - l1cw;
        let ct = ct_at_zero - ct_slope * lambda0;
        let ground_effect_factor = ge.factor(lambda0);
        // From here on the blade pitch includes the elastic twist at this thrust.
        let tip_twist = kappa * ct;
        let (th0, thtw) = match &self.dynamic_twist {
            Some(d) => (th0 + d.alpha * tip_twist, thtw + d.beta * tip_twist),
            None => (th0, thtw),
        };

        // Flapping in wind axes (harmonic balance of the centre-spring flap equation
        // β'' + λβ² β = γ/2 ∫ r̄ (ū_T² θ + ū_T ū_P) dr̄ + 2(p̄ cos ψ − q̄ sin ψ)).
        // γ = ρ a c R⁴ / Iβ: the file gives it at sea-level ISA (uh60a.md [S1]); it scales with
        // the air density (the thesis flew sea level only, so its γ was a constant).
        let g2 = 0.5 * p.lock_number * inp.density / super::RHO0;
        let lb2 = p.flap_frequency_ratio_sq;
        let kb = lb2 - 1.0;
        let m0 = lz * THIRD
            + th0 * (0.25 + 0.25 * mu2)
            + thtw * (0.2 + mu2 * SIXTH)
            + mu * th1sw * THIRD
            + mu * ws * SIXTH;
        // rc, rs: the aerodynamic and gyroscopic forcing of the cyclic flap equations.
        let rc_of = |beta0: f64| {
            g2 * (-mu * beta0 * THIRD + th1cw * (0.25 + 0.125 * mu2) + 0.25 * wc) + 2.0 * pw
        };
        let rs = g2
            * (0.5 * mu * lz
                + th1sw * (0.25 + 0.375 * mu2)
                + 2.0 * mu * th0 * THIRD
                + 0.5 * mu * thtw
                + 0.25 * ws)
            - 2.0 * qw;
        let a = g2 * (0.25 + 0.125 * mu2);
        let b = g2 * (0.25 - 0.125 * mu2);
        let det = kb * kb + a * b;
        let qs_beta0 = g2 * m0 / lb2;
        let qs_rc = rc_of(qs_beta0);
        let qs_b1cw = (kb * qs_rc - a * rs) / det;
        let qs_b1sw = (kb * rs + b * qs_rc) / det;
        let (qs_b1s, qs_b1c) = unrot(qs_b1sw, qs_b1cw);
        let flap_quasi_steady = [qs_beta0, qs_b1c, qs_b1s];
        let (b0, b1c, b1s, flap_acceleration) = match flap_w {
            None => (qs_beta0, qs_b1cw, qs_b1sw, [0.0; 3]),
            Some((bw, _)) => {
                let (b0, b1c, b1s) = (bw[0], bw[1], bw[2]);
                let rc = rc_of(b0);
                // Multiblade flap equations (per rev², wind axes; with d = 0 and zero
                // accelerations they are the closed form above). The inertial operator is
                // isotropic, so the cyclic pair turns back to hub axes unchanged. Omitted: the
                // body angular accelerations and Ω̇ in the blade's inertial forcing.
                let acc0 = g2 * (m0 - 0.25 * d0 - mu * d1s * SIXTH) - lb2 * b0;
                let accc = rc - a * b1s - 0.25 * g2 * d1c - 2.0 * d1s - kb * b1c;
                let accs =
                    rs + b * b1c - g2 * (mu * d0 * THIRD + 0.25 * d1s) + 2.0 * d1c - kb * b1s;
                let (hs, hc) = unrot(accs, accc);
                let w2 = omega * omega;
                (b0, b1c, b1s, [w2 * acc0, w2 * hc, w2 * hs])
            }
        };

        // In-plane forces and torque (harmonic averages; δ normalised by a0).
        let delta = (p.delta0 + p.delta2 * ct * ct) / p.lift_slope;
        let mut cx2 = lz * (0.5 * mu * th0 + 0.25 * mu * thtw + 0.25 * th1sw + 0.5 * ws)
            - 0.25 * b0 * b0 * mu
            + b0 * (-b1s + th1cw + wc) * SIXTH
            - 0.25 * b1c * b1c * mu
            + b1c * (0.75 * lz + 0.25 * mu * th1sw - mu * ws / 16.0 + th0 * THIRD + 0.25 * thtw)
            - b1s * mu * wc / 16.0
            - 0.5 * delta * mu
            + mu * th1cw * wc / 16.0
            + 3.0 * mu * th1sw * ws / 16.0
            + th0 * ws * SIXTH
            + thtw * ws / 8.0;
        let mut cy2 = lz * (0.25 * th1cw + 0.5 * wc)
            + b0 * (-1.5 * lz * mu + b1c * mu2
                - b1c * SIXTH
                - 0.5 * mu2 * th1sw
                - 0.75 * mu * th0
                - 0.5 * mu * thtw
                - th1sw * SIXTH
                - ws * SIXTH)
            + b1c * (0.25 * b1s * mu - 0.25 * mu * th1cw - 7.0 * mu * wc / 16.0)
            + b1s
                * (-0.75 * lz
                    - 0.5 * mu2 * th0
                    - 0.25 * mu2 * thtw
                    - 0.5 * mu * th1sw
                    - 5.0 * mu * ws / 16.0
                    - th0 * THIRD
                    - 0.25 * thtw)
            + mu * th1cw * ws / 16.0
            + mu * th1sw * wc / 16.0
            + th0 * wc * SIXTH
            + thtw * wc / 8.0;
        let mut cq2 = -0.5 * lz * lz + lz * (-0.25 * mu * th1sw - th0 * THIRD - 0.25 * thtw)
            - 0.25 * b0 * b0 * mu2
            + b0 * (-b1s * mu * THIRD + mu * th1cw * SIXTH + mu * wc * THIRD)
            - b1c * b1c * (3.0 * mu2 / 16.0 + 0.125)
            + b1c * (0.5 * lz * mu + mu2 * th1sw / 16.0 - 0.125 * th1sw - 0.25 * ws)
            - b1s * b1s * (mu2 / 16.0 + 0.125)
            + b1s * (mu2 * th1cw / 16.0 + 0.125 * th1cw + 0.25 * wc)
            + 0.25 * delta * (1.0 + mu2)
            - mu * th0 * ws * SIXTH
            - mu * thtw * ws / 8.0
            - 0.125 * (th1cw * wc + th1sw * ws + wc * wc + ws * ws);
        if flap_w.is_some() {
            // Flap-rate terms of the same harmonic averages (derived symbolically with β' ≠ 0;
            // with d = 0 they vanish and the thesis's closed forms above are exact).
            cx2 += d0
                * (-0.5 * b1c + d1s * THIRD
                    - 0.25 * mu * th0
                    - mu * thtw * SIXTH
                    - th1sw * SIXTH
                    - ws * THIRD)
                + d1c * (-b0 * SIXTH + b1s * mu / 16.0 - mu * th1cw / 16.0)
                + d1s
                    * (b1c * mu / 16.0
                        - 0.5 * lz
                        - 3.0 * mu * th1sw / 16.0
                        - th0 * SIXTH
                        - 0.125 * thtw);
            cy2 += d0 * (0.75 * b0 * mu + 0.5 * b1s + d1c * THIRD - th1cw * SIXTH - wc * THIRD)
                + d1c
                    * (7.0 * b1c * mu / 16.0
                        - 0.5 * lz
                        - mu * th1sw / 16.0
                        - th0 * SIXTH
                        - 0.125 * thtw)
                + d1s * (b0 * SIXTH + 5.0 * b1s * mu / 16.0 - mu * th1cw / 16.0);
            cq2 += -0.25 * d0 * d0
                + d0 * (-b1c * mu * THIRD
                    + 2.0 * lz * THIRD
                    + mu * th1sw * SIXTH
                    + 0.25 * th0
                    + 0.2 * thtw)
                - 0.125 * d1c * d1c
                + d1c * (-b0 * mu * THIRD - 0.25 * b1s + 0.125 * th1cw + 0.25 * wc)
                - 0.125 * d1s * d1s
                + d1s
                    * (0.25 * b1c
                        + mu * th0 * SIXTH
                        + 0.125 * mu * thtw
                        + 0.125 * th1sw
                        + 0.25 * ws);
        }
        if let Some(c) = &self.compressibility {
            let (dq, dh) = compressibility_terms(c, mu, omega_r, inp.temperature, p.lift_slope);
            cq2 += dq;
            cx2 -= dh;
        }

        // Pitt–Peters (Peters & HaQuang 1988): M λ' + V L̃⁻¹ (λ0/k_G, λ1s, λ1c) = (CT, Cs, Cc)
        // per rev, wind axes. Cs, Cc are the aerodynamic first-harmonic flap moments (lift on
        // the advancing side, lift over the tail: Cc > 0 means more lift downstream), so in
        // rotorsim's signs L̃ is Peters' symmetric matrix times diag(1, −1, −1): L̃0c = −k,
        // L̃c0 = +k, never singular (the symmetric form is, at χ = 77.7°). Dividing λ0 by the
        // ground-effect factor makes the steady state the Newton residual's (k_G CT/(2 V_T)).
        let inflow_rate = if inp.inflow.is_some() {
            let mc = -mu * b0 * THIRD + th1cw * (0.25 + 0.125 * mu2) + 0.25 * wc
                - (0.25 + 0.125 * mu2) * b1s
                - 0.25 * d1c;
            let ms = 0.5 * mu * lz
                + th1sw * (0.25 + 0.375 * mu2)
                + 2.0 * mu * th0 * THIRD
                + 0.5 * mu * thtw
                + 0.25 * ws
                + (0.25 - 0.125 * mu2) * b1c
                - mu * d0 * THIRD
                - 0.25 * d1s;
            let (cs, cc) = (0.25 * a0s * ms, 0.25 * a0s * mc);
            let v_t = (mu2 + through * through)
                .sqrt()
                .max(PITT_PETERS_MIN_MASS_FLOW);
            let v_m = ((mu2 + through * (through + lambda0)) / v_t).max(PITT_PETERS_MIN_MASS_FLOW);
            let x = if through > 0.0 {
                (mu / ((mu2 + through * through).sqrt() + through)).min(1.0)
            } else {
                1.0
            };
            let k = 15.0 * std::f64::consts::PI / 64.0 * x;
            let (l00, lss, lcc, l0c, lc0) = (0.5, 2.0 * (1.0 + x * x), 2.0 * (1.0 - x * x), -k, k);
            let det_c = l00 * lcc - l0c * lc0;
            let l0_oge = lambda0 / ground_effect_factor.max(0.05);
            let inv0 = (lcc * l0_oge - l0c * l1cw) / det_c;
            let invc = (-lc0 * l0_oge + l00 * l1cw) / det_c;
            let invs = l1sw / lss;
            // dv/dt = ΩR · Ω · M⁻¹(…); M = diag(8/(3π), 16/(45π), 16/(45π)).
            let scale = omega_r * omega;
            let m0_inv = 3.0 * std::f64::consts::PI / 8.0;
            let m1_inv = 45.0 * std::f64::consts::PI / 16.0;
            let dl0 = scale * m0_inv * (ct - v_t * inv0);
            let dls = scale * m1_inv * (cs - v_m * invs);
            let dlc = scale * m1_inv * (cc - v_m * invc);
            let (hs, hc) = unrot(dls, dlc);
            [dl0, hs, hc]
        } else {
            [0.0; 3]
        };

        let norm_force =
            inp.density * omega_r * omega_r * std::f64::consts::PI * p.radius * p.radius;
        let thrust = ct * norm_force;
        let x_w = 0.5 * a0s * cx2 * norm_force;
        let y_w = 0.5 * a0s * cy2 * norm_force;
        let torque = 0.5 * a0s * cq2 * norm_force * p.radius;

        // Back to hub axes (inverse of the wind rotation).
        let (beta1s, beta1c) = unrot(b1s, b1c);
        let force_hub = Vector3::new(cw * x_w - sw * y_w, sw * x_w + cw * y_w, -thrust);
        // Hub moments: stiffness (eq. 2-38/2-39; Kβ ∝ Ω²), torque tilt (eq. 2-46/2-47, sign
        // corrected) and the torque reaction on the fuselage (+z for an anticlockwise rotor).
        let speed_ratio = omega / p.omega;
        let k_hub = 0.5 * p.blades * p.hub_stiffness * (speed_ratio * speed_ratio);
        let moment_hub = Vector3::new(
            -k_hub * beta1s - 0.5 * torque * beta1c,
            -k_hub * beta1c + 0.5 * torque * beta1s,
            torque,
        );
        let force = self.to_body(force_hub);
        let moment = self.to_body(moment_hub) + p.hub_body.cross(&force);
        MainRotorOutput {
            loads: Loads { force, moment },
            thrust,
            ct,
            torque,
            power: torque * omega,
            lambda0,
            mu,
            mu_z,
            beta0: b0,
            beta1c,
            beta1s,
            ground_effect_factor,
            inflow_iterations: iters,
            flap_quasi_steady,
            flap_acceleration,
            inflow_rate,
            tip_twist,
        }
    }
}

/// Cheeseman–Bennett ground effect on the uniform inflow.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GroundEffect {
    /// (R / 4z)², or 0 out of ground effect.
    k: f64,
    mu: f64,
}

impl GroundEffect {
    /// Ground effect for hub height ratio z/R and advance ratio µ.
    pub(crate) fn new(enabled: bool, z_ratio: f64, mu: f64) -> Self {
        let k = if enabled && z_ratio.is_finite() {
            let z = z_ratio.max(MIN_GROUND_HEIGHT_RATIO);
            1.0 / (16.0 * z * z)
        } else {
            0.0
        };
        Self { k, mu }
    }
    /// None: no ground effect at all.
    pub(crate) fn none() -> Self {
        Self { k: 0.0, mu: 0.0 }
    }
    /// λ_IGE / λ_OGE at inflow λ (eq. 2-58).
    pub(crate) fn factor(&self, lambda: f64) -> f64 {
        if self.k == 0.0 {
            return 1.0;
        }
        let l2 = lambda * lambda;
        // k / (1 + (µ/λ)²) written without dividing by λ.
        1.0 - self.k * l2 / (l2 + self.mu * self.mu).max(1e-30)
    }
}

/// The momentum/blade-element inflow balance of one rotor.
#[derive(Debug, Clone, Copy)]
pub(crate) struct InflowProblem {
    /// CT at λ0 = 0.
    pub ct_at_zero: f64,
    /// −dCT/dλ0.
    pub ct_slope: f64,
    /// Advance ratio.
    pub mu: f64,
    /// Normal velocity ratio (+ down through the disc... i.e. air from below).
    pub mu_z: f64,
    /// Ground effect.
    pub ground: GroundEffect,
    /// Newton damping f_j (eq. 2-53).
    pub damping: f64,
}

impl InflowProblem {
    /// g(λ) = λ − k_G CT(λ) / (2 √Λ), Λ = µ² + (λ − µz)² (eq. 2-49/2-50).
    fn residual(&self, lambda: f64) -> f64 {
        let ct = self.ct_at_zero - self.ct_slope * lambda;
        let big = (self.mu * self.mu + (lambda - self.mu_z).powi(2)).max(1e-12);
        lambda - self.ground.factor(lambda) * ct / (2.0 * big.sqrt())
    }
}

/// Solves the inflow: damped Newton–Raphson (eq. 2-51…2-53) from `guess`; where it does not
/// converge (vortex-ring descent, where Λ → 0 and the momentum balance is ill-conditioned) a
/// bracketing bisection on the same residual gives the root nearest the guess. Returns the
/// inflow and the Newton iterations used (0 for the fallback).
///
/// Damping 0.6 is applied while the step is large; once |Δλ| < 1e-4 the full Newton step is
/// taken, so convergence is quadratic near the root (the damping only guards the far field).
pub(crate) fn solve_inflow(pr: InflowProblem, guess: f64) -> (f64, u32) {
    let mut lambda = if guess.is_finite() { guess } else { 0.05 };
    for it in 1..=INFLOW_MAX_ITER {
        let ct = pr.ct_at_zero - pr.ct_slope * lambda;
        let d = lambda - pr.mu_z;
        let big = (pr.mu * pr.mu + d * d).max(1e-12);
        let sq = big.sqrt();
        let kg = pr.ground.factor(lambda);
        let g = lambda - kg * ct / (2.0 * sq);
        // dg/dλ with k_G held: 1 + k_G s_CT/(2√Λ) + k_G CT d / (2 Λ^{3/2}), s_CT = −dCT/dλ.
        let dg = 1.0 + kg * pr.ct_slope / (2.0 * sq) + kg * ct * d / (2.0 * big * sq);
        if dg.abs() < 1e-9 || !dg.is_finite() {
            break;
        }
        let h = -g / dg;
        let f = if h.abs() < 1e-4 { 1.0 } else { pr.damping };
        lambda += f * h;
        if !lambda.is_finite() {
            break;
        }
        if h.abs() < INFLOW_TOL {
            return (lambda, it as u32);
        }
    }
    (
        bracket_inflow(&pr, if guess.is_finite() { guess } else { 0.05 }),
        0,
    )
}

/// Bisection fallback: scans outwards from the guess for a sign change of the residual.
fn bracket_inflow(pr: &InflowProblem, guess: f64) -> f64 {
    let g = |l: f64| pr.residual(l);
    let mut step = 1e-3;
    let (mut lo, mut hi) = (guess, guess);
    let g0 = g(guess);
    if g0 == 0.0 {
        return guess;
    }
    // Expand symmetrically until one side changes sign (|λ| ≤ 2 covers every physical case).
    let mut bracket = None;
    while step < 2.0 {
        lo = guess - step;
        hi = guess + step;
        if g(hi).signum() != g0.signum() {
            bracket = Some((guess, hi));
            break;
        }
        if g(lo).signum() != g0.signum() {
            bracket = Some((lo, guess));
            break;
        }
        step *= 1.6;
    }
    let Some((mut a, mut b)) = bracket else {
        // No root found (cannot happen for CT of bounded size); keep a finite value.
        return guess.clamp(lo, hi);
    };
    let mut ga = g(a);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        let gm = g(m);
        if gm == 0.0 || (b - a).abs() < INFLOW_TOL {
            return m;
        }
        if gm.signum() == ga.signum() {
            a = m;
            ga = gm;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hover_inflow_matches_momentum_theory() {
        // Hover OGE with µ = µz = 0: λ0 = sqrt(CT/2) exactly.
        let pr = InflowProblem {
            ct_at_zero: 0.01,
            ct_slope: 0.1,
            mu: 0.0,
            mu_z: 0.0,
            ground: GroundEffect::none(),
            damping: 0.6,
        };
        let (l, it) = solve_inflow(pr, 0.05);
        let ct = 0.01 - 0.1 * l;
        assert!(it > 0);
        assert!((l - (ct / 2.0).sqrt()).abs() < 1e-12, "λ = {l}");
    }

    #[test]
    fn vortex_ring_descent_gives_finite_inflow() {
        // Descent at µz ≈ λh with µ = 0: Λ passes through zero.
        for k in 0..200 {
            let mu_z = 0.0005 * f64::from(k);
            let pr = InflowProblem {
                ct_at_zero: 0.0065,
                ct_slope: 0.117,
                mu: 0.0,
                mu_z,
                ground: GroundEffect::none(),
                damping: 0.6,
            };
            let (l, _) = solve_inflow(pr, mu_z);
            assert!(l.is_finite());
            assert!(
                pr.residual(l).abs() < 1e-6,
                "µz = {mu_z}: λ = {l}, g = {}",
                pr.residual(l)
            );
        }
    }
}

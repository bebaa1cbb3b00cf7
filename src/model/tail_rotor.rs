//! Tail rotor: thrust with its own Newton–Raphson inflow, δ3 coupling, cant, fin blockage.
//!
//! Thesis section 2-4. The in-plane forces of the tail rotor are neglected, as in the thesis;
//! the thrust acts along the canted shaft (right and Γ up), so its vertical component and the
//! resulting pitching moment are kept (the thesis resolves only Y). Corrections to the PDF
//! text: eq. 2-66 gains the linear-twist term θtw (1 + µT²)/4, since the TM-85890 tail-rotor
//! pitch is a root pitch with −18° twist; eq. 2-70 is written with k3 = tan δ3 and the coupling
//! θ = θ0T − k3 β0T (the thesis's signs correspond to k3 = −tan δ3).

use nalgebra::Vector3;

use super::loads::Loads;
use super::main_rotor::{GroundEffect, InflowProblem, solve_inflow};
use super::params::TailRotorParams;

/// Inputs of the tail rotor.
#[derive(Debug, Clone, Copy)]
pub struct TailRotorInputs {
    /// CG velocity relative to the air, body axes (m/s).
    pub velocity_body: Vector3<f64>,
    /// Angular velocity, body axes (rad/s).
    pub angular_velocity_body: Vector3<f64>,
    /// Root collective θ0T (rad) from the pedals.
    pub theta0: f64,
    /// Air density (kg/m³).
    pub density: f64,
    /// Main-rotor downwash velocity λ0 ΩR (m/s, + down).
    pub main_rotor_downwash: f64,
    /// Airspeed (m/s), for the fin-blockage fade.
    pub airspeed: f64,
    /// Starting guess for λ0T.
    pub lambda0_guess: f64,
    /// Newton damping.
    pub damping: f64,
    /// Tail-rotor speed (rad/s).
    pub omega: f64,
}

/// Tail-rotor results.
#[derive(Debug, Clone, Copy, Default)]
pub struct TailRotorOutput {
    /// Loads about the CG, body axes.
    pub loads: Loads,
    /// Thrust (N), + to starboard along the canted shaft.
    pub thrust: f64,
    /// Thrust coefficient.
    pub ct: f64,
    /// Inflow λ0T.
    pub lambda0: f64,
    /// Effective collective after the δ3 correction θ0T* (rad).
    pub theta_effective: f64,
    /// Shaft power (W).
    pub power: f64,
}

/// Tail-rotor model.
#[derive(Debug, Clone)]
pub struct TailRotor {
    p: TailRotorParams,
    /// Unit thrust direction in body axes: (0, cos Γ, −sin Γ).
    thrust_dir: Vector3<f64>,
}

impl TailRotor {
    /// Builds the model.
    pub fn new(p: TailRotorParams) -> Self {
        let thrust_dir = Vector3::new(0.0, p.cant.cos(), -p.cant.sin());
        Self { p, thrust_dir }
    }

    /// Evaluates the tail rotor.
    pub fn evaluate(&self, inp: &TailRotorInputs) -> TailRotorOutput {
        let p = &self.p;
        let omega_r = inp.omega * p.radius;
        let mut v = inp.velocity_body + inp.angular_velocity_body.cross(&p.hub_body);
        v.z -= p.downwash_factor * inp.main_rotor_downwash; // eq. 2-68
        // Normal velocity along −thrust (eq. 2-69 generalised to the canted shaft).
        let vn = -v.dot(&self.thrust_dir);
        let mu_z = vn / omega_r;
        let v_in_plane = v + self.thrust_dir * vn;
        let mu = v_in_plane.norm() / omega_r;
        let mu2 = mu * mu;
        // δ3: θ* = θ0T − k3 β0T(θ*), β0T = γT/8 [θ*(1+µ²) + θtw(4/5 + 2µ²/3) + 4/3 (µz − λ)].
        // γT at sea-level ISA in the file; it scales with the air density (as the main rotor's).
        let g8 = p.lock_number * inp.density / super::RHO0 / 8.0;
        let den = 1.0 + p.k3 * g8 * (1.0 + mu2);
        let th_a =
            (inp.theta0 - p.k3 * g8 * (p.twist * (0.8 + 2.0 * mu2 / 3.0) + 4.0 / 3.0 * mu_z)) / den;
        let th_b = p.k3 * g8 * (4.0 / 3.0) / den; // dθ*/dλ
        let a0s = p.lift_slope * p.solidity;
        let lin = 1.0 / 3.0 + 0.5 * mu2;
        let ct_at_zero = 0.5 * a0s * (th_a * lin + 0.5 * mu_z + 0.25 * (1.0 + mu2) * p.twist);
        let ct_slope = 0.5 * a0s * (0.5 - th_b * lin);
        let (lambda0, _) = solve_inflow(
            InflowProblem {
                ct_at_zero,
                ct_slope,
                mu,
                mu_z,
                ground: GroundEffect::none(),
                damping: inp.damping,
            },
            inp.lambda0_guess,
        );
        let ct = ct_at_zero - ct_slope * lambda0;
        let theta_effective = th_a + th_b * lambda0;
        let fade = (inp.airspeed / p.blockage_fade_speed).clamp(0.0, 1.0);
        let blockage = p.fin_blockage_factor + (1.0 - p.fin_blockage_factor) * fade;
        let norm = inp.density * std::f64::consts::PI * p.radius * p.radius * omega_r * omega_r;
        let thrust = blockage * ct * norm;
        let cq = -(mu_z - lambda0) * ct + p.solidity * p.delta0 / 8.0 * (1.0 + 3.0 * mu2);
        TailRotorOutput {
            loads: Loads::at_point(self.thrust_dir * thrust, p.hub_body),
            thrust,
            ct,
            lambda0,
            theta_effective,
            power: cq * norm * omega_r,
        }
    }
}

//! Motion cues at the pilot station, from the step's own model evaluation (not finite
//! differences of recorded states): specific force f = (F_aero + F_gear)/m at the CG plus
//! ω̇ × r + ω × (ω × r) for the station's offset r (`[pilot_station]`), body rates ω, angular
//! accelerations ω̇ (the derivative the integrator used), Euler angles.

use nalgebra::Vector3;

use crate::model::{Evaluation, Helicopter, State};

/// What the pilot feels at one instant (body axes, SI).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Cue {
    /// Simulation time (s).
    pub time: f64,
    /// Specific force at the pilot's head (m/s²): (0, 0, −g) in a level hover.
    pub specific_force: Vector3<f64>,
    /// Body angular rate p, q, r (rad/s).
    pub angular_rate: Vector3<f64>,
    /// Body angular acceleration (rad/s²).
    pub angular_acceleration: Vector3<f64>,
    /// Euler roll, pitch, yaw (rad).
    pub euler: [f64; 3],
}

/// The cue at the pilot station of `model` at `state`, with `eval` the model evaluated there.
pub fn pilot_cue(model: &Helicopter, state: &State, eval: &Evaluation) -> Cue {
    cue_at(model.params().pilot_station, state, eval)
}

/// The cue at the point `r` (body axes from the CG, m).
pub fn cue_at(r: Vector3<f64>, state: &State, eval: &Evaluation) -> Cue {
    let w = state.angular_velocity_body;
    let d = &eval.derivative;
    let wd = Vector3::new(d[10], d[11], d[12]);
    let (roll, pitch, yaw) = state.euler();
    Cue {
        time: state.time,
        specific_force: eval.specific_force_body + wd.cross(&r) + w.cross(&w.cross(&r)),
        angular_rate: w,
        angular_acceleration: wd,
        euler: [roll, pitch, yaw],
    }
}

/// Body rates `w` (p, q, r) as Euler-angle rates (φ̇, θ̇, ψ̇) at roll `phi`, pitch `theta`
/// (z-y-x); cos θ is floored at 1e-6 so the pole stays finite.
pub fn euler_rates(w: &Vector3<f64>, phi: f64, theta: f64) -> Vector3<f64> {
    let (sp, cp) = phi.sin_cos();
    let ct = theta.cos().max(1e-6);
    Vector3::new(
        w.x + (w.y * sp + w.z * cp) * theta.tan(),
        w.y * cp - w.z * sp,
        (w.y * sp + w.z * cp) / ct,
    )
}

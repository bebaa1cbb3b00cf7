//! Trim: Newton's method with a central-difference Jacobian over the four pilot controls plus
//! pitch and roll attitude, for a flight condition (airspeed, climb, sideslip, turn rate).

use nalgebra::{SMatrix, SVector, Vector3};

use super::controls::PilotInputs;
use super::helicopter::{Environment, Evaluation, Helicopter};
use super::state::{State, attitude_from_euler};

/// A requested steady flight condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimRequest {
    /// True airspeed along the flight path (m/s).
    pub airspeed: f64,
    /// Climb rate (m/s, + up).
    pub climb_rate: f64,
    /// Sideslip: track minus heading (rad), + when the air comes from the right.
    pub sideslip: f64,
    /// Turn rate about the vertical (rad/s, + to the right).
    pub turn_rate: f64,
    /// CG height above the ground (m); the default is high enough to be out of ground effect.
    pub altitude: f64,
}

impl TrimRequest {
    /// Level, straight flight at `airspeed` (m/s) out of ground effect.
    pub fn level(airspeed: f64) -> Self {
        Self {
            airspeed,
            climb_rate: 0.0,
            sideslip: 0.0,
            turn_rate: 0.0,
            altitude: 300.0,
        }
    }
}

/// A converged trim.
#[derive(Debug, Clone, Copy)]
pub struct TrimPoint {
    /// The condition trimmed for.
    pub request: TrimRequest,
    /// Trim pilot inputs.
    pub inputs: PilotInputs,
    /// Trim state (heading 0 along the track minus sideslip, at the origin, t = 0).
    pub state: State,
    /// The evaluation at trim (loads, flapping, power).
    pub evaluation: Evaluation,
    /// Newton iterations taken.
    pub iterations: u32,
    /// Final weighted residual norm (m/s² and 10× rad/s²).
    pub residual: f64,
}

/// Trim failed: the report says how far it got.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "trim did not converge for {airspeed_kt:.1} kt, climb {climb_rate:.2} m/s: {reason} after {iterations} iterations, \
     residual {residual:.3e} (controls {controls_pct:?} %, pitch {pitch_deg:.2} deg, roll {roll_deg:.2} deg)"
)]
pub struct TrimError {
    /// Requested airspeed (kt).
    pub airspeed_kt: f64,
    /// Requested climb rate (m/s).
    pub climb_rate: f64,
    /// Why it stopped.
    pub reason: String,
    /// Iterations taken.
    pub iterations: u32,
    /// Final weighted residual norm.
    pub residual: f64,
    /// Last control estimate (collective, lon, lat, pedal) in %.
    pub controls_pct: [f64; 4],
    /// Last pitch estimate (deg).
    pub pitch_deg: f64,
    /// Last roll estimate (deg).
    pub roll_deg: f64,
}

/// Unknowns: collective, lon, lat, pedal (%), pitch, roll (rad).
type X = SVector<f64, 6>;

/// Convergence tolerance on the weighted residual (m/s²).
const TOL: f64 = 1e-7;
const MAX_ITER: u32 = 60;
/// Weight of angular accelerations (rad/s²) against linear ones (m/s²).
const ANGULAR_WEIGHT: f64 = 10.0;

/// The hover-like first guess used when none is given.
pub fn default_guess() -> (PilotInputs, f64, f64) {
    (
        PilotInputs {
            collective_pct: 55.0,
            lon_cyclic_pct: 50.0,
            lat_cyclic_pct: 50.0,
            pedal_pct: 30.0,
        },
        4f64.to_radians(),
        -2f64.to_radians(),
    )
}

/// Builds the state for unknowns `x` (blade pitch at the commanded values, inflow settled).
fn state_for(
    heli: &Helicopter,
    req: &TrimRequest,
    x: &X,
    env: &Environment<'_>,
    lambda: (f64, f64),
) -> (State, PilotInputs) {
    let inputs = PilotInputs::from_array([x[0], x[1], x[2], x[3]]);
    let (pitch, roll) = (x[4], x[5]);
    let yaw = -req.sideslip;
    let q = attitude_from_euler(roll, pitch, yaw);
    let vh = (req.airspeed * req.airspeed - req.climb_rate * req.climb_rate)
        .max(0.0)
        .sqrt();
    let v_world = Vector3::new(vh, 0.0, -req.climb_rate) + env.wind_ned;
    let v_body = q.inverse() * v_world;
    let w_body = q.inverse() * Vector3::new(0.0, 0.0, req.turn_rate);
    let mut s = State {
        time: 0.0,
        position_ned: Vector3::new(0.0, 0.0, -req.altitude),
        velocity_body: v_body,
        world_from_body: q,
        angular_velocity_body: w_body,
        blade_pitch: Default::default(),
        pitch_bias_pct: 0.0,
        lambda0_main: lambda.0,
        lambda0_tail: lambda.1,
        gear: Default::default(),
        rotor: crate::model::RotorStates::at_speed(heli.params().main_rotor.omega),
        sas: Default::default(),
    };
    // The PBA's steady command, from the equivalent airspeed it reads (as in the dynamics).
    let rho = super::atmosphere::isa(env.field_elevation + req.altitude).density;
    let equivalent_airspeed = super::atmosphere::equivalent_airspeed(req.airspeed, rho);
    s.pitch_bias_pct = heli
        .controls()
        .pitch_bias_command(pitch, w_body.y, equivalent_airspeed);
    // The SAS at its steady state for this flight: the rate paths washed out or at their
    // steady value, the attitude and accelerometer paths holding their outputs. In steady
    // flight the specific force is ω × v − g (v̇ = 0, ω̇ = 0), plus ω × (ω × r) at the sensor.
    let mut offsets = None;
    if let Some(sas) = heli.params().engaged_sas() {
        let g_body = q.inverse() * Vector3::new(0.0, 0.0, super::atmosphere::G0);
        let r = sas.accelerometer_body;
        let f = w_body.cross(&v_body) - g_body + w_body.cross(&w_body.cross(&r));
        let v_air = v_body - q.inverse() * env.wind_ned;
        let eas = super::atmosphere::equivalent_airspeed(v_air.norm(), rho);
        s.sas = sas.steady(&super::sas::SasSensors::new(w_body, roll, f.y, eas));
        offsets = Some(sas.offsets(&s.sas));
    }
    s.blade_pitch = heli.controls().command(
        &inputs,
        (roll, pitch),
        (w_body.x, w_body.y),
        s.pitch_bias_pct,
        offsets.as_ref(),
    );
    (heli.settle_rotor(&s, &inputs, env), inputs)
}

fn residual(
    heli: &Helicopter,
    req: &TrimRequest,
    x: &X,
    env: &Environment<'_>,
    lambda: (f64, f64),
) -> (SVector<f64, 6>, Evaluation, State, PilotInputs) {
    let (s, u) = state_for(heli, req, x, env, lambda);
    let e = heli.evaluate(&s, &u, env);
    let d = e.derivative;
    let r = SVector::<f64, 6>::from([
        d[3],
        d[4],
        d[5],
        ANGULAR_WEIGHT * d[10],
        ANGULAR_WEIGHT * d[11],
        ANGULAR_WEIGHT * d[12],
    ]);
    (r, e, s, u)
}

/// Trims from the default first guess.
pub fn trim(
    heli: &Helicopter,
    req: &TrimRequest,
    env: &Environment<'_>,
) -> Result<TrimPoint, TrimError> {
    let (u, pitch, roll) = default_guess();
    trim_from(heli, req, env, &u, pitch, roll)
}

/// Trims from a given first guess (continuation from a neighbouring trim converges faster).
pub fn trim_from(
    heli: &Helicopter,
    req: &TrimRequest,
    env: &Environment<'_>,
    guess: &PilotInputs,
    pitch_guess: f64,
    roll_guess: f64,
) -> Result<TrimPoint, TrimError> {
    let a = guess.to_array();
    let mut x = X::from([a[0], a[1], a[2], a[3], pitch_guess, roll_guess]);
    let mut lambda = (0.05, 0.05);
    let fail = |x: &X, it: u32, res: f64, reason: &str| TrimError {
        airspeed_kt: req.airspeed / crate::io::units::MPS_PER_KT,
        climb_rate: req.climb_rate,
        reason: reason.to_string(),
        iterations: it,
        residual: res,
        controls_pct: [x[0], x[1], x[2], x[3]],
        pitch_deg: x[4].to_degrees(),
        roll_deg: x[5].to_degrees(),
    };
    let steps = X::from([1e-3, 1e-3, 1e-3, 1e-3, 1e-6, 1e-6]);
    let max_step = X::from([10.0, 10.0, 10.0, 10.0, 0.1, 0.1]);
    for it in 0..=MAX_ITER {
        let (r, e, s, u) = residual(heli, req, &x, env, lambda);
        lambda = (e.main_rotor.lambda0, e.tail_rotor.lambda0);
        let norm = r.norm();
        if !norm.is_finite() {
            return Err(fail(&x, it, norm, "non-finite residual"));
        }
        if norm < TOL {
            let in_range = u.to_array().iter().all(|c| (0.0..=100.0).contains(c));
            if !in_range {
                return Err(fail(&x, it, norm, "a control is outside 0-100 % of travel"));
            }
            // Settle the warm start at the solution so the state steps on smoothly.
            let mut state = s;
            state.lambda0_main = e.main_rotor.lambda0;
            state.lambda0_tail = e.tail_rotor.lambda0;
            return Ok(TrimPoint {
                request: *req,
                inputs: u,
                state,
                evaluation: e,
                iterations: it,
                residual: norm,
            });
        }
        if it == MAX_ITER {
            // A wheel on the ground makes the residual non-smooth (tyre contact and
            // friction), and a hover trim close to the ground stalls there: say which.
            let touching: Vec<String> = e
                .gear
                .wheels
                .iter()
                .zip(&heli.params().gear.wheels)
                .filter(|(w, _)| w.normal_force > 0.0)
                .map(|(_, p)| p.name.replace('_', " "))
                .collect();
            let reason = match touching.len() {
                0 => "iteration limit".to_string(),
                n => format!(
                    "iteration limit (the {} wheel{} {} the ground in this attitude: trim \
                     higher above it)",
                    touching.join(" and "),
                    if n == 1 { "" } else { "s" },
                    if n == 1 { "touches" } else { "touch" },
                ),
            };
            return Err(fail(&x, it, norm, &reason));
        }
        let mut jac = SMatrix::<f64, 6, 6>::zeros();
        for j in 0..6 {
            let mut xp = x;
            let mut xm = x;
            xp[j] += steps[j];
            xm[j] -= steps[j];
            let rp = residual(heli, req, &xp, env, lambda).0;
            let rm = residual(heli, req, &xm, env, lambda).0;
            jac.set_column(j, &((rp - rm) / (2.0 * steps[j])));
        }
        let Some(dx) = jac.lu().solve(&(-r)) else {
            return Err(fail(&x, it, norm, "singular Jacobian"));
        };
        // Limit the step, then backtrack until the residual decreases.
        let scale = (0..6)
            .map(|i| (dx[i].abs() / max_step[i]).max(1.0))
            .fold(1.0, f64::max);
        let dx = dx / scale;
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..12 {
            let xt = x + dx * t;
            let rt = residual(heli, req, &xt, env, lambda).0.norm();
            if rt.is_finite() && rt < norm {
                x = xt;
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        if !accepted {
            x += dx * t;
        }
    }
    Err(fail(&x, MAX_ITER, f64::NAN, "iteration limit"))
}

/// Trims from a neighbouring converged trim (its controls and attitude as the first guess),
/// or from the default guess without one.
pub fn trim_after(
    heli: &Helicopter,
    req: &TrimRequest,
    env: &Environment<'_>,
    previous: Option<&TrimPoint>,
) -> Result<TrimPoint, TrimError> {
    match previous {
        Some(p) => {
            let (roll, pitch, _) = p.state.euler();
            trim_from(heli, req, env, &p.inputs, pitch, roll)
        }
        None => trim(heli, req, env),
    }
}

/// Trims a sequence of conditions, each from the previous solution (continuation in airspeed
/// converges in 3–4 iterations where a cold start takes more). Stops at the first failure.
pub fn trim_sequence(
    heli: &Helicopter,
    requests: &[TrimRequest],
    env: &Environment<'_>,
) -> Result<Vec<TrimPoint>, TrimError> {
    let mut out: Vec<TrimPoint> = Vec::with_capacity(requests.len());
    for req in requests {
        let t = trim_after(heli, req, env, out.last())?;
        out.push(t);
    }
    Ok(out)
}

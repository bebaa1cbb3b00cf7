//! Linearisation about a trim: A, B by central differences, eigenvalues with mode names.
//!
//! States (14): u, v, w (m/s), p, q, r (rad/s), φ, θ, ψ (rad), θ0, θ1s, θ1c, θ0T (rad, the
//! actuators), PBA (%). Inputs (4): collective, longitudinal, lateral, pedal (% of travel).
//! The pitch-bias actuator is linear only below its 3 %/s rate limit (small perturbations).

use nalgebra::{Complex, DMatrix, SMatrix, Vector3};

use crate::model::{Environment, Helicopter, PilotInputs, State, TrimPoint, attitude_from_euler};

/// Number of linear states.
pub const N_STATES: usize = 14;
/// Number of inputs.
pub const N_INPUTS: usize = 4;
/// State names with units, in order.
pub const STATE_NAMES: [&str; N_STATES] = [
    "u_m_s",
    "v_m_s",
    "w_m_s",
    "p_rad_s",
    "q_rad_s",
    "r_rad_s",
    "phi_rad",
    "theta_rad",
    "psi_rad",
    "theta0_rad",
    "theta1s_rad",
    "theta1c_rad",
    "theta0t_rad",
    "pitch_bias_pct",
];
/// Input names with units, in order.
pub const INPUT_NAMES: [&str; N_INPUTS] = [
    "collective_pct",
    "lon_cyclic_pct",
    "lat_cyclic_pct",
    "pedal_pct",
];

/// A linear model ẋ = A x + B u about a trim.
#[derive(Debug, Clone)]
pub struct LinearModel {
    /// State matrix.
    pub a: SMatrix<f64, N_STATES, N_STATES>,
    /// Input matrix.
    pub b: SMatrix<f64, N_STATES, N_INPUTS>,
    /// Eigenvalues with their mode names, sorted by real part (most unstable last).
    pub modes: Vec<Mode>,
}

/// One eigenvalue of A with a physical name.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Eigenvalue (1/s).
    pub eigenvalue: Complex<f64>,
    /// Name from the dominant states of the eigenvector.
    pub name: String,
}

impl Mode {
    /// Natural frequency |λ| (rad/s).
    pub fn natural_frequency(&self) -> f64 {
        self.eigenvalue.norm()
    }
    /// Damping ratio −Re λ / |λ| (1 for a stable real root, negative when unstable).
    pub fn damping_ratio(&self) -> f64 {
        let n = self.eigenvalue.norm();
        if n == 0.0 {
            1.0
        } else {
            -self.eigenvalue.re / n
        }
    }
}

fn state_from_x(trim: &TrimPoint, x: &[f64; N_STATES]) -> State {
    let mut s = trim.state;
    s.velocity_body = Vector3::new(x[0], x[1], x[2]);
    s.angular_velocity_body = Vector3::new(x[3], x[4], x[5]);
    s.world_from_body = attitude_from_euler(x[6], x[7], x[8]);
    s.blade_pitch = crate::model::BladePitch::from_array([x[9], x[10], x[11], x[12]]);
    s.pitch_bias_pct = x[13];
    s
}

fn x_from_state(s: &State) -> [f64; N_STATES] {
    let (phi, theta, psi) = s.euler();
    let b = s.blade_pitch.to_array();
    [
        s.velocity_body.x,
        s.velocity_body.y,
        s.velocity_body.z,
        s.angular_velocity_body.x,
        s.angular_velocity_body.y,
        s.angular_velocity_body.z,
        phi,
        theta,
        psi,
        b[0],
        b[1],
        b[2],
        b[3],
        s.pitch_bias_pct,
    ]
}

fn xdot(
    heli: &Helicopter,
    trim: &TrimPoint,
    x: &[f64; N_STATES],
    u: &[f64; N_INPUTS],
    env: &Environment<'_>,
) -> [f64; N_STATES] {
    let s = state_from_x(trim, x);
    let e = heli.evaluate(&s, &PilotInputs::from_array(*u), env);
    let d = e.derivative;
    let (phi, theta) = (x[6], x[7]);
    let (p, q, r) = (x[3], x[4], x[5]);
    // Euler kinematics (ZYX).
    let phi_dot = p + (q * phi.sin() + r * phi.cos()) * theta.tan();
    let theta_dot = q * phi.cos() - r * phi.sin();
    let psi_dot = (q * phi.sin() + r * phi.cos()) / theta.cos();
    [
        d[3], d[4], d[5], d[10], d[11], d[12], phi_dot, theta_dot, psi_dot, d[13], d[14], d[15],
        d[16], d[17],
    ]
}

/// Linearises about `trim` with central differences (steps 1e-4 in SI/rad units, 1e-3 %).
pub fn linearize(heli: &Helicopter, trim: &TrimPoint, env: &Environment<'_>) -> LinearModel {
    let x0 = x_from_state(&trim.state);
    let u0 = trim.inputs.to_array();
    let mut a = SMatrix::<f64, N_STATES, N_STATES>::zeros();
    let mut b = SMatrix::<f64, N_STATES, N_INPUTS>::zeros();
    for j in 0..N_STATES {
        let h = 1e-4;
        let (mut xp, mut xm) = (x0, x0);
        xp[j] += h;
        xm[j] -= h;
        let fp = xdot(heli, trim, &xp, &u0, env);
        let fm = xdot(heli, trim, &xm, &u0, env);
        for i in 0..N_STATES {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    for j in 0..N_INPUTS {
        let h = 1e-3;
        let (mut up, mut um) = (u0, u0);
        up[j] += h;
        um[j] -= h;
        let fp = xdot(heli, trim, &x0, &up, env);
        let fm = xdot(heli, trim, &x0, &um, env);
        for i in 0..N_STATES {
            b[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    let modes = name_modes(&a);
    LinearModel { a, b, modes }
}

/// Eigenvalues of A, each named from its eigenvector's dominant states.
fn name_modes(a: &SMatrix<f64, N_STATES, N_STATES>) -> Vec<Mode> {
    let eig = a.complex_eigenvalues();
    let ac =
        DMatrix::<Complex<f64>>::from_fn(N_STATES, N_STATES, |i, j| Complex::new(a[(i, j)], 0.0));
    let mut modes: Vec<Mode> = eig
        .iter()
        .map(|&l| {
            let v = eigenvector(&ac, l);
            Mode {
                eigenvalue: l,
                name: classify(l, &v),
            }
        })
        .collect();
    modes.sort_by(|x, y| {
        x.eigenvalue
            .re
            .total_cmp(&y.eigenvalue.re)
            .then(x.eigenvalue.im.total_cmp(&y.eigenvalue.im))
    });
    modes
}

/// Inverse iteration for the eigenvector of eigenvalue `l`.
fn eigenvector(a: &DMatrix<Complex<f64>>, l: Complex<f64>) -> Vec<Complex<f64>> {
    let n = a.nrows();
    let shift = l + Complex::new(1e-7 * (1.0 + l.norm()), 1e-7);
    let m = a - DMatrix::<Complex<f64>>::identity(n, n) * shift;
    let lu = m.lu();
    let mut v = nalgebra::DVector::<Complex<f64>>::from_element(n, Complex::new(1.0, 0.0));
    for _ in 0..3 {
        match lu.solve(&v) {
            Some(x) => {
                let norm = x.norm();
                if norm > 0.0 && norm.is_finite() {
                    v = x / Complex::new(norm, 0.0);
                }
            }
            None => break,
        }
    }
    v.iter().copied().collect()
}

/// Names a mode from the magnitudes of its eigenvector: velocities scaled by 1/(10 m/s) so
/// that 10 m/s weighs like 1 rad/s, attitude angles by |λ| so that they weigh as the rates
/// they come from (otherwise slow modes look like heading modes).
fn classify(l: Complex<f64>, v: &[Complex<f64>]) -> String {
    let ln = l.norm();
    let w = |i: usize| match i {
        0..=2 => v[i].norm() / 10.0,
        6..=8 => v[i].norm() * ln,
        _ => v[i].norm(),
    };
    let act: f64 = (9..14)
        .map(|i| if i == 13 { w(i) / 10.0 } else { w(i) })
        .sum();
    let lon = w(0) + w(4) + w(7);
    let lat = w(1) + w(3) + w(6);
    let heave = w(2);
    let yaw = w(5) + w(8);
    let oscill = l.im.abs() > 1e-6;
    if act > lon + lat + heave + yaw {
        return "actuator".to_string();
    }
    if l.norm() < 1e-6 {
        return if yaw >= lon.max(lat) {
            "heading (neutral)".into()
        } else {
            "neutral".into()
        };
    }
    let groups = [
        (lon, "longitudinal"),
        (lat, "lateral"),
        (heave, "heave"),
        (yaw, "yaw"),
    ];
    let (_, dom) = groups
        .iter()
        .copied()
        .fold((f64::MIN, ""), |a, b| if b.0 > a.0 { b } else { a });
    let stable = if l.re > 0.0 { "unstable " } else { "" };
    let kind = match (dom, oscill) {
        ("longitudinal", true) => "longitudinal oscillation (phugoid)",
        ("longitudinal", false) => {
            if w(4) > w(0) {
                "pitch subsidence"
            } else {
                "longitudinal velocity subsidence"
            }
        }
        ("lateral", true) => "lateral oscillation (Dutch roll)",
        ("lateral", false) => {
            if w(3) > w(1) {
                "roll subsidence"
            } else {
                "lateral velocity subsidence"
            }
        }
        ("heave", true) => "heave oscillation",
        ("heave", false) => "heave subsidence",
        (_, true) => "yaw oscillation",
        _ => "yaw subsidence / spiral",
    };
    format!("{stable}{kind}")
}

impl LinearModel {
    fn rows<const C: usize>(m: &SMatrix<f64, N_STATES, C>) -> Vec<Vec<f64>> {
        (0..N_STATES)
            .map(|i| (0..C).map(|j| m[(i, j)]).collect())
            .collect()
    }

    /// The model as JSON: state and input names, A, B and the modes (`airspeed_kt`: the
    /// trim it was linearised about).
    pub fn to_json(&self, airspeed_kt: f64) -> serde_json::Value {
        let modes: Vec<_> = self
            .modes
            .iter()
            .map(|m| {
                serde_json::json!({
                    "name": m.name, "real_per_s": m.eigenvalue.re, "imag_rad_s": m.eigenvalue.im,
                    "natural_frequency_rad_s": m.natural_frequency(), "damping_ratio": m.damping_ratio(),
                })
            })
            .collect();
        serde_json::json!({
            "airspeed_kt": airspeed_kt, "states": STATE_NAMES, "inputs": INPUT_NAMES,
            "a": Self::rows(&self.a), "b": Self::rows(&self.b), "eigenvalues": modes,
        })
    }

    /// The model as text: A, B (per % of travel) and the modes with ωn and ζ.
    pub fn to_table(&self, airspeed_kt: f64) -> String {
        use std::fmt::Write;
        let mut t = String::new();
        let _ = writeln!(
            t,
            "Linear model about level trim at {airspeed_kt} kt (states: {})",
            STATE_NAMES.join(", ")
        );
        let _ = writeln!(t, "\nA =");
        for (name, r) in STATE_NAMES.iter().zip(Self::rows(&self.a)) {
            let cells: String = r.iter().map(|v| format!("{v:>10.4}")).collect();
            let _ = writeln!(t, "{name:>12} {cells}");
        }
        let _ = writeln!(
            t,
            "\nB (per % of travel; inputs: {}) =",
            INPUT_NAMES.join(", ")
        );
        for (name, r) in STATE_NAMES.iter().zip(Self::rows(&self.b)) {
            let cells: String = r.iter().map(|v| format!("{v:>12.5}")).collect();
            let _ = writeln!(t, "{name:>12} {cells}");
        }
        let _ = writeln!(
            t,
            "\n{:>12} {:>12} {:>10} {:>8}  mode",
            "real (1/s)", "imag (rad/s)", "wn (rad/s)", "zeta"
        );
        for m in &self.modes {
            let _ = writeln!(
                t,
                "{:>12.4} {:>12.4} {:>10.4} {:>8.3}  {}",
                m.eigenvalue.re,
                m.eigenvalue.im,
                m.natural_frequency(),
                m.damping_ratio(),
                m.name
            );
        }
        t
    }
}

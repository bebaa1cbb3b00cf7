//! Linearisation about a trim: A, B by central differences, eigenvalues with mode names.
//!
//! States, model-sized: the 14 body and actuator states u, v, w (m/s), p, q, r (rad/s), φ, θ,
//! ψ (rad), θ0, θ1s, θ1c, θ0T (rad, the actuators), PBA (%), then the rotor states the model
//! integrates ([`ROTOR_STATE_NAMES`]: servo rates, flap, inflow, rotor speed and engines) and,
//! with the UH-60A SAS engaged, its states but the fade ([`crate::model::SAS_STATE_NAMES`]).
//! The extra states are indexed as [`RotorStates::to_array`] continued: index
//! `ROTOR_STATE_LEN + k` is SAS state k.
//! Inputs (4): collective, longitudinal, lateral, pedal (% of travel). The pitch-bias
//! actuator is linear only below its 3 %/s rate limit (small perturbations).

use nalgebra::{Complex, DMatrix, Vector3};

use crate::model::{
    Environment, FlapModel, Helicopter, InflowModel, PilotInputs, ROTOR_STATE_LEN,
    ROTOR_STATE_OFFSET, RotorSpeedModel, RotorStates, SAS_STATE_LEN, ServoModel, State, TrimPoint,
    attitude_from_euler,
};

/// Number of body and actuator states (always present, first).
pub const N_BODY: usize = 14;
/// Number of rigid-body states u…ψ (the first of the body states).
pub const N_RIGID: usize = 9;
/// Number of inputs.
pub const N_INPUTS: usize = 4;
/// Names of the body and actuator states with units, in order.
pub const STATE_NAMES: [&str; N_BODY] = [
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
/// The name of rotor state `i` ([`RotorStates::to_array`] order), or of SAS state
/// `i − ROTOR_STATE_LEN`.
pub fn extra_state_name(i: usize) -> &'static str {
    if i < ROTOR_STATE_LEN {
        ROTOR_STATE_NAMES[i]
    } else {
        crate::model::SAS_STATE_NAMES[i - ROTOR_STATE_LEN]
    }
}

/// Names of the rotor states, in [`RotorStates::to_array`] order.
pub const ROTOR_STATE_NAMES: [&str; ROTOR_STATE_LEN] = crate::model::ROTOR_STATE_NAMES;
/// Input names with units, in order.
pub const INPUT_NAMES: [&str; N_INPUTS] = [
    "collective_pct",
    "lon_cyclic_pct",
    "lat_cyclic_pct",
    "pedal_pct",
];

/// What a rotor state is, for naming modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Coning,
    ConingRate,
    Flap,
    FlapRate,
    Inflow,
    Servo,
    Drive,
    Sas,
}

fn rotor_kind(i: usize) -> Kind {
    match i {
        ROTOR_STATE_LEN.. => Kind::Sas,
        0 => Kind::Coning,
        1 | 2 => Kind::Flap,
        3 => Kind::ConingRate,
        4 | 5 => Kind::FlapRate,
        6..=8 => Kind::Inflow,
        9..=11 => Kind::Servo,
        _ => Kind::Drive,
    }
}

/// The rotor and SAS states that `heli` integrates (indices into [`RotorStates::to_array`],
/// then `ROTOR_STATE_LEN + k` for SAS state k).
pub fn rotor_states_of(heli: &Helicopter) -> Vec<usize> {
    let p = heli.params();
    let dy = &p.dynamics;
    let mut v = Vec::new();
    if dy.flap == FlapModel::Multiblade {
        v.extend(0..6);
    }
    if dy.inflow == InflowModel::PittPeters {
        v.extend(6..9);
    }
    if dy.servo == ServoModel::Genhel {
        v.extend(9..12);
    }
    if dy.rotor_speed == RotorSpeedModel::Governed {
        v.push(12);
        v.extend((0..p.drive_train.engines).map(|i| 13 + i));
        v.push(15);
    }
    if p.engaged_sas().is_some() {
        // Every SAS state but the 60 kt fade (a switch clamped to 0 or 1, not a dynamic state:
        // a central difference across its clamp is meaningless).
        v.extend(ROTOR_STATE_LEN..ROTOR_STATE_LEN + SAS_STATE_LEN - 1);
    }
    v
}

/// A linear model ẋ = A x + B u about a trim.
#[derive(Debug, Clone)]
pub struct LinearModel {
    /// State names with units: [`STATE_NAMES`], then the model's rotor and SAS states.
    pub names: Vec<&'static str>,
    /// State matrix (n × n).
    pub a: DMatrix<f64>,
    /// Input matrix (n × 4).
    pub b: DMatrix<f64>,
    /// Eigenvalues with their mode names, sorted by real part (most unstable last); empty
    /// when A holds a non-finite number or its eigenvalues do not converge (see
    /// [`LinearModel::check`]).
    pub modes: Vec<Mode>,
    /// The rotor and SAS states included (as [`rotor_states_of`] indexes them).
    rotor: Vec<usize>,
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

fn state_from_x(trim: &TrimPoint, rotor: &[usize], x: &[f64]) -> State {
    let mut s = trim.state;
    s.velocity_body = Vector3::new(x[0], x[1], x[2]);
    s.angular_velocity_body = Vector3::new(x[3], x[4], x[5]);
    s.world_from_body = attitude_from_euler(x[6], x[7], x[8]);
    s.blade_pitch = crate::model::BladePitch::from_array([x[9], x[10], x[11], x[12]]);
    s.pitch_bias_pct = x[13];
    let mut r = s.rotor.to_array();
    for (k, &i) in rotor.iter().enumerate() {
        if i < ROTOR_STATE_LEN {
            r[i] = x[N_BODY + k];
        } else {
            s.sas.0[i - ROTOR_STATE_LEN] = x[N_BODY + k];
        }
    }
    s.rotor = RotorStates::from_array(&r);
    s
}

fn x_from_state(s: &State, rotor: &[usize]) -> Vec<f64> {
    let (phi, theta, psi) = s.euler();
    let b = s.blade_pitch.to_array();
    let r = s.rotor.to_array();
    let mut x = vec![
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
    ];
    x.extend(rotor.iter().map(|&i| {
        if i < ROTOR_STATE_LEN {
            r[i]
        } else {
            s.sas.0[i - ROTOR_STATE_LEN]
        }
    }));
    x
}

fn xdot(
    heli: &Helicopter,
    trim: &TrimPoint,
    rotor: &[usize],
    x: &[f64],
    u: &[f64; N_INPUTS],
    env: &Environment<'_>,
) -> Vec<f64> {
    let s = state_from_x(trim, rotor, x);
    let e = heli.evaluate(&s, &PilotInputs::from_array(*u), env);
    let d = e.derivative;
    let (phi, theta) = (x[6], x[7]);
    let (p, q, r) = (x[3], x[4], x[5]);
    // Euler kinematics (ZYX).
    let phi_dot = p + (q * phi.sin() + r * phi.cos()) * theta.tan();
    let theta_dot = q * phi.cos() - r * phi.sin();
    let psi_dot = (q * phi.sin() + r * phi.cos()) / theta.cos();
    let mut f = vec![
        d[3], d[4], d[5], d[10], d[11], d[12], phi_dot, theta_dot, psi_dot, d[13], d[14], d[15],
        d[16], d[17],
    ];
    let sas = heli.sas_rate(&s, &e).unwrap_or_default();
    f.extend(rotor.iter().map(|&i| {
        if i < ROTOR_STATE_LEN {
            d[ROTOR_STATE_OFFSET + i]
        } else {
            sas.0[i - ROTOR_STATE_LEN]
        }
    }));
    f
}

/// Central-difference step for a rotor state (its own units).
fn rotor_step(i: usize) -> f64 {
    match rotor_kind(i) {
        Kind::Drive if i == 13 || i == 14 => 10.0, // W
        Kind::Inflow => 1e-3,                      // m/s
        _ => 1e-5,
    }
}

/// Linearises about `trim` with central differences (steps 1e-4 in SI/rad units, 1e-3 %;
/// rotor states: 1e-5 rad, rad/s or rad, 1e-3 m/s of inflow, 10 W of engine power).
pub fn linearize(heli: &Helicopter, trim: &TrimPoint, env: &Environment<'_>) -> LinearModel {
    let rotor = rotor_states_of(heli);
    let x0 = x_from_state(&trim.state, &rotor);
    let n = x0.len();
    let u0 = trim.inputs.to_array();
    let mut a = DMatrix::<f64>::zeros(n, n);
    let mut b = DMatrix::<f64>::zeros(n, N_INPUTS);
    for j in 0..n {
        let h = if j < N_BODY {
            1e-4
        } else {
            rotor_step(rotor[j - N_BODY])
        };
        let (mut xp, mut xm) = (x0.clone(), x0.clone());
        xp[j] += h;
        xm[j] -= h;
        let fp = xdot(heli, trim, &rotor, &xp, &u0, env);
        let fm = xdot(heli, trim, &rotor, &xm, &u0, env);
        for i in 0..n {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    for j in 0..N_INPUTS {
        let h = 1e-3;
        let (mut up, mut um) = (u0, u0);
        up[j] += h;
        um[j] -= h;
        let fp = xdot(heli, trim, &rotor, &x0, &up, env);
        let fm = xdot(heli, trim, &rotor, &x0, &um, env);
        for i in 0..n {
            b[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    let omega = heli.params().main_rotor.omega;
    let modes = name_modes(&a, &rotor, omega);
    let mut names: Vec<&'static str> = STATE_NAMES.to_vec();
    names.extend(rotor.iter().map(|&i| extra_state_name(i)));
    LinearModel {
        names,
        a,
        b,
        modes,
        rotor,
    }
}

/// The most QR iterations the eigenvalues may take; beyond it the modes are left out instead
/// of iterating for ever (a 1e-300 s² servo never converged: `linearize` hung).
const MAX_SCHUR_ITERATIONS: usize = 10_000;

/// Eigenvalues of A, each named from its eigenvector's dominant states; none if A holds a
/// non-finite number or the eigenvalues do not converge.
fn name_modes(a: &DMatrix<f64>, rotor: &[usize], omega: f64) -> Vec<Mode> {
    let n = a.nrows();
    if !a.iter().all(|v| v.is_finite()) {
        return Vec::new();
    }
    let Some(schur) =
        nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, MAX_SCHUR_ITERATIONS)
    else {
        return Vec::new();
    };
    let eig = schur.complex_eigenvalues();
    let ac = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| Complex::new(a[(i, j)], 0.0));
    let act = ac.transpose();
    let mut modes: Vec<Mode> = eig
        .iter()
        .map(|&l| {
            let v = eigenvector(&ac, l);
            // Participation factors |w_i v_i| (w: left eigenvector) do not depend on units.
            let w = eigenvector(&act, l);
            let part: Vec<f64> = v.iter().zip(&w).map(|(a, b)| (a * b).norm()).collect();
            Mode {
                eigenvalue: l,
                name: classify(l, &v, &part, rotor, omega),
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

/// Names a mode. Which part of the model it belongs to (body, actuators and servos, flapping,
/// inflow, rotor speed) comes from the participation factors `part`. A body mode is named
/// from the magnitudes of its eigenvector `v`: velocities scaled by 1/(10 m/s) so that 10 m/s
/// weighs like 1 rad/s, attitude angles by |λ| so that they weigh as the rates they come from
/// (otherwise slow modes look like heading modes).
fn classify(
    l: Complex<f64>,
    v: &[Complex<f64>],
    part: &[f64],
    rotor: &[usize],
    omega: f64,
) -> String {
    let ln = l.norm();
    let w = |i: usize| match i {
        0..=2 => v[i].norm() / 10.0,
        6..=8 => v[i].norm() * ln,
        _ => v[i].norm(),
    };
    let body: f64 = part[..9].iter().sum();
    let mut act: f64 = part[9..N_BODY].iter().sum();
    let (mut coning, mut flap, mut inflow, mut drive, mut sas) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (k, &i) in rotor.iter().enumerate() {
        let m = part[N_BODY + k];
        match rotor_kind(i) {
            Kind::Coning | Kind::ConingRate => coning += m,
            Kind::Flap | Kind::FlapRate => flap += m,
            Kind::Inflow => inflow += m,
            Kind::Servo => act += m,
            Kind::Drive => drive += m,
            Kind::Sas => sas += m,
        }
    }
    let lon = w(0) + w(4) + w(7);
    let lat = w(1) + w(3) + w(6);
    let heave = w(2);
    let yaw = w(5) + w(8);
    let oscill = l.im.abs() > 1e-6;
    let rotor_max = coning.max(flap).max(inflow).max(drive);
    // A mode the SAS filters dominate is the SAS's, unless the body still carries a quarter of
    // it: an augmented body mode (the SAS's washouts and lags take part in every slow mode).
    let total = body + act + coning + flap + inflow + drive + sas;
    if sas > body.max(act).max(rotor_max) && body < 0.25 * total {
        return "SAS".to_string();
    }
    if act > body && act >= rotor_max {
        return "actuator".to_string();
    }
    if rotor_max > body.max(act) {
        return if drive == rotor_max {
            "rotor speed / governor".into()
        } else if inflow == rotor_max {
            "inflow".into()
        } else if coning == rotor_max {
            "coning".into()
        } else if l.im.abs() < 0.5 * omega {
            "regressing flap".into()
        } else {
            "advancing flap".into()
        };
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
    /// Whether the model can be used: every entry of A and B finite and the modes found.
    /// The error names the first non-finite entry (state and what it is taken with respect
    /// to), as absurd parameter values produce them.
    pub fn check(&self) -> Result<(), String> {
        let n = self.names.len();
        for (what, m, cols) in [("A", &self.a, None), ("B", &self.b, Some(INPUT_NAMES))] {
            if let Some(k) = m.iter().position(|v| !v.is_finite()) {
                let (i, j) = (k % m.nrows(), k / m.nrows());
                let wrt = cols.map_or(self.names[j.min(n - 1)], |c| c[j]);
                return Err(format!(
                    "{what}[{i}][{j}] = {} (d {}/d {wrt}): the parameter file's values make the \
                     model diverge at this trim",
                    m[(i, j)],
                    self.names[i]
                ));
            }
        }
        if self.modes.is_empty() {
            return Err(format!(
                "the eigenvalues of A did not converge in {MAX_SCHUR_ITERATIONS} iterations"
            ));
        }
        Ok(())
    }

    fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
        (0..m.nrows())
            .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
            .collect()
    }

    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }

    /// The rigid-body model u…ψ (9 states) with every actuator, servo, flap, inflow and
    /// drive-train state residualised (taken at its steady state for the body states and
    /// inputs: A_ss − A_sf A_ff⁻¹ A_fs, B_s − A_sf A_ff⁻¹ B_f); the PBA and the SAS states,
    /// which are slow (the SAS's washouts), stay out of it (held). `None` if A_ff is singular.
    pub fn quasi_steady(&self) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
        let n = self.n_states();
        // The PBA and the SAS states are held at the trim: the SAS's washouts (2 and 7 s) are
        // slower than the body modes, and residualised they would take its damping with them.
        let fast: Vec<usize> = (N_RIGID..n)
            .filter(|&i| {
                i != N_BODY - 1 && !(i >= N_BODY && self.rotor[i - N_BODY] >= ROTOR_STATE_LEN)
            })
            .collect();
        let slow: Vec<usize> = (0..N_RIGID).collect();
        let pick = |m: &DMatrix<f64>, rows: &[usize], cols: &[usize]| {
            DMatrix::from_fn(rows.len(), cols.len(), |i, j| m[(rows[i], cols[j])])
        };
        let all_inputs: Vec<usize> = (0..N_INPUTS).collect();
        let a_ff = pick(&self.a, &fast, &fast);
        let a_fs = pick(&self.a, &fast, &slow);
        let a_sf = pick(&self.a, &slow, &fast);
        let b_f = pick(&self.b, &fast, &all_inputs);
        let lu = a_ff.lu();
        let x_as = lu.solve(&a_fs)?;
        let x_bs = lu.solve(&b_f)?;
        let a = pick(&self.a, &slow, &slow) - &a_sf * x_as;
        let b = pick(&self.b, &slow, &all_inputs) - &a_sf * x_bs;
        Some((a, b))
    }

    /// The rotor and SAS states included (as [`rotor_states_of`] indexes them).
    pub fn rotor_states(&self) -> &[usize] {
        &self.rotor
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
            "airspeed_kt": airspeed_kt, "states": self.names, "inputs": INPUT_NAMES,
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
            self.names.join(", ")
        );
        let _ = writeln!(t, "\nA =");
        for (name, r) in self.names.iter().zip(Self::rows(&self.a)) {
            // A space before each cell: the drive train's watts overflow the width.
            let cells: String = r.iter().map(|v| format!(" {v:>10.4}")).collect();
            let _ = writeln!(t, "{name:>24}{cells}");
        }
        let _ = writeln!(
            t,
            "\nB (per % of travel; inputs: {}) =",
            INPUT_NAMES.join(", ")
        );
        for (name, r) in self.names.iter().zip(Self::rows(&self.b)) {
            let cells: String = r.iter().map(|v| format!(" {v:>12.5}")).collect();
            let _ = writeln!(t, "{name:>24}{cells}");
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

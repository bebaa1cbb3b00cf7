//! The linear model against the nonlinear one: for a small doublet the linear response must
//! track the nonlinear response (both integrated by RK4 at the same step) to within 5 % of its
//! peak over 3 s — the size of the neglected second-order terms at 0.5 % of travel. Also the
//! mode structure the thesis and uh60a.md §3.2 describe: actuators at −1/τ, a roll subsidence
//! and an unstable hover oscillation.

use nalgebra::DVector;
use rotorsim::analysis::{N_INPUTS, linearize};
use rotorsim::model::{Environment, Helicopter, TrimRequest, trim};

use crate::common::{DT, fly, heli, thesis_heli, trim_at};

#[test]
fn linear_model_tracks_the_nonlinear_response_to_a_small_doublet() {
    let h = heli();
    let env = Environment::default();
    let t = trim_at(&h, 60.0);
    let lin = linearize(&h, &t, &env);
    let du = |time: f64| {
        if time < 0.5 {
            0.5
        } else if time < 1.0 {
            -0.5
        } else {
            0.0
        }
    };
    let n = 3 * 256;
    let states = fly(&h, t.state, n, &env, |s| {
        let mut u = t.inputs;
        u.lat_cyclic_pct += du(s.time);
        u
    });
    let mut x = DVector::<f64>::zeros(lin.n_states());
    let mut max_dev: f64 = 0.0;
    let mut max_err: f64 = 0.0;
    for (k, s) in states.iter().enumerate().take(n) {
        let time = k as f64 * DT;
        // p and q deviations (rad/s) compared: the lateral doublet's roll and its coupling
        // into pitch (the yaw response of a 1 % lateral doublet is too small to test here).
        let nl = [
            s.angular_velocity_body.x - t.state.angular_velocity_body.x,
            s.angular_velocity_body.y - t.state.angular_velocity_body.y,
        ];
        for (i, v) in nl.iter().enumerate() {
            max_dev = max_dev.max(v.abs());
            max_err = max_err.max((v - x[3 + i]).abs());
        }
        let u = |tt: f64| {
            let mut v = DVector::<f64>::zeros(N_INPUTS);
            v[2] = du(tt);
            v
        };
        let f = |x: &DVector<f64>, tt: f64| &lin.a * x + &lin.b * u(tt);
        let k1 = f(&x, time);
        let k2 = f(&(&x + &k1 * (0.5 * DT)), time + 0.5 * DT);
        let k3 = f(&(&x + &k2 * (0.5 * DT)), time + 0.5 * DT);
        let k4 = f(&(&x + &k3 * DT), time + DT);
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (DT / 6.0);
    }
    assert!(
        max_dev > 1e-3,
        "the doublet must move the aircraft ({max_dev} rad/s)"
    );
    assert!(
        max_err < 0.05 * max_dev,
        "linear vs nonlinear: error {max_err:.2e} vs peak {max_dev:.2e} rad/s"
    );
}

#[test]
fn hover_modes_of_the_thesis_model_have_the_expected_structure() {
    let h = thesis_heli();
    let env = Environment::default();
    let t = trim_at(&h, 0.0);
    let lin = linearize(&h, &t, &env);
    let tau = h.params().controls.actuator_tau;
    // The four 25 ms actuators stay within 1 % of −1/τ (the PBA loop couples one slightly).
    let actuators = lin
        .modes
        .iter()
        .filter(|m| (m.eigenvalue.re * tau + 1.0).abs() < 0.01 && m.name == "actuator")
        .count();
    assert_eq!(actuators, 4, "{:#?}", lin.modes);
    let roll = lin
        .modes
        .iter()
        .find(|m| m.name == "roll subsidence")
        .expect("roll subsidence");
    assert!(
        (-6.0..-1.0).contains(&roll.eigenvalue.re),
        "roll subsidence at {}",
        roll.eigenvalue
    );
    let unstable = lin
        .modes
        .iter()
        .filter(|m| m.eigenvalue.re > 0.0 && m.eigenvalue.im.abs() > 0.1)
        .count();
    assert!(
        unstable >= 2,
        "the hover needs an unstable oscillation (thesis ch. 3): {:#?}",
        lin.modes
    );
}

/// The flight model's rotor modes (Padfield ch. 3 multiblade flap with λβ² 1.0716, γ 8.19;
/// Pitt–Peters inflow; GenHel servo ωn 29.6 rad/s, ζ 0.70): coning, inflow, rotor speed, a
/// regressing flap mode and an advancing flap mode, whose frequency for the body held is
/// Ω(1 + √(λβ² − (γ/16)²)) ≈ 1.9 Ω (the band 1.5–2.2 Ω leaves room for the body and
/// inflow coupling), must all be present and well damped, and the servos must sit at ωn 29.6.
#[test]
fn hover_modes_of_the_flight_model_include_the_rotor() {
    let h = heli();
    let env = Environment::default();
    let t = trim_at(&h, 0.0);
    let lin = linearize(&h, &t, &env);
    assert_eq!(lin.n_states(), 14 + 16, "{:?}", lin.names);
    let named = |n: &str| lin.modes.iter().filter(|m| m.name == n).count();
    for n in [
        "coning",
        "advancing flap",
        "regressing flap",
        "inflow",
        "rotor speed / governor",
    ] {
        assert!(named(n) >= 1, "no {n} mode: {:#?}", lin.modes);
    }
    for m in lin.modes.iter().filter(|m| m.name != "heading (neutral)") {
        if m.name.contains("flap") || m.name == "coning" || m.name == "inflow" {
            assert!(
                m.eigenvalue.re < -1.0,
                "rotor mode {m:?} must be well damped"
            );
        }
        // The governed rotor speed (TM-85890 governor through the engines' lag): stable and
        // damped, measured −1.91 and −1.20 ± 2.57j (ζ 0.42).
        if m.name == "rotor speed / governor" {
            assert!(
                m.eigenvalue.re < -0.5 && m.damping_ratio() > 0.3,
                "rotor speed mode {m:?} must be damped"
            );
        }
    }
    let omega = h.params().main_rotor.omega;
    let advancing = lin
        .modes
        .iter()
        .filter(|m| m.name == "advancing flap")
        .map(|m| m.eigenvalue.im.abs())
        .fold(0.0, f64::max);
    assert!(
        advancing > 1.5 * omega && advancing < 2.2 * omega,
        "advancing flap at {advancing} rad/s"
    );
    // Three second-order servos (θ0, θ1s, θ1c): three complex pairs, six eigenvalues at
    // ωn 29.6 rad/s and ζ 0.70 (one pair moves by 0.05 rad/s with the body coupling).
    let servo = lin
        .modes
        .iter()
        .filter(|m| {
            m.name == "actuator"
                && (m.natural_frequency() - 29.6).abs() < 0.5
                && (m.damping_ratio() - 0.70).abs() < 0.01
        })
        .count();
    assert_eq!(
        servo, 6,
        "three servo pairs at 29.6 rad/s, ζ 0.70: {:#?}",
        lin.modes
    );
}

/// An absurd parameter (a primary servo of 1e-300 s², which passed the file's "> 0" check
/// then and is set in code now) made the eigenvalue iteration run for ever: `linearize` and
/// `validate` hung. The modes are
/// now left out after a bounded number of iterations and `check` says why; the bundled
/// models pass it.
#[test]
fn a_linear_model_that_cannot_be_decomposed_is_refused_not_hung() {
    use rotorsim::model::HelicopterParams;
    // Set in code: a parameter file can no longer give it (positive values are at least 1e-6).
    let mut p = HelicopterParams::uh60a();
    p.drive_train.servo_a2 = 1e-300;
    let h = Helicopter::new(p);
    let env = Environment::default();
    let t = trim(&h, &TrimRequest::level(0.0), &env).expect("trim");
    let lin = linearize(&h, &t, &env);
    let e = lin.check().expect_err("refused");
    assert!(
        e.contains("did not converge") || e.contains("diverge"),
        "{e}"
    );
    let good = Helicopter::uh60a();
    let t = trim(&good, &TrimRequest::level(0.0), &env).expect("trim");
    linearize(&good, &t, &env)
        .check()
        .expect("the bundled model linearizes");
}

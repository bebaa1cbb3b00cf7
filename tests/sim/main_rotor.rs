//! The main rotor's closed-form quasi-steady solution against an independent numerical
//! solution of the same blade-element model: the rotating-frame flap equation integrated in
//! azimuth to its periodic state, and the hub forces and torque integrated over radius and
//! azimuth by quadrature.
//!
//! The force and torque averages are exact polynomials in the blade-element model, so the
//! quadrature (exact for these polynomials) must agree to round-off (1e-9 relative). The
//! flapping harmonics are a first-harmonic balance: in hover they are exact; in forward flight
//! the neglected 2/rev harmonics feed back at O(µ²), so the tolerance there is 0.2 µ² of the
//! flapping magnitude (2.1 % at µ = 0.32, the 140 kt trim of the flight-test condition and
//! the fastest point `rotorsim validate` flies, where the error is 1.41 %; 0.45 % at µ = 0.15,
//! error 0.10 %; 0.05 % at µ = 0.05). Each case prints its error (`--nocapture`).

use nalgebra::Vector3;
use rotorsim::model::{HelicopterParams, MainRotor, MainRotorInputs};

struct Case {
    mu: f64,
    mu_z: f64,
    theta0: f64,
    theta1s: f64,
    theta1c: f64,
    p: f64,
    q: f64,
}

fn rotor() -> (MainRotor, f64, f64, f64, f64, f64, f64) {
    let mut p = HelicopterParams::uh60a().main_rotor;
    p.shaft_tilt = 0.0;
    p.hub_body = Vector3::zeros();
    p.inflow_rate_factor = 0.0;
    p.inflow_skew_gradient = false;
    p.ground_effect = false;
    let (g, lb2, tw, a0, s, r) = (
        p.lock_number,
        p.flap_frequency_ratio_sq,
        p.twist,
        p.lift_slope,
        p.solidity,
        p.radius,
    );
    (MainRotor::new(p), g, lb2, tw, a0, s, r)
}

/// 5-point Gauss–Legendre on [0, 1].
const GL: [(f64, f64); 5] = [
    (0.046_910_077_030_668, 0.118_463_442_528_095),
    (0.230_765_344_947_158, 0.239_314_335_249_683),
    (0.5, 0.284_444_444_444_444),
    (0.769_234_655_052_842, 0.239_314_335_249_683),
    (0.953_089_922_969_332, 0.118_463_442_528_095),
];

struct Blade<'a> {
    c: &'a Case,
    tw: f64,
    lambda0: f64,
}

impl Blade<'_> {
    fn up_ut(&self, r: f64, psi: f64, beta: f64, dbeta: f64) -> (f64, f64, f64) {
        let c = self.c;
        let (s, co) = psi.sin_cos();
        let theta = c.theta0 + r * self.tw + c.theta1c * co + c.theta1s * s;
        let ut = r + c.mu * s;
        let up = (c.mu_z - self.lambda0) - r * dbeta - c.mu * beta * co + r * (c.p * s + c.q * co);
        (theta, ut, up)
    }
}

fn run(case: Case) {
    let (rotor, gamma, lb2, tw, a0, sol, radius) = rotor();
    let omega = rotor.params().omega;
    let omega_r = omega * radius;
    let out = rotor.evaluate(&MainRotorInputs {
        velocity_body: Vector3::new(case.mu * omega_r, 0.0, case.mu_z * omega_r),
        angular_velocity_body: Vector3::new(case.p * omega, case.q * omega, 0.0),
        theta0: case.theta0,
        theta1s: case.theta1s,
        theta1c: case.theta1c,
        density: 1.225,
        temperature: 288.15,
        hub_height_above_ground: f64::INFINITY,
        lambda0_guess: 0.05,
        omega,
        flap: None,
        inflow: None,
    });
    let bl = Blade {
        c: &case,
        tw,
        lambda0: out.lambda0,
    };

    // 1. Flap equation β'' + λβ² β = γ/2 ∫ r (ut² θ + ut up) dr + 2 (p cos ψ − q sin ψ), RK4 in ψ.
    let rhs = |psi: f64, b: f64, db: f64| {
        let aero: f64 = GL
            .iter()
            .map(|&(r, w)| {
                let (th, ut, up) = bl.up_ut(r, psi, b, db);
                w * r * (ut * ut * th + ut * up)
            })
            .sum();
        -lb2 * b + 0.5 * gamma * aero + 2.0 * (case.p * psi.cos() - case.q * psi.sin())
    };
    let n = 720;
    let h = std::f64::consts::TAU / n as f64;
    let (mut b, mut db, mut psi) = (0.0_f64, 0.0_f64, 0.0_f64);
    let (mut h0, mut hc, mut hs) = (0.0, 0.0, 0.0);
    for rev in 0..40 {
        for _ in 0..n {
            if rev == 39 {
                h0 += b / n as f64;
                hc += 2.0 * b * psi.cos() / n as f64;
                hs += 2.0 * b * psi.sin() / n as f64;
            }
            let k1 = (db, rhs(psi, b, db));
            let k2 = (
                db + 0.5 * h * k1.1,
                rhs(psi + 0.5 * h, b + 0.5 * h * k1.0, db + 0.5 * h * k1.1),
            );
            let k3 = (
                db + 0.5 * h * k2.1,
                rhs(psi + 0.5 * h, b + 0.5 * h * k2.0, db + 0.5 * h * k2.1),
            );
            let k4 = (db + h * k3.1, rhs(psi + h, b + h * k3.0, db + h * k3.1));
            b += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            db += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            psi += h;
        }
    }
    let mag = (out.beta0.abs() + out.beta1c.abs() + out.beta1s.abs()).max(1e-3);
    let tol = (1e-6 + 0.2 * case.mu * case.mu) * mag;
    let err = (out.beta0 - h0).abs() + (out.beta1c - hc).abs() + (out.beta1s - hs).abs();
    println!(
        "µ = {}: flapping (β0, β1c, β1s) quasi-steady ({:.6}, {:.6}, {:.6}), integrated \
         ({h0:.6}, {hc:.6}, {hs:.6}) rad; sum of the errors {:.2} % of the magnitude",
        case.mu,
        out.beta0,
        out.beta1c,
        out.beta1s,
        100.0 * err / mag
    );
    for (name, qs, num) in [
        ("β0", out.beta0, h0),
        ("β1c", out.beta1c, hc),
        ("β1s", out.beta1s, hs),
    ] {
        assert!(
            (qs - num).abs() < tol,
            "µ = {}: {name} quasi-steady {qs:.6} vs integrated {num:.6}",
            case.mu
        );
    }

    // 2. Forces and torque by quadrature with the model's own quasi-steady flapping.
    let (b0, b1c, b1s) = (out.beta0, out.beta1c, out.beta1s);
    let delta = (rotor.params().delta0 + rotor.params().delta2 * out.ct * out.ct) / a0;
    let m = 64;
    let (mut ft, mut fx, mut fy, mut fq) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..m {
        let psi = std::f64::consts::TAU * k as f64 / m as f64;
        let (s, c) = psi.sin_cos();
        let beta = b0 + b1c * c + b1s * s;
        let dbeta = -b1c * s + b1s * c;
        for &(r, w) in &GL {
            let (th, ut, up) = bl.up_ut(r, psi, beta, dbeta);
            let lift = ut * ut * th + ut * up;
            let fyb = delta * ut * ut - (ut * th * up + up * up);
            let wk = w / m as f64;
            ft += wk * lift;
            fx += wk * (lift * beta * c - fyb * s);
            fy += wk * (-lift * beta * s - fyb * c);
            fq += wk * r * fyb;
        }
    }
    let norm = 1.225 * omega_r * omega_r * std::f64::consts::PI * radius * radius;
    let k = 0.5 * a0 * sol * norm;
    let f = out.loads.force;
    let close = |a: f64, b: f64, what: &str| {
        assert!(
            (a - b).abs() <= 1e-9 * b.abs().max(1e-3 * k),
            "µ = {}: {what}: model {a} vs quadrature {b}",
            case.mu
        );
    };
    close(out.thrust, k * ft, "thrust");
    close(f.x, k * fx, "X");
    close(f.y, k * fy, "Y");
    close(out.torque, k * fq * radius, "torque");
}

#[test]
fn hover_with_rates_matches_the_numerical_solution() {
    run(Case {
        mu: 0.0,
        mu_z: 0.0,
        theta0: 0.38,
        theta1s: -0.03,
        theta1c: 0.02,
        p: 0.004,
        q: -0.003,
    });
}

#[test]
fn forward_flight_matches_the_numerical_solution() {
    run(Case {
        mu: 0.15,
        mu_z: -0.01,
        theta0: 0.35,
        theta1s: -0.06,
        theta1c: 0.03,
        p: 0.002,
        q: 0.003,
    });
}

/// The 140 kt trim of `uh60a-ballin.toml` at Ballin's condition (16,000 lb, 5,250 ft, CG FS
/// 351.0 / WL 231.5): the first row of `rotorsim simulate --config
/// assets/helicopters/uh60a-ballin.toml --speed 140 --weight-kg 7257.5 --density-altitude-ft
/// 5250 --cg-fs-in 351 --cg-wl-in 231.5 --duration 0.02 --out F`, its body velocity taken into
/// the 3° shaft's axes
/// (µ 0.324, µ_z −0.040) and its blade angles rounded. There the model's longitudinal stick is
/// 8.6 % of travel forward of the flight test; this checks that the first-harmonic flapping is
/// not the cause (here at sea level, with this rotor's uniform inflow).
#[test]
fn the_140_kt_trim_matches_the_numerical_solution() {
    run(Case {
        mu: 0.324,
        mu_z: -0.040,
        theta0: 0.437,
        theta1s: -0.164,
        theta1c: 0.053,
        p: 0.0,
        q: 0.0,
    });
}

#[test]
fn a_slow_climb_matches_the_numerical_solution() {
    // Inflow up through the disc (µz > 0) at low speed; the flap tolerance scales with µ².
    run(Case {
        mu: 0.05,
        mu_z: 0.03,
        theta0: 0.33,
        theta1s: -0.02,
        theta1c: 0.01,
        p: 0.0,
        q: 0.0,
    });
}

/// The compressibility drag (`[main_rotor] compressibility_mach` / `compressibility_drag`)
/// reaches the hub as it should: at the same inflow state it adds σ ΔCQ to the torque
/// coefficient and σ ΔCH of drag along the flight path (the integrals of
/// `model::compressibility`, interpolated as the rotor does), moves no thrust, and below its
/// onset (hover: M_tip 0.661 < 0.7) changes nothing, to the bit. GenHel's SC1095 increments
/// (uh60a-ballin.toml's).
#[test]
fn the_compressibility_drag_adds_its_torque_and_h_force() {
    use rotorsim::model::Table1;
    use rotorsim::model::compressibility::CompressibilityDrag;
    let drag = Table1 {
        x: vec![0.7, 0.8, 0.9, 1.0],
        y: vec![0.0, 0.0095, 0.0425, 0.0825],
    };
    let mut p = HelicopterParams::uh60a().main_rotor;
    p.shaft_tilt = 0.0;
    p.hub_body = Vector3::zeros();
    let plain = MainRotor::new(p.clone());
    p.compressibility_drag = Some(drag.clone());
    let (sigma, radius, omega) = (p.solidity, p.radius, p.omega);
    let with = MainRotor::new(p);
    let table = CompressibilityDrag::new(&drag);
    let omega_r = omega * radius;
    let temperature = 277.7; // ISA at 5,250 ft: a = 334.1 m/s, M_tip = 0.661
    let mach_tip = omega_r / rotorsim::model::speed_of_sound(temperature);
    for (speed_kt, expect_zero) in [(0.0, true), (100.0, false), (140.0, false)] {
        let v = speed_kt * 0.514_444;
        let inputs = MainRotorInputs {
            velocity_body: Vector3::new(v, 0.0, 0.0),
            angular_velocity_body: Vector3::zeros(),
            theta0: 0.2,
            theta1s: -0.1,
            theta1c: 0.03,
            density: 1.06,
            temperature,
            hub_height_above_ground: f64::INFINITY,
            lambda0_guess: 0.05,
            omega,
            flap: Some(([0.06, -0.01, 0.005], [0.0; 3])),
            inflow: Some([0.045 * omega_r, 0.0, 0.01 * omega_r]),
        };
        let (a, b) = (plain.evaluate(&inputs), with.evaluate(&inputs));
        let norm = 1.06 * omega_r * omega_r * std::f64::consts::PI * radius * radius;
        let (dq, dh) = table.coefficients(v / omega_r, mach_tip);
        if expect_zero {
            assert_eq!((dq, dh), (0.0, 0.0));
            assert_eq!(a.torque.to_bits(), b.torque.to_bits());
            assert_eq!(a.loads.force, b.loads.force);
            continue;
        }
        assert!(dq > 0.0 && dh > 0.0, "{speed_kt} kt: {dq} {dh}");
        let torque = (b.torque - a.torque) / (norm * radius);
        assert!(
            (torque / (sigma * dq) - 1.0).abs() < 1e-9,
            "{speed_kt} kt: {torque}"
        );
        let drag_x = -(b.loads.force.x - a.loads.force.x) / norm;
        assert!(
            (drag_x / (sigma * dh) - 1.0).abs() < 1e-9,
            "{speed_kt} kt: {drag_x}"
        );
        assert_eq!(a.thrust.to_bits(), b.thrust.to_bits());
        eprintln!(
            "{speed_kt} kt: compressibility power {:+.0} kW, H force {:+.0} N",
            (b.power - a.power) / 1e3,
            drag_x * norm
        );
    }
}

/// The dynamic twist against a quadrature of its own mode shape, in hover where the closed
/// form's thrust and coning integrals weight the pitch by r² and r³ only: the thrust and the
/// coning acceleration of θ0 + r θtw + θ_tip (0.28 + 0.72 sin(π r/2)) integrated over the blade
/// (20 × 5 Gauss points: exact to round-off for this smooth integrand) must equal the rotor's
/// to 1e-9, with θ_tip = K F, F the thrust per blade, also to 1e-9: the twist is in
/// equilibrium with the load it changes. In forward flight K follows the equivalent airspeed,
/// and with cyclic, flap rates and inflow harmonics every output is the rigid rotor's at the
/// twisted pitch (the linear equivalent), to 1e-12. A zero gain is the rigid rotor to the bit.
#[test]
fn the_dynamic_twist_is_its_mode_shape_in_equilibrium_with_the_blade_load() {
    let plain = HelicopterParams::from_toml_str(rotorsim::model::UH60A_TOML, "default")
        .expect("params")
        .main_rotor;
    let p = HelicopterParams::from_toml_str(
        &crate::common::with_dynamic_twist(rotorsim::model::UH60A_TOML),
        "twisted",
    )
    .expect("params")
    .main_rotor;
    let n_per_lbf = 0.453_592_37 * 9.806_65;
    let d = p.dynamic_twist.as_ref().expect("dynamic twist");
    assert!((d.gain.x[1] - 150.0 * 1852.0 / 3600.0).abs() < 1e-12);
    let k_hover = -0.0003f64.to_radians() / n_per_lbf;
    assert!((d.gain.y[0] / k_hover - 1.0).abs() < 1e-12);
    assert_eq!(d.root_fraction, 0.28);
    let (a0, sol, gamma, lb2, radius, omega) = (
        p.lift_slope,
        p.solidity,
        p.lock_number,
        p.flap_frequency_ratio_sq,
        p.radius,
        p.omega,
    );
    let (theta0, twist) = (0.40, p.twist);
    let (plain_params, twisted_params) = (plain.clone(), p.clone());
    let (rigid, twisted) = (MainRotor::new(plain), MainRotor::new(p));
    let omega_r = omega * radius;
    let density = 1.06;
    let beta0 = 0.07;
    let inputs = |speed_mps: f64| MainRotorInputs {
        velocity_body: Vector3::new(speed_mps, 0.0, 0.0),
        angular_velocity_body: Vector3::zeros(),
        theta0,
        theta1s: 0.0,
        theta1c: 0.0,
        density,
        temperature: 277.7,
        hub_height_above_ground: f64::INFINITY,
        lambda0_guess: 0.05,
        omega,
        flap: Some(([beta0, 0.0, 0.0], [0.0; 3])),
        inflow: Some([0.06 * omega_r, 0.0, 0.0]),
    };
    let hover = inputs(0.0);
    let (a, b) = (rigid.evaluate(&hover), twisted.evaluate(&hover));
    assert_eq!(a.tip_twist, 0.0);
    // Hover, 16,000 lb: about 4,000 lbf a blade, −1.2° at the tip (eyas: −1.28° at 100 kt).
    let tip = b.tip_twist.to_degrees();
    assert!((-1.6..-0.8).contains(&tip), "tip twist {tip} deg");
    assert!((b.tip_twist / (k_hover * b.thrust / 4.0) - 1.0).abs() < 1e-9);
    // Less pitch, less thrust than the rigid blade at the same root collective.
    assert!(b.thrust < a.thrust);
    let mode = |r: f64| 0.28 + 0.72 * (std::f64::consts::FRAC_PI_2 * r).sin();
    let theta = |r: f64| theta0 + r * twist + b.tip_twist * mode(r);
    let lz = -0.06; // µz − λ0 in hover, no climb
    let (mut ct, mut m0) = (0.0, 0.0);
    for k in 0..20 {
        for (x, w) in GL {
            let r = (k as f64 + x) / 20.0;
            ct += w / 20.0 * (r * r * theta(r) + r * lz);
            m0 += w / 20.0 * (r * r * r * theta(r) + r * r * lz);
        }
    }
    let thrust =
        0.5 * a0 * sol * ct * density * omega_r * omega_r * std::f64::consts::PI * radius * radius;
    assert!(
        (b.thrust / thrust - 1.0).abs() < 1e-9,
        "{} vs {thrust}",
        b.thrust
    );
    let g2 = 0.5 * gamma * density / rotorsim::model::RHO0;
    let acc0 = omega * omega * (g2 * m0 - lb2 * beta0);
    assert!(
        (b.flap_acceleration[0] / acc0 - 1.0).abs() < 1e-9,
        "{:?} vs {acc0}",
        b.flap_acceleration
    );
    // 140 kt true at 1.06 kg/m³ is 130 kt equivalent: K = −0.0003 − 4.4e-6 × 30 deg/lbf.
    let v = 140.0 * 1852.0 / 3600.0;
    let v_eq_kt = 140.0 * (density / rotorsim::model::RHO0).sqrt();
    let k = (-0.0003 - 4.4e-6 * (v_eq_kt - 100.0)).to_radians() / n_per_lbf;
    let fast = twisted.evaluate(&inputs(v));
    assert!((fast.tip_twist / (k * fast.thrust / 4.0) - 1.0).abs() < 1e-9);
    // In forward flight with cyclic, flap rates and inflow harmonics, every output is the rigid
    // rotor's at the twisted pitch θ0 + α θ_tip, θtw + β θ_tip (the exact solve and its µ-terms;
    // 1e-12: the two compute CT in a different order).
    let (alpha, beta) = twisted_params
        .dynamic_twist
        .as_ref()
        .expect("twist")
        .linear_equivalent();
    let general = MainRotorInputs {
        theta1s: -0.08,
        theta1c: 0.02,
        angular_velocity_body: Vector3::new(0.05, -0.03, 0.02),
        flap: Some(([0.07, 0.01, -0.02], [0.3, -0.5, 0.4])),
        inflow: Some([0.03 * omega_r, 0.004 * omega_r, 0.01 * omega_r]),
        ..inputs(v)
    };
    let b = twisted.evaluate(&general);
    let mut at_pitch = plain_params.clone();
    at_pitch.twist += beta * b.tip_twist;
    let c = MainRotor::new(at_pitch).evaluate(&MainRotorInputs {
        theta0: theta0 + alpha * b.tip_twist,
        ..general
    });
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * y.abs().max(1.0);
    assert!(close(b.thrust, c.thrust), "{} vs {}", b.thrust, c.thrust);
    assert!(close(b.torque, c.torque), "{} vs {}", b.torque, c.torque);
    for i in 0..3 {
        assert!(close(b.loads.force[i], c.loads.force[i]), "{:?}", b.loads);
        assert!(close(b.flap_acceleration[i], c.flap_acceleration[i]), "{i}");
        assert!(close(b.inflow_rate[i], c.inflow_rate[i]), "{i}");
    }
    // A zero gain is the rigid rotor, to the bit, through the option's own code path.
    let zero = crate::common::with_dynamic_twist(rotorsim::model::UH60A_TOML)
        .replace("[-0.0003, -0.00052]", "[0.0, 0.0]");
    let zero = MainRotor::new(
        HelicopterParams::from_toml_str(&zero, "zero gain")
            .expect("params")
            .main_rotor,
    );
    for x in [hover, general] {
        let (r, z) = (rigid.evaluate(&x), zero.evaluate(&x));
        assert_eq!(r.thrust.to_bits(), z.thrust.to_bits());
        assert_eq!(r.torque.to_bits(), z.torque.to_bits());
        assert_eq!(r.loads.moment, z.loads.moment);
        assert_eq!(r.flap_acceleration, z.flap_acceleration);
    }
}

/// The dynamic-twist keys come together, and a gain that would twist the blade nose-up under
/// load (which could make the twist run away) is refused naming its key.
#[test]
fn dynamic_twist_keys_are_checked() {
    let base = crate::common::with_dynamic_twist(rotorsim::model::UH60A_TOML);
    for (from, to, key) in [
        (
            "dynamic_twist_root_fraction = 0.28\n",
            "",
            "dynamic_twist_root_fraction",
        ),
        (
            "dynamic_twist_speed_kt = [100.0, 150.0]\ndynamic_twist_gain_deg_per_lbf = [-0.0003, -0.00052]\n",
            "",
            "dynamic_twist_gain_deg_per_lbf",
        ),
        (
            "[-0.0003, -0.00052]",
            "[0.0003, -0.00052]",
            "dynamic_twist_gain_deg_per_lbf",
        ),
        (
            "dynamic_twist_root_fraction = 0.28",
            "dynamic_twist_root_fraction = 1.5",
            "dynamic_twist_root_fraction",
        ),
        ("[100.0, 150.0]", "[150.0, 100.0]", "dynamic_twist_speed_kt"),
    ] {
        assert!(base.contains(from), "{from}");
        let text = base.replace(from, to);
        let e = HelicopterParams::from_toml_str(&text, "bad.toml")
            .expect_err(&format!("{from} -> {to}"))
            .to_string();
        assert!(e.contains(key) && e.contains("bad.toml"), "{e}");
    }
}

/// The dynamic twist in the Ballin configuration's level trims (`uh60a-ballin.toml` with
/// GenHel's keys, Ballin's condition): at every trim the tip twist is K(V_eq) times the thrust
/// per blade (1e-9), K from GenHel's law computed here from the trim's air data. Printed
/// (`--nocapture`) for README: −1.21° in hover, −1.81° at 140 kt (measured 2026-12-18).
#[test]
fn the_dynamic_twist_in_the_ballin_trims_follows_genhel_s_law() {
    use rotorsim::analysis::validation::Condition;
    use rotorsim::model::{Environment, TrimRequest, trim};
    let text = crate::common::with_dynamic_twist(rotorsim::model::UH60A_BALLIN_TOML);
    let c = Condition::BALLIN;
    let h = c
        .helicopter(&text, "twisted", Default::default())
        .expect("helicopter");
    let env = Environment {
        field_elevation: c.field_elevation_m(TrimRequest::level(0.0).altitude),
        ..Environment::default()
    };
    let n_per_lbf = 0.453_592_37 * 9.806_65;
    for kt in [0.0, 50.0, 72.0, 100.0, 118.0, 140.0] {
        let t = trim(&h, &TrimRequest::level(kt * 1852.0 / 3600.0), &env).expect("trim");
        let (m, air) = (&t.evaluation.main_rotor, &t.evaluation.air);
        let v_eq_kt = air.velocity_air_body.norm() * (air.density / rotorsim::model::RHO0).sqrt()
            / (1852.0 / 3600.0);
        let k = (-0.0003 - 4.4e-6 * (v_eq_kt - 100.0)).clamp(-0.00052, -0.0003);
        let blade_lbf = m.thrust / 4.0 / n_per_lbf;
        let expect = k * blade_lbf;
        let tip = m.tip_twist.to_degrees();
        eprintln!(
            "{kt:>5} kt ({v_eq_kt:.1} kt EAS): tip twist {tip:.3} deg, K {k:.6} deg/lbf, {blade_lbf:.0} lbf a blade"
        );
        assert!(
            (tip / expect - 1.0).abs() < 1e-9,
            "{kt} kt: {tip} vs {expect}"
        );
    }
}

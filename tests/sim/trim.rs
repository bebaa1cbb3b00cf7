//! Trim validation against GENHEL, NASA TM-85890 Table 4 (16,400 lb, CG STA 360.4 / WL 247.2,
//! sea level), as transcribed in `shared/reference/uh60a.md` §2.1.
//!
//! Tolerances are the bands within which an independent model built from the same data (the
//! JSBSim FGRotor UH-60A of S1, a different rotor formulation) matches Table 4: collective ±3 %
//! of travel, longitudinal ±5 %, pedal ±5.5 %, lateral ±12 %, pitch ±1.5°. A Helisim-class
//! quasi-steady model cannot be expected to do better than that against a blade-element model;
//! tighter bands would test the tuning, not the physics.

use rotorsim::io::units::MPS_PER_KT;
use rotorsim::model::{Environment, TrimRequest, trim, trim_sequence};

use crate::common::{heli, trim_at};

/// (kt, collective in from bottom, longitudinal in + fwd, lateral in + right, pedal in + right, θ deg).
const TABLE4: [(f64, f64, f64, f64, f64, f64); 6] = [
    (1.0, 5.719, -0.127, 0.232, -1.279, 5.05),
    (20.0, 5.361, 0.367, -0.996, -1.066, 5.83),
    (40.0, 4.580, 0.208, -0.756, -0.583, 4.34),
    (60.0, 4.194, 0.424, -0.232, -0.580, 3.49),
    (100.0, 4.425, 1.063, 0.181, -0.261, 2.47),
    (140.0, 5.718, 1.800, 0.396, -0.006, -0.30),
];

#[test]
fn trim_matches_tm85890_table4() {
    let h = heli();
    let c = h.params().controls.clone();
    let requests: Vec<_> = TABLE4
        .iter()
        .map(|row| TrimRequest::level(row.0 * MPS_PER_KT))
        .collect();
    let trims = trim_sequence(&h, &requests, &Environment::default()).expect("trim");
    let mut report = String::new();
    let mut failures = Vec::new();
    for ((kt, coll, lon, lat, ped, pitch), t) in TABLE4.into_iter().zip(&trims) {
        let p = t.state.euler().1;
        let s = h.controls().stick_inches(&t.inputs);
        // Errors in % of full travel (10 in collective and cyclic, 2 × 2.69 in pedal).
        let e = [
            (s.collective - coll) / c.collective_travel_in * 100.0,
            (s.longitudinal - lon) / (2.0 * c.cyclic_half_travel_in) * 100.0,
            (s.lateral - lat) / (2.0 * c.cyclic_half_travel_in) * 100.0,
            (s.pedal - ped) / (2.0 * c.pedal_half_travel_in) * 100.0,
            p.to_degrees() - pitch,
        ];
        let bands = [3.0, 5.0, 12.0, 5.5, 1.5];
        let names = [
            "collective %",
            "longitudinal %",
            "lateral %",
            "pedal %",
            "pitch deg",
        ];
        report += &format!("{kt:5.0} kt: {e:+.2?}\n");
        for i in 0..5 {
            if e[i].abs() > bands[i] {
                failures.push(format!(
                    "{kt} kt {}: error {:+.2} outside ±{}",
                    names[i], e[i], bands[i]
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}\n{report}");
}

#[test]
fn the_bundled_table4_file_holds_the_table_in_percent_of_travel() {
    // `trim --plot` draws Table 4 from assets/flight-test/tm85890_table4.csv (Ballin's units);
    // it must say what the table above says, converted with 10 in of collective and cyclic
    // travel and ±2.69 in of pedal.
    let pts = rotorsim::analysis::validation::parse_data(
        rotorsim::analysis::validation::TM85890_TABLE4_CSV,
        "tm85890_table4.csv",
    )
    .expect("parses");
    assert_eq!(pts.len(), TABLE4.len() * 6);
    for (kt, coll, lon, lat, ped, pitch) in TABLE4 {
        let at = |q: &str| {
            pts.iter()
                .find(|p| p.quantity == q && p.x == kt)
                .map(|p| p.y)
                .unwrap_or(f64::NAN)
        };
        let want = [
            ("collective", 10.0 * coll),
            ("longitudinal_cyclic", 50.0 - 10.0 * lon),
            ("lateral_cyclic", 50.0 + 10.0 * lat),
            ("pedal", 50.0 + 100.0 * ped / 5.38),
            ("pitch_attitude", pitch),
        ];
        for (q, v) in want {
            assert!((at(q) - v).abs() < 1e-3, "{kt} kt {q}: {} vs {v}", at(q));
        }
    }
}

#[test]
fn hover_blade_angles_are_near_the_thesis() {
    // Thesis ch. 3: θ0 = 8.1° (read as the 0.75 R collective, uh60a.md §2.3) and θ0T ≈ 0.4 rad;
    // GENHEL gives 8.75° at 0.75 R and a root TR pitch of 0.401 rad. Bands from the issue.
    let h = heli();
    let t = trim_at(&h, 0.0);
    let b = t.state.blade_pitch;
    let th075 = (b.theta0 + 0.75 * h.params().main_rotor.twist).to_degrees();
    assert!((8.0..=9.5).contains(&th075), "θ0 at 0.75R = {th075:.2}°");
    assert!(
        (b.theta0t - 0.40).abs() <= 0.05,
        "θ0T = {:.3} rad",
        b.theta0t
    );
    // Disc tilted forward of the shaft and the hover attitude nose-up a few degrees (the Kβ
    // warning of uh60a.md §1.8: without hub stiffness it would be ~14°).
    let (_, pitch, _) = t.state.euler();
    assert!(
        (3.0..7.0).contains(&pitch.to_degrees()),
        "hover pitch {:.2}°",
        pitch.to_degrees()
    );
}

#[test]
fn power_curve_has_its_bucket_between_50_and_100_kt() {
    let h = heli();
    let speeds: Vec<f64> = (0..=150).step_by(10).map(f64::from).collect();
    let requests: Vec<_> = speeds
        .iter()
        .map(|kt| TrimRequest::level(kt * MPS_PER_KT))
        .collect();
    let trims = trim_sequence(&h, &requests, &Environment::default()).expect("trim");
    let mut best = (f64::INFINITY, 0.0);
    let mut hover_power = 0.0;
    for (&kt, t) in speeds.iter().zip(&trims) {
        let power = t.evaluation.main_rotor.power + t.evaluation.tail_rotor.power;
        if kt == 0.0 {
            hover_power = power;
        }
        if power < best.0 {
            best = (power, kt);
        }
    }
    assert!(
        (50.0..=100.0).contains(&best.1),
        "minimum power at {} kt",
        best.1
    );
    // Minimum power well below hover power (a real bucket, here ~55 %).
    assert!(
        best.0 < 0.8 * hover_power,
        "bucket {:.0} kW vs hover {:.0} kW",
        best.0 / 1e3,
        hover_power / 1e3
    );
}

#[test]
fn trim_converges_in_climb_descent_sideslip_and_turn() {
    let h = heli();
    let env = Environment::default();
    for (kt, climb, beta_deg, turn_deg_s) in [
        (60.0, 5.0, 0.0, 0.0),
        (60.0, -5.0, 0.0, 0.0),
        (80.0, 0.0, 5.0, 0.0),
        (80.0, 0.0, 0.0, 6.0),
    ] {
        let req = TrimRequest {
            climb_rate: climb,
            sideslip: f64::to_radians(beta_deg),
            turn_rate: f64::to_radians(turn_deg_s),
            ..TrimRequest::level(kt * MPS_PER_KT)
        };
        let t = trim(&h, &req, &env).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            t.residual < 1e-7 && t.iterations < 30,
            "{req:?}: {} its, residual {}",
            t.iterations,
            t.residual
        );
        // A right turn at 80 kt and 6°/s banks right by atan(V ψ̇ / g) = 23.72°, give or take
        // what tilts the level trim at zero sideslip (the tail rotor's and fin's side force:
        // −0.60° at 80 kt, `rotorsim trim --speeds 80`); a wrong V or ψ̇ factor moves it by
        // several degrees. The bound is 1.5° about the sum.
        if turn_deg_s > 0.0 {
            let roll = t.state.euler().0.to_degrees();
            let v = kt * MPS_PER_KT;
            let expected = (v * f64::to_radians(turn_deg_s) / rotorsim::model::G0)
                .atan()
                .to_degrees()
                - 0.60;
            assert!(
                (roll - expected).abs() < 1.5,
                "turn bank {roll:.2}°, expected {expected:.2}°"
            );
        }
    }
}

/// The PBA and the stabilator schedule read the equivalent airspeed (GenHel's VXBIKT), and a
/// trim sets the PBA at what the dynamics command: at Ballin's 5,250 ft density altitude, where
/// the equivalent airspeed is 7 % below the true one, a 120 kt trim leaves the PBA at rest (its
/// rate was 3 %/s, the rate limit, when the trim took the true airspeed).
#[test]
fn a_trim_at_altitude_leaves_the_pitch_bias_actuator_at_rest() {
    use rotorsim::model::ROTOR_STATE_OFFSET;
    let h = heli();
    let req = TrimRequest::level(120.0 * MPS_PER_KT);
    let env = Environment {
        field_elevation: 5_250.0 * 0.3048 - req.altitude,
        ..Environment::default()
    };
    let t = trim(&h, &req, &env).unwrap_or_else(|e| panic!("{e}"));
    // The PBA (%) is the last of the body states (`State::to_vector`).
    let pba_rate = t.evaluation.derivative[ROTOR_STATE_OFFSET - 1];
    assert_eq!(
        t.state.pitch_bias_pct,
        t.state.to_vector()[ROTOR_STATE_OFFSET - 1]
    );
    assert!(
        t.state.pitch_bias_pct.abs() > 0.1,
        "{}",
        t.state.pitch_bias_pct
    );
    assert!(pba_rate.abs() < 1e-9, "PBA rate {pba_rate} %/s");
}

#[test]
fn unreachable_trim_is_an_error_with_a_report() {
    // 20 t is far beyond the power/collective available: the collective would leave its travel.
    let h = rotorsim::model::Helicopter::new(
        rotorsim::model::HelicopterParams::uh60a().with_mass(20_000.0),
    );
    let err =
        trim(&h, &TrimRequest::level(0.0), &Environment::default()).expect_err("must not trim");
    let msg = err.to_string();
    assert!(
        msg.contains("did not converge")
            && msg.contains("residual")
            && msg.contains("outside 0-100 % of travel"),
        "{msg}"
    );
}

/// A hover so low that the tail wheel touches the ground at the hover's nose-up attitude (CG
/// 2.2 m over flat ground: the main wheels 0.6 m up, pitch 4°) has no smooth trim; the error
/// says which wheel is down, where it said only "iteration limit". 2.6 m trims.
#[test]
fn a_hover_trim_with_a_wheel_on_the_ground_says_so() {
    let h = heli();
    let ground = rotorsim::model::FlatGround;
    let env = Environment {
        ground: &ground,
        ..Environment::default()
    };
    let at = |cg_height_m: f64| {
        let mut req = TrimRequest::level(0.0);
        req.altitude = cg_height_m;
        trim(&h, &req, &env)
    };
    let ok = at(2.6).expect("2.6 m trims");
    assert!(
        ok.evaluation
            .gear
            .wheels
            .iter()
            .all(|w| w.normal_force == 0.0)
    );
    let e = at(2.2).expect_err("tail wheel down").to_string();
    assert!(e.contains("tail wheel touches the ground"), "{e}");
}

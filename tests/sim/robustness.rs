//! Robustness: ≥ 10⁴ simulated seconds of seeded random stick inputs from several trims —
//! steep descents through the vortex-ring region, full deflections, large attitudes — in
//! severe Dryden turbulence and thin air (5,250 ft density altitude at the trims), with no
//! NaN, infinity, panic or step error; out-of-range inputs are clamped, non-finite ones
//! rejected with an error.

use nalgebra::Vector3;
use rotorsim::io::units::MPS_PER_KT;
use rotorsim::model::{
    Environment, Helicopter, HelicopterParams, PilotInputs, StepError, TrimRequest,
    UH60A_BALLIN_TOML, trim,
};
use rotorsim::world::turbulence::{Dryden, Intensity};

use crate::common::{DT, heli};

/// SplitMix64: a tiny deterministic generator so the test needs no extra crate.
struct Rng(u64);
impl Rng {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (z ^ (z >> 31)) as f64 / u64::MAX as f64
    }
}

#[test]
fn ten_thousand_seconds_of_random_inputs_stay_finite() {
    random_flight(&heli());
}

/// The same with every option of the parameter file on as well: `uh60a-ballin.toml` adds the
/// hub drag, GenHel's stabilator wash table and the blades' compressibility drag rise to the
/// default's flap, inflow, servo and rotor-speed dynamics, and the test adds GenHel's
/// dynamic twist and engages the UH-60A SAS (no bundled file has either on).
#[test]
fn ten_thousand_seconds_with_every_option_on_stay_finite() {
    random_flight(&every_option());
}

/// `uh60a-ballin.toml` with GenHel's dynamic twist added and the SAS engaged, checked to have
/// its optional tables.
fn every_option() -> Helicopter {
    let text = crate::common::with_dynamic_twist(UH60A_BALLIN_TOML);
    let mut p = HelicopterParams::from_toml_str(&text, "uh60a-ballin.toml + dynamic twist")
        .expect("bundled file");
    p.sas.as_mut().expect("[sas]").enabled = true;
    assert!(p.main_rotor.compressibility_drag.is_some() && p.tailplane.downwash_table.is_some());
    assert!(p.main_rotor.dynamic_twist.is_some());
    Helicopter::new(p)
}

/// 5 × 2,048 s of random inputs from hover, cruise, 140 kt and two vortex-ring descents.
fn random_flight(h: &Helicopter) {
    // Every condition the model has: thin air and severe turbulence.
    let env = Environment {
        field_elevation: 5250.0 * 0.3048 - 3000.0,
        ..Environment::default()
    };
    let mut gusts = Dryden::new(Intensity::Severe, 0x5EED);
    // (airspeed kt, climb m/s): hover, cruise, fast, and a steep vertical descent near the
    // vortex ring (hover induced velocity ≈ 12 m/s; −6 m/s is mid-VRS).
    let starts = [
        (0.0, 0.0),
        (60.0, 0.0),
        (140.0, 0.0),
        (0.0, -6.0),
        (20.0, -8.0),
    ];
    let seconds_each = 2048.0;
    let mut total = 0.0;
    let mut rng = Rng(0x5EED);
    let mut max_rate: f64 = 0.0;
    let mut reseats = 0usize;
    for (kt, climb) in starts {
        let mut req = TrimRequest::level(kt * MPS_PER_KT);
        req.climb_rate = climb;
        req.airspeed = req.airspeed.max(climb.abs());
        req.altitude = 3000.0;
        let t = trim(h, &req, &env).unwrap_or_else(|e| panic!("{e}"));
        let mut s = t.state;
        let mut u = t.inputs;
        let mut hold = 0.0;
        let n = (seconds_each / DT) as usize;
        for _ in 0..n {
            if hold <= 0.0 {
                // New random stick: 30 % of the time a full deflection on every axis, else a
                // random position; held 0.2–3 s. Sometimes return to trim to stay flyable.
                let r = rng.next_f64();
                let pick = |rng: &mut Rng, trim: f64| {
                    if r < 0.3 {
                        if rng.next_f64() < 0.5 { 0.0 } else { 100.0 }
                    } else if r < 0.6 {
                        trim
                    } else {
                        100.0 * rng.next_f64()
                    }
                };
                u = PilotInputs {
                    collective_pct: pick(&mut rng, t.inputs.collective_pct),
                    lon_cyclic_pct: pick(&mut rng, t.inputs.lon_cyclic_pct),
                    lat_cyclic_pct: pick(&mut rng, t.inputs.lat_cyclic_pct),
                    pedal_pct: pick(&mut rng, t.inputs.pedal_pct),
                };
                hold = 0.2 + 2.8 * rng.next_f64();
            }
            hold -= DT;
            let [gu, gv, gw] = gusts.step(DT, s.altitude(), s.velocity_body.norm());
            let env = Environment {
                wind_ned: Vector3::new(gu, gv, gw),
                ..env
            };
            let out = h
                .step(&s, &u, &env, DT)
                .unwrap_or_else(|e| panic!("t = {:.3} s from {kt} kt: {e}", s.time));
            s = out.state;
            assert!(s.is_finite(), "non-finite state");
            max_rate = max_rate.max(s.angular_velocity_body.norm());
            // Re-seat at trim a run that reaches the ground (it crashed: the gear tests cover
            // contact), climbs past the 5.8 km service ceiling or exceeds 150 m/s.
            if s.altitude() < 20.0 || s.altitude() > 5800.0 || s.velocity_body.norm() > 150.0 {
                s = t.state;
                reseats += 1;
            }
        }
        total += seconds_each;
    }
    // Counted: a run re-seated every few seconds would explore little of the envelope.
    eprintln!("{total} s in {reseats} stretches re-seated at trim");
    assert!(total >= 1e4, "only {total} s simulated");
    assert!(
        total / (reseats as f64 + 1.0) >= 20.0,
        "re-seated {reseats} times in {total} s: the stretches are too short to explore"
    );
    assert!(
        max_rate > 1.0,
        "inputs were not aggressive enough (max rate {max_rate} rad/s)"
    );
}

#[test]
fn non_finite_and_out_of_range_inputs() {
    let h = heli();
    let env = Environment::default();
    let t = crate::common::trim_at(&h, 0.0);
    let mut bad = t.inputs;
    bad.pedal_pct = f64::NAN;
    match h.step(&t.state, &bad, &env, DT) {
        Err(StepError::Input(e)) => assert_eq!(e.axis, "pedal_pct"),
        other => panic!("expected an input error, got {other:?}"),
    }
    assert!(matches!(
        h.step(&t.state, &t.inputs, &env, f64::NAN),
        Err(StepError::BadStep(_))
    ));
    assert!(matches!(
        h.step(&t.state, &t.inputs, &env, -1.0),
        Err(StepError::BadStep(_))
    ));
    // Out of range is clamped: 250 % behaves exactly as 100 %.
    let mut over = t.inputs;
    over.collective_pct = 250.0;
    let mut full = t.inputs;
    full.collective_pct = 100.0;
    let a = h.step(&t.state, &over, &env, DT).expect("clamped").state;
    let b = h.step(&t.state, &full, &env, DT).expect("full").state;
    assert_eq!(a.to_vector(), b.to_vector());
    // A non-finite state never comes out: a NaN velocity in is reported, not propagated.
    let mut s = t.state;
    s.velocity_body = Vector3::new(f64::NAN, 0.0, 0.0);
    assert!(matches!(
        h.step(&s, &t.inputs, &env, DT),
        Err(StepError::NonFinite { .. })
    ));
}

/// Every number of the state is checked on the way in (the 34 of the state vector, both
/// inflow warm starts and the time), and a step that diverges reports it instead of returning
/// a non-finite state; the last finite state is the one the caller still holds. Both presets,
/// and the file with every option (its compressibility table sees the absurd states too).
#[test]
fn a_non_finite_number_anywhere_in_the_state_is_refused() {
    for h in [heli(), crate::common::thesis_heli(), every_option()] {
        non_finite_states_are_refused(&h);
    }
}

fn non_finite_states_are_refused(h: &rotorsim::model::Helicopter) {
    use rotorsim::model::{STATE_LEN, State};
    let env = Environment::default();
    let t = crate::common::trim_at(h, 0.0);
    let refused = |s: &State, what: &str| {
        assert!(
            matches!(
                h.step(s, &t.inputs, &env, DT),
                Err(StepError::NonFinite { .. })
            ),
            "{what}"
        );
    };
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for i in 0..STATE_LEN {
            let mut x = t.state.to_vector();
            x[i] = bad;
            refused(&t.state.with_vector(&x), &format!("state[{i}] = {bad}"));
        }
        let mut s = t.state;
        s.lambda0_main = bad;
        refused(&s, "lambda0_main");
        let mut s = t.state;
        s.lambda0_tail = bad;
        refused(&s, "lambda0_tail");
        let mut s = t.state;
        s.time = bad;
        refused(&s, "time");
    }
    // A finite state whose loads overflow (1e200 m/s: the dynamic pressure is infinite)
    // diverges inside the step.
    let mut s = t.state;
    s.velocity_body.x = 1e200;
    match h.step(&s, &t.inputs, &env, DT) {
        Err(StepError::NonFinite { time }) => assert_eq!(time, t.state.time),
        other => panic!("expected a diverged step to be refused, got {other:?}"),
    }
    // Absurd but finite numbers anywhere (1e200, −1e200, 0 for the rotor speed too) never
    // panic: the step either takes them or reports the divergence.
    for big in [1e200, -1e200, 0.0] {
        for i in 0..STATE_LEN {
            let mut x = t.state.to_vector();
            x[i] = big;
            match h.step(&t.state.with_vector(&x), &t.inputs, &env, DT) {
                Ok(_) | Err(StepError::NonFinite { .. }) => {}
                Err(e) => panic!("state[{i}] = {big}: {e}"),
            }
        }
    }
    // The check does not refuse finite states: the trim steps.
    assert!(h.step(&t.state, &t.inputs, &env, DT).is_ok());
}

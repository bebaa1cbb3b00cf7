//! Determinism: the same inputs give bit-identical states, and restarting from a saved state
//! mid-flight continues with the same bits (no hidden state, no clocks, no hash iteration).

use rotorsim::model::{Environment, PilotInputs};

use crate::common::{DT, fly, heli, trim_at};

fn inputs_at(t: f64, trim: PilotInputs) -> PilotInputs {
    let mut u = trim;
    u.lat_cyclic_pct += 5.0 * (1.3 * t).sin();
    u.collective_pct += 3.0 * (0.7 * t).cos();
    u
}

fn bits(s: &rotorsim::model::State) -> Vec<u64> {
    s.to_vector()
        .iter()
        .chain([s.lambda0_main, s.lambda0_tail, s.time].iter())
        .map(|v| v.to_bits())
        .collect()
}

#[test]
fn same_inputs_give_identical_bits_and_restarts_continue_identically() {
    let h = heli();
    let env = Environment::default();
    let t = trim_at(&h, 40.0);
    let a = fly(&h, t.state, 2560, &env, |s| inputs_at(s.time, t.inputs));
    let b = fly(&h, t.state, 2560, &env, |s| inputs_at(s.time, t.inputs));
    assert_eq!(bits(&a[2560]), bits(&b[2560]));
    let resumed = fly(&h, a[1280], 1280, &env, |s| inputs_at(s.time, t.inputs));
    assert_eq!(bits(&resumed[1280]), bits(&a[2560]));
    // And the run actually moved (the check is not vacuous).
    assert!((a[2560].position_ned - a[0].position_ned).norm() > 10.0);
    let _ = DT;
}

/// `Helicopter::step_into` (what `Session` steps with, into a kept output) gives `step`'s
/// numbers to the bit: the state, the start's evaluation and the events, over 2 s of varied
/// inputs from 40 kt, with the SAS off and engaged (its states ride beside the vector), in a
/// touchdown on flat ground (the contact events), and the same errors for a bad step,
/// non-finite inputs and a step that diverges.
#[test]
fn step_into_gives_the_same_bits_as_step() {
    for sas in [false, true] {
        let mut p = rotorsim::model::HelicopterParams::uh60a();
        p.sas.as_mut().expect("uh60a.toml has [sas]").enabled = sas;
        let h = rotorsim::model::Helicopter::new(p);
        let env = Environment::default();
        let t = trim_at(&h, 40.0);
        let mut kept = h.step(&t.state, &t.inputs, &env, DT).expect("step");
        let mut s = t.state;
        for _ in 0..512 {
            let u = inputs_at(s.time, t.inputs);
            let out = h.step(&s, &u, &env, DT).expect("step");
            h.step_into(&s, &u, &env, DT, &mut kept).expect("step_into");
            assert_eq!(bits(&kept.state), bits(&out.state), "sas {sas}");
            assert_eq!(kept.state, out.state);
            assert_eq!(
                kept.state.sas.0.map(f64::to_bits),
                out.state.sas.0.map(f64::to_bits)
            );
            assert_eq!(
                kept.at_start.derivative.map(f64::to_bits),
                out.at_start.derivative.map(f64::to_bits)
            );
            assert_eq!(
                kept.at_start.main_rotor.thrust.to_bits(),
                out.at_start.main_rotor.thrust.to_bits()
            );
            assert_eq!(kept.events, out.events);
            s = out.state;
        }
        assert!((s.position_ned - t.state.position_ned).norm() > 10.0);
        let mut nan = t.inputs;
        nan.pedal_pct = f64::NAN;
        for (u, dt) in [(t.inputs, 0.0), (t.inputs, f64::NAN), (nan, DT)] {
            let a = h
                .step(&s, &u, &env, dt)
                .map(|_| ())
                .unwrap_err()
                .to_string();
            let b = h
                .step_into(&s, &u, &env, dt, &mut kept)
                .unwrap_err()
                .to_string();
            assert_eq!(a, b);
        }
        // A step that diverges inside the integration (not refused up front): the same error.
        let mut wild = s;
        wild.angular_velocity_body.x = 1e300;
        let a = h.step(&wild, &t.inputs, &env, DT).map(|_| ()).unwrap_err();
        let b = h
            .step_into(&wild, &t.inputs, &env, DT, &mut kept)
            .unwrap_err();
        assert!(
            matches!(a, rotorsim::model::StepError::NonFinite { .. }),
            "{a}"
        );
        assert_eq!(a.to_string(), b.to_string());
    }
    // On the ground: a hover 2.6 m up (wheels clear) with the collective lowered settles onto
    // flat ground, so the contact events and the gear's memory are compared too.
    let h = heli();
    let ground = rotorsim::model::FlatGround;
    let env = Environment {
        ground: &ground,
        ..Environment::default()
    };
    let mut req = rotorsim::model::TrimRequest::level(0.0);
    req.altitude = 2.6;
    let t = rotorsim::model::trim(&h, &req, &env).expect("hover trim 2.6 m up");
    let mut u = t.inputs;
    u.collective_pct -= 15.0;
    let mut kept = h.step(&t.state, &u, &env, DT).expect("step");
    let (mut s, mut touched) = (t.state, 0);
    for _ in 0..768 {
        let out = h.step(&s, &u, &env, DT).expect("step");
        h.step_into(&s, &u, &env, DT, &mut kept).expect("step_into");
        assert_eq!(bits(&kept.state), bits(&out.state));
        assert_eq!(kept.state, out.state);
        assert_eq!(kept.events, out.events);
        touched += usize::from(out.events.touchdown_sink_rate.is_some());
        s = out.state;
    }
    assert!(touched > 0, "the aircraft never touched down");
}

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

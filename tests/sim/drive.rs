//! Rotor speed with the drive train, two T700-class engines and the TM-85890 governor (the
//! flight model): droop and recovery after a collective step, one engine failed, both failed
//! (autorotation entry). References: the governor gains and the 1.25 s engine lag of
//! TM-85890 (S1); drive-train inertias of Ballin TM-88360 App. A (assets/helicopters/uh60a.toml).

use rotorsim::model::{Environment, State};
use rotorsim::pilot::autopilot::Targets;

use crate::common::{DT, autopilot, heli, trim_at};

/// Flies `seconds` from the trim at `kt` with attitude and speed holds and the collective
/// given by `collective(t)` (%), engines failed as `failed(t)`; returns the states.
fn fly_drive(
    kt: f64,
    seconds: f64,
    collective: impl Fn(f64, f64) -> f64,
    failed: impl Fn(f64) -> [bool; 2],
) -> Vec<State> {
    let h = heli();
    let t = trim_at(&h, kt);
    let mut ap = autopilot(&t);
    let targets = Targets {
        forward_speed: Some(kt * rotorsim::io::units::MPS_PER_KT),
        lateral_speed: Some(0.0),
        heading: Some(0.0),
        ..Default::default()
    };
    let mut s = t.state;
    let mut out = vec![s];
    for _ in 0..(seconds / DT).round() as usize {
        let mut pilot = t.inputs;
        pilot.collective_pct = collective(s.time, t.inputs.collective_pct);
        let mut u = ap.update(&s, &targets, &pilot, DT);
        u.collective_pct = pilot.collective_pct;
        let env = Environment {
            engines_failed: failed(s.time),
            ..Environment::default()
        };
        s = h.step(&s, &u, &env, DT).expect("step stays finite").state;
        out.push(s);
    }
    out
}

fn nr_pct(s: &State) -> f64 {
    100.0 * s.rotor.omega / heli().params().main_rotor.omega
}

/// Issue 10: a 10 % collective step in hover droops the rotor by more than 0.5 % and the
/// governor brings it back within 1 % of its reference inside 10 s (a reduced hover model of
/// this governor, the design study, predicted 1.1 % droop recovered in 0.75 s).
#[test]
fn a_collective_step_droops_the_rotor_and_the_governor_recovers_it() {
    let states = fly_drive(
        0.0,
        12.0,
        |t, c0| if t >= 1.0 { c0 + 10.0 } else { c0 },
        |_| [false; 2],
    );
    assert!((nr_pct(&states[0]) - 100.0).abs() < 1e-9);
    let min = states.iter().map(nr_pct).fold(f64::MAX, f64::min);
    let recovered = states
        .iter()
        .rposition(|s| (nr_pct(s) - 100.0).abs() > 1.0)
        .map_or(0.0, |i| states[i].time);
    eprintln!("collective step: min NR {min:.2} %, outside ±1 % until t = {recovered:.2} s");
    assert!(min < 99.5, "droop {:.2} %", 100.0 - min);
    assert!(recovered < 11.0, "NR outside 1 % until {recovered} s");
    assert!((nr_pct(states.last().unwrap()) - 100.0).abs() < 1.0);
}

/// One engine failed at 80 kt: the rotor droops while the other engine spools up; the one
/// engine is not power limited there (it settles at about 775 kW against its 1,130 kW limit
/// at 300 m), so the isochronous governor brings NR back, and the running engine carries all
/// the power. In hover at 16,400 lb (MR 1,208 + TR 95 kW plus gearbox and accessories, about
/// 1,380 kW) the one engine is at its limit: NR settles lower and stays there.
#[test]
fn one_engine_failed_droops_the_rotor_and_it_stays_finite() {
    let states = fly_drive(80.0, 20.0, |_, c| c, |t| [t >= 1.0, false]);
    let min = states.iter().map(nr_pct).fold(f64::MAX, f64::min);
    let last = states.last().unwrap();
    eprintln!(
        "OEI at 80 kt: min NR {min:.2} %, final {:.2} %, engine powers {:?} W",
        nr_pct(last),
        last.rotor.engine_power
    );
    assert!(min < 99.5, "OEI droop {:.2} %", 100.0 - min);
    assert!(last.is_finite());
    assert!(
        last.rotor.engine_power[0] < 1e3,
        "failed engine power {:?}",
        last.rotor.engine_power
    );
    assert!(
        last.rotor.engine_power[1] > 400e3,
        "{:?}",
        last.rotor.engine_power
    );

    let hover = fly_drive(0.0, 20.0, |_, c| c, |t| [t >= 1.0, false]);
    let last = hover.last().unwrap();
    eprintln!(
        "OEI in hover: final NR {:.2} %, powers {:?} W",
        nr_pct(last),
        last.rotor.engine_power
    );
    // Its limit scales with ρ/ρ0 (300 m at the trim; lower after the sink that follows).
    let p_max = heli().params().drive_train.engine_power_max * rotorsim::model::isa(300.0).density
        / rotorsim::model::RHO0;
    assert!(
        nr_pct(last) < 98.0,
        "one engine at its limit cannot hold NR: {:.2} %",
        nr_pct(last)
    );
    assert!(
        last.rotor.engine_power[1] > 0.99 * p_max,
        "{} vs {p_max}",
        last.rotor.engine_power[1]
    );
    assert!(last.is_finite());
}

/// Both engines failed at 80 kt with the collective lowered to 25 % over 2 s (autorotation
/// entry): NR falls, then the lowered collective lets the air drive the rotor; the state stays
/// finite. Measured (2026-12-24): NR falls to 83.3 % and recovers to 95.6 % at 20 s; asserted:
/// it stays above 60 % (far from the model's 30 % floor, which a rotor not driven by the air
/// would reach) and ends at least 5 % above its lowest.
#[test]
fn autorotation_entry_keeps_the_state_finite() {
    let lower = |t: f64, c0: f64| {
        if t < 1.0 {
            c0
        } else {
            c0 + (25.0 - c0) * ((t - 1.0) / 2.0).min(1.0)
        }
    };
    let states = fly_drive(80.0, 20.0, lower, |t| [t >= 1.0, t >= 1.0]);
    let min = states.iter().map(nr_pct).fold(f64::MAX, f64::min);
    let last = states.last().unwrap();
    eprintln!(
        "autorotation: min NR {min:.1} %, final NR {:.1} %, sink {:.1} m/s",
        nr_pct(last),
        last.velocity_ned().z
    );
    assert!(states.iter().all(|s| s.is_finite()));
    assert!(min > 60.0, "NR fell to {min} %");
    assert!(
        nr_pct(last) > min + 5.0,
        "NR did not recover: {min} -> {} %",
        nr_pct(last)
    );
    assert!(last.rotor.engine_power.iter().all(|p| p.abs() < 1e3));
    // Held collective: NR decays to the floor but nothing diverges.
    let held = fly_drive(80.0, 10.0, |_, c| c, |t| [t >= 1.0, t >= 1.0]);
    assert!(held.iter().all(|s| s.is_finite()));
    assert!(held.iter().map(nr_pct).fold(f64::MAX, f64::min) < 90.0);
}

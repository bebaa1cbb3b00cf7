//! Ground contact (parry3d gear model): the aircraft sits still on its wheels, absorbs a
//! normal touchdown, survives a 10 m/s drop without passing through the ground and reports it
//! as a hard landing, takes off to a hover under the PID hold and lands again, and reports a
//! rotor strike against an obstacle.
//!
//! Tolerances: the brief's own (settled within 5 s, then ±1 cm for 60 s); "through the
//! ground" means a wheel hub or the CG below the surface; the stroke and hard-landing limit
//! are the parameter file's (`[gear]`).

use nalgebra::Vector3;
use rotorsim::model::{
    ContactEvents, ContactWorld, Environment, Helicopter, Obstacle, PilotInputs, State,
    TrimRequest, trim,
};
use rotorsim::pilot::autopilot::Targets;

use crate::common::{DT, autopilot, heli};

fn flat_collective() -> PilotInputs {
    PilotInputs {
        collective_pct: 0.0,
        ..Default::default()
    }
}

/// Runs `seconds` with fixed inputs; returns every state and every event.
fn run(
    h: &Helicopter,
    mut s: State,
    u: &PilotInputs,
    env: &Environment<'_>,
    seconds: f64,
) -> (Vec<State>, Vec<ContactEvents>) {
    let n = (seconds / DT).round() as usize;
    let mut states = vec![s];
    let mut events = Vec::new();
    for _ in 0..n {
        let out = h.step(&s, u, env, DT).expect("step");
        s = out.state;
        states.push(s);
        if out.events != ContactEvents::default() {
            events.push(out.events);
        }
    }
    (states, events)
}

/// Lowest height over a run of any wheel axle above the ground (m): the sphere centre at full
/// strut extension, raised by the stroke actually used (a bottomed strut can give no more).
/// Below zero the wheel would have passed through the ground.
fn lowest_axle(h: &Helicopter, env: &Environment<'_>, states: &[State]) -> f64 {
    let gear = &h.params().gear;
    states
        .iter()
        .flat_map(|s| {
            let e = h.evaluate(s, &flat_collective(), env);
            gear.wheels.iter().zip(e.gear.wheels).map(move |(w, out)| {
                let centre = -(s.position_ned + s.world_from_body * w.centre_body).z;
                centre + out.depth.min(w.stroke)
            })
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn sits_on_its_wheels_without_creeping() {
    let h = heli();
    let env = Environment::default();
    let s0 = h.on_ground([120.0, -40.0], 0.0, 0.3, &flat_collective());
    let (states, _) = run(&h, s0, &flat_collective(), &env, 65.0);
    let k5 = (5.0 / DT) as usize;
    let p5 = states[k5].position_ned;
    let drift = states[k5..]
        .iter()
        .map(|s| (s.position_ned - p5).norm())
        .fold(0.0, f64::max);
    eprintln!("on the wheels: drift {drift:.2e} m over 60 s after 5 s");
    assert!(drift < 0.01, "moved {drift} m in the 60 s after settling");
    // Settled: nearly at rest at 5 s, and resting near the static ground line.
    assert!(
        states[k5].velocity_body.norm() < 0.01,
        "{:?}",
        states[k5].velocity_body
    );
    let cg = h.params().gear.cg_above_wheels;
    assert!(
        (states[k5].altitude() - cg).abs() < 0.05,
        "CG at {} m, ground line puts it at {cg} m",
        states[k5].altitude()
    );
    // Heading held too (the tail-rotor thrust at flat pitch is resisted by the tyres).
    let yaw_drift = (states.last().expect("state").euler().2 - states[k5].euler().2).abs();
    assert!(yaw_drift < 1e-3, "yawed {yaw_drift} rad");
}

fn dropped(h: &Helicopter, sink: f64) -> State {
    let mut s = h.on_ground([0.0, 0.0], 0.0, 0.0, &flat_collective());
    s.position_ned.z -= 0.02;
    s.velocity_body = Vector3::new(0.0, 0.0, sink);
    s
}

#[test]
fn a_3_m_s_touchdown_is_absorbed() {
    let h = heli();
    let env = Environment::default();
    let (states, events) = run(&h, dropped(&h, 3.0), &flat_collective(), &env, 6.0);
    let first = events
        .iter()
        .find_map(|e| e.touchdown_sink_rate)
        .expect("a touchdown");
    assert!((first - 3.0).abs() < 0.1, "touchdown at {first} m/s");
    assert!(events.iter().all(|e| !e.hard_landing), "{events:?}");
    let stroke = h.params().gear.wheels[0].stroke;
    let cg = h.params().gear.cg_above_wheels;
    let lowest_cg = states
        .iter()
        .map(State::altitude)
        .fold(f64::INFINITY, f64::min);
    assert!(
        lowest_cg > cg - stroke,
        "the struts bottomed: CG down to {lowest_cg} m (static {cg} m, stroke {stroke} m)"
    );
    // Not bottomed: the axles stay a tyre radius up (less tyre deflection).
    let axle = lowest_axle(&h, &env, &states);
    eprintln!(
        "3 m/s touchdown: lowest CG {lowest_cg:.3} m (static {cg:.3}), lowest axle {axle:.3} m"
    );
    assert!(axle > 0.2);
    let end = states.last().expect("state");
    assert!(
        end.velocity_body.norm() < 0.01,
        "not at rest: {:?}",
        end.velocity_body
    );
}

#[test]
fn a_10_m_s_drop_never_goes_through_the_ground_and_is_a_hard_landing() {
    let h = heli();
    let env = Environment::default();
    let (states, events) = run(&h, dropped(&h, 10.0), &flat_collective(), &env, 6.0);
    let e = events
        .iter()
        .find(|e| e.touchdown_sink_rate.is_some())
        .expect("a touchdown");
    assert!(e.hard_landing, "{e:?}");
    let cell = rotorsim::session::Events::from(e).to_string();
    assert!(cell.starts_with("hard_landing:"), "{cell}");
    let axle = lowest_axle(&h, &env, &states);
    eprintln!("10 m/s drop: lowest axle {axle:.3} m, {cell}");
    assert!(axle > 0.0, "a wheel axle went {axle} m below the ground");
    let lowest_cg = states
        .iter()
        .map(State::altitude)
        .fold(f64::INFINITY, f64::min);
    assert!(lowest_cg > 0.5, "CG down to {lowest_cg} m");
    assert!(states.iter().all(State::is_finite));
}

#[test]
fn takes_off_to_a_hover_under_the_pid_hold_and_lands_again() {
    let h = heli();
    let env = Environment::default();
    // Inputs about a hover trim in ground effect, 3 m wheel height.
    let cg = h.params().gear.cg_above_wheels;
    let mut req = TrimRequest::level(0.0);
    req.altitude = cg + 3.0;
    let t = trim(&h, &req, &env).expect("trim");
    let mut ap = autopilot(&t);
    let mut s = h.on_ground([0.0, 0.0], 0.0, 0.0, &t.inputs);
    let heading = s.euler().2;
    let mut max_wheel_height: f64 = 0.0;
    let mut landed_at: Option<f64> = None;
    let mut events = Vec::new();
    let n = (60.0 / DT) as usize;
    for k in 0..n {
        let time = k as f64 * DT;
        let wheel_h = s.altitude() - cg;
        // 0–25 s climb to and hold a 3 m hover; then descend at 0.5 m/s to the ground; once
        // down, collective to the bottom.
        let targets = Targets {
            forward_speed: Some(0.0),
            lateral_speed: Some(0.0),
            heading: Some(heading),
            height: (time < 25.0).then_some(cg + 3.0),
            climb_rate: (time >= 25.0).then_some(-0.5),
            ..Default::default()
        };
        let mut u = ap.update(&s, &targets, &t.inputs, DT);
        // On the ground: keep the descent command 2 s (all wheels down), then lower the
        // collective to the bottom over 4 s, as a pilot would.
        if let Some(t0) = landed_at {
            let f = ((time - t0 - 2.0) / 4.0).clamp(0.0, 1.0);
            u.collective_pct *= 1.0 - f;
        }
        let out = h.step(&s, &u, &env, DT).expect("step");
        s = out.state;
        if out.events != ContactEvents::default() {
            events.push((time, out.events));
        }
        max_wheel_height = max_wheel_height.max(wheel_h);
        if time > 25.0 && landed_at.is_none() && out.events.touchdown_sink_rate.is_some() {
            landed_at = Some(time);
        }
        if (20.0..25.0).contains(&time) {
            assert!(
                (wheel_h - 3.0).abs() < 0.3,
                "hover at {wheel_h} m wheel height, t = {time}"
            );
        }
    }
    assert!(
        max_wheel_height > 2.7,
        "never lifted off: {max_wheel_height} m"
    );
    let landed = landed_at.expect("landed again");
    eprintln!(
        "takeoff/landing: max wheel height {max_wheel_height:.2} m, landed at {landed:.2} s, {} m from start",
        s.position_ned.xy().norm()
    );
    assert!(
        events
            .iter()
            .all(|(_, e)| !e.hard_landing && !e.rotor_strike),
        "{events:?}"
    );
    assert!(landed < 40.0, "landed at {landed} s");
    assert!(
        s.velocity_body.norm() < 0.05,
        "not at rest after landing: {:?}",
        s.velocity_body
    );
    assert!(
        s.position_ned.xy().norm() < 2.0,
        "landed {} m from the takeoff point",
        s.position_ned.xy().norm()
    );
}

#[test]
fn the_rotor_striking_a_pole_is_reported_once() {
    let h = heli();
    // A 10 m pole 5 m ahead of the hub; the aircraft on the ground, rotor at 3.3 m.
    let world = ContactWorld::new(
        0.0,
        vec![Obstacle::cylinder_on_ground(
            "pole",
            [5.0, 0.0],
            0.0,
            0.15,
            10.0,
        )],
    );
    let env = Environment {
        ground: &world,
        ..Environment::default()
    };
    let s0 = h.on_ground([0.0, 0.0], 0.0, 0.0, &flat_collective());
    let (_, events) = run(&h, s0, &flat_collective(), &env, 1.0);
    let strikes = events.iter().filter(|e| e.rotor_strike).count();
    assert_eq!(strikes, 1, "{events:?}");
    // And none without the pole.
    let (_, events) = run(&h, s0, &flat_collective(), &Environment::default(), 1.0);
    assert!(events.iter().all(|e| !e.rotor_strike));
}

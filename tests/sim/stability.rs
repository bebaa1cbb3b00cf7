//! Behaviour against the thesis (ch. 3): the bare hover is unstable and diverges within tens
//! of seconds; the PID hover hold keeps the aircraft within tight bounds and recovers from a
//! gust. Bounds are those of the issue (|u|, |v|, |w| < 0.5 m/s, heading within 2°, 60 s).

use nalgebra::Vector3;
use rotorsim::model::{Environment, FlatGround};

use crate::common::{DT, autopilot, fly, heli, hover_targets, trim_at};

#[test]
fn open_loop_bare_airframe_hover_diverges_within_tens_of_seconds() {
    // The thesis's model has neither SCAS nor the TM-85890 pitch-bias actuator: the bare
    // airframe. (With the PBA on, its attitude and rate feedback changes the hover modes; see
    // `rotorsim linearize --speed 0`.)
    let mut p = rotorsim::model::HelicopterParams::uh60a();
    p.controls.pitch_bias_actuator = false;
    let h = rotorsim::model::Helicopter::new(p);
    let env = Environment::default();
    let t = trim_at(&h, 0.0);
    // A 1 % lateral doublet (0.5 s each way) excites the hover oscillation.
    let states = fly(&h, t.state, 60 * 256, &env, |s| {
        let mut u = t.inputs;
        if s.time < 0.5 {
            u.lat_cyclic_pct += 1.0;
        } else if s.time < 1.0 {
            u.lat_cyclic_pct -= 1.0;
        }
        u
    });
    let diverged_at = states
        .iter()
        .find(|s| {
            s.velocity_ned().norm() > 5.0 || s.euler().0.abs() > 0.5 || s.euler().1.abs() > 0.5
        })
        .map(|s| s.time);
    let at = diverged_at.expect("the bare hover must diverge within 60 s");
    assert!(at > 3.0 && at < 60.0, "diverged at {at} s");
}

#[test]
fn pid_hover_hold_keeps_speed_height_and_heading_for_60_s() {
    let h = heli();
    let env = Environment::default();
    let t = trim_at(&h, 0.0);
    let mut start = t.state;
    start.velocity_body += Vector3::new(0.3, -0.3, 0.2); // a disturbed start
    let targets = hover_targets(&t.state);
    let mut ap = autopilot(&t);
    let states = fly(&h, start, 60 * 256, &env, |s| {
        ap.update(s, &targets, &t.inputs, DT)
    });
    let yaw0 = t.state.euler().2;
    // The holds are on speed and height, not on the point: from the disturbed start the
    // aircraft coasts a little way and the speed hold stops it. Measured (2026-12-24): at
    // most 1.08 m from the trim point and 0.11 m in height; the bounds, 3 m and 0.5 m, are
    // well below the 30 m and 30 m a 0.5 m/s drift would cover in 60 s.
    let p0 = t.state.position_ned;
    let (mut horizontal, mut vertical) = (0.0f64, 0.0f64);
    for s in &states {
        let d = s.position_ned - p0;
        horizontal = horizontal.max(d.x.hypot(d.y));
        vertical = vertical.max(d.z.abs());
    }
    eprintln!("hover hold: {horizontal:.3} m from the point, {vertical:.3} m in height");
    assert!(
        horizontal < 3.0 && vertical < 0.5,
        "{horizontal} m, {vertical} m"
    );
    for s in &states {
        let v = s.velocity_ned();
        assert!(
            v.x.abs() < 0.5 && v.y.abs() < 0.5 && v.z.abs() < 0.5,
            "t = {:.2}: v = {v:?}",
            s.time
        );
        assert!(
            (s.euler().2 - yaw0).abs().to_degrees() < 2.0,
            "t = {:.2}: heading off",
            s.time
        );
    }
}

#[test]
fn pid_hover_hold_recovers_from_a_5_m_s_gust() {
    let h = heli();
    let t = trim_at(&h, 0.0);
    let targets = hover_targets(&t.state);
    let mut ap = autopilot(&t);
    let mut s = t.state;
    let mut max_speed: f64 = 0.0;
    let n = 60 * 256;
    for k in 0..n {
        let time = k as f64 * DT;
        // 1-cos gust from the right (air moving west... i.e. towards −y), 5 m/s peak, 3 s to peak.
        let g = if (5.0..11.0).contains(&time) {
            2.5 * (1.0 - (std::f64::consts::PI * (time - 5.0) / 3.0).cos())
        } else {
            0.0
        };
        let env = Environment {
            ground: &FlatGround,
            wind_ned: Vector3::new(0.0, -g, 0.0),
            field_elevation: 0.0,
            wheel_brake: true,
            engines_failed: [false; 2],
        };
        let u = ap.update(&s, &targets, &t.inputs, DT);
        s = h.step(&s, &u, &env, DT).expect("step").state;
        max_speed = max_speed.max(s.velocity_ned().norm());
    }
    let v = s.velocity_ned();
    assert!(
        max_speed > 0.2,
        "the gust should disturb the aircraft (max {max_speed} m/s)"
    );
    assert!(
        v.norm() < 0.5,
        "not recovered 49 s after the gust: v = {v:?}"
    );
    assert!((s.euler().2 - t.state.euler().2).abs().to_degrees() < 2.0);
}

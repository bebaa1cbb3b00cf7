//! Laws of motion with closed-form answers (NASA TM-2015-218675-style check cases).
//!
//! RK4 at dt = 1/256 s has a local error O(dt⁵); over these few seconds the integration error
//! is below 1e-9 of the quantities checked, so the tolerances (1e-6 relative) are set by f64
//! round-off accumulated over ~10³ steps, not by the physics.

use nalgebra::{UnitQuaternion, Vector3};
use rotorsim::model::{Environment, G0, PilotInputs, State, attitude_from_euler};

use crate::common::{DT, fly, heli, trim_at};

fn still_state(altitude: f64) -> State {
    State {
        time: 0.0,
        position_ned: Vector3::new(0.0, 0.0, -altitude),
        velocity_body: Vector3::zeros(),
        world_from_body: UnitQuaternion::identity(),
        angular_velocity_body: Vector3::zeros(),
        blade_pitch: Default::default(),
        pitch_bias_pct: 0.0,
        lambda0_main: 0.05,
        lambda0_tail: 0.05,
        gear: Default::default(),
        rotor: rotorsim::model::RotorStates::at_speed(27.0),
        sas: Default::default(),
    }
}

#[test]
fn free_fall_without_aerodynamics_matches_half_g_t_squared() {
    let h = heli().without_aerodynamics();
    let env = Environment::default();
    let s0 = still_state(1000.0);
    let n = 3 * 256; // 3 s
    let states = fly(&h, s0, n, &env, |_| PilotInputs::default());
    let t = n as f64 * DT;
    let fallen = states[n].position_ned.z - s0.position_ned.z;
    let expected = 0.5 * G0 * t * t;
    assert!(
        (fallen - expected).abs() < 1e-6 * expected,
        "fell {fallen} m, expected {expected} m"
    );
    assert!((states[n].velocity_body.z - G0 * t).abs() < 1e-9 * G0 * t);
}

#[test]
fn torque_free_spin_conserves_world_angular_momentum_and_energy() {
    let h = heli().without_aerodynamics();
    let env = Environment::default();
    let mut s0 = still_state(10_000.0);
    s0.angular_velocity_body = Vector3::new(0.7, -0.3, 0.5); // tumbling, coupled through Ixz
    s0.world_from_body = attitude_from_euler(0.3, -0.2, 1.0);
    let i = *h.inertia();
    let momentum = |s: &State| s.world_from_body * (i * s.angular_velocity_body);
    let energy = |s: &State| 0.5 * s.angular_velocity_body.dot(&(i * s.angular_velocity_body));
    let states = fly(&h, s0, 10 * 256, &env, |_| PilotInputs::default());
    let (l0, e0) = (momentum(&s0), energy(&s0));
    for s in &states {
        assert!(
            (momentum(s) - l0).norm() < 1e-6 * l0.norm(),
            "H drifted at t = {}",
            s.time
        );
        assert!(
            (energy(s) - e0).abs() < 1e-6 * e0,
            "energy drifted at t = {}",
            s.time
        );
        assert!((s.world_from_body.quaternion().norm() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn quaternion_stays_normalised_through_aggressive_flight() {
    let h = heli();
    let env = Environment::default();
    let t = trim_at(&h, 80.0);
    // Full right cyclic and full aft stick for 4 s: large rates and attitudes.
    let mut u = t.inputs;
    u.lat_cyclic_pct = 100.0;
    u.lon_cyclic_pct = 0.0;
    let states = fly(&h, t.state, 4 * 256, &env, |_| u);
    for s in &states {
        // The state renormalises its quaternion when set from the integration vector, so
        // the norm guards that step; what keeps the integrated quaternion near unit between
        // renormalisations is q̇ = ½ q ⊗ (0, ω) being orthogonal to q, checked on the
        // derivative itself (a wrong sign in one term of q̇ breaks it).
        assert!(
            (s.world_from_body.quaternion().norm() - 1.0).abs() < 1e-12,
            "|q| - 1 at t = {}",
            s.time
        );
        let d = h.evaluate(s, &u, &env).derivative;
        let q = s.world_from_body.quaternion();
        let (qd, qv) = ([d[6], d[7], d[8], d[9]], [q.w, q.i, q.j, q.k]);
        let dot: f64 = qd.iter().zip(&qv).map(|(a, b)| a * b).sum();
        let qd_norm = qd.iter().map(|a| a * a).sum::<f64>().sqrt();
        assert!(
            dot.abs() <= 1e-12 * qd_norm.max(1e-3),
            "q . qdot = {dot} at t = {}",
            s.time
        );
    }
    let max_rate = states
        .iter()
        .map(|s| s.angular_velocity_body.norm())
        .fold(0.0, f64::max);
    assert!(
        max_rate > 0.5,
        "the manoeuvre should be violent, max rate {max_rate} rad/s"
    );
}

#[test]
fn trimmed_state_held_with_trim_controls_drifts_little() {
    // From a converged trim (residual < 1e-7 m/s²) the unstable modes are excited only by
    // round-off, so in 5 s the velocities must stay within 1 mm/s and the attitude within
    // 0.01°; a wrong trim residual, integrator or warm start would show up at once.
    let h = heli();
    let env = Environment::default();
    for kt in [0.0, 60.0, 120.0] {
        let t = trim_at(&h, kt);
        let states = fly(&h, t.state, 5 * 256, &env, |_| t.inputs);
        let last = states.last().expect("states");
        let dv = (last.velocity_body - t.state.velocity_body).norm();
        let da = last
            .world_from_body
            .angle_to(&t.state.world_from_body)
            .to_degrees();
        assert!(
            dv < 1e-3 && da < 0.01,
            "{kt} kt: Δv = {dv:.2e} m/s, Δattitude = {da:.2e}°"
        );
    }
}

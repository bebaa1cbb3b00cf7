//! Test scenes: hover over the vertical-remask course, forces on, a run down the accel-decel course.

use rotorsim::render::airframe_mesh::{
    FIN_BODY_M, HUB_BODY_M, STABILATOR_BODY_M, TAIL_HUB_BODY_M, WHEEL_BOTTOM_BELOW_CG_M,
};
use rotorsim::render::{
    CameraKind, Component, ForceArrow, HelicopterPose, RotorState, SceneSnapshot,
};
use rotorsim::viz::instruments::InstrumentReadings;
use rotorsim::world::course::Course;

/// CG z (NED, m) for a wheel height (m).
pub fn cg_z_for_wheel_height(wheel_height_m: f64) -> f64 {
    -(wheel_height_m + WHEEL_BOTTOM_BELOW_CG_M)
}

/// Hover at the vertical-remask start point: 75 ft wheel height, heading north, coned rotor.
pub fn hover_remask(camera: CameraKind) -> SceneSnapshot {
    let course = Course::builtin("vertical-remask").expect("builtin course");
    let mut pose = HelicopterPose::level([0.0, 0.0, cg_z_for_wheel_height(22.86)], 0.0);
    pose.rotor = RotorState {
        beta0_rad: 4f64.to_radians(),
        beta1c_rad: 0.0,
        beta1s_rad: 0.0,
        azimuth_rad: 0.4,
    };
    SceneSnapshot {
        helicopter: pose,
        course: Some(course),
        camera,
        show_forces: false,
        time_s: 0.0,
        instruments: Some(remask_hover_readings()),
    }
}

/// A fixed instrument state for the goldens: the remask start hover, drifting slightly.
pub fn remask_hover_readings() -> InstrumentReadings {
    InstrumentReadings {
        pitch_deg: 5.0,
        roll_deg: -2.5,
        heading_deg: 12.0,
        airspeed_kt: 35.0,
        radar_altitude_ft: 75.0,
        vertical_speed_fpm: 400.0,
        rotor_speed_pct: 100.0,
        engine_torque_pct: [72.0, 70.0],
    }
}

/// Hover forces, roughly in balance for a 7.4 t aircraft, body axes.
pub fn hover_forces() -> Vec<ForceArrow> {
    let f = |component, point_body_m, force_body_n| ForceArrow {
        component,
        point_body_m,
        force_body_n,
    };
    vec![
        f(Component::MainRotor, HUB_BODY_M, [0.0, 0.0, -76_000.0]),
        f(
            Component::TailRotor,
            TAIL_HUB_BODY_M,
            [0.0, 5_200.0, -1_900.0],
        ),
        f(
            Component::Fuselage,
            [0.378, 0.0, 0.335],
            [0.0, 0.0, 2_400.0],
        ),
        f(Component::Tailplane, STABILATOR_BODY_M, [0.0, 0.0, 1_500.0]),
        f(Component::Fin, FIN_BODY_M, [0.0, -900.0, 0.0]),
        f(Component::Gear, [1.68, 1.42, 1.25], [0.0, 0.0, 0.0]),
    ]
}

/// Hover near the ground over the helipad, chase camera, forces shown, disc flapped.
pub fn forces_low_hover() -> SceneSnapshot {
    let mut pose =
        HelicopterPose::level([0.0, 0.0, cg_z_for_wheel_height(3.0)], 30f64.to_radians());
    pose.rotor = RotorState {
        beta0_rad: 4f64.to_radians(),
        beta1c_rad: 3f64.to_radians(),
        beta1s_rad: -2f64.to_radians(),
        azimuth_rad: 1.0,
    };
    pose.forces = hover_forces();
    SceneSnapshot {
        helicopter: pose,
        course: Some(Course::builtin("hover").expect("builtin course")),
        camera: CameraKind::Chase,
        show_forces: true,
        time_s: 0.0,
        instruments: None,
    }
}

/// Quaternion (w, x, y, z) for heading ψ then pitch θ (Euler 3-2-1, roll 0).
pub fn quat_heading_pitch(psi: f64, theta: f64) -> [f64; 4] {
    let (sp, cp) = (0.5 * psi).sin_cos();
    let (st, ct) = (0.5 * theta).sin_cos();
    [cp * ct, -sp * st, cp * st, sp * ct]
}

/// Mid-way down the accel-decel course, 10° nose down, seen by the ground observer.
pub fn accel_decel_ground() -> SceneSnapshot {
    let mut pose = HelicopterPose::level([120.0, 0.0, cg_z_for_wheel_height(9.0)], 0.0);
    pose.world_from_body = quat_heading_pitch(0.0, (-10f64).to_radians());
    pose.rotor = RotorState {
        beta0_rad: 4f64.to_radians(),
        beta1c_rad: 0.0,
        beta1s_rad: 0.0,
        azimuth_rad: 0.2,
    };
    SceneSnapshot {
        helicopter: pose,
        course: Some(Course::builtin("accel-decel").expect("builtin course")),
        camera: CameraKind::Ground,
        show_forces: false,
        time_s: 0.0,
        instruments: None,
    }
}

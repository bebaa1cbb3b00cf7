//! Camera and frame math: NED → GPU conversion, known points to known pixels.

use crate::scenes;
use glam::{DMat3, DVec3, Vec3};
use rotorsim::render::airframe_mesh::PILOT_EYE_BODY_M;
use rotorsim::render::camera::{AIM_ABOVE_CG_M, CHASE_BACK_M, CHASE_UP_M, FOV_Y_COCKPIT_DEG};
use rotorsim::render::frames::{GPU_FROM_NED, gpu_from_body, gpu_from_ned, heading_rad};
use rotorsim::render::{Camera, CameraKind, HelicopterPose};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn ned_to_gpu_axes_and_handedness() {
    assert_eq!(
        gpu_from_ned(DVec3::X),
        Vec3::new(0.0, 0.0, -1.0),
        "north → −z"
    );
    assert_eq!(
        gpu_from_ned(DVec3::Y),
        Vec3::new(1.0, 0.0, 0.0),
        "east → +x"
    );
    assert_eq!(
        gpu_from_ned(DVec3::Z),
        Vec3::new(0.0, -1.0, 0.0),
        "down → −y (y is up)"
    );
    let m: DMat3 = GPU_FROM_NED;
    assert!(
        close(m.determinant(), 1.0, 1e-12),
        "a rotation, not a mirror"
    );
    assert!((m * m.transpose()).abs_diff_eq(DMat3::IDENTITY, 1e-12));
}

#[test]
fn body_axes_follow_the_heading() {
    // Heading 90° (east): body x (nose) points east = GPU +x; body z (down) = GPU −y.
    let pose = HelicopterPose::level([10.0, 20.0, -5.0], 90f64.to_radians());
    let m = gpu_from_body(pose.position_ned, pose.world_from_body);
    let origin = m.transform_point3(Vec3::ZERO);
    assert!(
        origin.abs_diff_eq(Vec3::new(20.0, 5.0, -10.0), 1e-5),
        "{origin}"
    );
    let nose = m.transform_vector3(Vec3::X);
    assert!(nose.abs_diff_eq(Vec3::X, 1e-6), "{nose}");
    let down = m.transform_vector3(Vec3::Z);
    assert!(down.abs_diff_eq(-Vec3::Y, 1e-6), "{down}");
    assert!(close(
        heading_rad(pose.world_from_body),
        90f64.to_radians(),
        1e-12
    ));
}

#[test]
fn cockpit_camera_projects_known_points() {
    let (w, h) = (640u32, 480u32);
    let aspect = f64::from(w) / f64::from(h);
    let scene = scenes::hover_remask(CameraKind::Cockpit);
    let cam = Camera::for_scene(&scene, aspect);
    let cg = DVec3::from_array(scene.helicopter.position_ned);
    let eye = cg + DVec3::from_array(PILOT_EYE_BODY_M); // level, heading north
    assert!(cam.eye_ned.abs_diff_eq(eye, 1e-9));
    // Straight ahead → image centre.
    let [x, y] = cam
        .project_ned(eye + DVec3::new(1000.0, 0.0, 0.0), w, h)
        .unwrap();
    assert!(close(x, 320.0, 1e-6) && close(y, 240.0, 1e-6), "({x}, {y})");
    // 10° up → above the centre by tan(10°)/tan(fov/2) of the half height.
    let t = (FOV_Y_COCKPIT_DEG.to_radians() * 0.5).tan();
    let up = 1000.0 * 10f64.to_radians().tan();
    let [x, y] = cam
        .project_ned(eye + DVec3::new(1000.0, 0.0, -up), w, h)
        .unwrap();
    let want_y = 240.0 - 10f64.to_radians().tan() / t * 240.0;
    assert!(
        close(x, 320.0, 1e-6) && close(y, want_y, 1e-6),
        "({x}, {y}) want y {want_y}"
    );
    // 100 m to the right (east) at 1000 m → right of centre by 0.1/(aspect·t) of the half width.
    let [x, y] = cam
        .project_ned(eye + DVec3::new(1000.0, 100.0, 0.0), w, h)
        .unwrap();
    let want_x = 320.0 + 0.1 / (aspect * t) * 320.0;
    assert!(
        close(x, want_x, 1e-6) && close(y, 240.0, 1e-6),
        "({x}, {y}) want x {want_x}"
    );
    // Behind the eye → not on screen.
    assert!(
        cam.project_ned(eye - DVec3::new(50.0, 0.0, 0.0), w, h)
            .is_none()
    );
}

#[test]
fn chase_camera_sits_behind_and_above_and_aims_at_the_aircraft() {
    for heading_deg in [0.0f64, 90.0, 225.0] {
        let mut scene = scenes::hover_remask(CameraKind::Chase);
        scene.helicopter = HelicopterPose::level([5.0, -7.0, -20.0], heading_deg.to_radians());
        let cam = Camera::for_scene(&scene, 4.0 / 3.0);
        let cg = DVec3::from_array(scene.helicopter.position_ned);
        let psi = heading_deg.to_radians();
        let want =
            cg - DVec3::new(psi.cos(), psi.sin(), 0.0) * CHASE_BACK_M - DVec3::Z * CHASE_UP_M;
        assert!(
            cam.eye_ned.abs_diff_eq(want, 1e-9),
            "heading {heading_deg}: {}",
            cam.eye_ned
        );
        let [x, y] = cam
            .project_ned(cg - DVec3::Z * AIM_ABOVE_CG_M, 400, 300)
            .unwrap();
        assert!(close(x, 200.0, 1e-6) && close(y, 150.0, 1e-6), "({x}, {y})");
        // The nose (body +x) lies farther from the camera than the CG (we look at its back).
        let nose = cg + DVec3::new(psi.cos(), psi.sin(), 0.0) * 5.0;
        assert!(nose.distance(cam.eye_ned) > cg.distance(cam.eye_ned));
    }
}

#[test]
fn ground_camera_stands_where_the_course_says() {
    let scene = scenes::accel_decel_ground();
    let cam = Camera::for_scene(&scene, 1.5);
    let want = scene.course.as_ref().unwrap().observer_ned_m.unwrap();
    assert!(cam.eye_ned.abs_diff_eq(DVec3::from_array(want), 1e-12));
    assert!(cam.eye_ned.z < 0.0, "observer eye is above the ground");
    let cg = DVec3::from_array(scene.helicopter.position_ned);
    let [x, y] = cam
        .project_ned(cg - DVec3::Z * AIM_ABOVE_CG_M, 300, 200)
        .unwrap();
    assert!(close(x, 150.0, 1e-6) && close(y, 100.0, 1e-6));
}

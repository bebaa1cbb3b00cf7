//! Cameras: chase, cockpit (pilot eye, body-fixed) and ground observer, giving `clip_from_world`.
//!
//! Projection: right-handed, infinite far plane, reverse-Z (depth 1 at the near plane, 0 at
//! infinity; the depth test is `Greater`), which keeps f32 depth precise from 5 cm to the horizon.

use crate::render::airframe_mesh::PILOT_EYE_BODY_M;
use crate::render::frames::{GPU_FROM_NED, heading_rad, ned_from_body_rotation};
use crate::render::scene::{CameraKind, SceneSnapshot};
use glam::{DMat4, DVec3, DVec4, Mat4, Vec3};

/// Chase camera: distance behind the CG along the heading (m).
pub const CHASE_BACK_M: f64 = 26.0;
/// Chase camera: height above the CG (m).
pub const CHASE_UP_M: f64 = 7.0;
/// Chase and ground cameras aim this far above the CG (m) (roughly the cabin roof).
pub const AIM_ABOVE_CG_M: f64 = 1.0;
/// Lowest eye height above the ground (m) for the chase camera.
pub const MIN_EYE_HEIGHT_M: f64 = 1.5;
/// Ground observer when the course names none (NED, m).
pub const DEFAULT_OBSERVER_NED_M: [f64; 3] = [-45.0, 40.0, -1.7];
/// Vertical fields of view (deg).
pub const FOV_Y_CHASE_DEG: f64 = 55.0;
/// Cockpit vertical field of view (deg).
pub const FOV_Y_COCKPIT_DEG: f64 = 70.0;
/// Ground observer vertical field of view (deg).
pub const FOV_Y_GROUND_DEG: f64 = 40.0;

/// A camera ready to draw with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position (NED, m).
    pub eye_ned: DVec3,
    /// Clip from GPU world (f64; cast with `as_mat4` for the GPU).
    pub clip_from_world: DMat4,
    /// Vertical field of view (rad).
    pub fov_y_rad: f64,
    /// Near plane (m).
    pub near_m: f64,
}

impl Camera {
    /// A camera at `eye_ned` looking along `forward_ned` with `up_ned` as the screen up.
    pub fn look_to_ned(
        eye_ned: DVec3,
        forward_ned: DVec3,
        up_ned: DVec3,
        fov_y_rad: f64,
        aspect: f64,
        near_m: f64,
    ) -> Camera {
        let view = glam::dcamera::rh::view::look_to_mat4(
            GPU_FROM_NED * eye_ned,
            (GPU_FROM_NED * forward_ned).normalize(),
            (GPU_FROM_NED * up_ned).normalize(),
        );
        // wgpu NDC: y up, depth 0..1 (the "directx" convention).
        let proj = glam::dcamera::rh::proj::directx::perspective_infinite_reverse(
            fov_y_rad, aspect, near_m,
        );
        Camera {
            eye_ned,
            clip_from_world: proj * view,
            fov_y_rad,
            near_m,
        }
    }

    /// The camera a scene asks for, for an image of `aspect` = width / height.
    pub fn for_scene(scene: &SceneSnapshot, aspect: f64) -> Camera {
        let pose = &scene.helicopter;
        let cg = DVec3::from_array(pose.position_ned);
        let up = -DVec3::Z;
        match scene.camera {
            CameraKind::Chase => {
                let psi = heading_rad(pose.world_from_body);
                let back = DVec3::new(psi.cos(), psi.sin(), 0.0) * CHASE_BACK_M;
                let mut eye = cg - back + up * CHASE_UP_M;
                eye.z = eye.z.min(-MIN_EYE_HEIGHT_M);
                let target = cg + up * AIM_ABOVE_CG_M;
                Camera::look_to_ned(
                    eye,
                    target - eye,
                    up,
                    FOV_Y_CHASE_DEG.to_radians(),
                    aspect,
                    0.25,
                )
            }
            CameraKind::Cockpit => {
                let r = ned_from_body_rotation(pose.world_from_body);
                let eye = cg + r * DVec3::from_array(PILOT_EYE_BODY_M);
                Camera::look_to_ned(
                    eye,
                    r * DVec3::X,
                    r * -DVec3::Z,
                    FOV_Y_COCKPIT_DEG.to_radians(),
                    aspect,
                    0.05,
                )
            }
            CameraKind::Ground => {
                let eye = DVec3::from_array(
                    scene
                        .course
                        .as_ref()
                        .and_then(|c| c.observer_ned_m)
                        .unwrap_or(DEFAULT_OBSERVER_NED_M),
                );
                let mut forward = cg + up * AIM_ABOVE_CG_M - eye;
                if forward.length_squared() < 1e-6 {
                    forward = DVec3::X;
                }
                Camera::look_to_ned(
                    eye,
                    forward,
                    up,
                    FOV_Y_GROUND_DEG.to_radians(),
                    aspect,
                    0.25,
                )
            }
        }
    }

    /// `clip_from_world` for the GPU.
    pub fn clip_from_world_f32(&self) -> Mat4 {
        self.clip_from_world.as_mat4()
    }

    /// Eye in the GPU world frame.
    pub fn eye_world(&self) -> Vec3 {
        (GPU_FROM_NED * self.eye_ned).as_vec3()
    }

    /// Pixel (x right, y down, origin at the top-left corner of the image; pixel centres at
    /// +0.5) where a NED point lands, or `None` if it is behind the eye.
    pub fn project_ned(&self, p_ned: DVec3, width: u32, height: u32) -> Option<[f64; 2]> {
        let clip = self.clip_from_world * DVec4::from((GPU_FROM_NED * p_ned, 1.0));
        if clip.w <= 0.0 {
            return None;
        }
        let ndc_x = clip.x / clip.w;
        let ndc_y = clip.y / clip.w;
        Some([
            (ndc_x + 1.0) * 0.5 * f64::from(width),
            (1.0 - ndc_y) * 0.5 * f64::from(height),
        ])
    }
}

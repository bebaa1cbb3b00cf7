//! The one NED → GPU-world conversion, and pose matrices built on it.
//!
//! GPU world frame (right-handed, y up, what the shaders see): x = east, y = up, z = south.
//! So `gpu = (ned.y, −ned.z, −ned.x)`. Every other module goes through [`GPU_FROM_NED`]:
//! world-space meshes are built in NED and drawn with [`gpu_from_ned_mat4`] as their model
//! matrix, airframe meshes are built in body axes and drawn with [`gpu_from_body`].
//! The shaders get the same matrix in their uniforms (never a hand-written swizzle).

use glam::{DMat3, DMat4, DQuat, DVec3, Mat4, Vec3};

/// Rotation taking NED vectors to GPU-world vectors (columns = images of N, E, D).
pub const GPU_FROM_NED: DMat3 = DMat3::from_cols(
    DVec3::new(0.0, 0.0, -1.0), // north → −z (GPU)
    DVec3::new(1.0, 0.0, 0.0),  // east  → +x
    DVec3::new(0.0, -1.0, 0.0), // down  → −y
);

/// A NED point or vector (m) in the GPU world frame.
pub fn gpu_from_ned(v_ned: DVec3) -> Vec3 {
    (GPU_FROM_NED * v_ned).as_vec3()
}

/// [`GPU_FROM_NED`] as a 4×4 model matrix (f32) for meshes built in NED.
pub fn gpu_from_ned_mat4() -> Mat4 {
    DMat4::from_mat3(GPU_FROM_NED).as_mat4()
}

/// The (normalised) rotation body → NED from a (w, x, y, z) quaternion.
pub fn ned_from_body_rotation(world_from_body: [f64; 4]) -> DQuat {
    let [w, x, y, z] = world_from_body;
    let q = DQuat::from_xyzw(x, y, z, w);
    if q.length_squared() > 0.0 {
        q.normalize()
    } else {
        DQuat::IDENTITY
    }
}

/// Model matrix taking body-axes points (m, from the CG) to the GPU world frame.
pub fn gpu_from_body(position_ned: [f64; 3], world_from_body: [f64; 4]) -> Mat4 {
    let ned_from_body = DMat4::from_rotation_translation(
        ned_from_body_rotation(world_from_body),
        DVec3::from_array(position_ned),
    );
    (DMat4::from_mat3(GPU_FROM_NED) * ned_from_body).as_mat4()
}

/// Heading (rad, clockwise from north) of the body x axis projected on the ground.
pub fn heading_rad(world_from_body: [f64; 4]) -> f64 {
    let x_ned = ned_from_body_rotation(world_from_body) * DVec3::X;
    x_ned.y.atan2(x_ned.x)
}

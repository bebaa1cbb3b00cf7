//! Per-frame rotor geometry in body axes: the coned, flapped main-rotor disc and blades, and the tail-rotor disc.
//!
//! Blade tip path from the flap equation (see [`RotorState`] for the signs):
//! `β(ψ) = β0 + β1c·cos ψ + β1s·sin ψ`, ψ from the tail, anticlockwise seen from above.

use crate::render::airframe_mesh::{
    HUB_BODY_M, MAIN_ROTOR_RADIUS_M, SHAFT_TILT_FORWARD_RAD, TAIL_HUB_BODY_M, TAIL_ROTOR_CANT_RAD,
    TAIL_ROTOR_RADIUS_M,
};
use crate::render::mesh::{MeshBuilder, srgb};
use crate::render::scene::RotorState;
use glam::{DMat3, DVec3};
use std::f64::consts::TAU;

/// Number of main-rotor blades.
pub const BLADE_COUNT: u32 = 4;
const AZIMUTH_SEGMENTS: u32 = 48;

/// Hub-frame axes in body axes: the shaft tilted forward by 3° (x_hub forward and slightly down).
fn body_from_hub() -> DMat3 {
    DMat3::from_rotation_y(-SHAFT_TILT_FORWARD_RAD)
}

/// Flap angle (rad, + up) at azimuth `psi` (rad).
pub fn flap_rad(rotor: &RotorState, psi: f64) -> f64 {
    rotor.beta0_rad + rotor.beta1c_rad * psi.cos() + rotor.beta1s_rad * psi.sin()
}

/// Body-axes point (m) at radius `r` (m) along a blade at azimuth `psi`, flapped by β(ψ).
pub fn blade_point_body(rotor: &RotorState, psi: f64, r: f64) -> DVec3 {
    let beta = flap_rad(rotor, psi);
    let in_plane = DVec3::new(-psi.cos(), psi.sin(), 0.0) * (r * beta.cos());
    let hub = in_plane + DVec3::new(0.0, 0.0, -r * beta.sin());
    DVec3::from_array(HUB_BODY_M) + body_from_hub() * hub
}

/// Translucent discs: main-rotor tip-path cone (tip band darker) and the tail-rotor disc.
pub fn rotor_discs(rotor: &RotorState, out: &mut MeshBuilder) {
    let disc = srgb(0.12, 0.12, 0.12, 0.20);
    let tip = srgb(0.10, 0.10, 0.10, 0.45);
    let rings = [0.12, 0.45, 0.75, 0.955, 1.0].map(|f| f * MAIN_ROTOR_RADIUS_M);
    for i in 0..AZIMUTH_SEGMENTS {
        let p0 = TAU * f64::from(i) / f64::from(AZIMUTH_SEGMENTS);
        let p1 = TAU * f64::from(i + 1) / f64::from(AZIMUTH_SEGMENTS);
        for (k, pair) in rings.windows(2).enumerate() {
            let color = if k == rings.len() - 2 { tip } else { disc };
            let (r0, r1) = (pair[0], pair[1]);
            out.quad(
                blade_point_body(rotor, p0, r0),
                blade_point_body(rotor, p1, r0),
                blade_point_body(rotor, p1, r1),
                blade_point_body(rotor, p0, r1),
                color,
            );
        }
    }
    // Tail rotor: disc normal (thrust) to the right, canted 20° upward.
    let c = DVec3::from_array(TAIL_HUB_BODY_M);
    let u = DVec3::X;
    let v = DVec3::new(0.0, TAIL_ROTOR_CANT_RAD.sin(), TAIL_ROTOR_CANT_RAD.cos());
    let tr = srgb(0.12, 0.12, 0.12, 0.30);
    for i in 0..24 {
        let a0 = TAU * f64::from(i) / 24.0;
        let a1 = TAU * f64::from(i + 1) / 24.0;
        let p = |a: f64| c + (u * a.cos() + v * a.sin()) * TAIL_ROTOR_RADIUS_M;
        out.tri(c, p(a0), p(a1), tr);
    }
}

/// Opaque blades at their current azimuths (blade k at `azimuth_rad + k·2π/4`), each flapped.
pub fn blades(rotor: &RotorState, out: &mut MeshBuilder) {
    let color = srgb(0.08, 0.08, 0.08, 1.0);
    let half_chord = 0.5 * 0.527;
    for k in 0..BLADE_COUNT {
        let psi = rotor.azimuth_rad + TAU * f64::from(k) / f64::from(BLADE_COUNT);
        // Chordwise direction: the leading edge points along the rotation (anticlockwise from above).
        let lead = body_from_hub() * DVec3::new(psi.sin(), psi.cos(), 0.0);
        let root = blade_point_body(rotor, psi, 0.45);
        let tip = blade_point_body(rotor, psi, MAIN_ROTOR_RADIUS_M);
        let t = body_from_hub() * DVec3::new(0.0, 0.0, 0.03);
        let c = lead * half_chord;
        out.quad(root - c - t, tip - c - t, tip + c - t, root + c - t, color);
        out.quad(root - c + t, tip - c + t, tip + c + t, root + c + t, color);
        out.quad(root + c - t, tip + c - t, tip + c + t, root + c + t, color);
        out.quad(root - c - t, tip - c - t, tip - c + t, root - c + t, color);
    }
}

//! Low-poly UH-60A airframe and cockpit-frame meshes, in body axes (m from the CG; x fwd, y right, z down).
//!
//! The dimensions here are drawing dimensions, not flight-model parameters. Stations are
//! converted with [`body_from_station`] from the CG at STA 360.4, WL 247.2 (inches).

use crate::render::mesh::{MeshBuilder, Section, srgb};
use glam::DVec3;

/// Overall fuselage length (m), nose to tail.
pub const FUSELAGE_LENGTH_M: f64 = 15.43;
/// Main-rotor radius (m).
pub const MAIN_ROTOR_RADIUS_M: f64 = 8.18;
/// Tail-rotor radius (m).
pub const TAIL_ROTOR_RADIUS_M: f64 = 1.68;
/// Main-rotor hub (body axes, m): 0.49 m forward of and 1.72 m above the CG.
pub const HUB_BODY_M: [f64; 3] = [0.49, 0.0, -1.72];
/// Forward tilt of the main-rotor shaft (rad): 3°.
pub const SHAFT_TILT_FORWARD_RAD: f64 = 3.0 * std::f64::consts::PI / 180.0;
/// Tail-rotor hub (body axes, m): 9.44 m aft, 1.97 m above, on the right of the pylon.
pub const TAIL_HUB_BODY_M: [f64; 3] = [-9.44, 0.42, -1.97];
/// Tail-rotor cant (rad): 20°, the thrust tilted upward.
pub const TAIL_ROTOR_CANT_RAD: f64 = 20.0 * std::f64::consts::PI / 180.0;
/// Stabilator aerodynamic centre (body axes, m).
pub const STABILATOR_BODY_M: [f64; 3] = [-8.64, 0.0, 0.08];
/// Stabilator span and chord (m): 4.38 × 0.955 = 4.18 m².
pub const STABILATOR_SPAN_CHORD_M: [f64; 2] = [4.38, 0.955];
/// Fin aerodynamic centre (body axes, m).
pub const FIN_BODY_M: [f64; 3] = [-8.50, 0.0, -0.66];
/// Static ground line (WL 184.8): wheel bottoms are this far below the CG (m).
pub const WHEEL_BOTTOM_BELOW_CG_M: f64 = (247.2 - 184.8) * 0.0254;
/// Pilot's eye, right seat (body axes, m). About STA 208, BL +22, WL 265.
pub const PILOT_EYE_BODY_M: [f64; 3] = [3.85, 0.55, -0.45];

/// Body-axes point (m) of an airframe station (STA + aft, BL + right, WL + up; inches).
pub fn body_from_station(sta_in: f64, bl_in: f64, wl_in: f64) -> DVec3 {
    DVec3::new(
        (360.4 - sta_in) * 0.0254,
        bl_in * 0.0254,
        (247.2 - wl_in) * 0.0254,
    )
}

fn olive() -> [f32; 4] {
    srgb(0.29, 0.32, 0.22, 1.0)
}

fn glass() -> [f32; 4] {
    srgb(0.08, 0.11, 0.14, 1.0)
}

fn dark() -> [f32; 4] {
    srgb(0.10, 0.10, 0.10, 1.0)
}

/// The external airframe: fuselage, windows, upper deck, engines, mast, tail pylon with fin,
/// stabilator and landing gear (rotors are in `rotor_mesh`).
pub fn airframe() -> MeshBuilder {
    let mut m = MeshBuilder::new();
    let s = |x, half_width, z_top, z_bottom| Section {
        x,
        half_width,
        z_top,
        z_bottom,
    };
    let fuselage = [
        s(5.55, 0.12, 0.35, 0.70),
        s(5.25, 0.55, 0.05, 1.00),
        s(4.70, 0.90, -0.35, 1.10),
        s(4.00, 1.05, -0.82, 1.13),
        s(3.20, 1.15, -0.90, 1.13),
        s(0.50, 1.18, -0.92, 1.13),
        s(-2.10, 1.15, -0.92, 1.05),
        s(-3.20, 0.80, -0.90, 0.55),
        s(-5.50, 0.42, -0.80, -0.05),
        s(-8.20, 0.28, -0.72, -0.30),
        s(-8.80, 0.25, -0.72, -0.35),
    ];
    m.loft(&fuselage, 12, |x, z, y| {
        let windscreen = x > 3.9 && x < 5.4 && z < 0.45;
        let chin = x > 4.5 && x < 5.3 && z > 0.45 && y.abs() > 0.2;
        let cabin_window = (0.8..2.6).contains(&x) && (-0.7..-0.05).contains(&z);
        let cockpit_door = (3.3..3.9).contains(&x) && (-0.75..0.1).contains(&z);
        if windscreen || chin || cabin_window || cockpit_door {
            glass()
        } else {
            olive()
        }
    });
    let deck = [
        s(2.3, 0.30, -1.00, -0.88),
        s(1.6, 0.78, -1.40, -0.88),
        s(-1.5, 0.85, -1.44, -0.88),
        s(-3.0, 0.50, -1.22, -0.85),
        s(-4.2, 0.20, -0.92, -0.78),
    ];
    m.loft(&deck, 10, |_, _, _| olive());
    for y in [-0.80, 0.80] {
        m.cylinder(
            DVec3::new(0.4, y, -1.12),
            DVec3::new(-2.3, y, -1.12),
            0.32,
            10,
            olive(),
        );
        m.cylinder(
            DVec3::new(0.45, y, -1.12),
            DVec3::new(0.42, y, -1.12),
            0.24,
            10,
            dark(),
        );
    }
    // Mast and hub along the tilted shaft.
    let hub = DVec3::from_array(HUB_BODY_M);
    let shaft_up = DVec3::new(
        SHAFT_TILT_FORWARD_RAD.sin(),
        0.0,
        -SHAFT_TILT_FORWARD_RAD.cos(),
    );
    m.cylinder(hub - shaft_up * 0.35, hub, 0.17, 10, dark());
    m.cylinder(
        hub - shaft_up * 0.08,
        hub + shaft_up * 0.12,
        0.45,
        12,
        dark(),
    );

    // Tail pylon with the vertical fin, raked aft.
    let pylon = [
        (-7.7, -0.62),
        (-9.15, -2.55),
        (-9.95, -2.55),
        (-9.65, -0.40),
    ];
    prism_xz(&mut m, &pylon, 0.16, olive());
    // Tail-rotor gearbox fairing on the right of the pylon.
    let th = DVec3::from_array(TAIL_HUB_BODY_M);
    m.cylinder(DVec3::new(th.x, 0.1, th.z), th, 0.14, 8, dark());

    // Stabilator and its root fitting.
    let st = DVec3::from_array(STABILATOR_BODY_M);
    let [span, chord] = STABILATOR_SPAN_CHORD_M;
    m.oriented_box(
        st,
        DVec3::X * 0.5 * chord,
        DVec3::Y * 0.5 * span,
        DVec3::Z * 0.04,
        olive(),
    );
    m.aabb(
        st + DVec3::new(-0.2, -0.08, -0.45),
        st + DVec3::new(0.2, 0.08, 0.0),
        olive(),
    );

    // Landing gear: main wheels STA 294.2 BL ±55.8, tail wheel STA 641.3, ground line WL 184.8.
    let bottom = WHEEL_BOTTOM_BELOW_CG_M;
    for bl in [-55.8, 55.8] {
        let w = body_from_station(294.2, bl, 184.8) - DVec3::Z * 0.33;
        let half = DVec3::Y * 0.11;
        m.cylinder(w - half, w + half, 0.33, 12, dark());
        let side = w.y.signum();
        m.cylinder(DVec3::new(w.x + 0.1, side * 1.0, 0.85), w, 0.07, 6, olive());
        m.cylinder(DVec3::new(w.x + 0.9, side * 1.0, 0.95), w, 0.06, 6, olive());
    }
    let tw = body_from_station(641.3, 0.0, 184.8) - DVec3::Z * 0.2;
    m.cylinder(tw - DVec3::Y * 0.07, tw + DVec3::Y * 0.07, 0.2, 10, dark());
    m.cylinder(DVec3::new(tw.x + 0.4, 0.0, -0.10), tw, 0.07, 6, olive());
    debug_assert!((tw.z + 0.2 - bottom).abs() < 1e-9);
    m
}

/// Half the side of one instrument's square face (m).
pub const INSTRUMENT_HALF_M: f64 = 0.060;

/// Centre of instrument (column 0–2 left to right, row 0–1 top to bottom) on the plane its
/// gauge is drawn in, body axes (m): the "basic T" 0.78 m ahead of the pilot's eye, rows 23°
/// and 31° below the line of sight: the top row clears the glare shield's lip, the bottom row
/// ends at 33.8°, inside the cockpit camera's 35° half field of view.
pub fn instrument_face_centre(col: u32, row: u32) -> DVec3 {
    let eye = DVec3::from_array(PILOT_EYE_BODY_M);
    DVec3::new(
        eye.x + 0.7798,
        eye.y + 0.15 * (f64::from(col) - 1.0),
        eye.z + 0.33 + 0.133 * f64::from(row),
    )
}

/// The cockpit seen from the pilot's eye: glare shield, instrument panel and window posts.
pub fn cockpit_frame() -> MeshBuilder {
    let mut m = MeshBuilder::new();
    let panel = srgb(0.13, 0.14, 0.13, 1.0);
    let posts = srgb(0.16, 0.17, 0.14, 1.0);
    // Glare shield: top edge 0.22 m below and 0.8 m ahead of the eye (~15° down), so the
    // view over the nose stays open as in the UH-60.
    let eye = DVec3::from_array(PILOT_EYE_BODY_M);
    m.aabb(
        DVec3::new(eye.x + 0.8, -1.0, eye.z + 0.22),
        DVec3::new(eye.x + 1.0, 1.0, eye.z + 1.1),
        panel,
    );
    // A lip on the glare shield.
    m.aabb(
        DVec3::new(eye.x + 0.72, -1.0, eye.z + 0.2),
        DVec3::new(eye.x + 0.82, 1.0, eye.z + 0.24),
        srgb(0.05, 0.05, 0.05, 1.0),
    );
    // Instruments in front of the pilot (right seat): grey bezels around dark faces; the
    // renderer maps the live gauges onto the faces (`render::instruments`).
    let bezel = srgb(0.30, 0.31, 0.31, 1.0);
    let face = srgb(0.03, 0.04, 0.05, 1.0);
    for row in 0..2 {
        for col in 0..3 {
            let c = instrument_face_centre(col, row);
            let (b, f) = (INSTRUMENT_HALF_M + 0.006, INSTRUMENT_HALF_M);
            m.aabb(
                DVec3::new(c.x + 0.0102, c.y - b, c.z - b),
                DVec3::new(c.x + 0.0202, c.y + b, c.z + b),
                bezel,
            );
            m.aabb(
                DVec3::new(c.x + 0.0002, c.y - f, c.z - f),
                DVec3::new(c.x + 0.0102, c.y + f, c.z + f),
                face,
            );
        }
    }
    // Window posts: centre post, side posts, roof bow.
    let post = |m: &mut MeshBuilder, a: DVec3, b: DVec3| m.cylinder(a, b, 0.025, 6, posts);
    let (x0, z0) = (eye.x + 0.85, eye.z + 0.22);
    let top = |y: f64| DVec3::new(eye.x + 0.55, y, eye.z - 0.6);
    post(&mut m, DVec3::new(x0, 0.0, z0), top(0.0));
    for y in [-1.05, 1.05] {
        post(&mut m, DVec3::new(x0, y, z0), top(y * 1.02));
    }
    post(&mut m, top(-1.1), top(1.1));
    m
}

/// A convex polygon in the x-z plane, extruded ±`half_thickness` along y.
fn prism_xz(m: &mut MeshBuilder, poly: &[(f64, f64)], half_thickness: f64, color: [f32; 4]) {
    let p = |i: usize, y: f64| {
        let (x, z) = poly[i % poly.len()];
        DVec3::new(x, y, z)
    };
    let t = half_thickness;
    for i in 1..poly.len().saturating_sub(1) {
        m.tri(p(0, -t), p(i, -t), p(i + 1, -t), color);
        m.tri(p(0, t), p(i + 1, t), p(i, t), color);
    }
    for i in 0..poly.len() {
        m.quad(p(i, -t), p(i + 1, -t), p(i + 1, t), p(i, t), color);
    }
}

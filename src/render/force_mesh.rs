//! Force arrows per airframe component, in body axes, with a logarithmic length scale.
//!
//! Scale: `length_m = 2 m × log2(1 + |F| / 1 kN)`. So 1 kN draws 2 m, 7 kN 6 m, 73 kN
//! (hover thrust) 12.4 m: the tail-rotor and tail-surface forces stay visible next to the
//! main rotor. Arrows start at the point of application and point along the force.

use crate::render::mesh::{MeshBuilder, srgb};
use crate::render::scene::{Component, ForceArrow};
use glam::DVec3;

/// Arrow length per doubling of `1 + |F|/1 kN` (m).
pub const METRES_PER_DOUBLING: f64 = 2.0;
/// Reference force of the log scale (N).
pub const REFERENCE_FORCE_N: f64 = 1000.0;

/// Drawn length (m) of an arrow for a force of magnitude `force_n` (N).
pub fn arrow_length_m(force_n: f64) -> f64 {
    METRES_PER_DOUBLING * (1.0 + force_n.abs() / REFERENCE_FORCE_N).log2()
}

/// The linear colour of a component's arrow.
pub fn component_color(c: Component) -> [f32; 4] {
    match c {
        Component::MainRotor => srgb(1.0, 0.85, 0.0, 1.0),
        Component::TailRotor => srgb(1.0, 0.45, 0.0, 1.0),
        Component::Fuselage => srgb(0.95, 0.95, 0.95, 1.0),
        Component::Tailplane => srgb(0.0, 0.85, 0.95, 1.0),
        Component::Fin => srgb(0.95, 0.2, 0.85, 1.0),
        Component::Gear => srgb(0.95, 0.1, 0.1, 1.0),
    }
}

/// Append one arrow per force (forces below 1 N are skipped).
pub fn force_arrows(forces: &[ForceArrow], out: &mut MeshBuilder) {
    for f in forces {
        let force = DVec3::from_array(f.force_body_n);
        let magnitude = force.length();
        if magnitude < 1.0 || !magnitude.is_finite() {
            continue;
        }
        let from = DVec3::from_array(f.point_body_m);
        let to = from + force / magnitude * arrow_length_m(magnitude);
        out.arrow(from, to, 0.12, component_color(f.component));
    }
}

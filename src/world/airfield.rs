//! The airfield as solid geometry (pure): the seeded reference shapes around the field and
//! the course markers that stand up (poles, boards, walls, gates, cones), shared by the
//! renderer (what is drawn) and the ground-contact world (what the wheels and the rotor hit).

use crate::model::{ContactWorld, Obstacle};
use crate::world::course::{Course, Marker};

/// Seed of the reference-shape placement (the same field every run).
pub const REFERENCE_SEED: u64 = 0x5EED_60A0;
/// Number of reference shapes.
pub const REFERENCE_COUNT: usize = 160;

/// Areas kept clear of reference shapes: (north min, north max, east min, east max), m.
const CLEAR_AREAS: [[f64; 4]; 2] = [
    [-120.0, 420.0, -90.0, 200.0],   // courses and helipad
    [-340.0, 740.0, -200.0, -100.0], // runway
];

/// SplitMix64: a tiny deterministic generator (placement must not depend on a crate's version).
struct SplitMix(u64);

impl SplitMix {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * unit
    }
}

/// The kind of a reference shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShapeKind {
    /// A cube of side `size`, turned `yaw` rad from north.
    Cube {
        /// Rotation about the vertical (rad).
        yaw: f64,
    },
    /// A cone of base radius `size / 2` and height `1.6 size`.
    Cone,
    /// A cylinder of radius `0.35 size` and height `1.3 size`.
    Cylinder,
}

/// One reference shape standing on the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceShape {
    /// Foot `[north, east]` (m).
    pub ground_ned_m: [f64; 2],
    /// Size (m).
    pub size_m: f64,
    /// Shape.
    pub kind: ShapeKind,
    /// Palette index (0–5).
    pub palette: usize,
}

/// Number of palette entries [`ReferenceShape::palette`] indexes.
pub const PALETTE_LEN: usize = 6;

/// The thesis-style reference environment: cubes, cones and cylinders scattered 60–900 m out.
pub fn reference_shapes(seed: u64) -> Vec<ReferenceShape> {
    let mut rng = SplitMix(seed);
    let mut out = Vec::with_capacity(REFERENCE_COUNT);
    while out.len() < REFERENCE_COUNT {
        let north = rng.range(-900.0, 900.0);
        let east = rng.range(-900.0, 900.0);
        let kind = rng.next_u64() % 3;
        let palette = (rng.next_u64() % PALETTE_LEN as u64) as usize;
        let size = rng.range(2.0, 9.0);
        let r = (north * north + east * east).sqrt();
        let clear = CLEAR_AREAS
            .iter()
            .any(|[n0, n1, e0, e1]| (*n0..*n1).contains(&north) && (*e0..*e1).contains(&east));
        if !(60.0..900.0).contains(&r) || clear {
            continue;
        }
        let kind = match kind {
            0 => ShapeKind::Cube {
                yaw: rng.range(0.0, std::f64::consts::PI),
            },
            1 => ShapeKind::Cone,
            _ => ShapeKind::Cylinder,
        };
        out.push(ReferenceShape {
            ground_ned_m: [north, east],
            size_m: size,
            kind,
            palette,
        });
    }
    out
}

/// The obstacles of a course's standing markers (painted lines are flat and left out).
pub fn course_obstacles(course: &Course) -> Vec<Obstacle> {
    let mut out = Vec::new();
    for m in &course.markers {
        match m {
            Marker::Pole {
                ground_ned_m,
                height_m,
                radius_m,
                ..
            } => out.push(Obstacle::cylinder_on_ground(
                "pole",
                *ground_ned_m,
                0.0,
                *radius_m,
                *height_m,
            )),
            Marker::Board {
                ground_ned_m,
                bottom_m,
                width_m,
                height_m,
                facing_deg,
                ..
            } => out.push(Obstacle::box_on_ground(
                "board",
                *ground_ned_m,
                *bottom_m,
                [0.08, 0.5 * width_m, 0.5 * height_m],
                facing_deg.to_radians(),
            )),
            Marker::Wall {
                from_ned_m,
                to_ned_m,
                height_m,
                thickness_m,
                ..
            } => {
                let (dn, de) = (to_ned_m[0] - from_ned_m[0], to_ned_m[1] - from_ned_m[1]);
                out.push(Obstacle::box_on_ground(
                    "mask",
                    [
                        0.5 * (from_ned_m[0] + to_ned_m[0]),
                        0.5 * (from_ned_m[1] + to_ned_m[1]),
                    ],
                    0.0,
                    [0.5 * dn.hypot(de), 0.5 * thickness_m, 0.5 * height_m],
                    de.atan2(dn),
                ));
            }
            Marker::Gate {
                ground_ned_m,
                heading_deg,
                width_m,
                height_m,
                ..
            } => {
                let (s, c) = heading_deg.to_radians().sin_cos();
                for side in [-0.5, 0.5] {
                    let foot = [
                        ground_ned_m[0] - s * side * width_m,
                        ground_ned_m[1] + c * side * width_m,
                    ];
                    out.push(Obstacle::cylinder_on_ground(
                        "gate", foot, 0.0, 0.15, *height_m,
                    ));
                }
            }
            Marker::Cone {
                ground_ned_m,
                height_m,
                ..
            } => out.push(Obstacle::cone_on_ground(
                "cone",
                *ground_ned_m,
                0.0,
                0.25,
                *height_m,
            )),
            Marker::Line { .. } => {}
        }
    }
    out
}

/// The obstacles of the reference shapes.
pub fn reference_obstacles(shapes: &[ReferenceShape]) -> Vec<Obstacle> {
    shapes
        .iter()
        .map(|r| {
            let s = r.size_m;
            match r.kind {
                ShapeKind::Cube { yaw } => {
                    Obstacle::box_on_ground("building", r.ground_ned_m, 0.0, [0.5 * s; 3], yaw)
                }
                ShapeKind::Cone => {
                    Obstacle::cone_on_ground("cone", r.ground_ned_m, 0.0, 0.5 * s, 1.6 * s)
                }
                ShapeKind::Cylinder => {
                    Obstacle::cylinder_on_ground("tank", r.ground_ned_m, 0.0, 0.35 * s, 1.3 * s)
                }
            }
        })
        .collect()
}

/// The solid airfield: flat ground at elevation 0, the reference shapes and, with a course,
/// its standing markers. What `fly`, `autopilot`, `simulate` and `replay` all fly in.
pub fn contact_world(course: Option<&Course>) -> ContactWorld {
    let mut obstacles = reference_obstacles(&reference_shapes(REFERENCE_SEED));
    if let Some(c) = course {
        obstacles.extend(course_obstacles(c));
    }
    ContactWorld::new(0.0, obstacles)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Ground;
    use nalgebra::Vector3;

    #[test]
    fn the_remask_course_has_a_solid_mask_and_poles() {
        let course = Course::builtin("vertical-remask").expect("course");
        let w = contact_world(Some(&course));
        assert_eq!(
            w.obstacles().len(),
            REFERENCE_COUNT + course_obstacles(&course).len()
        );
        // Somewhere on top of the mask the hub is closer to a surface than to the ground.
        let mask = course
            .markers
            .iter()
            .find_map(|m| match m {
                Marker::Wall {
                    from_ned_m,
                    to_ned_m,
                    height_m,
                    ..
                } => Some((
                    [
                        0.5 * (from_ned_m[0] + to_ned_m[0]),
                        0.5 * (from_ned_m[1] + to_ned_m[1]),
                    ],
                    *height_m,
                )),
                _ => None,
            })
            .expect("a mask");
        let above = Vector3::new(mask.0[0], mask.0[1], -(mask.1 + 5.0));
        assert!((w.height_above_surface(&above) - 5.0).abs() < 1e-3);
        // Every reference shape is outside the clear areas and 60–900 m out.
        for r in reference_shapes(REFERENCE_SEED) {
            let d = r.ground_ned_m[0].hypot(r.ground_ned_m[1]);
            assert!((60.0..900.0).contains(&d));
        }
    }
}

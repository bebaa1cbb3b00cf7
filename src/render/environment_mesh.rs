//! Static world geometry in NED: the seeded reference shapes around the field and the course markers.

use crate::render::mesh::{MeshBuilder, srgb};
use crate::world::airfield::ShapeKind;
use crate::world::course::{Course, Marker, MarkerColor};
use glam::DVec3;

pub use crate::world::airfield::{REFERENCE_COUNT, REFERENCE_SEED};

/// Linear colour of a course marker colour.
pub fn marker_color(c: MarkerColor) -> [f32; 4] {
    match c {
        MarkerColor::White => srgb(0.92, 0.92, 0.90, 1.0),
        MarkerColor::Red => srgb(0.85, 0.08, 0.06, 1.0),
        MarkerColor::Orange => srgb(1.0, 0.42, 0.0, 1.0),
        MarkerColor::Yellow => srgb(0.98, 0.85, 0.05, 1.0),
        MarkerColor::Green => srgb(0.1, 0.75, 0.15, 1.0),
        MarkerColor::Blue => srgb(0.1, 0.3, 0.9, 1.0),
        MarkerColor::Black => srgb(0.03, 0.03, 0.03, 1.0),
        MarkerColor::Tree => srgb(0.10, 0.22, 0.08, 1.0),
    }
}

/// The thesis-style reference environment ([`crate::world::airfield::reference_shapes`]) as meshes.
pub fn reference_shapes(seed: u64, out: &mut MeshBuilder) {
    let palette = [
        srgb(0.55, 0.22, 0.15, 1.0),
        srgb(0.60, 0.58, 0.52, 1.0),
        srgb(0.75, 0.70, 0.55, 1.0),
        srgb(0.30, 0.38, 0.50, 1.0),
        srgb(0.85, 0.85, 0.82, 1.0),
        srgb(0.14, 0.28, 0.10, 1.0),
    ];
    for r in crate::world::airfield::reference_shapes(seed) {
        let color = palette[r.palette % palette.len()];
        let size = r.size_m;
        let base = DVec3::new(r.ground_ned_m[0], r.ground_ned_m[1], 0.0);
        match r.kind {
            ShapeKind::Cube { yaw } => {
                let (s, c) = yaw.sin_cos();
                out.oriented_box(
                    base - DVec3::Z * size * 0.5,
                    DVec3::new(c, s, 0.0) * size * 0.5,
                    DVec3::new(-s, c, 0.0) * size * 0.5,
                    DVec3::Z * size * 0.5,
                    color,
                );
            }
            ShapeKind::Cone => out.cone(base, base - DVec3::Z * size * 1.6, size * 0.5, 12, color),
            ShapeKind::Cylinder => {
                out.cylinder(base, base - DVec3::Z * size * 1.3, size * 0.35, 12, color)
            }
        }
    }
}

fn ground(p: [f64; 2]) -> DVec3 {
    DVec3::new(p[0], p[1], 0.0)
}

fn contrast(c: MarkerColor) -> [f32; 4] {
    match c {
        MarkerColor::White | MarkerColor::Yellow => marker_color(MarkerColor::Red),
        _ => marker_color(MarkerColor::White),
    }
}

/// Append every marker of `course`.
pub fn course_markers(course: &Course, out: &mut MeshBuilder) {
    for m in &course.markers {
        marker(m, out);
    }
}

fn marker(m: &Marker, out: &mut MeshBuilder) {
    let up = -DVec3::Z;
    match m {
        Marker::Pole {
            ground_ned_m,
            height_m,
            radius_m,
            color,
            bands_m,
        } => {
            let b = ground(*ground_ned_m);
            out.cylinder(b, b + up * *height_m, *radius_m, 10, marker_color(*color));
            for h in bands_m {
                let c = b + up * *h;
                out.cylinder(
                    c - up * 0.25,
                    c + up * 0.25,
                    radius_m * 1.3,
                    10,
                    contrast(*color),
                );
            }
        }
        Marker::Board {
            ground_ned_m,
            bottom_m,
            width_m,
            height_m,
            facing_deg,
            color,
            target_color,
            target_size_m,
        } => {
            let (s, c) = facing_deg.to_radians().sin_cos();
            let normal = DVec3::new(c, s, 0.0);
            let across = DVec3::new(-s, c, 0.0);
            let b = ground(*ground_ned_m);
            let centre = b + up * (bottom_m + 0.5 * height_m);
            let half_t = 0.08;
            out.oriented_box(
                centre,
                normal * half_t,
                across * 0.5 * width_m,
                up * 0.5 * height_m,
                marker_color(*color),
            );
            for side in [-0.4, 0.4] {
                let leg = b + across * (side * width_m);
                out.cylinder(
                    leg - normal * 0.2,
                    leg - normal * 0.2 + up * (bottom_m + 0.2 * height_m),
                    0.08,
                    6,
                    marker_color(MarkerColor::Black),
                );
            }
            if let (Some(tc), Some(size)) = (target_color, target_size_m) {
                out.oriented_box(
                    centre + normal * (half_t + 0.01),
                    normal * 0.01,
                    across * 0.5 * size,
                    up * 0.5 * size,
                    marker_color(*tc),
                );
            }
        }
        Marker::Line {
            from_ned_m,
            to_ned_m,
            width_m,
            color,
        } => {
            let (a, b) = (ground(*from_ned_m), ground(*to_ned_m));
            let along = b - a;
            let across = up.cross(along).normalize_or_zero() * 0.5 * width_m;
            // 2 cm thick, raised 2 cm: no z-fighting with the ground.
            out.oriented_box(
                0.5 * (a + b) + up * 0.03,
                0.5 * along,
                across,
                up * 0.01,
                marker_color(*color),
            );
        }
        Marker::Wall {
            from_ned_m,
            to_ned_m,
            height_m,
            thickness_m,
            color,
        } => {
            let (a, b) = (ground(*from_ned_m), ground(*to_ned_m));
            let along = b - a;
            let across = up.cross(along).normalize_or_zero() * 0.5 * thickness_m;
            let body = (height_m - 2.5).max(0.5 * height_m);
            out.oriented_box(
                0.5 * (a + b) + up * 0.5 * body,
                0.5 * along,
                across,
                up * 0.5 * body,
                marker_color(*color),
            );
            // A row of tree crowns so it reads as a tree line; tops at exactly `height_m`.
            let n = (along.length() / 4.0).ceil().max(1.0) as u32;
            let darker = {
                let c = marker_color(*color);
                [c[0] * 0.8, c[1] * 0.8, c[2] * 0.8, c[3]]
            };
            for i in 0..n {
                let t = (f64::from(i) + 0.5) / f64::from(n);
                let p = a + along * t;
                let crown = if i % 2 == 0 { 1.0 } else { 0.8 };
                let top = p + up * (height_m - (1.0 - crown) * 2.0);
                out.cone(
                    p + up * (body - 1.0),
                    top,
                    thickness_m.max(2.0) * 0.7,
                    8,
                    darker,
                );
            }
        }
        Marker::Gate {
            ground_ned_m,
            heading_deg,
            width_m,
            height_m,
            color,
        } => {
            let (s, c) = heading_deg.to_radians().sin_cos();
            let across = DVec3::new(-s, c, 0.0);
            let centre = ground(*ground_ned_m);
            let col = marker_color(*color);
            for side in [-0.5, 0.5] {
                let foot = centre + across * (side * width_m);
                out.cylinder(foot, foot + up * *height_m, 0.2, 10, col);
            }
            let top = centre + up * (height_m - 0.3);
            out.oriented_box(
                top,
                DVec3::new(c, s, 0.0) * 0.15,
                across * 0.5 * width_m,
                up * 0.3,
                contrast(*color),
            );
            out.oriented_box(
                centre + up * 0.03,
                DVec3::new(c, s, 0.0) * 0.25,
                across * 0.5 * width_m,
                up * 0.01,
                col,
            );
        }
        Marker::Cone {
            ground_ned_m,
            height_m,
            color,
        } => {
            let b = ground(*ground_ned_m);
            out.cone(
                b,
                b + up * *height_m,
                0.3 * height_m,
                12,
                marker_color(*color),
            );
            let band = b + up * (0.55 * height_m);
            out.frustum(
                band - up * 0.06 * height_m,
                band + up * 0.06 * height_m,
                0.3 * 0.51 * height_m,
                0.3 * 0.39 * height_m,
                12,
                contrast(*color),
            );
        }
    }
}

//! Vertex type and a flat-shaded triangle-mesh builder with simple primitives (box, cylinder, cone, loft).
//!
//! The builder is frame-agnostic: callers build in NED (world meshes) or body axes
//! (airframe meshes), both z-down, and pick the model matrix at draw time.

use bytemuck::{Pod, Zeroable};
use glam::DVec3;

/// One mesh vertex: position and face normal in the mesh's frame, linear RGBA colour.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    /// Position (m).
    pub position: [f32; 3],
    /// Unit face normal.
    pub normal: [f32; 3],
    /// Linear RGB + alpha.
    pub color: [f32; 4],
}

impl Vertex {
    /// The wgpu vertex layout matching `mesh.wgsl`.
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 3] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
}

/// A linear RGBA colour from sRGB components (0..1) and a linear alpha.
pub fn srgb(r: f64, g: f64, b: f64, a: f64) -> [f32; 4] {
    fn lin(c: f64) -> f32 {
        let c = c.clamp(0.0, 1.0);
        let l = if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        };
        l as f32
    }
    [lin(r), lin(g), lin(b), a as f32]
}

/// A cross-section for [`MeshBuilder::loft`]: at `x`, half width and top/bottom `z`.
#[derive(Debug, Clone, Copy)]
pub struct Section {
    /// Station along the loft axis (m).
    pub x: f64,
    /// Half width (m).
    pub half_width: f64,
    /// z of the top (m, z down so this is the smaller value).
    pub z_top: f64,
    /// z of the bottom (m).
    pub z_bottom: f64,
}

/// Accumulates flat-shaded triangles (non-indexed: each face has its own normal).
#[derive(Debug, Clone, Default)]
pub struct MeshBuilder {
    /// The vertices, three per triangle.
    pub vertices: Vec<Vertex>,
}

impl MeshBuilder {
    /// An empty mesh.
    pub fn new() -> Self {
        Self::default()
    }

    /// Remove all triangles, keeping the allocation (for per-frame meshes).
    pub fn clear(&mut self) {
        self.vertices.clear();
    }

    /// One triangle.
    pub fn tri(&mut self, a: DVec3, b: DVec3, c: DVec3, color: [f32; 4]) {
        let n = (b - a)
            .cross(c - a)
            .normalize_or_zero()
            .as_vec3()
            .to_array();
        for p in [a, b, c] {
            self.vertices.push(Vertex {
                position: p.as_vec3().to_array(),
                normal: n,
                color,
            });
        }
    }

    /// A planar quad a-b-c-d (in order round the edge).
    pub fn quad(&mut self, a: DVec3, b: DVec3, c: DVec3, d: DVec3, color: [f32; 4]) {
        self.tri(a, b, c, color);
        self.tri(a, c, d, color);
    }

    /// A box centred at `center` with half-extent vectors `hx`, `hy`, `hz` (mutually perpendicular).
    pub fn oriented_box(
        &mut self,
        center: DVec3,
        hx: DVec3,
        hy: DVec3,
        hz: DVec3,
        color: [f32; 4],
    ) {
        for (axis, u, v) in [(hx, hy, hz), (hy, hz, hx), (hz, hx, hy)] {
            for s in [-1.0, 1.0] {
                let c = center + axis * s;
                self.quad(c - u - v, c + u - v, c + u + v, c - u + v, color);
            }
        }
    }

    /// An axis-aligned box from `min` to `max`.
    pub fn aabb(&mut self, min: DVec3, max: DVec3, color: [f32; 4]) {
        let c = 0.5 * (min + max);
        let h = 0.5 * (max - min);
        self.oriented_box(c, DVec3::X * h.x, DVec3::Y * h.y, DVec3::Z * h.z, color);
    }

    /// A closed cylinder from `a` to `b`.
    pub fn cylinder(&mut self, a: DVec3, b: DVec3, radius: f64, segments: u32, color: [f32; 4]) {
        self.frustum(a, b, radius, radius, segments, color);
    }

    /// A cone with base centre `base`, tip `apex`.
    pub fn cone(&mut self, base: DVec3, apex: DVec3, radius: f64, segments: u32, color: [f32; 4]) {
        self.frustum(base, apex, radius, 0.0, segments, color);
    }

    /// A closed truncated cone from `a` (radius `ra`) to `b` (radius `rb`).
    pub fn frustum(
        &mut self,
        a: DVec3,
        b: DVec3,
        ra: f64,
        rb: f64,
        segments: u32,
        color: [f32; 4],
    ) {
        let axis = (b - a).normalize_or_zero();
        let (u, v) = axis.any_orthonormal_pair();
        let n = segments.max(3);
        let ring = |i: u32, r: f64, c: DVec3| {
            let t = std::f64::consts::TAU * f64::from(i) / f64::from(n);
            c + (u * t.cos() + v * t.sin()) * r
        };
        for i in 0..n {
            let (a0, a1) = (ring(i, ra, a), ring(i + 1, ra, a));
            let (b0, b1) = (ring(i, rb, b), ring(i + 1, rb, b));
            if rb > 0.0 {
                self.quad(a0, a1, b1, b0, color);
                self.tri(b, b0, b1, color);
            } else {
                self.tri(a0, a1, b, color);
            }
            if ra > 0.0 {
                self.tri(a, a1, a0, color);
            }
        }
    }

    /// An arrow from `from` to `to`: a shaft of `radius` and a head 3× as wide.
    pub fn arrow(&mut self, from: DVec3, to: DVec3, radius: f64, color: [f32; 4]) {
        let d = to - from;
        let len = d.length();
        if len < 1e-6 {
            return;
        }
        let head = (radius * 8.0).min(0.4 * len);
        let neck = to - d / len * head;
        self.cylinder(from, neck, radius, 8, color);
        self.cone(neck, to, radius * 3.0, 10, color);
    }

    /// A loft through cross-sections along x (superellipse sections, `sides` facets).
    /// `color_of(x_mid, z_mid, y_mid)` picks each facet's colour.
    pub fn loft(
        &mut self,
        sections: &[Section],
        sides: u32,
        color_of: impl Fn(f64, f64, f64) -> [f32; 4],
    ) {
        let n = sides.max(4);
        let point = |s: &Section, i: u32| {
            let t = std::f64::consts::TAU * (f64::from(i) + 0.5) / f64::from(n);
            let boxy = |c: f64| c.signum() * c.abs().powf(0.55);
            let zc = 0.5 * (s.z_top + s.z_bottom);
            let hh = 0.5 * (s.z_bottom - s.z_top);
            DVec3::new(s.x, s.half_width * boxy(t.cos()), zc + hh * boxy(t.sin()))
        };
        for pair in sections.windows(2) {
            let (s0, s1) = (&pair[0], &pair[1]);
            for i in 0..n {
                let (a, b) = (point(s0, i), point(s0, i + 1));
                let (c, d) = (point(s1, i + 1), point(s1, i));
                let m = 0.25 * (a + b + c + d);
                self.quad(a, b, c, d, color_of(m.x, m.z, m.y));
            }
        }
        // Caps.
        for s in [sections.first(), sections.last()].into_iter().flatten() {
            {
                let c = DVec3::new(s.x, 0.0, 0.5 * (s.z_top + s.z_bottom));
                for i in 0..n {
                    self.tri(c, point(s, i), point(s, i + 1), color_of(s.x, c.z, 0.0));
                }
            }
        }
    }
}

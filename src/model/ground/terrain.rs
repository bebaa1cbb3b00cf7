//! The ground and the static obstacles on it, as the dynamics sees them: wheel contact, the
//! height of the rotor hub above whatever is under it (ground effect) and rotor-disc strikes,
//! all answered by parry3d queries.
//!
//! parry3d works in `f32`; every query is made in a frame centred on the query point (the
//! wheel, the hub), so positions hundreds of metres from the origin keep sub-millimetre
//! resolution. The results are deterministic: the same state gives the same bits.

use nalgebra::{UnitQuaternion, Vector3};
use parry3d::math::{Pose, Rotation, Vector};
use parry3d::query::{self, Ray};
use parry3d::shape::{Ball, Cone, Cuboid, Cylinder, HalfSpace, Shape};

/// Height above the surface reported when nothing lies below within this distance (m).
pub const FAR_ABOVE_M: f64 = 1.0e4;

/// A contact between a wheel (sphere) and the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceContact {
    /// Outward surface normal at the contact, world NED (unit).
    pub normal_ned: Vector3<f64>,
    /// Penetration depth (m, > 0).
    pub depth: f64,
}

/// The terrain and obstacles under and around the aircraft.
pub trait Ground {
    /// Terrain elevation (m, + up) at world position (north, east) in metres.
    fn elevation(&self, north: f64, east: f64) -> f64;
    /// The deepest contact of a sphere (centre world NED, radius m) with the terrain or an
    /// obstacle; `None` when it touches nothing.
    fn sphere_contact(&self, centre_ned: &Vector3<f64>, radius: f64) -> Option<SurfaceContact>;
    /// A cheap, conservative test: `false` only when nothing can be within `radius` of
    /// `centre_ned` (used to skip per-wheel queries); the default asks [`Ground::sphere_contact`].
    fn may_touch(&self, centre_ned: &Vector3<f64>, radius: f64) -> bool {
        self.sphere_contact(centre_ned, radius).is_some()
    }
    /// Height of `point_ned` above the first surface straight below it (terrain, a roof, the
    /// top of the mask), m; [`FAR_ABOVE_M`] when there is none; 0 when inside an obstacle.
    fn height_above_surface(&self, point_ned: &Vector3<f64>) -> f64;
    /// Whether a rotor disc (centre world NED, unit axis, radius m) touches the terrain or
    /// an obstacle.
    fn disc_strikes(&self, centre_ned: &Vector3<f64>, axis_ned: &Vector3<f64>, radius: f64)
    -> bool;
}

/// One static obstacle: a parry3d shape at a world pose.
#[derive(Clone)]
pub struct Obstacle {
    /// What it is (for messages): "pole", "mask", "building", ...
    pub name: String,
    shape: ObstacleShape,
    centre_ned: Vector3<f64>,
    rotation: Rotation,
    /// World bounding box (min, max), NED, m.
    aabb: (Vector3<f64>, Vector3<f64>),
}

#[derive(Debug, Clone, Copy)]
enum ObstacleShape {
    Cuboid(Cuboid),
    Cylinder(Cylinder),
    Cone(Cone),
}

impl ObstacleShape {
    fn as_shape(&self) -> &dyn Shape {
        match self {
            ObstacleShape::Cuboid(s) => s,
            ObstacleShape::Cylinder(s) => s,
            ObstacleShape::Cone(s) => s,
        }
    }
}

impl std::fmt::Debug for Obstacle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Obstacle")
            .field("name", &self.name)
            .field("shape", &self.shape)
            .field("centre_ned", &self.centre_ned)
            .finish_non_exhaustive()
    }
}

/// parry's cylinders and cones stand along their local +Y; this turns +Y to world "up" (−z).
fn y_up() -> Rotation {
    Rotation::from_rotation_x(-std::f32::consts::FRAC_PI_2)
}

fn v32(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

fn v64(v: Vector) -> Vector3<f64> {
    Vector3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

impl Obstacle {
    /// A box of half extents (along, across, up) m, standing on the ground at
    /// (north, east) on elevation `base_up` (m, + up), its long axis along `yaw` (rad from north).
    pub fn box_on_ground(
        name: &str,
        north_east: [f64; 2],
        base_up: f64,
        half_extents: [f64; 3],
        yaw: f64,
    ) -> Self {
        let [a, b, h] = half_extents;
        let centre = Vector3::new(north_east[0], north_east[1], -base_up - h);
        let rotation = Rotation::from_rotation_z(yaw as f32);
        let (s, c) = yaw.sin_cos();
        let ex = a * c.abs() + b * s.abs();
        let ey = a * s.abs() + b * c.abs();
        Self {
            name: name.into(),
            shape: ObstacleShape::Cuboid(Cuboid::new(Vector::new(a as f32, b as f32, h as f32))),
            centre_ned: centre,
            rotation,
            aabb: (
                centre - Vector3::new(ex, ey, h),
                centre + Vector3::new(ex, ey, h),
            ),
        }
    }

    /// A vertical cylinder (pole, tank) of `radius` and `height` standing at (north, east).
    pub fn cylinder_on_ground(
        name: &str,
        north_east: [f64; 2],
        base_up: f64,
        radius: f64,
        height: f64,
    ) -> Self {
        let shape = ObstacleShape::Cylinder(Cylinder::new((0.5 * height) as f32, radius as f32));
        Self::upright(name, shape, north_east, base_up, radius, height)
    }

    /// A vertical cone, apex up, of base `radius` and `height` standing at (north, east).
    pub fn cone_on_ground(
        name: &str,
        north_east: [f64; 2],
        base_up: f64,
        radius: f64,
        height: f64,
    ) -> Self {
        let shape = ObstacleShape::Cone(Cone::new((0.5 * height) as f32, radius as f32));
        Self::upright(name, shape, north_east, base_up, radius, height)
    }

    /// A shape of revolution about its local +Y, stood up on the ground.
    fn upright(
        name: &str,
        shape: ObstacleShape,
        north_east: [f64; 2],
        base_up: f64,
        radius: f64,
        height: f64,
    ) -> Self {
        let centre = Vector3::new(north_east[0], north_east[1], -base_up - 0.5 * height);
        let half = Vector3::new(radius, radius, 0.5 * height);
        Self {
            name: name.into(),
            shape,
            centre_ned: centre,
            rotation: y_up(),
            aabb: (centre - half, centre + half),
        }
    }

    /// Pose relative to `origin` (the query frame).
    fn pose_from(&self, origin: &Vector3<f64>) -> Pose {
        Pose::from_parts(v32(&(self.centre_ned - origin)), self.rotation)
    }

    /// Whether the world box, grown by `margin`, contains `p`.
    fn near(&self, p: &Vector3<f64>, margin: f64) -> bool {
        (0..3).all(|i| p[i] >= self.aabb.0[i] - margin && p[i] <= self.aabb.1[i] + margin)
    }
}

/// Flat terrain at one elevation plus static obstacles: the airfield of a course. A uniform
/// grid of [`GRID_CELL_M`] cells over the obstacles' footprints keeps a query to the few
/// obstacles near the point.
#[derive(Debug, Clone, Default)]
pub struct ContactWorld {
    terrain_elevation: f64,
    obstacles: Vec<Obstacle>,
    /// Grid origin (north, east), cell counts, and per cell the obstacle indices.
    grid_origin: [f64; 2],
    grid_size: [usize; 2],
    cells: Vec<Vec<u32>>,
    /// The highest obstacle box top, NED z (m; +∞ without obstacles): a query wholly above
    /// it can touch no obstacle.
    obstacle_top_z: f64,
}

/// Side of a broad-phase grid cell (m).
pub const GRID_CELL_M: f64 = 40.0;

impl ContactWorld {
    /// Terrain at `terrain_elevation` (m, + up) with `obstacles`.
    pub fn new(terrain_elevation: f64, obstacles: Vec<Obstacle>) -> Self {
        let obstacle_top_z = obstacles
            .iter()
            .fold(f64::INFINITY, |z, o| z.min(o.aabb.0.z));
        let mut w = Self {
            terrain_elevation,
            obstacles,
            obstacle_top_z,
            ..Self::default()
        };
        if w.obstacles.is_empty() {
            return w;
        }
        let lo = w.obstacles.iter().fold([f64::INFINITY; 2], |a, o| {
            [a[0].min(o.aabb.0.x), a[1].min(o.aabb.0.y)]
        });
        let hi = w.obstacles.iter().fold([f64::NEG_INFINITY; 2], |a, o| {
            [a[0].max(o.aabb.1.x), a[1].max(o.aabb.1.y)]
        });
        // At most 4096 cells a side, whatever the extent (a non-finite one included).
        let n = |i: usize| ((hi[i] - lo[i]) / GRID_CELL_M).floor().clamp(0.0, 4095.0) as usize + 1;
        w.grid_origin = lo;
        w.grid_size = [n(0), n(1)];
        w.cells = vec![Vec::new(); w.grid_size[0] * w.grid_size[1]];
        for (k, o) in w.obstacles.iter().enumerate() {
            let (c0, c1) = w.cell_range(o.aabb.0.x, o.aabb.1.x, o.aabb.0.y, o.aabb.1.y);
            for i in c0[0]..=c1[0] {
                for j in c0[1]..=c1[1] {
                    w.cells[i * w.grid_size[1] + j].push(k as u32);
                }
            }
        }
        w
    }

    /// Whether a ball of `radius` at `p` lies wholly above every obstacle's box: then
    /// [`Obstacle::near`] is false for each of them (its test `p.z >= top - radius` fails for
    /// the highest top, and rounding keeps the order for the others), so a query may skip
    /// them. One comparison instead of a grid visit: `simulate` at hover took 20,046
    /// instructions a step with the visit, 18,951 without (callgrind, README Benchmarks).
    fn above_every_obstacle(&self, p: &Vector3<f64>, radius: f64) -> bool {
        p.z < self.obstacle_top_z - radius
    }

    /// Terrain elevation (m, + up).
    pub fn terrain_elevation(&self) -> f64 {
        self.terrain_elevation
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Cells covering north `n0..n1`, east `e0..e1` (clamped to the grid).
    fn cell_range(&self, n0: f64, n1: f64, e0: f64, e1: f64) -> ([usize; 2], [usize; 2]) {
        // `max(0.0) as usize` is `floor().max(0.0) as usize` for every f64 (the cast
        // truncates, which is the floor from 0 up; below 0 both give 0, and NaN gives 0),
        // without the libm `floor` call: about 1,300 instructions a step in the airfield.
        let c = |v: f64, i: usize| {
            (((v - self.grid_origin[i]) / GRID_CELL_M).max(0.0) as usize).min(self.grid_size[i] - 1)
        };
        ([c(n0, 0), c(e0, 1)], [c(n1, 0), c(e1, 1)])
    }

    /// Calls `f` with each obstacle in the grid cells within `margin` of `p` horizontally,
    /// in ascending index order (so answers do not depend on the grid), until `f` returns
    /// false. A query inside one cell allocates nothing.
    fn visit_cells(&self, p: &Vector3<f64>, margin: f64, mut f: impl FnMut(&Obstacle) -> bool) {
        if self.cells.is_empty() {
            return;
        }
        let (n0, n1) = (p.x - margin, p.x + margin);
        let (e0, e1) = (p.y - margin, p.y + margin);
        let lo = self.grid_origin;
        let hi = [
            lo[0] + self.grid_size[0] as f64 * GRID_CELL_M,
            lo[1] + self.grid_size[1] as f64 * GRID_CELL_M,
        ];
        if n1 < lo[0] || n0 > hi[0] || e1 < lo[1] || e0 > hi[1] {
            return;
        }
        let (c0, c1) = self.cell_range(n0, n1, e0, e1);
        if c0 == c1 {
            for &k in &self.cells[c0[0] * self.grid_size[1] + c0[1]] {
                if !f(&self.obstacles[k as usize]) {
                    return;
                }
            }
            return;
        }
        let mut idx: Vec<u32> = Vec::new();
        for i in c0[0]..=c1[0] {
            for j in c0[1]..=c1[1] {
                idx.extend_from_slice(&self.cells[i * self.grid_size[1] + j]);
            }
        }
        idx.sort_unstable();
        idx.dedup();
        for k in idx {
            if !f(&self.obstacles[k as usize]) {
                return;
            }
        }
    }
}

/// Flat ground at elevation 0 (z = 0 in NED) and nothing on it.
#[derive(Debug, Clone, Copy, Default)]
pub struct FlatGround;

fn ground_plane_contact(
    elevation: f64,
    centre: &Vector3<f64>,
    radius: f64,
) -> Option<SurfaceContact> {
    // The terrain half-space (outward normal up, −z) in the query frame.
    let plane = HalfSpace::new(Vector::new(0.0, 0.0, -1.0));
    let pose_plane = Pose::from_translation(Vector::new(0.0, 0.0, (-elevation - centre.z) as f32));
    let ball = Ball::new(radius as f32);
    // Half-space first: parry3d 0.31.1 passes the (ball, half-space) pair's relative pose to
    // the half-space routine un-inverted, so a ball above the plane reads as deep inside it.
    let c = query::contact(&pose_plane, &plane, &Pose::IDENTITY, &ball, 0.0).ok()??;
    (c.dist < 0.0).then(|| SurfaceContact {
        normal_ned: v64(c.normal1),
        depth: -f64::from(c.dist),
    })
}

fn disc_hits_plane(
    elevation: f64,
    centre: &Vector3<f64>,
    axis: &Vector3<f64>,
    radius: f64,
) -> bool {
    // Lowest point of a disc: the centre plus radius along the in-plane direction closest to down.
    let down = Vector3::z();
    let in_plane = down - axis * axis.dot(&down);
    let lowest = if in_plane.norm() > 1e-9 {
        centre + in_plane.normalize() * radius
    } else {
        *centre
    };
    -lowest.z <= elevation
}

impl Ground for FlatGround {
    fn elevation(&self, _north: f64, _east: f64) -> f64 {
        0.0
    }

    fn may_touch(&self, centre_ned: &Vector3<f64>, radius: f64) -> bool {
        -centre_ned.z <= radius
    }

    fn sphere_contact(&self, centre_ned: &Vector3<f64>, radius: f64) -> Option<SurfaceContact> {
        if -centre_ned.z > radius {
            return None;
        }
        ground_plane_contact(0.0, centre_ned, radius)
    }

    fn height_above_surface(&self, point_ned: &Vector3<f64>) -> f64 {
        (-point_ned.z).max(0.0)
    }

    fn disc_strikes(
        &self,
        centre_ned: &Vector3<f64>,
        axis_ned: &Vector3<f64>,
        radius: f64,
    ) -> bool {
        disc_hits_plane(0.0, centre_ned, axis_ned, radius)
    }
}

impl Ground for ContactWorld {
    fn elevation(&self, _north: f64, _east: f64) -> f64 {
        self.terrain_elevation
    }

    fn may_touch(&self, centre_ned: &Vector3<f64>, radius: f64) -> bool {
        if -centre_ned.z - self.terrain_elevation <= radius {
            return true;
        }
        if self.above_every_obstacle(centre_ned, radius) {
            return false;
        }
        let mut near = false;
        self.visit_cells(centre_ned, radius, |o| {
            near = o.near(centre_ned, radius);
            !near
        });
        near
    }

    fn sphere_contact(&self, centre_ned: &Vector3<f64>, radius: f64) -> Option<SurfaceContact> {
        let mut best = if -centre_ned.z - self.terrain_elevation <= radius {
            ground_plane_contact(self.terrain_elevation, centre_ned, radius)
        } else {
            None
        };
        if self.above_every_obstacle(centre_ned, radius) {
            return best;
        }
        let ball = Ball::new(radius as f32);
        self.visit_cells(centre_ned, radius, |o| {
            if !o.near(centre_ned, radius) {
                return true;
            }
            let pose = o.pose_from(centre_ned);
            if let Ok(Some(c)) =
                query::contact(&Pose::IDENTITY, &ball, &pose, o.shape.as_shape(), 0.0)
                && c.dist < 0.0
                && best.is_none_or(|b| -f64::from(c.dist) > b.depth)
            {
                best = Some(SurfaceContact {
                    normal_ned: -v64(c.normal1),
                    depth: -f64::from(c.dist),
                });
            }
            true
        });
        best
    }

    fn height_above_surface(&self, point_ned: &Vector3<f64>) -> f64 {
        let mut h = (-point_ned.z - self.terrain_elevation).max(0.0);
        let ray = Ray::new(Vector::ZERO, Vector::new(0.0, 0.0, 1.0));
        self.visit_cells(point_ned, 0.0, |o| {
            let (lo, hi) = o.aabb;
            let over = point_ned.x >= lo.x
                && point_ned.x <= hi.x
                && point_ned.y >= lo.y
                && point_ned.y <= hi.y
                // Not entirely above the point.
                && point_ned.z <= hi.z;
            if over
                && let Some(toi) =
                    o.shape
                        .as_shape()
                        .cast_ray(&o.pose_from(point_ned), &ray, h as f32, true)
            {
                h = h.min(f64::from(toi));
            }
            true
        });
        h.min(FAR_ABOVE_M)
    }

    fn disc_strikes(
        &self,
        centre_ned: &Vector3<f64>,
        axis_ned: &Vector3<f64>,
        radius: f64,
    ) -> bool {
        if disc_hits_plane(self.terrain_elevation, centre_ned, axis_ned, radius) {
            return true;
        }
        if self.above_every_obstacle(centre_ned, radius) {
            return false;
        }
        let disc = Cylinder::new(0.05, radius as f32);
        // The disc's local +Y along its axis.
        let rot = UnitQuaternion::rotation_between(&Vector3::y(), axis_ned).unwrap_or_else(|| {
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
        });
        let q = rot.quaternion();
        let disc_pose = Pose::from_parts(
            Vector::ZERO,
            Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32),
        );
        let mut hit = false;
        self.visit_cells(centre_ned, radius, |o| {
            hit = o.near(centre_ned, radius)
                && query::intersection_test(
                    &disc_pose,
                    &disc,
                    &o.pose_from(centre_ned),
                    o.shape.as_shape(),
                )
                .is_ok_and(|i| i.intersecting);
            !hit
        });
        hit
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_query_above_every_obstacle_is_near_none_of_them() {
        // Boxes 2, 7 and 12 m tall; queries around the highest top minus the radius, to the
        // last bit either side, over and beside the boxes: the early out agrees with the
        // obstacles' own test wherever it is taken, and the queries agree with it.
        let w = ContactWorld::new(
            0.0,
            vec![
                Obstacle::box_on_ground("low", [0.0, 0.0], 0.0, [4.0, 4.0, 1.0], 0.3),
                Obstacle::box_on_ground("mid", [30.0, 0.0], 0.0, [4.0, 4.0, 3.5], 0.0),
                Obstacle::box_on_ground("tall", [60.0, 20.0], 0.0, [6.0, 6.0, 6.0], 0.0),
            ],
        );
        let top = w.obstacle_top_z;
        assert!((top + 12.0).abs() < 1e-9, "{top}");
        let mut taken = 0;
        for r in [0.0, 0.5, 8.18] {
            let edge = top - r;
            for z in [
                edge.next_down(),
                edge,
                edge.next_up(),
                edge - 1.0,
                edge + 1.0,
                f64::NAN,
            ] {
                for (n, e) in [
                    (0.0, 0.0),
                    (30.0, 0.0),
                    (60.0, 20.0),
                    (61.0, 22.0),
                    (500.0, 0.0),
                ] {
                    let p = Vector3::new(n, e, z);
                    if w.above_every_obstacle(&p, r) {
                        taken += 1;
                        assert!(w.obstacles.iter().all(|o| !o.near(&p, r)), "{p:?} {r}");
                        assert!(!w.may_touch(&p, r));
                        assert!(w.sphere_contact(&p, r).is_none());
                        assert!(!w.disc_strikes(&p, &Vector3::z(), r));
                    }
                }
            }
            // Just below the edge over the tall box: not taken, and the box is near.
            let p = Vector3::new(60.0, 20.0, edge.next_up());
            assert!(!w.above_every_obstacle(&p, r));
            assert!(w.obstacles[2].near(&p, r));
        }
        assert!(taken >= 3 * 2 * 5, "{taken}");
    }

    /// `cell_range` casts where it took `floor` (the libm call was about 1,300 instructions a
    /// step in the airfield): the same cells as the floor-based formula for points before the
    /// grid's origin, on a cell's edge and just below it, inside, past its end, and for NaN and
    /// the infinities.
    #[test]
    fn cell_range_finds_the_cells_the_floor_did() {
        let w = ContactWorld::new(
            0.0,
            vec![
                Obstacle::box_on_ground("a", [0.0, 0.0], 0.0, [4.0, 4.0, 2.0], 0.3),
                Obstacle::box_on_ground("b", [160.0, 130.0], 0.0, [4.0, 4.0, 2.0], 0.3),
            ],
        );
        let floor_cell = |v: f64, i: usize| {
            (((v - w.grid_origin[i]) / GRID_CELL_M).floor().max(0.0) as usize)
                .min(w.grid_size[i] - 1)
        };
        let edge = |i: usize, k: f64| w.grid_origin[i] + k * GRID_CELL_M;
        let mut vs = vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1e300, 1e300];
        for i in 0..2 {
            for k in [-3.0, -1.0, -0.5, 0.0, 1.0, 2.0, 7.0, 1e3] {
                let e = edge(i, k);
                vs.extend([e, e.next_down(), e.next_up(), e + 0.37 * GRID_CELL_M]);
            }
        }
        assert!(
            w.grid_size[0] > 2 && w.grid_size[1] > 2,
            "{:?}",
            w.grid_size
        );
        for &n in &vs {
            for &e in &vs {
                let (c0, c1) = w.cell_range(n, n, e, e);
                assert_eq!(c0, [floor_cell(n, 0), floor_cell(e, 1)], "{n} {e}");
                assert_eq!(c1, c0);
            }
        }
    }

    #[test]
    fn a_sphere_on_flat_ground_and_on_a_box() {
        let c = FlatGround
            .sphere_contact(&Vector3::new(300.0, -200.0, -0.25), 0.3)
            .expect("touching");
        assert!((c.depth - 0.05).abs() < 1e-5, "{c:?}");
        assert!((c.normal_ned - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-6);
        assert!(
            FlatGround
                .sphere_contact(&Vector3::new(0.0, 0.0, -0.31), 0.3)
                .is_none()
        );

        let w = ContactWorld::new(
            0.0,
            vec![Obstacle::box_on_ground(
                "roof",
                [100.0, 50.0],
                0.0,
                [5.0, 5.0, 2.0],
                0.3,
            )],
        );
        // On the roof (4 m up) and to the side of the wall.
        let roof = w
            .sphere_contact(&Vector3::new(100.0, 50.0, -4.2), 0.3)
            .expect("roof");
        assert!((roof.depth - 0.1).abs() < 1e-4, "{roof:?}");
        assert!(roof.normal_ned.z < -0.999);
        assert!((w.height_above_surface(&Vector3::new(101.0, 51.0, -10.0)) - 6.0).abs() < 1e-4);
        assert!((w.height_above_surface(&Vector3::new(200.0, 51.0, -10.0)) - 10.0).abs() < 1e-9);
        assert!(w.disc_strikes(
            &Vector3::new(100.0, 58.0, -3.0),
            &Vector3::new(0.0, 0.0, -1.0),
            8.2
        ));
        assert!(!w.disc_strikes(
            &Vector3::new(100.0, 58.0, -6.0),
            &Vector3::new(0.0, 0.0, -1.0),
            8.2
        ));
        // A disc rolled 60° hits the ground with its lowest tip.
        let axis = Vector3::new(0.0, (60f64).to_radians().sin(), -(60f64).to_radians().cos());
        assert!(FlatGround.disc_strikes(&Vector3::new(0.0, 0.0, -3.3), &axis, 8.18));
        assert!(!FlatGround.disc_strikes(
            &Vector3::new(0.0, 0.0, -3.3),
            &Vector3::new(0.0, 0.0, -1.0),
            8.18
        ));
    }

    #[test]
    fn a_pole_is_hit_from_the_side() {
        let w = ContactWorld::new(
            0.0,
            vec![Obstacle::cylinder_on_ground(
                "pole",
                [0.0, 0.0],
                0.0,
                0.15,
                10.0,
            )],
        );
        let c = w
            .sphere_contact(&Vector3::new(0.4, 0.0, -5.0), 0.3)
            .expect("pole");
        assert!((c.depth - 0.05).abs() < 1e-4, "{c:?}");
        assert!(c.normal_ned.x > 0.999, "{c:?}");
        assert!(
            w.sphere_contact(&Vector3::new(0.0, 0.0, -10.5), 0.3)
                .is_none()
        );
    }
}

//! Landing gear: two main wheels and the tail wheel against the terrain and obstacles
//! ([`Ground`], parry3d queries), replacing the thesis's Simulink ground model.
//!
//! Each wheel is a sphere of the tyre radius at the bottom of a fully extended strut. Normal
//! force: a spring–damper on the penetration δ along the surface normal,
//! `N = k δ + k_b max(0, δ − stroke) − c δ̇`, never pulling (`N ≥ 0`); `k_b` is the stiff
//! bottomed strut and tyre. Friction is elasto-plastic Coulomb: while a wheel sticks, a
//! tangential spring–damper ties its contact point to an anchor on the surface, so an aircraft
//! on its wheels holds its place without creeping; when that force would exceed `μ_s N` the
//! wheel slips, the force is `μ_d N` against the sliding velocity and the anchor follows the
//! wheel; it sticks again once the sliding velocity has died out. An unbraked main wheel rolls
//! freely along the aircraft's heading (rolling resistance `μ_r N`); a braked one, and the tail
//! wheel with its lock in, resist both ways.
//!
//! The anchors and stick/slip flags are discrete memory in [`GearMemory`], updated once per
//! step after the RK4 stages (as the inflow warm start is), so a run stays deterministic and a
//! replay from a state with empty memory (every recording's first row) reproduces it.

use nalgebra::{UnitQuaternion, Vector3};

use super::terrain::Ground;
use crate::model::loads::Loads;
use crate::model::params::{GearParams, WheelParams};

/// Sliding speed below which a slipping wheel sticks again (m/s).
const STICK_SPEED: f64 = 0.05;
/// Sink rate below which a wheel's first contact is not reported as a touchdown (m/s).
const TOUCHDOWN_MIN_SINK: f64 = 0.05;
/// Velocity scale that smooths the sign of the rolling resistance and of sliding (m/s).
const SMOOTH_SPEED: f64 = 0.02;

/// Per-wheel discrete memory.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelMemory {
    /// Where the contact point sticks, world NED (m); `None` when the wheel is off the ground.
    pub anchor_ned: Option<[f64; 3]>,
    /// Whether the wheel is sliding (dynamic friction).
    pub slipping: bool,
}

/// Discrete memory of the gear and the rotor-strike detector (not integrated).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GearMemory {
    /// Left main, right main, tail wheel.
    pub wheels: [WheelMemory; 3],
    /// Whether the rotor disc touched something at the end of the last step.
    pub rotor_touching: bool,
}

/// One wheel's contact in one evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelOutput {
    /// Penetration (m, 0 off the ground).
    pub depth: f64,
    /// Normal force (N).
    pub normal_force: f64,
    /// Tangential (friction) force magnitude (N).
    pub friction_force: f64,
    /// The wheel's whole force, body axes (N).
    pub force_body: Vector3<f64>,
    /// Where it acts (the contact point), body axes from the CG (m).
    pub point_body: Vector3<f64>,
}

/// Gear loads and per-wheel details.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GearOutput {
    /// Sum of the wheel loads about the CG, body axes.
    pub loads: Loads,
    /// Left main, right main, tail wheel.
    pub wheels: [WheelOutput; 3],
}

/// What happened in one step (the session turns it into typed
/// [`Events`](crate::session::Events)).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactEvents {
    /// Largest sink rate of a wheel that touched down in this step (m/s), if any did.
    pub touchdown_sink_rate: Option<f64>,
    /// A touchdown faster than the gear's hard-landing limit.
    pub hard_landing: bool,
    /// The rotor disc began touching an obstacle or the ground in this step.
    pub rotor_strike: bool,
}

/// One wheel touching something at one state (world NED).
struct WheelContact {
    /// Penetration (m).
    depth: f64,
    /// Outward surface normal.
    n: Vector3<f64>,
    /// Contact point.
    point: Vector3<f64>,
    /// Wheel velocity along `n` (+ separating).
    vn: f64,
    /// Wheel velocity in the surface plane.
    vt: Vector3<f64>,
    /// The aircraft's heading projected on the surface: the free rolling direction.
    e_roll: Vector3<f64>,
    /// Whether the wheel rolls freely along `e_roll` (no brake, tail wheel unlocked).
    rolls_free: bool,
    /// Strut normal force (N).
    normal: f64,
}

impl WheelContact {
    /// `v` less its component along the rolling direction when the wheel rolls freely: the
    /// directions the tyre resists.
    fn constrained(&self, v: Vector3<f64>) -> Vector3<f64> {
        if self.rolls_free {
            v - self.e_roll * v.dot(&self.e_roll)
        } else {
            v
        }
    }

    /// The part of `point − anchor` in the surface plane.
    fn offset_from(&self, anchor: &Vector3<f64>) -> Vector3<f64> {
        let d = self.point - anchor;
        d - self.n * d.dot(&self.n)
    }
}

/// Strut + tyre normal force at penetration `depth` and normal velocity `vn` (+ separating):
/// spring, bottoming spring and damper, never pulling.
fn strut_force(w: &WheelParams, depth: f64, vn: f64) -> f64 {
    (w.stiffness * depth + w.bottoming_stiffness * (depth - w.stroke).max(0.0) - w.damping * vn)
        .max(0.0)
}

/// The rolling direction on a surface of normal `n`: the heading projected on it (unit, NED).
fn rolling_axis(n: &Vector3<f64>, attitude: &UnitQuaternion<f64>) -> Vector3<f64> {
    let fwd = attitude * Vector3::x();
    let roll = fwd - n * fwd.dot(n);
    if roll.norm() > 1e-6 {
        roll.normalize()
    } else {
        // Nose straight down or up: any tangent will do.
        let t = n.cross(&Vector3::y());
        if t.norm() > 1e-6 {
            t.normalize()
        } else {
            n.cross(&Vector3::x()).normalize()
        }
    }
}

/// The landing gear.
#[derive(Debug, Clone)]
pub struct LandingGear {
    params: GearParams,
    /// Radius about the CG of a sphere holding every tyre (m): when it touches nothing, no
    /// wheel can, and the per-wheel queries are skipped.
    reach: f64,
}

impl LandingGear {
    /// From validated parameters.
    pub fn new(params: GearParams) -> Self {
        let reach = params
            .wheels
            .iter()
            .map(|w| w.centre_body.norm() + w.radius)
            .fold(0.0, f64::max);
        Self { params, reach }
    }

    /// Whether some wheel may touch something (one broad query instead of three).
    fn may_touch(&self, position: &Vector3<f64>, ground: &dyn Ground) -> bool {
        ground.may_touch(position, self.reach)
    }

    /// Parameters.
    pub fn params(&self) -> &GearParams {
        &self.params
    }

    fn resists_rolling(&self, i: usize, brake: bool) -> bool {
        let w = &self.params.wheels[i];
        if w.brakes {
            brake
        } else {
            self.params.tail_wheel_locked
        }
    }

    /// Wheel `i`'s contact at a state, if it touches anything.
    #[expect(
        clippy::too_many_arguments,
        reason = "the rigid-body state, unpacked once by the caller"
    )]
    fn contact(
        &self,
        i: usize,
        position: &Vector3<f64>,
        attitude: &UnitQuaternion<f64>,
        velocity_body: &Vector3<f64>,
        rates_body: &Vector3<f64>,
        ground: &dyn Ground,
        brake: bool,
    ) -> Option<WheelContact> {
        let w = &self.params.wheels[i];
        let centre = position + attitude * w.centre_body;
        let velocity = attitude * (velocity_body + rates_body.cross(&w.centre_body));
        let c = ground.sphere_contact(&centre, w.radius)?;
        let n = c.normal_ned;
        let vn = velocity.dot(&n);
        Some(WheelContact {
            depth: c.depth,
            n,
            point: centre - n * (w.radius - c.depth),
            vn,
            vt: velocity - n * vn,
            e_roll: rolling_axis(&n, attitude),
            rolls_free: !self.resists_rolling(i, brake),
            normal: strut_force(w, c.depth, vn),
        })
    }

    /// Gear loads at a state (`memory`: the anchors from the start of the step).
    #[expect(
        clippy::too_many_arguments,
        reason = "the rigid-body state, unpacked once by the caller"
    )]
    pub fn evaluate(
        &self,
        position: &Vector3<f64>,
        attitude: &UnitQuaternion<f64>,
        velocity_body: &Vector3<f64>,
        rates_body: &Vector3<f64>,
        memory: &GearMemory,
        ground: &dyn Ground,
        brake: bool,
    ) -> GearOutput {
        let p = &self.params;
        let mut out = GearOutput::default();
        if !self.may_touch(position, ground) {
            return out;
        }
        let body_from_world = attitude.inverse();
        for i in 0..p.wheels.len() {
            let Some(c) = self.contact(
                i,
                position,
                attitude,
                velocity_body,
                rates_body,
                ground,
                brake,
            ) else {
                continue;
            };
            let normal = c.normal;
            let mem = memory.wheels[i];
            let mut friction = match (mem.anchor_ned, mem.slipping) {
                (Some(a), false) => {
                    let d = c.offset_from(&Vector3::new(a[0], a[1], a[2]));
                    let f =
                        c.constrained(-(d * p.tangential_stiffness + c.vt * p.tangential_damping));
                    let limit = p.friction_static * normal;
                    if f.norm() > limit {
                        f * (limit / f.norm())
                    } else {
                        f
                    }
                }
                _ => {
                    // Sliding (or the first contact step, before an anchor exists).
                    let v = c.constrained(c.vt);
                    let s = v.norm();
                    if s > 0.0 {
                        -v / s * p.friction_dynamic * normal * (s / SMOOTH_SPEED).tanh()
                    } else {
                        Vector3::zeros()
                    }
                }
            };
            if c.rolls_free {
                let v_roll = c.vt.dot(&c.e_roll);
                friction -=
                    c.e_roll * p.rolling_resistance * normal * (v_roll / SMOOTH_SPEED).tanh();
            }
            let force_world = c.n * normal + friction;
            let force_body = body_from_world * force_world;
            let arm_body = body_from_world * (c.point - position);
            out.loads = out.loads + Loads::at_point(force_body, arm_body);
            out.wheels[i] = WheelOutput {
                depth: c.depth,
                normal_force: normal,
                friction_force: friction.norm(),
                force_body,
                point_body: arm_body,
            };
        }
        out
    }

    /// The memory and events after a step that ended at this state (`previous`: the memory
    /// the step started with; `rotor`: hub centre, disc axis, radius for the strike check).
    #[expect(
        clippy::too_many_arguments,
        reason = "the rigid-body state, unpacked once by the caller"
    )]
    pub fn update_memory(
        &self,
        position: &Vector3<f64>,
        attitude: &UnitQuaternion<f64>,
        velocity_body: &Vector3<f64>,
        rates_body: &Vector3<f64>,
        previous: &GearMemory,
        ground: &dyn Ground,
        brake: bool,
        rotor: (Vector3<f64>, Vector3<f64>, f64),
    ) -> (GearMemory, ContactEvents) {
        let p = &self.params;
        let mut next = GearMemory::default();
        let mut events = ContactEvents::default();
        let n_wheels = if self.may_touch(position, ground) {
            p.wheels.len()
        } else {
            0
        };
        for i in 0..n_wheels {
            let Some(c) = self.contact(
                i,
                position,
                attitude,
                velocity_body,
                rates_body,
                ground,
                brake,
            ) else {
                continue;
            };
            let prev = previous.wheels[i];
            let Some(a) = prev.anchor_ned else {
                // Touchdown (a wheel placed on the ground at rest is not one).
                let sink = (-c.vn).max(0.0);
                if sink >= TOUCHDOWN_MIN_SINK {
                    events.touchdown_sink_rate = Some(
                        events
                            .touchdown_sink_rate
                            .map_or(sink, |s: f64| s.max(sink)),
                    );
                }
                next.wheels[i] = WheelMemory {
                    anchor_ned: Some([c.point.x, c.point.y, c.point.z]),
                    slipping: false,
                };
                continue;
            };
            let mut anchor = Vector3::new(a[0], a[1], a[2]);
            let mut d = c.offset_from(&anchor);
            if c.rolls_free {
                // The anchor rolls along with the wheel.
                anchor += c.e_roll * d.dot(&c.e_roll);
                d = c.constrained(d);
            }
            let spring = d.norm() * p.tangential_stiffness;
            let slipping = if prev.slipping {
                c.constrained(c.vt).norm() > STICK_SPEED
            } else {
                spring > p.friction_static * c.normal
            };
            if slipping {
                // Elasto-plastic: the anchor is dragged so the spring carries μ_d N at most.
                let max_d = p.friction_dynamic * c.normal / p.tangential_stiffness;
                if d.norm() > max_d {
                    anchor = c.point - d * (max_d / d.norm());
                }
            }
            next.wheels[i] = WheelMemory {
                anchor_ned: Some([anchor.x, anchor.y, anchor.z]),
                slipping,
            };
        }
        if let Some(s) = events.touchdown_sink_rate {
            events.hard_landing = s > p.hard_landing_sink_rate;
        }
        let (hub, axis, radius) = rotor;
        next.rotor_touching = ground.disc_strikes(&hub, &axis, radius);
        events.rotor_strike = next.rotor_touching && !previous.rotor_touching;
        (next, events)
    }
}

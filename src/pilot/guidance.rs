//! The scripted MTE pilot (pure): flies a course's route with the PID holds.
//!
//! A guidance layer turns the current leg of [`Course::route`] into references for
//! [`Autopilot`](crate::pilot::autopilot::Autopilot): a horizontal velocity towards the leg's target
//! with a braking profile (v ≤ √(2 a d), a = `BRAKE_M_S2`, and ≤ `POSITION_GAIN`·d near the
//! point), resolved into the heading frame; a climb rate with the same shape; the course
//! heading. A leg ends when the aircraft is within the waypoint's capture distance; after the
//! last leg it holds the final point.

use crate::model::State;
use crate::pilot::autopilot::Targets;
use crate::world::course::{Course, Waypoint};

/// Deceleration used for the braking profile (m/s²).
const BRAKE_M_S2: f64 = 1.6;
/// Vertical deceleration for the climb/descent profile (m/s²).
const VERTICAL_BRAKE_M_S2: f64 = 1.2;
/// Position gain near the target (1/s).
const POSITION_GAIN: f64 = 0.6;
/// Height gain near the target (1/s).
const VERTICAL_GAIN: f64 = 1.0;

/// The scripted pilot's progress.
#[derive(Debug, Clone, PartialEq)]
pub struct RoutePilot {
    legs: Vec<Waypoint>,
    start: Waypoint,
    heading_rad: f64,
    start_hover_s: f64,
    cg_above_wheels: f64,
    leg: usize,
}

impl RoutePilot {
    /// A pilot for `course`: holds the start hover for `start_hover_s`, then flies the route.
    pub fn new(course: &Course, start_hover_s: f64, cg_above_wheels: f64) -> Self {
        let s = &course.start;
        let start = Waypoint {
            phase: "start_hover".into(),
            ground_ned_m: s.ground_ned_m,
            wheel_height_m: s.wheel_height_m,
            max_speed_m_s: 1.0,
            max_climb_rate_m_s: 1.0,
            capture_m: 0.0,
        };
        Self {
            legs: course.route.clone(),
            start,
            heading_rad: s.heading_deg.to_radians(),
            start_hover_s,
            cg_above_wheels,
            leg: 0,
        }
    }

    /// The same pilot flying every leg at `k` times its speed and climb-rate limits (a study's
    /// "pilot speed scaling"; the start hover keeps its own).
    pub fn with_speed_scale(mut self, k: f64) -> Self {
        for w in &mut self.legs {
            w.max_speed_m_s *= k;
            w.max_climb_rate_m_s *= k;
        }
        self
    }

    /// Whether the last leg has been captured (the pilot now holds the final point).
    pub fn finished(&self) -> bool {
        self.leg >= self.legs.len()
    }

    /// The current phase name.
    pub fn phase(&self, time_s: f64) -> &str {
        if time_s < self.start_hover_s {
            &self.start.phase
        } else {
            self.legs
                .get(self.leg)
                .map_or("final_hover", |w| w.phase.as_str())
        }
    }

    /// References for the autopilot at `state`; advances the leg on capture.
    pub fn targets(&mut self, state: &State) -> Targets {
        let wheel_h = state.altitude() - self.cg_above_wheels;
        let mut target = if state.time < self.start_hover_s {
            &self.start
        } else {
            match self.legs.get(self.leg) {
                Some(w) => w,
                None => self.legs.last().unwrap_or(&self.start),
            }
        };
        let dn = target.ground_ned_m[0] - state.position_ned.x;
        let de = target.ground_ned_m[1] - state.position_ned.y;
        let dh = target.wheel_height_m - wheel_h;
        if state.time >= self.start_hover_s
            && !self.finished()
            && dn.hypot(de) <= target.capture_m
            && dh.abs() <= target.capture_m
        {
            self.leg += 1;
            if let Some(w) = self.legs.get(self.leg) {
                target = w;
            }
        }
        let dn = target.ground_ned_m[0] - state.position_ned.x;
        let de = target.ground_ned_m[1] - state.position_ned.y;
        let dh = target.wheel_height_m - wheel_h;
        let dist = dn.hypot(de);
        let speed = target
            .max_speed_m_s
            .min((2.0 * BRAKE_M_S2 * dist).sqrt())
            .min(POSITION_GAIN * dist);
        let (vn, ve) = if dist > 1e-9 {
            (speed * dn / dist, speed * de / dist)
        } else {
            (0.0, 0.0)
        };
        // Resolve into the *current* heading frame: that is the frame the autopilot measures
        // its speeds in, so a heading error does not turn a lateral command into a drift.
        let (s, c) = state.euler().2.sin_cos();
        let climb = dh.signum()
            * target
                .max_climb_rate_m_s
                .min((2.0 * VERTICAL_BRAKE_M_S2 * dh.abs()).sqrt())
                .min(VERTICAL_GAIN * dh.abs());
        Targets {
            forward_speed: Some(c * vn + s * ve),
            lateral_speed: Some(-s * vn + c * ve),
            heading: Some(self.heading_rad),
            climb_rate: Some(climb),
            ..Default::default()
        }
    }
}

/// The trimmed hover at the course's start point and heading (wheel height from the course).
pub fn start_hover(
    heli: &crate::model::Helicopter,
    course: &Course,
    env: &crate::model::Environment<'_>,
) -> Result<crate::model::TrimPoint, crate::model::TrimError> {
    let s = &course.start;
    trim_at_point(
        heli,
        0.0,
        s.ground_ned_m,
        s.wheel_height_m,
        s.heading_deg.to_radians(),
        env,
    )
}

/// A level trim at `airspeed` (m/s), placed over `ground_ned_m` at `wheel_height_m`, flying
/// along `heading_rad`.
pub fn trim_at_point(
    heli: &crate::model::Helicopter,
    airspeed: f64,
    ground_ned_m: [f64; 2],
    wheel_height_m: f64,
    heading_rad: f64,
    env: &crate::model::Environment<'_>,
) -> Result<crate::model::TrimPoint, crate::model::TrimError> {
    use nalgebra::{UnitQuaternion, Vector3};
    let mut req = crate::model::TrimRequest::level(airspeed);
    req.altitude = wheel_height_m + heli.params().gear.cg_above_wheels;
    let mut t = crate::model::trim(heli, &req, env)?;
    // The trim flies north; turn it onto the heading and put it over the point.
    t.state.world_from_body =
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), heading_rad) * t.state.world_from_body;
    t.state.position_ned = Vector3::new(ground_ned_m[0], ground_ned_m[1], -req.altitude);
    Ok(t)
}

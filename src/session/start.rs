//! Start conditions: where and how a [`Session`](super::Session) begins.

use std::fmt;
use std::str::FromStr;

use crate::model::{Environment, Helicopter, PilotInputs, State, TrimError, TrimRequest, trim};
use crate::pilot::guidance::trim_at_point;
use crate::world::course::Course;

/// Wheel height of the trimmed start without a course (m).
pub const DEFAULT_HOVER_WHEEL_HEIGHT_M: f64 = 3.0;
/// Wheel height of a level-flight start (m).
pub const LEVEL_START_WHEEL_HEIGHT_M: f64 = 30.0;
/// Fastest level start (kt): the trim table's range.
pub const MAX_START_SPEED_KT: f64 = 150.0;

/// How a session starts. `FromStr` reads the CLI's `--start`: `ground`, `hover` or a level
/// speed in knots (`60`).
#[derive(Debug, Clone, PartialEq)]
pub enum StartCondition {
    /// On the wheels at the course start (or the origin), rotor turning, collective down.
    Ground,
    /// Trimmed hover over the course start at the course's wheel height (3 m without a course).
    Hover,
    /// Trimmed level flight at this true airspeed (kt) over the course start, 30 m up.
    Level {
        /// True airspeed (kt).
        airspeed_kt: f64,
    },
    /// A full trim request (airspeed, climb, altitude, ...), flown north from its position.
    Trim(TrimRequest),
    /// An exact state and inputs (a recording's first row, a host's own start).
    Exact {
        /// The state.
        state: Box<State>,
        /// The inputs applied from it.
        inputs: PilotInputs,
    },
}

/// A `--start` value that cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StartParseError {
    /// Not a known word nor a number.
    #[error("--start must be ground, hover or a speed in knots, got '{0}'")]
    Unknown(String),
    /// A speed outside the trim range.
    #[error("--start {0}: the speed must be 0..150 kt")]
    Speed(f64),
}

impl FromStr for StartCondition {
    type Err = StartParseError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "ground" => Ok(StartCondition::Ground),
            "hover" => Ok(StartCondition::Hover),
            kt => {
                let v: f64 = kt
                    .parse()
                    .map_err(|_| StartParseError::Unknown(kt.chars().take(40).collect()))?;
                if !(v.is_finite() && (0.0..=MAX_START_SPEED_KT).contains(&v)) {
                    return Err(StartParseError::Speed(v));
                }
                Ok(StartCondition::Level { airspeed_kt: v })
            }
        }
    }
}

impl fmt::Display for StartCondition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StartCondition::Ground => f.write_str("ground"),
            StartCondition::Hover => f.write_str("hover"),
            StartCondition::Level { airspeed_kt } => write!(f, "{airspeed_kt}"),
            StartCondition::Trim(r) => write!(
                f,
                "level trim at {} m/s, {} m above the ground",
                r.airspeed, r.altitude
            ),
            StartCondition::Exact { state, .. } => write!(f, "exact state at t = {} s", state.time),
        }
    }
}

/// The start resolved: the state, the inputs applied from it, and the reference trim inputs
/// a scripted pilot works about.
#[derive(Debug, Clone, Copy)]
pub struct Start {
    /// First state.
    pub state: State,
    /// Inputs at the start.
    pub inputs: PilotInputs,
    /// The trim the autopilot holds about (the hover trim for a ground start).
    pub reference: PilotInputs,
}

impl StartCondition {
    /// Resolves the condition for `heli` in `env`, over `course`'s start point if any.
    pub fn resolve(
        &self,
        heli: &Helicopter,
        course: Option<&Course>,
        env: &Environment<'_>,
    ) -> Result<Start, TrimError> {
        let (point, heading, wheel_h) = match course {
            Some(c) => (
                c.start.ground_ned_m,
                c.start.heading_deg.to_radians(),
                c.start.wheel_height_m,
            ),
            None => ([0.0, 0.0], 0.0, DEFAULT_HOVER_WHEEL_HEIGHT_M),
        };
        let trimmed = |airspeed: f64, wheel_h: f64| -> Result<Start, TrimError> {
            let t = trim_at_point(heli, airspeed, point, wheel_h, heading, env)?;
            Ok(Start {
                state: t.state,
                inputs: t.inputs,
                reference: t.inputs,
            })
        };
        match self {
            StartCondition::Ground => {
                // The hover trim near the ground: the autopilot's reference and the stick.
                let mut req = TrimRequest::level(0.0);
                req.altitude = heli.params().gear.cg_above_wheels + wheel_h;
                let hover = trim(heli, &req, env)?;
                let mut u = hover.inputs;
                u.collective_pct = 0.0;
                Ok(Start {
                    state: heli.on_ground(point, 0.0, heading, &u),
                    inputs: u,
                    reference: hover.inputs,
                })
            }
            StartCondition::Hover => trimmed(0.0, wheel_h).map_err(|mut e| {
                // A hover too low for its attitude: the number to change is the course's.
                if course.is_some() && e.reason.contains("the ground") {
                    e.reason +=
                        &format!("; raise the course's start.wheel_height_m (now {wheel_h} m)");
                }
                e
            }),
            StartCondition::Level { airspeed_kt } => trimmed(
                airspeed_kt * crate::io::units::MPS_PER_KT,
                LEVEL_START_WHEEL_HEIGHT_M,
            ),
            StartCondition::Trim(req) => {
                let t = trim(heli, req, env)?;
                Ok(Start {
                    state: t.state,
                    inputs: t.inputs,
                    reference: t.inputs,
                })
            }
            StartCondition::Exact { state, inputs } => Ok(Start {
                state: **state,
                inputs: *inputs,
                reference: *inputs,
            }),
        }
    }
}

//! `SceneSnapshot`: the plain data one frame is drawn from (no wgpu types; f64 as the dynamics uses).

use crate::render::RenderError;
use crate::world::course::Course;
use std::fmt;
use std::str::FromStr;

/// Everything needed to draw one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSnapshot {
    /// The aircraft.
    pub helicopter: HelicopterPose,
    /// The MTE course to draw, if any.
    pub course: Option<Course>,
    /// Which camera.
    pub camera: CameraKind,
    /// Draw the per-component force arrows.
    pub show_forces: bool,
    /// Simulation time (s); animates nothing by itself (the blades follow `rotor.azimuth_rad`).
    pub time_s: f64,
    /// What the cockpit instruments read (drawn in the cockpit camera; `None`: blank faces).
    pub instruments: Option<crate::viz::instruments::InstrumentReadings>,
}

/// Pose and rotor state of the helicopter.
#[derive(Debug, Clone, PartialEq)]
pub struct HelicopterPose {
    /// CG position in the world NED frame (x north, y east, z down; m). Origin = airfield
    /// origin on the ground; the ground is z = 0, so a hover has negative z.
    pub position_ned: [f64; 3],
    /// Unit quaternion (w, x, y, z) rotating body vectors into NED.
    /// Body axes (Padfield): x forward, y right, z down.
    pub world_from_body: [f64; 4],
    /// Main-rotor flapping and azimuth.
    pub rotor: RotorState,
    /// Force arrows to draw when [`SceneSnapshot::show_forces`] is set.
    pub forces: Vec<ForceArrow>,
}

/// Main-rotor state (Padfield multiblade flapping).
///
/// The tip-path plane is drawn from the flap equation itself,
/// `β(ψ) = β0 + β1c·cos ψ + β1s·sin ψ`, with the azimuth ψ measured from the tail
/// (ψ = 0 blade over the tail boom), increasing anticlockwise seen from above (the UH-60
/// rotor turns anticlockwise), so ψ = 90° is the advancing (right, starboard) side and
/// β > 0 is flap up. Hence, as drawn: **β1c > 0 raises the aft blade and tilts the disc
/// forward**; **β1s > 0 raises the right blade and tilts the disc to the left (port)**.
/// β is measured from the hub plane, which is the shaft normal (shaft tilted 3° forward).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RotorState {
    /// Coning β0 (rad, + up).
    pub beta0_rad: f64,
    /// Longitudinal flapping β1c (rad; see the type docs for the sign).
    pub beta1c_rad: f64,
    /// Lateral flapping β1s (rad; see the type docs for the sign).
    pub beta1s_rad: f64,
    /// Azimuth of blade 1 (rad, from the tail, anticlockwise from above).
    pub azimuth_rad: f64,
}

/// A force acting on one airframe component, drawn as an arrow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceArrow {
    /// Which component (sets the colour).
    pub component: Component,
    /// Point of application in body axes (m, from the CG).
    pub point_body_m: [f64; 3],
    /// Force in body axes (N).
    pub force_body_n: [f64; 3],
}

/// Airframe components that carry a force arrow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Component {
    /// Main rotor (drawn yellow).
    MainRotor,
    /// Tail rotor (drawn orange).
    TailRotor,
    /// Fuselage (drawn white).
    Fuselage,
    /// Horizontal tailplane / stabilator (drawn cyan).
    Tailplane,
    /// Vertical fin (drawn magenta).
    Fin,
    /// Landing gear (drawn red).
    Gear,
}

/// Camera choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CameraKind {
    /// External, behind and above, following the heading.
    #[default]
    Chase,
    /// Pilot eye point (right seat), body-fixed, looking along body x.
    Cockpit,
    /// Fixed observer on the ground beside the course, looking at the helicopter.
    Ground,
}

impl CameraKind {
    /// The next camera in the cycle chase → cockpit → ground → chase (fly's C key).
    pub fn next(self) -> CameraKind {
        match self {
            CameraKind::Chase => CameraKind::Cockpit,
            CameraKind::Cockpit => CameraKind::Ground,
            CameraKind::Ground => CameraKind::Chase,
        }
    }

    /// All camera names, as accepted by `FromStr`.
    pub const NAMES: [&'static str; 3] = ["chase", "cockpit", "ground"];
}

impl FromStr for CameraKind {
    type Err = RenderError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "chase" => Ok(CameraKind::Chase),
            "cockpit" => Ok(CameraKind::Cockpit),
            "ground" => Ok(CameraKind::Ground),
            _ => Err(RenderError::UnknownCamera(s.to_owned())),
        }
    }
}

impl fmt::Display for CameraKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = match self {
            CameraKind::Chase => "chase",
            CameraKind::Cockpit => "cockpit",
            CameraKind::Ground => "ground",
        };
        f.write_str(name)
    }
}

impl HelicopterPose {
    /// A level pose at `position_ned` with the nose on `heading_rad` (clockwise from north).
    pub fn level(position_ned: [f64; 3], heading_rad: f64) -> Self {
        let (s, c) = (0.5 * heading_rad).sin_cos();
        HelicopterPose {
            position_ned,
            world_from_body: [c, 0.0, 0.0, s],
            rotor: RotorState::default(),
            forces: Vec::new(),
        }
    }
}

impl SceneSnapshot {
    /// A scene with the helicopter at `pose`, no course, chase camera, no forces.
    pub fn new(helicopter: HelicopterPose) -> Self {
        SceneSnapshot {
            helicopter,
            course: None,
            camera: CameraKind::Chase,
            show_forces: false,
            time_s: 0.0,
            instruments: None,
        }
    }
}

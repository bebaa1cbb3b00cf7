//! ADS-33 mission-task-element courses: geometry markers and tolerances, loaded from TOML.
//!
//! PURE: no GPU, no clocks. Files live in `assets/courses/*.toml` and are also bundled
//! into the binary with `include_str!`, so [`Course::builtin`] works from any directory.
//!
//! # Frames and units
//! All geometry is in metres in the **world NED frame** (x north, y east, z down), origin
//! at the airfield origin on the ground (ground is z = 0). Positions on the ground are
//! given as `[north_m, east_m]`. Headings are degrees clockwise from north. Where the
//! standard states a distance in feet, the file keeps the feet value alongside (a
//! `_ft` field or a comment), because ADS-33 is written in feet.
//!
//! The same files will carry the MTE scoring definitions (phases, desired/adequate
//! tolerances, time limits); the [`Tolerance`] and [`Phase`] lists are the start of that.

use serde::Deserialize;
use std::fmt;
use std::path::Path;

/// A course file, as parsed (unknown keys are rejected).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Course {
    /// CLI name, e.g. `vertical-remask`.
    pub name: String,
    /// Human title, e.g. "Vertical remask".
    pub title: String,
    /// Where the numbers come from, e.g. `ADS-33E-PRF §3.11.10, recalled, not transcribed`.
    /// Every report that uses the course must show it.
    pub provenance: String,
    /// The MTE objectives in words.
    #[serde(default)]
    pub objectives: String,
    /// Suggested initial hover for this course.
    pub start: StartPoint,
    /// Where a ground observer stands (NED, m; z negative = eye above ground).
    #[serde(default)]
    pub observer_ned_m: Option<[f64; 3]>,
    /// Phases of the manoeuvre, in order (for the later scorer; descriptive for now).
    #[serde(default)]
    pub phases: Vec<Phase>,
    /// Desired/adequate performance tolerances: the scoring criteria.
    #[serde(default)]
    pub tolerances: Vec<Tolerance>,
    /// How the scorer finds the start and end of the manoeuvre, if the course is scored.
    #[serde(default)]
    pub detection: Option<Detection>,
    /// Waypoints the scripted pilot flies, in order, after the start hover.
    #[serde(default)]
    pub route: Vec<Waypoint>,
    /// Things to draw.
    #[serde(default)]
    pub markers: Vec<Marker>,
    /// Where the course's NED origin is on the Earth, `[latitude_deg, longitude_deg,
    /// elevation_m]`, for FlightGear (`--fgfs-out`); default: KSFO.
    #[serde(default)]
    pub geodetic_origin: Option<[f64; 3]>,
    /// The TOML text it was read from (recorded with every run flown on it).
    #[serde(skip)]
    pub source_text: String,
}

/// Suggested initial condition for the MTE.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartPoint {
    /// Position on the ground under the hover point, `[north_m, east_m]`.
    pub ground_ned_m: [f64; 2],
    /// Wheel height above ground (m).
    pub wheel_height_m: f64,
    /// The same height in feet as the standard states it.
    #[serde(default)]
    pub wheel_height_ft: Option<f64>,
    /// Heading, degrees clockwise from north.
    pub heading_deg: f64,
}

/// One phase of the manoeuvre.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Phase {
    /// Short identifier, e.g. `descend`.
    pub name: String,
    /// What the pilot does.
    pub description: String,
}

/// How a tolerance bounds its quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Bound {
    /// |value − reference| ≤ limit throughout the window.
    PlusMinus,
    /// value ≤ limit throughout the window.
    Max,
    /// value ≥ limit throughout the window.
    Min,
    /// The largest value in the window must reach the limit (aggressiveness: max ≥ limit).
    ReachesAbove,
    /// The smallest value in the window must reach the limit (min ≤ limit).
    ReachesBelow,
}

/// A signal the scorer derives from the recorded state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Signal {
    /// CG north position (m).
    NorthM,
    /// CG east position (m).
    EastM,
    /// Height of the wheels above flat ground (m).
    WheelHeightM,
    /// Heading (deg, clockwise from north, wrapped to ±180 about the reference).
    HeadingDeg,
    /// Pitch attitude (deg, nose up +).
    PitchDeg,
    /// Roll attitude (deg, right wing down +).
    RollDeg,
    /// Horizontal ground speed (kt).
    GroundSpeedKt,
    /// Manoeuvre time from detected start to detected end (s); the window is ignored.
    ManeuverTimeS,
}

/// Which part of the run a tolerance applies to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Window {
    /// From the detected start to the detected end of the manoeuvre.
    #[default]
    Maneuver,
    /// The stabilised hover after the detected end (`detection.final_hover_s` long).
    FinalHover,
    /// From the detected start to the end of the final hover.
    ManeuverAndFinalHover,
}

/// How the scorer detects the manoeuvre (all distances m, speeds m/s, times s).
///
/// Start: the **last** time the aircraft leaves the start box (±`start_box_m` horizontally and
/// vertically around its first recorded hover position) before the end is reached, so a pilot
/// who hesitates, drifts out and back, or pauses inside the box does not start the clock.
/// End: the first time the aircraft is inside the end box (horizontal distance to
/// `end_ground_ned_m` ≤ `end_box_m`, |wheel height − `end_wheel_height_m`| ≤ `end_height_box_m`)
/// with ground speed and vertical speed below `stabilized_speed_m_s`, and stays so for
/// `stabilized_for_s`; the end time is the start of that stretch.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Detection {
    /// Half-size of the start box (m).
    pub start_box_m: f64,
    /// End hover point on the ground `[north_m, east_m]`.
    pub end_ground_ned_m: [f64; 2],
    /// End hover wheel height (m).
    pub end_wheel_height_m: f64,
    /// Horizontal radius of the end box (m).
    pub end_box_m: f64,
    /// Vertical half-size of the end box (m).
    pub end_height_box_m: f64,
    /// Speed below which the hover counts as stabilised (m/s).
    pub stabilized_speed_m_s: f64,
    /// How long the stabilised hover must last (s).
    pub stabilized_for_s: f64,
    /// Length of the final-hover window after the end (s).
    pub final_hover_s: f64,
}

/// A point of the scripted pilot's route.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Waypoint {
    /// Phase name while flying to this point (e.g. `remask`).
    pub phase: String,
    /// Target on the ground `[north_m, east_m]`.
    pub ground_ned_m: [f64; 2],
    /// Target wheel height (m).
    pub wheel_height_m: f64,
    /// Horizontal speed limit on the way (m/s).
    #[serde(default = "default_route_speed")]
    pub max_speed_m_s: f64,
    /// Climb/descent rate limit on the way (m/s).
    #[serde(default = "default_route_climb")]
    pub max_climb_rate_m_s: f64,
    /// Start the next leg when within this distance (m, horizontal and vertical).
    #[serde(default = "default_route_capture")]
    pub capture_m: f64,
}

fn default_route_speed() -> f64 {
    5.0
}
fn default_route_climb() -> f64 {
    2.0
}
fn default_route_capture() -> f64 {
    1.0
}

/// A desired/adequate performance tolerance.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// What is measured, e.g. `longitudinal_position`, `heading`, `completion_time`.
    pub quantity: String,
    /// How the limit applies.
    pub bound: Bound,
    /// Unit of `desired`/`adequate`: `m`, `deg`, `s`.
    pub unit: String,
    /// Desired-performance limit.
    pub desired: f64,
    /// Adequate-performance limit.
    pub adequate: f64,
    /// Desired limit in feet, where the standard gives feet.
    #[serde(default)]
    pub desired_ft: Option<f64>,
    /// Adequate limit in feet, where the standard gives feet.
    #[serde(default)]
    pub adequate_ft: Option<f64>,
    /// Free-text note (reference line, when it applies).
    #[serde(default)]
    pub note: String,
    /// The signal the limit applies to; `None`: descriptive only (not scored).
    #[serde(default)]
    pub signal: Option<Signal>,
    /// Reference value for `plus_minus` (same unit as the signal).
    #[serde(default)]
    pub reference: f64,
    /// Where in the run the limit applies.
    #[serde(default)]
    pub window: Window,
}

/// Named marker colours (sRGB); the renderer maps them to linear colours.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MarkerColor {
    /// White.
    White,
    /// Safety red.
    Red,
    /// Day-glo orange.
    Orange,
    /// Yellow.
    Yellow,
    /// Bright green.
    Green,
    /// Blue.
    Blue,
    /// Black.
    Black,
    /// Dark foliage green (tree lines, masks).
    Tree,
}

/// A typed object to draw. All positions NED metres (see the module docs).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Marker {
    /// A vertical pole standing on the ground, optionally banded at given heights.
    Pole {
        /// Foot of the pole `[north_m, east_m]`.
        ground_ned_m: [f64; 2],
        /// Height (m).
        height_m: f64,
        /// Radius (m).
        #[serde(default = "default_pole_radius")]
        radius_m: f64,
        /// Main colour.
        color: MarkerColor,
        /// Heights above ground (m) of contrasting 0.5 m bands (e.g. the target wheel heights).
        #[serde(default)]
        bands_m: Vec<f64>,
    },
    /// A flat rectangular board on two legs, facing `facing_deg`.
    Board {
        /// Point on the ground under the board centre `[north_m, east_m]`.
        ground_ned_m: [f64; 2],
        /// Height of the bottom edge above ground (m).
        bottom_m: f64,
        /// Board width (m).
        width_m: f64,
        /// Board height (m).
        height_m: f64,
        /// Direction the board face points to, degrees clockwise from north.
        facing_deg: f64,
        /// Board colour.
        color: MarkerColor,
        /// Colour of a centred target square (desired box), if any.
        #[serde(default)]
        target_color: Option<MarkerColor>,
        /// Side of the target square (m).
        #[serde(default)]
        target_size_m: Option<f64>,
    },
    /// A painted line on the ground.
    Line {
        /// Start `[north_m, east_m]`.
        from_ned_m: [f64; 2],
        /// End `[north_m, east_m]`.
        to_ned_m: [f64; 2],
        /// Width (m).
        width_m: f64,
        /// Colour.
        color: MarkerColor,
    },
    /// A wall or mask (tree line) standing on the ground between two points.
    Wall {
        /// Start `[north_m, east_m]`.
        from_ned_m: [f64; 2],
        /// End `[north_m, east_m]`.
        to_ned_m: [f64; 2],
        /// Height (m).
        height_m: f64,
        /// Thickness (m).
        thickness_m: f64,
        /// Colour.
        color: MarkerColor,
    },
    /// A gate: two poles and a crossbar, centred on a point, across `heading_deg`.
    Gate {
        /// Centre of the gate on the ground `[north_m, east_m]`.
        ground_ned_m: [f64; 2],
        /// Direction of travel through the gate, degrees clockwise from north.
        heading_deg: f64,
        /// Distance between the poles (m).
        width_m: f64,
        /// Pole height (m).
        height_m: f64,
        /// Colour.
        color: MarkerColor,
    },
    /// A traffic cone.
    Cone {
        /// Position `[north_m, east_m]`.
        ground_ned_m: [f64; 2],
        /// Height (m).
        #[serde(default = "default_cone_height")]
        height_m: f64,
        /// Colour.
        color: MarkerColor,
    },
}

fn default_pole_radius() -> f64 {
    0.15
}

fn default_cone_height() -> f64 {
    0.9
}

/// Why a course could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum CourseError {
    /// The file could not be read (or is too large, or not text). Not a `source`: the
    /// message holds it already (a chain printer would repeat it).
    #[error("cannot read the course file: {0}")]
    Read(crate::io::files::FileError),
    /// The TOML was malformed or did not match the schema.
    #[error("invalid course file {source_name}: {message}")]
    Parse {
        /// File name or built-in name.
        source_name: String,
        /// The TOML error (names the key and line).
        message: String,
    },
    /// The contents parsed but make no sense.
    #[error("invalid course file {source_name}: {message}")]
    Invalid {
        /// File name or built-in name.
        source_name: String,
        /// What is wrong.
        message: String,
    },
    /// No built-in course has this name.
    #[error("unknown course '{name}'; valid names: {}", valid.join(", "))]
    Unknown {
        /// The requested name.
        name: String,
        /// The valid names.
        valid: Vec<&'static str>,
    },
}

/// The bundled course files: (CLI name, file name, contents).
const BUILTIN: [(&str, &str, &str); 3] = [
    (
        "vertical-remask",
        "assets/courses/vertical_remask.toml",
        include_str!("../../assets/courses/vertical_remask.toml"),
    ),
    (
        "accel-decel",
        "assets/courses/accel_decel.toml",
        include_str!("../../assets/courses/accel_decel.toml"),
    ),
    (
        "hover",
        "assets/courses/hover.toml",
        include_str!("../../assets/courses/hover.toml"),
    ),
];

impl Course {
    /// The names accepted by [`Course::builtin`].
    pub fn builtin_names() -> Vec<&'static str> {
        BUILTIN.iter().map(|(name, _, _)| *name).collect()
    }

    /// A bundled course by CLI name (`vertical-remask`, `accel-decel`, `hover`).
    pub fn builtin(name: &str) -> Result<Course, CourseError> {
        let (_, file, text) =
            BUILTIN
                .iter()
                .find(|(n, _, _)| *n == name)
                .ok_or_else(|| CourseError::Unknown {
                    name: name.to_owned(),
                    valid: Course::builtin_names(),
                })?;
        Course::from_toml_str(text, file)
    }

    /// Load a course file from disk.
    pub fn load(path: &Path) -> Result<Course, CourseError> {
        Self::load_file(path)
    }

    /// A built-in course by name, or a course file (a name ending in `.toml` or an existing
    /// path).
    pub fn by_name_or_file(name: &str) -> Result<Course, CourseError> {
        if name.ends_with(".toml") || Path::new(name).exists() {
            Self::load_file(Path::new(name))
        } else {
            Self::builtin(name)
        }
    }

    fn load_file(path: &Path) -> Result<Course, CourseError> {
        let text = crate::io::files::read_text_limited(
            path,
            "a course file",
            crate::io::files::TEXT_FILE_LIMIT,
        )?;
        Course::from_toml_str(&text, &path.display().to_string())
    }

    /// Parse a course from TOML text; `source_name` names the file in error messages.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Course, CourseError> {
        // Before the schema, every value at once: numbers finite and of airfield size, points
        // with their number of coordinates.
        // (The numbers first, all of them: a point holding an infinity names the infinity.)
        if let Ok(table) = toml::from_str::<toml::Table>(text).map(toml::Value::Table)
            && let Some(message) = first_in(&table, "", &|key, _, v| bad_number(key, v))
                .or_else(|| first_in(&table, "", &bad_point_length))
        {
            return Err(CourseError::Invalid {
                source_name: source_name.to_owned(),
                message,
            });
        }
        let mut course: Course = toml::from_str(text).map_err(|e| CourseError::Parse {
            source_name: source_name.to_owned(),
            message: crate::io::files::excerpt(&e.to_string(), 600),
        })?;
        course.source_text = text.to_owned();
        course.validate().map_err(|message| CourseError::Invalid {
            source_name: source_name.to_owned(),
            message,
        })?;
        Ok(course)
    }

    fn validate(&self) -> Result<(), String> {
        for t in &self.tolerances {
            let ordered = match t.bound {
                Bound::PlusMinus | Bound::Max | Bound::ReachesBelow => t.desired <= t.adequate,
                Bound::Min | Bound::ReachesAbove => t.desired >= t.adequate,
            };
            if t.signal.is_some() && self.detection.is_none() {
                return Err(format!(
                    "tolerance '{}' has a signal but the course has no [detection]",
                    t.quantity
                ));
            }
            if ![t.desired, t.adequate, t.reference]
                .iter()
                .all(|v| v.is_finite())
            {
                return Err(format!(
                    "tolerance '{}': limits must be finite numbers",
                    t.quantity
                ));
            }
            if !ordered {
                return Err(format!(
                    "tolerance '{}': desired {} must be inside adequate {}",
                    t.quantity, t.desired, t.adequate
                ));
            }
            // A ± band is a half-width: at or below zero every sample would fail it (and a
            // negative desired band graded a sample inside the real one as adequate).
            if t.bound == Bound::PlusMinus && t.desired <= 0.0 {
                return Err(format!(
                    "tolerance '{}' (plus_minus): desired = {} must be > 0 (a half-width in {})",
                    t.quantity, t.desired, t.unit
                ));
            }
        }
        if let Some(d) = &self.detection {
            for (key, v, strict, unit) in [
                ("start_box_m", d.start_box_m, true, "m"),
                ("end_box_m", d.end_box_m, true, "m"),
                ("end_height_box_m", d.end_height_box_m, true, "m"),
                ("stabilized_speed_m_s", d.stabilized_speed_m_s, true, "m/s"),
                ("stabilized_for_s", d.stabilized_for_s, false, "s"),
                ("final_hover_s", d.final_hover_s, true, "s"),
            ] {
                if v < 0.0 || (strict && v == 0.0) {
                    let rel = if strict { ">" } else { ">=" };
                    return Err(format!("detection.{key} = {v}: must be {rel} 0 ({unit})"));
                }
            }
        }
        for (i, w) in self.route.iter().enumerate() {
            for (key, v, unit) in [
                ("max_speed_m_s", w.max_speed_m_s, "m/s"),
                ("max_climb_rate_m_s", w.max_climb_rate_m_s, "m/s"),
                ("capture_m", w.capture_m, "m"),
            ] {
                if v <= 0.0 {
                    return Err(format!(
                        "route[{i}].{key} = {v}: must be > 0 ({unit}; the scripted pilot \
                         flies the leg at up to this)"
                    ));
                }
            }
            if w.wheel_height_m < 0.0 {
                return Err(format!(
                    "route[{i}].wheel_height_m = {}: must be >= 0 (m above the ground)",
                    w.wheel_height_m
                ));
            }
        }
        // The start is a trimmed hover: with the wheels on or in the ground the trim has no
        // solution, and that error would not say which number to change.
        if self.start.wheel_height_m > 1000.0 {
            return Err(format!(
                "start.wheel_height_m = {}: an MTE course starts near the ground (at most 1000 m)",
                self.start.wheel_height_m
            ));
        }
        if self.start.wheel_height_m <= 0.0 {
            return Err(format!(
                "start.wheel_height_m = {}: the run starts in a hover, so give a wheel height \
                 above the ground (> 0 m)",
                self.start.wheel_height_m
            ));
        }
        for (i, m) in self.markers.iter().enumerate() {
            if let Some(bad) = m.first_non_positive_size() {
                return Err(format!("markers[{i}]: {bad} must be > 0"));
            }
        }
        Ok(())
    }
}

impl Marker {
    fn first_non_positive_size(&self) -> Option<&'static str> {
        let sizes: &[(&'static str, f64)] = match self {
            Marker::Pole {
                height_m, radius_m, ..
            } => &[("height_m", *height_m), ("radius_m", *radius_m)],
            Marker::Board {
                width_m, height_m, ..
            } => &[("width_m", *width_m), ("height_m", *height_m)],
            Marker::Line { width_m, .. } => &[("width_m", *width_m)],
            Marker::Wall {
                height_m,
                thickness_m,
                ..
            } => &[("height_m", *height_m), ("thickness_m", *thickness_m)],
            Marker::Gate {
                width_m, height_m, ..
            } => &[("width_m", *width_m), ("height_m", *height_m)],
            Marker::Cone { height_m, .. } => &[("height_m", *height_m)],
        };
        sizes
            .iter()
            .find(|(_, v)| !(*v > 0.0 && v.is_finite()))
            .map(|(k, _)| *k)
    }
}

/// Largest magnitude of any number in a course file (m, s or deg): 100 km, far beyond any
/// course, and small enough for the obstacle grid.
pub const MAX_COURSE_NUMBER: f64 = 1e5;

/// The first `Some` of `visit(key path, key, value)` over every value of `v` (depth first, in
/// the file's order; an array element's path is `key[i]` and its key the array's).
fn first_in<T>(
    v: &toml::Value,
    at: &str,
    visit: &impl Fn(&str, &str, &toml::Value) -> Option<T>,
) -> Option<T> {
    let name = at.rsplit('.').next().unwrap_or(at);
    let name = name.split('[').next().unwrap_or(name);
    if let Some(found) = visit(at, name, v) {
        return Some(found);
    }
    match v {
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| first_in(x, &format!("{at}[{i}]"), visit)),
        toml::Value::Table(t) => t.iter().find_map(|(k, x)| {
            let key = if at.is_empty() {
                k.clone()
            } else {
                format!("{at}.{k}")
            };
            first_in(x, &key, visit)
        }),
        _ => None,
    }
}

/// A number that is NaN or beyond ±[`MAX_COURSE_NUMBER`], with what to do.
fn bad_number(key: &str, v: &toml::Value) -> Option<String> {
    let x = match v {
        toml::Value::Float(x) if x.is_nan() || x.abs() > MAX_COURSE_NUMBER => *x,
        toml::Value::Integer(i) if i.unsigned_abs() > MAX_COURSE_NUMBER as u64 => *i as f64,
        _ => return None,
    };
    Some(format!(
        "{key} = {x}: every number in a course file must be finite and within ±{MAX_COURSE_NUMBER} (m, s, deg)"
    ))
}

/// A point with the wrong number of coordinates: `observer_ned_m` is a point in space (3),
/// every other `*_ned_m` a point on the ground, `[north_m, east_m]` (2). The schema's
/// fixed-size arrays would read the first two of three and ignore the rest.
fn bad_point_length(key: &str, name: &str, v: &toml::Value) -> Option<String> {
    let toml::Value::Array(a) = v else {
        return None;
    };
    if !name.ends_with("_ned_m") || key.ends_with(']') {
        return None;
    }
    let (n, what) = if name == "observer_ned_m" {
        (3, "[north_m, east_m, down_m]")
    } else {
        (2, "[north_m, east_m]")
    };
    (a.len() != n).then(|| format!("{key} has {} numbers: give {what}", a.len()))
}

impl From<crate::io::files::FileError> for CourseError {
    fn from(e: crate::io::files::FileError) -> Self {
        CourseError::Read(e)
    }
}

impl fmt::Display for Course {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({}; {})", self.title, self.name, self.provenance)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_loads_and_matches_its_file_on_disk() {
        for (name, file, text) in BUILTIN {
            let c = Course::builtin(name).unwrap();
            assert_eq!(c.name, name, "{file}: name field must equal the CLI name");
            assert!(c.provenance.contains("recalled, not transcribed"));
            assert!(!c.markers.is_empty(), "{file} has no markers");
            let disk = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(file));
            assert_eq!(disk.unwrap(), text);
        }
    }

    #[test]
    fn every_file_in_assets_courses_loads() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/courses");
        let mut n = 0;
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                Course::load(&path).unwrap_or_else(|e| panic!("{e}"));
                n += 1;
            }
        }
        assert!(n >= 3);
    }

    #[test]
    fn unknown_name_lists_valid_names() {
        let msg = Course::builtin("slalom").unwrap_err().to_string();
        assert!(msg.contains("slalom"), "{msg}");
        for n in ["vertical-remask", "accel-decel", "hover"] {
            assert!(msg.contains(n), "{msg}");
        }
    }

    #[test]
    fn bad_file_error_names_file_and_key() {
        let text = BUILTIN[0].2.replace("provenance", "provenanse");
        let msg = Course::from_toml_str(&text, "x/bad.toml")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("x/bad.toml"), "{msg}");
        assert!(msg.contains("provenanse"), "{msg}");

        let text = BUILTIN[0]
            .2
            .replacen("height_m = 15.24", "height_m = -1", 1);
        assert_ne!(text, BUILTIN[0].2, "test edit must change the file");
        let msg = Course::from_toml_str(&text, "y.toml")
            .unwrap_err()
            .to_string();
        assert!(msg.contains("y.toml") && msg.contains("height_m"), "{msg}");
    }

    #[test]
    fn nonsense_detection_route_and_band_values_are_refused_by_name() {
        // `hover.toml` edited one number at a time: each was accepted and flew or scored
        // wrongly (a negative desired band graded a sample inside the real one adequate).
        let hover = BUILTIN[2].2;
        assert!(Course::from_toml_str(hover, "hover.toml").is_ok());
        for (from, to, key) in [
            ("desired = 0.91", "desired = -1.0", "desired = -1"),
            (
                "start_box_m = 1.52",
                "start_box_m = 0",
                "detection.start_box_m",
            ),
            (
                "final_hover_s = 30.0",
                "final_hover_s = 0",
                "detection.final_hover_s",
            ),
            (
                "max_speed_m_s = 4.6",
                "max_speed_m_s = -4.6",
                "route[0].max_speed_m_s",
            ),
            ("capture_m = 0.3", "capture_m = 0", "route[0].capture_m"),
            (
                "ground_ned_m = [0.0, 0.0]\nwheel_height_m = 3.05",
                "ground_ned_m = [0.0, 0.0, 1.0]\nwheel_height_m = 3.05",
                "route[0].ground_ned_m has 3 numbers",
            ),
        ] {
            let text = hover.replacen(from, to, 1);
            assert_ne!(text, hover, "the edit {from} must change the file");
            let msg = Course::from_toml_str(&text, "h.toml")
                .unwrap_err()
                .to_string();
            assert!(msg.contains("h.toml") && msg.contains(key), "{to}: {msg}");
        }
    }

    #[test]
    fn missing_file_names_path() {
        let msg = Course::load(Path::new("/nonexistent/c.toml"))
            .unwrap_err()
            .to_string();
        assert!(msg.contains("/nonexistent/c.toml"), "{msg}");
    }

    #[test]
    fn remask_keeps_ads33_numbers_in_both_units() {
        let c = Course::builtin("vertical-remask").unwrap();
        let lon = c
            .tolerances
            .iter()
            .find(|t| t.quantity == "longitudinal_position")
            .unwrap();
        assert_eq!((lon.desired_ft, lon.adequate_ft), (Some(10.0), Some(20.0)));
        assert!((lon.desired - 10.0 * 0.3048).abs() < 0.01);
        assert!((lon.adequate - 20.0 * 0.3048).abs() < 0.01);
        let wall = c
            .markers
            .iter()
            .find_map(|m| match m {
                Marker::Wall {
                    from_ned_m,
                    to_ned_m,
                    height_m,
                    ..
                } => Some((*from_ned_m, *to_ned_m, *height_m)),
                _ => None,
            })
            .unwrap();
        let len = ((wall.1[0] - wall.0[0]).powi(2) + (wall.1[1] - wall.0[1]).powi(2)).sqrt();
        assert!(len >= 121.9, "mask must be ≥ 400 ft long, is {len} m");
        assert!((wall.2 - 15.24).abs() < 0.1, "mask ~50 ft high");
    }
}

//! Automatic scoring of ADS-33 mission-task-element runs (pure): phase detection and
//! desired/adequate results per criterion, driven only by the course file.
//!
//! The scorer knows no course-specific number: every limit, reference, window and detection
//! threshold comes from [`Course::tolerances`] and [`Course::detection`].

use serde::Serialize;

use crate::world::course::{Bound, Course, Detection, Signal, Tolerance, Window};

/// One sample of the flown trajectory (SI, world NED).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub time_s: f64,
    /// North position of the CG (m).
    pub north_m: f64,
    /// East position of the CG (m).
    pub east_m: f64,
    /// Wheel height above flat ground (m).
    pub wheel_height_m: f64,
    /// Heading ψ (rad).
    pub heading_rad: f64,
    /// Pitch θ (rad).
    pub pitch_rad: f64,
    /// Roll φ (rad).
    pub roll_rad: f64,
    /// Velocity, world NED (m/s).
    pub velocity_ned: [f64; 3],
}

impl Sample {
    /// The sample of a dynamics state whose wheels are `wheel_height_m` above the ground.
    pub fn from_state(state: &crate::model::State, wheel_height_m: f64) -> Self {
        let (roll, pitch, yaw) = state.euler();
        let v = state.velocity_ned();
        Self {
            time_s: state.time,
            north_m: state.position_ned.x,
            east_m: state.position_ned.y,
            wheel_height_m,
            heading_rad: yaw,
            pitch_rad: pitch,
            roll_rad: roll,
            velocity_ned: [v.x, v.y, v.z],
        }
    }
}

/// Desired / adequate / not adequate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Rating {
    /// Within the desired limit.
    Desired,
    /// Within the adequate limit only.
    Adequate,
    /// Outside the adequate limit.
    NotAdequate,
}

impl std::fmt::Display for Rating {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Rating::Desired => "desired",
            Rating::Adequate => "adequate",
            Rating::NotAdequate => "not_adequate",
        })
    }
}

/// The result of one criterion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriterionResult {
    /// Criterion name (the course's `quantity`).
    pub name: String,
    /// Unit of the limits and the worst value.
    pub unit: String,
    /// Desired limit.
    pub limit_desired: f64,
    /// Adequate limit.
    pub limit_adequate: f64,
    /// The worst value in the window (for `plus_minus` the largest deviation; for the
    /// `reaches_*` bounds the value closest to the limit that was reached).
    pub worst: f64,
    /// Time of the worst value (s).
    pub at_s: f64,
    /// The rating.
    pub result: Rating,
}

/// The whole score of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Score {
    /// Course name.
    pub course: String,
    /// Where the course's numbers come from (must be shown with every report).
    pub provenance: String,
    /// Detected start of the manoeuvre (s).
    pub start_s: f64,
    /// Detected end (s), if the end hover was reached.
    pub end_s: Option<f64>,
    /// Per criterion.
    pub criteria: Vec<CriterionResult>,
    /// The worst rating over all criteria.
    pub overall: Rating,
    /// Remarks (incomplete run, short final hover, ...).
    pub notes: Vec<String>,
}

/// Why a run could not be scored.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScoreError {
    /// The course defines no detection.
    #[error("course '{0}' has no [detection] section: it cannot be scored yet")]
    NotScoreable(String),
    /// Too few samples.
    #[error("the run has {0} samples; at least 2 are needed")]
    TooShort(usize),
    /// A sample is not finite.
    #[error("sample {index} (t = {time_s} s) holds a non-finite value")]
    NonFinite {
        /// Index of the sample.
        index: usize,
        /// Its time.
        time_s: f64,
    },
    /// The aircraft never left the start box.
    #[error("the manoeuvre never started: the aircraft stayed within ±{0} m of its initial hover")]
    NeverStarted(f64),
}

fn wrap_deg(a: f64) -> f64 {
    (a + 180.0).rem_euclid(360.0) - 180.0
}

fn horizontal_speed(s: &Sample) -> f64 {
    s.velocity_ned[0].hypot(s.velocity_ned[1])
}

/// Whether `s` is outside the start box around the first sample `s0` ([`Detection`]).
fn outside_start(d: &Detection, s0: &Sample, s: &Sample) -> bool {
    (s.north_m - s0.north_m).abs() > d.start_box_m
        || (s.east_m - s0.east_m).abs() > d.start_box_m
        || (s.wheel_height_m - s0.wheel_height_m).abs() > d.start_box_m
}

/// Whether `s` is stabilised inside the end box ([`Detection`]).
fn in_end(d: &Detection, s: &Sample) -> bool {
    (s.north_m - d.end_ground_ned_m[0]).hypot(s.east_m - d.end_ground_ned_m[1]) <= d.end_box_m
        && (s.wheel_height_m - d.end_wheel_height_m).abs() <= d.end_height_box_m
        && horizontal_speed(s) < d.stabilized_speed_m_s
        && s.velocity_ned[2].abs() < d.stabilized_speed_m_s
}

/// Start and end of the manoeuvre (indices), see [`Detection`].
pub fn detect(d: &Detection, samples: &[Sample]) -> Result<(usize, Option<usize>), ScoreError> {
    let s0 = samples[0];
    let outside_start = |s: &Sample| outside_start(d, &s0, s);
    let in_end = |s: &Sample| in_end(d, s);
    // End: first stretch of stabilised samples inside the end box lasting stabilized_for_s.
    let mut end = None;
    let mut run_start: Option<usize> = None;
    for (i, s) in samples.iter().enumerate() {
        if in_end(s) && outside_start(s) {
            let k = *run_start.get_or_insert(i);
            if s.time_s - samples[k].time_s >= d.stabilized_for_s {
                end = Some(k);
                break;
            }
        } else {
            run_start = None;
        }
    }
    let search_to = end.unwrap_or(samples.len() - 1);
    // Start: the last exit from the start box before the end.
    let mut start = None;
    for i in 1..=search_to {
        if outside_start(&samples[i]) && !outside_start(&samples[i - 1]) {
            start = Some(i);
        }
    }
    let start = start.ok_or(ScoreError::NeverStarted(d.start_box_m))?;
    Ok((start, end))
}

/// The value of `sig` in sample `s`, in the signal's unit (deg, m, kt, s); a heading is
/// unwrapped to within ±180° of `reference`.
pub fn signal_value(sig: Signal, s: &Sample, reference: f64) -> f64 {
    match sig {
        Signal::NorthM => s.north_m,
        Signal::EastM => s.east_m,
        Signal::WheelHeightM => s.wheel_height_m,
        Signal::HeadingDeg => reference + wrap_deg(s.heading_rad.to_degrees() - reference),
        Signal::PitchDeg => s.pitch_rad.to_degrees(),
        Signal::RollDeg => s.roll_rad.to_degrees(),
        Signal::GroundSpeedKt => horizontal_speed(s) / crate::io::units::MPS_PER_KT,
        Signal::ManeuverTimeS => s.time_s,
    }
}

fn rate(bound: Bound, worst: f64, desired: f64, adequate: f64) -> Rating {
    let within = |limit: f64| match bound {
        Bound::PlusMinus | Bound::Max | Bound::ReachesBelow => worst <= limit,
        Bound::Min | Bound::ReachesAbove => worst >= limit,
    };
    if within(desired) {
        Rating::Desired
    } else if within(adequate) {
        Rating::Adequate
    } else {
        Rating::NotAdequate
    }
}

/// Whether tolerance `t` applies at `time_s` of a manoeuvre detected from `start_s` to `end_s`
/// (`final_hover_s`: the course's final-hover length).
pub fn applies_at(
    t: &Tolerance,
    time_s: f64,
    start_s: f64,
    end_s: Option<f64>,
    final_hover_s: f64,
) -> bool {
    let end = end_s.unwrap_or(f64::INFINITY);
    match t.window {
        Window::Maneuver => time_s >= start_s && time_s <= end,
        Window::FinalHover => time_s >= end && time_s <= end + final_hover_s,
        Window::ManeuverAndFinalHover => time_s >= start_s && time_s <= end + final_hover_s,
    }
}

/// Each plus/minus criterion of `course` that applies at `s` (manoeuvre from `start_s` to
/// `end_s`) with its current deviation and instantaneous rating: the HUD's live status.
pub fn live_criteria(
    course: &Course,
    start_s: f64,
    end_s: Option<f64>,
    s: &Sample,
) -> Vec<(String, String, Rating)> {
    let final_s = course.detection.as_ref().map_or(0.0, |d| d.final_hover_s);
    course
        .tolerances
        .iter()
        .filter(|t| applies_at(t, s.time_s, start_s, end_s, final_s))
        .filter_map(|t| {
            let v = signal_value(t.signal?, s, t.reference);
            let rating = instantaneous_rating(t, v)?;
            Some((
                t.quantity.replace('_', " "),
                format!("{:+.1} {}", v - t.reference, t.unit),
                rating,
            ))
        })
        .collect()
}

/// The manoeuvre's start and end found while it is flown, one sample at a time, with the same
/// boxes and thresholds as [`detect`]: after the last sample, `start_s` and `end_s` equal
/// the scorer's. The start is the latest exit from the start box (a hesitating pilot restarts
/// the clock); the end, once found, freezes both.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LiveDetector {
    first: Option<Sample>,
    was_outside: bool,
    run_start: Option<f64>,
    /// Latest exit from the start box (s).
    pub start_s: Option<f64>,
    /// Start of the stabilised stretch in the end box (s), once it has lasted long enough.
    pub end_s: Option<f64>,
}

impl LiveDetector {
    /// Feeds the next sample (in time order).
    pub fn update(&mut self, d: &Detection, s: &Sample) {
        if self.end_s.is_some() {
            return;
        }
        let s0 = *self.first.get_or_insert(*s);
        let outside = outside_start(d, &s0, s);
        if outside && !self.was_outside {
            self.start_s = Some(s.time_s);
        }
        self.was_outside = outside;
        if in_end(d, s) && outside {
            let k = *self.run_start.get_or_insert(s.time_s);
            if s.time_s - k >= d.stabilized_for_s {
                self.end_s = Some(k);
            }
        } else {
            self.run_start = None;
        }
    }
}

/// The instantaneous rating of value `v` against a plus/minus tolerance; `None` for the other
/// bounds, which only make sense over a whole window.
pub fn instantaneous_rating(t: &Tolerance, v: f64) -> Option<Rating> {
    (t.bound == Bound::PlusMinus)
        .then(|| rate(t.bound, (v - t.reference).abs(), t.desired, t.adequate))
}

impl Score {
    /// The score as a text table: course, manoeuvre times, one line per criterion (limits,
    /// worst value, when, result, unit), notes, the pilot `ratings` and the overall result.
    pub fn to_table(&self, ratings: &[&str]) -> String {
        use std::fmt::Write;
        let mut t = String::new();
        let _ = writeln!(t, "course: {}  (values: {})", self.course, self.provenance);
        let _ = match self.end_s {
            Some(e) => writeln!(
                t,
                "manoeuvre: start {:.2} s, end {:.2} s ({:.2} s)",
                self.start_s,
                e,
                e - self.start_s
            ),
            None => writeln!(t, "manoeuvre: start {:.2} s, end not reached", self.start_s),
        };
        let _ = writeln!(
            t,
            "{:<24} {:>10} {:>10} {:>12} {:>8}  result",
            "criterion", "desired", "adequate", "worst", "at (s)"
        );
        for c in &self.criteria {
            let _ = writeln!(
                t,
                "{:<24} {:>10.2} {:>10.2} {:>12.2} {:>8.2}  {}   [{}]",
                c.name, c.limit_desired, c.limit_adequate, c.worst, c.at_s, c.result, c.unit
            );
        }
        for n in &self.notes {
            let _ = writeln!(t, "note: {n}");
        }
        for rt in ratings {
            let _ = writeln!(t, "pilot rating: {rt}");
        }
        let _ = writeln!(t, "overall: {}", self.overall);
        t
    }
}

impl Score {
    /// The score as `format` shows it, with the pilot `ratings` and, when the recording is
    /// not a whole run, why (`incomplete`: in the JSON as `recording_incomplete`).
    pub fn report(
        &self,
        format: crate::io::table::Format,
        ratings: &[&str],
        incomplete: Option<&str>,
    ) -> anyhow::Result<String> {
        use crate::io::table::Format;
        let warning = incomplete.map(|w| format!("warning: the recording is incomplete: {w}\n"));
        Ok(match format {
            Format::Json => {
                let mut v = serde_json::to_value(self)?;
                v["pilot_ratings"] = serde_json::json!(ratings);
                v["recording_incomplete"] = serde_json::json!(incomplete);
                serde_json::to_string_pretty(&v)? + "\n"
            }
            Format::Table => warning.unwrap_or_default() + &self.to_table(ratings),
            Format::Csv => self.to_csv()?,
        })
    }

    /// One CSV row per criterion (header first), then an `overall` row: the criteria columns
    /// of [`Score::to_table`], machine-readable ([`crate::io::csvfile`]).
    pub fn to_csv(&self) -> Result<String, csv::Error> {
        /// A row of the score's CSV (the overall row has only `criterion` and `result`).
        #[derive(Serialize)]
        struct ScoreRow<'a> {
            criterion: &'a str,
            desired: Option<f64>,
            adequate: Option<f64>,
            worst: Option<f64>,
            at_s: Option<f64>,
            result: Rating,
            unit: &'a str,
        }
        let rows = self.criteria.iter().map(|c| ScoreRow {
            criterion: &c.name,
            desired: Some(c.limit_desired),
            adequate: Some(c.limit_adequate),
            worst: Some(c.worst),
            at_s: Some(c.at_s),
            result: c.result,
            unit: &c.unit,
        });
        let overall = ScoreRow {
            criterion: "overall",
            desired: None,
            adequate: None,
            worst: None,
            at_s: None,
            result: self.overall,
            unit: "",
        };
        crate::io::csvfile::write_rows(&[], rows.chain([overall]))
    }
}

/// Scores `samples` (in time order) against `course`.
pub fn score(course: &Course, samples: &[Sample]) -> Result<Score, ScoreError> {
    let d = course
        .detection
        .as_ref()
        .ok_or_else(|| ScoreError::NotScoreable(course.name.clone()))?;
    if samples.len() < 2 {
        return Err(ScoreError::TooShort(samples.len()));
    }
    for (index, s) in samples.iter().enumerate() {
        let v = [
            s.time_s,
            s.north_m,
            s.east_m,
            s.wheel_height_m,
            s.heading_rad,
            s.pitch_rad,
            s.roll_rad,
        ];
        if !v.iter().chain(&s.velocity_ned).all(|x| x.is_finite()) {
            return Err(ScoreError::NonFinite {
                index,
                time_s: s.time_s,
            });
        }
    }
    let (start, end) = detect(d, samples)?;
    let last = samples.len() - 1;
    let mut notes = Vec::new();
    let final_end = match end {
        Some(e) => {
            let t_end = samples[e].time_s + d.final_hover_s;
            let idx = samples
                .iter()
                .position(|s| s.time_s > t_end)
                .map_or(last, |i| i - 1);
            if samples[last].time_s < t_end {
                notes.push(format!(
                    "the record ends {:.1} s into the {:.1} s final hover",
                    samples[last].time_s - samples[e].time_s,
                    d.final_hover_s
                ));
            }
            idx
        }
        None => {
            notes.push(
                "the end hover was never reached and stabilised: the manoeuvre is incomplete"
                    .into(),
            );
            last
        }
    };
    let end_idx = end.unwrap_or(last);
    let mut criteria = Vec::new();
    for t in &course.tolerances {
        let Some(sig) = t.signal else {
            notes.push(format!(
                "criterion '{}' is not scored automatically (no signal in the course file): {}",
                t.quantity, t.note
            ));
            continue;
        };
        let (worst, at_s) = if sig == Signal::ManeuverTimeS {
            match end {
                Some(e) => (samples[e].time_s - samples[start].time_s, samples[e].time_s),
                None => (f64::INFINITY, samples[last].time_s),
            }
        } else {
            let (a, b) = match t.window {
                Window::Maneuver => (start, end_idx),
                Window::FinalHover if end.is_some() => (end_idx, final_end),
                Window::FinalHover => (last, last),
                Window::ManeuverAndFinalHover => (start, final_end),
            };
            let values = samples[a..=b].iter().map(|s| {
                let v = signal_value(sig, s, t.reference);
                (
                    if t.bound == Bound::PlusMinus {
                        (v - t.reference).abs()
                    } else {
                        v
                    },
                    s.time_s,
                )
            });
            let pick_max = matches!(t.bound, Bound::PlusMinus | Bound::Max | Bound::ReachesAbove);
            values
                .reduce(|x, y| {
                    if (pick_max && y.0 > x.0) || (!pick_max && y.0 < x.0) {
                        y
                    } else {
                        x
                    }
                })
                .unwrap_or((f64::NAN, samples[a].time_s))
        };
        let mut result = rate(t.bound, worst, t.desired, t.adequate);
        if t.window == Window::FinalHover && end.is_none() {
            result = Rating::NotAdequate;
        }
        criteria.push(CriterionResult {
            name: t.quantity.clone(),
            unit: t.unit.clone(),
            limit_desired: t.desired,
            limit_adequate: t.adequate,
            worst,
            at_s,
            result,
        });
    }
    let mut overall = criteria
        .iter()
        .map(|c| c.result)
        .max()
        .unwrap_or(Rating::Desired);
    if end.is_none() {
        overall = Rating::NotAdequate;
    }
    Ok(Score {
        course: course.name.clone(),
        provenance: course.provenance.clone(),
        start_s: samples[start].time_s,
        end_s: end.map(|e| samples[e].time_s),
        criteria,
        overall,
        notes,
    })
}

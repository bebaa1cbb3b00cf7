//! A recording washed out offline onto a platform: per step the aircraft cue, the platform
//! command and the cue it delivers, and the figures of merit people report — RMS and peak cue
//! error per axis, false cues (a delivered cue of the opposite sign above the perception
//! threshold), and workspace use per actuator against its limits.

use serde::Serialize;

use super::cues::{Cue, pilot_cue};
use super::platform::{DOF_NAMES, Platform, Pose};
use super::washout::{ClassicalWashout, PlatformCommand};
use crate::model::{G0, Helicopter};
use crate::record::Recording;

/// One washed-out step.
#[derive(Debug, Clone, PartialEq)]
pub struct CueRow {
    /// The aircraft's cue.
    pub aircraft: Cue,
    /// The platform command and what it delivers.
    pub command: PlatformCommand,
    /// Leg lengths (hexapod), m.
    pub legs: Vec<f64>,
}

impl CueRow {
    /// Whether every number of the row is finite (an absurd recording or platform makes the
    /// filters diverge; such a row must not reach a report).
    pub fn is_finite(&self) -> bool {
        let (a, c) = (&self.aircraft, &self.command);
        let vectors = [
            a.specific_force,
            a.angular_rate,
            a.angular_acceleration,
            c.delivered_specific_force,
            c.delivered_angular_rate,
        ];
        vectors.iter().flat_map(|v| v.iter()).all(|x| x.is_finite())
            && a.euler
                .iter()
                .chain(&c.pose)
                .chain(&c.velocity)
                .chain(&c.acceleration)
                .chain(&c.tilt)
                .chain(&self.legs)
                .all(|x| x.is_finite())
    }
}

/// Cue error on one axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisError {
    /// `fx` … `r`.
    pub axis: String,
    /// Unit of the errors.
    pub unit: String,
    /// RMS of aircraft − delivered.
    pub rms_error: f64,
    /// Largest |aircraft − delivered|.
    pub peak_error: f64,
    /// Episodes where the delivered cue is above threshold with the aircraft's opposite sign.
    pub false_cues: usize,
}

/// Use of one actuator or degree of freedom against its limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ActuatorUse {
    /// `surge position`, `leg 3 stroke`, …
    pub name: String,
    /// Unit.
    pub unit: String,
    /// Largest magnitude reached.
    pub peak: f64,
    /// The limit.
    pub limit: f64,
    /// peak / limit.
    pub use_ratio: f64,
}

/// The summary of a washout run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CueReport {
    /// Platform name.
    pub platform: String,
    /// Where its numbers come from.
    pub platform_source: String,
    /// Steps washed out.
    pub steps: usize,
    /// Per cue axis.
    pub axes: Vec<AxisError>,
    /// Per actuator and degree of freedom.
    pub workspace: Vec<ActuatorUse>,
    /// Largest excursion beyond a limit (in that limit's unit; 0 when within).
    pub peak_excursion_over_limit: f64,
    /// Every actuator and degree of freedom within its limits.
    pub within_limits: bool,
    /// Perception thresholds used for false cues (m/s², deg/s).
    pub thresholds: [f64; 2],
}

/// Washes `rec` out onto `platform`: re-evaluates `heli` at every recorded state (in the
/// recorded course's airfield, with the recorded wind, brakes and engines) for the cue.
pub fn wash_recording(
    rec: &Recording,
    heli: &Helicopter,
    platform: &Platform,
) -> Result<(Vec<CueRow>, CueReport), crate::world::course::CourseError> {
    let scenario = rec.scenario()?;
    let mut w = ClassicalWashout::new(&platform.file.washout, rec.meta.row_dt_s());
    let rows: Vec<CueRow> = rec
        .rows
        .iter()
        .map(|r| {
            let env = scenario.environment(r.wind_ned, r.wheel_brake, r.engines_failed);
            let eval = heli.evaluate(&r.state, &r.inputs, &env);
            let aircraft = pilot_cue(heli, &r.state, &eval);
            let command = w.step(&aircraft);
            CueRow {
                aircraft,
                legs: platform.leg_lengths(&command.pose),
                command,
            }
        })
        .collect();
    let report = summarise(&rows, platform, rec.meta.row_dt_s());
    Ok((rows, report))
}

/// The figures of merit of washed-out `rows` (steps of `dt`).
pub fn summarise(rows: &[CueRow], platform: &Platform, dt: f64) -> CueReport {
    let th = &platform.file.perception;
    let thresholds = [th.specific_force_m_s2, th.angular_rate_deg_s];
    let mut axes = Vec::new();
    for i in 0..6 {
        let (unit, threshold, name) = if i < 3 {
            ("m/s^2", thresholds[0], ["fx", "fy", "fz"][i])
        } else {
            ("deg/s", thresholds[1], ["p", "q", "r"][i - 3])
        };
        // Specific force as its change from 1 g (so "sign" means the felt direction).
        let value = |c: &Cue, d: &PlatformCommand| -> (f64, f64) {
            if i < 3 {
                let g = if i == 2 { G0 } else { 0.0 };
                (c.specific_force[i] + g, d.delivered_specific_force[i] + g)
            } else {
                (
                    c.angular_rate[i - 3].to_degrees(),
                    d.delivered_angular_rate[i - 3].to_degrees(),
                )
            }
        };
        let (mut sq, mut peak, mut false_cues, mut in_false) = (0.0, 0.0f64, 0, false);
        for r in rows {
            let (a, d) = value(&r.aircraft, &r.command);
            sq += (a - d) * (a - d);
            peak = peak.max((a - d).abs());
            let wrong = d.abs() > threshold && a * d < 0.0;
            if wrong && !in_false {
                false_cues += 1;
            }
            in_false = wrong;
        }
        axes.push(AxisError {
            axis: name.into(),
            unit: unit.into(),
            rms_error: (sq / rows.len().max(1) as f64).sqrt(),
            peak_error: peak,
            false_cues,
        });
    }
    let mut workspace = Vec::new();
    let peak_of =
        |f: &dyn Fn(&CueRow) -> f64| rows.iter().map(f).fold(0.0f64, |m, x| m.max(x.abs()));
    let unit = |i: usize, base: &str| {
        if i < 3 {
            base.replace('X', "m")
        } else {
            base.replace('X', "deg")
        }
    };
    let shown = |i: usize, x: f64| if i < 3 { x } else { x.to_degrees() };
    for (i, dof) in DOF_NAMES.iter().enumerate() {
        for (what, u, peak, limit) in [
            (
                "position",
                "X",
                peak_of(&|r| r.command.pose[i]),
                platform.position_limit[i],
            ),
            (
                "velocity",
                "X/s",
                peak_of(&|r| r.command.velocity[i]),
                platform.velocity_limit[i],
            ),
            (
                "acceleration",
                "X/s^2",
                peak_of(&|r| r.command.acceleration[i]),
                platform.acceleration_limit[i],
            ),
        ] {
            workspace.push(ActuatorUse {
                name: format!("{dof} {what}"),
                unit: unit(i, u),
                peak: shown(i, peak),
                limit: shown(i, limit),
                use_ratio: peak / limit,
            });
        }
    }
    if let Some([stroke, vlim, alim]) = platform.leg_limits() {
        let l0 = platform.neutral_leg_m;
        for leg in 0..platform.base_joints.len() {
            let len = |k: usize| rows.get(k).map_or(l0, |r| r.legs[leg]);
            let (mut p, mut v, mut a) = (0.0f64, 0.0f64, 0.0f64);
            for k in 0..rows.len() {
                p = p.max((len(k) - l0).abs());
                if k >= 1 {
                    v = v.max(((len(k) - len(k - 1)) / dt).abs());
                }
                if k >= 2 {
                    a = a.max(((len(k) - 2.0 * len(k - 1) + len(k - 2)) / (dt * dt)).abs());
                }
            }
            for (what, u, peak, limit) in [
                ("stroke", "m", p, stroke),
                ("velocity", "m/s", v, vlim),
                ("acceleration", "m/s^2", a, alim),
            ] {
                workspace.push(ActuatorUse {
                    name: format!("leg {} {what}", leg + 1),
                    unit: u.into(),
                    peak,
                    limit,
                    use_ratio: peak / limit,
                });
            }
        }
    }
    let peak_excursion_over_limit = workspace
        .iter()
        .map(|u| (u.peak - u.limit).max(0.0))
        .fold(0.0, f64::max);
    CueReport {
        platform: platform.name().into(),
        platform_source: platform.file.source.clone(),
        steps: rows.len(),
        within_limits: workspace.iter().all(|u| u.use_ratio <= 1.0),
        axes,
        workspace,
        peak_excursion_over_limit,
        thresholds,
    }
}

/// `cues.csv`: per step the aircraft cue, the platform command and the delivered cue (and the
/// leg lengths of a hexapod), SI units in the column names.
pub fn cues_csv(rows: &[CueRow]) -> Result<String, csv::Error> {
    use crate::io::csvfile::Table;
    let legs = rows.first().map_or(0, |r| r.legs.len());
    let mut t = Table::new(
        [
            "time_s",
            "ac_fx_m_s2",
            "ac_fy_m_s2",
            "ac_fz_m_s2",
            "ac_p_rad_s",
            "ac_q_rad_s",
            "ac_r_rad_s",
            "cmd_surge_m",
            "cmd_sway_m",
            "cmd_heave_m",
            "cmd_roll_rad",
            "cmd_pitch_rad",
            "cmd_yaw_rad",
            "del_fx_m_s2",
            "del_fy_m_s2",
            "del_fz_m_s2",
            "del_p_rad_s",
            "del_q_rad_s",
            "del_r_rad_s",
        ]
        .map(String::from)
        .into_iter()
        .chain((1..=legs).map(|i| format!("leg{i}_m"))),
    );
    for r in rows {
        let c = &r.aircraft;
        let d = &r.command;
        let vals: [f64; 19] = std::array::from_fn(|k| match k {
            0 => c.time,
            1..=3 => c.specific_force[k - 1],
            4..=6 => c.angular_rate[k - 4],
            7..=12 => d.pose[k - 7],
            13..=15 => d.delivered_specific_force[k - 13],
            _ => d.delivered_angular_rate[k - 16],
        });
        t.push(vals.iter().chain(&r.legs).map(|&x| Table::num(x)));
    }
    t.to_csv()
}

/// The poses of `rows` (for figures).
pub fn poses(rows: &[CueRow]) -> Vec<Pose> {
    rows.iter().map(|r| r.command.pose).collect()
}

impl CueReport {
    /// The summary as `format` shows it: aligned text, JSON, or CSV (one row per axis, then
    /// one per actuator).
    pub fn render(&self, format: crate::io::table::Format) -> anyhow::Result<String> {
        use crate::io::table::Format;
        Ok(match format {
            Format::Table => self.to_table(),
            Format::Json => serde_json::to_string_pretty(self)? + "\n",
            Format::Csv => {
                /// A row of the summary's CSV: an axis, an actuator or the verdict.
                #[derive(Serialize, Default)]
                struct SummaryRow<'a> {
                    kind: &'a str,
                    name: String,
                    unit: &'a str,
                    rms_error: Option<f64>,
                    peak_error: Option<f64>,
                    false_cues: Option<usize>,
                    peak: Option<f64>,
                    limit: Option<f64>,
                    use_ratio: Option<f64>,
                }
                let axes = self.axes.iter().map(|a| SummaryRow {
                    kind: "axis",
                    name: a.axis.clone(),
                    unit: &a.unit,
                    rms_error: Some(a.rms_error),
                    peak_error: Some(a.peak_error),
                    false_cues: Some(a.false_cues),
                    ..Default::default()
                });
                let actuators = self.workspace.iter().map(|u| SummaryRow {
                    kind: "actuator",
                    name: u.name.clone(),
                    unit: &u.unit,
                    peak: Some(u.peak),
                    limit: Some(u.limit),
                    use_ratio: Some(u.use_ratio),
                    ..Default::default()
                });
                let verdict = SummaryRow {
                    kind: "within_limits",
                    name: self.within_limits.to_string(),
                    ..Default::default()
                };
                crate::io::csvfile::write_rows(&[], axes.chain(actuators).chain([verdict]))?
            }
        })
    }

    /// The summary as aligned text: per axis the errors and false cues, then every actuator's
    /// use, and the verdict.
    pub fn to_table(&self) -> String {
        use std::fmt::Write;
        let mut t = String::new();
        let _ = writeln!(t, "platform: {} ({})", self.platform, self.platform_source);
        let _ = writeln!(
            t,
            "{:<6} {:>10} {:>10} {:>10}  unit",
            "axis", "rms_err", "peak_err", "false_cues"
        );
        for a in &self.axes {
            let _ = writeln!(
                t,
                "{:<6} {:>10.3} {:>10.3} {:>10}  {}",
                a.axis, a.rms_error, a.peak_error, a.false_cues, a.unit
            );
        }
        let _ = writeln!(
            t,
            "{:<26} {:>10} {:>10} {:>8}  unit",
            "actuator", "peak", "limit", "use"
        );
        for u in &self.workspace {
            let _ = writeln!(
                t,
                "{:<26} {:>10.3} {:>10.3} {:>8.2}  {}",
                u.name, u.peak, u.limit, u.use_ratio, u.unit
            );
        }
        let _ = writeln!(
            t,
            "within_limits: {} (peak excursion over a limit {:.3})",
            self.within_limits, self.peak_excursion_over_limit
        );
        t
    }
}

/// Writes `dir/cues.csv`, the figures `cue_force`, `cue_rate`, `workspace` (PNG or SVG) and
/// `summary.json` (each whole, through a `.partial` file); returns the paths.
pub fn write_outputs(
    dir: &std::path::Path,
    rows: &[CueRow],
    report: &CueReport,
    figures: crate::viz::figure::FigureFormat,
) -> anyhow::Result<Vec<std::path::PathBuf>> {
    use crate::viz::figures::motion::{cue_figure, workspace_figure};
    crate::io::files::create_output_dir(dir)?;
    let mut out = Vec::new();
    for (name, bytes) in [
        ("cues.csv", cues_csv(rows)?.into_bytes()),
        (
            "summary.json",
            (serde_json::to_string_pretty(report)? + "\n").into_bytes(),
        ),
    ] {
        let p = dir.join(name);
        crate::io::files::write_whole(&p, &bytes)?;
        out.push(p);
    }
    for (stem, fig) in [
        ("cue_force", cue_figure(rows, report, false)),
        ("cue_rate", cue_figure(rows, report, true)),
        ("workspace", workspace_figure(report)),
    ] {
        out.push(fig.save(dir, stem, figures)?);
    }
    Ok(out)
}

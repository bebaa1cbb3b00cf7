//! The handling-qualities report as a value: [`HqReport::run`] flies (or reads) the test
//! inputs and computes the frequency response, bandwidth / phase delay, Level and attitude
//! quickness; it serializes to `results.json`, renders [`HqReport::to_markdown`], and holds
//! the figures' data ([`HqReport::figures`]). The CLI only writes the files.

use serde::Serialize;

use crate::analysis::bandwidth::{Bandwidth, BandwidthConfig, ResponseType};
use crate::analysis::bode::linear_response;
use crate::analysis::boundaries::{
    BANDWIDTH_TOML, BandwidthBoundaries, MteCategory, QUICKNESS_TOML, QuicknessBoundaries,
};
use crate::analysis::frf::{Frf, FrfConfig};
use crate::analysis::history::TimeHistory;
use crate::analysis::hq::{
    HqAxis, QuicknessTest, SweepTest, analyze_sweeps, drift_hold_gain, run_quickness, run_sweeps,
};
use crate::analysis::linearize;
use crate::analysis::sweep::SweepConfig;
use crate::model::{Environment, Helicopter, TrimRequest, trim};
use crate::pilot::autopilot::AutopilotGains;
use crate::viz::figure::Figure;

/// Which tests a report runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum HqTests {
    /// Frequency sweeps: bandwidth and phase delay.
    Sweep,
    /// Attitude quickness (roll, pitch).
    Quickness,
    /// Both.
    All,
}

/// What to analyse.
#[derive(Debug, Clone)]
pub struct HqRequest {
    /// Axis.
    pub axis: HqAxis,
    /// True airspeed of the level trim (kt).
    pub airspeed_kt: f64,
    /// Tests.
    pub tests: HqTests,
    /// Analyse this time history instead of flying sweeps.
    pub input: Option<TimeHistory>,
    /// Sweep: band and shape.
    pub sweep: SweepConfig,
    /// Sweep records.
    pub records: usize,
    /// MTE category for the Level.
    pub mte: MteCategory,
    /// Least-squares phase delay instead of the two-point one.
    pub least_squares: bool,
    /// Attitude-command response type (ωBW = ωBW,phase).
    pub attitude_command: bool,
    /// Integration step (s).
    pub dt: f64,
    /// ISA elevation of the airfield origin (m; the trim flies 300 m above it).
    pub field_elevation_m: f64,
}

/// One frequency-response point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrfRow {
    /// ω (rad/s).
    pub omega_rad_s: f64,
    /// Sweep estimate gain (dB).
    pub gain_db: f64,
    /// Sweep estimate phase (deg), on the metrics' branch.
    pub phase_deg: f64,
    /// Coherence γ².
    pub coherence: f64,
    /// Linear model gain (dB).
    pub linear_gain_db: f64,
    /// Linear model phase (deg).
    pub linear_phase_deg: f64,
}

/// One quickness capture.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct QuicknessRow {
    /// Pulse (% of travel).
    pub pulse_pct: f64,
    /// Δmin (deg).
    pub delta_min_deg: f64,
    /// Δpk (deg).
    pub delta_pk_deg: f64,
    /// Peak rate (deg/s).
    pub peak_rate_deg_s: f64,
    /// Quickness (1/s).
    pub quickness_per_s: f64,
    /// Level-1 boundary at Δmin (1/s).
    pub level_1_boundary_per_s: Option<f64>,
}

/// The report.
#[derive(Debug, Clone, Serialize)]
pub struct HqReport {
    /// Axis.
    pub axis: HqAxis,
    /// Trim airspeed (kt).
    pub airspeed_kt: f64,
    /// MTE category.
    pub mte: MteCategory,
    /// Where the bandwidth boundaries come from.
    pub bandwidth_provenance: String,
    /// Where the quickness boundaries come from.
    pub quickness_provenance: String,
    /// Frequency response (sweep tests).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frequency_response: Option<Vec<FrfRow>>,
    /// Bandwidth metrics (attitude axes).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub metrics: Option<Bandwidth>,
    /// Level on the chart (provisional boundaries).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub level: Option<u8>,
    /// Why the metrics could not be found.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Quickness captures.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub quickness: Option<Vec<QuicknessRow>>,
    /// The sweep time histories used.
    #[serde(skip)]
    pub sweeps: Vec<TimeHistory>,
    /// The capture time histories used.
    #[serde(skip)]
    pub captures: Vec<TimeHistory>,
    #[serde(skip)]
    least_squares: bool,
    #[serde(skip)]
    chart: Option<crate::analysis::boundaries::BandwidthChart>,
    #[serde(skip)]
    quickness_boundary: Option<Vec<[f64; 2]>>,
}

/// Puts an attitude phase on the branch the metrics use: the first point in (−270°, 90°].
fn anchor(mut p: Vec<f64>) -> Vec<f64> {
    let shift = p.first().map_or(0.0, |&p0| {
        let mut s = 0.0;
        while p0 + s > 90.0 {
            s -= 360.0;
        }
        while p0 + s <= -270.0 {
            s += 360.0;
        }
        s
    });
    p.iter_mut().for_each(|v| *v += shift);
    p
}

/// Puts the phase `p` on `reference`'s branch: shifted by the whole turns that bring it
/// nearest (the median of the point-by-point differences over the finite points). The
/// linear model's phase is drawn and reported against the sweep estimate's, so the two must
/// not sit a turn apart when the first points straddle [`anchor`]'s −270° edge.
fn anchor_to(reference: &[f64], mut p: Vec<f64>) -> Vec<f64> {
    let mut d: Vec<f64> = reference
        .iter()
        .zip(&p)
        .map(|(r, v)| r - v)
        .filter(|x| x.is_finite())
        .collect();
    if d.is_empty() {
        return p;
    }
    d.sort_by(f64::total_cmp);
    let shift = 360.0 * (d[d.len() / 2] / 360.0).round();
    p.iter_mut().for_each(|v| *v += shift);
    p
}

impl HqReport {
    /// Trims `heli` at the request's airspeed, flies (or reads) the tests and computes the
    /// report. `progress(label, fraction)` is called as the flights go.
    pub fn run(
        heli: &Helicopter,
        req: &HqRequest,
        progress: &mut dyn FnMut(&str, f64),
    ) -> anyhow::Result<Self> {
        let axis = req.axis;
        let bw_bounds =
            BandwidthBoundaries::parse(BANDWIDTH_TOML, "assets/ads33/bandwidth_hover.toml")?;
        let q_bounds =
            QuicknessBoundaries::parse(QUICKNESS_TOML, "assets/ads33/quickness_hover.toml")?;
        let env = Environment {
            field_elevation: req.field_elevation_m,
            ..Environment::default()
        };
        let mps = req.airspeed_kt * crate::io::units::MPS_PER_KT;
        let t = trim(heli, &TrimRequest::level(mps), &env)?;
        let lin = linearize(heli, &t, &env);
        lin.check()
            .map_err(|e| anyhow::anyhow!("linear model: {e}"))?;
        let gains = AutopilotGains::uh60a();
        let mut rep = HqReport {
            axis,
            airspeed_kt: req.airspeed_kt,
            mte: req.mte,
            bandwidth_provenance: bw_bounds.provenance.clone(),
            quickness_provenance: q_bounds.provenance.clone(),
            frequency_response: None,
            metrics: None,
            level: None,
            error: None,
            quickness: None,
            sweeps: Vec::new(),
            captures: Vec::new(),
            least_squares: req.least_squares,
            chart: None,
            quickness_boundary: None,
        };
        if matches!(req.tests, HqTests::Sweep | HqTests::All) {
            let recs = match &req.input {
                Some(h) => vec![h.clone()],
                None => {
                    req.sweep.validate()?;
                    let test = SweepTest {
                        axis,
                        sweep: req.sweep,
                        records: req.records,
                        dt: req.dt,
                        drift_hold_pct_per_rad: drift_hold_gain(&lin, axis, 0.3),
                    };
                    let sweeps = run_sweeps(heli, &t, &env, &gains, &test, &mut |f| {
                        progress("sweeps", f)
                    })?;
                    progress("sweeps", 1.0);
                    sweeps
                }
            };
            let (w_min, w_max) = (req.sweep.w_min_rad_s, req.sweep.w_max_rad_s);
            let cfg = FrfConfig::for_band(w_min, w_max);
            let bw_cfg = BandwidthConfig {
                response_type: if req.attitude_command {
                    ResponseType::Attitude
                } else {
                    ResponseType::Rate
                },
                least_squares: req.least_squares,
                ..BandwidthConfig::default()
            };
            let an = analyze_sweeps(&recs, axis, &cfg, &bw_cfg)?;
            let lr: Vec<_> = linear_response(
                &lin,
                axis.linear_row(),
                axis.control().index(),
                &an.frf.omega,
            )
            .iter()
            .zip(&an.frf.omega)
            .map(|(h, w)| {
                let h = h * axis.control_sign();
                if axis.is_attitude() {
                    h / nalgebra::Complex::new(0.0, *w)
                } else {
                    h
                }
            })
            .collect();
            let (gain, phase) = (an.frf.gain_db(), anchor(an.frf.phase_deg()));
            let lin_frf = Frf {
                omega: an.frf.omega.clone(),
                h: lr.clone(),
                coherence: vec![1.0; lr.len()],
            };
            let (lgain, lphase) = (lin_frf.gain_db(), anchor_to(&phase, lin_frf.phase_deg()));
            rep.frequency_response = Some(
                (0..an.frf.omega.len())
                    .map(|k| FrfRow {
                        omega_rad_s: an.frf.omega[k],
                        gain_db: gain[k],
                        phase_deg: phase[k],
                        coherence: an.frf.coherence[k],
                        linear_gain_db: lgain[k],
                        linear_phase_deg: lphase[k],
                    })
                    .collect(),
            );
            match &an.bandwidth {
                Some(Ok(m)) => {
                    let chart = axis.chart_axis().and_then(|c| bw_bounds.chart(c, req.mte));
                    rep.level = chart.map(|c| c.level(m.bandwidth_rad_s, m.phase_delay_s));
                    rep.chart = chart.cloned();
                    rep.metrics = Some(*m);
                }
                Some(Err(e)) => rep.error = Some(e.to_string()),
                None => {}
            }
            rep.sweeps = recs;
        }
        if matches!(req.tests, HqTests::Quickness | HqTests::All)
            && matches!(axis, HqAxis::Roll | HqAxis::Pitch)
        {
            let amps = if axis == HqAxis::Roll {
                vec![3.0, 6.0, 10.0, 15.0, 20.0, 25.0]
            } else {
                vec![2.0, 4.0, 6.0, 9.0, 12.0]
            };
            let qt = QuicknessTest {
                axis,
                amplitudes_pct: amps,
                pulse_s: 1.0,
                capture_s: 5.0,
                hold: true,
                hold_gain_pct_per_rad: drift_hold_gain(&lin, axis, 2.0),
                dt: req.dt,
            };
            let caps = run_quickness(heli, &t, &env, &gains, &qt, &mut |f| {
                progress("captures", f)
            })?;
            progress("captures", 1.0);
            let chart = axis.chart_axis().and_then(|c| q_bounds.chart(c, req.mte));
            rep.quickness = Some(
                caps.iter()
                    .map(|c| {
                        let p = c.point;
                        QuicknessRow {
                            pulse_pct: c.amplitude_pct,
                            delta_min_deg: p.delta_min.to_degrees(),
                            delta_pk_deg: p.delta_pk.to_degrees(),
                            peak_rate_deg_s: p.peak_rate.to_degrees(),
                            quickness_per_s: p.quickness,
                            level_1_boundary_per_s: chart
                                .map(|ch| ch.level_1_at(p.delta_min.to_degrees())),
                        }
                    })
                    .collect(),
            );
            rep.quickness_boundary = chart.map(|c| c.level_1.clone());
            rep.captures = caps.into_iter().map(|c| c.history).collect();
        }
        Ok(rep)
    }

    /// The figures, as (file stem, figure): `bode`, `bandwidth_chart`, `quickness` where the
    /// report has their data.
    pub fn figures(&self) -> Vec<(&'static str, Figure<'_>)> {
        use crate::viz::figures;
        let mut out = Vec::new();
        if let Some(f) = &self.frequency_response
            && !f.is_empty()
        {
            let col = |g: fn(&FrfRow) -> f64| f.iter().map(g).collect::<Vec<f64>>();
            let response = match self.axis {
                HqAxis::Roll => "φ/δlat",
                HqAxis::Pitch => "θ/δlon",
                HqAxis::Yaw => "ψ/δped",
                HqAxis::Heave => "ḣ/δcoll",
            };
            let data = figures::hq::BodeData {
                omega: col(|r| r.omega_rad_s),
                gain_db: col(|r| r.gain_db),
                phase_deg: col(|r| r.phase_deg),
                coherence: col(|r| r.coherence),
                linear_gain_db: col(|r| r.linear_gain_db),
                linear_phase_deg: col(|r| r.linear_phase_deg),
                response: response.to_string(),
            };
            out.push(("bode", figures::bode(data, self.metrics.as_ref())));
        }
        if let (Some(c), Some(m)) = (&self.chart, &self.metrics) {
            out.push((
                "bandwidth_chart",
                figures::bandwidth_chart(
                    c,
                    &self.bandwidth_provenance,
                    m.bandwidth_rad_s,
                    m.phase_delay_s,
                ),
            ));
        }
        if let (Some(b), Some(q)) = (&self.quickness_boundary, &self.quickness) {
            let pts: Vec<(f64, f64)> = q
                .iter()
                .map(|r| (r.delta_min_deg, r.quickness_per_s))
                .collect();
            out.push(("quickness", figures::quickness(b, pts)));
        }
        out
    }

    /// Writes the report into `dir` (created): `records/sweep_N.csv` and `capture_N.csv`, the
    /// figures, `report.md` and `results.json`; returns the JSON. With `input` (the recording
    /// analysed), nothing is written when it is one of those files.
    pub fn write_to(
        &self,
        dir: &std::path::Path,
        figures: crate::viz::figure::FigureFormat,
        input: Option<&std::path::Path>,
    ) -> anyhow::Result<String> {
        use crate::io::files::write_whole;
        let records = self.sweeps.iter().map(|r| ("sweep", r));
        let mut files = Vec::new();
        for (i, (kind, r)) in records
            .enumerate()
            .chain(self.captures.iter().map(|r| ("capture", r)).enumerate())
        {
            files.push((
                dir.join(format!("records/{kind}_{i}.csv")),
                r.to_csv()?.into_bytes(),
            ));
        }
        for (name, fig) in self.figures() {
            let path = dir.join(format!("{name}.{}", figures.extension()));
            files.push((path, fig.encode(figures)?));
        }
        files.push((
            dir.join("report.md"),
            self.to_markdown(figures).into_bytes(),
        ));
        let json = serde_json::to_string_pretty(self)?;
        files.push((dir.join("results.json"), json.clone().into_bytes()));
        if let Some(input) = input {
            crate::io::files::refuse_output_over_input(
                input,
                files.iter().map(|f| f.0.clone()),
                "analyze",
            )?;
        }
        crate::io::files::create_output_dir(&dir.join("records"))?;
        for (path, bytes) in &files {
            write_whole(path, bytes)?;
        }
        Ok(json)
    }

    /// The headline numbers as text lines: metrics, Level, quickness, provenance.
    pub fn to_table(&self) -> String {
        use std::fmt::Write;
        let mut t = String::new();
        if let Some(m) = &self.metrics {
            let g = m
                .bandwidth_gain_rad_s
                .map_or("null".into(), |g| g.to_string());
            for (k, v) in [
                ("w180_rad_s", m.w180_rad_s.to_string()),
                ("bandwidth_phase_rad_s", m.bandwidth_phase_rad_s.to_string()),
                ("bandwidth_gain_rad_s", g),
                ("bandwidth_rad_s", m.bandwidth_rad_s.to_string()),
                ("phase_delay_s", m.phase_delay_s.to_string()),
                ("min_coherence_in_band", m.min_coherence_in_band.to_string()),
            ] {
                let _ = writeln!(t, "{k:>24}  {v}");
            }
        }
        if let Some(l) = self.level {
            let _ = writeln!(t, "{:>24}  {l}", "level");
        }
        // Why there are no metrics (a recording without an input on the axis, say): it was
        // only in results.json.
        if let Some(e) = &self.error {
            let _ = writeln!(t, "no bandwidth metrics: {e}");
        }
        for r in self.quickness.iter().flatten() {
            let _ = writeln!(
                t,
                "quickness: dmin {:.1} deg  peak {:.1} deg/s  Q {:.2} /s",
                r.delta_min_deg, r.peak_rate_deg_s, r.quickness_per_s
            );
        }
        let _ = writeln!(t, "provisional boundaries: {}", self.bandwidth_provenance);
        t
    }

    /// The Markdown report (figures referenced by their file names).
    pub fn to_markdown(&self, figures: crate::viz::figure::FigureFormat) -> String {
        let ext = figures.extension();
        let axis = self.axis;
        let mut md = format!(
            "# Handling-qualities report: {} ({}), {} kt\n\n> **Boundaries are provisional.** {}; {}.\n\n",
            format!("{axis:?}").to_lowercase(),
            axis.response_name(),
            self.airspeed_kt,
            self.bandwidth_provenance,
            self.quickness_provenance
        );
        if self.frequency_response.is_some() {
            md += &format!("## Frequency response\n\n![Bode](bode.{ext})\n\n");
            md += "Blue: nonlinear sweep estimate (composite Hann windows); green: exact Bode of the linearised model (bare airframe, all loops open); red lines: ωBW, ω180, 2ω180.\n\n";
            match (&self.metrics, &self.error) {
                (Some(m), _) => {
                    md += &format!(
                        "| metric | value |\n|---|---|\n| ω180 | {:.3} rad/s |\n| ωBW,phase | {:.3} rad/s |\n| ωBW,gain | {} |\n| ωBW ({:?} response: {}) | {:.3} rad/s |\n| τp ({}) | {:.4} s |\n| min γ² in band | {:.3} ({}) |\n| PIO-prone (ωBW,gain < ωBW,phase) | {} |\n| Level ({:?}) | {} (provisional boundaries) |\n\n",
                        m.w180_rad_s,
                        m.bandwidth_phase_rad_s,
                        m.bandwidth_gain_rad_s
                            .map_or("not reached".into(), |g| format!("{g:.3} rad/s")),
                        m.response_type,
                        if m.response_type == ResponseType::Rate {
                            "min of gain and phase"
                        } else {
                            "phase"
                        },
                        m.bandwidth_rad_s,
                        if self.least_squares {
                            "least squares"
                        } else {
                            "two-point"
                        },
                        m.phase_delay_s,
                        m.min_coherence_in_band,
                        if m.coherence_ok {
                            "≥ 0.6"
                        } else {
                            "BELOW 0.6: do not trust"
                        },
                        m.pio_prone,
                        self.mte,
                        self.level.map_or("no chart".into(), |l| l.to_string()),
                    );
                    if self.chart.is_some() {
                        md += &format!("![Bandwidth chart](bandwidth_chart.{ext})\n\n");
                    }
                }
                (None, Some(e)) => md += &format!("Metrics not available: {e}\n\n"),
                (None, None) => {
                    md += "Heave: ḣ/δcoll frequency response only (ADS-33 heave uses a time-domain fit, not done here).\n\n"
                }
            }
        }
        if let Some(q) = &self.quickness {
            md += "## Attitude quickness\n\nPulse of 1 s on the control, then the new attitude is held. \n\n| pulse % | Δmin deg | peak rate deg/s | Q 1/s | Level-1 boundary 1/s |\n|---|---|---|---|---|\n";
            for r in q {
                md += &format!(
                    "| {} | {:.1} | {:.1} | {:.2} | {} |\n",
                    r.pulse_pct,
                    r.delta_min_deg,
                    r.peak_rate_deg_s,
                    r.quickness_per_s,
                    r.level_1_boundary_per_s
                        .map_or("-".into(), |v| format!("{v:.2}"))
                );
            }
            if self.quickness_boundary.is_some() {
                md += &format!("\n![Quickness](quickness.{ext})\n\n");
            }
        }
        md += "Records used: `records/*.csv` (time, inputs, rates, attitude, climb; for other tools).\n";
        md
    }
}

#[cfg(test)]
mod tests {
    use super::{anchor, anchor_to};

    #[test]
    fn the_linear_phase_joins_the_sweep_estimates_branch() {
        // Measured in an `analyze --axis pitch` results.json before the fix: the estimate's
        // first point -269.6 deg (anchored just inside -270), the linear model's 75.8 deg,
        // which is the same phase less 14.6 deg a turn away.
        let est = anchor(vec![-269.6, -275.0, -281.0, f64::NAN, -300.0]);
        let lin = anchor_to(&est, anchor(vec![75.8, 70.0, 66.0, 60.0, 55.0]));
        for (e, l) in est.iter().zip(&lin) {
            if e.is_finite() {
                assert!((e - l).abs() < 180.0, "{e} vs {l}");
            }
        }
        assert_eq!(lin[0], 75.8 - 360.0);
        // Already on the branch: unchanged.
        assert_eq!(anchor_to(&[10.0, 20.0], vec![15.0, 25.0]), vec![15.0, 25.0]);
    }
}

//! `rotorsim analyze`: the ADS-33 virtual flight test — sweeps (or a recording), frequency
//! response, bandwidth / phase delay, attitude quickness — written as a Markdown report with
//! PNG plots, the numbers in JSON, and the records used. The analysis is the pure
//! `rotorsim::analysis`; this file does the I/O.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::ValueEnum;
use rotorsim::analysis::bandwidth::{BandwidthConfig, ResponseType};
use rotorsim::analysis::bode::linear_response;
use rotorsim::analysis::boundaries::{
    BANDWIDTH_TOML, BandwidthBoundaries, MteCategory, QUICKNESS_TOML, QuicknessBoundaries,
};
use rotorsim::analysis::frf::FrfConfig;
use rotorsim::analysis::hq::{
    HqAxis, QuicknessTest, SweepTest, analyze_sweeps, drift_hold_gain, run_quickness, run_sweeps,
};
use rotorsim::analysis::linearize;
use rotorsim::analysis::record::Recording;
use rotorsim::analysis::sweep::SweepConfig;
use rotorsim::autopilot::AutopilotGains;
use rotorsim::dynamics::{Environment, TrimRequest, trim};
use rotorsim::plot::{Axes, Canvas, colors};
use rotorsim::units::MPS_PER_KT;

use super::ModelArgs;

/// Axis under test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AxisArg {
    /// φ/δlat.
    Roll,
    /// θ/δlon.
    Pitch,
    /// ψ/δped.
    Yaw,
    /// ḣ/δcoll (frequency response only).
    Heave,
}

/// Which tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TestArg {
    /// Frequency sweeps: bandwidth and phase delay.
    Sweep,
    /// Attitude quickness (roll, pitch).
    Quickness,
    /// Both.
    All,
}

/// MTE category for the Level.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MteArg {
    /// All other MTEs (UCE 1, fully attended).
    AllOther,
    /// Target acquisition and tracking.
    TargetAcquisition,
}

/// Output format of the summary on stdout.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OutFormat {
    /// Text table.
    Table,
    /// JSON (the same as results.json).
    Json,
}

/// Arguments of `rotorsim analyze`.
#[derive(Debug, clap::Args)]
pub struct AnalyzeArgs {
    /// Axis.
    #[arg(long, value_enum)]
    pub axis: AxisArg,
    /// True airspeed of the level trim (kt).
    #[arg(long, default_value_t = 0.0)]
    pub speed: f64,
    /// Tests to run.
    #[arg(long, value_enum, default_value_t = TestArg::Sweep)]
    pub test: TestArg,
    /// Analyse this recording (the CSV of `simulate --out`, or a record written here) instead
    /// of flying sweeps.
    #[arg(long)]
    pub input: Option<PathBuf>,
    /// Output directory (created).
    #[arg(long)]
    pub out: PathBuf,
    /// Summary format on stdout.
    #[arg(long, value_enum, default_value_t = OutFormat::Table)]
    pub format: OutFormat,
    /// Lowest sweep / analysis frequency (rad/s).
    #[arg(long, default_value_t = 0.3)]
    pub w_min: f64,
    /// Highest sweep / analysis frequency (rad/s). Default 24: the UH-60A roll ω180 is near
    /// 10 rad/s and 2ω180 must lie inside the band.
    #[arg(long, default_value_t = 24.0)]
    pub w_max: f64,
    /// Sweep amplitude (% of travel).
    #[arg(long, default_value_t = 1.0)]
    pub amplitude_pct: f64,
    /// Sweep records.
    #[arg(long, default_value_t = 3)]
    pub records: usize,
    /// Sweep length without the trim segments (s).
    #[arg(long, default_value_t = 90.0)]
    pub sweep_s: f64,
    /// MTE category for the Level.
    #[arg(long, value_enum, default_value_t = MteArg::AllOther)]
    pub mte: MteArg,
    /// Report the least-squares phase delay instead of the two-point one.
    #[arg(long)]
    pub least_squares: bool,
    /// Attitude-command response type (ωBW = ωBW,phase); default: rate (the bare UH-60A).
    #[arg(long)]
    pub attitude_command: bool,
    #[command(flatten)]
    pub model: ModelArgs,
}

fn progress(label: &str) -> impl FnMut(f64) {
    let label = label.to_string();
    let mut last = -1i64;
    move |f: f64| {
        let pct = (f * 100.0).floor() as i64;
        if pct != last {
            last = pct;
            let n = (pct / 4) as usize;
            eprint!(
                "\r{label} [{}{}] {pct:>3}%",
                "#".repeat(n),
                ".".repeat(25 - n.min(25))
            );
            if pct >= 100 {
                eprintln!();
            }
        }
    }
}

fn write(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    std::fs::write(path, bytes).with_context(|| format!("cannot write {}", path.display()))
}

/// Runs the subcommand.
pub fn run(a: &AnalyzeArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        a.speed.is_finite() && (0.0..=150.0).contains(&a.speed),
        "--speed must be within 0..150 kt"
    );
    anyhow::ensure!(a.records >= 1 && a.records <= 10, "--records must be 1..10");
    let axis = match a.axis {
        AxisArg::Roll => HqAxis::Roll,
        AxisArg::Pitch => HqAxis::Pitch,
        AxisArg::Yaw => HqAxis::Yaw,
        AxisArg::Heave => HqAxis::Heave,
    };
    let mte = match a.mte {
        MteArg::AllOther => MteCategory::AllOther,
        MteArg::TargetAcquisition => MteCategory::TargetAcquisition,
    };
    let bw_bounds =
        BandwidthBoundaries::parse(BANDWIDTH_TOML, "assets/ads33/bandwidth_hover.toml")?;
    let q_bounds = QuicknessBoundaries::parse(QUICKNESS_TOML, "assets/ads33/quickness_hover.toml")?;
    std::fs::create_dir_all(a.out.join("records"))
        .with_context(|| format!("cannot create {}", a.out.display()))?;
    let heli = a.model.helicopter()?;
    let env = Environment::default();
    let t = trim(&heli, &TrimRequest::level(a.speed * MPS_PER_KT), &env)?;
    let lin = linearize(&heli, &t, &env);
    let gains = AutopilotGains::uh60a();
    let dt = 1.0 / 256.0;
    let mut doc = serde_json::json!({
        "axis": axis, "airspeed_kt": a.speed, "mte": mte,
        "bandwidth_provenance": bw_bounds.provenance, "quickness_provenance": q_bounds.provenance,
    });
    let mut md = format!(
        "# Handling-qualities report: {} ({}), {} kt\n\n> **Boundaries are provisional.** {}; {}.\n\n",
        format!("{:?}", axis).to_lowercase(),
        axis.response_name(),
        a.speed,
        bw_bounds.provenance,
        q_bounds.provenance
    );
    if matches!(a.test, TestArg::Sweep | TestArg::All) {
        let recs = match &a.input {
            Some(p) => {
                let text = std::fs::read_to_string(p)
                    .with_context(|| format!("cannot read {}", p.display()))?;
                if text.lines().any(|l| l.starts_with("# format_version")) {
                    let flight = rotorsim::record::parse(&text, &p.display().to_string())?;
                    vec![Recording::from_flight(&flight)]
                } else {
                    vec![Recording::parse_csv(&text, &p.display().to_string())?]
                }
            }
            None => {
                let sweep = SweepConfig {
                    w_min_rad_s: a.w_min,
                    w_max_rad_s: a.w_max,
                    sweep_s: a.sweep_s,
                    amplitude_pct: a.amplitude_pct,
                    ..SweepConfig::default()
                };
                sweep.validate()?;
                let test = SweepTest {
                    axis,
                    sweep,
                    records: a.records,
                    dt,
                    drift_hold_pct_per_rad: drift_hold_gain(&lin, axis, 0.3),
                };
                run_sweeps(&heli, &t, &env, &gains, &test, &mut progress("sweeps"))?
            }
        };
        for (i, r) in recs.iter().enumerate() {
            write(
                &a.out.join(format!("records/sweep_{i}.csv")),
                r.to_csv().as_bytes(),
            )?;
        }
        let cfg = FrfConfig::for_band(a.w_min, a.w_max);
        let bw_cfg = BandwidthConfig {
            response_type: if a.attitude_command {
                ResponseType::Attitude
            } else {
                ResponseType::Rate
            },
            least_squares: a.least_squares,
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
        let metrics = an.bandwidth.as_ref().and_then(|b| b.as_ref().ok()).copied();
        let (gain, phase) = (an.frf.gain_db(), anchor(an.frf.phase_deg()));
        let lin_frf = rotorsim::analysis::frf::Frf {
            omega: an.frf.omega.clone(),
            h: lr.clone(),
            coherence: vec![1.0; lr.len()],
        };
        let (lgain, lphase) = (lin_frf.gain_db(), anchor(lin_frf.phase_deg()));
        let png = bode_png(
            &an.frf.omega,
            &gain,
            &phase,
            &an.frf.coherence,
            &lgain,
            &lphase,
            metrics.as_ref(),
        );
        write(&a.out.join("bode.png"), &png.to_png()?)?;
        md += "## Frequency response\n\n![Bode](bode.png)\n\nBlue: nonlinear sweep estimate (composite Hann windows); green: exact Bode of the linearised model (bare airframe, all loops open); red lines: ωBW, ω180, 2ω180.\n\n";
        let frf_rows: Vec<_> = (0..an.frf.omega.len()).map(|k| serde_json::json!({
            "omega_rad_s": an.frf.omega[k], "gain_db": gain[k], "phase_deg": phase[k], "coherence": an.frf.coherence[k],
            "linear_gain_db": lgain[k], "linear_phase_deg": lphase[k]})).collect();
        doc["frequency_response"] = serde_json::json!(frf_rows);
        match &an.bandwidth {
            Some(Ok(m)) => {
                let chart = axis.chart_axis().and_then(|c| bw_bounds.chart(c, mte));
                let level = chart.map(|c| c.level(m.bandwidth_rad_s, m.phase_delay_s));
                doc["w180_rad_s"] = m.w180_rad_s.into();
                doc["bandwidth_phase_rad_s"] = m.bandwidth_phase_rad_s.into();
                doc["bandwidth_gain_rad_s"] = serde_json::json!(m.bandwidth_gain_rad_s);
                doc["bandwidth_rad_s"] = m.bandwidth_rad_s.into();
                doc["phase_delay_s"] = m.phase_delay_s.into();
                doc["phase_delay_two_point_s"] = m.phase_delay_two_point_s.into();
                doc["phase_delay_least_squares_s"] =
                    serde_json::json!(m.phase_delay_least_squares_s);
                doc["min_coherence_in_band"] = m.min_coherence_in_band.into();
                doc["coherence_ok"] = m.coherence_ok.into();
                doc["pio_prone"] = m.pio_prone.into();
                doc["response_type"] = serde_json::json!(m.response_type);
                doc["level"] = serde_json::json!(level);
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
                    if a.least_squares {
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
                    mte,
                    level.map_or("no chart".into(), |l| l.to_string()),
                );
                if let Some(c) = chart {
                    let p = bw_chart_png(c, m.bandwidth_rad_s, m.phase_delay_s);
                    write(&a.out.join("bandwidth_chart.png"), &p.to_png()?)?;
                    md += "![Bandwidth chart](bandwidth_chart.png)\n\n";
                }
            }
            Some(Err(e)) => {
                doc["error"] = e.to_string().into();
                md += &format!("Metrics not available: {e}\n\n");
            }
            None => {
                md += "Heave: ḣ/δcoll frequency response only (ADS-33 heave uses a time-domain fit, not done here).\n\n"
            }
        }
    }
    if matches!(a.test, TestArg::Quickness | TestArg::All)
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
            dt,
        };
        let caps = run_quickness(&heli, &t, &env, &gains, &qt, &mut progress("captures"))?;
        let chart = axis.chart_axis().and_then(|c| q_bounds.chart(c, mte));
        let mut rows = Vec::new();
        md += "## Attitude quickness\n\nPulse of 1 s on the control, then the new attitude is held. \n\n| pulse % | Δmin deg | peak rate deg/s | Q 1/s | Level-1 boundary 1/s |\n|---|---|---|---|---|\n";
        for (i, c) in caps.iter().enumerate() {
            write(
                &a.out.join(format!("records/capture_{i}.csv")),
                c.recording.to_csv().as_bytes(),
            )?;
            let p = c.point;
            let b = chart.map(|ch| ch.level_1_at(p.delta_min.to_degrees()));
            rows.push(serde_json::json!({"pulse_pct": c.amplitude_pct, "delta_min_deg": p.delta_min.to_degrees(),
                "delta_pk_deg": p.delta_pk.to_degrees(), "peak_rate_deg_s": p.peak_rate.to_degrees(),
                "quickness_per_s": p.quickness, "level_1_boundary_per_s": b}));
            md += &format!(
                "| {} | {:.1} | {:.1} | {:.2} | {} |\n",
                c.amplitude_pct,
                p.delta_min.to_degrees(),
                p.peak_rate.to_degrees(),
                p.quickness,
                b.map_or("-".into(), |v| format!("{v:.2}"))
            );
        }
        doc["quickness"] = serde_json::json!(rows);
        if let Some(ch) = chart {
            let pts: Vec<(f64, f64)> = caps
                .iter()
                .map(|c| (c.point.delta_min.to_degrees(), c.point.quickness))
                .collect();
            write(
                &a.out.join("quickness.png"),
                &quickness_png(&ch.level_1, &pts).to_png()?,
            )?;
            md += "\n![Quickness](quickness.png)\n\n";
        }
    }
    md += "Records used: `records/*.csv` (columns of `rotorsim simulate --out`).\n";
    write(&a.out.join("report.md"), md.as_bytes())?;
    let json = serde_json::to_string_pretty(&doc)?;
    write(&a.out.join("results.json"), json.as_bytes())?;
    let mut so = std::io::stdout().lock();
    match a.format {
        OutFormat::Json => writeln!(so, "{json}")?,
        OutFormat::Table => {
            for k in [
                "w180_rad_s",
                "bandwidth_phase_rad_s",
                "bandwidth_gain_rad_s",
                "bandwidth_rad_s",
                "phase_delay_s",
                "min_coherence_in_band",
                "level",
            ] {
                if let Some(v) = doc.get(k) {
                    writeln!(so, "{k:>24}  {v}")?;
                }
            }
            if let Some(q) = doc.get("quickness").and_then(|q| q.as_array()) {
                for r in q {
                    writeln!(
                        so,
                        "quickness: dmin {:.1} deg  peak {:.1} deg/s  Q {:.2} /s",
                        r["delta_min_deg"].as_f64().unwrap_or(f64::NAN),
                        r["peak_rate_deg_s"].as_f64().unwrap_or(f64::NAN),
                        r["quickness_per_s"].as_f64().unwrap_or(f64::NAN)
                    )?;
                }
            }
            writeln!(
                so,
                "provisional boundaries: {}\nreport: {}",
                bw_bounds.provenance,
                a.out.join("report.md").display()
            )?;
        }
    }
    Ok(())
}

fn bode_png(
    w: &[f64],
    g: &[f64],
    p: &[f64],
    coh: &[f64],
    lg: &[f64],
    lp: &[f64],
    m: Option<&rotorsim::analysis::bandwidth::Bandwidth>,
) -> Canvas {
    let mut c = Canvas::new(900, 760, colors::WHITE);
    let x = (w[0], w[w.len() - 1]);
    let fin = |v: &[f64]| {
        v.iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold((f64::MAX, f64::MIN), |a, b| (a.0.min(b), a.1.max(b)))
    };
    let (g0, g1) = fin(g);
    let (p0, p1) = fin(p);
    let panels = [
        (
            Axes {
                rect: [70.0, 30.0, 870.0, 250.0],
                x,
                y: ((g0 / 10.0).floor() * 10.0, (g1 / 10.0).ceil() * 10.0),
                log_x: true,
            },
            10.0,
            "GAIN DB",
            g,
            Some(lg),
        ),
        (
            Axes {
                rect: [70.0, 290.0, 870.0, 510.0],
                x,
                y: ((p0 / 45.0).floor() * 45.0, (p1 / 45.0).ceil() * 45.0),
                log_x: true,
            },
            45.0,
            "PHASE DEG",
            p,
            Some(lp),
        ),
        (
            Axes {
                rect: [70.0, 550.0, 870.0, 720.0],
                x,
                y: (0.0, 1.0),
                log_x: true,
            },
            0.2,
            "COHERENCE (RAD/S)",
            coh,
            None,
        ),
    ];
    for (ax, step, title, data, lin) in panels {
        ax.draw_frame(&mut c, step, title);
        if let Some(l) = lin {
            ax.polyline(
                &mut c,
                &w.iter().copied().zip(l.iter().copied()).collect::<Vec<_>>(),
                2.0,
                colors::GREEN,
            );
        }
        ax.polyline(
            &mut c,
            &w.iter()
                .copied()
                .zip(data.iter().copied())
                .collect::<Vec<_>>(),
            2.0,
            colors::BLUE,
        );
        if let Some(m) = m {
            for v in [m.bandwidth_rad_s, m.w180_rad_s, 2.0 * m.w180_rad_s] {
                ax.vline(&mut c, v, colors::RED);
            }
        }
        if step == 0.2 {
            let y = ax.py(0.6);
            c.line(ax.rect[0], y, ax.rect[2], y, 1.0, colors::ORANGE);
        }
    }
    c
}

fn bw_chart_png(
    chart: &rotorsim::analysis::boundaries::BandwidthChart,
    bw: f64,
    tau: f64,
) -> Canvas {
    let mut c = Canvas::new(600, 450, colors::WHITE);
    let ax = Axes {
        rect: [60.0, 30.0, 570.0, 400.0],
        x: (0.0, 6.0),
        y: (0.0, 0.4),
        log_x: false,
    };
    ax.draw_frame(&mut c, 0.05, "TAU_P S VS BANDWIDTH RAD/S (PROVISIONAL)");
    for (corner, col) in [
        (chart.level_1_2, colors::GREEN),
        (chart.level_2_3, colors::ORANGE),
    ] {
        let t = corner.max_phase_delay_s.unwrap_or(0.4);
        ax.polyline(
            &mut c,
            &[
                (corner.min_bandwidth_rad_s, 0.4),
                (corner.min_bandwidth_rad_s, t),
                (6.0, t),
            ],
            2.0,
            col,
        );
    }
    c.marker(
        ax.px(bw.min(6.0)),
        ax.py(tau.clamp(0.0, 0.4)),
        5,
        colors::RED,
    );
    c
}

fn quickness_png(boundary: &[[f64; 2]], pts: &[(f64, f64)]) -> Canvas {
    let mut c = Canvas::new(600, 450, colors::WHITE);
    let xmax = pts
        .iter()
        .map(|p| p.0)
        .fold(boundary[boundary.len() - 1][0], f64::max)
        * 1.1;
    let ymax = pts.iter().map(|p| p.1).fold(boundary[0][1], f64::max) * 1.2;
    let ax = Axes {
        rect: [60.0, 30.0, 570.0, 400.0],
        x: (0.0, xmax),
        y: (0.0, ymax),
        log_x: false,
    };
    ax.draw_frame(&mut c, 0.5, "Q 1/S VS DELTA MIN DEG (PROVISIONAL)");
    ax.polyline(
        &mut c,
        &boundary.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>(),
        2.0,
        colors::GREEN,
    );
    for p in pts {
        c.marker(ax.px(p.0), ax.py(p.1), 4, colors::RED);
    }
    c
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

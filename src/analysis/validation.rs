//! The model against UH-60A flight test (pure; the data are bundled in `assets/flight-test/`
//! with their citation lines): hover frequency responses (Fletcher 1995, CIFER, Fig. 3),
//! level-flight trims (Ballin, NASA TM-88360, Fig. B1) and 100 kt climbs and descents
//! (Fig. B3), each flown at the flight test's condition (weight, CG, density altitude).
//!
//! Conventions (from the data's README): Fletcher's inputs are stick inches (1 % of rotorsim
//! cyclic travel = 0.1 in, so model gains gain +20 dB) and δlon is positive aft (the ADS-33
//! sign, [`HqAxis::control_sign`]); Ballin's longitudinal cyclic is 0 = full forward
//! (rotorsim's is 100 − that). Flight points below coherence 0.6, and Ballin's `aefa_test`
//! points below 45 kt (flagged `overlap`), are not compared.

use serde::Serialize;

use crate::analysis::frf::{FrfConfig, IoRecord, estimate};
use crate::analysis::history::TimeHistory;
use crate::analysis::hq::{HqAxis, SweepTest, drift_hold_gain, run_sweeps};
use crate::analysis::linearize;
use crate::analysis::sweep::SweepConfig;
use crate::io::units::{M_PER_FT, MPS_PER_FPM, MPS_PER_KT};
use crate::model::{
    Environment, Helicopter, HelicopterParams, ModelPreset, TrimPoint, TrimRequest, trim,
    trim_after, trim_sequence,
};
use crate::pilot::autopilot::AutopilotGains;

/// Fletcher (1995) Fig. 3, hover frequency responses from flight.
pub const FLETCHER_FIG3_CSV: &str = include_str!("../../assets/flight-test/fletcher_fig3.csv");
/// Ballin (1987) Fig. B1, level-flight trims.
pub const BALLIN_B1_CSV: &str = include_str!("../../assets/flight-test/ballin_b1.csv");
/// Ballin (1987) Fig. B3, climbs and descents at 100 kt.
pub const BALLIN_B3_CSV: &str = include_str!("../../assets/flight-test/ballin_b3.csv");

/// GENHEL's level trims, NASA TM-85890 Table 4 (sea level, 16,400 lb), in Ballin's units.
pub const TM85890_TABLE4_CSV: &str = include_str!("../../assets/flight-test/tm85890_table4.csv");

/// Watts per horsepower (550 ft·lbf/s).
pub const W_PER_HP: f64 = 745.699_872;
/// Kilograms per pound.
pub const KG_PER_LB: f64 = 0.453_592_37;
/// Lowest flight coherence compared (ADS-33 / CIFER practice).
pub const MIN_COHERENCE: f64 = 0.6;
/// The band compared (rad/s): the issue's, inside the data's coherent range.
pub const BAND_RAD_S: (f64, f64) = (1.5, 10.0);

/// A flight-test data file that cannot be read (file, line, the column and what is wrong).
pub type DataError = crate::io::csvfile::CsvError;

/// One digitized point: `series`/`response`, `quantity`, x, y and flag.
#[derive(Debug, Clone, PartialEq)]
pub struct DataPoint {
    /// Panel or response (`p_lat`, `a`, `collective`).
    pub group: String,
    /// Quantity (`magnitude_db`, `collective`).
    pub quantity: String,
    /// Series (`aefa_test`, `sikorsky_genhel`); `flight` for Fletcher.
    pub series: String,
    /// Abscissa (rad/s, kt, 1000 ft/min).
    pub x: f64,
    /// Value.
    pub y: f64,
    /// Digitizer flag, or empty.
    pub flag: String,
}

/// A row of Fletcher's layout: `response,quantity,frequency_rad_s,value,flag`.
#[derive(serde::Deserialize)]
struct FletcherRow {
    response: String,
    quantity: String,
    frequency_rad_s: f64,
    value: f64,
    #[serde(default)]
    flag: String,
}

/// A row of Ballin's layout: `panel,quantity,unit,x_quantity,x_unit,series,x,y,flag` (the
/// unit columns are for people).
#[derive(serde::Deserialize)]
struct BallinRow {
    panel: String,
    quantity: String,
    series: String,
    x: f64,
    y: f64,
    #[serde(default)]
    flag: String,
}

/// Parses a flight-test CSV ([`crate::io::csvfile`]: `#` citation lines, one header line,
/// columns by name): Fletcher's layout when the header has a `response` column, else
/// Ballin's (as the TM-85890 table is written).
pub fn parse_data(text: &str, file: &str) -> Result<Vec<DataPoint>, DataError> {
    use crate::io::csvfile::{headers, read_rows, reader};
    let fletcher = headers(&mut reader(text), file)?
        .iter()
        .any(|c| c == "response");
    Ok(if fletcher {
        read_rows::<FletcherRow>(text, file)?
            .into_iter()
            .map(|(_, r)| DataPoint {
                group: r.response,
                quantity: r.quantity,
                series: "flight".into(),
                x: r.frequency_rad_s,
                y: r.value,
                flag: r.flag,
            })
            .collect()
    } else {
        read_rows::<BallinRow>(text, file)?
            .into_iter()
            .map(|(_, r)| DataPoint {
                group: r.panel,
                quantity: r.quantity,
                series: r.series,
                x: r.x,
                y: r.y,
                flag: r.flag,
            })
            .collect()
    })
}

/// Linear interpolation of `pts` (sorted by x) at `x`, in log x when `log_x`; `None` outside.
fn interp(pts: &[(f64, f64)], x: f64, log_x: bool) -> Option<f64> {
    let f = |v: f64| if log_x { v.ln() } else { v };
    let k = pts.windows(2).position(|w| w[0].0 <= x && x <= w[1].0)?;
    let (a, b) = (pts[k], pts[k + 1]);
    let t = if b.0 > a.0 {
        (f(x) - f(a.0)) / (f(b.0) - f(a.0))
    } else {
        0.0
    };
    Some(a.1 + t * (b.1 - a.1))
}

fn curve(data: &[DataPoint], group: &str, quantity: &str, series: &str) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> = data
        .iter()
        .filter(|p| p.group == group && p.quantity == quantity && p.series == series)
        .map(|p| (p.x, p.y))
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

/// The model choices a validation run overrides in the parameter file: the rotor model
/// preset (`--model`) and the UH-60A SAS (`--sas`, where the file has a `[sas]`; Fletcher's
/// hover is flown SAS off whatever this says).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Choices {
    /// `--model`.
    pub preset: Option<ModelPreset>,
    /// `--sas on|off`.
    pub sas: Option<bool>,
}

impl From<Option<ModelPreset>> for Choices {
    fn from(preset: Option<ModelPreset>) -> Self {
        Self { preset, sas: None }
    }
}

/// A flight-test condition.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Condition {
    /// Gross weight (lb).
    pub weight_lb: f64,
    /// CG station (in).
    pub cg_fs_in: f64,
    /// CG waterline (in); `None`: the parameter file's.
    pub cg_wl_in: Option<f64>,
    /// Density altitude (ft).
    pub density_altitude_ft: f64,
    /// SAS and FPS off as flown: the UH-60A SAS and the pitch-bias actuator (an FPS function)
    /// are off.
    pub sas_fps_off: bool,
    /// Stabilator held at this incidence (deg, + trailing edge down) instead of scheduled.
    pub stabilator_fixed_deg: Option<f64>,
}

impl Condition {
    /// Fletcher's hover: about 14,350 lb, CG FS 360 (no waterline given), sea level assumed;
    /// flown with SAS and FPS off and the stabilator held at 40° trailing edge down (Fletcher
    /// 1995 p. VII-4-6 as read by the open eyas UH-60A validation).
    pub const FLETCHER_HOVER: Condition = Condition {
        weight_lb: 14_350.0,
        cg_fs_in: 360.0,
        cg_wl_in: None,
        density_altitude_ft: 0.0,
        sas_fps_off: true,
        stabilator_fixed_deg: Some(40.0),
    };
    /// Ballin's trims: 16,000 lb, CG FS 351.0 / WL 231.5, density altitude 5,250 ft.
    pub const BALLIN: Condition = Condition {
        weight_lb: 16_000.0,
        cg_fs_in: 351.0,
        cg_wl_in: Some(231.5),
        density_altitude_ft: 5_250.0,
        sas_fps_off: false,
        stabilator_fixed_deg: None,
    };

    /// The model at this condition from the parameter file's text (`source`: its name), with
    /// `preset`'s model choices when given.
    pub fn helicopter(
        &self,
        text: &str,
        source: &str,
        preset: Choices,
    ) -> Result<Helicopter, crate::model::ParamsError> {
        let p = HelicopterParams::from_toml_str_with_cg(
            text,
            source,
            Some(self.cg_fs_in),
            self.cg_wl_in,
        )?
        .with_mass(self.weight_lb * KG_PER_LB);
        let mut p = match preset.preset {
            Some(m) => p.with_preset(m),
            None => p,
        };
        if let (Some(on), Some(sas)) = (preset.sas, p.sas.as_mut()) {
            sas.enabled = on;
        }
        if self.sas_fps_off {
            p.controls.pitch_bias_actuator = false;
            if let Some(sas) = p.sas.as_mut() {
                sas.enabled = false;
            }
        }
        if let Some(deg) = self.stabilator_fixed_deg {
            p.tailplane.schedule = false;
            p.tailplane.incidence = deg.to_radians();
        }
        Ok(Helicopter::new(p))
    }

    /// The ISA field elevation (m) that puts the air at `height_m` above it at this density
    /// altitude.
    pub fn field_elevation_m(&self, height_m: f64) -> f64 {
        self.density_altitude_ft * M_PER_FT - height_m
    }
}

/// Errors of one frequency response against flight, over the band where flight γ² ≥ 0.6.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrfErrors {
    /// Response (`p_lat`, `q_lon`).
    pub response: String,
    /// Points compared.
    pub points: usize,
    /// Mean |model − flight| gain (dB).
    pub mean_gain_error_db: f64,
    /// Mean signed model − flight gain (dB).
    pub mean_signed_gain_error_db: f64,
    /// RMS gain error (dB).
    pub rms_gain_error_db: f64,
    /// RMS phase error (deg).
    pub rms_phase_error_deg: f64,
    /// Largest |phase error| (deg) and where (rad/s).
    pub worst_phase_error_deg: f64,
    /// Frequency of the worst phase error (rad/s).
    pub worst_phase_at_rad_s: f64,
    /// Per point: ω, flight and model gain (dB), flight and model phase (deg), coherence.
    pub rows: Vec<[f64; 6]>,
}

/// The model's response, ready to compare: ω (rad/s), gain (dB of (rad/s)/in), phase (deg).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelFrf {
    /// ω (rad/s).
    pub omega: Vec<f64>,
    /// Gain (dB of (rad/s)/in).
    pub gain_db: Vec<f64>,
    /// Phase (deg), unwrapped from the lowest frequency.
    pub phase_deg: Vec<f64>,
    /// Sweep coherence γ².
    pub coherence: Vec<f64>,
}

/// Flies the ADS-33 sweeps on `axis` in hover and returns the on-axis *rate* response per
/// inch of stick (p/δlat for roll, q/δlon with aft positive for pitch).
pub fn model_rate_response(
    heli: &Helicopter,
    axis: HqAxis,
    env: &Environment<'_>,
) -> Result<ModelFrf, String> {
    let t = trim(heli, &TrimRequest::level(0.0), env).map_err(|e| e.to_string())?;
    let lin = linearize(heli, &t, env);
    lin.check()?;
    let sweep = SweepConfig {
        w_min_rad_s: 0.3,
        w_max_rad_s: 24.0,
        ..SweepConfig::default()
    };
    let test = SweepTest {
        axis,
        sweep,
        records: 3,
        dt: crate::session::DEFAULT_DT,
        drift_hold_pct_per_rad: drift_hold_gain(&lin, axis, 0.3),
    };
    let recs: Vec<TimeHistory> =
        run_sweeps(heli, &t, env, &AutopilotGains::uh60a(), &test, &mut |_| {})
            .map_err(|e| e.to_string())?;
    let ci = axis.control().index();
    let ri = axis.rate_index().ok_or("not an attitude axis")?;
    let io: Vec<IoRecord> = recs
        .iter()
        .map(|r| {
            let dt = r.dt().unwrap_or(test.dt);
            let k = 4;
            let u0 = r.inputs[0][ci];
            // Stick inches: 1 % of travel is 0.1 in.
            let input = (0..r.len())
                .step_by(k)
                .map(|j| axis.control_sign() * (r.inputs[j][ci] - u0) * 0.1)
                .collect();
            let output = (0..r.len()).step_by(k).map(|j| r.rates[j][ri]).collect();
            IoRecord {
                dt: dt * k as f64,
                input,
                output,
            }
        })
        .collect();
    let frf = estimate(&io, &FrfConfig::for_band(0.3, 24.0)).map_err(|e| e.to_string())?;
    let mut phase = frf.phase_deg();
    // Unwrap along ω.
    for k in 1..phase.len() {
        while phase[k] - phase[k - 1] > 180.0 {
            phase[k] -= 360.0;
        }
        while phase[k] - phase[k - 1] < -180.0 {
            phase[k] += 360.0;
        }
    }
    Ok(ModelFrf {
        omega: frf.omega.clone(),
        gain_db: frf.gain_db(),
        phase_deg: phase,
        coherence: frf.coherence.clone(),
    })
}

/// Compares `model` with the flight response `response` of Fletcher's Fig. 3 over
/// [`BAND_RAD_S`] where the flight coherence is at least [`MIN_COHERENCE`]. The model's
/// phase is moved by whole turns to the flight's branch (the data sit near −360° for p).
pub fn compare_frf(
    model: &ModelFrf,
    data: &[DataPoint],
    response: &str,
) -> Result<FrfErrors, String> {
    let mag = curve(data, response, "magnitude_db", "flight");
    let ph = curve(data, response, "phase_deg", "flight");
    let coh = curve(data, response, "coherence", "flight");
    let mg: Vec<(f64, f64)> = model
        .omega
        .iter()
        .copied()
        .zip(model.gain_db.iter().copied())
        .collect();
    let mp: Vec<(f64, f64)> = model
        .omega
        .iter()
        .copied()
        .zip(model.phase_deg.iter().copied())
        .collect();
    let mut rows = Vec::new();
    for &(w, fp) in &ph {
        if !(BAND_RAD_S.0..=BAND_RAD_S.1).contains(&w) {
            continue;
        }
        let (Some(c), Some(fg), Some(g), Some(p)) = (
            interp(&coh, w, true),
            interp(&mag, w, true),
            interp(&mg, w, true),
            interp(&mp, w, true),
        ) else {
            continue;
        };
        if c >= MIN_COHERENCE {
            rows.push([w, fg, g, fp, p, c]);
        }
    }
    if rows.is_empty() {
        return Err(format!(
            "no coherent flight points of {response} in the band"
        ));
    }
    // Whole turns that bring the model's phase nearest the flight's on average.
    let mean_d = rows.iter().map(|r| r[4] - r[3]).sum::<f64>() / rows.len() as f64;
    let turns = (mean_d / 360.0).round();
    for r in &mut rows {
        r[4] -= 360.0 * turns;
    }
    let n = rows.len() as f64;
    let dg: Vec<f64> = rows.iter().map(|r| r[2] - r[1]).collect();
    let dp: Vec<f64> = rows.iter().map(|r| r[4] - r[3]).collect();
    let (k, worst) =
        dp.iter().enumerate().fold(
            (0, 0.0f64),
            |(k, m), (i, d)| if d.abs() > m { (i, d.abs()) } else { (k, m) },
        );
    Ok(FrfErrors {
        response: response.to_string(),
        points: rows.len(),
        mean_gain_error_db: dg.iter().map(|d| d.abs()).sum::<f64>() / n,
        mean_signed_gain_error_db: dg.iter().sum::<f64>() / n,
        rms_gain_error_db: (dg.iter().map(|d| d * d).sum::<f64>() / n).sqrt(),
        rms_phase_error_deg: (dp.iter().map(|d| d * d).sum::<f64>() / n).sqrt(),
        worst_phase_error_deg: worst,
        worst_phase_at_rad_s: rows[k][0],
        rows,
    })
}

/// One trim quantity against flight.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrimErrors {
    /// Quantity (`collective`, `longitudinal_cyclic`, ..., `main_rotor_power`).
    pub quantity: String,
    /// Unit of the errors (`% travel`, `deg`, `% of flight`).
    pub unit: String,
    /// Per point: x (kt or 1000 ft/min), flight, model.
    pub rows: Vec<[f64; 3]>,
    /// Largest |model − flight| in `unit`.
    pub worst_error: f64,
    /// Mean |model − flight| in `unit`.
    pub mean_error: f64,
}

/// The quantities compared, with the rotorsim value of a trim row and the error unit.
/// The last two (Fig. B1 only) have no band in issue 10: they are reported, not held to one.
/// The model trims with zero sideslip, so Fig. B1's sideslip is not compared.
const TRIM_QUANTITIES: [(&str, &str); 8] = [
    ("collective", "% travel"),
    ("longitudinal_cyclic", "% travel"),
    ("lateral_cyclic", "% travel"),
    ("pedal", "% travel"),
    ("pitch_attitude", "deg"),
    ("main_rotor_power", "% of flight"),
    ("stabilator_incidence", "deg"),
    ("roll_angle", "deg"),
];

/// Fig. B1's panel of each of [`TRIM_QUANTITIES`].
const B1_PANELS: [&str; 8] = ["c", "a", "b", "g", "d", "i", "h", "e"];

/// The model's value of `quantity` in the flight data's units.
fn model_value(q: &str, t: &TrimPoint, power_scale: f64) -> f64 {
    match q {
        "collective" => t.inputs.collective_pct,
        "longitudinal_cyclic" => 100.0 - t.inputs.lon_cyclic_pct,
        "lateral_cyclic" => t.inputs.lat_cyclic_pct,
        "pedal" => t.inputs.pedal_pct,
        "pitch_attitude" => t.state.euler().1.to_degrees(),
        // + trailing edge down, as the schedule's limits and Fig. B1.
        "stabilator_incidence" => t.evaluation.empennage.stabilator_incidence.to_degrees(),
        "roll_angle" => t.state.euler().0.to_degrees(),
        _ => t.evaluation.main_rotor.power / W_PER_HP / power_scale,
    }
}

/// The signed error model − flight of a row `[x, flight, model]` in `unit` (power: % of the
/// flight value).
fn signed_error(unit: &str, r: &[f64; 3]) -> f64 {
    if unit == "% of flight" {
        100.0 * (r[2] - r[1]) / r[1]
    } else {
        r[2] - r[1]
    }
}

fn trim_errors(q: &str, unit: &str, rows: Vec<[f64; 3]>) -> TrimErrors {
    let n = rows.len().max(1) as f64;
    let mut t = TrimErrors {
        quantity: q.to_string(),
        unit: unit.to_string(),
        rows,
        worst_error: 0.0,
        mean_error: 0.0,
    };
    let abs: Vec<f64> = t.signed_errors().iter().map(|(_, e)| e.abs()).collect();
    t.worst_error = abs.iter().copied().fold(0.0, f64::max);
    t.mean_error = abs.iter().sum::<f64>() / n;
    t
}

impl TrimErrors {
    /// Per point: (x, model − flight in [`TrimErrors::unit`]).
    pub fn signed_errors(&self) -> Vec<(f64, f64)> {
        self.rows
            .iter()
            .map(|r| (r[0], signed_error(&self.unit, r)))
            .collect()
    }
}

/// Level trims at Ballin's condition at the `aefa_test` airspeeds from 50 kt, against flight.
pub fn level_trims(
    text: &str,
    source: &str,
    preset: Choices,
    data: &[DataPoint],
) -> Result<Vec<TrimErrors>, String> {
    let c = Condition::BALLIN;
    let heli = c
        .helicopter(text, source, preset)
        .map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    for (panel, (q, unit)) in B1_PANELS.into_iter().zip(TRIM_QUANTITIES) {
        let pts: Vec<(f64, f64)> = curve(data, panel, q, "aefa_test")
            .into_iter()
            .filter(|p| p.0 >= 45.0 && p.0 <= 150.0)
            .collect();
        let reqs: Vec<TrimRequest> = pts
            .iter()
            .map(|p| TrimRequest::level(p.0 * MPS_PER_KT))
            .collect();
        let env = Environment {
            field_elevation: c.field_elevation_m(reqs.first().map_or(300.0, |r| r.altitude)),
            ..Environment::default()
        };
        let trims = trim_sequence(&heli, &reqs, &env).map_err(|e| e.to_string())?;
        let rows = pts
            .iter()
            .zip(&trims)
            .map(|(p, t)| [p.0, p.1, model_value(q, t, 1.0)])
            .collect();
        out.push(trim_errors(q, unit, rows));
    }
    Ok(out)
}

/// One panel of a validation trim figure, in the flight data's units (power in hp): the
/// model's trims along the x axis, the flight points compared and GENHEL's two curves.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrimCurves {
    /// Quantity (as in [`TrimErrors`]).
    pub quantity: String,
    /// Unit of its errors (as in [`TrimErrors`]; the figure's axis unit follows from it).
    pub unit: String,
    /// The model's trims (x, value); NaN where the trim did not converge (the line breaks).
    pub model: Vec<(f64, f64)>,
    /// The flight points compared (`aefa_test`).
    pub flight: Vec<(f64, f64)>,
    /// Sikorsky's GENHEL (`sikorsky_genhel`).
    pub genhel_sikorsky: Vec<(f64, f64)>,
    /// Ames's GENHEL (`ames_genhel`).
    pub genhel_ames: Vec<(f64, f64)>,
}

/// The model trimmed along `reqs`, each from its converged neighbour; a point that does not
/// trim is `None` and the next starts again from the default guess.
fn trims_along(
    heli: &Helicopter,
    reqs: &[TrimRequest],
    env: &Environment<'_>,
) -> Vec<Option<TrimPoint>> {
    let mut prev: Option<TrimPoint> = None;
    reqs.iter()
        .map(|req| {
            prev = trim_after(heli, req, env, prev.as_ref()).ok();
            prev
        })
        .collect()
}

/// What one trim figure draws: the data's panel names in [`TRIM_QUANTITIES`] order (as many as
/// the figure has), which flight points are compared, and the data's power unit in hp.
struct CurveSpec<'a> {
    panels: &'a [&'a str],
    compared: fn(f64) -> bool,
    data_hp: f64,
}

/// The panels of one trim figure at Ballin's condition: the model trimmed at each x of
/// `points` (x, request), the flight points and GENHEL's curves.
fn trim_curves(
    text: &str,
    source: &str,
    preset: Choices,
    points: &[(f64, TrimRequest)],
    data: &[DataPoint],
    spec: &CurveSpec<'_>,
) -> Result<Vec<TrimCurves>, String> {
    let c = Condition::BALLIN;
    let heli = c
        .helicopter(text, source, preset)
        .map_err(|e| e.to_string())?;
    let env = Environment {
        field_elevation: c.field_elevation_m(points.first().map_or(300.0, |p| p.1.altitude)),
        ..Environment::default()
    };
    let reqs: Vec<TrimRequest> = points.iter().map(|p| p.1).collect();
    let trims = trims_along(&heli, &reqs, &env);
    let curves = spec
        .panels
        .iter()
        .zip(TRIM_QUANTITIES)
        .map(|(panel, (q, unit))| {
            let scale = if q == "main_rotor_power" {
                spec.data_hp
            } else {
                1.0
            };
            let series = |name: &str| -> Vec<(f64, f64)> {
                curve(data, panel, q, name)
                    .into_iter()
                    .map(|p| (p.0, p.1 * scale))
                    .collect()
            };
            TrimCurves {
                quantity: q.to_string(),
                unit: unit.to_string(),
                model: points
                    .iter()
                    .zip(&trims)
                    .map(|(p, t)| (p.0, t.as_ref().map_or(f64::NAN, |t| model_value(q, t, 1.0))))
                    .collect(),
                flight: series("aefa_test")
                    .into_iter()
                    .filter(|p| (spec.compared)(p.0))
                    .collect(),
                genhel_sikorsky: series("sikorsky_genhel"),
                genhel_ames: series("ames_genhel"),
            }
        })
        .collect();
    Ok(curves)
}

/// The level-trim figure's panels: the model from 40 to 150 kt every 5 kt at Ballin's
/// condition, with the flight points compared and both GENHEL curves (Fig. B1).
pub fn level_trim_curves(
    text: &str,
    source: &str,
    preset: Choices,
    data: &[DataPoint],
) -> Result<Vec<TrimCurves>, String> {
    let points: Vec<(f64, TrimRequest)> = (8..=30)
        .map(|k| {
            let kt = 5.0 * f64::from(k);
            (kt, TrimRequest::level(kt * MPS_PER_KT))
        })
        .collect();
    let spec = CurveSpec {
        panels: &B1_PANELS,
        compared: |kt| (45.0..=150.0).contains(&kt),
        data_hp: 1.0,
    };
    trim_curves(text, source, preset, &points, data, &spec)
}

/// The climb figure's panels: the model at 100 kt from 2,000 ft/min down to 2,000 ft/min up
/// every 250 ft/min, with the flight points and both GENHEL curves (Fig. B3, power in hp/100).
pub fn climb_trim_curves(
    text: &str,
    source: &str,
    preset: Choices,
    data: &[DataPoint],
) -> Result<Vec<TrimCurves>, String> {
    let points: Vec<(f64, TrimRequest)> = (-8..=8)
        .map(|k| {
            let rate = 0.25 * f64::from(k);
            let mut q = TrimRequest::level(100.0 * MPS_PER_KT);
            q.climb_rate = rate * 1000.0 * MPS_PER_FPM;
            (rate, q)
        })
        .collect();
    let spec = CurveSpec {
        panels: &[
            "collective",
            "longitudinal",
            "lateral",
            "pedal",
            "pitch",
            "power",
        ],
        compared: |_| true,
        data_hp: 100.0,
    };
    trim_curves(text, source, preset, &points, data, &spec)
}

/// Slopes of collective (% per 1000 ft/min) and main-rotor power (hp per 1000 ft/min) at
/// 100 kt: flight (least squares through `aefa_test`) and model (trims at the same rates).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClimbSlopes {
    /// Flight collective slope (% per 1000 ft/min).
    pub flight_collective: f64,
    /// Model collective slope.
    pub model_collective: f64,
    /// Flight power slope (hp per 1000 ft/min).
    pub flight_power_hp: f64,
    /// Model power slope.
    pub model_power_hp: f64,
}

fn slope(pts: &[(f64, f64)]) -> f64 {
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

/// Climbs and descents at 100 kt (Fig. B3 gives no weight, CG or altitude: Ballin's B1
/// condition is assumed, and only slopes are compared).
pub fn climb_slopes(
    text: &str,
    source: &str,
    preset: Choices,
    data: &[DataPoint],
) -> Result<ClimbSlopes, String> {
    let c = Condition::BALLIN;
    let heli = c
        .helicopter(text, source, preset)
        .map_err(|e| e.to_string())?;
    let coll = curve(data, "collective", "collective", "aefa_test");
    let pow: Vec<(f64, f64)> = curve(data, "power", "main_rotor_power", "aefa_test")
        .into_iter()
        .map(|p| (p.0, p.1 * 100.0))
        .collect();
    let rates: Vec<f64> = coll.iter().map(|p| p.0).collect();
    let reqs: Vec<TrimRequest> = rates
        .iter()
        .map(|r| {
            let mut q = TrimRequest::level(100.0 * MPS_PER_KT);
            q.climb_rate = r * 1000.0 * MPS_PER_FPM;
            q
        })
        .collect();
    let env = Environment {
        field_elevation: c.field_elevation_m(reqs.first().map_or(300.0, |r| r.altitude)),
        ..Environment::default()
    };
    let trims = trim_sequence(&heli, &reqs, &env).map_err(|e| e.to_string())?;
    let mc: Vec<(f64, f64)> = rates
        .iter()
        .zip(&trims)
        .map(|(r, t)| (*r, t.inputs.collective_pct))
        .collect();
    let mp: Vec<(f64, f64)> = rates
        .iter()
        .zip(&trims)
        .map(|(r, t)| (*r, t.evaluation.main_rotor.power / W_PER_HP))
        .collect();
    Ok(ClimbSlopes {
        flight_collective: slope(&coll),
        model_collective: slope(&mc),
        flight_power_hp: slope(&pow),
        model_power_hp: slope(&mp),
    })
}

/// Roll bandwidth and phase delay in hover (ADS-33E-PRF §3.3.2.1 definitions), model and
/// flight, from the p/δlat responses integrated to φ/δlat.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RollHq {
    /// Model ω180 (rad/s).
    pub model_w180_rad_s: f64,
    /// Model bandwidth (rad/s).
    pub model_bandwidth_rad_s: f64,
    /// Model phase delay τp (s).
    pub model_phase_delay_s: f64,
    /// Flight ω180 (rad/s).
    pub flight_w180_rad_s: f64,
    /// Flight bandwidth (rad/s).
    pub flight_bandwidth_rad_s: f64,
    /// Flight phase delay τp (s).
    pub flight_phase_delay_s: f64,
}

/// ADS-33 roll metrics of a rate response (ω, gain dB, phase deg, coherence).
fn roll_metrics(
    omega: &[f64],
    gain_db: &[f64],
    phase_deg: &[f64],
    coherence: &[f64],
) -> Result<crate::analysis::bandwidth::Bandwidth, String> {
    let h = gain_db
        .iter()
        .zip(phase_deg)
        .map(|(g, p)| nalgebra::Complex::from_polar(10f64.powf(g / 20.0), p.to_radians()))
        .collect();
    let rate = crate::analysis::frf::Frf {
        omega: omega.to_vec(),
        h,
        coherence: coherence.to_vec(),
    };
    crate::analysis::bandwidth::bandwidth(
        &rate.integrated(),
        &crate::analysis::bandwidth::BandwidthConfig::default(),
    )
    .map_err(|e| e.to_string())
}

/// [`RollHq`] of the model's p/δlat against Fletcher's.
pub fn roll_hq(model: &ModelFrf, data: &[DataPoint]) -> Result<RollHq, String> {
    let m = roll_metrics(
        &model.omega,
        &model.gain_db,
        &model.phase_deg,
        &model.coherence,
    )?;
    let mag = curve(data, "p_lat", "magnitude_db", "flight");
    let ph = curve(data, "p_lat", "phase_deg", "flight");
    let coh = curve(data, "p_lat", "coherence", "flight");
    let w: Vec<f64> = ph.iter().map(|p| p.0).collect();
    let at = |c: &[(f64, f64)]| -> Vec<f64> {
        w.iter()
            .map(|&x| interp(c, x, true).unwrap_or(f64::NAN))
            .collect()
    };
    let phase: Vec<f64> = ph.iter().map(|p| p.1).collect();
    let f = roll_metrics(&w, &at(&mag), &phase, &at(&coh))?;
    Ok(RollHq {
        model_w180_rad_s: m.w180_rad_s,
        model_bandwidth_rad_s: m.bandwidth_rad_s,
        model_phase_delay_s: m.phase_delay_s,
        flight_w180_rad_s: f.w180_rad_s,
        flight_bandwidth_rad_s: f.bandwidth_rad_s,
        flight_phase_delay_s: f.phase_delay_s,
    })
}

/// The summary's link to a trim figure (`stem.ext`), with a line naming the points of its
/// model curve that did not trim (x in `unit`); or why the curves failed.
fn figure_link(
    md: &mut String,
    curves: &Result<Vec<TrimCurves>, String>,
    stem: &str,
    ext: &str,
    unit: &str,
) {
    use std::fmt::Write as _;
    let curves = match curves {
        Ok(c) => c,
        Err(e) => {
            let _ = writeln!(md, "\n{stem} curves failed: {e}\n");
            return;
        }
    };
    let _ = writeln!(md, "\n![{stem}]({stem}.{ext})\n");
    let failed: Vec<String> = curves
        .first()
        .map(|c| {
            c.model
                .iter()
                .filter(|p| !p.1.is_finite())
                .map(|p| format!("{}", p.0))
                .collect()
        })
        .unwrap_or_default();
    if !failed.is_empty() {
        let _ = writeln!(
            md,
            "The model did not trim at {} {unit}: the curve has a gap there.\n",
            failed.join(", ")
        );
    }
}

/// The whole validation: every bundled case.
#[derive(Debug, Clone, Serialize)]
pub struct ValidationReport {
    /// The parameter file.
    pub model_config: String,
    /// Hover condition flown for the frequency responses.
    pub hover_condition: Condition,
    /// Hover p/δlat and q/δlon against Fletcher Fig. 3.
    pub frequency_responses: Vec<Result<FrfErrors, String>>,
    /// Hover roll bandwidth and phase delay, model and flight.
    pub roll_hq: Result<RollHq, String>,
    /// Whether the UH-60A SAS was engaged for Ballin's trims and climbs (the file's `[sas]
    /// enabled`, or `--sas`; Fletcher's hover is flown without it).
    pub trims_sas: bool,
    /// Level trims against Ballin Fig. B1 (`aefa_test`, ≥ 45 kt).
    pub level_trims: Result<Vec<TrimErrors>, String>,
    /// 100 kt climb/descent slopes against Ballin Fig. B3.
    pub climbs: Result<ClimbSlopes, String>,
    /// The level-trim figure's curves (model, flight, GENHEL).
    #[serde(skip)]
    pub level_curves: Result<Vec<TrimCurves>, String>,
    /// The climb figure's curves.
    #[serde(skip)]
    pub climb_curves: Result<Vec<TrimCurves>, String>,
    /// The model responses (for figures).
    #[serde(skip)]
    pub model_responses: Vec<Option<ModelFrf>>,
}

/// The stages [`ValidationReport::run`] reports to its `progress`, once as each starts: the
/// hover sweeps (one per response; none when the hover model cannot be built), the level
/// trims, the climbs and the figures' trim curves.
pub const STAGES: usize = RESPONSES.len() + 3;

/// The responses compared: (Fletcher name, axis).
pub const RESPONSES: [(&str, HqAxis); 2] = [("p_lat", HqAxis::Roll), ("q_lon", HqAxis::Pitch)];

impl ValidationReport {
    /// Runs every case with the parameter file `text` (named `source`).
    pub fn run(
        text: &str,
        source: &str,
        preset: Choices,
        progress: &mut dyn FnMut(&str),
    ) -> Result<Self, DataError> {
        let fletcher = parse_data(FLETCHER_FIG3_CSV, "assets/flight-test/fletcher_fig3.csv")?;
        let b1 = parse_data(BALLIN_B1_CSV, "assets/flight-test/ballin_b1.csv")?;
        let b3 = parse_data(BALLIN_B3_CSV, "assets/flight-test/ballin_b3.csv")?;
        let hover = Condition::FLETCHER_HOVER;
        let mut responses = Vec::new();
        let mut models = Vec::new();
        match hover.helicopter(text, source, preset) {
            Ok(heli) => {
                let env = Environment {
                    field_elevation: hover.field_elevation_m(TrimRequest::level(0.0).altitude),
                    ..Environment::default()
                };
                for (name, axis) in RESPONSES {
                    progress(&format!("hover {name} sweeps"));
                    let m = model_rate_response(&heli, axis, &env);
                    responses.push(
                        m.as_ref()
                            .map_err(Clone::clone)
                            .and_then(|m| compare_frf(m, &fletcher, name)),
                    );
                    models.push(m.ok());
                }
            }
            Err(e) => responses.push(Err(e.to_string())),
        }
        let roll = models
            .first()
            .and_then(Option::as_ref)
            .ok_or_else(|| "no model p/δlat response".to_string())
            .and_then(|m| roll_hq(m, &fletcher));
        progress("level trims");
        let level = level_trims(text, source, preset, &b1);
        progress("climbs and descents");
        let climbs = climb_slopes(text, source, preset, &b3);
        progress("trim curves");
        let level_curves = level_trim_curves(text, source, preset, &b1);
        let climb_curves = climb_trim_curves(text, source, preset, &b3);
        let trims_sas = HelicopterParams::from_toml_str(text, source)
            .ok()
            .and_then(|p| p.sas)
            .is_some_and(|s| preset.sas.unwrap_or(s.enabled));
        Ok(Self {
            model_config: source.to_string(),
            hover_condition: hover,
            trims_sas,
            frequency_responses: responses,
            roll_hq: roll,
            level_trims: level,
            climbs,
            level_curves,
            climb_curves,
            model_responses: models,
        })
    }

    /// The Markdown summary.
    pub fn to_markdown(&self, figures: crate::viz::figure::FigureFormat) -> String {
        let ext = figures.extension();
        use std::fmt::Write;
        let mut md = String::new();
        let _ = writeln!(
            md,
            "# rotorsim against UH-60A flight test\n\nModel: {}. Data: `assets/flight-test/` (citations in each file).\n",
            self.model_config
        );
        let _ = writeln!(
            md,
            "## Hover frequency responses (Fletcher 1995, Fig. 3)\n\nCondition: {} lb, CG FS {} in, density altitude {} ft (sea level assumed: the paper gives none); SAS/FPS off (no pitch-bias actuator), stabilator held at 40°, as flown. Band {}–{} rad/s where flight γ² ≥ {}.\n\n| response | points | mean abs Δgain dB | mean Δgain dB | RMS Δgain dB | RMS Δphase deg | worst abs Δphase deg (at rad/s) |\n|---|---|---|---|---|---|---|",
            self.hover_condition.weight_lb,
            self.hover_condition.cg_fs_in,
            self.hover_condition.density_altitude_ft,
            BAND_RAD_S.0,
            BAND_RAD_S.1,
            MIN_COHERENCE
        );
        for r in &self.frequency_responses {
            let _ = match r {
                Ok(e) => writeln!(
                    md,
                    "| {} | {} | {:.2} | {:+.2} | {:.2} | {:.1} | {:.1} ({:.2}) |",
                    e.response,
                    e.points,
                    e.mean_gain_error_db,
                    e.mean_signed_gain_error_db,
                    e.rms_gain_error_db,
                    e.rms_phase_error_deg,
                    e.worst_phase_error_deg,
                    e.worst_phase_at_rad_s
                ),
                Err(e) => writeln!(md, "| failed: {e} | | | | | | |"),
            };
        }
        match &self.roll_hq {
            Ok(r) => {
                let _ = writeln!(
                    md,
                    "\nRoll attitude φ/δlat (ADS-33E-PRF §3.3.2.1 definitions on the same responses):\n\n| | ω180 rad/s | ωBW rad/s | τp s |\n|---|---|---|---|\n| flight | {:.2} | {:.2} | {:.3} |\n| model | {:.2} | {:.2} | {:.3} |",
                    r.flight_w180_rad_s,
                    r.flight_bandwidth_rad_s,
                    r.flight_phase_delay_s,
                    r.model_w180_rad_s,
                    r.model_bandwidth_rad_s,
                    r.model_phase_delay_s
                );
            }
            Err(e) => {
                let _ = writeln!(md, "\nRoll bandwidth: failed: {e}");
            }
        }
        let _ = writeln!(
            md,
            "\n![p/δlat](bode_p_lat.{ext}) ![q/δlon](bode_q_lon.{ext})\n"
        );
        let _ = writeln!(
            md,
            "## Level trims (Ballin, TM-88360 Fig. B1, `aefa_test` ≥ 45 kt)\n\nCondition: 16,000 lb, CG FS 351.0 / WL 231.5 in, density altitude 5,250 ft; UH-60A SAS {}.\n",
            if self.trims_sas { "on" } else { "off" }
        );
        match &self.level_trims {
            Ok(v) => {
                let _ = writeln!(
                    md,
                    "| quantity | unit | mean abs error | worst abs error |\n|---|---|---|---|"
                );
                for t in v {
                    let _ = writeln!(
                        md,
                        "| {} | {} | {:.2} | {:.2} |",
                        t.quantity, t.unit, t.mean_error, t.worst_error
                    );
                }
                // Where each error is: the sign and the speed say more than the mean.
                let _ = writeln!(
                    md,
                    "\nModel − flight at each flight point (its airspeed in kt: the error; the longitudinal cyclic in Fig. B1's sense, 0 = full forward, so + is aft of the flight test):\n\n| quantity | unit | errors |\n|---|---|---|"
                );
                for t in v {
                    let points: Vec<String> = t
                        .signed_errors()
                        .iter()
                        .map(|(x, e)| format!("{x:.0}: {e:+.2}"))
                        .collect();
                    let _ = writeln!(
                        md,
                        "| {} | {} | {} |",
                        t.quantity,
                        t.unit,
                        points.join(" · ")
                    );
                }
            }
            Err(e) => {
                let _ = writeln!(md, "failed: {e}\n");
            }
        }
        figure_link(&mut md, &self.level_curves, "trims", ext, "kt");
        let _ = writeln!(
            md,
            "## Climbs and descents at 100 kt (Ballin Fig. B3; the slopes are compared)\n"
        );
        match &self.climbs {
            Ok(c) => {
                let _ = writeln!(
                    md,
                    "| slope per 1000 ft/min | flight | model |\n|---|---|---|\n| collective % | {:.2} | {:.2} |\n| main-rotor power hp | {:.0} | {:.0} |",
                    c.flight_collective, c.model_collective, c.flight_power_hp, c.model_power_hp
                );
            }
            Err(e) => {
                let _ = writeln!(md, "failed: {e}");
            }
        }
        figure_link(&mut md, &self.climb_curves, "climbs", ext, "× 1000 ft/min");
        md
    }

    /// The figures: (file stem, figure).
    pub fn figures(&self) -> Vec<(String, crate::viz::figure::Figure<'_>)> {
        let mut out = Vec::new();
        for (r, m) in self.frequency_responses.iter().zip(&self.model_responses) {
            if let (Ok(e), Some(m)) = (r, m) {
                out.push((
                    format!("bode_{}", e.response),
                    crate::viz::figures::validation_bode(e, m),
                ));
            }
        }
        let trims = [
            (
                "trims",
                &self.level_curves,
                "Level trims: model against flight test and GENHEL (Ballin 1987, Fig. B1; 16,000 lb, 5,250 ft)",
                "true airspeed (kt)",
                (40.0, 160.0),
            ),
            (
                "climbs",
                &self.climb_curves,
                "Climbs and descents at 100 kt: model against flight test and GENHEL (Ballin 1987, Fig. B3)",
                "rate of climb (1000 ft/min)",
                (-3.0, 3.0),
            ),
        ];
        for (stem, curves, title, x_desc, x) in trims {
            if let Ok(t) = curves {
                out.push((
                    stem.to_string(),
                    crate::viz::figures::validation_trims(title, x_desc, x, t),
                ));
            }
        }
        out
    }
}

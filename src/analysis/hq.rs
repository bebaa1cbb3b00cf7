//! Handling-qualities "virtual flight test" on the nonlinear model (pure: no files, clocks or
//! GPU): automated frequency sweeps and attitude captures with the PID holds keeping the other
//! axes near trim, and the analysis pipeline from a [`TimeHistory`] to the ADS-33 metrics.
//!
//! The swept axis input is trim + sweep + a weak "pilot" drift hold on that axis's attitude
//! (crossover `drift_hold_rad_s`, below the sweep band), as a test pilot keeps the aircraft
//! near trim during a sweep; the recorded input is the total stick, so the frequency response
//! from it is that of the aircraft, not of the hold. Attitude responses are estimated as rate
//! responses (p/δlat, q/δlon, r/δped) and integrated in the frequency domain (÷ jω), which
//! is consistent for the small attitudes of a sweep. Heave: ḣ/δcoll only (ADS-33 heave uses
//! a time-domain fit, not done here).

use crate::analysis::LinearModel;
use crate::analysis::bandwidth::{Bandwidth, BandwidthConfig, BandwidthError, bandwidth};
use crate::analysis::boundaries::ChartAxis;
use crate::analysis::frf::{Frf, FrfConfig, FrfError, IoRecord, estimate};
use crate::analysis::history::TimeHistory;
use crate::analysis::quickness::{QuicknessError, QuicknessPoint, quickness};
use crate::analysis::sweep::SweepConfig;
use crate::model::{Environment, Helicopter, PilotInputs, State, StepError, TrimPoint};
use crate::pilot::autopilot::{Autopilot, AutopilotGains, Targets};
use crate::pilot::signals::Axis;

/// The response axis under test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum HqAxis {
    /// φ/δlat.
    Roll,
    /// θ/δlon.
    Pitch,
    /// ψ/δped.
    Yaw,
    /// ḣ/δcoll.
    Heave,
}

impl HqAxis {
    /// The control swept.
    pub fn control(self) -> Axis {
        match self {
            HqAxis::Roll => Axis::Lateral,
            HqAxis::Pitch => Axis::Longitudinal,
            HqAxis::Yaw => Axis::Pedal,
            HqAxis::Heave => Axis::Collective,
        }
    }
    /// Whether the response is an attitude (bandwidth applies); heave is not.
    pub fn is_attitude(self) -> bool {
        self != HqAxis::Heave
    }
    /// Index of the rate (p, q, r) in [`TimeHistory::rates`], for attitude axes.
    pub fn rate_index(self) -> Option<usize> {
        match self {
            HqAxis::Roll => Some(0),
            HqAxis::Pitch => Some(1),
            HqAxis::Yaw => Some(2),
            HqAxis::Heave => None,
        }
    }
    /// Row of the output rate in the linear model's state (p, q, r, or w for heave).
    pub fn linear_row(self) -> usize {
        match self {
            HqAxis::Roll => 3,
            HqAxis::Pitch => 4,
            HqAxis::Yaw => 5,
            HqAxis::Heave => 2,
        }
    }
    /// The boundary-chart axis.
    pub fn chart_axis(self) -> Option<ChartAxis> {
        match self {
            HqAxis::Roll => Some(ChartAxis::Roll),
            HqAxis::Pitch => Some(ChartAxis::Pitch),
            HqAxis::Yaw => Some(ChartAxis::Yaw),
            HqAxis::Heave => None,
        }
    }
    /// Name of the response for reports.
    pub fn response_name(self) -> &'static str {
        match self {
            HqAxis::Roll => "phi/dlat",
            HqAxis::Pitch => "theta/dlon",
            HqAxis::Yaw => "psi/dped",
            HqAxis::Heave => "hdot/dcoll",
        }
    }
    /// The output signal of the FRF: the rate (rad/s) or the climb rate (m/s).
    pub fn output(self, r: &TimeHistory, k: usize) -> f64 {
        match self.rate_index() {
            Some(i) => r.rates[k][i],
            None => r.climb_rate[k],
        }
    }
    /// The attitude (rad) for quickness and the drift hold; climb rate for heave.
    pub fn attitude(self, r: &TimeHistory, k: usize) -> f64 {
        match self.rate_index() {
            Some(i) => r.euler[k][i],
            None => r.climb_rate[k],
        }
    }
    /// Autopilot targets that hold every other axis at the trim condition.
    pub fn off_axis_targets(self, trim: &TrimPoint) -> Targets {
        let (_, _, yaw) = trim.state.euler();
        let v = trim.state.velocity_ned();
        let (sy, cy) = yaw.sin_cos();
        let (u_h, v_h) = (cy * v.x + sy * v.y, -sy * v.x + cy * v.y);
        let all = Targets {
            forward_speed: Some(u_h),
            lateral_speed: Some(v_h),
            heading: Some(yaw),
            height: Some(trim.state.altitude()),
            ..Default::default()
        };
        match self {
            HqAxis::Roll => Targets {
                lateral_speed: None,
                ..all
            },
            HqAxis::Pitch => Targets {
                forward_speed: None,
                ..all
            },
            HqAxis::Yaw => Targets {
                heading: None,
                ..all
            },
            HqAxis::Heave => Targets {
                height: None,
                ..all
            },
        }
    }
    /// Sign of the control derivative: + when +% increases the response (right stick rolls
    /// right, right pedal yaws right, collective up climbs; forward stick pitches nose down).
    pub fn control_sign(self) -> f64 {
        match self {
            HqAxis::Pitch => -1.0,
            _ => 1.0,
        }
    }
}

/// Quasi-steady control power of the swept control on the axis's rate (rate/s per %), from the
/// linear model with its actuator, servo and rotor states residualised
/// ([`LinearModel::quasi_steady`]).
pub fn control_power(lin: &LinearModel, axis: HqAxis) -> f64 {
    let (row, col) = (axis.linear_row(), axis.control().index());
    lin.quasi_steady().map_or(0.0, |(_, b)| b[(row, col)])
}

/// Drift-hold gain (% per rad of attitude) giving crossover `wc` (rad/s) on a rate response
/// with quasi-steady damping |A_rr| and control power `control_power`: k = wc·|A_rr|/|power|.
pub fn drift_hold_gain(lin: &LinearModel, axis: HqAxis, wc: f64) -> f64 {
    let row = axis.linear_row();
    let Some((a, b)) = lin.quasi_steady() else {
        return 0.0;
    };
    let p = b[(row, axis.control().index())].abs();
    if p == 0.0 || !axis.is_attitude() {
        0.0
    } else {
        wc * a[(row, row)].abs() / p
    }
}

/// A sweep flight test.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTest {
    /// Axis.
    pub axis: HqAxis,
    /// Sweep shape.
    pub sweep: SweepConfig,
    /// Number of records (their sign alternates).
    pub records: usize,
    /// Integration step (s).
    pub dt: f64,
    /// Drift-hold gain on the swept axis (% per rad of attitude error, 0 = none).
    pub drift_hold_pct_per_rad: f64,
}

fn sample(state: &State, u: &PilotInputs) -> ([f64; 4], [f64; 3], [f64; 3], f64) {
    let (r, p, y) = state.euler();
    let w = state.angular_velocity_body;
    (
        u.to_array(),
        [w.x, w.y, w.z],
        [r, p, y],
        -state.velocity_ned().z,
    )
}

/// Flies one record of `duration` s from trim: the swept control is trim + `input(t)` + the
/// drift hold, the others come from the autopilot. `progress` receives the simulated time.
#[expect(
    clippy::too_many_arguments,
    reason = "one flight-test run needs all of them"
)]
fn fly_record(
    heli: &Helicopter,
    trim: &TrimPoint,
    env: &Environment<'_>,
    gains: &AutopilotGains,
    axis: HqAxis,
    duration: f64,
    dt: f64,
    mut input: impl FnMut(f64, &State) -> f64,
    progress: &mut dyn FnMut(f64),
) -> Result<TimeHistory, StepError> {
    let targets = axis.off_axis_targets(trim);
    let mut ap = Autopilot::new(gains.clone(), trim.inputs);
    let mut s = trim.state;
    let n = (duration / dt).round() as usize;
    let mut rec = TimeHistory::default();
    let ci = axis.control().index();
    for k in 0..=n {
        let mut u = ap.update(&s, &targets, &trim.inputs, dt).to_array();
        u[ci] = (trim.inputs.to_array()[ci] + input(s.time, &s)).clamp(0.0, 100.0);
        let u = PilotInputs::from_array(u);
        let (ui, rates, euler, climb) = sample(&s, &u);
        rec.push(k as f64 * dt, ui, rates, euler, climb);
        if k == n {
            break;
        }
        s = heli.step(&s, &u, env, dt)?.state;
        if k % 256 == 0 {
            progress(s.time);
        }
    }
    Ok(rec)
}

/// The largest excursion of a roll or pitch sweep's own attitude from trim (deg) for its
/// records to count as a small-perturbation test. A response identified from records that
/// wander further belongs to other flight conditions (the attitude changes the trim's
/// speeds and forces). Measured: `analyze`'s default sweeps stay within 11° (hover roll 5.1°,
/// pitch 3.1°; 60–120 kt within 10.1°); `validate`'s hover pitch sweep (Fletcher's condition:
/// stabilator held, no PBA, 0.3–24 rad/s) wanders 37° with the first gain and 8° with four
/// times it (thesis rotor: 95° and 13°); its roll sweep stays within 10.4° (thesis 14.95°).
pub const SWEEP_ATTITUDE_LIMIT_DEG: f64 = 15.0;

/// How often [`run_sweeps`] doubles the drift hold's gain, at most, when a roll or pitch
/// sweep's attitude wanders past [`SWEEP_ATTITUDE_LIMIT_DEG`]: as a test pilot holds tighter.
pub const DRIFT_HOLD_DOUBLINGS: u32 = 3;

/// A sweep test that could not be flown.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// The model diverged.
    #[error(transparent)]
    Step(#[from] StepError),
    /// The swept attitude wandered past the limit even with the strongest drift hold.
    #[error(
        "the {axis:?} sweep's attitude wandered {excursion_deg:.1}° from trim (limit \
         {limit_deg}°), also with the drift hold's gain doubled {doublings} times to \
         {gain_pct_per_rad:.2} %/rad: the aircraft's slow instability outruns the hold, and a \
         response identified from such records would belong to other flight conditions; use \
         a smaller sweep amplitude or a stronger hold"
    )]
    Wandered {
        /// The swept axis.
        axis: HqAxis,
        /// The largest excursion of its attitude from trim (deg).
        excursion_deg: f64,
        /// [`SWEEP_ATTITUDE_LIMIT_DEG`].
        limit_deg: f64,
        /// The last drift-hold gain tried (% per rad).
        gain_pct_per_rad: f64,
        /// [`DRIFT_HOLD_DOUBLINGS`].
        doublings: u32,
    },
}

/// Runs the sweep records from trim. `progress` receives the fraction done (0..1), never
/// going back (a sweep flown again holds the bar until it passes where the last one got).
///
/// A roll or pitch sweep with a drift hold (gain > 0) whose attitude wanders more than
/// [`SWEEP_ATTITUDE_LIMIT_DEG`] from trim, or whose model diverges on the way (the far end of
/// wandering), is flown again with the drift hold's gain doubled, up to
/// [`DRIFT_HOLD_DOUBLINGS`] times; then it is [`SweepError::Wandered`] (or the last
/// attempt's [`SweepError::Step`]). (The frequency response is taken from the total stick,
/// hold included, so a stronger hold does not bias it.) Records within the limit the first
/// time are the only ones flown, unchanged.
pub fn run_sweeps(
    heli: &Helicopter,
    trim: &TrimPoint,
    env: &Environment<'_>,
    gains: &AutopilotGains,
    test: &SweepTest,
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<TimeHistory>, SweepError> {
    let checked =
        matches!(test.axis, HqAxis::Roll | HqAxis::Pitch) && test.drift_hold_pct_per_rad > 0.0;
    let a0 = attitude_of(&trim.state, test.axis);
    let mut shown = 0.0;
    retry_with_stronger_hold(
        test.axis,
        test.drift_hold_pct_per_rad,
        checked,
        |k| {
            fly_sweeps(heli, trim, env, gains, test, k, &mut |f| {
                if f > shown {
                    shown = f;
                    progress(f);
                }
            })
        },
        |recs| {
            recs.iter()
                .flat_map(|r| &r.euler)
                .map(|e| {
                    let a = if test.axis == HqAxis::Roll {
                        e[0]
                    } else {
                        e[1]
                    };
                    (a - a0).abs().to_degrees()
                })
                .fold(0.0, f64::max)
        },
    )
}

/// [`run_sweeps`]'s loop: `fly(k)` with the drift-hold gain `k` from `k0`, doubled after an
/// attempt that diverged or whose `excursion_deg` passed the limit (only when `checked`).
fn retry_with_stronger_hold<T>(
    axis: HqAxis,
    k0: f64,
    checked: bool,
    mut fly: impl FnMut(f64) -> Result<T, StepError>,
    excursion_deg: impl Fn(&T) -> f64,
) -> Result<T, SweepError> {
    let mut k = k0;
    let mut doublings = 0;
    loop {
        let last = doublings == DRIFT_HOLD_DOUBLINGS;
        match fly(k) {
            Err(e) if !checked || last => return Err(e.into()),
            Err(_) => {}
            Ok(recs) => {
                if !checked {
                    return Ok(recs);
                }
                let excursion_deg = excursion_deg(&recs);
                if excursion_deg <= SWEEP_ATTITUDE_LIMIT_DEG {
                    return Ok(recs);
                }
                if last {
                    return Err(SweepError::Wandered {
                        axis,
                        excursion_deg,
                        limit_deg: SWEEP_ATTITUDE_LIMIT_DEG,
                        gain_pct_per_rad: k,
                        doublings,
                    });
                }
            }
        }
        k *= 2.0;
        doublings += 1;
    }
}

/// The records of `test` with drift-hold gain `k` (% per rad).
fn fly_sweeps(
    heli: &Helicopter,
    trim: &TrimPoint,
    env: &Environment<'_>,
    gains: &AutopilotGains,
    test: &SweepTest,
    k: f64,
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<TimeHistory>, StepError> {
    let axis = test.axis;
    let duration = test.sweep.record_s();
    let total = duration * test.records as f64;
    let (a0, i0) = (
        attitude_of(&trim.state, axis),
        axis.rate_index().unwrap_or(0),
    );
    (0..test.records)
        .map(|r| {
            let sign = if r % 2 == 0 { 1.0 } else { -1.0 };
            let sweep = test.sweep;
            let input = |t: f64, s: &State| {
                let hold = if axis.is_attitude() {
                    let e = attitude_of(s, axis) - a0;
                    let e = if i0 == 2 { wrap(e) } else { e };
                    -k * axis.control_sign() * e
                } else {
                    0.0
                };
                sign * sweep.value(t) + hold
            };
            let done = r as f64 * duration;
            fly_record(
                heli,
                trim,
                env,
                gains,
                axis,
                duration,
                test.dt,
                input,
                &mut |t| progress((done + t) / total),
            )
        })
        .collect()
}

fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    a - t * ((a + std::f64::consts::PI) / t).floor()
}

fn attitude_of(s: &State, axis: HqAxis) -> f64 {
    let (r, p, y) = s.euler();
    match axis {
        HqAxis::Roll => r,
        HqAxis::Pitch => p,
        HqAxis::Yaw => y,
        HqAxis::Heave => -s.velocity_ned().z,
    }
}

/// The sweep analysis of one axis.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepAnalysis {
    /// Response output/input: attitude (rad per %) for roll/pitch/yaw, ḣ (m/s per %) for heave.
    pub frf: Frf,
    /// The ADS-33 metrics (attitude axes), or why they could not be found.
    pub bandwidth: Option<Result<Bandwidth, BandwidthError>>,
}

/// Block-averages `x` by `k` (the same on input and output, so the FRF ratio is unchanged).
fn decimate(x: &[f64], k: usize) -> Vec<f64> {
    x.chunks_exact(k)
        .map(|c| c.iter().sum::<f64>() / k as f64)
        .collect()
}

/// Errors of the sweep analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HqError {
    /// A record is unusable.
    #[error("record {index}: {message}")]
    Record {
        /// Record index.
        index: usize,
        /// What is wrong.
        message: String,
    },
    /// The spectral estimate failed.
    #[error(transparent)]
    Frf(#[from] FrfError),
    /// The capture failed.
    #[error(transparent)]
    Quickness(#[from] QuicknessError),
}

/// Turns recordings into input/output records for `axis` (input: the swept control minus its
/// first value; output: the rate or climb rate), block-averaged to about 16 samples per period
/// of `w_max`.
pub fn io_records(
    recs: &[TimeHistory],
    axis: HqAxis,
    w_max: f64,
) -> Result<Vec<IoRecord>, HqError> {
    let ci = axis.control().index();
    recs.iter()
        .enumerate()
        .map(|(index, r)| {
            let dt = r.dt().ok_or_else(|| HqError::Record {
                index,
                message: "fewer than 2 samples or a time step that is not constant".into(),
            })?;
            let k = ((std::f64::consts::TAU / w_max / 16.0 / dt).floor() as usize).max(1);
            let u0 = r.inputs[0][ci];
            // Pitch: aft stick positive (nose up), the ADS-33 sign convention.
            let sign = axis.control_sign();
            let input: Vec<f64> = r.inputs.iter().map(|u| sign * (u[ci] - u0)).collect();
            let output: Vec<f64> = (0..r.len()).map(|j| axis.output(r, j)).collect();
            Ok(IoRecord {
                dt: dt * k as f64,
                input: decimate(&input, k),
                output: decimate(&output, k),
            })
        })
        .collect()
}

/// Frequency response and metrics of `axis` from recordings. The input is the swept control
/// with the sign of [`HqAxis::control_sign`] (aft stick positive for pitch).
pub fn analyze_sweeps(
    recs: &[TimeHistory],
    axis: HqAxis,
    frf_cfg: &FrfConfig,
    bw_cfg: &BandwidthConfig,
) -> Result<SweepAnalysis, HqError> {
    let w_max = frf_cfg.omega.last().copied().unwrap_or(12.0);
    let io = io_records(recs, axis, w_max)?;
    let rate = estimate(&io, frf_cfg)?;
    if axis.is_attitude() {
        let frf = rate.integrated();
        let bw = bandwidth(&frf, bw_cfg);
        Ok(SweepAnalysis {
            frf,
            bandwidth: Some(bw),
        })
    } else {
        Ok(SweepAnalysis {
            frf: rate,
            bandwidth: None,
        })
    }
}

/// An attitude-capture test: pulses of increasing size on the axis's control.
#[derive(Debug, Clone, PartialEq)]
pub struct QuicknessTest {
    /// Axis (roll or pitch).
    pub axis: HqAxis,
    /// Pulse amplitudes (% of travel), in the direction that increases the attitude.
    pub amplitudes_pct: Vec<f64>,
    /// Pulse width (s).
    pub pulse_s: f64,
    /// Capture length (s) from the pulse start (1 s of trim precedes it).
    pub capture_s: f64,
    /// After the pulse, hold the new attitude (PD on the swept axis, engaged once the rate
    /// has fallen below 10 % of its peak), as the thesis's "inputs that hold the attitude".
    pub hold: bool,
    /// Hold gain (% per rad); its rate gain is `hold_gain / 4` (% per rad/s).
    pub hold_gain_pct_per_rad: f64,
    /// Integration step (s).
    pub dt: f64,
}

/// One capture: its recording and point.
#[derive(Debug, Clone, PartialEq)]
pub struct Capture {
    /// Pulse amplitude (%).
    pub amplitude_pct: f64,
    /// The recording (from 1 s before the pulse).
    pub history: TimeHistory,
    /// The quickness point.
    pub point: QuicknessPoint,
}

/// Runs the captures from trim; `progress` receives the fraction done.
pub fn run_quickness(
    heli: &Helicopter,
    trim: &TrimPoint,
    env: &Environment<'_>,
    gains: &AutopilotGains,
    test: &QuicknessTest,
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<Capture>, HqError> {
    let axis = test.axis;
    let lead = 1.0;
    let duration = lead + test.capture_s;
    let n = test.amplitudes_pct.len().max(1) as f64;
    let ri = axis.rate_index().unwrap_or(0);
    let mut out = Vec::new();
    for (i, &amp) in test.amplitudes_pct.iter().enumerate() {
        let a = amp * axis.control_sign();
        let mut peak: f64 = 0.0;
        let mut hold_at: Option<f64> = None;
        let (pulse, hold, k) = (test.pulse_s, test.hold, test.hold_gain_pct_per_rad);
        let input = |t: f64, s: &State| {
            let tau = t - lead;
            let rate = s.angular_velocity_body[ri] * axis.control_sign() * a.signum();
            peak = peak.max(rate);
            if (0.0..pulse).contains(&tau) {
                return a;
            }
            if tau < 0.0 || !hold {
                return 0.0;
            }
            if hold_at.is_none() && rate < 0.1 * peak {
                hold_at = Some(attitude_of(s, axis));
            }
            match hold_at {
                Some(target) => {
                    let e = attitude_of(s, axis) - target;
                    -axis.control_sign() * (k * e + k / 4.0 * s.angular_velocity_body[ri])
                }
                None => 0.0,
            }
        };
        let done = i as f64;
        let rec = fly_record(
            heli,
            trim,
            env,
            gains,
            axis,
            duration,
            test.dt,
            input,
            &mut |t| progress((done + t / duration) / n),
        )
        .map_err(|e| HqError::Record {
            index: i,
            message: e.to_string(),
        })?;
        let rates: Vec<f64> = rec.rates.iter().map(|r| r[ri]).collect();
        let att: Vec<f64> = rec.euler.iter().map(|e| e[ri]).collect();
        let point = quickness(&rates, &att)?;
        out.push(Capture {
            amplitude_pct: amp,
            history: rec,
            point,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_diverged_or_wandering_sweep_is_flown_again_with_a_doubled_hold() {
        // Diverges, then wanders (20° > 15°), then holds: three attempts at 1, 2, 4 %/rad.
        let mut tried = Vec::new();
        let r = retry_with_stronger_hold(
            HqAxis::Roll,
            1.0,
            true,
            |k| {
                tried.push(k);
                match tried.len() {
                    1 => Err(StepError::NonFinite { time: 3.0 }),
                    2 => Ok(20.0),
                    _ => Ok(5.0),
                }
            },
            |x: &f64| *x,
        );
        assert_eq!(r, Ok(5.0));
        assert_eq!(tried, [1.0, 2.0, 4.0]);
        // Diverging at every gain: the last attempt's error, after every doubling.
        let mut n = 0;
        let r = retry_with_stronger_hold(
            HqAxis::Pitch,
            1.0,
            true,
            |_| {
                n += 1;
                Err::<f64, _>(StepError::NonFinite { time: n as f64 })
            },
            |x| *x,
        );
        assert_eq!(n, DRIFT_HOLD_DOUBLINGS + 1);
        assert_eq!(
            r,
            Err(SweepError::Step(StepError::NonFinite { time: n as f64 }))
        );
        // Wandering at every gain: said with the last gain tried.
        let r = retry_with_stronger_hold(HqAxis::Roll, 1.0, true, |_| Ok(30.0), |x| *x);
        assert!(
            matches!(r, Err(SweepError::Wandered { gain_pct_per_rad, doublings, .. })
                if gain_pct_per_rad == 8.0 && doublings == DRIFT_HOLD_DOUBLINGS),
            "{r:?}"
        );
        // Without a hold to strengthen (yaw, heave, or no drift hold): flown once.
        let mut n = 0;
        let r = retry_with_stronger_hold(
            HqAxis::Yaw,
            0.0,
            false,
            |_| {
                n += 1;
                Err::<f64, _>(StepError::NonFinite { time: 1.0 })
            },
            |x| *x,
        );
        assert_eq!(n, 1);
        assert!(r.is_err());
        assert_eq!(
            retry_with_stronger_hold(HqAxis::Yaw, 0.0, false, |_| Ok(90.0), |x| *x),
            Ok(90.0)
        );
    }
}

//! ADS-33 small-amplitude metrics from an attitude frequency response (pure): ω180, the phase
//! and gain bandwidths, the bandwidth for the response type, phase delay (two-point or
//! least-squares) and the coherence over the band used (ADS-33E-PRF §3.3.2; ads33.md §1).

use super::frf::Frf;

/// Response type: decides which bandwidth counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ResponseType {
    /// Rate response (the UH-60A without AFCS): ωBW = min(ωBW,gain, ωBW,phase).
    Rate,
    /// Attitude command / attitude hold: ωBW = ωBW,phase.
    Attitude,
}

/// Settings of the metric extraction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandwidthConfig {
    /// Response type.
    pub response_type: ResponseType,
    /// Points with coherence below this are not used for the crossings (ADS-33: 0.6).
    pub min_coherence: f64,
    /// Report the least-squares phase delay (a line fitted over ω180..2ω180) instead of the
    /// two-point value.
    pub least_squares: bool,
}

impl Default for BandwidthConfig {
    fn default() -> Self {
        Self {
            response_type: ResponseType::Rate,
            min_coherence: 0.6,
            least_squares: false,
        }
    }
}

/// The metrics (SI: rad/s, s).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Bandwidth {
    /// Lowest frequency where the phase crosses −180° (rad/s).
    pub w180_rad_s: f64,
    /// Frequency where the phase is −135° (rad/s).
    pub bandwidth_phase_rad_s: f64,
    /// Frequency where the gain is 6 dB above the gain at ω180 (rad/s); `None` when the gain
    /// never reaches it inside the coherent band.
    pub bandwidth_gain_rad_s: Option<f64>,
    /// The bandwidth for the response type (rad/s).
    pub bandwidth_rad_s: f64,
    /// The phase delay reported (two-point or least-squares, per the settings) (s).
    pub phase_delay_s: f64,
    /// Two-point phase delay −(Φ(2ω180) + 180°)/(2ω180) (s).
    pub phase_delay_two_point_s: f64,
    /// Least-squares phase delay: −slope/2 of a line fitted to the phase over ω180..2ω180 (s).
    pub phase_delay_least_squares_s: Option<f64>,
    /// Phase at 2ω180 (deg).
    pub phase_at_2w180_deg: f64,
    /// Gain at ω180 (dB).
    pub gain_at_w180_db: f64,
    /// Lowest coherence over the band used (from the lower bandwidth to 2ω180).
    pub min_coherence_in_band: f64,
    /// Whether that coherence meets the threshold.
    pub coherence_ok: bool,
    /// ωBW,gain < ωBW,phase: the aircraft may be PIO-prone (ADS-33 §3.3.2).
    pub pio_prone: bool,
    /// Response type used.
    pub response_type: ResponseType,
}

/// The response does not give the metrics.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BandwidthError {
    /// Too few coherent points.
    #[error("only {0} points have coherence >= {1}: the record does not support the metrics")]
    Incoherent(usize, f64),
    /// The phase never reaches a level in the coherent band.
    #[error(
        "the phase does not cross {level_deg} deg in the coherent band ({lo:.2}..{hi:.2} rad/s, phase {first:.0}..{last:.0} deg)"
    )]
    NoCrossing {
        /// Phase level (deg).
        level_deg: f64,
        /// Band start (rad/s).
        lo: f64,
        /// Band end (rad/s).
        hi: f64,
        /// Phase at the band start (deg).
        first: f64,
        /// Phase at the band end (deg).
        last: f64,
    },
    /// 2ω180 is beyond the coherent band.
    #[error(
        "2*w180 = {0:.2} rad/s is above the highest coherent frequency {1:.2} rad/s: extend the sweep"
    )]
    BeyondBand(f64, f64),
}

/// Linear interpolation of `y` at `x` in log-frequency between grid points.
fn interp_log(w: &[f64], y: &[f64], x: f64) -> f64 {
    let k = w.partition_point(|v| *v < x).clamp(1, w.len() - 1);
    let (w0, w1) = (w[k - 1].ln(), w[k].ln());
    let a = if w1 > w0 {
        (x.ln() - w0) / (w1 - w0)
    } else {
        0.0
    };
    y[k - 1] + a * (y[k] - y[k - 1])
}

/// First frequency where `y` falls through `level`, searching upward (log interpolation).
fn first_crossing_down(w: &[f64], y: &[f64], level: f64) -> Option<f64> {
    (1..w.len()).find_map(|k| {
        (y[k - 1] > level && y[k] <= level).then(|| {
            let a = (y[k - 1] - level) / (y[k - 1] - y[k]);
            (w[k - 1].ln() + a * (w[k].ln() - w[k - 1].ln())).exp()
        })
    })
}

/// Extracts the metrics from an attitude response (attitude/control).
pub fn bandwidth(frf: &Frf, cfg: &BandwidthConfig) -> Result<Bandwidth, BandwidthError> {
    let gain_all = frf.gain_db();
    let phase_all = frf.phase_deg();
    let keep: Vec<usize> = (0..frf.omega.len())
        .filter(|&k| frf.coherence[k] >= cfg.min_coherence && frf.h[k].norm().is_finite())
        .collect();
    if keep.len() < 4 {
        return Err(BandwidthError::Incoherent(keep.len(), cfg.min_coherence));
    }
    let w: Vec<f64> = keep.iter().map(|&k| frf.omega[k]).collect();
    let gain: Vec<f64> = keep.iter().map(|&k| gain_all[k]).collect();
    // Unwrap again over the kept points only (gaps may skip a branch).
    let mut phase = super::frf::unwrap_deg(keep.iter().map(|&k| phase_all[k]));
    // Anchor the branch at 1 rad/s (the first kept point from there): an attitude response
    // there is an integrator's −90° less the lag of the rate response, between −315° and
    // +45°. Lower frequencies are no anchor: an unstable low-frequency oscillation (the hover
    // lateral one, 0.5 rad/s) adds +180° below it, which put the whole curve a turn off.
    let at = w.iter().position(|&x| x >= 1.0).unwrap_or(0);
    while phase[at] > 45.0 {
        phase.iter_mut().for_each(|p| *p -= 360.0);
    }
    while phase[at] <= -315.0 {
        phase.iter_mut().for_each(|p| *p += 360.0);
    }
    let (lo, hi) = (w[0], w[w.len() - 1]);
    let no = |level_deg| BandwidthError::NoCrossing {
        level_deg,
        lo,
        hi,
        first: phase[0],
        last: phase[phase.len() - 1],
    };
    let w180 = first_crossing_down(&w, &phase, -180.0).ok_or_else(|| no(-180.0))?;
    let bw_phase = first_crossing_down(&w, &phase, -135.0).ok_or_else(|| no(-135.0))?;
    let g180 = interp_log(&w, &gain, w180);
    // ωBW,gain: the highest frequency below ω180 where the gain is still 6 dB above G(ω180).
    let target = g180 + 6.0;
    let below: Vec<usize> = (0..w.len()).filter(|&k| w[k] <= w180).collect();
    let bw_gain = below.iter().rev().find_map(|&k| {
        (k + 1 < w.len() && gain[k] >= target && gain[k + 1] < target).then(|| {
            let a = (gain[k] - target) / (gain[k] - gain[k + 1]);
            (w[k].ln() + a * (w[k + 1].ln() - w[k].ln())).exp()
        })
    });
    let w2 = 2.0 * w180;
    if w2 > hi {
        return Err(BandwidthError::BeyondBand(w2, hi));
    }
    let phase2 = interp_log(&w, &phase, w2);
    let tau_2pt = -(phase2 + 180.0).to_radians() / w2;
    // Least squares over ω180..2ω180: phase (rad) = a + b ω; τp = −b/2.
    let pts: Vec<(f64, f64)> = (0..w.len())
        .filter(|&k| w[k] >= w180 && w[k] <= w2)
        .map(|k| (w[k], phase[k].to_radians()))
        .collect();
    let tau_ls = (pts.len() >= 3).then(|| {
        let n = pts.len() as f64;
        let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
        let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
        let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
        -(sxy / sxx) / 2.0
    });
    let bw = match (cfg.response_type, bw_gain) {
        (ResponseType::Rate, Some(g)) => g.min(bw_phase),
        _ => bw_phase,
    };
    let band_lo = bw_gain.map_or(bw_phase, |g| g.min(bw_phase));
    let min_coh = (0..frf.omega.len())
        .filter(|&k| frf.omega[k] >= band_lo && frf.omega[k] <= w2)
        .map(|k| {
            let c = frf.coherence[k];
            if c.is_nan() { 0.0 } else { c }
        })
        .fold(1.0, f64::min);
    let tau = if cfg.least_squares {
        tau_ls.unwrap_or(tau_2pt)
    } else {
        tau_2pt
    };
    Ok(Bandwidth {
        w180_rad_s: w180,
        bandwidth_phase_rad_s: bw_phase,
        bandwidth_gain_rad_s: bw_gain,
        bandwidth_rad_s: bw,
        phase_delay_s: tau,
        phase_delay_two_point_s: tau_2pt,
        phase_delay_least_squares_s: tau_ls,
        phase_at_2w180_deg: phase2,
        gain_at_w180_db: g180,
        min_coherence_in_band: min_coh,
        coherence_ok: min_coh >= cfg.min_coherence,
        pio_prone: bw_gain.is_some_and(|g| g < bw_phase),
        response_type: cfg.response_type,
    })
}

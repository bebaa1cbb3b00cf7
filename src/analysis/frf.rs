//! Frequency response and coherence from input/output records (pure): overlapped Hann-windowed
//! spectra for several window lengths, combined into one composite estimate weighted by each
//! window's random error, evaluated on a log-spaced frequency grid.
//!
//! Method (Tischler & Remple, *Aircraft and Rotorcraft System Identification*, ch. 7–8):
//! each record is cut into segments of `T_w` overlapping by `overlap`; each segment has its
//! mean removed, is Hann-windowed and zero-padded by `pad` (so the FFT bins sample the
//! segment's DTFT finely — the chirp-z equivalent used here), transformed with `rustfft`, and
//! the auto and cross spectra averaged over every segment of every record. The averaged spectra
//! are interpolated linearly onto the log grid. A window contributes at ω only where it spans
//! at least `min_periods` periods. The composite spectra are the window spectra averaged with
//! weights n_d γ²/(1 − γ²) ∝ 1/ε_r², ε_r = √(1 − γ²)/(|γ|√(2 n_d)) the normalised random error.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;
use std::f64::consts::{PI, TAU};

/// One input/output record sampled at a constant step.
#[derive(Debug, Clone, PartialEq)]
pub struct IoRecord {
    /// Sample step (s).
    pub dt: f64,
    /// Input samples.
    pub input: Vec<f64>,
    /// Output samples.
    pub output: Vec<f64>,
}

/// Spectral-estimation settings.
#[derive(Debug, Clone, PartialEq)]
pub struct FrfConfig {
    /// Window lengths (s), combined into the composite.
    pub windows_s: Vec<f64>,
    /// Segment overlap as a fraction of the window (0 ≤ overlap < 1).
    pub overlap: f64,
    /// A window is used at ω only if it spans at least this many periods.
    pub min_periods: f64,
    /// Zero-padding factor of each segment before the FFT (≥ 1).
    pub pad: usize,
    /// Evaluation frequencies (rad/s), increasing.
    pub omega: Vec<f64>,
}

impl FrfConfig {
    /// The defaults for 60–100 s sweep records: five windows from 10 to 45 s, 80 % overlap,
    /// two periods per window, ×8 zero-padding, 120 log-spaced points on `w_min..w_max`.
    pub fn for_band(w_min: f64, w_max: f64) -> Self {
        Self {
            windows_s: vec![10.0, 15.0, 22.0, 32.0, 45.0],
            overlap: 0.8,
            min_periods: 2.0,
            pad: 8,
            omega: log_grid(w_min, w_max, 120),
        }
    }
}

/// `n` frequencies spaced evenly in log between `w_min` and `w_max` (inclusive).
pub fn log_grid(w_min: f64, w_max: f64, n: usize) -> Vec<f64> {
    if n < 2 {
        return vec![w_min];
    }
    let (a, b) = (w_min.ln(), w_max.ln());
    (0..n)
        .map(|i| (a + (b - a) * i as f64 / (n - 1) as f64).exp())
        .collect()
}

/// A frequency response estimate on a grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Frf {
    /// Frequencies (rad/s).
    pub omega: Vec<f64>,
    /// Complex response output/input at each frequency.
    pub h: Vec<Complex<f64>>,
    /// Coherence γ² (0..1); NaN where no window could estimate it.
    pub coherence: Vec<f64>,
}

impl Frf {
    /// The response divided by jω: attitude from a rate response (integration in the
    /// frequency domain, consistent with the rate estimate; coherence unchanged).
    pub fn integrated(&self) -> Frf {
        Frf {
            omega: self.omega.clone(),
            h: self
                .h
                .iter()
                .zip(&self.omega)
                .map(|(h, w)| h / Complex::new(0.0, *w))
                .collect(),
            coherence: self.coherence.clone(),
        }
    }

    /// Gain in dB.
    pub fn gain_db(&self) -> Vec<f64> {
        self.h.iter().map(|h| 20.0 * h.norm().log10()).collect()
    }

    /// Phase in degrees, unwrapped along the grid from the principal value at the first point.
    pub fn phase_deg(&self) -> Vec<f64> {
        unwrap_deg(self.h.iter().map(|h| h.arg().to_degrees()))
    }
}

/// Unwraps a phase sequence (deg) so that consecutive values differ by less than 180°.
pub fn unwrap_deg(phase: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for p in phase {
        match out.last() {
            None => out.push(p),
            Some(&last) => {
                let mut q = p;
                while q - last > 180.0 {
                    q -= 360.0;
                }
                while q - last < -180.0 {
                    q += 360.0;
                }
                out.push(q);
            }
        }
    }
    out
}

/// The records cannot give a frequency response.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FrfError {
    /// Bad settings.
    #[error("frequency-response settings: {0}")]
    Config(String),
    /// Bad records.
    #[error("frequency-response records: {0}")]
    Records(String),
}

/// Averaged one-sided spectra of one window length, on the grid.
struct WindowSpectra {
    gxx: Vec<f64>,
    gyy: Vec<f64>,
    gxy: Vec<Complex<f64>>,
    valid: Vec<bool>,
    segments: usize,
}

fn validate(records: &[IoRecord], cfg: &FrfConfig) -> Result<f64, FrfError> {
    if records.is_empty() {
        return Err(FrfError::Records("no records".into()));
    }
    let dt = records[0].dt;
    for (i, r) in records.iter().enumerate() {
        if !(r.dt.is_finite() && r.dt > 0.0) || (r.dt - dt).abs() > 1e-9 * dt {
            return Err(FrfError::Records(format!(
                "record {i}: sample step {} s differs from {dt} s or is not positive",
                r.dt
            )));
        }
        if r.input.len() != r.output.len() {
            return Err(FrfError::Records(format!(
                "record {i}: {} input samples but {} output samples",
                r.input.len(),
                r.output.len()
            )));
        }
        if let Some(k) = r.input.iter().chain(&r.output).position(|v| !v.is_finite()) {
            return Err(FrfError::Records(format!(
                "record {i}: sample {k} is not finite"
            )));
        }
    }
    if cfg.windows_s.is_empty() || cfg.windows_s.iter().any(|w| !(w.is_finite() && *w > 0.0)) {
        return Err(FrfError::Config("window lengths must be positive".into()));
    }
    if !(0.0..0.95).contains(&cfg.overlap) || cfg.pad == 0 || cfg.min_periods <= 0.0 {
        return Err(FrfError::Config(
            "need 0 <= overlap < 0.95, pad >= 1, min_periods > 0".into(),
        ));
    }
    if cfg.omega.is_empty()
        || cfg.omega.iter().any(|w| !(w.is_finite() && *w > 0.0))
        || cfg.omega.windows(2).any(|p| p[1] <= p[0])
    {
        return Err(FrfError::Config(
            "frequency grid must be positive and increasing".into(),
        ));
    }
    let nyquist = PI / dt;
    if cfg.omega[cfg.omega.len() - 1] >= nyquist {
        return Err(FrfError::Config(format!(
            "grid reaches {} rad/s, above the Nyquist frequency {nyquist:.1} rad/s",
            cfg.omega[cfg.omega.len() - 1]
        )));
    }
    Ok(dt)
}

fn window_spectra(
    records: &[IoRecord],
    dt: f64,
    t_w: f64,
    cfg: &FrfConfig,
    planner: &mut FftPlanner<f64>,
) -> Option<WindowSpectra> {
    let n = (t_w / dt).round() as usize;
    if n < 8 {
        return None;
    }
    let step = ((n as f64 * (1.0 - cfg.overlap)).round() as usize).max(1);
    let m = (n * cfg.pad).next_power_of_two();
    let fft = planner.plan_fft_forward(m);
    let hann: Vec<f64> = (0..n)
        .map(|k| 0.5 * (1.0 - (TAU * k as f64 / n as f64).cos()))
        .collect();
    let w2: f64 = hann.iter().map(|w| w * w).sum();
    let half = m / 2 + 1;
    let mut sxx = vec![0.0; half];
    let mut syy = vec![0.0; half];
    let mut sxy = vec![Complex::new(0.0, 0.0); half];
    let mut segments = 0usize;
    let mut bx = vec![Complex::new(0.0, 0.0); m];
    let mut by = vec![Complex::new(0.0, 0.0); m];
    for r in records {
        let len = r.input.len();
        if len < 2 {
            continue;
        }
        // Segments start from −N/2 to len − N/2, evenly spread, with the record extended by
        // its edge values (the trim it starts and ends at). Without the extension the last
        // seconds of a sweep — where its highest frequencies are — would only ever fall on the
        // tail of a window, whose slope biases the gain and phase by the response's group
        // delay (−4 % and +2° at 9 rad/s for a 45 s window on a 96 s record).
        let half_n = (n / 2) as f64;
        // Segment centres from the record start to its end.
        let count = len / step + 1;
        let first = -half_n;
        let last = len as f64 - half_n;
        let at = |v: &[f64], i: isize| v[i.clamp(0, len as isize - 1) as usize];
        for j in 0..count {
            let start = if count > 1 {
                (first + (last - first) * j as f64 / (count - 1) as f64).round() as isize
            } else {
                first.round() as isize
            };
            let xs: Vec<f64> = (0..n).map(|k| at(&r.input, start + k as isize)).collect();
            let ys: Vec<f64> = (0..n).map(|k| at(&r.output, start + k as isize)).collect();
            let mx = xs.iter().sum::<f64>() / n as f64;
            let my = ys.iter().sum::<f64>() / n as f64;
            for v in bx.iter_mut().chain(by.iter_mut()) {
                *v = Complex::new(0.0, 0.0);
            }
            for k in 0..n {
                bx[k] = Complex::new((xs[k] - mx) * hann[k], 0.0);
                by[k] = Complex::new((ys[k] - my) * hann[k], 0.0);
            }
            fft.process(&mut bx);
            fft.process(&mut by);
            for k in 0..half {
                sxx[k] += bx[k].norm_sqr();
                syy[k] += by[k].norm_sqr();
                sxy[k] += bx[k].conj() * by[k];
            }
            segments += 1;
        }
    }
    if segments == 0 {
        return None;
    }
    let scale = 2.0 * dt / (w2 * segments as f64);
    let dw = TAU / (m as f64 * dt);
    let w_low = cfg.min_periods * TAU / (n as f64 * dt);
    let mut out = WindowSpectra {
        gxx: Vec::with_capacity(cfg.omega.len()),
        gyy: Vec::with_capacity(cfg.omega.len()),
        gxy: Vec::with_capacity(cfg.omega.len()),
        valid: Vec::with_capacity(cfg.omega.len()),
        segments,
    };
    for &w in &cfg.omega {
        let f = w / dw;
        let i = (f.floor() as usize).min(half - 2);
        let a = f - i as f64;
        out.gxx.push(scale * ((1.0 - a) * sxx[i] + a * sxx[i + 1]));
        out.gyy.push(scale * ((1.0 - a) * syy[i] + a * syy[i + 1]));
        out.gxy.push((sxy[i] * (1.0 - a) + sxy[i + 1] * a) * scale);
        out.valid.push(w >= w_low);
    }
    Some(out)
}

/// Estimates the composite frequency response output/input from `records`.
pub fn estimate(records: &[IoRecord], cfg: &FrfConfig) -> Result<Frf, FrfError> {
    let dt = validate(records, cfg)?;
    let mut planner = FftPlanner::new();
    let spectra: Vec<WindowSpectra> = cfg
        .windows_s
        .iter()
        .filter_map(|&t_w| window_spectra(records, dt, t_w, cfg, &mut planner))
        .collect();
    if spectra.is_empty() {
        return Err(FrfError::Records(format!(
            "records of {} samples are shorter than every window ({:?} s)",
            records.iter().map(|r| r.input.len()).max().unwrap_or(0),
            cfg.windows_s
        )));
    }
    let nw = cfg.omega.len();
    let mut h = Vec::with_capacity(nw);
    let mut coherence = Vec::with_capacity(nw);
    for k in 0..nw {
        let (mut gxx, mut gyy, mut gxy, mut wsum) = (0.0, 0.0, Complex::new(0.0, 0.0), 0.0);
        for s in spectra.iter().filter(|s| s.valid[k]) {
            if s.gxx[k] <= 0.0 || s.gyy[k] <= 0.0 {
                continue;
            }
            let g2 = (s.gxy[k].norm_sqr() / (s.gxx[k] * s.gyy[k])).clamp(0.0, 1.0);
            let weight = s.segments as f64 * g2 / (1.0 - g2).max(1e-4) + 1e-12;
            gxx += weight * s.gxx[k];
            gyy += weight * s.gyy[k];
            gxy += s.gxy[k] * weight;
            wsum += weight;
        }
        if wsum > 0.0 && gxx > 0.0 && gyy > 0.0 {
            h.push(gxy / gxx);
            coherence.push((gxy.norm_sqr() / (gxx * gyy)).clamp(0.0, 1.0));
        } else {
            h.push(Complex::new(f64::NAN, f64::NAN));
            coherence.push(f64::NAN);
        }
    }
    Ok(Frf {
        omega: cfg.omega.clone(),
        h,
        coherence,
    })
}

//! Computer-generated frequency sweeps after flight-test practice (Tischler & Remple, ch. 5;
//! ADS-33 note §1): a few long periods at the lowest frequency, then an exponential chirp to the
//! highest, with trim segments at both ends (pure).

use std::f64::consts::TAU;

/// Exponential-sweep constants of Tischler & Remple (eq. 5.3): ω(τ) = ω_min + K(τ)(ω_max − ω_min),
/// K = C2 (exp(C1 τ/T) − 1), with C2 chosen so that K(T) = 1.
const C1: f64 = 4.0;

/// One sweep record's shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepConfig {
    /// Lowest frequency (rad/s).
    pub w_min_rad_s: f64,
    /// Highest frequency (rad/s).
    pub w_max_rad_s: f64,
    /// Length of the sweep itself, without the trim segments (s).
    pub sweep_s: f64,
    /// Trim segment before and after the sweep (s).
    pub trim_s: f64,
    /// Number of whole periods at `w_min_rad_s` before the chirp starts.
    pub long_periods: f64,
    /// Amplitude (% of travel).
    pub amplitude_pct: f64,
    /// Cosine fade-out at the end of the sweep (s), so that the input returns to trim smoothly.
    pub fade_s: f64,
}

impl Default for SweepConfig {
    fn default() -> Self {
        Self {
            w_min_rad_s: 0.3,
            w_max_rad_s: 12.0,
            sweep_s: 90.0,
            trim_s: 3.0,
            long_periods: 2.0,
            amplitude_pct: 2.0,
            fade_s: 0.5,
        }
    }
}

/// An invalid sweep configuration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid sweep: {0}")]
pub struct SweepConfigError(pub String);

/// Longest sweep record (s, trims included) the analysis accepts.
pub const MAX_RECORD_S: f64 = 1200.0;

impl SweepConfig {
    /// Checks the numbers: every value finite, frequencies ordered and positive with w_max at
    /// most 200 rad/s, the amplitude within (0, 50] % of travel, the long periods shorter than
    /// the record.
    pub fn validate(&self) -> Result<(), SweepConfigError> {
        let all = [
            self.w_min_rad_s,
            self.w_max_rad_s,
            self.sweep_s,
            self.trim_s,
            self.long_periods,
            self.amplitude_pct,
            self.fade_s,
        ];
        if all.iter().any(|v| !v.is_finite()) {
            return Err(SweepConfigError("every value must be finite".into()));
        }
        if !(self.w_min_rad_s > 0.0 && self.w_max_rad_s > self.w_min_rad_s) {
            return Err(SweepConfigError(format!(
                "need 0 < w_min < w_max, got {} and {} rad/s",
                self.w_min_rad_s, self.w_max_rad_s
            )));
        }
        if self.record_s() > MAX_RECORD_S {
            return Err(SweepConfigError(format!(
                "a {} s record is longer than {MAX_RECORD_S} s: ADS-33 sweeps take 60-120 s (the analysis holds every record in memory)",
                self.record_s()
            )));
        }
        if !(self.amplitude_pct > 0.0 && self.amplitude_pct <= 50.0) {
            return Err(SweepConfigError(format!(
                "the amplitude must be within (0, 50] % of travel (a sweep swings the stick by it either side of trim), got {}",
                crate::io::units::readable(self.amplitude_pct)
            )));
        }
        if self.w_max_rad_s > 200.0 {
            return Err(SweepConfigError(format!(
                "w_max {} rad/s is beyond 200 rad/s: the model's step resolves no such frequency (ADS-33 sweeps reach 2 w180, about 10-25 rad/s)",
                crate::io::units::readable(self.w_max_rad_s)
            )));
        }
        if self.long_periods < 0.0 || self.trim_s < 0.0 || self.fade_s < 0.0 {
            return Err(SweepConfigError(
                "long periods, trim and fade must be >= 0".into(),
            ));
        }
        if self.long_time() + 5.0 * TAU / self.w_max_rad_s > self.sweep_s {
            return Err(SweepConfigError(format!(
                "the {} long periods at {} rad/s take {:.1} s, which leaves no chirp in a {} s sweep",
                self.long_periods,
                self.w_min_rad_s,
                self.long_time(),
                self.sweep_s
            )));
        }
        Ok(())
    }

    /// Duration of the long-period segment (s).
    pub fn long_time(&self) -> f64 {
        self.long_periods * TAU / self.w_min_rad_s
    }

    /// Total record length including both trim segments (s).
    pub fn record_s(&self) -> f64 {
        self.sweep_s + 2.0 * self.trim_s
    }

    /// Instantaneous frequency (rad/s) at time `t` from the record start (0 in the trim parts).
    pub fn frequency(&self, t: f64) -> f64 {
        let tau = t - self.trim_s;
        if tau < 0.0 || tau > self.sweep_s {
            return 0.0;
        }
        let t1 = self.long_time();
        if tau < t1 {
            return self.w_min_rad_s;
        }
        let t2 = self.sweep_s - t1;
        let c2 = 1.0 / (C1.exp() - 1.0);
        let k = c2 * ((C1 * (tau - t1) / t2).exp() - 1.0);
        self.w_min_rad_s + k * (self.w_max_rad_s - self.w_min_rad_s)
    }

    /// The input increment (% of travel) at time `t` from the record start: zero in the trim
    /// segments, phase-continuous through the sweep.
    pub fn value(&self, t: f64) -> f64 {
        let tau = t - self.trim_s;
        if tau <= 0.0 || tau >= self.sweep_s {
            return 0.0;
        }
        let t1 = self.long_time();
        let phase = if tau < t1 {
            self.w_min_rad_s * tau
        } else {
            let t2 = self.sweep_s - t1;
            let c2 = 1.0 / (C1.exp() - 1.0);
            let s = tau - t1;
            // ∫ω dτ in closed form.
            let chirp = self.w_min_rad_s * s
                + (self.w_max_rad_s - self.w_min_rad_s)
                    * c2
                    * (t2 / C1 * ((C1 * s / t2).exp() - 1.0) - s);
            self.w_min_rad_s * t1 + chirp
        };
        let left = self.sweep_s - tau;
        let fade = if self.fade_s > 0.0 && left < self.fade_s {
            0.5 * (1.0 - (std::f64::consts::PI * left / self.fade_s).cos())
        } else {
            1.0
        };
        self.amplitude_pct * fade * phase.sin()
    }
}

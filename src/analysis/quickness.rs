//! ADS-33 attitude quickness from a capture (pure, §3.3.3; ads33.md §3): Q = rate_pk / Δ_pk
//! against Δ_min, for one attitude change from a steady trim.

/// One quickness point (SI: rad, rad/s, 1/s).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct QuicknessPoint {
    /// Peak attitude change from the starting attitude (rad), in the direction of the change.
    pub delta_pk: f64,
    /// Smallest attitude change after the peak (rad): the attitude the capture settles at,
    /// or the first minimum of an overshoot.
    pub delta_min: f64,
    /// Peak rate in the direction of the change (rad/s).
    pub peak_rate: f64,
    /// Quickness peak_rate / delta_pk (1/s).
    pub quickness: f64,
}

/// A capture that gives no point.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum QuicknessError {
    /// Series of different lengths or too short.
    #[error(
        "quickness: need equal rate and attitude series of at least 3 samples, got {0} and {1}"
    )]
    Length(usize, usize),
    /// A value is not finite.
    #[error("quickness: sample {0} is not finite")]
    NotFinite(usize),
    /// No attitude change.
    #[error("quickness: the attitude does not change")]
    NoChange,
}

/// Computes the quickness of a capture. `rate` and `attitude` are sampled together; the first
/// sample is the steady starting condition.
pub fn quickness(rate: &[f64], attitude: &[f64]) -> Result<QuicknessPoint, QuicknessError> {
    if rate.len() != attitude.len() || rate.len() < 3 {
        return Err(QuicknessError::Length(rate.len(), attitude.len()));
    }
    if let Some(k) = (0..rate.len()).find(|&k| !(rate[k].is_finite() && attitude[k].is_finite())) {
        return Err(QuicknessError::NotFinite(k));
    }
    let (a0, r0) = (attitude[0], rate[0]);
    let (k_pk, d_abs) = attitude
        .iter()
        .enumerate()
        .map(|(k, a)| (k, (a - a0).abs()))
        .fold((0, 0.0), |m, x| if x.1 > m.1 { x } else { m });
    if d_abs <= 1e-9 {
        return Err(QuicknessError::NoChange);
    }
    let sign = (attitude[k_pk] - a0).signum();
    let delta_pk = d_abs;
    let delta_min = attitude[k_pk..]
        .iter()
        .map(|a| sign * (a - a0))
        .fold(delta_pk, f64::min);
    let peak_rate = rate
        .iter()
        .map(|r| sign * (r - r0))
        .fold(f64::MIN, f64::max);
    Ok(QuicknessPoint {
        delta_pk,
        delta_min,
        peak_rate,
        quickness: peak_rate / delta_pk,
    })
}

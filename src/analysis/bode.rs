//! Exact frequency response of a linear model (pure): H(jω) = c (jωI − A)⁻¹ b, for the
//! cross-check of the nonlinear sweep estimate.

use nalgebra::{Complex, SMatrix, SVector};

use super::linearize::{LinearModel, N_STATES};

/// The response of state `row` to input `col` at each frequency (rad/s).
pub fn linear_response(
    lin: &LinearModel,
    row: usize,
    col: usize,
    omega: &[f64],
) -> Vec<Complex<f64>> {
    let a = lin.a.map(|v| Complex::new(v, 0.0));
    let b: SVector<Complex<f64>, N_STATES> =
        SVector::from_fn(|i, _| Complex::new(lin.b[(i, col)], 0.0));
    omega
        .iter()
        .map(|&w| {
            let m =
                SMatrix::<Complex<f64>, N_STATES, N_STATES>::identity() * Complex::new(0.0, w) - a;
            m.lu()
                .solve(&b)
                .map_or(Complex::new(f64::NAN, f64::NAN), |x| x[row])
        })
        .collect()
}

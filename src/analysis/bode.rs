//! Exact frequency response of a linear model (pure): H(jω) = c (jωI − A)⁻¹ b, for the
//! cross-check of the nonlinear sweep estimate.

use nalgebra::{Complex, DMatrix, DVector};

use super::linearize::LinearModel;

/// The response of state `row` to input `col` at each frequency (rad/s).
pub fn linear_response(
    lin: &LinearModel,
    row: usize,
    col: usize,
    omega: &[f64],
) -> Vec<Complex<f64>> {
    let n = lin.n_states();
    let a = lin.a.map(|v| Complex::new(v, 0.0));
    let b = DVector::from_fn(n, |i, _| Complex::new(lin.b[(i, col)], 0.0));
    omega
        .iter()
        .map(|&w| {
            let m = DMatrix::<Complex<f64>>::identity(n, n) * Complex::new(0.0, w) - &a;
            m.lu()
                .solve(&b)
                .map_or(Complex::new(f64::NAN, f64::NAN), |x| x[row])
        })
        .collect()
}

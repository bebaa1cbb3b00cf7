//! Compressibility drag of the main-rotor blades: the drag rise of the advancing side.
//!
//! The thesis's rotor (after Padfield) has a profile drag δ0 + δ2 CT² that does not depend on
//! Mach number. The UH-60A's advancing tip passes M 0.8 from about 100 kt up at sea level (90 kt
//! at 5,250 ft), and there the SC1095 section's drag rises steeply (GenHel's C81 map, NASA
//! CR-166309 Table 1.5.3). A file
//! may give the section's drag increment Δcd against Mach number (`[main_rotor]
//! compressibility_mach`, `compressibility_drag`); the rotor then adds, in the same strip
//! theory as its closed forms (ū_T = r̄ + µ sin ψ, no radial flow, no sweep),
//!
//! * ΔCQ/σ = ½ ⟨∫₀¹ ū_T² r̄ Δcd(M_tip ū_T) dr̄⟩_ψ (the drag's torque), and
//! * ΔCH/σ = ½ ⟨∫₀¹ ū_T² sin ψ Δcd(M_tip ū_T) dr̄⟩_ψ (the drag resolved aft: the H force),
//!
//! where ⟨·⟩_ψ is the average over azimuth. With a constant Δcd = c they are c(1 + µ²)/8 and
//! cµ/4, the closed form's δ terms, less the reverse-flow region's share (the tests check
//! both). The cos ψ part of the drag averages to zero (ū_T is symmetric about ψ = 90°), so
//! there is no side force.
//!
//! The integrals depend on µ and M_tip only, so they are tabulated once, when the rotor is
//! built, on a grid in (µ, M_tip) and interpolated bilinearly in the step; a cell whose four
//! nodes are below the onset is zero without the lookup (the same number). Along the radius
//! the integral is exact (Δcd is piecewise linear in Mach, so in ū_T); the azimuth takes
//! [`N_PSI`] midpoints. Left out: the reverse-flow region (its blades are below M_tip µ, far
//! below drag divergence), the section's dependence on angle of attack (a file gives one Δcd
//! curve) and the tip sweep.

use super::params::Table1;

/// Grid of the tabulated integrals: µ from 0 to `MU_MAX` in `N_MU` intervals, M_tip from
/// `MT_MIN` to `MT_MAX` in `N_MT` intervals; outside it the edge values are held.
const MU_MAX: f64 = 0.6;
const N_MU: usize = 48;
const MT_MIN: f64 = 0.5;
const MT_MAX: f64 = 0.85;
const N_MT: usize = 70;
/// Azimuth midpoints of the tabulated average.
pub const N_PSI: usize = 72;

/// ΔCQ/σ and ΔCH/σ of the compressibility drag, tabulated against µ and M_tip.
#[derive(Debug, Clone)]
pub struct CompressibilityDrag {
    /// The highest Mach number up to which Δcd is zero: with M_tip (1 + µ) at or below it no
    /// blade element is above it, so a grid cell whose four nodes are all at or below it is
    /// zero without a lookup.
    pub onset: f64,
    /// Node values, index `i_mu * (N_MT + 1) + i_mt`: (ΔCQ/σ, ΔCH/σ).
    nodes: Vec<(f64, f64)>,
}

impl CompressibilityDrag {
    /// Tabulates the integrals for the section drag increment `drag` (Δcd against Mach).
    pub fn new(drag: &Table1) -> Self {
        // Δcd is zero up to the last breakpoint of the leading run of zeros (held below it).
        let zeros = drag.y.iter().take_while(|&&y| y == 0.0).count();
        let onset = if zeros == 0 { 0.0 } else { drag.x[zeros - 1] };
        let mut nodes = Vec::with_capacity((N_MU + 1) * (N_MT + 1));
        for i in 0..=N_MU {
            let mu = MU_MAX * i as f64 / N_MU as f64;
            for j in 0..=N_MT {
                let mt = MT_MIN + (MT_MAX - MT_MIN) * j as f64 / N_MT as f64;
                nodes.push(if mt * (1.0 + mu) <= onset {
                    (0.0, 0.0)
                } else {
                    integrals(drag, mu, mt, N_PSI)
                });
            }
        }
        Self { onset, nodes }
    }

    /// (ΔCQ/σ, ΔCH/σ) at advance ratio `mu` and tip Mach number `mach_tip`, interpolated.
    pub fn coefficients(&self, mu: f64, mach_tip: f64) -> (f64, f64) {
        let (i, ti) = cell(mu, 0.0, MU_MAX, N_MU);
        let (j, tj) = cell(mach_tip, MT_MIN, MT_MAX, N_MT);
        // The cell's fastest node, M_tip (1 + µ) at its upper corner, at or below the onset:
        // all four nodes are zero, and so is the interpolation (the skip saves the lookup in
        // hover and slow flight, and makes no step in the result).
        let (mu_hi, mt_hi) = (
            MU_MAX * (i + 1) as f64 / N_MU as f64,
            MT_MIN + (MT_MAX - MT_MIN) * (j + 1) as f64 / N_MT as f64,
        );
        if mt_hi * (1.0 + mu_hi) <= self.onset && !(ti + tj).is_nan() {
            return (0.0, 0.0);
        }
        self.interpolate(i, ti, j, tj)
    }

    /// Bilinear interpolation in cell (`i`, `j`) at fractions (`ti`, `tj`).
    fn interpolate(&self, i: usize, ti: f64, j: usize, tj: f64) -> (f64, f64) {
        let at = |i: usize, j: usize| self.nodes[i * (N_MT + 1) + j];
        let (q00, h00) = at(i, j);
        let (q01, h01) = at(i, j + 1);
        let (q10, h10) = at(i + 1, j);
        let (q11, h11) = at(i + 1, j + 1);
        let lerp = |a: f64, b: f64, t: f64| a + t * (b - a);
        (
            lerp(lerp(q00, q01, tj), lerp(q10, q11, tj), ti),
            lerp(lerp(h00, h01, tj), lerp(h10, h11, tj), ti),
        )
    }
}

/// The grid cell of `x` on `lo..hi` in `n` intervals and the fraction within it, the edge
/// values held outside (a NaN lands in cell 0 and stays NaN through the fraction).
fn cell(x: f64, lo: f64, hi: f64, n: usize) -> (usize, f64) {
    let f = (x.clamp(lo, hi) - lo) / (hi - lo) * n as f64;
    // `as usize` saturates (NaN → 0); the last node belongs to the last interval.
    let i = (f as usize).min(n - 1);
    (i, f - i as f64)
}

/// ΔCQ/σ and ΔCH/σ by `n_psi` azimuth midpoints, each radial integral exact.
pub fn integrals(drag: &Table1, mu: f64, mach_tip: f64, n_psi: usize) -> (f64, f64) {
    let (mut q, mut h) = (0.0, 0.0);
    for k in 0..n_psi {
        let psi = (k as f64 + 0.5) * std::f64::consts::TAU / n_psi as f64;
        let s = psi.sin();
        let (dq, dh) = strip(drag, mu * s, s, mach_tip);
        q += dq;
        h += dh;
    }
    (0.5 * q / n_psi as f64, 0.5 * h / n_psi as f64)
}

/// ∫₀¹ ū² r̄ Δcd and sin ψ ∫₀¹ ū² Δcd over the radius at one azimuth, with ū = r̄ + a
/// (a = µ sin ψ), over the advancing part ū ≥ 0 only. Δcd(M_tip ū) is linear between the
/// table's breakpoints (and constant beyond its ends), so each piece is a polynomial in ū:
/// ∫ (ū³ − a ū²)(c0 + c1 ū) dū and ∫ ū² (c0 + c1 ū) dū.
fn strip(drag: &Table1, a: f64, s: f64, mach_tip: f64) -> (f64, f64) {
    let (lo, hi) = (a.max(0.0), 1.0 + a);
    if hi <= lo {
        return (0.0, 0.0);
    }
    let n = drag.x.len();
    let (mut q, mut h) = (0.0, 0.0);
    // Pieces in ū: (−∞, u0], [u0, u1], …, [u_{n−1}, ∞) with u_k = M_k / M_tip.
    for k in 0..=n {
        let start = if k == 0 {
            f64::NEG_INFINITY
        } else {
            drag.x[k - 1] / mach_tip
        };
        let end = if k == n {
            f64::INFINITY
        } else {
            drag.x[k] / mach_tip
        };
        let (u0, u1) = (start.max(lo), end.min(hi));
        if u1 <= u0 {
            continue;
        }
        // Δcd = c0 + c1 ū on this piece.
        let (c0, c1) = if k == 0 {
            (drag.y[0], 0.0)
        } else if k == n {
            (drag.y[n - 1], 0.0)
        } else {
            let slope = (drag.y[k] - drag.y[k - 1]) / (end - start);
            (drag.y[k - 1] - slope * start, slope)
        };
        if c0 == 0.0 && c1 == 0.0 {
            continue;
        }
        let fq = |u: f64| {
            let (u2, u3) = (u * u, u * u * u);
            let u4 = u2 * u2;
            c0 * (0.25 * u4 - a * u3 / 3.0) + c1 * (0.2 * u4 * u - 0.25 * a * u4)
        };
        let fh = |u: f64| {
            let u3 = u * u * u;
            c0 * u3 / 3.0 + 0.25 * c1 * u3 * u
        };
        q += fq(u1) - fq(u0);
        h += s * (fh(u1) - fh(u0));
    }
    (q, h)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(x: &[f64], y: &[f64]) -> Table1 {
        Table1 {
            x: x.to_vec(),
            y: y.to_vec(),
        }
    }

    /// A constant increment c is the closed form's constant profile drag: ΔCQ/σ = c(1 + µ²)/8
    /// and ΔCH/σ = cµ/4 (Padfield's δ terms) with the reverse-flow region included (a brute
    /// force below), and without it exactly those less the region's share: ½⟨a⁴/12⟩ = cµ⁴/128
    /// of ΔCQ/σ and ½⟨−s a³/3⟩ = −cµ³/32 of ΔCH/σ (a = µ sin ψ < 0; ⟨sin⁴ ψ⟩ over the retreating
    /// half is 3/16), to rounding.
    #[test]
    fn a_constant_increment_is_the_closed_form_profile_drag() {
        let c = 0.01;
        let t = table(&[0.5, 0.9], &[c, c]);
        for mu in [0.0, 0.1, 0.33, 0.6] {
            for mt in [0.5, 0.66, 0.8] {
                let (q, h) = integrals(&t, mu, mt, 720);
                let (qf, hf) = integrals_with_reverse(&t, mu, mt, 720);
                assert!(
                    (qf - c * (1.0 + mu * mu) / 8.0).abs() < 1e-13,
                    "{mu} {mt} {qf}"
                );
                assert!((hf - c * mu / 4.0).abs() < 1e-13, "{mu} {mt} {hf}");
                assert!(
                    (qf - q - c * mu.powi(4) / 128.0).abs() < 1e-13,
                    "{mu} {q} {qf}"
                );
                assert!(
                    (h - hf - c * mu.powi(3) / 32.0).abs() < 1e-13,
                    "{mu} {h} {hf}"
                );
            }
        }
    }

    /// The same integrals by brute force: the reverse-flow region included, Δcd constant.
    fn integrals_with_reverse(t: &Table1, mu: f64, mt: f64, n_psi: usize) -> (f64, f64) {
        let c = t.eval(mt);
        let (mut q, mut h) = (0.0, 0.0);
        for k in 0..n_psi {
            let psi = (k as f64 + 0.5) * std::f64::consts::TAU / n_psi as f64;
            let s = psi.sin();
            let a = mu * s;
            // ∫₀¹ (r + a)² r dr and ∫₀¹ (r + a)² dr in closed form.
            q += c * (0.25 + 2.0 * a / 3.0 + 0.5 * a * a);
            h += c * s * (1.0 / 3.0 + a + a * a);
        }
        (0.5 * q / n_psi as f64, 0.5 * h / n_psi as f64)
    }

    /// The radial integral against a brute-force midpoint sum over r̄ (Δcd by the table's
    /// own interpolation), at one azimuth on the advancing side.
    #[test]
    fn the_exact_radial_integral_matches_a_fine_sum() {
        let t = table(&[0.7, 0.8, 0.9, 1.0], &[0.0, 0.0095, 0.0425, 0.0825]);
        for (mu, psi_deg, mt) in [(0.33, 90.0, 0.661), (0.25, 60.0, 0.7), (0.4, 120.0, 0.64)] {
            let s = f64::to_radians(psi_deg).sin();
            let a = mu * s;
            let (q, h) = strip(&t, a, s, mt);
            let n = 200_000;
            let (mut qs, mut hs) = (0.0, 0.0);
            for i in 0..n {
                let r = (i as f64 + 0.5) / n as f64;
                let u = r + a;
                let d = t.eval(mt * u);
                qs += u * u * r * d / n as f64;
                hs += s * u * u * d / n as f64;
            }
            assert!(q > 0.0 && (q - qs).abs() < 1e-9 * q.max(1e-6), "{q} {qs}");
            assert!((h - hs).abs() < 1e-9 * h.max(1e-6), "{h} {hs}");
        }
    }

    /// Below the onset nothing is added; the grid's bilinear values stay within 1 % of the
    /// direct integral where they matter (the UH-60A at 100–160 kt, M_tip 0.64–0.68; measured
    /// 0.15–0.6 %, the grid's µ step; the azimuth sum has converged at 72 points).
    #[test]
    fn the_table_interpolates_the_direct_integral() {
        let t = table(&[0.7, 0.8, 0.9, 1.0], &[0.0, 0.0095, 0.0425, 0.0825]);
        let c = CompressibilityDrag::new(&t);
        assert_eq!(c.onset, 0.7);
        assert_eq!(c.coefficients(0.0, 0.65), (0.0, 0.0));
        let mut worst: f64 = 0.0;
        for mu in [0.23, 0.27, 0.31, 0.33, 0.37] {
            for mt in [0.643, 0.652, 0.661, 0.674] {
                let (q, h) = c.coefficients(mu, mt);
                let (qd, hd) = integrals(&t, mu, mt, 3600);
                if qd < 1e-7 {
                    continue;
                }
                worst = worst.max((q / qd - 1.0).abs()).max((h / hd - 1.0).abs());
            }
        }
        assert!(worst < 0.01, "worst relative error {worst}");
        let (q, h) = c.coefficients(f64::NAN, 0.66);
        assert!(q.is_nan() && h.is_nan());
        // The skip returns what the interpolation would (no step at the onset): a sweep across
        // it in µ and M_tip, and the held edges.
        for k in 0..=400 {
            for mt in [0.45, 0.6, 0.64, 0.661, 0.7, 0.84, 0.9] {
                let mu = 0.2 * k as f64 / 400.0;
                let (i, ti) = cell(mu, 0.0, MU_MAX, N_MU);
                let (j, tj) = cell(mt, MT_MIN, MT_MAX, N_MT);
                assert_eq!(
                    c.coefficients(mu, mt),
                    c.interpolate(i, ti, j, tj),
                    "{mu} {mt}"
                );
            }
        }
    }
}

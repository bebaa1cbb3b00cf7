//! Handling-qualities pipeline (issue 6).
//!
//! Known linear systems: a first-order and a second-order rate response with a pure delay,
//! driven by the same sweep generator, integrated with RK4 on the analytic (delayed) sweep so
//! that the sampled input and output are exact samples of the continuous signals, with white
//! noise added to the measured rate, and fed through the same pipeline as the helicopter. The
//! reference metrics come from the closed-form phase and gain, solved by bisection (not from
//! the pipeline's grid). Tolerances: 2 % on ωBW and ω180 and 3 % on τp (the figure):
//! the estimate's bias is the log-grid interpolation (3 % steps, phase curvature ≪ 1°) and
//! the window smoothing of a chirp, both below 1 %; τp is a difference of two phases and is
//! the more sensitive.
//!
//! Nonlinear model: at small amplitude the nonlinear sweep estimate must match the exact Bode
//! of the linearised model where coherence ≥ 0.6; quickness on a first-order rate system must
//! match its closed form.

use rotorsim::analysis::bandwidth::{BandwidthConfig, bandwidth};
use rotorsim::analysis::frf::{FrfConfig, IoRecord, estimate};
use rotorsim::analysis::quickness::quickness;
use rotorsim::analysis::sweep::SweepConfig;

/// Deterministic Gaussian noise (LCG + Box–Muller).
struct Noise(u64);
impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn gauss(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    }
}

/// A rate system ẋ = A x + b δ(t − τ), rate = c·x.
#[derive(Clone, Copy)]
enum Known {
    /// K a/(s + a).
    First { k: f64, a: f64, tau: f64 },
    /// K ωn²/(s² + 2ζωn s + ωn²).
    Second {
        k: f64,
        wn: f64,
        zeta: f64,
        tau: f64,
    },
}

impl Known {
    fn tau(self) -> f64 {
        match self {
            Known::First { tau, .. } | Known::Second { tau, .. } => tau,
        }
    }
    /// Attitude response (rate / jω) phase (rad) and gain (abs) at ω.
    fn attitude(self, w: f64) -> (f64, f64) {
        let (ph, g) = match self {
            Known::First { k, a, .. } => (-(w / a).atan(), k * a / (w * w + a * a).sqrt()),
            Known::Second { k, wn, zeta, .. } => (
                -(2.0 * zeta * wn * w).atan2(wn * wn - w * w),
                k * wn * wn / ((wn * wn - w * w).powi(2) + (2.0 * zeta * wn * w).powi(2)).sqrt(),
            ),
        };
        (ph - std::f64::consts::FRAC_PI_2 - w * self.tau(), g / w)
    }
    /// Derivative of the state [x1, x2] given the delayed input.
    fn f(self, x: [f64; 2], u: f64) -> [f64; 2] {
        match self {
            Known::First { k, a, .. } => [a * (k * u - x[0]), 0.0],
            Known::Second { k, wn, zeta, .. } => {
                [x[1], wn * wn * (k * u - x[0]) - 2.0 * zeta * wn * x[1]]
            }
        }
    }
    /// Simulates `records` sweep records (alternating sign) sampled at `dt`; noise σ on the rate.
    fn simulate(
        self,
        sweep: &SweepConfig,
        records: usize,
        dt: f64,
        sigma: f64,
        seed: u64,
    ) -> Vec<IoRecord> {
        let mut noise = Noise(seed);
        (0..records)
            .map(|r| {
                let sign = if r % 2 == 0 { 1.0 } else { -1.0 };
                let u = |t: f64| sign * sweep.value(t - self.tau());
                let n = (sweep.record_s() / dt).round() as usize;
                let mut x = [0.0; 2];
                let (mut input, mut output) = (Vec::new(), Vec::new());
                for k in 0..=n {
                    let t = k as f64 * dt;
                    input.push(sign * sweep.value(t));
                    output.push(x[0] + sigma * noise.gauss());
                    let add = |x: [f64; 2], d: [f64; 2], h: f64| [x[0] + h * d[0], x[1] + h * d[1]];
                    let k1 = self.f(x, u(t));
                    let k2 = self.f(add(x, k1, dt / 2.0), u(t + dt / 2.0));
                    let k3 = self.f(add(x, k2, dt / 2.0), u(t + dt / 2.0));
                    let k4 = self.f(add(x, k3, dt), u(t + dt));
                    for i in 0..2 {
                        x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                    }
                }
                IoRecord { dt, input, output }
            })
            .collect()
    }
    /// Closed-form metrics by bisection: (ω180, ωBW,phase, ωBW,gain, τp).
    fn reference(self) -> (f64, f64, f64, f64) {
        let bisect = |f: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64| {
            for _ in 0..100 {
                let m = 0.5 * (lo + hi);
                if f(lo) * f(m) <= 0.0 { hi = m } else { lo = m }
            }
            0.5 * (lo + hi)
        };
        let pi = std::f64::consts::PI;
        let w180 = bisect(&|w| self.attitude(w).0 + pi, 0.05, 50.0);
        let wp = bisect(&|w| self.attitude(w).0 + 0.75 * pi, 0.05, w180);
        let g180 = 20.0 * self.attitude(w180).1.log10();
        let wg = bisect(
            &|w| 20.0 * self.attitude(w).1.log10() - g180 - 6.0,
            0.05,
            w180,
        );
        let tau = -(self.attitude(2.0 * w180).0 + pi) / (2.0 * w180);
        (w180, wp, wg, tau)
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Runs the pipeline on a known system with noise of `noise_frac` × the rate's rms.
fn pipeline(
    sys: Known,
    noise_frac: f64,
) -> (
    rotorsim::analysis::frf::Frf,
    Result<rotorsim::analysis::bandwidth::Bandwidth, rotorsim::analysis::bandwidth::BandwidthError>,
) {
    let sweep = SweepConfig {
        amplitude_pct: 1.0,
        ..SweepConfig::default()
    };
    let dt = 1.0 / 64.0;
    let clean = sys.simulate(&sweep, 1, dt, 0.0, 1);
    let sigma = noise_frac * rms(&clean[0].output);
    let recs = sys.simulate(&sweep, 3, dt, sigma, 7);
    let cfg = FrfConfig::for_band(0.3, 12.0);
    let frf = estimate(&recs, &cfg).expect("frf").integrated();
    let bw = bandwidth(&frf, &BandwidthConfig::default());
    (frf, bw)
}

fn check_known(sys: Known, name: &str) {
    let (w180, wp, wg, tau) = sys.reference();
    let (_, bw) = pipeline(sys, 0.05);
    let m = bw.expect("metrics");
    let wg_est = m.bandwidth_gain_rad_s.expect("gain bandwidth");
    eprintln!(
        "{name}: w180 {:.4}/{w180:.4} wbw,phase {:.4}/{wp:.4} wbw,gain {:.4}/{wg:.4} tau {:.4}/{tau:.4} (LS {:?}) coh {:.3}",
        m.w180_rad_s,
        m.bandwidth_phase_rad_s,
        wg_est,
        m.phase_delay_s,
        m.phase_delay_least_squares_s,
        m.min_coherence_in_band
    );
    assert!(rel(m.w180_rad_s, w180) < 0.02, "{name} w180");
    assert!(rel(m.bandwidth_phase_rad_s, wp) < 0.02, "{name} wbw,phase");
    assert!(rel(wg_est, wg) < 0.02, "{name} wbw,gain");
    assert!(rel(m.bandwidth_rad_s, wp.min(wg)) < 0.02, "{name} wbw");
    assert!(rel(m.phase_delay_s, tau) < 0.03, "{name} tau_p");
    assert!(
        m.coherence_ok,
        "{name}: 5 % noise must keep coherence above 0.6"
    );
}

#[test]
fn first_order_rate_system_with_delay_recovers_bandwidth_and_phase_delay() {
    check_known(
        Known::First {
            k: 2.0,
            a: 3.0,
            tau: 0.12,
        },
        "first order",
    );
}

#[test]
fn second_order_rate_system_with_delay_recovers_bandwidth_and_phase_delay() {
    check_known(
        Known::Second {
            k: 2.0,
            wn: 6.0,
            zeta: 0.5,
            tau: 0.05,
        },
        "second order",
    );
}

#[test]
fn heavy_noise_is_flagged_as_low_coherence() {
    let sys = Known::First {
        k: 2.0,
        a: 3.0,
        tau: 0.12,
    };
    let (frf, bw) = pipeline(sys, 3.0);
    let worst = frf.coherence.iter().copied().fold(1.0, f64::min);
    assert!(
        worst < 0.6,
        "noise 3x the signal must drop the coherence below 0.6 somewhere ({worst})"
    );
    match bw {
        Ok(m) => assert!(!m.coherence_ok, "low coherence must be flagged: {m:?}"),
        // Refused instead of flagged: only for the noise (not any error).
        Err(e) => assert!(e.to_string().contains("coheren"), "{e}"),
    }
}

/// Quickness of a pulse of amplitude A and width T on p = K/(Ts+1): p_pk = KA(1 − e^{−T/Tr}) at
/// the end of the pulse, Δφ_pk = Δφ_min = K A T, so Q = (1 − e^{−T/Tr})/T. Simulated exactly
/// (the step response in closed form, sampled at 1/256 s), so the only error is the sampling
/// of the peak: below 0.1 %.
#[test]
fn quickness_of_a_first_order_rate_system_matches_its_closed_form() {
    let (k, tr, a) = (0.05, 0.4, 10.0);
    for width in [0.3f64, 0.6, 1.0, 2.0] {
        let dt: f64 = rotorsim::session::DEFAULT_DT;
        let n = ((width + 4.0) / dt).round() as usize;
        let (mut p, mut phi) = (Vec::new(), Vec::new());
        for j in 0..=n {
            let t = j as f64 * dt;
            // Pulse response of the rate and its integral, closed form.
            let step = |t: f64| {
                if t <= 0.0 {
                    0.0
                } else {
                    k * a * (1.0 - (-t / tr).exp())
                }
            };
            let step_int = |t: f64| {
                if t <= 0.0 {
                    0.0
                } else {
                    k * a * (t - tr * (1.0 - (-t / tr).exp()))
                }
            };
            p.push(step(t) - step(t - width));
            phi.push(step_int(t) - step_int(t - width));
        }
        let q = quickness(&p, &phi).expect("point");
        let expect = (1.0 - (-width / tr).exp()) / width;
        assert!(
            rel(q.quickness, expect) < 2e-3,
            "width {width}: {} vs {expect}",
            q.quickness
        );
        assert!(rel(q.delta_pk, k * a * width) < 2e-3);
    }
}

mod nonlinear {
    use rotorsim::analysis::bandwidth::BandwidthConfig;
    use rotorsim::analysis::bode::linear_response;
    use rotorsim::analysis::frf::FrfConfig;
    use rotorsim::analysis::hq::{HqAxis, SweepTest, analyze_sweeps, drift_hold_gain, run_sweeps};
    use rotorsim::analysis::linearize;
    use rotorsim::analysis::sweep::SweepConfig;
    use rotorsim::model::Environment;
    use rotorsim::pilot::autopilot::AutopilotGains;

    use crate::common::{DT, heli, trim_at};

    fn sweep_vs_linear(axis: HqAxis, amplitude: f64) -> (f64, f64, String) {
        let h = heli();
        let env = Environment::default();
        let t = trim_at(&h, 0.0);
        let lin = linearize(&h, &t, &env);
        let test = SweepTest {
            axis,
            sweep: SweepConfig {
                amplitude_pct: amplitude,
                ..SweepConfig::default()
            },
            records: 3,
            dt: DT,
            drift_hold_pct_per_rad: drift_hold_gain(&lin, axis, 0.3),
        };
        let recs =
            run_sweeps(&h, &t, &env, &AutopilotGains::uh60a(), &test, &mut |_| {}).expect("sweeps");
        let cfg = FrfConfig::for_band(0.3, 12.0);
        let a = analyze_sweeps(&recs, axis, &cfg, &BandwidthConfig::default()).expect("analysis");
        let lr = linear_response(
            &lin,
            axis.linear_row(),
            axis.control().index(),
            &a.frf.omega,
        );
        let (mut db, mut deg) = (0.0f64, 0.0f64);
        let mut compared = 0usize;
        let mut table = String::new();
        for (k, lk) in lr.iter().enumerate() {
            let w = a.frf.omega[k];
            // NaN coherence (no window) is not coherent either.
            if a.frf.coherence[k].is_nan() || a.frf.coherence[k] < 0.6 {
                continue;
            }
            let l = lk * axis.control_sign() / nalgebra::Complex::new(0.0, w);
            let r = a.frf.h[k] / l;
            let (e_db, e_deg) = (20.0 * r.norm().log10(), r.arg().to_degrees());
            if k % 10 == 0 {
                table += &format!(
                    "w {w:.2} coh {:.3} dB {e_db:.2} deg {e_deg:.2}\n",
                    a.frf.coherence[k]
                );
            }
            if w >= 2.0 {
                db = db.max(e_db.abs());
                deg = deg.max(e_deg.abs());
                compared += 1;
            }
        }
        table += &format!("{:?}\n", a.bandwidth);
        // A sweep with no coherent point from 2 rad/s would pass with 0 dB and 0°.
        assert!(
            compared >= 20,
            "only {compared} coherent points from 2 rad/s\n{table}"
        );
        (db, deg, table)
    }

    /// At 1 % of travel the nonlinear estimate must match the linear Bode within 1 dB and 5°
    /// from 2 rad/s up wherever γ² ≥ 0.6. Below 2 rad/s the two differ by design: the sweep
    /// flies with the off-axis PID holds closed (as a pilot would), the linear Bode is the bare
    /// airframe with every loop open, and the holds' coupling (roll–pitch through Lq, Mp) is
    /// felt up to their crossover (~1–2 rad/s). Measured (2026-12-16): roll ≤ 0.26 dB /
    /// 4.2°, pitch ≤ 0.23 dB / 4.5° from 2 rad/s.
    #[test]
    fn roll_sweep_matches_linear_bode_above_2_rad_s() {
        let (db, deg, table) = sweep_vs_linear(HqAxis::Roll, 1.0);
        eprintln!("{table}max {db} dB {deg} deg");
        assert!(db < 1.0 && deg < 5.0, "{table}");
    }
    #[test]
    fn pitch_sweep_matches_linear_bode_above_2_rad_s() {
        let (db, deg, table) = sweep_vs_linear(HqAxis::Pitch, 1.0);
        eprintln!("{table}max {db} dB {deg} deg");
        assert!(db < 1.0 && deg < 5.0, "{table}");
    }

    /// The thesis preset in Fletcher's hover condition (stabilator held at 40°, no PBA), swept
    /// in pitch as `validate` sweeps it (0.3–24 rad/s): with the first drift-hold gain its
    /// pitch wanders 95° from trim (measured 2026-12-17), so `run_sweeps` flies it again with
    /// the gain doubled until the attitude stays within the limit (×4: 12.8°). With a hold
    /// too weak to be saved by three doublings, the sweep is refused with the excursion. The
    /// doubling loop itself (one doubling after each wandering or diverging attempt, no more
    /// than three) is unit-tested on `retry_with_stronger_hold` in `src/analysis/hq.rs`; this
    /// test checks what it gives on the real model: a held sweep, and a refusal.
    #[test]
    fn a_sweep_that_wanders_is_flown_again_with_a_stronger_hold_or_refused() {
        use rotorsim::analysis::hq::{SWEEP_ATTITUDE_LIMIT_DEG, SweepError};
        use rotorsim::analysis::validation::Condition;
        use rotorsim::model::{ModelPreset, TrimRequest, trim};
        let c = Condition::FLETCHER_HOVER;
        let h = c
            .helicopter(
                rotorsim::model::UH60A_TOML,
                "uh60a.toml",
                Some(ModelPreset::Thesis).into(),
            )
            .expect("helicopter");
        let env = Environment {
            field_elevation: c.field_elevation_m(TrimRequest::level(0.0).altitude),
            ..Environment::default()
        };
        let t = trim(&h, &TrimRequest::level(0.0), &env).expect("trim");
        let lin = linearize(&h, &t, &env);
        let test = |gain: f64| SweepTest {
            axis: HqAxis::Pitch,
            sweep: SweepConfig {
                w_min_rad_s: 0.3,
                w_max_rad_s: 24.0,
                ..SweepConfig::default()
            },
            records: 1,
            dt: DT,
            drift_hold_pct_per_rad: gain,
        };
        let k = drift_hold_gain(&lin, HqAxis::Pitch, 0.3);
        let recs = run_sweeps(
            &h,
            &t,
            &env,
            &AutopilotGains::uh60a(),
            &test(k),
            &mut |_| {},
        )
        .expect("held after doubling");
        let theta0 = t.state.euler().1;
        let worst = recs[0]
            .euler
            .iter()
            .map(|e| (e[1] - theta0).abs().to_degrees())
            .fold(0.0, f64::max);
        assert!(worst <= SWEEP_ATTITUDE_LIMIT_DEG, "{worst}");
        match run_sweeps(
            &h,
            &t,
            &env,
            &AutopilotGains::uh60a(),
            &test(0.01 * k),
            &mut |_| {},
        ) {
            Err(SweepError::Wandered {
                excursion_deg,
                doublings,
                ..
            }) => {
                assert!(excursion_deg > SWEEP_ATTITUDE_LIMIT_DEG && doublings == 3);
            }
            other => panic!("expected Wandered, got {:?}", other.map(|r| r.len())),
        }
    }
}

//! Handling-qualities benchmark: a full roll analysis at hover — 3 × 90 s sweeps on the
//! nonlinear model with the off-axis holds, composite FRF and the ADS-33 metrics (criterion).
//! Run with `cargo bench --no-default-features --bench hq`; README quotes the median.

use criterion::Criterion;
use rotorsim::analysis::bandwidth::BandwidthConfig;
use rotorsim::analysis::frf::FrfConfig;
use rotorsim::analysis::hq::{HqAxis, SweepTest, analyze_sweeps, drift_hold_gain, run_sweeps};
use rotorsim::analysis::linearize;
use rotorsim::analysis::sweep::SweepConfig;
use rotorsim::model::{Environment, Helicopter, TrimRequest, trim};
use rotorsim::pilot::autopilot::AutopilotGains;
use std::time::Duration;

fn main() {
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(10))
        .sample_size(10)
        .configure_from_args();
    let heli = Helicopter::uh60a();
    let env = Environment::default();
    let t = trim(&heli, &TrimRequest::level(0.0), &env).expect("trim");
    let lin = linearize(&heli, &t, &env);
    let test = SweepTest {
        axis: HqAxis::Roll,
        sweep: SweepConfig {
            w_max_rad_s: 24.0,
            amplitude_pct: 1.0,
            ..SweepConfig::default()
        },
        records: 3,
        dt: rotorsim::session::DEFAULT_DT,
        drift_hold_pct_per_rad: drift_hold_gain(&lin, HqAxis::Roll, 0.3),
    };
    let gains = AutopilotGains::uh60a();
    c.bench_function("roll_analysis_3x90s_sweeps_frf_metrics", |b| {
        b.iter(|| {
            let recs = run_sweeps(&heli, &t, &env, &gains, &test, &mut |_| {}).expect("sweeps");
            analyze_sweeps(
                &recs,
                HqAxis::Roll,
                &FrfConfig::for_band(0.3, 24.0),
                &BandwidthConfig::default(),
            )
            .expect("analysis")
        })
    });
    c.final_summary();
}

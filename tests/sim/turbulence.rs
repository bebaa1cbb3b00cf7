//! Dryden turbulence (MIL-F-8785C / MIL-HDBK-1797 low altitude): reproducible from the seed,
//! with the intensities and scale lengths of the specification, and the scripted vertical
//! remask still flies to at least adequate in light turbulence (ADS-33 evaluates MTEs in
//! calm and turbulent air).
//!
//! Statistics: 600 s at 256 Hz, h = 20 ft, V = 60 m/s, moderate, averaged over 4 seeds. The
//! relative standard deviation of a scale length estimated from one record is about
//! √(2L/VT) (≈ 5 % for L_u = 44 m here), 2.5 % for the mean of four; 10 % is four of those.

use rotorsim::model::Helicopter;
use rotorsim::record::state_bits;
use rotorsim::scoring::{Rating, Sample, score};
use rotorsim::session::{Scenario, ScriptedPilot, Session, StartCondition};
use rotorsim::world::course::Course;
use rotorsim::world::turbulence::{Dryden, DrydenScales, Intensity};

#[test]
fn the_same_seed_gives_the_same_bits() {
    let run = |seed: u64| {
        let mut s = Session::new(
            Helicopter::uh60a(),
            Scenario::new(None),
            "60".parse().expect("60"),
        )
        .expect("trim")
        .with_turbulence(Some(Dryden::new(Intensity::Moderate, seed)));
        for _ in 0..512 {
            s.step().expect("step");
        }
        state_bits(s.state())
    };
    assert_eq!(run(5), run(5));
    assert_ne!(run(5), run(6));
}

/// σ and L of one component from a gust record sampled every `dt` at speed `v`.
fn estimate(x: &[f64], dt: f64, v: f64, l_guess: f64, first_order: bool) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|a| (a - mean).powi(2)).sum::<f64>() / n;
    let lag = ((0.25 * l_guess / v) / dt).round().max(1.0) as usize;
    let rho = x
        .windows(lag + 1)
        .map(|w| (w[0] - mean) * (w[lag] - mean))
        .sum::<f64>()
        / (n - lag as f64)
        / var;
    let tau = lag as f64 * dt;
    let l = if first_order {
        -tau * v / rho.ln()
    } else {
        // (1 − τV/2L) e^(−τV/L) = ρ, increasing in L: bisection.
        let f = |l: f64| (1.0 - tau * v / (2.0 * l)) * (-tau * v / l).exp() - rho;
        let (mut lo, mut hi) = (tau * v, 100.0 * l_guess);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if f(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    };
    (var.sqrt(), l)
}

#[test]
fn intensities_and_scale_lengths_match_the_specification() {
    let (h, v, dt) = (20.0 * 0.3048, 60.0, 1.0 / 256.0);
    let sc = DrydenScales::at(h, Intensity::Moderate);
    let mut sum = [[0.0; 2]; 3];
    let seeds = [1u64, 2, 3, 4];
    for seed in seeds {
        let mut d = Dryden::new(Intensity::Moderate, seed);
        let rec: Vec<[f64; 3]> = (0..(600.0 / dt) as usize)
            .map(|_| d.step(dt, h, v))
            .collect();
        for k in 0..3 {
            let x: Vec<f64> = rec.iter().map(|g| g[k]).collect();
            let (s, l) = estimate(&x, dt, v, sc.length_m[k], k == 0);
            sum[k][0] += s / seeds.len() as f64;
            sum[k][1] += l / seeds.len() as f64;
        }
    }
    for (k, &[sigma, length]) in sum.iter().enumerate() {
        let (es, el) = (sigma / sc.sigma_m_s[k] - 1.0, length / sc.length_m[k] - 1.0);
        eprintln!(
            "component {k}: sigma {:.3} m/s (spec {:.3}, {:+.1} %), L {:.1} m (spec {:.1}, {:+.1} %)",
            sigma,
            sc.sigma_m_s[k],
            100.0 * es,
            length,
            sc.length_m[k],
            100.0 * el
        );
        assert!(
            es.abs() < 0.10 && el.abs() < 0.10,
            "component {k}: {es} {el}"
        );
    }
    // The specification's numbers at 20 ft, moderate (W20 = 30 kt), computed here from
    // MIL-F-8785C's low-altitude forms (h in ft), not from the model's own scales: σw = 0.1
    // W20 = 3 kt, Lw = h; σu = σv = σw / (0.177 + 0.000823 h)^0.4, Lu = Lv = h / (0.177 +
    // 0.000823 h)^1.2 (= 5.787 kt and 143.6 ft here).
    let kt = 1852.0 / 3600.0;
    let hft = 20.0f64;
    let base = 0.177 + 0.000823 * hft;
    let sigma_uv = 3.0 * kt / base.powf(0.4);
    let length_uv = hft / base.powf(1.2) * 0.3048;
    assert!((sc.sigma_m_s[2] - 3.0 * kt).abs() < 1e-12);
    assert!((sc.length_m[2] - h).abs() < 1e-12);
    for k in 0..2 {
        assert!(
            (sc.sigma_m_s[k] / sigma_uv - 1.0).abs() < 1e-9,
            "{k}: {sc:?}"
        );
        assert!(
            (sc.length_m[k] / length_uv - 1.0).abs() < 1e-9,
            "{k}: {sc:?}"
        );
    }
}

#[test]
fn the_remask_scores_at_least_adequate_in_light_turbulence() {
    let heli = Helicopter::uh60a();
    let course = Course::builtin("vertical-remask").expect("course");
    let s = Session::new(
        heli.clone(),
        Scenario::new(Some(course.clone())),
        StartCondition::Hover,
    )
    .expect("trim");
    let pilot = ScriptedPilot::route(&course, 3.0, &heli, s.start().reference);
    let mut s = s
        .with_pilot(pilot)
        .with_turbulence(Some(Dryden::new(Intensity::Light, 1)));
    let mut samples = Vec::new();
    // The gust itself, as each step flew it: the air's velocity relative to the aircraft
    // less the aircraft's own (the wind in body axes; exactly zero in calm air, which has no
    // mean wind here). A sink sees the step's own evaluation, with the step's gust.
    struct MaxGust(std::rc::Rc<std::cell::Cell<f64>>);
    impl rotorsim::session::Sink for MaxGust {
        fn name(&self) -> &str {
            "max-gust"
        }
        fn on_step(
            &mut self,
            d: &rotorsim::session::StepData<'_>,
        ) -> Result<(), rotorsim::session::SinkError> {
            let g = (d.eval.air.velocity_air_body - d.state.velocity_body).norm();
            self.0.set(self.0.get().max(g));
            Ok(())
        }
    }
    let max_gust = std::rc::Rc::new(std::cell::Cell::new(0.0f64));
    s.attach(Box::new(MaxGust(max_gust.clone())));
    // What a display reads between steps (`Session::outputs`) shows the last step's gust
    // too (it showed calm air).
    let mut shown = 0.0f64;
    while s.time() < 90.0 {
        samples.push(Sample::from_state(s.state(), heli.wheel_height(s.state())));
        s.step().expect("step");
        let o = s.outputs();
        shown = shown.max((o.eval.air.velocity_air_body - o.state.velocity_body).norm());
        if s.route_finished() && samples.len() > 256 * 60 {
            break;
        }
    }
    let sc = score(&course, &samples).expect("score");
    eprintln!("remask in light turbulence: {}", sc.overall);
    let gusty = max_gust.get();
    eprintln!("largest gust {gusty:.2} m/s");
    assert!(gusty > 0.5, "the air never moved ({gusty} m/s)");
    assert!(shown > 0.5, "the displays saw calm air ({shown} m/s)");
    assert!(
        matches!(sc.overall, Rating::Desired | Rating::Adequate),
        "{}",
        sc.overall
    );
}

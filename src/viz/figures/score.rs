//! Score plots (pure): ground track, wheel height, heading and ground speed against time, with
//! the course's desired/adequate bands and the out-of-tolerance stretches shaded.

use crate::scoring::{Rating, Sample, Score, applies_at, instantaneous_rating, signal_value};
use crate::viz::plot::font::draw_text;
use crate::viz::plot::{Axes, Canvas, Rgba, colors};
use crate::world::course::{Bound, Course, Signal, Tolerance};

const DESIRED: Rgba = [225, 175, 20, 255];
const ADEQUATE: Rgba = [200, 40, 40, 255];
const SHADE_DESIRED: Rgba = [255, 240, 190, 255];
const SHADE_ADEQUATE: Rgba = [255, 205, 205, 255];

/// 0 inside desired, 1 inside adequate only, 2 outside adequate (plus/minus bounds only).
fn level(t: &Tolerance, v: f64) -> u8 {
    match instantaneous_rating(t, v) {
        None | Some(Rating::Desired) => 0,
        Some(Rating::Adequate) => 1,
        Some(Rating::NotAdequate) => 2,
    }
}

/// One time-history panel of `sig` with its bands and shading.
fn panel(
    c: &mut Canvas,
    rect: [f64; 4],
    title: &str,
    sig: Signal,
    course: &Course,
    samples: &[Sample],
    score: &Score,
) {
    let tol: Vec<&Tolerance> = course
        .tolerances
        .iter()
        .filter(|t| t.signal == Some(sig))
        .collect();
    let reference = tol.first().map_or(0.0, |t| t.reference);
    let pts: Vec<(f64, f64)> = samples
        .iter()
        .map(|s| (s.time_s, signal_value(sig, s, reference)))
        .collect();
    let (mut lo, mut hi) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p.1), a.1.max(p.1))
    });
    for t in &tol {
        if t.bound == Bound::PlusMinus {
            lo = lo.min(t.reference - 1.2 * t.adequate);
            hi = hi.max(t.reference + 1.2 * t.adequate);
        }
    }
    if !lo.is_finite() {
        lo = 0.0;
    }
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        hi = lo + 1.0;
    }
    let span = hi - lo;
    let (t0, t1) = (
        samples[0].time_s,
        samples[samples.len() - 1]
            .time_s
            .max(samples[0].time_s + 1e-3),
    );
    let ax = Axes {
        rect,
        x: (t0, t1),
        y: (lo - 0.05 * span, hi + 0.05 * span),
        log_x: false,
    };
    let final_s = course.detection.as_ref().map_or(0.0, |d| d.final_hover_s);
    // Shade the out-of-tolerance stretches.
    for w in samples.windows(2) {
        let worst = tol
            .iter()
            .filter(|t| applies_at(t, w[0].time_s, score.start_s, score.end_s, final_s))
            .map(|t| level(t, signal_value(sig, &w[0], t.reference)))
            .max()
            .unwrap_or(0);
        if worst > 0 {
            let col = if worst == 2 {
                SHADE_ADEQUATE
            } else {
                SHADE_DESIRED
            };
            c.fill_rect(
                ax.px(w[0].time_s) as i64,
                rect[1] as i64,
                ax.px(w[1].time_s) as i64,
                rect[3] as i64,
                col,
            );
        }
    }
    ax.draw_frame(c, nice(span), title);
    for t in &tol {
        if t.bound == Bound::PlusMinus {
            for (k, col) in [(t.desired, DESIRED), (t.adequate, ADEQUATE)] {
                for y in [t.reference - k, t.reference + k] {
                    ax.polyline(c, &[(t0, y), (t1, y)], 1.0, col);
                }
            }
        }
    }
    ax.vline(c, score.start_s, colors::GREEN);
    if let Some(e) = score.end_s {
        ax.vline(c, e, colors::GREEN);
    }
    ax.polyline(c, &pts, 2.0, colors::BLUE);
}

fn nice(span: f64) -> f64 {
    let raw = span / 5.0;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|v| *v >= raw)
        .unwrap_or(10.0 * p)
}

/// The score figure: ground track (east vs north) over three time histories.
pub fn score_figure(course: &Course, samples: &[Sample], score: &Score) -> Canvas {
    let (w, h) = (1000u32, 1000u32);
    let mut c = Canvas::new(w, h, colors::WHITE);
    let title = format!("{}: overall {}", course.title, score.overall);
    draw_text(&mut c, 20, 4, &title, 2, colors::BLACK);
    // The bitmap font has no section sign.
    draw_text(
        &mut c,
        600,
        8,
        &format!("values: {}", course.provenance.replace('§', "sec. ")),
        1,
        colors::BLACK,
    );
    // Ground track, north up.
    let (mut n0, mut n1, mut e0, mut e1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in samples {
        n0 = n0.min(s.north_m);
        n1 = n1.max(s.north_m);
        e0 = e0.min(s.east_m);
        e1 = e1.max(s.east_m);
    }
    let north_tol: Vec<&Tolerance> = course
        .tolerances
        .iter()
        .filter(|t| t.signal == Some(Signal::NorthM))
        .collect();
    for t in &north_tol {
        n0 = n0.min(t.reference - 1.5 * t.adequate);
        n1 = n1.max(t.reference + 1.5 * t.adequate);
    }
    let pad_e = 0.05 * (e1 - e0).max(1.0);
    let track = Axes {
        rect: [70.0, 50.0, 980.0, 300.0],
        x: (e0 - pad_e, e1 + pad_e),
        y: (n0 - 1.0, n1 + 1.0),
        log_x: false,
    };
    track.draw_frame(
        &mut c,
        nice(n1 - n0 + 2.0),
        "ground track: north (m) vs east (m)",
    );
    for t in &north_tol {
        for (k, col) in [(t.desired, DESIRED), (t.adequate, ADEQUATE)] {
            for y in [t.reference - k, t.reference + k] {
                track.polyline(&mut c, &[(track.x.0, y), (track.x.1, y)], 1.0, col);
            }
        }
    }
    let pts: Vec<(f64, f64)> = samples.iter().map(|s| (s.east_m, s.north_m)).collect();
    track.polyline(&mut c, &pts, 2.0, colors::BLUE);
    if let Some(d) = &course.detection {
        c.marker(
            track.px(d.end_ground_ned_m[1]),
            track.py(d.end_ground_ned_m[0]),
            4,
            colors::GREEN,
        );
    }
    c.marker(
        track.px(samples[0].east_m),
        track.py(samples[0].north_m),
        4,
        colors::ORANGE,
    );
    let panels = [
        ("wheel height (m) vs time (s)", Signal::WheelHeightM),
        ("heading (deg) vs time (s)", Signal::HeadingDeg),
        ("ground speed (kt) vs time (s)", Signal::GroundSpeedKt),
    ];
    for (i, (name, sig)) in panels.into_iter().enumerate() {
        let top = 350.0 + 215.0 * i as f64;
        panel(
            &mut c,
            [70.0, top, 980.0, top + 170.0],
            name,
            sig,
            course,
            samples,
            score,
        );
    }
    draw_text(
        &mut c,
        20,
        985,
        "blue: flown  yellow/red: desired/adequate bands, shaded where exceeded  green: detected start/end",
        1,
        colors::BLACK,
    );
    c
}

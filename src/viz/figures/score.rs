//! The score figure (pure): the ground track with the tolerance boxes, and each scored signal
//! against time with each criterion's own window shaded, its limits drawn over that window
//! only, the stretches outside the limits marked, and the detected start and end.

use plotters::prelude::*;

use crate::scoring::{Rating, Sample, Score, applies_at, instantaneous_rating, signal_value};
use crate::viz::figure::{
    Area, DrawResult, Figure, draw_legend, heading_font, label_font, palette, style_axes, text,
    tick_font,
};
use crate::world::course::{Bound, Course, Signal, Tolerance, Window};

/// Limit lines: desired, adequate.
const DESIRED: RGBColor = palette::GOLD;
const ADEQUATE: RGBColor = palette::RED;
/// Exceedance marks: outside desired, outside adequate.
const OUT_DESIRED: RGBColor = RGBColor(255, 220, 120);
const OUT_ADEQUATE: RGBColor = RGBColor(255, 170, 170);

/// 0 inside desired, 1 inside adequate only, 2 outside adequate (plus/minus bounds only).
fn level(t: &Tolerance, v: f64) -> u8 {
    match instantaneous_rating(t, v) {
        None | Some(Rating::Desired) => 0,
        Some(Rating::Adequate) => 1,
        Some(Rating::NotAdequate) => 2,
    }
}

/// The time interval a criterion applies over, clipped to the run.
pub fn window_span(t: &Tolerance, score: &Score, final_s: f64, run: (f64, f64)) -> (f64, f64) {
    let end = score.end_s.unwrap_or(run.1);
    let (a, b) = match t.window {
        Window::Maneuver => (score.start_s, end),
        Window::FinalHover => (end, end + final_s),
        Window::ManeuverAndFinalHover => (score.start_s, end + final_s),
    };
    (a.clamp(run.0, run.1), b.clamp(run.0, run.1))
}

/// One time-history panel of `sig`.
fn panel(
    area: &Area,
    title: &str,
    sig: Signal,
    course: &Course,
    samples: &[Sample],
    score: &Score,
) -> DrawResult {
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
    let (mut lo, mut hi) = pts
        .iter()
        .filter(|p| p.1.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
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
    let run = (
        samples[0].time_s,
        samples[samples.len() - 1]
            .time_s
            .max(samples[0].time_s + 1e-3),
    );
    let y = (lo - 0.05 * span, hi + 0.05 * span);
    let mut chart = ChartBuilder::on(area)
        .caption(title, label_font())
        .margin(6)
        .x_label_area_size(30)
        .y_label_area_size(60)
        .build_cartesian_2d(run.0..run.1, y.0..y.1)?;
    let final_s = course.detection.as_ref().map_or(0.0, |d| d.final_hover_s);
    // Each criterion's window, then the stretches inside it that break its limits.
    for t in tol.iter().filter(|t| t.bound == Bound::PlusMinus) {
        let (a, b) = window_span(t, score, final_s, run);
        if b > a {
            chart.draw_series(std::iter::once(Rectangle::new(
                [(a, y.0), (b, y.1)],
                palette::SHADE_WINDOW.filled(),
            )))?;
        }
    }
    for w in samples.windows(2) {
        let worst = tol
            .iter()
            .filter(|t| applies_at(t, w[0].time_s, score.start_s, score.end_s, final_s))
            .map(|t| level(t, signal_value(sig, &w[0], t.reference)))
            .max()
            .unwrap_or(0);
        if worst > 0 {
            let col = if worst == 2 {
                OUT_ADEQUATE
            } else {
                OUT_DESIRED
            };
            chart.draw_series(std::iter::once(Rectangle::new(
                [(w[0].time_s, y.0), (w[1].time_s, y.1)],
                col.filled(),
            )))?;
        }
    }
    style_axes(&mut chart.configure_mesh(), false)
        .y_labels(6)
        .bold_line_style(palette::GRID.mix(0.5))
        .y_desc(title.split(" vs ").next().unwrap_or(title))
        .axis_desc_style(tick_font())
        .draw()?;
    for t in tol.iter().filter(|t| t.bound == Bound::PlusMinus) {
        let (a, b) = window_span(t, score, final_s, run);
        for (k, col) in [(t.desired, DESIRED), (t.adequate, ADEQUATE)] {
            for v in [t.reference - k, t.reference + k] {
                chart.draw_series(LineSeries::new([(a, v), (b, v)], col.stroke_width(2)))?;
            }
        }
    }
    for v in std::iter::once(score.start_s).chain(score.end_s) {
        chart.draw_series(LineSeries::new(
            [(v, y.0), (v, y.1)],
            palette::GREEN.stroke_width(2),
        ))?;
    }
    chart.draw_series(LineSeries::new(
        pts.into_iter().filter(|p| p.1.is_finite()),
        palette::BLUE.stroke_width(2),
    ))?;
    Ok(())
}

/// The ground track, north up, with each position criterion's boxes (desired gold, adequate
/// red) where its window applies.
fn track(area: &Area, course: &Course, samples: &[Sample]) -> DrawResult {
    let (mut n0, mut n1, mut e0, mut e1) = samples.iter().fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |a, s| {
            (
                a.0.min(s.north_m),
                a.1.max(s.north_m),
                a.2.min(s.east_m),
                a.3.max(s.east_m),
            )
        },
    );
    let pm = |sig: Signal| -> Vec<&Tolerance> {
        course
            .tolerances
            .iter()
            .filter(|t| t.signal == Some(sig) && t.bound == Bound::PlusMinus)
            .collect()
    };
    let (north, east) = (pm(Signal::NorthM), pm(Signal::EastM));
    for t in &north {
        n0 = n0.min(t.reference - 1.5 * t.adequate);
        n1 = n1.max(t.reference + 1.5 * t.adequate);
    }
    for t in &east {
        e0 = e0.min(t.reference - 1.5 * t.adequate);
        e1 = e1.max(t.reference + 1.5 * t.adequate);
    }
    let pad_e = 0.05 * (e1 - e0).max(1.0);
    let (ex, ny) = ((e0 - pad_e)..(e1 + pad_e), (n0 - 1.0)..(n1 + 1.0));
    let mut chart = ChartBuilder::on(area)
        .caption("Ground track (north up)", label_font())
        .margin(6)
        .x_label_area_size(36)
        .y_label_area_size(60)
        .build_cartesian_2d(ex.clone(), ny.clone())?;
    style_axes(&mut chart.configure_mesh(), false)
        .x_desc("east (m)")
        .y_desc("north (m)")
        .axis_desc_style(tick_font())
        .bold_line_style(palette::GRID.mix(0.5))
        .draw()?;
    // A box per limit: the north band crossed with the east band (or the whole width).
    type Limit = (fn(&Tolerance) -> f64, RGBColor);
    let limits: [Limit; 2] = [(|t| t.adequate, ADEQUATE), (|t| t.desired, DESIRED)];
    for (pick, col) in limits {
        let band = |ts: &[&Tolerance], full: &std::ops::Range<f64>| -> (f64, f64) {
            ts.first().map_or((full.start, full.end), |t| {
                (t.reference - pick(t), t.reference + pick(t))
            })
        };
        if north.is_empty() && east.is_empty() {
            break;
        }
        let (a, b) = (band(&east, &ex), band(&north, &ny));
        chart.draw_series(std::iter::once(Rectangle::new(
            [(a.0, b.0), (a.1, b.1)],
            col.stroke_width(2),
        )))?;
    }
    chart
        .draw_series(LineSeries::new(
            samples.iter().map(|s| (s.east_m, s.north_m)),
            palette::BLUE.stroke_width(2),
        ))?
        .label("flown")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], palette::BLUE.stroke_width(2)));
    let start = (samples[0].east_m, samples[0].north_m);
    chart
        .draw_series(std::iter::once(Circle::new(
            start,
            5,
            palette::ORANGE.filled(),
        )))?
        .label("start of the run")
        .legend(|(x, y)| Circle::new((x + 10, y), 5, palette::ORANGE.filled()));
    if let Some(d) = &course.detection {
        let end = (d.end_ground_ned_m[1], d.end_ground_ned_m[0]);
        chart
            .draw_series(std::iter::once(Circle::new(
                end,
                5,
                palette::GREEN.filled(),
            )))?
            .label("course end point")
            .legend(|(x, y)| Circle::new((x + 10, y), 5, palette::GREEN.filled()));
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight, tick_font())?;
    Ok(())
}

/// The score figure: the ground track over three time histories.
pub fn score_figure<'a>(course: &'a Course, samples: &'a [Sample], score: &'a Score) -> Figure<'a> {
    Figure::new((1000, 1080), move |root| {
        text(
            root,
            &format!("{}: overall {}", course.title, score.overall),
            (20, 8),
            &heading_font(),
        )?;
        text(
            root,
            &format!("limits: {}", course.provenance),
            (20, 36),
            &tick_font(),
        )?;
        let body = root.margin(56, 44, 10, 10);
        let (top, rest) = body.split_vertically(300);
        track(&top, course, samples)?;
        let panels = rest.split_evenly((3, 1));
        let names = [
            ("wheel height (m) vs time (s)", Signal::WheelHeightM),
            ("heading (deg) vs time (s)", Signal::HeadingDeg),
            ("ground speed (kt) vs time (s)", Signal::GroundSpeedKt),
        ];
        for (area, (name, sig)) in panels.iter().zip(names) {
            panel(area, name, sig, course, samples, score)?;
        }
        let (_, h) = root.dim_in_pixel();
        text(
            root,
            "blue: flown · gold/red lines: desired/adequate limits over each criterion's window \
             (pale blue) · amber/pink: outside desired/adequate · green: detected start and end",
            (20, h as i32 - 30),
            &tick_font(),
        )?;
        Ok(())
    })
}

//! The study's summary figure (pure): for each criterion, every run's worst value on a strip
//! shaded by the criterion's desired and adequate regions, coloured by the run's rating.

use crate::scoring::Rating;
use crate::viz::plot::font::draw_text;
use crate::viz::plot::{Axes, Canvas, Rgba, colors};
use crate::world::course::Bound;

use super::{RunResult, Study, tally};

const SHADE_DESIRED: Rgba = [215, 240, 215, 255];
const SHADE_ADEQUATE: Rgba = [255, 240, 190, 255];
const SHADE_NOT: Rgba = [255, 210, 210, 255];
const STRIP_H: f64 = 70.0;
const STRIP_GAP: f64 = 46.0;

/// The summary figure of `results`.
pub fn summary_figure(study: &Study, results: &[RunResult]) -> Canvas {
    let tols = &study.course.tolerances;
    let width = 960u32;
    let top = 70.0;
    let height = (top + tols.len() as f64 * (STRIP_H + STRIP_GAP) + 30.0) as u32;
    let mut c = Canvas::new(width, height, colors::WHITE);
    let [d, a, n, f] = tally(results);
    let title = format!(
        "{}: {} runs of {}",
        study.file.study.name,
        results.len(),
        study.course.name
    );
    draw_text(&mut c, 20, 10, &title, 2, colors::BLACK);
    let lines = [
        format!(
            "overall: desired {d}, adequate {a}, not adequate {n}, failed {f}. one marker per run at its worst value, coloured by that criterion's result"
        ),
        // The 5x7 font has no section sign.
        format!("limits: {}", study.course.provenance.replace('§', "sec. ")),
    ];
    for (i, l) in lines.iter().enumerate() {
        draw_text(&mut c, 20, 32 + 12 * i as i64, l, 1, colors::BLACK);
    }
    for (k, t) in tols.iter().enumerate() {
        let y0 = top + k as f64 * (STRIP_H + STRIP_GAP) + 20.0;
        let runs: Vec<(usize, f64, Rating, f64, f64)> = results
            .iter()
            .filter_map(|r| r.outcome.as_ref().ok().map(|o| (r.spec.index, o)))
            .filter_map(|(i, o)| {
                o.score
                    .criteria
                    .iter()
                    .find(|x| x.name == t.quantity)
                    .map(|x| (i, x.worst, x.result, x.limit_desired, x.limit_adequate))
            })
            .filter(|r| r.1.is_finite())
            .collect();
        let (des, ade) = runs.first().map_or((t.desired, t.adequate), |r| (r.3, r.4));
        let mut lo = runs.iter().map(|r| r.1).fold(des.min(ade), f64::min);
        let mut hi = runs.iter().map(|r| r.1).fold(des.max(ade), f64::max);
        let pad = 0.15 * (hi - lo).max(des.abs().max(ade.abs()) * 0.2).max(1e-6);
        lo = if lo >= 0.0 && matches!(t.bound, Bound::PlusMinus | Bound::Max) {
            0.0
        } else {
            lo - pad
        };
        hi += pad;
        let ax = Axes {
            rect: [90.0, y0, width as f64 - 40.0, y0 + STRIP_H],
            x: (lo, hi),
            y: (0.0, 1.0),
            log_x: false,
        };
        // Regions: for "smaller is better" bounds desired is below the desired limit; for
        // "larger is better" above it.
        let larger_better = matches!(t.bound, Bound::Min | Bound::ReachesAbove);
        let bands = if larger_better {
            [
                (lo, ade, SHADE_NOT),
                (ade, des, SHADE_ADEQUATE),
                (des, hi, SHADE_DESIRED),
            ]
        } else {
            [
                (lo, des, SHADE_DESIRED),
                (des, ade, SHADE_ADEQUATE),
                (ade, hi, SHADE_NOT),
            ]
        };
        for (x0, x1, col) in bands {
            let (x0, x1) = (x0.clamp(lo, hi), x1.clamp(lo, hi));
            if x1 > x0 {
                c.fill_rect(
                    ax.px(x0) as i64,
                    y0 as i64,
                    ax.px(x1) as i64,
                    (y0 + STRIP_H) as i64,
                    col,
                );
            }
        }
        ax.draw_frame(&mut c, 0.0, &format!("{} [{}]", t.quantity, t.unit));
        ax.vline(&mut c, des, colors::GREEN);
        ax.vline(&mut c, ade, colors::RED);
        let total = results.len().max(1) as f64;
        for &(i, v, rating, _, _) in &runs {
            // Spread the runs over the strip's height by run number, so none hides another.
            let y = 0.1 + 0.8 * (i as f64 + 0.5) / total;
            let col = match rating {
                Rating::Desired => colors::GREEN,
                Rating::Adequate => colors::ORANGE,
                Rating::NotAdequate => colors::RED,
            };
            c.marker(ax.px(v), ax.py(y), 3, col);
        }
        draw_text(
            &mut c,
            8,
            (y0 + STRIP_H / 2.0) as i64 - 3,
            &format!("{} runs", runs.len()),
            1,
            colors::BLACK,
        );
        let missing = results.len() - runs.len();
        if missing > 0 {
            draw_text(
                &mut c,
                8,
                (y0 + STRIP_H / 2.0) as i64 + 9,
                &format!("{missing} none"),
                1,
                colors::BLACK,
            );
        }
    }
    c
}

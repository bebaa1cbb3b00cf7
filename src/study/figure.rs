//! The study's summary figure (pure): for each criterion, every run's worst value on a strip
//! shaded by the criterion's desired and adequate regions, coloured by the run's rating.

use plotters::prelude::*;

use crate::scoring::Rating;
use crate::viz::figure::{Figure, fmt_tick, heading_font, label_font, palette, text, tick_font};
use crate::world::course::Bound;

use super::{RunResult, Study, tally};

const STRIP_H: u32 = 116;
const TOP: u32 = 76;

/// The summary figure of `results`.
pub fn summary_figure<'a>(study: &'a Study, results: &'a [RunResult]) -> Figure<'a> {
    let tols = &study.course.tolerances;
    let height = TOP + tols.len() as u32 * STRIP_H + 20;
    Figure::new((960, height), move |root| {
        let [d, a, n, f] = tally(results);
        let title = format!(
            "{}: {} runs of {}",
            study.file.study.name,
            results.len(),
            study.course.name
        );
        text(root, &title, (20, 8), &heading_font())?;
        let lines = [
            format!(
                "overall: desired {d}, adequate {a}, not adequate {n}, failed {f}. One marker per run at its worst value, coloured by that criterion's result."
            ),
            format!("limits: {}", study.course.provenance),
        ];
        for (i, l) in lines.iter().enumerate() {
            text(root, l, (20, 36 + 17 * i as i32), &tick_font())?;
        }
        let body = root.margin(TOP, 20, 10, 20);
        let strips = body.split_evenly((tols.len().max(1), 1));
        for (t, area) in tols.iter().zip(strips.iter()) {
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
            let missing = results.len() - runs.len();
            let caption = if missing > 0 {
                format!(
                    "{} [{}]: {} runs, {missing} without a value",
                    t.quantity,
                    t.unit,
                    runs.len()
                )
            } else {
                format!("{} [{}]: {} runs", t.quantity, t.unit, runs.len())
            };
            let mut chart = ChartBuilder::on(area)
                .caption(caption, label_font())
                .margin(4)
                .x_label_area_size(26)
                .y_label_area_size(10)
                .build_cartesian_2d(lo..hi, 0.0..1.0)?;
            // Regions: for "smaller is better" bounds desired is below the desired limit; for
            // "larger is better" above it.
            let larger_better = matches!(t.bound, Bound::Min | Bound::ReachesAbove);
            let bands = if larger_better {
                [
                    (lo, ade, palette::SHADE_POOR),
                    (ade, des, palette::SHADE_FAIR),
                    (des, hi, palette::SHADE_GOOD),
                ]
            } else {
                [
                    (lo, des, palette::SHADE_GOOD),
                    (des, ade, palette::SHADE_FAIR),
                    (ade, hi, palette::SHADE_POOR),
                ]
            };
            for (x0, x1, col) in bands {
                let (x0, x1) = (x0.clamp(lo, hi), x1.clamp(lo, hi));
                if x1 > x0 {
                    chart.draw_series(std::iter::once(Rectangle::new(
                        [(x0, 0.0), (x1, 1.0)],
                        col.filled(),
                    )))?;
                }
            }
            chart
                .configure_mesh()
                .x_label_formatter(&|v| fmt_tick(*v))
                .y_labels(0)
                .disable_y_mesh()
                .label_style(tick_font())
                .bold_line_style(palette::GRID.mix(0.5))
                .light_line_style(TRANSPARENT)
                .draw()?;
            for (v, col) in [(des, palette::GREEN), (ade, palette::RED)] {
                chart.draw_series(LineSeries::new([(v, 0.0), (v, 1.0)], col.stroke_width(2)))?;
            }
            let total = results.len().max(1) as f64;
            chart.draw_series(runs.iter().map(|&(i, v, rating, _, _)| {
                // Spread the runs over the strip's height by run number, so none hides another.
                let y = 0.1 + 0.8 * (i as f64 + 0.5) / total;
                let col = match rating {
                    Rating::Desired => palette::GREEN,
                    Rating::Adequate => palette::ORANGE,
                    Rating::NotAdequate => palette::RED,
                };
                EmptyElement::at((v, y))
                    + Rectangle::new([(-4, -4), (4, 4)], col.filled())
                    + Rectangle::new([(-4, -4), (4, 4)], BLACK)
            }))?;
        }
        Ok(())
    })
}

//! The study's summary figure (pure): for each criterion, every run's worst value on a strip
//! shaded by the criterion's desired and adequate regions, coloured by the run's rating. An
//! A/B study (runs flown with the SAS on and off, `[vary] sas`) splits each strip in two bands,
//! one per setting, each with its runs' median, and tallies each setting on its own.

use plotters::prelude::*;

use crate::scoring::Rating;
use crate::viz::figure::{Figure, fmt_tick, heading_font, label_font, palette, text, tick_font};
use crate::world::course::Bound;

use super::{RunResult, Study, tally};
use crate::io::config::SasSwitch;

const STRIP_H: u32 = 116;
const TOP: u32 = 76;

/// The summary figure of `results`.
pub fn summary_figure<'a>(study: &'a Study, results: &'a [RunResult]) -> Figure<'a> {
    let tols = &study.course.tolerances;
    let groups = sas_groups(results);
    let split = groups.len() > 1;
    let unfinished = results
        .iter()
        .filter(|r| r.outcome.as_ref().is_ok_and(|o| o.score.end_s.is_none()))
        .count();
    let extra_lines = if split { groups.len() } else { 0 } + usize::from(unfinished > 0);
    let top = TOP + 17 * extra_lines as u32;
    let height = top + tols.len() as u32 * STRIP_H + 20;
    Figure::new((960, height), move |root| {
        let [d, a, n, f] = tally(results);
        let title = format!(
            "{}: {} runs of {}",
            study.file.study.name,
            results.len(),
            study.course.name
        );
        text(root, &title, (20, 8), &heading_font())?;
        let mut lines = vec![format!(
            "overall: desired {d}, adequate {a}, not adequate {n}, failed {f}. One marker per run at its worst value, coloured by that criterion's result."
        )];
        if split {
            for (b, g) in groups.iter().enumerate() {
                let mine = || results.iter().filter(|r| r.spec.conditions.sas == *g);
                let [d, a, n, f] = tally(mine());
                let count = mine().count();
                lines.push(format!(
                    "{} (band {} from the top): {count} run{}, desired {d}, adequate {a}, not adequate {n}, failed {f}{}",
                    group_name(*g),
                    b + 1,
                    if count == 1 { "" } else { "s" },
                    if b == 0 {
                        ". A black line marks each band's median."
                    } else {
                        ""
                    }
                ));
            }
        }
        if unfinished > 0 {
            lines.push(
                "Hollow markers: runs that never reached the end hover (not adequate whatever the value: the scorer's final-hover criteria need it)."
                    .into(),
            );
        }
        lines.push(format!("limits: {}", study.course.provenance));
        for (i, l) in lines.iter().enumerate() {
            text(root, l, (20, 36 + 17 * i as i32), &tick_font())?;
        }
        let body = root.margin(top, 20, 10, 20);
        let strips = body.split_evenly((tols.len().max(1), 1));
        for (t, area) in tols.iter().zip(strips.iter()) {
            let runs: Vec<Marker> = results
                .iter()
                .filter_map(|r| r.outcome.as_ref().ok().map(|o| (r, o)))
                .filter_map(|(r, o)| {
                    let band = groups
                        .iter()
                        .position(|g| *g == r.spec.conditions.sas)
                        .unwrap_or(0);
                    o.score
                        .criteria
                        .iter()
                        .find(|x| x.name == t.quantity)
                        .map(|x| Marker {
                            run: r.spec.index,
                            worst: x.worst,
                            result: x.result,
                            desired: x.limit_desired,
                            adequate: x.limit_adequate,
                            band,
                            finished: o.score.end_s.is_some(),
                        })
                })
                .filter(|m| m.worst.is_finite())
                .collect();
            let (des, ade) = runs
                .first()
                .map_or((t.desired, t.adequate), |m| (m.desired, m.adequate));
            let mut lo = runs.iter().map(|m| m.worst).fold(des.min(ade), f64::min);
            let mut hi = runs.iter().map(|m| m.worst).fold(des.max(ade), f64::max);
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
                .y_label_area_size(if split { 62 } else { 10 })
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
            // Bands from the top: the first setting (on) above the second (off).
            let nb = groups.len().max(1);
            if split {
                for (b, g) in groups.iter().enumerate() {
                    let (y0, y1) = band(b, nb);
                    if b > 0 {
                        chart.draw_series(LineSeries::new(
                            [(lo, y1), (hi, y1)],
                            BLACK.mix(0.6).stroke_width(1),
                        ))?;
                    }
                    // The band's name left of the plot, in the label area.
                    let (_, py) = chart.backend_coord(&(lo, 0.5 * (y0 + y1)));
                    let (_, base) = area.get_base_pixel();
                    area.draw(&Text::new(group_name(*g), (2, py - base - 7), tick_font()))?;
                    let mut mine: Vec<f64> = runs
                        .iter()
                        .filter(|m| m.band == b)
                        .map(|m| m.worst)
                        .collect();
                    if let Some(m) = median(&mut mine) {
                        chart.draw_series(LineSeries::new(
                            [(m, y0), (m, y1)],
                            BLACK.stroke_width(2),
                        ))?;
                    }
                }
            }
            // Spread the runs over their band's height in run order, so none hides another.
            let mut count = vec![0usize; groups.len().max(1)];
            let mut rank = Vec::with_capacity(runs.len());
            for m in &runs {
                rank.push(count[m.band]);
                count[m.band] += 1;
            }
            chart.draw_series(runs.iter().zip(&rank).map(|(m, &k)| {
                let y = if split {
                    banded_marker_y(m.band, nb, k, count[m.band])
                } else {
                    0.1 + 0.8 * (m.run as f64 + 0.5) / results.len().max(1) as f64
                };
                let col = match m.result {
                    Rating::Desired => palette::GREEN,
                    Rating::Adequate => palette::ORANGE,
                    Rating::NotAdequate => palette::RED,
                };
                // A run that never reached the end hover: hollow, in its colour.
                let fill = if m.finished {
                    col.filled()
                } else {
                    WHITE.filled()
                };
                let edge = if m.finished {
                    BLACK.into()
                } else {
                    col.stroke_width(2)
                };
                EmptyElement::at((m.worst, y))
                    + Rectangle::new([(-4, -4), (4, 4)], fill)
                    + Rectangle::new([(-4, -4), (4, 4)], edge)
            }))?;
        }
        Ok(())
    })
}

/// The SAS settings the runs flew, in the figure's order (on, off, then the file's own): one
/// entry unless the study drew the SAS per run.
fn sas_groups(results: &[RunResult]) -> Vec<Option<SasSwitch>> {
    let mut groups = Vec::new();
    for g in [Some(SasSwitch::On), Some(SasSwitch::Off), None] {
        if results.iter().any(|r| r.spec.conditions.sas == g) {
            groups.push(g);
        }
    }
    groups
}

/// A setting's name in the header and beside its band. Only a study that draws the SAS is
/// split, and all its runs have a setting, so the file's own (`None`) is never printed.
fn group_name(g: Option<SasSwitch>) -> String {
    g.map_or_else(
        || "SAS as the file sets it".into(),
        |s| format!("SAS {}", s.name()),
    )
}

/// One run's worst value of one criterion, as drawn.
struct Marker {
    /// Run number.
    run: usize,
    worst: f64,
    result: Rating,
    /// The criterion's desired and adequate limits.
    desired: f64,
    adequate: f64,
    /// Its band (its SAS setting's place in the figure).
    band: usize,
    /// Whether the run reached the end hover (else the marker is hollow).
    finished: bool,
}

/// Band `b` of `n` in the strip's 0…1 height, from the top: (bottom, top).
fn band(b: usize, n: usize) -> (f64, f64) {
    let n = n.max(1) as f64;
    let lo = 1.0 - (b as f64 + 1.0) / n;
    (lo, lo + 1.0 / n)
}

/// The height of the `k`-th of `drawn` markers in band `b` of `n`: spread over the band's
/// middle 70 % in run order, so none hides another.
fn banded_marker_y(b: usize, n: usize, k: usize, drawn: usize) -> f64 {
    let (lo, hi) = band(b, n);
    lo + (hi - lo) * (0.15 + 0.7 * (k as f64 + 0.5) / drawn.max(1) as f64)
}

/// The median of `v` (sorted in place); `None` when it is empty.
fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_median_of_odd_even_and_no_values() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&mut [4.0, 1.0, 3.0, 2.0]), Some(2.5));
        assert_eq!(median(&mut [7.0]), Some(7.0));
        assert_eq!(median(&mut []), None);
    }

    #[test]
    fn bands_tile_the_strip_from_the_top_and_hold_their_markers() {
        for n in 1..=3 {
            // Contiguous, top first, covering 0…1.
            assert_eq!(band(0, n).1, 1.0);
            assert!(band(n - 1, n).0.abs() < 1e-12);
            for b in 1..n {
                assert!((band(b, n).1 - band(b - 1, n).0).abs() < 1e-12);
            }
            for b in 0..n {
                let (lo, hi) = band(b, n);
                for drawn in 1..=9 {
                    let ys: Vec<f64> = (0..drawn)
                        .map(|k| banded_marker_y(b, n, k, drawn))
                        .collect();
                    // Inside the band, clear of its edges, in run order, none on another.
                    assert!(
                        ys.iter()
                            .all(|&y| y > lo + 0.1 * (hi - lo) && y < hi - 0.1 * (hi - lo))
                    );
                    assert!(ys.windows(2).all(|w| w[1] > w[0]));
                }
            }
        }
    }
}

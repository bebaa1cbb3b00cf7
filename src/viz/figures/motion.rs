//! Motion-cueing figures: the aircraft's cue against what the platform delivers, per axis,
//! with the perception thresholds; and the workspace use of every actuator against its limit.

use plotters::prelude::*;

use crate::model::G0;
use crate::motion::report::{CueReport, CueRow};
use crate::viz::figure::{
    Figure, draw_legend, fmt_tick, label_font, palette, style_axes, text, tick_font, title_font,
};

/// Specific force (`rates = false`: x, y and z + 1 g, m/s²) or angular rate (`rates = true`:
/// p, q, r, deg/s) against time: aircraft blue, delivered red, thresholds orange.
pub fn cue_figure<'a>(rows: &'a [CueRow], report: &'a CueReport, rates: bool) -> Figure<'a> {
    Figure::new((900, 720), move |root| {
        let what = if rates {
            "angular rate"
        } else {
            "specific force"
        };
        let root = root.titled(
            &format!(
                "Motion cues ({what}): aircraft against platform, {}",
                report.platform
            ),
            title_font(),
        )?;
        let t = (
            rows.first().map_or(0.0, |r| r.aircraft.time),
            rows.last().map_or(1.0, |r| r.aircraft.time).max(1e-3),
        );
        let names = if rates {
            ["p (deg/s)", "q (deg/s)", "r (deg/s)"]
        } else {
            ["fx (m/s²)", "fy (m/s²)", "fz + g (m/s²)"]
        };
        let threshold = report.thresholds[usize::from(rates)];
        let panels = root.split_evenly((3, 1));
        for (i, (area, name)) in panels.iter().zip(names).enumerate() {
            let value = |r: &CueRow, delivered: bool| -> f64 {
                if rates {
                    let w = if delivered {
                        r.command.delivered_angular_rate
                    } else {
                        r.aircraft.angular_rate
                    };
                    w[i].to_degrees()
                } else {
                    let f = if delivered {
                        r.command.delivered_specific_force
                    } else {
                        r.aircraft.specific_force
                    };
                    f[i] + if i == 2 { G0 } else { 0.0 }
                }
            };
            let series = |delivered: bool| -> Vec<(f64, f64)> {
                rows.iter()
                    .map(|r| (r.aircraft.time, value(r, delivered)))
                    .filter(|p| p.1.is_finite())
                    .collect()
            };
            let (a, d) = (series(false), series(true));
            let peak = a
                .iter()
                .chain(&d)
                .map(|p| p.1.abs())
                .fold(threshold * 2.0, f64::max);
            let mut chart = ChartBuilder::on(area)
                .margin(6)
                .x_label_area_size(if i == 2 { 40 } else { 22 })
                .y_label_area_size(60)
                .build_cartesian_2d(t.0..t.1, (-1.1 * peak)..(1.1 * peak))?;
            let mut mesh = chart.configure_mesh();
            style_axes(&mut mesh, true).y_desc(name);
            if i == 2 {
                mesh.x_desc("time (s)");
            }
            mesh.draw()?;
            for (k, y) in [-threshold, threshold].into_iter().enumerate() {
                let s =
                    chart.draw_series(LineSeries::new([(t.0, y), (t.1, y)], palette::ORANGE))?;
                if k == 0 {
                    s.label("perception threshold")
                        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], palette::ORANGE));
                }
            }
            chart
                .draw_series(LineSeries::new(a, palette::BLUE.stroke_width(2)))?
                .label("aircraft")
                .legend(|(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], palette::BLUE.stroke_width(2))
                });
            chart
                .draw_series(LineSeries::new(d, palette::RED.stroke_width(2)))?
                .label("delivered by the platform")
                .legend(|(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], palette::RED.stroke_width(2))
                });
            draw_legend(&mut chart, SeriesLabelPosition::UpperRight, tick_font())?;
        }
        Ok(())
    })
}

/// Workspace use: one bar per actuator and degree of freedom (peak / limit), red beyond 1.
pub fn workspace_figure(report: &CueReport) -> Figure<'_> {
    let n = report.workspace.len().max(1);
    let height = (110 + 18 * n) as u32;
    Figure::new((900, height), move |root| {
        let title = format!(
            "Workspace use: peak / limit per actuator ({}, within limits: {})",
            report.platform,
            if report.within_limits { "yes" } else { "no" }
        );
        let area = root.titled(&title, title_font())?;
        let max = report
            .workspace
            .iter()
            .map(|u| u.use_ratio)
            .filter(|x| x.is_finite())
            .fold(1.2, f64::max);
        let mut chart = ChartBuilder::on(&area)
            .margin(8)
            .x_label_area_size(40)
            .y_label_area_size(220)
            .build_cartesian_2d(0.0..max, 0.0..n as f64)?;
        chart
            .configure_mesh()
            .x_desc("peak / limit")
            .x_label_formatter(&|v| fmt_tick(*v))
            .y_labels(0)
            .label_style(tick_font())
            .axis_desc_style(label_font())
            .disable_y_mesh()
            .bold_line_style(palette::GRID)
            .light_line_style(TRANSPARENT)
            .draw()?;
        // Actuator names left of their bars (the chart's pixel positions are the root's).
        for (k, u) in report.workspace.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(0.0, n as f64 - k as f64 - 0.5));
            text(root, &u.name, (px - 212, py - 7), &tick_font())?;
        }
        chart.draw_series(report.workspace.iter().enumerate().map(|(k, u)| {
            let col = if u.use_ratio > 1.0 {
                palette::RED
            } else {
                palette::BLUE
            };
            let y = n as f64 - k as f64;
            Rectangle::new(
                [(0.0, y - 0.85), (u.use_ratio.clamp(0.0, max), y - 0.15)],
                col.filled(),
            )
        }))?;
        chart.draw_series(LineSeries::new(
            [(1.0, 0.0), (1.0, n as f64)],
            BLACK.stroke_width(2),
        ))?;
        Ok(())
    })
}

//! Validation figures: the model's hover response against Fletcher's flight data, and the
//! level trims against Ballin's flight test.

use plotters::prelude::*;

use crate::analysis::validation::{FrfErrors, ModelFrf, TrimErrors};
use crate::viz::figure::{
    Figure, draw_legend, finite_runs, label_font, palette, stepped_range, style_axes, tick_font,
    title_font,
};

/// The response's name as printed: `p_lat` → "p/δlat".
fn response_name(r: &str) -> String {
    match r.split_once('_') {
        Some((out, inp)) => format!("{out}/δ{inp}"),
        None => r.to_string(),
    }
}

/// Gain and phase of the model (blue line) against flight (red points: γ² ≥ 0.6, in the
/// compared band) for one response.
pub fn validation_bode<'a>(e: &'a FrfErrors, m: &'a ModelFrf) -> Figure<'a> {
    Figure::new((900, 680), move |root| {
        let title = format!(
            "{} in hover: model against flight test (Fletcher 1995, Fig. 3)",
            response_name(&e.response)
        );
        let root = root.titled(&title, title_font())?;
        let x = 1.0..12.0;
        let model = |vals: &[f64], shift: f64| -> Vec<(f64, f64)> {
            m.omega
                .iter()
                .zip(vals)
                .filter(|(w, _)| x.contains(*w))
                .map(|(w, v)| (*w, v + shift))
                .collect()
        };
        // The model's phase on the flight data's branch (as compared).
        let shift = e.rows.first().map_or(0.0, |r| {
            let mp = m
                .omega
                .iter()
                .zip(&m.phase_deg)
                .min_by(|a, b| (a.0 - r[0]).abs().total_cmp(&(b.0 - r[0]).abs()))
                .map_or(0.0, |p| *p.1);
            360.0 * ((r[4] - mp) / 360.0).round()
        });
        let g = model(&m.gain_db, 0.0);
        let p = model(&m.phase_deg, shift);
        let panels = root.split_evenly((2, 1));
        let specs = [
            ("gain (dB of (rad/s)/in)", 10.0, 1usize, g),
            ("phase (deg)", 45.0, 3usize, p),
        ];
        for (k, (area, (name, step, col, line))) in panels.iter().zip(specs).enumerate() {
            let y = stepped_range(
                line.iter()
                    .map(|q| q.1)
                    .chain(e.rows.iter().map(|r| r[col])),
                step,
            );
            let mut chart = ChartBuilder::on(area)
                .margin(8)
                .x_label_area_size(if k == 1 { 40 } else { 22 })
                .y_label_area_size(60)
                .build_cartesian_2d(x.clone().log_scale(), y.0..y.1)?;
            let mut mesh = chart.configure_mesh();
            style_axes(&mut mesh, true).y_desc(name);
            if k == 1 {
                mesh.x_desc("frequency ω (rad/s)");
            }
            mesh.draw()?;
            for (i, run) in finite_runs(&line).into_iter().enumerate() {
                let s = chart.draw_series(LineSeries::new(run, palette::BLUE.stroke_width(2)))?;
                if i == 0 {
                    s.label("model").legend(|(x, y)| {
                        PathElement::new([(x, y), (x + 20, y)], palette::BLUE.stroke_width(2))
                    });
                }
            }
            chart
                .draw_series(
                    e.rows
                        .iter()
                        .map(|r| Circle::new((r[0], r[col]), 4, palette::RED.filled())),
                )?
                .label("flight test (γ² ≥ 0.6)")
                .legend(|(x, y)| Circle::new((x + 10, y), 4, palette::RED.filled()));
            draw_legend(&mut chart, SeriesLabelPosition::LowerLeft, label_font())?;
        }
        Ok(())
    })
}

/// The unit a trim quantity is plotted in (the error units are per cent of flight for power).
fn trim_unit(quantity: &str, error_unit: &str) -> &'static str {
    match (quantity, error_unit) {
        ("main_rotor_power", _) => "hp",
        ("longitudinal_cyclic", _) => "% travel (0 = full forward)",
        (_, "deg") => "deg",
        _ => "% travel",
    }
}

/// Six panels (collective, longitudinal, lateral, pedal, pitch, power) against airspeed:
/// model (blue line and points) and flight (red points).
pub fn validation_trims(t: &[TrimErrors]) -> Figure<'_> {
    Figure::new((1200, 780), move |root| {
        let root = root.titled(
            "Level trims: model against flight test (Ballin 1987, Fig. B1; 16,000 lb, 5,250 ft)",
            title_font(),
        )?;
        let panels = root.split_evenly((2, 3));
        for (area, q) in panels.iter().zip(t) {
            let y = stepped_range(q.rows.iter().flat_map(|r| [r[1], r[2]]), 5.0);
            let pad = 0.05 * (y.1 - y.0);
            let mut chart = ChartBuilder::on(area)
                .caption(q.quantity.replace('_', " "), label_font())
                .margin(8)
                .x_label_area_size(38)
                .y_label_area_size(55)
                .build_cartesian_2d(40.0..160.0, (y.0 - pad)..(y.1 + pad))?;
            style_axes(&mut chart.configure_mesh(), true)
                .x_desc("true airspeed (kt)")
                .y_desc(trim_unit(&q.quantity, &q.unit))
                .draw()?;
            let model: Vec<(f64, f64)> = q.rows.iter().map(|r| (r[0], r[2])).collect();
            chart
                .draw_series(LineSeries::new(
                    model.clone(),
                    palette::BLUE.stroke_width(2),
                ))?
                .label("model")
                .legend(|(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], palette::BLUE.stroke_width(2))
                });
            chart.draw_series(
                model
                    .iter()
                    .map(|p| Circle::new(*p, 3, palette::BLUE.filled())),
            )?;
            chart
                .draw_series(
                    q.rows
                        .iter()
                        .map(|r| Circle::new((r[0], r[1]), 4, palette::RED.filled())),
                )?
                .label("flight test")
                .legend(|(x, y)| Circle::new((x + 10, y), 4, palette::RED.filled()));
            draw_legend(&mut chart, SeriesLabelPosition::UpperLeft, tick_font())?;
        }
        Ok(())
    })
}

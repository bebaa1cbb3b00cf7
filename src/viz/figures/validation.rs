//! Validation figures: the model's hover response against Fletcher's flight data, and the
//! level trims against Ballin's flight test.

use crate::analysis::validation::{FrfErrors, ModelFrf, TrimErrors};
use crate::viz::plot::{Axes, Canvas, colors};

fn range(v: impl Iterator<Item = f64>, step: f64) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::MAX, f64::MIN), |a, b| (a.0.min(b), a.1.max(b)));
    (
        (lo / step).floor() * step,
        ((hi / step).ceil() * step).max(lo + step),
    )
}

/// Gain and phase of the model (blue line) against flight (red points, γ² ≥ 0.6, in the
/// compared band) for one response.
pub fn validation_bode(e: &FrfErrors, m: &ModelFrf) -> Canvas {
    let mut c = Canvas::new(900, 620, colors::WHITE);
    let x = (1.0, 12.0);
    let in_x = |w: f64| (x.0..=x.1).contains(&w);
    let model_pts = |vals: &[f64], shift: f64| -> Vec<(f64, f64)> {
        m.omega
            .iter()
            .zip(vals)
            .filter(|(w, _)| in_x(**w))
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
    let g = model_pts(&m.gain_db, 0.0);
    let p = model_pts(&m.phase_deg, shift);
    let gy = range(
        g.iter().map(|q| q.1).chain(e.rows.iter().map(|r| r[1])),
        10.0,
    );
    let py = range(
        p.iter().map(|q| q.1).chain(e.rows.iter().map(|r| r[3])),
        45.0,
    );
    let panels = [
        (
            Axes {
                rect: [70.0, 30.0, 870.0, 280.0],
                x,
                y: gy,
                log_x: true,
            },
            10.0,
            "GAIN DB OF (RAD/S)/IN",
            1,
            g,
        ),
        (
            Axes {
                rect: [70.0, 330.0, 870.0, 580.0],
                x,
                y: py,
                log_x: true,
            },
            45.0,
            "PHASE DEG VS RAD/S",
            3,
            p,
        ),
    ];
    for (ax, step, title, col, model) in panels {
        ax.draw_frame(
            &mut c,
            step,
            &format!("{} {title}", e.response.to_uppercase()),
        );
        ax.polyline(&mut c, &model, 2.0, colors::BLUE);
        for r in &e.rows {
            c.marker(ax.px(r[0]), ax.py(r[col]), 3, colors::RED);
        }
    }
    c
}

/// Six panels (collective, longitudinal, lateral, pedal, pitch, power) against airspeed:
/// model (blue line and points) and flight (red points).
pub fn validation_trims(t: &[TrimErrors]) -> Canvas {
    let (w, h) = (1200u32, 720u32);
    let mut c = Canvas::new(w, h, colors::WHITE);
    for (i, q) in t.iter().enumerate() {
        let (col, row) = ((i % 3) as f64, (i / 3) as f64);
        let (x0, y0) = (60.0 + col * 390.0, 30.0 + row * 350.0);
        let y = range(q.rows.iter().flat_map(|r| [r[1], r[2]]), 5.0);
        let ax = Axes {
            rect: [x0, y0, x0 + 330.0, y0 + 280.0],
            x: (40.0, 160.0),
            y,
            log_x: false,
        };
        let title = format!("{} VS KT", q.quantity.replace('_', " ").to_uppercase());
        ax.draw_frame(&mut c, (y.1 - y.0) / 5.0, &title);
        let model: Vec<(f64, f64)> = q.rows.iter().map(|r| (r[0], r[2])).collect();
        ax.polyline(&mut c, &model, 2.0, colors::BLUE);
        for r in &q.rows {
            c.marker(ax.px(r[0]), ax.py(r[2]), 3, colors::BLUE);
            c.marker(ax.px(r[0]), ax.py(r[1]), 4, colors::RED);
        }
    }
    c
}

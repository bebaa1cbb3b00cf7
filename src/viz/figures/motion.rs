//! Motion-cueing figures: the aircraft's cue against what the platform delivers, per axis,
//! with the perception thresholds; and the workspace use of every actuator against its limit.

use crate::model::G0;
use crate::motion::report::{CueReport, CueRow};
use crate::viz::plot::{Axes, Canvas, colors, font};

/// Specific force (`rates = false`: x, y and z − 1 g, m/s²) or angular rate (`rates = true`:
/// p, q, r, deg/s) against time: aircraft blue, delivered red, thresholds orange.
pub fn cue_figure(rows: &[CueRow], report: &CueReport, rates: bool) -> Canvas {
    let mut c = Canvas::new(900, 660, colors::WHITE);
    let t = (
        rows.first().map_or(0.0, |r| r.aircraft.time),
        rows.last().map_or(1.0, |r| r.aircraft.time).max(1e-3),
    );
    let names = if rates {
        ["P DEG/S", "Q DEG/S", "R DEG/S"]
    } else {
        ["FX M/S2", "FY M/S2", "FZ + G M/S2"]
    };
    let threshold = report.thresholds[usize::from(rates)];
    for (i, name) in names.iter().enumerate() {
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
        let a: Vec<(f64, f64)> = rows
            .iter()
            .map(|r| (r.aircraft.time, value(r, false)))
            .collect();
        let d: Vec<(f64, f64)> = rows
            .iter()
            .map(|r| (r.aircraft.time, value(r, true)))
            .collect();
        let peak = a
            .iter()
            .chain(&d)
            .map(|p| p.1.abs())
            .filter(|x| x.is_finite())
            .fold(threshold * 2.0, f64::max);
        let top = 30.0 + 210.0 * i as f64;
        let ax = Axes {
            rect: [80.0, top, 870.0, top + 170.0],
            x: t,
            y: (-1.1 * peak, 1.1 * peak),
            log_x: false,
        };
        let title = format!(
            "{name}: AIRCRAFT (BLUE) DELIVERED (RED) THRESHOLD (ORANGE); TIME S; {}",
            report.platform.to_uppercase()
        );
        ax.draw_frame(&mut c, 0.0, &title);
        for y in [-threshold, threshold] {
            ax.polyline(&mut c, &[(t.0, y), (t.1, y)], 1.0, colors::ORANGE);
        }
        ax.polyline(&mut c, &a, 1.5, colors::BLUE);
        ax.polyline(&mut c, &d, 1.5, colors::RED);
        font::draw_text(
            &mut c,
            4,
            (top + 80.0) as i64,
            &format!("{:.2}", 1.1 * peak),
            1,
            colors::BLACK,
        );
    }
    c
}

/// Workspace use: one bar per actuator and degree of freedom (peak / limit), red beyond 1.
pub fn workspace_figure(report: &CueReport) -> Canvas {
    let n = report.workspace.len().max(1);
    let row_h = 14.0;
    let height = (60.0 + row_h * n as f64) as u32;
    let mut c = Canvas::new(900, height, colors::WHITE);
    let max = report
        .workspace
        .iter()
        .map(|u| u.use_ratio)
        .filter(|x| x.is_finite())
        .fold(1.2, f64::max);
    let ax = Axes {
        rect: [260.0, 30.0, 880.0, 30.0 + row_h * n as f64],
        x: (0.0, max),
        y: (0.0, n as f64),
        log_x: false,
    };
    let title = format!(
        "WORKSPACE USE: PEAK / LIMIT PER ACTUATOR ({}, WITHIN LIMITS: {})",
        report.platform.to_uppercase(),
        if report.within_limits { "YES" } else { "NO" }
    );
    ax.draw_frame(&mut c, 0.0, &title);
    for (k, u) in report.workspace.iter().enumerate() {
        let y0 = 30.0 + row_h * k as f64 + 2.0;
        let col = if u.use_ratio > 1.0 {
            colors::RED
        } else {
            colors::BLUE
        };
        let x1 = ax.px(u.use_ratio.clamp(0.0, max));
        c.fill_rect(260, y0 as i64, x1 as i64, (y0 + row_h - 4.0) as i64, col);
        font::draw_text(
            &mut c,
            8,
            y0 as i64 + 1,
            &u.name.to_uppercase(),
            1,
            colors::BLACK,
        );
    }
    ax.polyline(&mut c, &[(1.0, 0.0), (1.0, n as f64)], 1.5, colors::BLACK);
    c
}

//! Handling-qualities figures: Bode (gain, phase, coherence), the ADS-33 bandwidth chart and
//! attitude quickness, on the CPU canvas.

use crate::viz::plot::{Axes, Canvas, colors};

/// The Bode figure: gain, phase and coherence against ω (blue: sweep estimate, green:
/// linear model, red lines: ωBW, ω180, 2ω180; orange: γ² = 0.6).
pub fn bode(
    w: &[f64],
    g: &[f64],
    p: &[f64],
    coh: &[f64],
    lg: &[f64],
    lp: &[f64],
    m: Option<&crate::analysis::bandwidth::Bandwidth>,
) -> Canvas {
    let mut c = Canvas::new(900, 760, colors::WHITE);
    let x = (w[0], w[w.len() - 1]);
    let fin = |v: &[f64]| {
        v.iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold((f64::MAX, f64::MIN), |a, b| (a.0.min(b), a.1.max(b)))
    };
    let (g0, g1) = fin(g);
    let (p0, p1) = fin(p);
    let panels = [
        (
            Axes {
                rect: [70.0, 30.0, 870.0, 250.0],
                x,
                y: ((g0 / 10.0).floor() * 10.0, (g1 / 10.0).ceil() * 10.0),
                log_x: true,
            },
            10.0,
            "GAIN DB",
            g,
            Some(lg),
        ),
        (
            Axes {
                rect: [70.0, 290.0, 870.0, 510.0],
                x,
                y: ((p0 / 45.0).floor() * 45.0, (p1 / 45.0).ceil() * 45.0),
                log_x: true,
            },
            45.0,
            "PHASE DEG",
            p,
            Some(lp),
        ),
        (
            Axes {
                rect: [70.0, 550.0, 870.0, 720.0],
                x,
                y: (0.0, 1.0),
                log_x: true,
            },
            0.2,
            "COHERENCE (RAD/S)",
            coh,
            None,
        ),
    ];
    for (ax, step, title, data, lin) in panels {
        ax.draw_frame(&mut c, step, title);
        if let Some(l) = lin {
            ax.polyline(
                &mut c,
                &w.iter().copied().zip(l.iter().copied()).collect::<Vec<_>>(),
                2.0,
                colors::GREEN,
            );
        }
        ax.polyline(
            &mut c,
            &w.iter()
                .copied()
                .zip(data.iter().copied())
                .collect::<Vec<_>>(),
            2.0,
            colors::BLUE,
        );
        if let Some(m) = m {
            for v in [m.bandwidth_rad_s, m.w180_rad_s, 2.0 * m.w180_rad_s] {
                ax.vline(&mut c, v, colors::RED);
            }
        }
        if step == 0.2 {
            let y = ax.py(0.6);
            c.line(ax.rect[0], y, ax.rect[2], y, 1.0, colors::ORANGE);
        }
    }
    c
}

/// The ADS-33 bandwidth chart with the Level corners and the point (ωBW, τp).
pub fn bandwidth_chart(
    chart: &crate::analysis::boundaries::BandwidthChart,
    bw: f64,
    tau: f64,
) -> Canvas {
    let mut c = Canvas::new(600, 450, colors::WHITE);
    let ax = Axes {
        rect: [60.0, 30.0, 570.0, 400.0],
        x: (0.0, 6.0),
        y: (0.0, 0.4),
        log_x: false,
    };
    ax.draw_frame(&mut c, 0.05, "TAU_P S VS BANDWIDTH RAD/S (PROVISIONAL)");
    for (corner, col) in [
        (chart.level_1_2, colors::GREEN),
        (chart.level_2_3, colors::ORANGE),
    ] {
        let t = corner.max_phase_delay_s.unwrap_or(0.4);
        ax.polyline(
            &mut c,
            &[
                (corner.min_bandwidth_rad_s, 0.4),
                (corner.min_bandwidth_rad_s, t),
                (6.0, t),
            ],
            2.0,
            col,
        );
    }
    c.marker(
        ax.px(bw.min(6.0)),
        ax.py(tau.clamp(0.0, 0.4)),
        5,
        colors::RED,
    );
    c
}

/// Attitude quickness against Δφmin with the Level-1 boundary.
pub fn quickness(boundary: &[[f64; 2]], pts: &[(f64, f64)]) -> Canvas {
    let mut c = Canvas::new(600, 450, colors::WHITE);
    let xmax = pts
        .iter()
        .map(|p| p.0)
        .fold(boundary[boundary.len() - 1][0], f64::max)
        * 1.1;
    let ymax = pts.iter().map(|p| p.1).fold(boundary[0][1], f64::max) * 1.2;
    let ax = Axes {
        rect: [60.0, 30.0, 570.0, 400.0],
        x: (0.0, xmax),
        y: (0.0, ymax),
        log_x: false,
    };
    ax.draw_frame(&mut c, 0.5, "Q 1/S VS DELTA MIN DEG (PROVISIONAL)");
    ax.polyline(
        &mut c,
        &boundary.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>(),
        2.0,
        colors::GREEN,
    );
    for p in pts {
        c.marker(ax.px(p.0), ax.py(p.1), 4, colors::RED);
    }
    c
}

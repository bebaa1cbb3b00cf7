//! Handling-qualities figures: Bode (gain, phase, coherence), the ADS-33 bandwidth chart with
//! its Level regions, and attitude quickness against its boundary.

use plotters::prelude::*;

use crate::analysis::bandwidth::Bandwidth;
use crate::analysis::boundaries::{BandwidthChart, ChartAxis, MteCategory};
use crate::viz::figure::{
    DrawResult, Figure, FigureError, draw_legend, finite_runs, label_font, palette, stepped_range,
    style_axes, text, tick_font, title_font,
};

/// The sweep's frequency response and the linear model's, for [`bode`].
#[derive(Debug, Clone, Default)]
pub struct BodeData {
    /// Frequencies (rad/s), increasing.
    pub omega: Vec<f64>,
    /// Sweep estimate gain (dB).
    pub gain_db: Vec<f64>,
    /// Sweep estimate phase (deg).
    pub phase_deg: Vec<f64>,
    /// Coherence γ².
    pub coherence: Vec<f64>,
    /// Linear model gain (dB) at the same frequencies.
    pub linear_gain_db: Vec<f64>,
    /// Linear model phase (deg, on the same branch).
    pub linear_phase_deg: Vec<f64>,
    /// The response's name for the title, e.g. "φ/δlat".
    pub response: String,
}

/// One Bode panel: axis name, y range, the estimate and (gain, phase) the linear model.
type Panel<'d> = (&'static str, (f64, f64), &'d [f64], Option<&'d [f64]>);

/// The Bode figure: gain, phase and coherence against ω. Blue: sweep estimate; green: linear
/// model; red lines: ωBW, ω180, 2ω180; orange: γ² = 0.6.
pub fn bode(d: BodeData, m: Option<&Bandwidth>) -> Figure<'_> {
    Figure::new((900, 820), move |root| {
        let root = root.titled(
            &format!("Frequency response {} (sweep and linear model)", d.response),
            title_font(),
        )?;
        let panels = root.split_evenly((3, 1));
        let x = match (d.omega.first(), d.omega.last()) {
            (Some(&a), Some(&b)) if a > 0.0 && b > a && b.is_finite() => a..b,
            _ => {
                return Err(FigureError::new(
                    "the Bode figure needs increasing frequencies above 0",
                ));
            }
        };
        let gains = d.gain_db.iter().chain(&d.linear_gain_db).copied();
        let phases = d.phase_deg.iter().chain(&d.linear_phase_deg).copied();
        let specs: [Panel; 3] = [
            (
                "gain (dB)",
                stepped_range(gains, 10.0),
                &d.gain_db,
                Some(&d.linear_gain_db),
            ),
            (
                "phase (deg)",
                stepped_range(phases, 45.0),
                &d.phase_deg,
                Some(&d.linear_phase_deg),
            ),
            ("coherence γ²", (0.0, 1.0), &d.coherence, None),
        ];
        for (k, (area, (name, y, data, lin))) in panels.iter().zip(specs).enumerate() {
            let mut chart = ChartBuilder::on(area)
                .margin(8)
                .x_label_area_size(if k == 2 { 40 } else { 22 })
                .y_label_area_size(60)
                .build_cartesian_2d(x.clone().log_scale(), y.0..y.1)?;
            let mut mesh = chart.configure_mesh();
            style_axes(&mut mesh, true).y_desc(name);
            if k == 2 {
                mesh.x_desc("frequency ω (rad/s)");
            }
            mesh.draw()?;
            let pts = |v: &[f64]| -> Vec<(f64, f64)> {
                d.omega.iter().copied().zip(v.iter().copied()).collect()
            };
            if let Some(l) = lin {
                for (i, run) in finite_runs(&pts(l)).into_iter().enumerate() {
                    let s =
                        chart.draw_series(LineSeries::new(run, palette::GREEN.stroke_width(2)))?;
                    if i == 0 && k == 0 {
                        s.label("linear model").legend(|(x, y)| {
                            PathElement::new([(x, y), (x + 20, y)], palette::GREEN.stroke_width(2))
                        });
                    }
                }
            }
            for (i, run) in finite_runs(&pts(data)).into_iter().enumerate() {
                let s = chart.draw_series(LineSeries::new(run, palette::BLUE.stroke_width(2)))?;
                if i == 0 && k == 0 {
                    s.label("sweep estimate").legend(|(x, y)| {
                        PathElement::new([(x, y), (x + 20, y)], palette::BLUE.stroke_width(2))
                    });
                }
            }
            if let Some(m) = m {
                let lines = [m.bandwidth_rad_s, m.w180_rad_s, 2.0 * m.w180_rad_s];
                for v in lines.into_iter().filter(|v| v.is_finite() && x.contains(v)) {
                    chart.draw_series(LineSeries::new([(v, y.0), (v, y.1)], palette::RED))?;
                }
            }
            if k == 2 {
                chart
                    .draw_series(LineSeries::new(
                        [(x.start, 0.6), (x.end, 0.6)],
                        palette::ORANGE,
                    ))?
                    .label("γ² = 0.6")
                    .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], palette::ORANGE));
            }
            if k == 1 {
                continue;
            }
            draw_legend(&mut chart, SeriesLabelPosition::LowerLeft, label_font())?;
        }
        if let Some(m) = m {
            let s = format!(
                "red lines: ωBW {:.2}, ω180 {:.2}, 2ω180 {:.2} rad/s",
                m.bandwidth_rad_s,
                m.w180_rad_s,
                2.0 * m.w180_rad_s
            );
            let (w, _) = root.dim_in_pixel();
            text(&root, &s, (w as i32 - 400, 0), &label_font())?;
        }
        Ok(())
    })
}

/// Draws a region polygon in data coordinates.
fn region<DB: DrawingBackend>(
    chart: &mut ChartContext<
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    pts: Vec<(f64, f64)>,
    color: RGBColor,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    chart.draw_series(std::iter::once(Polygon::new(pts, color.filled())))?;
    Ok(())
}

/// The ADS-33 bandwidth chart: Level 1, 2 and 3 regions from the boundary file's corners, the
/// point (ωBW, τp) and the boundaries' provenance.
pub fn bandwidth_chart<'a>(
    chart_data: &'a BandwidthChart,
    provenance: &'a str,
    bw: f64,
    tau: f64,
) -> Figure<'a> {
    Figure::new((760, 560), move |root| {
        let axis = match chart_data.axis {
            ChartAxis::Roll => "roll",
            ChartAxis::Pitch => "pitch",
            ChartAxis::Yaw => "yaw",
        };
        let mte = match chart_data.mte {
            MteCategory::TargetAcquisition => "target acquisition and tracking",
            MteCategory::AllOther => "all other MTEs",
        };
        let title =
            format!("Bandwidth and phase delay, {axis} axis, {mte} (provisional boundaries)");
        let root = root.titled(&title, title_font())?;
        let (plot, foot) = root.split_vertically(500);
        let (x1, y1) = (6.0f64.max(bw * 1.1), 0.4f64.max(tau * 1.1));
        let mut chart = ChartBuilder::on(&plot)
            .margin(10)
            .x_label_area_size(42)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..x1, 0.0..y1)?;
        // Level 3 everywhere, then Level 2 and Level 1 over it (each region is bandwidth above
        // its corner and phase delay below it; a missing delay limit leaves delay open).
        region(
            &mut chart,
            vec![(0.0, 0.0), (x1, 0.0), (x1, y1), (0.0, y1)],
            palette::SHADE_POOR,
        )?;
        for (corner, col) in [
            (chart_data.level_2_3, palette::SHADE_FAIR),
            (chart_data.level_1_2, palette::SHADE_GOOD),
        ] {
            let t = corner.max_phase_delay_s.unwrap_or(y1);
            let b = corner.min_bandwidth_rad_s;
            region(&mut chart, vec![(b, 0.0), (x1, 0.0), (x1, t), (b, t)], col)?;
        }
        // A translucent grid over the shaded regions.
        style_axes(&mut chart.configure_mesh(), false)
            .x_desc("bandwidth ωBW (rad/s)")
            .y_desc("phase delay τp (s)")
            .bold_line_style(palette::GRID.mix(0.6))
            .draw()?;
        let l1 = chart_data.level_1_2;
        let l2 = chart_data.level_2_3;
        let label_at = |b: f64, t: Option<f64>| ((b + x1) / 2.0, t.unwrap_or(y1) * 0.5);
        for (s, p) in [
            (
                "Level 1",
                label_at(l1.min_bandwidth_rad_s, l1.max_phase_delay_s),
            ),
            (
                "Level 2",
                (
                    (l2.min_bandwidth_rad_s + l1.min_bandwidth_rad_s) / 2.0,
                    l2.max_phase_delay_s.unwrap_or(y1) * 0.5,
                ),
            ),
            ("Level 3", (l2.min_bandwidth_rad_s * 0.5, y1 * 0.9)),
        ] {
            chart.draw_series(std::iter::once(Text::new(s, p, label_font())))?;
        }
        let pt = (bw.clamp(0.0, x1), tau.clamp(0.0, y1));
        chart.draw_series(std::iter::once(Circle::new(pt, 6, palette::RED.filled())))?;
        chart.draw_series(std::iter::once(Circle::new(pt, 6, BLACK)))?;
        chart.draw_series(std::iter::once(Text::new(
            format!("ωBW {bw:.2} rad/s, τp {tau:.3} s"),
            (pt.0 + 0.1, pt.1 + 0.01 * y1),
            label_font(),
        )))?;
        let mut note = provenance.to_string();
        if note.len() > 110 {
            let cut = (0..=110)
                .rev()
                .find(|i| note.is_char_boundary(*i))
                .unwrap_or(0);
            note.truncate(cut);
            note.push('…');
        }
        text(
            &foot,
            &format!("boundaries: {note}"),
            (10, 10),
            &tick_font(),
        )?;
        Ok(())
    })
}

/// Attitude quickness against the minimum attitude change, with the Level-1 boundary (Level 1
/// above it) and the measured points.
pub fn quickness(boundary: &[[f64; 2]], pts: Vec<(f64, f64)>) -> Figure<'_> {
    Figure::new((760, 540), move |root| {
        let root = root.titled("Attitude quickness (provisional boundary)", title_font())?;
        let xmax = pts
            .iter()
            .map(|p| p.0)
            .fold(boundary.last().map_or(1.0, |b| b[0]), f64::max)
            * 1.1;
        let ymax = pts
            .iter()
            .map(|p| p.1)
            .fold(boundary.first().map_or(1.0, |b| b[1]), f64::max)
            * 1.2;
        let mut chart = ChartBuilder::on(&root)
            .margin(10)
            .x_label_area_size(42)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..xmax, 0.0..ymax)?;
        region(
            &mut chart,
            vec![(0.0, 0.0), (xmax, 0.0), (xmax, ymax), (0.0, ymax)],
            palette::SHADE_FAIR,
        )?;
        let mut above: Vec<(f64, f64)> = boundary.iter().map(|b| (b[0], b[1])).collect();
        if let (Some(first), Some(last)) = (above.first().copied(), above.last().copied()) {
            above.insert(0, (0.0, first.1));
            above.push((xmax, last.1));
            above.push((xmax, ymax));
            above.push((0.0, ymax));
            region(&mut chart, above, palette::SHADE_GOOD)?;
        }
        // A translucent grid over the shaded regions.
        style_axes(&mut chart.configure_mesh(), false)
            .x_desc("minimum attitude change Δmin (deg)")
            .y_desc("quickness Q (1/s)")
            .bold_line_style(palette::GRID.mix(0.6))
            .draw()?;
        chart
            .draw_series(LineSeries::new(
                boundary.iter().map(|b| (b[0], b[1])),
                palette::GREEN.stroke_width(2),
            ))?
            .label("Level 1 boundary (Level 1 above)")
            .legend(|(x, y)| {
                PathElement::new([(x, y), (x + 20, y)], palette::GREEN.stroke_width(2))
            });
        chart
            .draw_series(
                pts.iter()
                    .map(|p| Circle::new(*p, 5, palette::RED.filled())),
            )?
            .label("measured")
            .legend(|(x, y)| Circle::new((x + 10, y), 5, palette::RED.filled()));
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight, label_font())?;
        Ok(())
    })
}

//! The heads-up display burned into replay frames (pure CPU, drawn on a [`Canvas`]): flight
//! data, control positions and, during an MTE, the timer and each criterion's live status.

use crate::scoring::Rating;
use crate::viz::plot::font::{draw_text, text_width};
use crate::viz::plot::{Canvas, Rgba};

/// One criterion's live status.
#[derive(Debug, Clone, PartialEq)]
pub struct CriterionStatus {
    /// Criterion name.
    pub name: String,
    /// Current value and unit, as text.
    pub value: String,
    /// Where the current value stands.
    pub rating: Rating,
}

/// MTE progress for the HUD.
#[derive(Debug, Clone, PartialEq)]
pub struct MteStatus {
    /// Course title.
    pub title: String,
    /// Phase name.
    pub phase: String,
    /// MTE timer (s): time since the detected start, frozen at the end.
    pub timer_s: Option<f64>,
    /// Live criterion status.
    pub criteria: Vec<CriterionStatus>,
}

/// What the HUD shows in one frame (display units).
#[derive(Debug, Clone, PartialEq)]
pub struct HudFrame {
    /// Simulation time (s).
    pub time_s: f64,
    /// Airspeed (kt).
    pub airspeed_kt: f64,
    /// Ground speed (kt).
    pub ground_speed_kt: f64,
    /// Radar (wheel) altitude (ft).
    pub radar_altitude_ft: f64,
    /// Vertical speed (ft/min, + up).
    pub vertical_speed_fpm: f64,
    /// Heading (deg, 0–360).
    pub heading_deg: f64,
    /// Pitch (deg).
    pub pitch_deg: f64,
    /// Roll (deg).
    pub roll_deg: f64,
    /// Main-rotor shaft power (kW).
    pub main_rotor_power_kw: f64,
    /// Rotor speed NR (% of the reference).
    pub rotor_speed_pct: f64,
    /// Engine torque (% of 100 % torque), engines 1 and 2.
    pub engine_torque_pct: [f64; 2],
    /// Controls (collective, lon, lat, pedal) in % of travel.
    pub controls_pct: [f64; 4],
    /// The UH-60A SAS, when engaged: what it adds to the longitudinal (+ aft), lateral
    /// (+ right) and pedal (+ right) controls, % of travel ([`HudFrame::with_sas`]).
    pub sas_pct: Option<[f64; 3]>,
    /// MTE status, when a course is active.
    pub mte: Option<MteStatus>,
    /// Warnings shown in red at the top centre (hard landing, rotor strike, unplugged stick,
    /// paused, time scale).
    pub alerts: Vec<String>,
    /// Lines of a help overlay (key bindings) shown in the middle; empty: none.
    pub help: Vec<String>,
}

impl HudFrame {
    /// The flight data of `state` (with `eval` its evaluation, wheels `wheel_height_m` above
    /// the ground, `inputs` applied), with no MTE panel, alerts or help.
    pub fn flight(
        state: &crate::model::State,
        eval: &crate::model::Evaluation,
        wheel_height_m: f64,
        inputs: &crate::model::PilotInputs,
    ) -> Self {
        use crate::io::units::{M_PER_FT, MPS_PER_FPM, MPS_PER_KT};
        let (roll, pitch, yaw) = state.euler();
        let v = state.velocity_ned();
        Self {
            time_s: state.time,
            airspeed_kt: eval.air.airspeed / MPS_PER_KT,
            ground_speed_kt: v.x.hypot(v.y) / MPS_PER_KT,
            radar_altitude_ft: wheel_height_m / M_PER_FT,
            vertical_speed_fpm: -v.z / MPS_PER_FPM,
            heading_deg: yaw.to_degrees().rem_euclid(360.0),
            pitch_deg: pitch.to_degrees(),
            roll_deg: roll.to_degrees(),
            main_rotor_power_kw: eval.main_rotor.power / crate::io::units::W_PER_KW,
            rotor_speed_pct: eval.drive.rotor_speed_pct,
            engine_torque_pct: eval.drive.engine_torque_pct,
            controls_pct: inputs.to_array(),
            sas_pct: None,
            mte: None,
            alerts: Vec::new(),
            help: Vec::new(),
        }
    }
}

/// How long an event's alert (hard landing, rotor strike) stays on the HUD (s): the same
/// in `fly` (wall time) and `replay` (simulated time).
pub const ALERT_S: f64 = 4.0;

impl HudFrame {
    /// The piloted window's HUD: [`HudFrame::from_outputs`] with the host's recent `alerts`,
    /// the clock's state (paused, time scale), the brakes on the ground, and `help` lines.
    pub fn for_window(
        o: &crate::session::Outputs<'_>,
        mut alerts: Vec<String>,
        clock: &crate::session::FixedStepClock,
        help: Option<&str>,
    ) -> Self {
        let mut hud = Self::from_outputs(o);
        if clock.paused() {
            alerts.push("PAUSED (P)".into());
        }
        if clock.time_scale() != 1.0 {
            alerts.push(format!("TIME x{:.3}", clock.time_scale()));
        }
        if o.wheel_brake && o.eval.gear.wheels.iter().any(|w| w.normal_force > 0.0) {
            alerts.push("BRAKES".into());
        }
        hud.alerts = alerts;
        if let Some(h) = help {
            hud.help = h.lines().map(str::to_string).collect();
        }
        hud
    }

    /// The frame with the SAS line of `heli` at `state`: its stick offsets when the SAS is
    /// engaged, none otherwise.
    pub fn with_sas(
        mut self,
        heli: &crate::model::Helicopter,
        state: &crate::model::State,
    ) -> Self {
        self.sas_pct = heli.params().engaged_sas().map(|p| {
            let o = p.offsets(&state.sas);
            [o.aft_pct, o.right_pct, o.pedal_right_pct]
        });
        self
    }

    /// The flight data and, on a course, the live MTE panel of a session's outputs.
    pub fn from_outputs(o: &crate::session::Outputs<'_>) -> Self {
        let mut hud =
            Self::flight(o.state, &o.eval, o.wheel_height_m, &o.inputs).with_sas(o.model, o.state);
        let sample = crate::scoring::Sample::from_state(o.state, o.wheel_height_m);
        hud.mte = o
            .course
            .map(|c| MteStatus::live(c, o.phase, o.mte_start_s, o.mte_end_s, &sample));
        hud
    }
}

impl HudFrame {
    /// A replayed frame: the flight data of `state` (recorded `row`, evaluation `eval`) and,
    /// with a scored course, the MTE timer from the score's start and the live status of each
    /// plus/minus criterion that applies then.
    pub fn replayed(
        row: &crate::record::Row,
        state: &crate::model::State,
        eval: &crate::model::Evaluation,
        course: Option<&crate::world::course::Course>,
        score: Option<&crate::scoring::Score>,
    ) -> Self {
        let mut hud = Self::flight(state, eval, row.wheel_height_m, &row.inputs);
        let sample = crate::scoring::Sample::from_state(state, row.wheel_height_m);
        hud.mte = course.map(|c| {
            MteStatus::live(
                c,
                &row.phase,
                score.map(|s| s.start_s).filter(|t0| sample.time_s >= *t0),
                score.and_then(|s| s.end_s),
                &sample,
            )
        });
        hud
    }
}

/// The alerts of `events` (time, text) raised in the last [`ALERT_S`] before `t`.
pub fn recent_alerts(events: &[(f64, String)], t: f64) -> Vec<String> {
    events
        .iter()
        .filter(|(at, _)| *at <= t + 1e-9 && t - at < ALERT_S)
        .map(|(_, a)| a.clone())
        .collect()
}

/// Draws `hud` over an image (a read-back frame), in place.
pub fn burn_in(img: &mut image::RgbaImage, hud: &HudFrame) {
    let (w, h) = img.dimensions();
    let mut c = Canvas {
        width: w,
        height: h,
        pixels: std::mem::take(img).into_raw(),
    };
    draw(&mut c, hud);
    // `draw` keeps the canvas size, so the buffer always fits.
    if let Some(out) = image::RgbaImage::from_raw(w, h, c.pixels) {
        *img = out;
    }
}

impl MteStatus {
    /// The MTE panel at sample `s` of a manoeuvre detected from `start_s` (none yet: the
    /// timer is blank) to `end_s`: the timer (frozen at the end) and every plus/minus
    /// criterion that applies now ([`crate::scoring::live_criteria`]).
    pub fn live(
        course: &crate::world::course::Course,
        phase: &str,
        start_s: Option<f64>,
        end_s: Option<f64>,
        s: &crate::scoring::Sample,
    ) -> Self {
        let criteria = start_s.map_or_else(Vec::new, |t0| {
            crate::scoring::live_criteria(course, t0, end_s, s)
                .into_iter()
                .map(|(name, value, rating)| CriterionStatus {
                    name,
                    value,
                    rating,
                })
                .collect()
        });
        Self {
            title: course.title.clone(),
            phase: phase.to_string(),
            timer_s: start_s.map(|t0| s.time_s.min(end_s.unwrap_or(f64::INFINITY)) - t0),
            criteria,
        }
    }
}

const TEXT: Rgba = [235, 245, 235, 255];
const GREEN: Rgba = [80, 220, 100, 255];
const YELLOW: Rgba = [240, 210, 60, 255];
const RED: Rgba = [240, 70, 60, 255];

/// Opacity of a panel drawn on a transparent canvas (the window overlay).
const PANEL_ALPHA: u8 = 150;

/// Darkens a rectangle (a translucent panel behind text): on an opaque frame it scales the
/// colour to 40 %; on a transparent overlay canvas it lays translucent black.
fn shade(c: &mut Canvas, x0: i64, y0: i64, x1: i64, y1: i64) {
    let (w, h) = (i64::from(c.width), i64::from(c.height));
    for y in y0.max(0)..y1.min(h) {
        for x in x0.max(0)..x1.min(w) {
            let i = ((y * w + x) * 4) as usize;
            if c.pixels[i + 3] == 255 {
                for k in 0..3 {
                    c.pixels[i + k] = (u16::from(c.pixels[i + k]) * 2 / 5) as u8;
                }
            } else {
                let a = PANEL_ALPHA.max(c.pixels[i + 3]);
                c.pixels[i..i + 4].copy_from_slice(&[0, 0, 0, a]);
            }
        }
    }
}

fn rating_color(r: Rating) -> Rgba {
    match r {
        Rating::Desired => GREEN,
        Rating::Adequate => YELLOW,
        Rating::NotAdequate => RED,
    }
}

/// Text scale for a frame of this size: 2 (10×14 px glyphs) from 1100×600, else 1.
fn scale_for(c: &Canvas) -> i64 {
    if c.width >= 1100 && c.height >= 600 {
        2
    } else {
        1
    }
}

/// Draws the HUD onto `c`.
pub fn draw(c: &mut Canvas, h: &HudFrame) {
    let s = scale_for(c);
    let line = 10 * s;
    let pad = 4 * s;
    let mut lines = vec![
        format!("T {:7.2} S", h.time_s),
        format!(
            "IAS {:5.1} KT  GS {:5.1} KT",
            h.airspeed_kt, h.ground_speed_kt
        ),
        format!(
            "RALT {:6.1} FT  VS {:+6.0} FPM",
            h.radar_altitude_ft, h.vertical_speed_fpm
        ),
        format!(
            "HDG {:05.1}  PITCH {:+5.1}  ROLL {:+5.1}",
            h.heading_deg.rem_euclid(360.0),
            h.pitch_deg,
            h.roll_deg
        ),
        format!("MR POWER {:6.0} KW", h.main_rotor_power_kw),
        format!(
            "NR {:5.1}%  TQ {:5.1}% {:5.1}%",
            h.rotor_speed_pct, h.engine_torque_pct[0], h.engine_torque_pct[1]
        ),
    ];
    if let Some(sas) = h.sas_pct {
        // Rounded first, so that a small negative offset reads +0.0, not -0.0.
        let [lon, lat, ped] = sas.map(|v| (v * 10.0).round() / 10.0 + 0.0);
        lines.push(format!("SAS LON {lon:+4.1} LAT {lat:+4.1} PED {ped:+4.1}%"));
    }
    let w = lines.iter().map(|l| text_width(l, s)).max().unwrap_or(0) + 2 * pad;
    let bottom = line * lines.len() as i64 + 2 * pad;
    shade(c, 0, 0, w, bottom);
    for (i, l) in lines.iter().enumerate() {
        draw_text(c, pad, pad + i as i64 * line, l, s, TEXT);
    }
    draw_controls(c, &h.controls_pct, s);
    let mut mte_bottom = 0;
    if let Some(m) = &h.mte {
        mte_bottom = draw_mte(c, m, s, (w, bottom));
    }
    let cw = i64::from(c.width);
    let mut y = bottom.max(mte_bottom) + pad;
    for a in &h.alerts {
        let tw = text_width(a, s);
        let x = (cw - tw) / 2;
        shade(c, x - pad, y - pad / 2, x + tw + pad, y + line);
        draw_text(c, x, y, a, s, RED);
        y += line + pad;
    }
    if !h.help.is_empty() {
        let tw = h.help.iter().map(|l| text_width(l, s)).max().unwrap_or(0);
        let th = line * h.help.len() as i64;
        let (x, y0) = ((cw - tw) / 2, (i64::from(c.height) - th) / 2);
        shade(
            c,
            x - 2 * pad,
            y0 - 2 * pad,
            x + tw + 2 * pad,
            y0 + th + 2 * pad,
        );
        for (i, l) in h.help.iter().enumerate() {
            draw_text(c, x, y0 + i as i64 * line, l, s, TEXT);
        }
    }
}

/// Control positions, bottom left: collective bar, cyclic box, pedal bar.
fn draw_controls(c: &mut Canvas, u: &[f64; 4], s: i64) {
    let size = 40 * s;
    let (x0, y1) = (4 * s, i64::from(c.height) - 4 * s);
    let y0 = y1 - size;
    shade(c, 0, y0 - 14 * s, x0 + size + 26 * s, i64::from(c.height));
    draw_text(c, x0, y0 - 11 * s, "COL CYC PED", s, TEXT);
    // Collective: vertical bar, 0 % at the bottom.
    let bx = x0;
    c.rect(bx, y0, bx + 6 * s, y1, TEXT);
    let fill = (u[0].clamp(0.0, 100.0) / 100.0 * size as f64) as i64;
    c.fill_rect(bx + 1, y1 - fill, bx + 6 * s - 1, y1 - 1, GREEN);
    // Cyclic: a box with a dot, forward up, right to the right.
    let cx0 = bx + 10 * s;
    c.rect(cx0, y0, cx0 + size, y1, TEXT);
    c.line(
        (cx0 + size / 2) as f64,
        y0 as f64,
        (cx0 + size / 2) as f64,
        y1 as f64,
        1.0,
        [120, 120, 120, 255],
    );
    c.line(
        cx0 as f64,
        (y0 + size / 2) as f64,
        (cx0 + size) as f64,
        (y0 + size / 2) as f64,
        1.0,
        [120, 120, 120, 255],
    );
    let dx = cx0 + (u[2].clamp(0.0, 100.0) / 100.0 * size as f64) as i64;
    let dy = y1 - (u[1].clamp(0.0, 100.0) / 100.0 * size as f64) as i64;
    c.fill_rect(dx - 2 * s, dy - 2 * s, dx + 2 * s, dy + 2 * s, GREEN);
    // Pedals: horizontal bar under nothing, to the right of the cyclic.
    let px0 = cx0 + size + 4 * s;
    let pw = 12 * s;
    c.rect(px0, y0, px0 + pw, y1, TEXT);
    let py = y1 - (u[3].clamp(0.0, 100.0) / 100.0 * size as f64) as i64;
    c.fill_rect(px0 + 1, py - s, px0 + pw - 1, py + s, GREEN);
}

/// MTE panel, top right: title, phase, timer and each criterion coloured by its status.
/// `left_panel`: the flight-data panel's right edge and bottom; a frame too narrow for both
/// side by side gets the MTE panel below it.
/// Returns the panel's bottom edge.
fn draw_mte(c: &mut Canvas, m: &MteStatus, s: i64, left_panel: (i64, i64)) -> i64 {
    let line = 10 * s;
    let pad = 4 * s;
    let mut rows: Vec<(String, Rgba)> = vec![
        (m.title.to_uppercase(), TEXT),
        (format!("PHASE {}", m.phase.to_uppercase()), TEXT),
    ];
    rows.push((
        match m.timer_s {
            Some(t) => format!("MTE TIMER {t:6.2} S"),
            None => "MTE TIMER  --.-- S".to_string(),
        },
        TEXT,
    ));
    for k in &m.criteria {
        let tag = match k.rating {
            Rating::Desired => "DES",
            Rating::Adequate => "ADQ",
            Rating::NotAdequate => "OUT",
        };
        rows.push((
            format!("{tag} {} {}", k.name.to_uppercase(), k.value),
            rating_color(k.rating),
        ));
    }
    let w = rows.iter().map(|r| text_width(&r.0, s)).max().unwrap_or(0) + 2 * pad;
    let x0 = (i64::from(c.width) - w).max(0);
    let y0 = if x0 < left_panel.0 { left_panel.1 } else { 0 };
    shade(
        c,
        x0,
        y0,
        i64::from(c.width),
        y0 + line * rows.len() as i64 + 2 * pad,
    );
    for (i, (text, col)) in rows.iter().enumerate() {
        draw_text(c, x0 + pad, y0 + pad + i as i64 * line, text, s, *col);
    }
    y0 + line * rows.len() as i64 + 2 * pad
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(rating: Option<Rating>) -> HudFrame {
        HudFrame {
            time_s: 12.5,
            airspeed_kt: 3.0,
            ground_speed_kt: 2.0,
            radar_altitude_ft: 45.0,
            vertical_speed_fpm: 500.0,
            heading_deg: 359.9,
            pitch_deg: 5.0,
            roll_deg: -2.0,
            main_rotor_power_kw: 1200.0,
            rotor_speed_pct: 100.0,
            engine_torque_pct: [60.0, 60.0],
            controls_pct: [60.0, 50.0, 50.0, 50.0],
            sas_pct: None,
            mte: rating.map(|rating| MteStatus {
                title: "Vertical remask".into(),
                phase: "unmask".into(),
                timer_s: Some(3.0),
                criteria: vec![CriterionStatus {
                    name: "heading".into(),
                    value: "+1.0 deg".into(),
                    rating,
                }],
            }),
            alerts: Vec::new(),
            help: Vec::new(),
        }
    }

    fn count(c: &Canvas, color: Rgba) -> usize {
        c.pixels.chunks(4).filter(|p| *p == color).count()
    }

    #[test]
    fn the_sas_line_shows_only_with_the_sas_engaged() {
        let mut p = crate::model::HelicopterParams::uh60a();
        let bare = crate::model::Helicopter::new(p.clone());
        let state = bare.on_ground([0.0, 0.0], 0.0, 0.0, &crate::model::PilotInputs::default());
        let off = frame(None).with_sas(&bare, &state);
        assert_eq!(off.sas_pct, None);
        p.sas.as_mut().expect("[sas]").enabled = true;
        let mut moved = state;
        moved.sas.0[crate::model::SAS_STATE_NAMES
            .iter()
            .position(|n| *n == "sas_roll_actuator_pct")
            .expect("name")] = 2.0;
        let on = frame(None).with_sas(&crate::model::Helicopter::new(p), &moved);
        let [lon, lat, ped] = on.sas_pct.expect("engaged");
        assert!(lon == 0.0 && ped == 0.0 && lat > 0.0, "{:?}", on.sas_pct);
        // One more line of text over the shaded panel.
        let (mut a, mut b) = (
            Canvas::new(640, 480, [90, 120, 160, 255]),
            Canvas::new(640, 480, [90, 120, 160, 255]),
        );
        draw(&mut a, &off);
        draw(&mut b, &on);
        assert!(count(&b, TEXT) > count(&a, TEXT) + 50);
    }

    #[test]
    fn criteria_are_coloured_by_their_rating() {
        for (rating, color) in [(Rating::Adequate, YELLOW), (Rating::NotAdequate, RED)] {
            let mut without = Canvas::new(640, 480, [90, 120, 160, 255]);
            draw(&mut without, &frame(None));
            let mut with = Canvas::new(640, 480, [90, 120, 160, 255]);
            draw(&mut with, &frame(Some(rating)));
            assert_eq!(count(&without, color), 0);
            assert!(
                count(&with, color) > 50,
                "{rating:?} text drawn in its colour"
            );
        }
    }

    #[test]
    fn on_a_transparent_canvas_panels_are_translucent_and_the_rest_stays_clear() {
        let mut c = Canvas::new(640, 480, [0, 0, 0, 0]);
        let mut f = frame(None);
        f.alerts.push("HARD LANDING 4.2 M/S".into());
        draw(&mut c, &f);
        let at = |x: usize, y: usize| &c.pixels[(y * 640 + x) * 4..(y * 640 + x) * 4 + 4];
        assert_eq!(at(320, 240), [0, 0, 0, 0], "middle untouched");
        assert_eq!(at(1, 1)[3], PANEL_ALPHA, "panel corner translucent");
        assert!(count(&c, RED) > 50, "the alert is drawn in red");
    }

    #[test]
    fn the_hud_leaves_the_middle_of_the_frame_alone_and_survives_tiny_frames() {
        let bg = [90, 120, 160, 255];
        let mut c = Canvas::new(640, 480, bg);
        draw(&mut c, &frame(Some(Rating::Desired)));
        let w = c.width as usize;
        for y in 150..330 {
            for x in 200..440 {
                let i = (y * w + x) * 4;
                assert_eq!(c.pixels[i..i + 4], bg, "pixel ({x}, {y})");
            }
        }
        assert_ne!(count(&c, TEXT), 0);
        for (w, h) in [(1, 1), (16, 9), (64, 48)] {
            let mut small = Canvas::new(w, h, bg);
            draw(&mut small, &frame(Some(Rating::NotAdequate)));
            assert_eq!(small.pixels.len(), (w * h * 4) as usize);
        }
    }
}

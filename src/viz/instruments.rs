//! The cockpit's instrument panel (pure CPU): six round gauges drawn each frame on an RGBA
//! [`Canvas`] atlas that the renderer maps onto the panel's faces in the cockpit view.
//!
//! Layout (the "basic T", as in the UH-60A pilot's panel): top row airspeed, attitude, radar
//! altitude; bottom row rotor speed and engine torque, heading, vertical speed. Scales: airspeed
//! 0–200 kt; radar altitude 0–1,500 ft on the UH-60's expanded-low-end dial (0–100 ft over the
//! first half turn); vertical speed ±2,000 ft/min; NR 80–120 % with the 95–101 % band; torque
//! 0–120 % per engine.

use crate::viz::plot::font::{draw_text, text_width};
use crate::viz::plot::{Canvas, Rgba};

/// What the instruments read (display units).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InstrumentReadings {
    /// Pitch (deg, nose up +).
    pub pitch_deg: f64,
    /// Roll (deg, right wing down +).
    pub roll_deg: f64,
    /// Heading (deg).
    pub heading_deg: f64,
    /// Airspeed (kt).
    pub airspeed_kt: f64,
    /// Radar (wheel) altitude (ft).
    pub radar_altitude_ft: f64,
    /// Vertical speed (ft/min, + up).
    pub vertical_speed_fpm: f64,
    /// Rotor speed NR (%).
    pub rotor_speed_pct: f64,
    /// Engine torque (%), engines 1 and 2.
    pub engine_torque_pct: [f64; 2],
}

impl InstrumentReadings {
    /// The readings of a HUD frame's flight data.
    pub fn from_hud(h: &crate::viz::hud::HudFrame) -> Self {
        Self {
            pitch_deg: h.pitch_deg,
            roll_deg: h.roll_deg,
            heading_deg: h.heading_deg,
            airspeed_kt: h.airspeed_kt,
            radar_altitude_ft: h.radar_altitude_ft,
            vertical_speed_fpm: h.vertical_speed_fpm,
            rotor_speed_pct: h.rotor_speed_pct,
            engine_torque_pct: h.engine_torque_pct,
        }
    }
}

/// Side of one gauge's square cell in the atlas (px).
pub const CELL: u32 = 256;
/// Gauges per row and rows.
pub const GRID: (u32, u32) = (3, 2);

const FACE: Rgba = [18, 19, 21, 255];
const BEZEL: Rgba = [70, 72, 74, 255];
const MARK: Rgba = [235, 235, 230, 255];
const NEEDLE: Rgba = [250, 250, 250, 255];
/// Attitude indicator sky and ground.
pub const ADI_SKY: Rgba = [40, 120, 205, 255];
/// Attitude indicator ground.
pub const ADI_GROUND: Rgba = [125, 80, 35, 255];
const SYMBOL: Rgba = [255, 190, 0, 255];
const GREEN: Rgba = [40, 190, 70, 255];
const RED: Rgba = [225, 40, 40, 255];
const YELLOW: Rgba = [240, 200, 30, 255];

/// Dial radius (px) of a gauge in its cell.
const R: f64 = 118.0;
/// Attitude indicator: pixels per degree of pitch.
const PX_PER_DEG: f64 = 3.2;

/// Which part of a gauge to draw: what never changes (faces, scales, labels), or what the
/// readings move (needles, the attitude indicator, the heading card, readouts, torque bars).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Part {
    Fixed,
    Moving,
}

fn draw(c: &mut Canvas, r: &InstrumentReadings, part: Part) {
    airspeed(c, cell_centre(0, 0), r.airspeed_kt, part);
    attitude(c, cell_centre(1, 0), r.pitch_deg, r.roll_deg, part);
    radar_altitude(c, cell_centre(2, 0), r.radar_altitude_ft, part);
    rotor_torque(
        c,
        cell_centre(0, 1),
        r.rotor_speed_pct,
        r.engine_torque_pct,
        part,
    );
    heading(c, cell_centre(1, 1), r.heading_deg, part);
    vertical_speed(c, cell_centre(2, 1), r.vertical_speed_fpm, part);
}

/// Draws panel frames, keeping the fixed parts from its construction: a frame copies them (a
/// 1.5 MB copy) and draws only the moving parts, about a quarter of the whole panel's work.
/// The gauges never overlap, so a frame has exactly the pixels of [`draw_panel`].
#[derive(Debug, Clone)]
pub struct PanelPainter {
    fixed: Canvas,
    frame: Canvas,
}

impl Default for PanelPainter {
    fn default() -> Self {
        Self::new()
    }
}

impl PanelPainter {
    /// A painter with the fixed parts drawn.
    pub fn new() -> Self {
        let mut fixed = Canvas::new(CELL * GRID.0, CELL * GRID.1, [0, 0, 0, 255]);
        draw(&mut fixed, &InstrumentReadings::default(), Part::Fixed);
        Self {
            frame: fixed.clone(),
            fixed,
        }
    }

    /// The panel for `r`.
    pub fn paint(&mut self, r: &InstrumentReadings) -> &Canvas {
        self.frame.pixels.copy_from_slice(&self.fixed.pixels);
        draw(&mut self.frame, r, Part::Moving);
        &self.frame
    }
}

/// The panel atlas for `r`: [`GRID`] cells of [`CELL`] px.
pub fn draw_panel(r: &InstrumentReadings) -> Canvas {
    PanelPainter::new().paint(r).clone()
}

/// Centre (px) of cell (column, row).
pub fn cell_centre(col: u32, row: u32) -> (f64, f64) {
    (
        f64::from(col * CELL + CELL / 2),
        f64::from(row * CELL + CELL / 2),
    )
}

/// Fills the pixels of the disc around `c` (radius `r`) with `f(dx, dy)` (y down).
fn disc(canvas: &mut Canvas, c: (f64, f64), r: f64, mut f: impl FnMut(f64, f64) -> Option<Rgba>) {
    let (x0, x1) = ((c.0 - r).floor() as i64, (c.0 + r).ceil() as i64);
    let (y0, y1) = ((c.1 - r).floor() as i64, (c.1 + r).ceil() as i64);
    for y in y0..=y1 {
        for x in x0..=x1 {
            let (dx, dy) = (x as f64 + 0.5 - c.0, y as f64 + 0.5 - c.1);
            if dx * dx + dy * dy <= r * r
                && let Some(col) = f(dx, dy)
            {
                canvas.set(x, y, col);
            }
        }
    }
}

/// A face with its bezel ring.
fn face(c: &mut Canvas, centre: (f64, f64)) {
    disc(c, centre, R + 8.0, |_, _| Some(BEZEL));
    disc(c, centre, R, |_, _| Some(FACE));
}

/// Point at `radius` and dial angle `a` (rad, clockwise from 12 o'clock).
fn at(centre: (f64, f64), radius: f64, a: f64) -> (f64, f64) {
    (centre.0 + radius * a.sin(), centre.1 - radius * a.cos())
}

/// A radial tick from `r0` to `r1` at dial angle `a`.
fn tick(c: &mut Canvas, centre: (f64, f64), a: f64, r0: f64, r1: f64, w: f64, col: Rgba) {
    let (p, q) = (at(centre, r0, a), at(centre, r1, a));
    c.line(p.0, p.1, q.0, q.1, w, col);
}

/// A needle from the centre to `len` at dial angle `a`, with a hub.
fn needle(c: &mut Canvas, centre: (f64, f64), a: f64, len: f64, col: Rgba) {
    tick(c, centre, a, -14.0, len, 5.0, col);
    disc(c, centre, 9.0, |_, _| Some(BEZEL));
}

/// Text centred at `p`.
fn label(c: &mut Canvas, p: (f64, f64), s: &str, scale: i64, col: Rgba) {
    let w = text_width(s, scale);
    draw_text(
        c,
        p.0.round() as i64 - w / 2,
        p.1.round() as i64 - 6 * scale,
        s,
        scale,
        col,
    );
}

/// An arc of ticks (a band) from dial angle `a0` to `a1` between radii.
fn arc(c: &mut Canvas, centre: (f64, f64), (a0, a1): (f64, f64), (r0, r1): (f64, f64), col: Rgba) {
    let n = (((a1 - a0).abs() * r1) / 1.5).ceil().max(1.0) as usize;
    for i in 0..=n {
        let a = a0 + (a1 - a0) * i as f64 / n as f64;
        tick(c, centre, a, r0, r1, 2.0, col);
    }
}

/// The moving part of a one-needle gauge: the value in digits `dy` below the centre (never
/// negative) and the needle at `angle`.
fn readout(c: &mut Canvas, o: (f64, f64), dy: f64, value: f64, angle: f64) {
    label(
        c,
        (o.0, o.1 + dy),
        &format!("{:.0}", value.max(0.0)),
        2,
        YELLOW,
    );
    needle(c, o, angle, R - 14.0, NEEDLE);
}

/// Airspeed: 0–200 kt clockwise over 320° from 12 o'clock.
pub fn airspeed_angle(kt: f64) -> f64 {
    (kt.clamp(0.0, 200.0) / 200.0 * 320.0).to_radians()
}

fn airspeed(c: &mut Canvas, o: (f64, f64), kt: f64, part: Part) {
    if part == Part::Moving {
        return readout(c, o, 58.0, kt, airspeed_angle(kt));
    }
    face(c, o);
    for k in (0..=200).step_by(10) {
        let major = k % 20 == 0;
        let a = airspeed_angle(f64::from(k));
        tick(
            c,
            o,
            a,
            if major { R - 18.0 } else { R - 10.0 },
            R - 2.0,
            2.0,
            MARK,
        );
        if major && k % 40 == 0 {
            label(c, at(o, R - 36.0, a), &k.to_string(), 2, MARK);
        }
    }
    label(c, (o.0, o.1 + 36.0), "KNOTS", 1, MARK);
}

/// The attitude indicator: horizon rolled and shifted by pitch, a ladder every 5°, the bank
/// scale and the fixed aircraft symbol.
fn attitude(c: &mut Canvas, o: (f64, f64), pitch_deg: f64, roll_deg: f64, part: Part) {
    if part == Part::Fixed {
        disc(c, o, R + 8.0, |_, _| Some(BEZEL));
        return;
    }
    let (s, co) = roll_deg.to_radians().sin_cos();
    let shift = pitch_deg.clamp(-60.0, 60.0) * PX_PER_DEG;
    disc(c, o, R, |dx, dy| {
        // World-aligned coordinates of the pixel (b up): the display turns the world by the
        // bank, so a right bank lifts the horizon's right end.
        let up = -dy;
        let a = dx * co + up * s;
        let b = -dx * s + up * co + shift;
        let ladder = (5..=30).step_by(5).any(|p| {
            let d = f64::from(p) * PX_PER_DEG;
            let half = if p % 10 == 0 { 26.0 } else { 14.0 };
            a.abs() < half && ((b - d).abs() < 1.0 || (b + d).abs() < 1.0)
        });
        Some(if b.abs() < 1.2 || ladder {
            MARK
        } else if b > 0.0 {
            ADI_SKY
        } else {
            ADI_GROUND
        })
    });
    // Bank scale (fixed) and the bank pointer (turns with the horizon).
    for d in [
        -60.0f64, -45.0, -30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0, 45.0, 60.0,
    ] {
        let long = d.abs() == 30.0 || d.abs() == 60.0 || d == 0.0;
        tick(
            c,
            o,
            d.to_radians(),
            if long { R - 16.0 } else { R - 9.0 },
            R,
            2.0,
            MARK,
        );
    }
    let a = -roll_deg.to_radians();
    let (tip, l, r) = (
        at(o, R - 20.0, a),
        at(o, R - 32.0, a - 0.07),
        at(o, R - 32.0, a + 0.07),
    );
    c.line(tip.0, tip.1, l.0, l.1, 3.0, SYMBOL);
    c.line(tip.0, tip.1, r.0, r.1, 3.0, SYMBOL);
    c.line(l.0, l.1, r.0, r.1, 3.0, SYMBOL);
    // The aircraft symbol: wings and a centre dot.
    c.fill_rect(
        o.0 as i64 - 60,
        o.1 as i64 - 2,
        o.0 as i64 - 20,
        o.1 as i64 + 2,
        SYMBOL,
    );
    c.fill_rect(
        o.0 as i64 + 20,
        o.1 as i64 - 2,
        o.0 as i64 + 60,
        o.1 as i64 + 2,
        SYMBOL,
    );
    c.fill_rect(
        o.0 as i64 - 23,
        o.1 as i64 - 2,
        o.0 as i64 - 19,
        o.1 as i64 + 10,
        SYMBOL,
    );
    c.fill_rect(
        o.0 as i64 + 19,
        o.1 as i64 - 2,
        o.0 as i64 + 23,
        o.1 as i64 + 10,
        SYMBOL,
    );
    disc(c, o, 4.0, |_, _| Some(SYMBOL));
}

/// Radar altitude dial angle: 0–100 ft over 180°, 100–500 ft over 90°, 500–1,500 ft over 60°.
pub fn radar_altitude_angle(ft: f64) -> f64 {
    let ft = ft.clamp(0.0, 1500.0);
    let deg = if ft <= 100.0 {
        ft / 100.0 * 180.0
    } else if ft <= 500.0 {
        180.0 + (ft - 100.0) / 400.0 * 90.0
    } else {
        270.0 + (ft - 500.0) / 1000.0 * 60.0
    };
    deg.to_radians()
}

fn radar_altitude(c: &mut Canvas, o: (f64, f64), ft: f64, part: Part) {
    if part == Part::Moving {
        return readout(c, o, 40.0, ft, radar_altitude_angle(ft));
    }
    face(c, o);
    for k in (0..=100).step_by(10) {
        let a = radar_altitude_angle(f64::from(k));
        tick(
            c,
            o,
            a,
            if k % 20 == 0 { R - 18.0 } else { R - 10.0 },
            R - 2.0,
            2.0,
            MARK,
        );
        if k % 20 == 0 && k < 100 {
            label(c, at(o, R - 36.0, a), &k.to_string(), 2, MARK);
        }
    }
    // Hundreds of feet beyond 100 ft; thousands as "1K", "1.5K".
    let coarse = [(100, "1"), (200, "2"), (300, "3"), (400, "4"), (500, "5")];
    for (k, s) in coarse.into_iter().chain([(1000, "1K"), (1500, "1.5K")]) {
        let a = radar_altitude_angle(f64::from(k));
        tick(c, o, a, R - 16.0, R - 2.0, 2.0, MARK);
        label(c, at(o, R - 34.0, a), s, 1, MARK);
    }
    label(c, (o.0, o.1 - 44.0), "RAD ALT FT", 1, MARK);
}

/// Vertical speed dial angle: 0 at 9 o'clock, ±2,000 ft/min at ±160° (climb clockwise).
pub fn vertical_speed_angle(fpm: f64) -> f64 {
    (-90.0 + fpm.clamp(-2000.0, 2000.0) / 2000.0 * 160.0).to_radians()
}

fn vertical_speed(c: &mut Canvas, o: (f64, f64), fpm: f64, part: Part) {
    if part == Part::Moving {
        needle(c, o, vertical_speed_angle(fpm), R - 14.0, NEEDLE);
        return;
    }
    face(c, o);
    for k in -20i32..=20 {
        let a = vertical_speed_angle(f64::from(k) * 100.0);
        let major = k % 5 == 0;
        tick(
            c,
            o,
            a,
            if major { R - 18.0 } else { R - 9.0 },
            R - 2.0,
            2.0,
            MARK,
        );
        if k % 10 == 0 {
            label(c, at(o, R - 36.0, a), &(k.abs() / 10).to_string(), 1, MARK);
        }
    }
    for (k, s) in [(5, ".5"), (-5, ".5"), (15, "1.5"), (-15, "1.5")] {
        label(
            c,
            at(o, R - 36.0, vertical_speed_angle(f64::from(k) * 100.0)),
            s,
            1,
            MARK,
        );
    }
    label(c, (o.0 + 18.0, o.1 - 26.0), "UP", 1, MARK);
    label(c, (o.0 + 18.0, o.1 + 26.0), "DOWN", 1, MARK);
    label(c, (o.0 + 28.0, o.1 + 50.0), "1000 FT/MIN", 1, MARK);
}

fn heading(c: &mut Canvas, o: (f64, f64), hdg: f64, part: Part) {
    if part == Part::Fixed {
        face(c, o);
        return;
    }
    // The card turns: the heading is under the lubber line at the top.
    for k in (0..360).step_by(5) {
        let a = (f64::from(k) - hdg).to_radians();
        let major = k % 10 == 0;
        tick(
            c,
            o,
            a,
            if major { R - 16.0 } else { R - 9.0 },
            R - 2.0,
            2.0,
            MARK,
        );
        if k % 30 == 0 {
            let s = match k {
                0 => "N".to_string(),
                90 => "E".to_string(),
                180 => "S".to_string(),
                270 => "W".to_string(),
                _ => (k / 10).to_string(),
            };
            label(c, at(o, R - 34.0, a), &s, 2, MARK);
        }
    }
    // Lubber line and the aircraft.
    let (t0, t1) = (at(o, R + 6.0, 0.0), at(o, R - 20.0, 0.0));
    c.line(t0.0, t0.1, t1.0, t1.1, 4.0, SYMBOL);
    c.line(o.0, o.1 - 30.0, o.0, o.1 + 30.0, 4.0, SYMBOL);
    c.line(o.0 - 24.0, o.1 - 6.0, o.0 + 24.0, o.1 - 6.0, 4.0, SYMBOL);
    c.line(o.0 - 10.0, o.1 + 26.0, o.0 + 10.0, o.1 + 26.0, 4.0, SYMBOL);
    label(
        c,
        (o.0, o.1 + 52.0),
        &format!("{:03.0}", hdg.rem_euclid(360.0).round() % 360.0),
        2,
        YELLOW,
    );
}

/// Rotor speed dial angle: NR 80–120 % over −120°…+120°.
pub fn rotor_speed_angle(pct: f64) -> f64 {
    ((pct.clamp(80.0, 120.0) - 100.0) / 20.0 * 120.0).to_radians()
}

fn rotor_torque(c: &mut Canvas, o: (f64, f64), nr: f64, tq: [f64; 2], part: Part) {
    let (h, w) = (80.0, 16.0);
    let base = o.1 + 70.0;
    if part == Part::Fixed {
        rotor_torque_fixed(c, o, base);
        return;
    }
    label(c, (o.0 + 42.0, o.1 - 44.0), &format!("{nr:.0}"), 2, YELLOW);
    // Engine torque: two bars, 0–120 %, the 100 % line red.
    for (i, q) in tq.iter().enumerate() {
        let x = o.0 - 34.0 + 52.0 * i as f64;
        c.rect(
            x as i64,
            (base - h) as i64,
            (x + w) as i64,
            base as i64,
            MARK,
        );
        let top = base - h * (q.clamp(0.0, 120.0) / 120.0);
        let col = if *q > 100.0 { RED } else { GREEN };
        c.fill_rect(
            x as i64 + 2,
            top as i64,
            (x + w) as i64 - 2,
            base as i64 - 2,
            col,
        );
        let y100 = base - h * 100.0 / 120.0;
        c.line(x - 4.0, y100, x + w + 4.0, y100, 2.0, RED);
        label(c, (x + w / 2.0, base + 14.0), &format!("{q:.0}"), 1, MARK);
    }
    needle(c, o, rotor_speed_angle(nr), R - 14.0, NEEDLE);
    disc(c, o, 9.0, |_, _| Some(BEZEL));
}

/// The rotor-speed dial's bands, scale and labels.
fn rotor_torque_fixed(c: &mut Canvas, o: (f64, f64), base: f64) {
    face(c, o);
    // Rotor speed on the dial: the normal band green, beyond 107 % red.
    arc(
        c,
        o,
        (rotor_speed_angle(95.0), rotor_speed_angle(101.0)),
        (R - 12.0, R - 3.0),
        GREEN,
    );
    arc(
        c,
        o,
        (rotor_speed_angle(107.0), rotor_speed_angle(120.0)),
        (R - 12.0, R - 3.0),
        RED,
    );
    for k in (80..=120).step_by(5) {
        let a = rotor_speed_angle(f64::from(k));
        tick(c, o, a, R - 20.0, R - 2.0, 2.0, MARK);
        if k % 10 == 0 {
            label(c, at(o, R - 36.0, a), &k.to_string(), 1, MARK);
        }
    }
    // Beside the needle's 100 % position, so the needle never covers them.
    label(c, (o.0 - 40.0, o.1 - 46.0), "NR %", 1, MARK);
    label(c, (o.0, base + 28.0), "TQ %", 1, MARK);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell_count(c: &Canvas, col: u32, row: u32, f: impl Fn(&[u8]) -> bool) -> usize {
        let mut n = 0;
        for y in row * CELL..(row + 1) * CELL {
            for x in col * CELL..(col + 1) * CELL {
                let i = ((y * c.width + x) * 4) as usize;
                if f(&c.pixels[i..i + 4]) {
                    n += 1;
                }
            }
        }
        n
    }

    #[test]
    fn the_attitude_indicator_shows_pitch_and_bank() {
        let sky = |r: &InstrumentReadings| cell_count(&draw_panel(r), 1, 0, |p| p == ADI_SKY);
        let level = InstrumentReadings::default();
        let up = InstrumentReadings {
            pitch_deg: 10.0,
            ..level
        };
        let down = InstrumentReadings {
            pitch_deg: -10.0,
            ..level
        };
        // Nose up: the horizon drops, more sky (10° × 3.2 px across a 236 px disc).
        assert!(sky(&up) > sky(&level) + 4_000 && sky(&level) > sky(&down) + 4_000);
        // Right bank: the horizon's right end rises, the right half shows less sky.
        let bank = draw_panel(&InstrumentReadings {
            roll_deg: 30.0,
            ..level
        });
        let (o, _) = cell_centre(1, 0);
        let half = |right: bool| {
            let mut n = 0;
            for y in 0..CELL {
                for x in (CELL)..(2 * CELL) {
                    let i = ((y * bank.width + x) * 4) as usize;
                    if (f64::from(x) > o) == right && bank.pixels[i..i + 4] == ADI_SKY {
                        n += 1;
                    }
                }
            }
            n
        };
        assert!(
            half(false) > half(true) + 2_000,
            "{} {}",
            half(false),
            half(true)
        );
    }

    /// The angle (from 12 o'clock, clockwise) of the centroid of the needle's white pixels in
    /// dial (`col`, `row`), between 30 px from the centre and 20 px inside the rim (clear of
    /// the hub and the scale's white marks); NaN when there are none.
    fn needle_angle(r: &InstrumentReadings, col: u32, row: u32) -> f64 {
        let c = draw_panel(r);
        let o = cell_centre(col, row);
        let (mut sx, mut sy, mut n) = (0.0, 0.0, 0);
        for y in row * CELL..(row + 1) * CELL {
            for x in col * CELL..(col + 1) * CELL {
                let i = ((y * c.width + x) * 4) as usize;
                let (dx, dy) = (f64::from(x) + 0.5 - o.0, f64::from(y) + 0.5 - o.1);
                let d = dx.hypot(dy);
                if c.pixels[i..i + 4] == NEEDLE && (30.0..R - 20.0).contains(&d) {
                    sx += dx;
                    sy += dy;
                    n += 1;
                }
            }
        }
        if n == 0 { f64::NAN } else { sx.atan2(-sy) }
    }

    #[test]
    fn the_needles_point_where_the_scales_say() {
        let angle = needle_angle;
        let r = InstrumentReadings {
            airspeed_kt: 60.0,
            radar_altitude_ft: 50.0,
            vertical_speed_fpm: 1000.0,
            rotor_speed_pct: 100.0,
            ..Default::default()
        };
        let close = |got: f64, want: f64| {
            let d = (got - want + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            d.abs() < 3f64.to_radians()
        };
        assert!(close(angle(&r, 0, 0), airspeed_angle(60.0)));
        assert!(close(angle(&r, 2, 0), radar_altitude_angle(50.0)));
        assert!(close(angle(&r, 2, 1), vertical_speed_angle(1000.0)));
        assert!(close(angle(&r, 0, 1), rotor_speed_angle(100.0)));
    }

    #[test]
    fn readings_off_the_scales_and_nan_stay_on_the_dial() {
        let r = InstrumentReadings {
            pitch_deg: f64::NAN,
            roll_deg: 1e9,
            heading_deg: -720.0,
            airspeed_kt: 1e6,
            radar_altitude_ft: -5.0,
            vertical_speed_fpm: f64::INFINITY,
            rotor_speed_pct: f64::NAN,
            engine_torque_pct: [500.0, -3.0],
        };
        let c = draw_panel(&r);
        assert_eq!(c.pixels.len(), (CELL * GRID.0 * CELL * GRID.1 * 4) as usize);
        // A reading beyond its scale pins the needle at the scale's end (it did not check
        // where the needles went, only that nothing panicked).
        let close = |got: f64, want: f64| {
            let d = (got - want + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            d.abs() < 3f64.to_radians()
        };
        let a = needle_angle(&r, 0, 0);
        assert!(close(a, airspeed_angle(200.0)), "airspeed needle at {a}");
        let a = needle_angle(&r, 2, 0);
        assert!(
            close(a, radar_altitude_angle(0.0)),
            "radar altitude needle at {a}"
        );
        let a = needle_angle(&r, 2, 1);
        assert!(close(a, vertical_speed_angle(2000.0)), "VSI needle at {a}");
    }
}

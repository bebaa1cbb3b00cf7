//! Text on the RGBA [`Canvas`] in the embedded DejaVu Sans (the figures' font), through
//! `ab_glyph`: antialiased, with kerning, any character the subset holds (Latin-1, Greek,
//! arrows, maths; others draw as the font's missing-glyph box).

use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};

use super::{Canvas, Rgba};

/// Pixel height of the font at scale 1 (capitals about 8 px; a line of text every 10 px).
const PX_PER_SCALE: f32 = 11.0;
/// Coverage at or above which a pixel takes the text colour exactly (crisp stems; the HUD's
/// colour-coded text stays its colour).
const SOLID_COVERAGE: f32 = 0.7;

fn font() -> Option<&'static FontRef<'static>> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(crate::viz::figure::FONT).ok())
        .as_ref()
}

fn scale(s: i64) -> PxScale {
    PxScale::from(PX_PER_SCALE * s.max(1) as f32)
}

/// Width in pixels of `text` at `scale` (advances and kerning).
pub fn text_width(text: &str, scale_factor: i64) -> i64 {
    let Some(f) = font() else { return 0 };
    let sf = f.as_scaled(scale(scale_factor));
    let mut w = 0.0f32;
    let mut prev = None;
    for ch in text.chars() {
        let id = sf.glyph_id(ch);
        if let Some(p) = prev {
            w += sf.kern(p, id);
        }
        w += sf.h_advance(id);
        prev = Some(id);
    }
    w.ceil() as i64
}

/// Draws `text` with its top-left corner at (x, y), `scale` × 11 px high, blending its
/// coverage over the canvas (alpha included, for the transparent window overlay).
pub fn draw_text(canvas: &mut Canvas, x: i64, y: i64, text: &str, scale_factor: i64, color: Rgba) {
    let Some(f) = font() else { return };
    let sf = f.as_scaled(scale(scale_factor));
    let baseline = y as f32 + sf.ascent();
    let mut pen = x as f32;
    let mut prev = None;
    for ch in text.chars() {
        let id = sf.glyph_id(ch);
        if let Some(p) = prev {
            pen += sf.kern(p, id);
        }
        let glyph = id.with_scale_and_position(sf.scale(), ab_glyph::point(pen, baseline));
        pen += sf.h_advance(id);
        prev = Some(id);
        let Some(outline) = f.outline_glyph(glyph) else {
            continue;
        };
        let b = outline.px_bounds();
        outline.draw(|gx, gy, cov| {
            let (px, py) = (b.min.x as i64 + gx as i64, b.min.y as i64 + gy as i64);
            blend(canvas, px, py, color, cov);
        });
    }
}

/// Lays `color` over one pixel with `coverage` (0–1).
fn blend(c: &mut Canvas, x: i64, y: i64, color: Rgba, coverage: f32) {
    if x < 0 || y < 0 || x >= i64::from(c.width) || y >= i64::from(c.height) || coverage <= 0.0 {
        return;
    }
    let i = ((y as u32 * c.width + x as u32) * 4) as usize;
    if coverage >= SOLID_COVERAGE {
        c.pixels[i..i + 4].copy_from_slice(&color);
        return;
    }
    let a = coverage * f32::from(color[3]) / 255.0;
    let dst_a = f32::from(c.pixels[i + 3]) / 255.0;
    let out_a = a + dst_a * (1.0 - a);
    for (k, &channel) in color.iter().take(3).enumerate() {
        let src = f32::from(channel) * a;
        let dst = f32::from(c.pixels[i + k]) * dst_a * (1.0 - a);
        c.pixels[i + k] = if out_a > 0.0 {
            ((src + dst) / out_a).round().clamp(0.0, 255.0) as u8
        } else {
            0
        };
    }
    c.pixels[i + 3] = (out_a * 255.0).round().clamp(0.0, 255.0) as u8;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_font_parses_and_draws_lower_case_and_greek() {
        assert!(font().is_some());
        let mut c = Canvas::new(200, 30, [255, 255, 255, 255]);
        draw_text(&mut c, 2, 2, "rotor speed ω 100 %", 1, [0, 0, 0, 255]);
        let dark = c.pixels.chunks(4).filter(|p| p[0] < 100).count();
        assert!(dark > 60, "{dark} dark pixels");
        assert!(text_width("ab", 1) > 0 && text_width("abab", 2) > 3 * text_width("ab", 1));
        // Nothing drawn off the canvas, no panic.
        draw_text(&mut c, 190, 25, "far off the edge", 3, [0, 0, 0, 255]);
        draw_text(&mut c, -500, -500, "far off the edge", 1, [0, 0, 0, 255]);
    }
}

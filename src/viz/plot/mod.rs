//! The RGBA [`Canvas`] the heads-up display is drawn on (lines, rectangles and text in the
//! embedded font, [`font`]), composited translucently over frames and the window. Report
//! figures are drawn with `plotters` instead ([`crate::viz::figure`]).

pub mod font;

/// An RGBA colour.
pub type Rgba = [u8; 4];

/// An RGBA image, row-major, origin top-left.
#[derive(Debug, Clone, PartialEq)]
pub struct Canvas {
    /// Width (px).
    pub width: u32,
    /// Height (px).
    pub height: u32,
    /// Pixels, 4 bytes each.
    pub pixels: Vec<u8>,
}

impl Canvas {
    /// A canvas filled with `bg`.
    pub fn new(width: u32, height: u32, bg: Rgba) -> Self {
        let pixels = bg
            .iter()
            .copied()
            .cycle()
            .take((width * height * 4) as usize)
            .collect();
        Self {
            width,
            height,
            pixels,
        }
    }

    /// Sets one pixel (ignored outside).
    pub fn set(&mut self, x: i64, y: i64, c: Rgba) {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 {
            return;
        }
        let i = ((y as u32 * self.width + x as u32) * 4) as usize;
        self.pixels[i..i + 4].copy_from_slice(&c);
    }

    /// Fills a rectangle.
    pub fn fill_rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, c: Rgba) {
        for y in y0.min(y1)..=y0.max(y1) {
            for x in x0.min(x1)..=x0.max(x1) {
                self.set(x, y, c);
            }
        }
    }

    /// Outlines a rectangle.
    pub fn rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, c: Rgba) {
        self.line(x0 as f64, y0 as f64, x1 as f64, y0 as f64, 1.0, c);
        self.line(x1 as f64, y0 as f64, x1 as f64, y1 as f64, 1.0, c);
        self.line(x1 as f64, y1 as f64, x0 as f64, y1 as f64, 1.0, c);
        self.line(x0 as f64, y1 as f64, x0 as f64, y0 as f64, 1.0, c);
    }

    /// A line of `width` px (square brush), sampled every half pixel.
    pub fn line(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, width: f64, c: Rgba) {
        if ![x0, y0, x1, y1].iter().all(|v| v.is_finite()) {
            return;
        }
        let n = ((x1 - x0).abs().max((y1 - y0).abs()) * 2.0).ceil().max(1.0) as usize;
        let r = ((width - 1.0) / 2.0).max(0.0).round() as i64;
        for i in 0..=n {
            let t = i as f64 / n as f64;
            let (x, y) = (
                (x0 + t * (x1 - x0)).round() as i64,
                (y0 + t * (y1 - y0)).round() as i64,
            );
            self.fill_rect(x - r, y - r, x + r, y + r, c);
        }
    }
}

//! A small pure-CPU raster plotting kit (no fonts from the system, no GPU): an RGBA
//! [`Canvas`] with lines, rectangles and markers, a built-in bitmap font ([`font`]) and
//! [`Axes`] mapping data to pixels with linear or log axes. Reused for reports (Bode plots,
//! boundary charts) and later for MTE plots and the HUD.

pub mod font;

/// An RGBA colour.
pub type Rgba = [u8; 4];

/// Common colours.
pub mod colors {
    use super::Rgba;
    /// White.
    pub const WHITE: Rgba = [255, 255, 255, 255];
    /// Black.
    pub const BLACK: Rgba = [0, 0, 0, 255];
    /// Light grey (grid).
    pub const GRID: Rgba = [220, 220, 220, 255];
    /// Blue (estimates).
    pub const BLUE: Rgba = [31, 90, 180, 255];
    /// Red (markers).
    pub const RED: Rgba = [200, 40, 40, 255];
    /// Green (reference curves).
    pub const GREEN: Rgba = [30, 150, 60, 255];
    /// Orange.
    pub const ORANGE: Rgba = [230, 140, 20, 255];
}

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

    /// A marker: a filled square of half-size `r` with a black outline.
    pub fn marker(&mut self, x: f64, y: f64, r: i64, c: Rgba) {
        let (x, y) = (x.round() as i64, y.round() as i64);
        self.fill_rect(x - r, y - r, x + r, y + r, c);
        self.rect(x - r, y - r, x + r, y + r, colors::BLACK);
    }

    /// Encodes the canvas as PNG bytes.
    pub fn to_png(&self) -> Result<Vec<u8>, image::ImageError> {
        let mut out = Vec::new();
        image::write_buffer_with_format(
            &mut std::io::Cursor::new(&mut out),
            &self.pixels,
            self.width,
            self.height,
            image::ExtendedColorType::Rgba8,
            image::ImageFormat::Png,
        )?;
        Ok(out)
    }
}

/// Data-to-pixel mapping of one plot panel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axes {
    /// Panel rectangle in pixels: left, top, right, bottom.
    pub rect: [f64; 4],
    /// x range.
    pub x: (f64, f64),
    /// y range.
    pub y: (f64, f64),
    /// Logarithmic x.
    pub log_x: bool,
}

impl Axes {
    /// Pixel x of data x.
    pub fn px(&self, x: f64) -> f64 {
        let f = if self.log_x {
            (x.ln() - self.x.0.ln()) / (self.x.1.ln() - self.x.0.ln())
        } else {
            (x - self.x.0) / (self.x.1 - self.x.0)
        };
        self.rect[0] + f * (self.rect[2] - self.rect[0])
    }
    /// Pixel y of data y.
    pub fn py(&self, y: f64) -> f64 {
        self.rect[3] - (y - self.y.0) / (self.y.1 - self.y.0) * (self.rect[3] - self.rect[1])
    }

    /// Frame, grid and tick labels (decades on a log axis, `y_step` on y), with a title.
    pub fn draw_frame(&self, c: &mut Canvas, y_step: f64, title: &str) {
        let [l, t, r, b] = self.rect;
        let mut xt = Vec::new();
        if self.log_x {
            let mut d = 10f64.powf(self.x.0.log10().floor());
            while d <= self.x.1 * 1.0001 {
                for m in 1..10 {
                    let v = d * m as f64;
                    if v >= self.x.0 * 0.9999 && v <= self.x.1 * 1.0001 {
                        xt.push((v, m == 1));
                    }
                }
                d *= 10.0;
            }
        } else {
            let step = nice_step(self.x.1 - self.x.0);
            let mut v = (self.x.0 / step).ceil() * step;
            while v <= self.x.1 + 1e-9 {
                xt.push((v, true));
                v += step;
            }
        }
        for &(v, major) in &xt {
            let x = self.px(v);
            c.line(x, t, x, b, 1.0, colors::GRID);
            if major {
                font::draw_text(
                    c,
                    x as i64 - 8,
                    b as i64 + 4,
                    &fmt_tick(v),
                    1,
                    colors::BLACK,
                );
            }
        }
        if y_step > 0.0 {
            let mut v = (self.y.0 / y_step).ceil() * y_step;
            while v <= self.y.1 + 1e-9 {
                let y = self.py(v);
                c.line(l, y, r, y, 1.0, colors::GRID);
                let s = fmt_tick(v);
                font::draw_text(
                    c,
                    l as i64 - 6 * s.len() as i64 - 4,
                    y as i64 - 3,
                    &s,
                    1,
                    colors::BLACK,
                );
                v += y_step;
            }
        }
        c.rect(l as i64, t as i64, r as i64, b as i64, colors::BLACK);
        font::draw_text(c, l as i64, t as i64 - 12, title, 1, colors::BLACK);
    }

    /// A polyline through data points (non-finite points break it), clipped to the panel.
    pub fn polyline(&self, c: &mut Canvas, pts: &[(f64, f64)], width: f64, col: Rgba) {
        let clip = |p: (f64, f64)| {
            (
                p.0,
                p.1.clamp(self.y.0.min(self.y.1), self.y.0.max(self.y.1)),
            )
        };
        for w in pts.windows(2) {
            if w.iter().all(|p| p.0.is_finite() && p.1.is_finite()) {
                let (a, b) = (clip(w[0]), clip(w[1]));
                c.line(
                    self.px(a.0),
                    self.py(a.1),
                    self.px(b.0),
                    self.py(b.1),
                    width,
                    col,
                );
            }
        }
    }

    /// A vertical marker line at data x.
    pub fn vline(&self, c: &mut Canvas, x: f64, col: Rgba) {
        if x.is_finite() && x >= self.x.0 && x <= self.x.1 {
            let px = self.px(x);
            c.line(px, self.rect[1], px, self.rect[3], 1.0, col);
        }
    }
}

fn nice_step(span: f64) -> f64 {
    let raw = span / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let n = raw / mag;
    mag * if n < 1.5 {
        1.0
    } else if n < 3.5 {
        2.0
    } else if n < 7.5 {
        5.0
    } else {
        10.0
    }
}

fn fmt_tick(v: f64) -> String {
    // Rounded to the label's two decimals first, and −0 made 0: a tick a hair below zero
    // (accumulated steps) read "-0" or "-0.00".
    let r = (v * 100.0).round() / 100.0 + 0.0;
    if r.abs() >= 1.0 || r == 0.0 {
        format!("{r}")
    } else {
        format!("{r:.2}")
    }
}

#[cfg(test)]
mod tick_tests {
    #[test]
    fn ticks_near_zero_read_zero() {
        assert_eq!(super::fmt_tick(-1e-12), "0");
        assert_eq!(super::fmt_tick(-0.001), "0");
        assert_eq!(super::fmt_tick(-0.0), "0");
        assert_eq!(super::fmt_tick(-0.25), "-0.25");
        assert_eq!(super::fmt_tick(2.5), "2.5");
    }
}

//! Shared test GPU (software adapter, so images are reproducible) and pixel helpers.

use rotorsim::render::{AdapterChoice, Gpu};
use std::sync::OnceLock;

/// The software adapter, created once per test binary.
pub fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| {
        Gpu::new(AdapterChoice::Software)
            .unwrap_or_else(|e| panic!("render tests need a software adapter: {e}"))
    })
}

/// True for a sky-ish pixel: blue clearly dominant.
pub fn is_bluish(p: &image::Rgba<u8>) -> bool {
    let [r, g, b, _] = p.0;
    b > r.saturating_add(25) && b >= g
}

/// Mean of the RGB channels.
pub fn luma(p: &image::Rgba<u8>) -> f64 {
    let [r, g, b, _] = p.0;
    (f64::from(r) + f64::from(g) + f64::from(b)) / 3.0
}

/// Largest per-channel difference between two pixels.
pub fn max_channel_diff(a: &image::Rgba<u8>, b: &image::Rgba<u8>) -> u8 {
    (0..3).map(|i| a.0[i].abs_diff(b.0[i])).max().unwrap_or(0)
}

#[path = "../support/scratch.rs"]
mod scratch;
pub use scratch::Scratch;

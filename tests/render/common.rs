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

/// A test's scratch directory under cargo's target/tmp (never the system /tmp), empty at the
/// start and removed when the test ends (kept only when it fails, for a look).
pub struct Scratch(std::path::PathBuf);

impl Scratch {
    /// `target/tmp/<name>-<pid>`, fresh.
    pub fn new(name: &str) -> Self {
        let d = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).expect("scratch dir");
        Scratch(d)
    }
}

impl std::ops::Deref for Scratch {
    type Target = std::path::Path;
    fn deref(&self) -> &std::path::Path {
        &self.0
    }
}

impl AsRef<std::path::Path> for Scratch {
    fn as_ref(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

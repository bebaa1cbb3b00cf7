//! Golden-image comparison: `compare_to_snapshot(name, &image, Tolerance)`.
//!
//! Goldens live in `tests/snapshots/NAME.png`, blessed on lavapipe. A missing golden fails.
//! Re-bless with `UPDATE_SNAPSHOTS=1 cargo test --test render`. On failure the test writes
//! `NAME-actual.png` and `NAME-diff.png` next to the golden (both gitignored).

use crate::common::max_channel_diff;
use image::{Rgba, RgbaImage};
use rotorsim::render::save_png;
use std::path::PathBuf;

/// How different an image may be from its golden.
#[derive(Debug, Clone, Copy)]
pub struct Tolerance {
    /// A pixel fails when any RGB channel differs by more than this (0..255).
    pub per_channel: u8,
    /// The test fails when more than this fraction of pixels fail.
    pub failed_fraction: f64,
}

/// The tolerance for all scene goldens.
///
/// `per_channel = 12`: the same lavapipe build is bit-exact run to run, but other LLVM
/// versions or CPU vector widths round the sRGB encode, fog `exp()` and the value noise
/// differently by a few levels; 12/255 (~5 %) absorbs that and still catches a colour,
/// lighting or fog change (those move whole regions by 20+ levels).
/// `failed_fraction = 0.005` (0.5 %, ~245 px of 256×192): MSAA edge coverage may differ
/// along silhouettes between rasteriser versions; a moved or missing object (the
/// helicopter alone covers > 2 % in these views) or a shifted horizon fails.
pub const SCENE: Tolerance = Tolerance {
    per_channel: 12,
    failed_fraction: 0.005,
};

fn snapshot_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots")
}

/// Compare `actual` with `tests/snapshots/{name}.png` (or bless it with `UPDATE_SNAPSHOTS=1`).
pub fn compare_to_snapshot(name: &str, actual: &RgbaImage, tol: Tolerance) {
    let dir = snapshot_dir();
    let golden_path = dir.join(format!("{name}.png"));
    let actual_path = dir.join(format!("{name}-actual.png"));
    let diff_path = dir.join(format!("{name}-diff.png"));
    if std::env::var("UPDATE_SNAPSHOTS").is_ok_and(|v| v == "1") {
        save_png(actual, &golden_path).expect("write golden");
        return;
    }
    let golden = match image::open(&golden_path) {
        Ok(img) => img.to_rgba8(),
        Err(e) => {
            save_png(actual, &actual_path).expect("write actual image");
            panic!(
                "missing golden image {} ({e}); wrote {}. If it looks right, bless it with \
                 UPDATE_SNAPSHOTS=1 cargo test --test render",
                golden_path.display(),
                actual_path.display()
            );
        }
    };
    assert_eq!(
        golden.dimensions(),
        actual.dimensions(),
        "{name}: size differs from the golden"
    );
    let mut failed = 0usize;
    let mut worst = 0u8;
    let mut diff = RgbaImage::new(actual.width(), actual.height());
    for (x, y, a) in actual.enumerate_pixels() {
        let g = golden.get_pixel(x, y);
        let d = max_channel_diff(a, g);
        worst = worst.max(d);
        let grey = (crate::common::luma(g) * 0.3) as u8;
        let px = if d > tol.per_channel {
            failed += 1;
            Rgba([255, 0, 255, 255])
        } else {
            Rgba([grey.saturating_add(d.saturating_mul(8)), grey, grey, 255])
        };
        diff.put_pixel(x, y, px);
    }
    let total = (actual.width() * actual.height()) as usize;
    let budget = (tol.failed_fraction * total as f64).floor() as usize;
    if failed > budget {
        save_png(actual, &actual_path).expect("write actual image");
        save_png(&diff, &diff_path).expect("write diff image");
        panic!(
            "{name}: {failed} of {total} pixels differ by more than {} (budget {budget}, worst {worst}); \
             see {} and {}",
            tol.per_channel,
            actual_path.display(),
            diff_path.display()
        );
    }
}

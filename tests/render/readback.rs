//! Readback row padding: odd widths come back unsheared.

use crate::common::{gpu, is_bluish};
use crate::scenes;
use rotorsim::render::offscreen::{padded_bytes_per_row, unpad_rows};
use rotorsim::render::{CameraKind, Offscreen};

#[test]
fn padded_row_sizes() {
    assert_eq!(padded_bytes_per_row(1), 256);
    assert_eq!(padded_bytes_per_row(64), 256);
    assert_eq!(padded_bytes_per_row(65), 512);
    assert_eq!(padded_bytes_per_row(333), 1536);
}

#[test]
fn unpad_strips_exactly_the_padding() {
    let (w, h) = (3u32, 2u32);
    let bpr = padded_bytes_per_row(w);
    let mut padded = vec![0xEEu8; (bpr * h) as usize];
    for r in 0..h {
        for i in 0..w * 4 {
            padded[(r * bpr + i) as usize] = (r * 100 + i) as u8;
        }
    }
    let out = unpad_rows(&padded, w, h, bpr);
    let want: Vec<u8> = (0..h)
        .flat_map(|r| (0..w * 4).map(move |i| (r * 100 + i) as u8))
        .collect();
    assert_eq!(out, want);
}

/// At odd widths the image must keep its structure: sky across the whole top row, ground
/// across the bottom row and, away from the helicopter in the centre, the horizon on the
/// same row in every column. A wrong row stride shears the image and breaks all three.
#[test]
fn odd_widths_read_back_unsheared() {
    let g = gpu();
    let mut renderer = Offscreen::renderer(g);
    let mut scene = scenes::hover_remask(CameraKind::Chase);
    scene.course = None;
    for w in [1u32, 3, 257, 333] {
        let h = 60;
        let mut off = Offscreen::new(g, w, h).unwrap();
        let img = off.render_image(g, &mut renderer, &scene).unwrap();
        assert_eq!(img.dimensions(), (w, h));
        for x in 0..w {
            assert!(
                is_bluish(img.get_pixel(x, 0)),
                "w={w}: top row x={x} not sky: {:?}",
                img.get_pixel(x, 0)
            );
            let p = img.get_pixel(x, h - 1);
            assert!(!is_bluish(p), "w={w}: bottom row x={x} not ground: {p:?}");
        }
        if w >= 100 {
            let horizon = |x: u32| {
                (0..h)
                    .find(|&y| !is_bluish(img.get_pixel(x, y)))
                    .unwrap_or(h)
            };
            let edge_columns: Vec<u32> = (0..w / 5).chain(w - w / 5..w).collect();
            let rows: Vec<u32> = edge_columns.iter().map(|&x| horizon(x)).collect();
            let (lo, hi) = (rows.iter().min().unwrap(), rows.iter().max().unwrap());
            assert!(
                hi - lo <= 2,
                "w={w}: horizon not level across columns: rows {lo}..{hi}"
            );
        }
    }
}

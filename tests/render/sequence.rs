//! The pipelined sequence API: every frame written, byte-identical to the single-frame path,
//! and write errors come back naming the path.

use crate::common::gpu;
use crate::scenes;
use rotorsim::render::offscreen::encode_png;
use rotorsim::render::{
    CameraKind, FrameWriter, Msaa, Offscreen, RenderError, SceneSnapshot, render_sequence,
};
use std::path::{Path, PathBuf};

/// A fresh, empty directory under the test target dir, removed when the test ends.
fn fresh_dir(name: &str) -> crate::common::Scratch {
    crate::common::Scratch::new(&format!("sequence-{name}"))
}

/// `n` different frames: the rotor turns, the helicopter climbs and the camera changes.
fn frames(n: u32, dir: &Path) -> Vec<(SceneSnapshot, PathBuf)> {
    let cameras = [CameraKind::Chase, CameraKind::Ground, CameraKind::Cockpit];
    (0..n)
        .map(|i| {
            let mut s = scenes::hover_remask(cameras[i as usize % cameras.len()]);
            s.helicopter.rotor.azimuth_rad = 0.4 + 0.7 * f64::from(i);
            s.helicopter.position_ned[2] -= 0.5 * f64::from(i);
            s.time_s = 0.1 * f64::from(i);
            (s, dir.join(format!("frame_{i:04}.png")))
        })
        .collect()
}

fn check_matches_single_frame_path(msaa: Msaa, name: &str, (w, h): (u32, u32)) {
    let g = gpu();
    let dir = fresh_dir(name);
    // More frames than buffers in flight plus queued, so every slot is reused.
    let n = (FrameWriter::IN_FLIGHT + FrameWriter::QUEUED + 3) as u32;
    let frames = frames(n, &dir);
    let mut renderer = Offscreen::renderer_with_msaa(g, msaa);
    let stats = render_sequence(g, &mut renderer, w, h, frames.clone()).expect("sequence");
    assert_eq!(stats.frames, n as usize);
    assert!(stats.frames_per_second() > 0.0);
    let written = std::fs::read_dir(&dir).expect("read dir").count();
    assert_eq!(written, n as usize, "files in {}", dir.display());

    let mut single = Offscreen::new(g, w, h).expect("target");
    let mut fresh_renderer = Offscreen::renderer_with_msaa(g, msaa);
    for (scene, path) in &frames {
        let img = single
            .render_image(g, &mut fresh_renderer, scene)
            .expect("single frame");
        let want = encode_png(&img).expect("encode");
        let got = std::fs::read(path).expect("read sequence frame");
        assert!(
            got == want,
            "{} differs from the single-frame render ({} vs {} bytes)",
            path.display(),
            got.len(),
            want.len()
        );
    }
}

#[test]
fn sequence_writes_every_frame_identical_to_single_frames_msaa4() {
    check_matches_single_frame_path(Msaa::X4, "msaa4", (192, 144));
}

/// MSAA off, and a width (150 px) whose rows are padded in the readback buffer.
#[test]
fn sequence_writes_every_frame_identical_to_single_frames_msaa_off_padded_rows() {
    check_matches_single_frame_path(Msaa::Off, "msaa1", (150, 100));
}

#[test]
fn empty_sequence_writes_nothing() {
    let g = gpu();
    let mut renderer = Offscreen::renderer_with_msaa(g, Msaa::Off);
    let stats = render_sequence(g, &mut renderer, 64, 48, Vec::new()).unwrap();
    assert_eq!(stats.frames, 0);
}

fn assert_names_missing_dir(err: RenderError, missing: &Path) {
    let msg = err.to_string();
    assert!(
        matches!(err, RenderError::WritePng { .. }),
        "wrong error kind: {msg}"
    );
    assert!(
        msg.contains(&missing.display().to_string()),
        "error does not name {}: {msg}",
        missing.display()
    );
}

/// A missing directory: the error comes back from `push` (long sequence) or from `finish`
/// (a single frame), as `WritePng` naming the path; no panic.
#[test]
fn unwritable_directory_gives_an_error_naming_it() {
    let g = gpu();
    let missing = fresh_dir("unwritable").join("no-such-dir");
    let mut renderer = Offscreen::renderer_with_msaa(g, Msaa::Off);
    for n in [1u32, 20] {
        let err = render_sequence(g, &mut renderer, 64, 48, frames(n, &missing)).unwrap_err();
        assert_names_missing_dir(err, &missing);
    }
    assert!(!missing.exists());
}

/// After a failed frame, the writer refuses further frames instead of dropping them.
#[test]
fn writer_refuses_frames_after_an_error() {
    let g = gpu();
    let missing = fresh_dir("refuses").join("no-such-dir");
    let mut renderer = Offscreen::renderer_with_msaa(g, Msaa::Off);
    let mut writer = FrameWriter::new(g, 64, 48).unwrap();
    let mut first_err = None;
    for (scene, path) in frames(20, &missing) {
        if let Err(e) = writer.push(g, &mut renderer, &scene, path) {
            first_err = Some(e);
            break;
        }
    }
    let err = first_err.expect("a write error while pushing 20 frames");
    assert_names_missing_dir(err, &missing);
    let scene = scenes::hover_remask(CameraKind::Chase);
    assert!(
        writer
            .push(g, &mut renderer, &scene, missing.join("x.png"))
            .is_err()
    );
    assert!(writer.finish(g).is_err());
}

#[test]
fn invalid_size_is_an_error() {
    let g = gpu();
    assert!(matches!(
        FrameWriter::new(g, 0, 48),
        Err(RenderError::InvalidSize { .. })
    ));
}

//! Bad input gives errors that say what is valid.

use crate::common::gpu;
use crate::scenes;
use rotorsim::render::{
    AdapterChoice, CameraKind, Offscreen, RenderError, render_to_image, save_png,
};
use rotorsim::world::course::Course;

#[test]
fn unknown_camera_lists_valid_names() {
    let msg = "drone".parse::<CameraKind>().unwrap_err().to_string();
    for n in ["drone", "chase", "cockpit", "ground"] {
        assert!(msg.contains(n), "{msg}");
    }
    assert_eq!(
        "Cockpit".parse::<CameraKind>().unwrap(),
        CameraKind::Cockpit
    );
}

#[test]
fn unknown_adapter_and_course_list_valid_names() {
    let msg = "quantum".parse::<AdapterChoice>().unwrap_err().to_string();
    for n in ["quantum", "auto", "gpu", "software"] {
        assert!(msg.contains(n), "{msg}");
    }
    let msg = Course::builtin("pirouette").unwrap_err().to_string();
    for n in ["pirouette", "vertical-remask", "accel-decel", "hover"] {
        assert!(msg.contains(n), "{msg}");
    }
}

#[test]
fn unwritable_png_path_is_named() {
    let img = image::RgbaImage::new(2, 2);
    let path = std::path::Path::new("/nonexistent-dir/sub/frame.png");
    let err = save_png(&img, path).unwrap_err();
    assert!(matches!(err, RenderError::WritePng { .. }));
    assert!(
        err.to_string().contains("/nonexistent-dir/sub/frame.png"),
        "{err}"
    );
}

#[test]
fn zero_or_huge_sizes_are_rejected() {
    let g = gpu();
    let max = g.device.limits().max_texture_dimension_2d;
    let scene = scenes::hover_remask(CameraKind::Chase);
    for (w, h) in [(0, 10), (10, 0), (max + 1, 10), (10, max + 1)] {
        let err = Offscreen::new(g, w, h).unwrap_err();
        assert!(
            matches!(err, RenderError::InvalidSize { .. }),
            "{w}x{h}: {err}"
        );
        assert!(err.to_string().contains(&max.to_string()), "{err}");
        assert!(render_to_image(g, &scene, w, h).is_err());
    }
}

#[test]
fn frames_beyond_8k_are_an_error_not_an_abort() {
    // Issue 12: 12000x12000 passed the per-side limit and aborted inside wgpu (out of memory).
    let g = gpu();
    let err = Offscreen::new(g, 12000, 12000).unwrap_err();
    assert!(matches!(err, RenderError::TooManyPixels { .. }), "{err}");
    assert!(err.to_string().contains("7680x4320"), "{err}");
}

#[test]
fn the_test_adapter_is_software() {
    let g = gpu();
    assert!(
        g.is_software(),
        "tests must run on the CPU adapter: {}",
        g.adapter_info()
    );
}

#[test]
fn no_adapter_error_names_the_packages_to_install() {
    let msg = RenderError::NoAdapter {
        wanted: "software".into(),
        seen: "none".into(),
    }
    .to_string();
    assert!(
        msg.contains("apt-get install mesa-vulkan-drivers libvulkan1"),
        "{msg}"
    );
    assert!(msg.contains("ROTORSIM_ADAPTER"), "{msg}");
    // A hardware GPU asked for where only the software adapter is: use it, not an install.
    let msg = RenderError::NoAdapter {
        wanted: "gpu".into(),
        seen: "llvmpipe (LLVM 15.0.6, 256 bits) (Cpu, Vulkan)".into(),
    }
    .to_string();
    assert!(
        msg.contains("--adapter software") && !msg.contains("apt-get"),
        "{msg}"
    );
}

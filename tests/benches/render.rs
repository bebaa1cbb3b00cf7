//! Off-screen frame rate on the software adapter: render only, and render + readback + PNG
//! encode, at 640×480 and 1280×720 (chase view of a hover over the vertical-remask course).

use criterion::Criterion;
use rotorsim::course::Course;
use rotorsim::render::offscreen::encode_png;
use rotorsim::render::{AdapterChoice, CameraKind, Gpu, HelicopterPose, Offscreen, SceneSnapshot};
use std::hint::black_box;
use std::time::Duration;

fn scene(frame: u32) -> SceneSnapshot {
    let mut pose = HelicopterPose::level([0.0, 0.0, -24.4], 0.0);
    pose.rotor.beta0_rad = 0.07;
    // Animate the blades so every frame re-uploads the per-frame meshes.
    pose.rotor.azimuth_rad = f64::from(frame) * 0.3;
    let mut s = SceneSnapshot::new(pose);
    s.course = Course::builtin("vertical-remask").ok();
    s.camera = CameraKind::Chase;
    s
}

fn bench_render(c: &mut Criterion) {
    let gpu = Gpu::new(AdapterChoice::Software)
        .expect("software adapter (apt-get install mesa-vulkan-drivers)");
    eprintln!("adapter: {}", gpu.adapter_info());
    let mut renderer = Offscreen::renderer(&gpu);
    let mut group = c.benchmark_group("offscreen");
    for (w, h) in [(640u32, 480u32), (1280, 720)] {
        let mut target = Offscreen::new(&gpu, w, h).expect("target");
        let mut frame = 0u32;
        group.bench_function(format!("render_{w}x{h}"), |b| {
            b.iter(|| {
                frame += 1;
                target
                    .render(&gpu, &mut renderer, &scene(frame))
                    .expect("render");
            })
        });
        group.bench_function(format!("render_readback_png_{w}x{h}"), |b| {
            b.iter(|| {
                frame += 1;
                let img = target
                    .render_image(&gpu, &mut renderer, &scene(frame))
                    .expect("render");
                black_box(encode_png(&img).expect("png"));
            })
        });
    }
    // The same end-to-end frame without MSAA, for comparison.
    let mut no_msaa = Offscreen::renderer_with_msaa(&gpu, rotorsim::render::Msaa::Off);
    let mut target = Offscreen::new(&gpu, 640, 480).expect("target");
    let mut frame = 0u32;
    group.bench_function("render_readback_png_640x480_msaa1", |b| {
        b.iter(|| {
            frame += 1;
            let img = target
                .render_image(&gpu, &mut no_msaa, &scene(frame))
                .expect("render");
            black_box(encode_png(&img).expect("png"));
        })
    });
    group.finish();
}

fn main() {
    // Small sample and short measurement so the whole run takes about a minute on lavapipe.
    let mut c = Criterion::default()
        .sample_size(15)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4))
        .configure_from_args();
    bench_render(&mut c);
    c.final_summary();
}

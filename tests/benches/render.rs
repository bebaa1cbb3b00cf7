//! Off-screen frame rate on the software adapter (chase view of a hover over the
//! vertical-remask course, blades turning so every frame re-uploads its meshes):
//!
//! - `render_WxH_msaaN`: draw and wait for the GPU, no readback;
//! - `end_to_end_WxH_msaaN`: draw, read back, PNG-encode and write the file, one frame at a
//!   time ([`Offscreen::render_image`] + [`save_png`]);
//! - `sequence_640x480_msaaN`: 60 frames through the pipelined [`render_sequence`]
//!   (readback, encoding and writing overlap the next frames' rendering); criterion's
//!   throughput line is frames/s.
//!
//! Files go to `target/bench-render/`. Small samples: the whole run takes a few minutes on
//! lavapipe with 2 cores.

use criterion::{Criterion, Throughput};
use rotorsim::render::{
    AdapterChoice, CameraKind, Gpu, HelicopterPose, Msaa, Offscreen, SceneSnapshot,
    render_sequence, save_png,
};
use rotorsim::world::course::Course;
use std::path::PathBuf;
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

fn out_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/bench-render");
    std::fs::create_dir_all(&dir).expect("create target/bench-render");
    dir
}

const SEQUENCE_FRAMES: u32 = 60;

fn bench_render(c: &mut Criterion) {
    let gpu = Gpu::new(AdapterChoice::Software)
        .expect("software adapter (apt-get install mesa-vulkan-drivers)");
    eprintln!("adapter: {}", gpu.adapter_info());
    let dir = out_dir();
    let mut group = c.benchmark_group("offscreen");
    for msaa in [Msaa::X4, Msaa::Off] {
        let n = msaa.sample_count();
        let mut renderer = Offscreen::renderer_with_msaa(&gpu, msaa);
        for (w, h) in [(640u32, 480u32), (1280, 720)] {
            let mut target = Offscreen::new(&gpu, w, h).expect("target");
            let mut frame = 0u32;
            group.bench_function(format!("render_{w}x{h}_msaa{n}"), |b| {
                b.iter(|| {
                    frame += 1;
                    target
                        .render(&gpu, &mut renderer, &scene(frame))
                        .expect("render");
                })
            });
            let path = dir.join(format!("single_{w}x{h}_msaa{n}.png"));
            group.bench_function(format!("end_to_end_{w}x{h}_msaa{n}"), |b| {
                b.iter(|| {
                    frame += 1;
                    let img = target
                        .render_image(&gpu, &mut renderer, &scene(frame))
                        .expect("render");
                    save_png(&img, &path).expect("png");
                })
            });
        }
    }
    group.finish();

    let mut group = c.benchmark_group("sequence");
    group.sample_size(10);
    group.throughput(Throughput::Elements(u64::from(SEQUENCE_FRAMES)));
    for msaa in [Msaa::X4, Msaa::Off] {
        let n = msaa.sample_count();
        let mut renderer = Offscreen::renderer_with_msaa(&gpu, msaa);
        group.bench_function(format!("sequence_640x480_msaa{n}"), |b| {
            b.iter(|| {
                let frames = (0..SEQUENCE_FRAMES)
                    .map(|i| (scene(i), dir.join(format!("seq_msaa{n}_{i:03}.png"))));
                render_sequence(&gpu, &mut renderer, 640, 480, frames).expect("sequence")
            })
        });
    }
    group.finish();
}

fn main() {
    let mut c = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .configure_from_args();
    bench_render(&mut c);
    c.final_summary();
}

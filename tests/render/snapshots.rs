//! Golden images of the standard scenes (256×192) plus semantic checks on what they show.

use crate::common::{gpu, is_bluish, luma, max_channel_diff};
use crate::golden::{SCENE, compare_to_snapshot};
use crate::scenes;
use glam::DVec3;
use image::RgbaImage;
use rotorsim::render::renderer::sun_direction_ned;
use rotorsim::render::{Camera, CameraKind, Offscreen, SceneSnapshot};

const W: u32 = 256;
const H: u32 = 192;

fn render(scene: &SceneSnapshot, w: u32, h: u32) -> RgbaImage {
    let g = gpu();
    let mut r = Offscreen::renderer(g);
    let mut off = Offscreen::new(g, w, h).expect("offscreen target");
    off.render_image(g, &mut r, scene).expect("render")
}

fn assert_sky_on_top(img: &RgbaImage) {
    let p = img.get_pixel(img.width() / 2, 2);
    assert!(
        is_bluish(p),
        "top-centre pixel should be sky blue, is {p:?}"
    );
}

#[test]
fn chase_hover_over_vertical_remask() {
    let scene = scenes::hover_remask(CameraKind::Chase);
    let img = render(&scene, W, H);
    assert_sky_on_top(&img);
    // The camera aims just above the CG: the image centre is on the airframe (olive, dark).
    let c = img.get_pixel(W / 2, H / 2);
    assert!(
        !is_bluish(c) && luma(c) < 110.0,
        "centre should be the helicopter, is {c:?}"
    );
    compare_to_snapshot("chase_hover_remask", &img, SCENE);
}

#[test]
fn cockpit_hover_over_vertical_remask() {
    let img = render(&scenes::hover_remask(CameraKind::Cockpit), W, H);
    assert_sky_on_top(&img);
    // Level flight: the horizon is at the image centre, sky just above, ground below the
    // glare shield is hidden, so check just above the centre is sky.
    let above = img.get_pixel(W / 2, H / 2 - 12);
    assert!(
        is_bluish(above) || luma(above) > 150.0,
        "above the horizon should be sky/haze, is {above:?}"
    );
    let below = img.get_pixel(W / 5, H / 2 + 12);
    assert!(
        !is_bluish(below),
        "below the horizon should be ground or mask, is {below:?}"
    );
    compare_to_snapshot("cockpit_hover_remask", &img, SCENE);
    // The live gauges: the panel differs from blank faces across all six instruments.
    let mut blank = scenes::hover_remask(CameraKind::Cockpit);
    blank.instruments = None;
    let without = render(&blank, W, H);
    let changed: Vec<(u32, u32)> = img
        .enumerate_pixels()
        .filter(|(x, y, p)| max_channel_diff(p, without.get_pixel(*x, *y)) > 40)
        .map(|(x, y, _)| (x, y))
        .collect();
    assert!(
        changed.len() > 400,
        "{} panel pixels changed",
        changed.len()
    );
    assert!(
        changed.iter().all(|(_, y)| *y > H / 2),
        "only the panel changes (below the horizon)"
    );
    // Left, middle and right instruments, top and bottom rows.
    for (x0, x1) in [(0, W / 2 - 20), (W / 2 - 12, W / 2 + 12), (W / 2 + 20, W)] {
        for (y0, y1) in [(H / 2, 166), (166, H)] {
            let n = changed
                .iter()
                .filter(|(x, y)| (x0..x1).contains(x) && (y0..y1).contains(y))
                .count();
            assert!(n > 20, "instrument at x {x0}..{x1}, y {y0}..{y1}: {n} px");
        }
    }
}

#[test]
fn instrument_panel_of_a_fixed_state() {
    // The CPU-drawn gauge atlas the cockpit maps onto its faces (pure, no GPU): same pixels
    // on every machine up to the font rasteriser's rounding (2 levels on 0.05 % of pixels).
    let canvas = rotorsim::viz::instruments::draw_panel(&scenes::remask_hover_readings());
    let img = RgbaImage::from_raw(canvas.width, canvas.height, canvas.pixels).expect("size");
    let tol = crate::golden::Tolerance {
        per_channel: 2,
        failed_fraction: 0.0005,
    };
    compare_to_snapshot("instruments_remask_hover", &img, tol);
}

#[test]
fn ground_observer_accel_decel() {
    let img = render(&scenes::accel_decel_ground(), W, H);
    assert_sky_on_top(&img);
    compare_to_snapshot("ground_accel_decel", &img, SCENE);
}

#[test]
fn forces_on_low_hover() {
    let scene = scenes::forces_low_hover();
    let img = render(&scene, W, H);
    let mut off = scene.clone();
    off.show_forces = false;
    let without = render(&off, W, H);
    // The main-rotor arrow (yellow) is drawn above the hub: some strongly yellow pixels
    // must exist with forces on and not without.
    let yellow = |img: &RgbaImage| {
        img.pixels()
            .filter(|p| p.0[0] > 180 && p.0[1] > 150 && p.0[2] < 90)
            .count()
    };
    let (on, off) = (yellow(&img), yellow(&without));
    assert!(
        on > 30 + off,
        "main-rotor arrow missing: {on} yellow pixels with forces, {off} without"
    );
    compare_to_snapshot("forces_low_hover", &img, SCENE);
}

/// The helicopter is drawn where the camera math says: nose, tail fin and hub pixels
/// change when the helicopter is moved away (ground camera stays put).
#[test]
fn helicopter_appears_where_projected_nose_forward_rotor_on_top() {
    let mut scene = scenes::accel_decel_ground();
    scene.helicopter.world_from_body = [1.0, 0.0, 0.0, 0.0];
    // 30 m from the observer (west of the course), seen from the left front quarter.
    scene.helicopter.position_ned = [150.0, -50.0, scenes::cg_z_for_wheel_height(6.0)];
    let (w, h) = (320, 240);
    let with = render(&scene, w, h);
    let mut gone = scene.clone();
    gone.helicopter.position_ned = [100.0, 0.0, -400.0];
    let without = render(&gone, w, h);
    let cam = Camera::for_scene(&scene, f64::from(w) / f64::from(h));
    let cg = DVec3::from_array(scene.helicopter.position_ned);
    for (what, body) in [
        ("nose (body +x)", DVec3::new(5.0, 0.0, 0.6)),
        ("tail pylon (body -x, up)", DVec3::new(-9.5, 0.0, -1.8)),
        ("rotor hub (body -z)", DVec3::new(0.49, 0.0, -1.75)),
    ] {
        // Level, heading north: body axes = NED axes.
        let [x, y] = cam.project_ned(cg + body, w, h).unwrap();
        let (x, y) = (x as u32, y as u32);
        let d = max_channel_diff(with.get_pixel(x, y), without.get_pixel(x, y));
        assert!(d > 20, "{what} not drawn at pixel ({x}, {y}): diff {d}");
    }
}

/// The blob shadow darkens the ground under a low hover (projected along the sun): the
/// ground at the shadow centre is much darker than the same row of ground well to the side.
#[test]
fn shadow_under_low_hover() {
    let mut scene = scenes::hover_remask(CameraKind::Chase);
    scene.course = None;
    // Facing south, so the chase camera is north and the shadow (cast north-north-east)
    // falls between the camera and the aircraft; open grass, away from the helipad.
    scene.helicopter = rotorsim::render::HelicopterPose::level(
        [30.0, 30.0, scenes::cg_z_for_wheel_height(2.0)],
        std::f64::consts::PI,
    );
    let (w, h) = (320, 240);
    let img = render(&scene, w, h);
    let cam = Camera::for_scene(&scene, f64::from(w) / f64::from(h));
    let cg = DVec3::from_array(scene.helicopter.position_ned);
    let sun = sun_direction_ned();
    let centre = cg - sun * (cg.z / sun.z);
    let [x, y] = cam
        .project_ned(DVec3::new(centre.x, centre.y, 0.0), w, h)
        .unwrap();
    let block = |cx: f64| {
        let mut sum = 0.0;
        for dy in -2..=2 {
            for dx in -2..=2 {
                sum += luma(img.get_pixel((cx as i32 + dx) as u32, (y as i32 + dy) as u32));
            }
        }
        sum / 25.0
    };
    let (shadow, side) = (
        block(x),
        0.5 * (block(0.1 * f64::from(w)) + block(0.9 * f64::from(w))),
    );
    assert!(
        shadow < 0.75 * side,
        "shadow at ({x:.0}, {y:.0}) luma {shadow:.1} vs open ground {side:.1}"
    );
}

/// Large views for looking at by eye (writes `out/review-*.png`); run with `--ignored`.
#[test]
#[ignore = "writes review images; run on demand"]
fn review_images() {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("out");
    std::fs::create_dir_all(&dir).unwrap();
    let shots = [
        ("chase", scenes::hover_remask(CameraKind::Chase)),
        ("cockpit", scenes::hover_remask(CameraKind::Cockpit)),
        ("ground", scenes::hover_remask(CameraKind::Ground)),
        ("ground-accel", scenes::accel_decel_ground()),
        ("forces", scenes::forces_low_hover()),
        ("pad", {
            // Looking down at the helipad from above its south edge.
            let mut s = scenes::forces_low_hover();
            s.camera = CameraKind::Ground;
            s.show_forces = false;
            s.helicopter.position_ned = [25.0, 0.0, scenes::cg_z_for_wheel_height(0.0)];
            if let Some(c) = s.course.as_mut() {
                c.observer_ned_m = Some([-12.0, 0.0, -40.0]);
            }
            s
        }),
    ];
    for (name, scene) in shots {
        let img = render(&scene, 1280, 720);
        rotorsim::render::save_png(&img, &dir.join(format!("review-{name}.png"))).unwrap();
    }
}

/// Where a frame's time goes (encode+submit vs GPU wait), printed; run with `--ignored --nocapture`.
#[test]
#[ignore = "timing probe; run on demand"]
fn timing_probe() {
    let g = gpu();
    let (w, h) = (640, 480);
    let off = Offscreen::new(g, w, h).unwrap();
    let scene = scenes::hover_remask(CameraKind::Chase);
    let mut no_course = scene.clone();
    no_course.course = None;
    let mut sky_only = no_course.clone();
    sky_only.helicopter.world_from_body = scenes::quat_heading_pitch(0.0, 1.2);
    sky_only.camera = CameraKind::Cockpit;
    let mut ground_only = no_course.clone();
    ground_only.helicopter.world_from_body = scenes::quat_heading_pitch(0.0, -1.2);
    ground_only.camera = CameraKind::Cockpit;
    for samples in [4, 1] {
        let mut r = rotorsim::render::Renderer::new(
            &g.device,
            &g.queue,
            rotorsim::render::offscreen::OFFSCREEN_FORMAT,
            samples,
        );
        for (name, s) in [
            ("full", &scene),
            ("no course", &no_course),
            ("sky only", &sky_only),
            ("ground only", &ground_only),
        ] {
            r.render(&g.device, &g.queue, s, off.view(), w, h).unwrap();
            g.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
            let n = 15;
            let t0 = std::time::Instant::now();
            for _ in 0..n {
                r.render(&g.device, &g.queue, s, off.view(), w, h).unwrap();
                g.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
            }
            let total = t0.elapsed().as_secs_f64() / f64::from(n);
            println!("msaa {samples} {name}: {:.1} ms/frame", total * 1e3);
        }
    }
}

//! The piloted window (`rotorsim fly`) under Xvfb and lavapipe: 120 scripted frames with a
//! screenshot and a recording that re-simulates bit for bit; bad input gives clear errors
//! before any window opens; no display is a clear error that names xvfb-run.
//!
//! Needs `xvfb-run` (package xvfb, installed by `.ci/setup`); without it the windowed tests
//! fail with that message rather than pass silently.

use std::process::Command;

use crate::common::Scratch;

fn xvfb(args: &[&str]) -> (bool, String) {
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x720x24"])
        .arg(env!("CARGO_BIN_EXE_rotorsim"))
        .args(args)
        .env("ROTORSIM_ADAPTER", "software")
        .output()
        .expect("xvfb-run is needed for the window tests: apt-get install xvfb (bash .ci/setup)");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr),
    )
}

fn rotorsim(args: &[&str], envs: &[(&str, Option<&str>)]) -> (bool, String) {
    let mut c = Command::new(env!("CARGO_BIN_EXE_rotorsim"));
    c.args(args).env("ROTORSIM_ADAPTER", "software");
    for (k, v) in envs {
        match v {
            Some(v) => c.env(k, v),
            None => c.env_remove(k),
        };
    }
    let out = c.output().expect("run rotorsim");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr),
    )
}

#[test]
fn fly_120_frames_writes_a_screenshot_and_a_replayable_recording() {
    let dir = Scratch::new("window-fly_120_frames_writes_a_screenshot_and_a_replayable_recording");
    let shot = dir.join("shot.png");
    let rec = dir.join("fly.csv");
    let (ok, out) = xvfb(&[
        "fly",
        "--frames",
        "120",
        "--width",
        "640",
        "--height",
        "360",
        "--screenshot",
        shot.to_str().expect("utf8"),
        "--record",
        rec.to_str().expect("utf8"),
        "--bench",
        "--no-vsync",
    ]);
    assert!(ok, "{out}");
    assert!(out.contains("frames/s") && out.contains("steps/s"), "{out}");
    let img = image::open(&shot).expect("screenshot decodes").to_rgba8();
    assert_eq!(img.dimensions(), (640, 360));
    // Not blank: sky, ground and the HUD give many distinct colours.
    let mut colours: Vec<[u8; 4]> = img.pixels().map(|p| p.0).collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(colours.len() > 200, "only {} colours", colours.len());
    // The HUD's flight-data panel is burned in (darkened top-left corner).
    let corner = img.get_pixel(2, 2).0;
    assert!(corner[0] < 110 && corner[1] < 110, "{corner:?}");
    // The recording re-simulates bit for bit and the scripted takeoff left the ground.
    let text = std::fs::read_to_string(&rec).expect("recording");
    let r = rotorsim::record::parse(&text, "fly.csv").expect("parses");
    assert_eq!(r.meta.source, "fly");
    let max_wheel = r
        .rows
        .iter()
        .map(|row| row.wheel_height_m)
        .fold(f64::MIN, f64::max);
    assert!(max_wheel > 0.5, "never lifted off: {max_wheel} m");
    let frames = dir.join("fly_frames");
    let (ok, out) = rotorsim(
        &[
            "replay",
            rec.to_str().expect("utf8"),
            "--out",
            frames.to_str().expect("utf8"),
            "--fps",
            "2",
            "--width",
            "64",
            "--height",
            "48",
        ],
        &[],
    );
    assert!(ok && out.contains("bit for bit"), "{out}");
}

#[test]
fn a_missing_device_falls_back_to_the_keyboard_with_a_message() {
    let dir = Scratch::new("window-a_missing_device_falls_back_to_the_keyboard_with_a_message");
    let map = dir.join("stick.toml");
    std::fs::write(
        &map,
        "[axes.lon_cyclic]\ndevice = \"NoSuchStick\"\naxis = \"LeftStickY\"\n",
    )
    .expect("write");
    let (ok, out) = xvfb(&[
        "fly",
        "--frames",
        "3",
        "--width",
        "320",
        "--height",
        "240",
        "--input",
        map.to_str().expect("utf8"),
    ]);
    assert!(ok, "{out}");
    // The named device's axis says it flies with the keyboard, with or without a joystick
    // subsystem on the machine (without one, the mapped device was not reported).
    assert!(
        out.contains("LON_CYCLIC: DEVICE 'NoSuchStick' NOT FOUND - KEYBOARD"),
        "{out}"
    );
}

#[test]
fn no_display_never_destroys_an_earlier_recording() {
    let dir = Scratch::new("window-no_display_never_destroys_an_earlier_recording");
    // Issue 12: `fly --record run.csv` used to truncate the file before the window opened.
    let run = dir.join("earlier.csv");
    std::fs::write(&run, "an earlier run\n").expect("write");
    let p = run.to_str().expect("utf8");
    let no_display = [("DISPLAY", None), ("WAYLAND_DISPLAY", None)];
    let (ok, out) = rotorsim(&["fly", "--record", p], &no_display);
    assert!(
        !ok && out.contains("exists") && out.contains("--force"),
        "{out}"
    );
    let (ok, out) = rotorsim(&["fly", "--record", p, "--force"], &no_display);
    assert!(!ok && out.contains("xvfb-run"), "{out}");
    assert_eq!(
        std::fs::read_to_string(&run).expect("read"),
        "an earlier run\n"
    );
    assert!(!dir.join("earlier.csv.partial").exists());
}

#[test]
fn a_screenshot_never_overwrites_an_existing_file() {
    let dir = Scratch::new("window-a_screenshot_never_overwrites_an_existing_file");
    // `fly --screenshot run.csv` used to write its PNG over whatever was there.
    let run = dir.join("run.csv");
    std::fs::write(&run, "an earlier run\n").expect("write");
    let p = run.to_str().expect("utf8");
    let no_display = [("DISPLAY", None), ("WAYLAND_DISPLAY", None)];
    let (ok, out) = rotorsim(&["fly", "--frames", "3", "--screenshot", p], &no_display);
    assert!(
        !ok && out.contains("exists") && out.contains("--force"),
        "{out}"
    );
    // The same file for both outputs is refused even with --force.
    let (ok, out) = rotorsim(
        &[
            "fly",
            "--frames",
            "3",
            "--screenshot",
            p,
            "--record",
            p,
            "--force",
        ],
        &no_display,
    );
    assert!(!ok && out.contains("choose two files"), "{out}");
    // Also spelt differently, before either exists.
    let fresh = dir.join("fresh.csv");
    let dotted = dir.join(".").join("fresh.csv");
    let (ok, out) = rotorsim(
        &[
            "fly",
            "--frames",
            "3",
            "--screenshot",
            dotted.to_str().expect("utf8"),
            "--record",
            fresh.to_str().expect("utf8"),
        ],
        &no_display,
    );
    assert!(!ok && out.contains("the same file"), "{out}");
    assert_eq!(
        std::fs::read_to_string(&run).expect("read"),
        "an earlier run\n"
    );
}

#[test]
fn bad_input_and_no_display_are_clear_errors() {
    let dir = Scratch::new("window-bad_input_and_no_display_are_clear_errors");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[axes.pedal]\naxis = \"LeftZ\"\nexpo = 3\n").expect("write");
    let (ok, out) = rotorsim(&["fly", "--input", bad.to_str().expect("utf8")], &[]);
    assert!(
        !ok && out.contains("bad.toml") && out.contains("axes.pedal.expo"),
        "{out}"
    );
    let (ok, out) = rotorsim(&["fly", "--input", "/nonexistent/map.toml"], &[]);
    assert!(!ok && out.contains("/nonexistent/map.toml"), "{out}");
    std::fs::write(&bad, "[axes.pedal]\naxis = \"Twist\"\n").expect("write");
    let (ok, out) = rotorsim(&["fly", "--input", bad.to_str().expect("utf8")], &[]);
    assert!(
        !ok && out.contains("axes.pedal.axis") && out.contains("Twist"),
        "{out}"
    );
    let (ok, out) = rotorsim(
        &["fly", "--record", "/nonexistent/dir/run.csv"],
        &[("DISPLAY", None), ("WAYLAND_DISPLAY", None)],
    );
    assert!(!ok && out.contains("/nonexistent/dir/run.csv"), "{out}");
    let (ok, out) = rotorsim(
        &["fly", "--frames", "3"],
        &[("DISPLAY", None), ("WAYLAND_DISPLAY", None)],
    );
    assert!(
        !ok && out.contains("xvfb-run") && !out.contains("panicked"),
        "{out}"
    );
    let (ok, out) = rotorsim(&["fly", "--start", "fast"], &[]);
    assert!(!ok && out.contains("--start"), "{out}");
    // Out-of-range and pointless options were clamped or ignored silently.
    for scale in ["0", "100"] {
        let (ok, out) = rotorsim(&["fly", "--time-scale", scale], &[]);
        assert!(
            !ok && out.contains("--time-scale") && out.contains("[0.0625, 4]"),
            "{out}"
        );
    }
    let (ok, out) = rotorsim(&["fly", "--rate", "iai"], &[]);
    assert!(
        !ok && out.contains("--rate") && out.contains("--record"),
        "{out}"
    );
    let (ok, out) = rotorsim(&["fly", "--help"], &[]);
    assert!(
        ok && out.contains("force-trim release") && out.contains("Z/X pedals"),
        "{out}"
    );
}

#[test]
fn a_rating_asked_at_the_end_of_fly_is_attached_to_the_recording() {
    let dir = Scratch::new("window-a_rating_asked_at_the_end_of_fly_is_attached_to_the_recording");
    use std::io::Write;
    let rec = dir.join("rated.csv");
    let mut child = Command::new("xvfb-run")
        .args(["-a"])
        .arg(env!("CARGO_BIN_EXE_rotorsim"))
        .args([
            "fly", "--frames", "5", "--width", "320", "--height", "240", "--rate", "iai",
        ])
        .args(["--record", rec.to_str().expect("utf8")])
        .env("ROTORSIM_ADAPTER", "software")
        .stdin(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("xvfb-run is needed for the window tests: apt-get install xvfb (bash .ci/setup)");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(b"11\n4\nsteady, slight drift\n")
        .expect("write");
    let out = child.wait_with_output().expect("wait");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("'11' is not a whole number from 1 to 10"),
        "{err}"
    );
    let text = std::fs::read_to_string(&rec).expect("recording");
    let r = rotorsim::record::parse(&text, "rated.csv").expect("still a valid recording");
    assert!(
        r.meta
            .extra
            .iter()
            .any(|(k, v)| k == "rating" && v.contains("value=4") && v.contains("slight drift")),
        "{:?}",
        r.meta.extra
    );
}

#[test]
fn input_lists_devices_without_any() {
    let (ok, out) = rotorsim(&["input", "--seconds", "0"], &[]);
    assert!(ok, "{out}");
    assert!(out.contains("mapping: assets/input/default.toml"), "{out}");
    assert!(out.contains("mapped: collective"), "{out}");
}

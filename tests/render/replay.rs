//! The main job end to end: `autopilot` flies the bundled vertical remask, `score` rates it
//! at least adequate on every criterion, `replay` re-simulates it bit for bit and renders
//! duration × fps frames, identical on a second replay; a tampered recording is caught.

use std::path::Path;
use std::process::Command;

use crate::common::Scratch;

fn rotorsim(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rotorsim"))
        .args(args)
        .env("ROTORSIM_ADAPTER", "software")
        .output()
        .expect("run rotorsim");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

fn frames(dir: &Path) -> Vec<Vec<u8>> {
    let mut names: Vec<_> = std::fs::read_dir(dir)
        .expect("dir")
        .map(|e| e.expect("entry").path())
        .collect();
    names.sort();
    names
        .iter()
        .map(|p| std::fs::read(p).expect("frame"))
        .collect()
}

#[test]
fn autopilot_score_replay_end_to_end() {
    let dir = Scratch::new("replay-autopilot_score_replay_end_to_end");
    let run = dir.join("remask.csv");
    let run_s = run.to_str().expect("utf8");
    let (ok, out, err) = rotorsim(&["autopilot", "--course", "vertical-remask", "--out", run_s]);
    assert!(ok, "{out}{err}");

    let (ok, json, err) = rotorsim(&["score", run_s, "--format", "json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).expect("json");
    assert_ne!(v["overall"], "not_adequate", "{json}");
    for c in v["criteria"].as_array().expect("criteria") {
        for key in [
            "name",
            "limit_desired",
            "limit_adequate",
            "worst",
            "at_s",
            "result",
        ] {
            assert!(c.get(key).is_some(), "missing {key}");
        }
        assert_ne!(c["result"], "not_adequate", "{c}");
    }
    assert!(
        v["provenance"]
            .as_str()
            .expect("provenance")
            .contains("recalled")
    );

    let a = dir.join("frames_a");
    let b = dir.join("frames_b");
    let common = [
        "--fps", "4", "--start", "5", "--end", "7", "--width", "64", "--height", "48",
    ];
    for dir in [&a, &b] {
        let mut args = vec!["replay", run_s, "--out", dir.to_str().expect("utf8")];
        args.extend(common);
        let (ok, out, err) = rotorsim(&args);
        assert!(ok, "{out}{err}");
        assert!(err.contains("bit for bit"), "{err}");
    }
    let fa = frames(&a);
    assert_eq!(fa.len(), 8, "2 s × 4 fps");
    assert_eq!(fa, frames(&b), "replays must give byte-identical frames");

    // Rate it; the rating shows in the score.
    let (ok, _, err) = rotorsim(&[
        "rate",
        run_s,
        "--scale",
        "iai",
        "--value",
        "3",
        "--comment",
        "steady",
    ]);
    assert!(ok, "{err}");
    let (_, table, _) = rotorsim(&["score", run_s]);
    assert!(table.contains("scale=iai value=3"), "{table}");
    let (ok, _, err) = rotorsim(&["rate", run_s, "--scale", "iai", "--value", "11"]);
    assert!(!ok && err.contains("1..=10"), "{err}");

    // Tamper with one recorded state value: replay reports where it diverges.
    let text = std::fs::read_to_string(&run).expect("read");
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let header = lines
        .iter()
        .position(|l| l.starts_with("time_s"))
        .expect("header");
    let target = header + 1000;
    let mut cells: Vec<String> = lines[target].split(',').map(str::to_string).collect();
    let u: f64 = cells[13].parse().expect("u");
    cells[13] = format!("{}", u + 1e-6);
    lines[target] = cells.join(",");
    let bad = dir.join("tampered.csv");
    std::fs::write(&bad, lines.join("\n") + "\n").expect("write");
    let c = dir.join("frames_c");
    let (ok, _, err) = rotorsim(&[
        "replay",
        bad.to_str().expect("utf8"),
        "--out",
        c.to_str().expect("utf8"),
    ]);
    assert!(
        !ok && err.contains("diverges")
            && err.contains("u_m_s")
            && err.contains(&format!("row {}", 1000)),
        "{err}"
    );
    // --from-states renders it anyway.
    let mut args = vec![
        "replay",
        bad.to_str().expect("utf8"),
        "--out",
        c.to_str().expect("utf8"),
        "--from-states",
    ];
    args.extend(common);
    let (ok, _, err) = rotorsim(&args);
    assert!(ok, "{err}");
}

#[test]
fn replay_never_leaves_stale_frames() {
    let dir = Scratch::new("replay-replay_never_leaves_stale_frames");
    // Issue 12: a shorter replay into a folder of older frames left them there silently.
    let run = dir.join("stale.csv");
    let run_s = run.to_str().expect("utf8");
    let (ok, out, err) = rotorsim(&["simulate", "--duration", "1", "--out", run_s]);
    assert!(ok, "{out}{err}");
    let dir = dir.join("stale_frames");
    let dir_s = dir.to_str().expect("utf8");
    let args = |end: &'static str| {
        [
            "replay",
            run_s,
            "--out",
            dir_s,
            "--fps",
            "10",
            "--end",
            end,
            "--width",
            "32",
            "--height",
            "24",
            "--from-states",
        ]
    };
    let (ok, _, err) = rotorsim(&args("0.5"));
    assert!(ok, "{err}");
    assert_eq!(frames(&dir).len(), 5);
    // stderr is a pipe here, not a terminal: progress comes as whole lines (a CI log or a
    // redirected file gets no carriage return, no overwritten bar).
    assert!(
        !err.contains('\r') && err.contains("replay 100%"),
        "{err:?}"
    );
    // Frames are written whole: no partial file is left beside them.
    assert!(std::fs::read_dir(&dir).expect("dir").all(|e| {
        !e.expect("entry")
            .file_name()
            .to_string_lossy()
            .ends_with(".partial")
    }));
    let (ok, _, err) = rotorsim(&args("0.2"));
    assert!(
        !ok && err.contains("earlier run") && err.contains("--force"),
        "{err}"
    );
    // A forced replay that cannot render (a frame size the adapter refuses) keeps them: the
    // earlier frames were deleted before the size was checked.
    let mut zero = args("0.2").to_vec();
    zero[9] = "0";
    zero.push("--force");
    let (ok, _, err) = rotorsim(&zero);
    assert!(
        !ok && err.contains("not supported") && !err.contains("deleted"),
        "{err}"
    );
    assert_eq!(frames(&dir).len(), 5);
    let mut forced = args("0.2").to_vec();
    forced.push("--force");
    let (ok, _, err) = rotorsim(&forced);
    assert!(ok && err.contains("deleted 5 frames"), "{err}");
    assert_eq!(frames(&dir).len(), 2);
    // A span that is not a whole number of frames keeps its last frame: 0.25 s at 10 fps is
    // t = 0, 0.1 and 0.2 s, the frames before --end (the count was floored to 2).
    let mut part = args("0.25").to_vec();
    part.push("--force");
    let (ok, _, err) = rotorsim(&part);
    assert!(ok, "{err}");
    assert_eq!(frames(&dir).len(), 3);
}

#[test]
fn a_replay_under_other_conditions_says_so() {
    let dir = Scratch::new("replay-a_replay_under_other_conditions_says_so");
    // Issue 12: `replay --weight-kg` other than the run's diverged with no word why.
    let run = dir.join("heavy.csv");
    let run_s = run.to_str().expect("utf8");
    let (ok, out, err) = rotorsim(&[
        "simulate",
        "--duration",
        "0.5",
        "--weight-kg",
        "7000",
        "--out",
        run_s,
    ]);
    assert!(ok, "{out}{err}");
    let dir = dir.join("heavy_frames");
    let (ok, _, err) = rotorsim(&[
        "replay",
        run_s,
        "--out",
        dir.to_str().expect("utf8"),
        "--end",
        "0.1",
        "--width",
        "32",
        "--height",
        "24",
        "--weight-kg",
        "7100",
    ]);
    assert!(!ok, "a heavier replay cannot match");
    assert!(
        err.contains("--weight-kg 7100 differs from the run's 7000"),
        "{err}"
    );
}

#[test]
fn replay_streams_every_recorded_step() {
    // Issue 11: `replay --motion-out` sends one RSMO packet per recorded step, as flown.
    let dir = Scratch::new("replay-stream");
    let run = dir.join("run.csv");
    let run_s = run.to_str().expect("utf8");
    let (ok, out, err) = rotorsim(&["simulate", "--duration", "0.5", "--out", run_s]);
    assert!(ok, "{out}{err}");
    let rx = std::net::UdpSocket::bind("127.0.0.1:0").expect("bind");
    rx.set_read_timeout(Some(std::time::Duration::from_secs(2)))
        .expect("timeout");
    let url = format!("udp://127.0.0.1:{}", rx.local_addr().expect("addr").port());
    let frames = dir.join("frames");
    let (ok, _, err) = rotorsim(&[
        "replay",
        run_s,
        "--out",
        frames.to_str().expect("utf8"),
        "--end",
        "0.1",
        "--width",
        "32",
        "--height",
        "24",
        "--motion-out",
        &url,
    ]);
    assert!(ok, "{err}");
    let mut buf = [0u8; 256];
    let mut seqs = Vec::new();
    while let Ok(n) = rx.recv(&mut buf) {
        assert_eq!(n, 96);
        seqs.push(u32::from_le_bytes(buf[8..12].try_into().expect("4")));
    }
    assert_eq!(seqs, (0..128).collect::<Vec<u32>>(), "0.5 s at 256 steps/s");
    assert!(err.contains("128 packets sent, 0 dropped"), "{err}");
}

#[test]
fn replay_rejects_bad_input_clearly() {
    let dir = Scratch::new("replay-replay_rejects_bad_input_clearly");
    let bad = dir.join("garbage.csv");
    std::fs::write(&bad, "hello,world\n1,2\n").expect("write");
    let (ok, _, err) = rotorsim(&[
        "replay",
        bad.to_str().expect("utf8"),
        "--out",
        dir.join("x").to_str().expect("utf8"),
    ]);
    assert!(
        !ok && err.contains("garbage.csv") && err.contains("format_version"),
        "{err}"
    );
    let (ok, _, err) = rotorsim(&["score", "/nonexistent/run.csv"]);
    assert!(!ok && err.contains("/nonexistent/run.csv"), "{err}");
}

#[test]
fn the_hud_is_burned_in_and_can_be_left_out() {
    let dir = Scratch::new("replay-the_hud_is_burned_in_and_can_be_left_out");
    let run = dir.join("hud.csv");
    let run_s = run.to_str().expect("utf8");
    let (ok, out, err) = rotorsim(&["autopilot", "--course", "vertical-remask", "--out", run_s]);
    assert!(ok, "{out}{err}");
    let render = |dir: &Path, hud: bool| {
        let mut args = vec![
            "replay",
            run_s,
            "--out",
            dir.to_str().expect("utf8"),
            "--fps",
            "1",
            "--start",
            "20",
            "--end",
            "21",
            "--width",
            "320",
            "--height",
            "240",
        ];
        if !hud {
            args.push("--no-hud");
        }
        let (ok, out, err) = rotorsim(&args);
        assert!(ok, "{out}{err}");
        image::open(dir.join("frame_00000.png"))
            .expect("frame")
            .to_rgba8()
    };
    let with = render(&dir.join("hud_on"), true);
    let without = render(&dir.join("hud_off"), false);
    // The flight-data panel (top left) changes the frame ...
    let changed = (0..40)
        .flat_map(|y| (0..120).map(move |x| (x, y)))
        .filter(|&(x, y)| with.get_pixel(x, y) != without.get_pixel(x, y))
        .count();
    assert!(
        changed > 2000,
        "HUD panel changed only {changed} of 4800 pixels"
    );
    // ... the middle of the frame (the aircraft) is untouched ...
    // (At 320×240 the MTE panel sits below the flight-data panel, which ends with the NR and
    // torque line, down to y ≈ 126; the controls panel starts at y = 182.)
    for y in 135..180 {
        for x in 80..240 {
            assert_eq!(with.get_pixel(x, y), without.get_pixel(x, y), "({x}, {y})");
        }
    }
    // ... and at t = 20 s the unmask is in progress with criteria inside desired: green text.
    let green = with.pixels().filter(|p| p.0 == [80, 220, 100, 255]).count();
    let green_off = without
        .pixels()
        .filter(|p| p.0 == [80, 220, 100, 255])
        .count();
    assert!(
        green > green_off + 100,
        "green MTE status text: {green} vs {green_off}"
    );
}

#[test]
fn a_recording_replays_after_its_parameter_file_is_gone() {
    let dir = Scratch::new("replay-a_recording_replays_after_its_parameter_file_is_gone");
    // A parameter file of its own (200 kg heavier than the bundled one), flown, then deleted.
    let custom = dir.join("heavier.toml");
    let text = rotorsim::model::UH60A_TOML.replacen("mass_kg = 7438.9", "mass_kg = 7638.9", 1);
    assert_ne!(text, rotorsim::model::UH60A_TOML);
    std::fs::write(&custom, &text).expect("write config");
    let run = dir.join("run.csv");
    let run_s = run.to_str().expect("utf8");
    let (ok, out, err) = rotorsim(&[
        "simulate",
        "--config",
        custom.to_str().expect("utf8"),
        "--duration",
        "1",
        "--out",
        run_s,
    ]);
    assert!(ok, "{out}{err}");
    std::fs::remove_file(&custom).expect("delete config");
    let replay = |run: &str, frames: &str, extra: &[&str]| {
        let mut args = vec![
            "replay", run, "--out", frames, "--fps", "2", "--width", "160", "--height", "120",
        ];
        args.extend_from_slice(extra);
        rotorsim(&args)
    };
    // The recording carries the text: it re-simulates bit for bit without the file.
    let f1 = dir.join("f1");
    let (ok, out, err) = replay(run_s, f1.to_str().expect("utf8"), &[]);
    assert!(ok && err.contains("verified"), "{out}{err}");
    // --config still names the model: the bundled file is another model, refused as before.
    let bundled = dir.join("bundled.toml");
    std::fs::write(&bundled, rotorsim::model::UH60A_TOML).expect("write");
    let f2 = dir.join("f2");
    let (ok, _, err) = replay(
        run_s,
        f2.to_str().expect("utf8"),
        &["--config", bundled.to_str().expect("utf8")],
    );
    assert!(!ok && err.contains("--from-states"), "{err}");
    // A recording from before rotorsim kept the text (its line removed) falls back to the
    // bundled file, which is not the model that flew: refused, naming the way out.
    let old = dir.join("old.csv");
    let recorded = std::fs::read_to_string(&run).expect("read");
    let without: String = recorded
        .lines()
        .filter(|l| !l.starts_with("# model_config_toml = "))
        .map(|l| format!("{l}\n"))
        .collect();
    assert!(without.len() < recorded.len());
    std::fs::write(&old, without).expect("write");
    let f3 = dir.join("f3");
    let (ok, _, err) = replay(old.to_str().expect("utf8"), f3.to_str().expect("utf8"), &[]);
    assert!(!ok && err.contains("pass the same --config"), "{err}");
}

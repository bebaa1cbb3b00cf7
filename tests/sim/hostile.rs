//! The hostile-input pass (issue 12): one test per class of fault and per instance found —
//! data loss, silent wrong results, physics outside the model's validity, panics, unbounded
//! resources, messages, set-up. Each failed before its fix; each runs the real binary or the
//! library as a user would. No tolerance here: every check is exact.

use std::path::Path;
use std::process::{Command, Stdio};

use crate::common::{Scratch, rotorsim};

use rotorsim::record::Recording;

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// `rotorsim analyze --axis roll --input RUN --out OUT`.
fn analyze_input(run: &Path, out: &Path) -> (bool, String, String) {
    rotorsim(&[
        "analyze",
        "--axis",
        "roll",
        "--input",
        s(run),
        "--out",
        s(out),
    ])
}

fn simulate(out: &Path, extra: &[&str]) -> (bool, String, String) {
    let mut args = vec!["simulate", "--out", s(out)];
    if !extra.contains(&"--duration") {
        args.extend(["--duration", "1"]);
    }
    args.extend_from_slice(extra);
    rotorsim(&args)
}

// --- 1. Data loss -------------------------------------------------------------------------

#[test]
fn a_recording_is_never_replaced_without_force() {
    let d = Scratch::new("overwrite");
    let run = d.join("run.csv");
    std::fs::write(&run, "an earlier run\n").expect("write");
    let (ok, _, err) = simulate(&run, &[]);
    assert!(!ok);
    assert!(err.contains("exists") && err.contains("--force"), "{err}");
    assert_eq!(
        std::fs::read_to_string(&run).expect("read"),
        "an earlier run\n"
    );
    let (ok, _, err) = simulate(&run, &["--force"]);
    assert!(ok, "{err}");
    assert!(
        Recording::read(&run)
            .expect("readable")
            .incomplete()
            .is_none()
    );
    // Written beside it and renamed into place: no partial file is left behind.
    assert!(!d.join("run.csv.partial").exists());
}

#[test]
fn rating_a_recording_cut_mid_line_keeps_it_readable() {
    let d = Scratch::new("rate-cut");
    let run = d.join("run.csv");
    assert!(simulate(&run, &[]).0);
    // A crash: the file ends inside a data row (cut 1,000 bytes before the end marker).
    let text = std::fs::read_to_string(&run).expect("read");
    let cut = text.rfind("# end").expect("end marker") - 1000;
    std::fs::write(&run, &text[..cut]).expect("cut");
    let rows_before = Recording::read(&run).expect("cut file reads").rows.len();
    let (ok, _, err) = rotorsim(&[
        "rate",
        s(&run),
        "--scale",
        "iai",
        "--value",
        "3",
        "--comment",
        "nan",
    ]);
    assert!(ok, "{err}");
    let r = Recording::read(&run).expect("still readable after the rating");
    assert_eq!(r.rows.len(), rows_before);
    assert_eq!(r.ratings(), vec!["scale=iai value=3 comment=nan"]);
}

#[test]
fn an_unfinished_runs_partial_file_is_never_overwritten_unasked() {
    let d = Scratch::new("partial-kept");
    let run = d.join("run.csv");
    let partial = d.join("run.csv.partial");
    std::fs::write(&partial, "a crashed run's data\n").expect("write");
    let (ok, _, err) = simulate(&run, &[]);
    assert!(!ok);
    assert!(
        err.contains("unfinished run") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(&partial).expect("kept"),
        "a crashed run's data\n"
    );
    assert!(simulate(&run, &["--force"]).0);
    assert!(!partial.exists() && run.exists());
}

#[test]
fn rating_keeps_a_whole_last_row_that_lacks_its_newline() {
    let d = Scratch::new("rate-whole");
    let run = d.join("run.csv");
    assert!(simulate(&run, &[]).0);
    let text = std::fs::read_to_string(&run).expect("read");
    // Killed between the row and its newline: the row is whole and the reader keeps it.
    let cut = text.rfind("\n# end").expect("end marker");
    std::fs::write(&run, &text[..cut]).expect("cut");
    let rows = Recording::read(&run).expect("reads").rows.len();
    let (ok, _, err) = rotorsim(&["rate", s(&run), "--scale", "iai", "--value", "4"]);
    assert!(ok, "{err}");
    let r = Recording::read(&run).expect("still readable");
    assert_eq!(r.rows.len(), rows, "the whole row is kept");
    assert_eq!(r.ratings().len(), 1);
}

/// A file being written holds its writer's lock, from its creation until it is renamed into
/// place: a rating given meanwhile (of the `.partial`, or of the name it will replace), or a
/// --force run onto the same name, is refused and leaves the bytes as they are. Before the
/// lock, the rating could cut what the writer added between its read and its truncation, a
/// rating of the name was silently lost with the file the run replaced, and the --force run
/// emptied the other run's `.partial`. The writer is a real `simulate --realtime`.
#[test]
fn a_file_being_recorded_is_neither_rated_nor_overwritten() {
    let d = Scratch::new("locked");
    let run = d.join("run.csv");
    assert!(simulate(&run, &[]).0);
    let before = std::fs::read(&run).expect("read");
    // A second run recording over the same name, in real time (about 6 s).
    let mut writer = Command::new(env!("CARGO_BIN_EXE_rotorsim"))
        .args([
            "simulate",
            "--duration",
            "6",
            "--realtime",
            "--force",
            "--out",
            s(&run),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn");
    let partial = d.join("run.csv.partial");
    let t0 = std::time::Instant::now();
    while std::fs::metadata(&partial).map_or(true, |m| m.len() == 0) {
        assert!(t0.elapsed().as_secs() < 30, "the writer never started");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let (ok, _, err) = rotorsim(&["rate", s(&run), "--scale", "iai", "--value", "4"]);
    assert!(!ok, "rated a name being recorded over");
    assert!(
        err.contains("run.csv.partial") && err.contains("recording over it"),
        "{err}"
    );
    assert_eq!(std::fs::read(&run).expect("read"), before);
    let (ok, _, err) = rotorsim(&["rate", s(&partial), "--scale", "iai", "--value", "4"]);
    assert!(!ok, "rated a file being written");
    assert!(err.contains("recording into it now"), "{err}");
    let (ok, _, err) = simulate(&run, &["--force"]);
    assert!(!ok, "forced over a .partial being written");
    assert!(
        err.contains("run.csv.partial") && err.contains("being written"),
        "{err}"
    );
    let status = writer.wait().expect("wait");
    assert!(status.success(), "the writer was disturbed");
    // The writer's run is whole, and now it can be rated.
    let r = Recording::read(&run).expect("reads");
    assert!(r.incomplete().is_none() && r.ratings().is_empty());
    let (ok, _, err) = rotorsim(&["rate", s(&run), "--scale", "iai", "--value", "4"]);
    assert!(ok, "{err}");
    assert_eq!(Recording::read(&run).expect("reads").ratings().len(), 1);
}

// --- 2. Silent wrong results --------------------------------------------------------------

#[test]
fn a_run_flown_on_a_course_file_is_scored_against_that_file() {
    let d = Scratch::new("course-file");
    // The bundled remask with a heading tolerance no flight meets (0.01°/0.02°).
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/courses/vertical_remask.toml"
    ))
    .expect("course");
    let tight = text.replacen(
        "desired = 10.0\nadequate = 15.0",
        "desired = 0.01\nadequate = 0.02",
        1,
    );
    assert_ne!(
        tight, text,
        "the heading tolerance moved in the course file"
    );
    let course = d.join("tight.toml");
    std::fs::write(&course, &tight).expect("write");
    let run = d.join("run.csv");
    let (ok, flown, err) = rotorsim(&["autopilot", "--course", s(&course), "--out", s(&run)]);
    assert!(ok, "{err}");
    assert!(flown.contains("overall: not_adequate"), "{flown}");
    // Later, with the course file gone: the score comes from the course recorded in the run.
    std::fs::remove_file(&course).expect("rm");
    let (ok, later, err) = rotorsim(&["score", s(&run)]);
    assert!(ok, "{err}");
    assert!(later.contains("overall: not_adequate"), "{later}");
    // Against the bundled course on purpose: allowed, and said.
    let (ok, bundled, err) = rotorsim(&["score", s(&run), "--course", "vertical-remask"]);
    assert!(ok, "{err}");
    assert!(err.contains("not the course the run was flown on"), "{err}");
    assert!(!bundled.contains("overall: not_adequate"), "{bundled}");
    // And the replay's verification rebuilds the same airfield: no false divergence.
    let r = Recording::read(&run).expect("read");
    r.verify(&rotorsim::model::Helicopter::uh60a())
        .expect("bit-for-bit on the recorded course");
}

#[test]
fn a_recording_without_its_end_marker_is_reported_incomplete() {
    let d = Scratch::new("no-end");
    let run = d.join("run.csv");
    assert!(simulate(&run, &[]).0);
    let text = std::fs::read_to_string(&run).expect("read");
    // Killed at a line end: every row whole, the end marker missing.
    std::fs::write(&run, &text[..text.rfind("# end").expect("end")]).expect("cut");
    let r = Recording::read(&run).expect("reads");
    assert!(
        r.incomplete()
            .expect("incomplete")
            .contains("no end marker")
    );
    let (_, _, err) = rotorsim(&["score", s(&run)]);
    assert!(err.contains("incomplete"), "{err}");
}

#[test]
fn inputs_beyond_travel_are_recorded_as_applied() {
    let d = Scratch::new("clamp");
    let run = d.join("run.csv");
    let (ok, _, err) = simulate(
        &run,
        &[
            "--input",
            "step",
            "--axis",
            "collective",
            // The largest amplitude accepted: trim + 100 % is beyond the travel.
            "--amplitude-pct",
            "100",
            "--input-start-s",
            "0.1",
        ],
    );
    assert!(ok, "{err}");
    let r = Recording::read(&run).expect("read");
    let top = r
        .rows
        .iter()
        .map(|row| row.inputs.collective_pct)
        .fold(0.0, f64::max);
    assert_eq!(
        top, 100.0,
        "the model clamps at 100 %; the recording must say 100 %"
    );
}

#[test]
fn non_finite_numbers_are_refused_on_every_option() {
    for args in [
        &["replay", "run.csv", "--out", "x", "--start", "nan"][..],
        &["replay", "run.csv", "--out", "x", "--end=NaN"][..],
        &["trim", "--speeds", "inf"][..],
        &["simulate", "--out", "x.csv", "--duration", "-inf"][..],
    ] {
        let (ok, _, err) = rotorsim(args);
        assert!(!ok, "{args:?}");
        assert!(err.contains("not a finite number"), "{args:?}: {err}");
    }
}

#[test]
fn score_csv_is_csv() {
    let d = Scratch::new("score-csv");
    let run = d.join("run.csv");
    let (ok, _, err) = rotorsim(&["autopilot", "--out", s(&run)]);
    assert!(ok, "{err}");
    let (ok, out, err) = rotorsim(&["score", s(&run), "--format", "csv"]);
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(
        lines[0],
        "criterion,desired,adequate,worst,at_s,result,unit"
    );
    assert!(lines.iter().all(|l| l.split(',').count() == 7), "{out}");
    assert!(lines.last().expect("rows").starts_with("overall,"));
}

// --- 3. Physics outside the model's validity ----------------------------------------------

#[test]
fn a_run_that_leaves_the_validity_envelope_stops_there_and_keeps_its_data() {
    let d = Scratch::new("envelope");
    let run = d.join("run.csv");
    // The case: the bare airframe diverges after an 80 kt longitudinal doublet.
    let (ok, _, err) = rotorsim(&[
        "simulate",
        "--model",
        "thesis",
        "--speed",
        "80",
        "--input",
        "doublet",
        "--axis",
        "lon",
        "--amplitude-pct",
        "10",
        "--duration",
        "600",
        "--out",
        s(&run),
    ]);
    assert!(!ok);
    assert!(err.contains("validity envelope at t = "), "{err}");
    let r = Recording::read(&run).expect("the data up to the exit is kept");
    let end = r.end.clone().expect("end marker");
    assert!(end.starts_with("stopped"), "{end}");
    let last = r.rows.last().expect("rows").state.time;
    assert!(last > 5.0 && last < 600.0, "stopped at {last} s");
    // Every recorded state is inside the envelope: yaw rates stay physical.
    let worst = r
        .rows
        .iter()
        .map(|row| row.state.angular_velocity_body.norm())
        .fold(0.0, f64::max);
    assert!(worst <= 200f64.to_radians(), "{worst} rad/s recorded");
}

// --- 4. Panics ----------------------------------------------------------------------------

#[test]
fn a_closed_stdout_ends_quietly() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rotorsim"))
        .args(["trim", "--format", "csv"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    // `| head -0`: the reader goes away before anything is read.
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("wait");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(out.status.success(), "{err}");
}

/// A full stdout (`rotorsim trim > /dev/full`) said only "No space left on device". Each way
/// to stdout (a table in each format, the `outln!` and `out!` of a report, clap's help and
/// version) says it was stdout, from the write's own error rather than from a guess at an
/// error without context.
#[cfg(unix)]
#[test]
fn a_full_stdout_is_named() {
    let runs: [&[&str]; 7] = [
        &["trim", "--speeds", "0"],
        &["trim", "--speeds", "0", "--format", "json"],
        &["trim", "--speeds", "0", "--format", "csv"],
        &["linearize", "--speed", "0", "--format", "json"],
        &["linearize", "--speed", "0"],
        &["--help"],
        &["--version"],
    ];
    for args in runs {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full");
        let out = Command::new(env!("CARGO_BIN_EXE_rotorsim"))
            .args(args)
            .stdout(full)
            .output()
            .expect("run");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success()
                && err.contains("error: cannot write to stdout: No space left on device"),
            "{args:?}: {err}"
        );
    }
}

/// The bundled vertical-remask course's text.
fn remask_course() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/courses/vertical_remask.toml"
    ))
    .expect("course")
}

/// `rotorsim autopilot` on the course `text` (written to `d/name`): success and stderr.
fn autopilot_on(d: &Scratch, name: &str, text: &str) -> (bool, String) {
    let course = d.join(name);
    std::fs::write(&course, text).expect("write");
    let (ok, _, err) = rotorsim(&[
        "autopilot",
        "--course",
        s(&course),
        "--out",
        s(&d.join("r.csv")),
    ]);
    assert!(!err.contains("panicked"), "{err}");
    (ok, err)
}

#[test]
fn a_course_marker_at_infinity_is_an_error_naming_the_key() {
    let d = Scratch::new("inf-marker");
    let text = remask_course();
    let i = text.find("[[markers]]").expect("a marker");
    let j = i + text[i..].find("ground_ned_m = [").expect("marker position") + 16;
    let (ok, err) = autopilot_on(
        &d,
        "inf.toml",
        &format!("{}inf, {}", &text[..j], &text[j..]),
    );
    assert!(!ok);
    assert!(
        err.contains("markers[") && err.contains("must be finite"),
        "{err}"
    );
}

/// A course whose start hover has its wheels on, in or (at 0.5 m) too close to the ground was
/// a trim failure that did not say which number to change.
#[test]
fn a_course_start_on_the_ground_is_an_error_naming_the_key() {
    let d = Scratch::new("ground-start");
    let text = remask_course();
    let i = text.find("[start]").expect("a start");
    let j = i + text[i..].find("wheel_height_m = ").expect("start height") + 17;
    let k = j + text[j..]
        .find(|c: char| c.is_whitespace())
        .expect("end of value");
    let at = |h: &str| format!("{}{h}{}", &text[..j], &text[k..]);
    for bad in ["0.0", "-3.0"] {
        let (ok, err) = autopilot_on(&d, "start.toml", &at(bad));
        assert!(!ok, "{bad}");
        assert!(
            err.contains("start.wheel_height_m") && err.contains("above the ground"),
            "{bad}: {err}"
        );
    }
    // Above the ground but too low for the hover's nose-up attitude: the trim says which
    // wheel is down and which number to raise.
    let (ok, err) = autopilot_on(&d, "low.toml", &at("0.5"));
    assert!(!ok);
    assert!(
        err.contains("tail wheel touches the ground") && err.contains("start.wheel_height_m"),
        "{err}"
    );
}

// --- 5. Unbounded resources ---------------------------------------------------------------

#[test]
fn oversized_and_binary_files_are_refused_unread() {
    let d = Scratch::new("big");
    // A 2 GB sparse "recording" costs no disk and must cost no memory either.
    let big = d.join("big.csv");
    std::fs::File::create(&big)
        .and_then(|f| f.set_len(rotorsim::io::files::RECORDING_LIMIT + 1))
        .expect("sparse file");
    let (ok, _, err) = rotorsim(&["score", s(&big)]);
    assert!(!ok);
    assert!(err.contains("larger than") && err.len() < 400, "{err}");
    // A 4 kB NUL file as a parameter file: named as binary, not echoed.
    let nul = d.join("nul.toml");
    std::fs::write(&nul, vec![0u8; 4096]).expect("write");
    let (ok, _, err) = rotorsim(&["trim", "--config", s(&nul)]);
    assert!(!ok);
    assert!(err.contains("not a text file") && err.len() < 400, "{err}");
    // /dev/zero as a course: read at most the limit, then refused.
    let (ok, _, err) = rotorsim(&[
        "autopilot",
        "--course",
        "/dev/zero",
        "--out",
        s(&d.join("r.csv")),
    ]);
    assert!(!ok);
    assert!(err.contains("/dev/zero") && err.len() < 400, "{err}");
}

#[test]
fn a_recording_header_never_names_a_file_to_read() {
    let d = Scratch::new("header-course");
    let run = d.join("run.csv");
    assert!(simulate(&run, &[]).0);
    let text = std::fs::read_to_string(&run).expect("read");
    std::fs::write(
        &run,
        text.replacen("# course = none", "# course = /dev/zero", 1),
    )
    .expect("write");
    let (ok, _, err) = rotorsim(&["score", s(&run)]);
    assert!(!ok);
    assert!(err.contains("/dev/zero") && err.len() < 600, "{err}");
}

#[test]
fn runs_beyond_what_can_be_read_back_are_refused_up_front() {
    let d = Scratch::new("huge");
    let run = d.join("run.csv");
    let (ok, _, err) = simulate(&run, &["--duration", "1e5"]);
    assert!(!ok);
    assert!(err.contains("MB") && err.contains("shorten"), "{err}");
    assert!(!run.exists() && !d.join("run.csv.partial").exists());
    let (ok, _, err) = rotorsim(&[
        "analyze",
        "--axis",
        "roll",
        "--out",
        s(&d.join("a")),
        "--sweep-s",
        "1e6",
    ]);
    assert!(!ok);
    assert!(err.contains("longer than"), "{err}");
}

// --- 6. Messages --------------------------------------------------------------------------

#[test]
fn negative_numbers_are_values() {
    let (ok, _, err) = rotorsim(&["trim", "--speeds", "-10,0"]);
    assert!(!ok);
    assert!(err.contains("-10") && err.contains("0..150"), "{err}");
    let (ok, out, err) = rotorsim(&["trim", "--speeds", "0", "--climb-fpm", "-500"]);
    assert!(ok, "{err}");
    assert_eq!(out.lines().count(), 2);
}

// --- 7. Set-up ----------------------------------------------------------------------------

#[test]
fn no_test_writes_to_the_system_temp_dir() {
    // Every test scratch is a `common::Scratch` under target/tmp (CARGO_TARGET_TMPDIR),
    // removed when its test passes.
    let mut offenders = Vec::new();
    for dir in [
        "tests/sim",
        "tests/render",
        "tests/benches",
        "tests/examples",
        "tests/support",
    ] {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
        for e in std::fs::read_dir(&dir).expect("tests dir") {
            let p = e.expect("entry").path();
            let text = std::fs::read_to_string(&p).unwrap_or_default();
            if text.contains(concat!("env::", "temp_dir")) || text.contains(concat!("\"/", "tmp")) {
                offenders.push(p);
            }
        }
    }
    assert!(offenders.is_empty(), "{offenders:?}");
}

/// `--out /dev/null` (or a pipe) must be written in place: the `.partial` + rename of a
/// regular output would replace the device with a file (it did, run as root, in this
/// session: every later `2>/dev/null` then wrote into a file). A FIFO stands in for the
/// device here; the run needs no `--force`, and the FIFO is still one afterwards.
#[cfg(unix)]
#[test]
fn a_device_or_pipe_output_is_written_in_place_never_replaced() {
    use std::io::Read;
    use std::os::unix::fs::FileTypeExt;
    let d = Scratch::new("fifo-out");
    let fifo = d.join("out.fifo");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo");
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut text = String::new();
            std::fs::File::open(&fifo)
                .expect("open the fifo")
                .read_to_string(&mut text)
                .expect("read");
            text
        })
    };
    let (ok, _, err) = rotorsim(&[
        "simulate",
        "--duration",
        "1",
        "--out",
        fifo.to_str().expect("path"),
    ]);
    assert!(ok, "{err}");
    let text = reader.join().expect("reader");
    assert!(
        text.ends_with("# end = complete rows=256\n"),
        "{}",
        &text[text.len().saturating_sub(200)..]
    );
    let kind = std::fs::metadata(&fifo).expect("still there").file_type();
    assert!(kind.is_fifo(), "the pipe was replaced: {kind:?}");
    assert!(!d.join("out.fifo.partial").exists());
    // `autopilot` scores a course by reading its recording back: to a device it flies,
    // records and says why there is no score (it failed after the flight).
    let (ok, out, err) = rotorsim(&[
        "autopilot",
        "--course",
        "hover",
        "--max-duration-s",
        "2",
        "--out",
        "/dev/null",
    ]);
    assert!(ok && out.contains("recorded 2.00 s"), "{out}{err}");
    assert!(
        err.contains("no score") && err.contains("rotorsim score"),
        "{err}"
    );
}

/// `cue` wrote NaN cues and reported `within_limits: true` for a recording with an absurd
/// value or without its `dt_s` line, and replaced its own input when the recording was a file
/// it writes into `--out` (found by a hostile-input pass, 2026-12-17).
#[test]
fn cue_refuses_non_finite_washouts_a_missing_step_and_its_own_input() {
    let d = Scratch::new("cue-hostile");
    let run = d.join("run.csv");
    assert!(simulate(&run, &[]).0);
    let text = std::fs::read_to_string(&run).expect("read");
    // No dt_s line: every reader refuses it, naming the line.
    let nodt = d.join("nodt.csv");
    let without: String = text
        .split_inclusive('\n')
        .filter(|l| !l.starts_with("# dt_s"))
        .collect();
    std::fs::write(&nodt, without).expect("write");
    let (ok, _, err) = rotorsim(&["cue", s(&nodt), "--out", s(&d.join("c1"))]);
    assert!(!ok && err.contains("dt_s"), "{err}");
    // 1e300 m/s in one row: the washout diverges; nothing is written.
    let header = text
        .lines()
        .find(|l| l.starts_with("time_s"))
        .expect("header");
    let col = header.split(',').position(|c| c == "u_m_s").expect("u");
    let mut seen = 0;
    let big: String = text
        .split_inclusive('\n')
        .map(|l| {
            if !l.starts_with('#') && !l.starts_with("time_s") {
                seen += 1;
                if seen == 5 {
                    let mut cells: Vec<String> =
                        l.trim_end().split(',').map(String::from).collect();
                    cells[col] = "1e300".into();
                    return cells.join(",") + "\n";
                }
            }
            l.to_string()
        })
        .collect();
    let bigf = d.join("big.csv");
    std::fs::write(&bigf, big).expect("write");
    let (ok, _, err) = rotorsim(&["cue", s(&bigf), "--out", s(&d.join("c2"))]);
    assert!(!ok && err.contains("non-finite"), "{err}");
    assert!(!d.join("c2").join("cues.csv").exists());
    // The recording is the cues.csv of --out: refused, the recording kept.
    let own = d.join("c3");
    std::fs::create_dir_all(&own).expect("dir");
    std::fs::write(own.join("cues.csv"), &text).expect("write");
    let (ok, _, err) = rotorsim(&["cue", s(&own.join("cues.csv")), "--out", s(&own)]);
    assert!(!ok && err.contains("choose another output folder"), "{err}");
    assert_eq!(
        std::fs::read_to_string(own.join("cues.csv")).expect("kept"),
        text
    );
}

/// A file where an output folder should be was reported as the OS's "File exists (os error
/// 17)" or "Not a directory (os error 20)"; a start height beyond any helicopter's ceiling
/// failed in the trim without naming the option.
#[test]
fn a_file_in_place_of_an_output_folder_and_a_start_in_the_stratosphere_are_named() {
    let d = Scratch::new("file-for-folder");
    let f = d.join("afile");
    std::fs::write(&f, "x").expect("write");
    let sub = f.join("sub");
    for args in [
        vec!["validate", "--out", s(&f)],
        vec!["validate", "--out", s(&sub)],
        vec!["trim", "--speeds", "0", "--plot", s(&f)],
        vec!["batch", "--runs", "1", "--out", s(&f)],
    ] {
        let (ok, _, err) = rotorsim(&args);
        assert!(
            !ok && err.contains("is a file, not a folder") && err.contains(s(&f)),
            "{args:?}: {err}"
        );
    }
    assert_eq!(std::fs::read_to_string(&f).expect("kept"), "x");
    #[cfg(unix)]
    for dir in ["/dev/null", "/dev/null/x"] {
        let (ok, _, err) = rotorsim(&["trim", "--speeds", "0", "--plot", dir]);
        assert!(
            !ok && err.contains("/dev/null is a file, not a folder"),
            "{err}"
        );
    }
    let (ok, _, err) = rotorsim(&[
        "simulate",
        "--altitude-m",
        "1e7",
        "--out",
        s(&d.join("high.csv")),
    ]);
    assert!(
        !ok && err.contains("--altitude-m") && err.contains("6000"),
        "{err}"
    );
}

/// `score --plot DIR` and `analyze --input` wrote their outputs over the recording they read
/// when it lay where they write (`score run/score.png --plot run`, `analyze --input
/// out/records/sweep_0.csv --out out`): refused now, the recording kept; a recording merely
/// kept in the folder is read.
#[test]
fn a_report_never_replaces_the_recording_it_reads() {
    let d = Scratch::new("report-over-input");
    let run = d.join("run.csv");
    let (ok, _, err) = rotorsim(&["simulate", "--duration", "2", "--out", s(&run)]);
    assert!(ok, "{err}");
    let text = std::fs::read_to_string(&run).expect("run");
    let plots = d.join("plots");
    std::fs::create_dir_all(&plots).expect("dir");
    let own = plots.join("score.png");
    std::fs::write(&own, &text).expect("write");
    let (ok, _, err) = rotorsim(&["score", s(&own), "--course", "hover", "--plot", s(&plots)]);
    assert!(!ok && err.contains("choose another output folder"), "{err}");
    assert_eq!(std::fs::read_to_string(&own).expect("kept"), text);
    let out = d.join("hq");
    std::fs::create_dir_all(&out).expect("dir");
    let rec = out.join("report.md");
    std::fs::write(&rec, &text).expect("write");
    let analyze = |input: &std::path::Path| {
        rotorsim(&[
            "analyze",
            "--axis",
            "roll",
            "--input",
            s(input),
            "--out",
            s(&out),
        ])
    };
    let (ok, _, err) = analyze(&rec);
    assert!(!ok && err.contains("choose another output folder"), "{err}");
    assert_eq!(std::fs::read_to_string(&rec).expect("kept"), text);
    // A recording kept in the folder under a name the report does not write is fine.
    let kept = out.join("run.csv");
    std::fs::write(&kept, &text).expect("write");
    let (ok, _, err) = analyze(&kept);
    assert!(ok, "{err}");
    assert_eq!(std::fs::read_to_string(&kept).expect("kept"), text);
}

/// `validate` took a malformed parameter file and the condition options and exited 0 (the
/// file's error was a failed case in the report; the options were ignored); `batch` exited 0
/// with every run failing on a bad file, and `batch --force` with fewer runs left the earlier
/// study's recordings beside the new summary (hostile-input pass, 2026-12-17).
#[test]
fn validate_and_batch_refuse_bad_input_up_front_and_force_replaces_a_whole_study() {
    let d = Scratch::new("validate-batch-hostile");
    let bad = d.join("bad.toml");
    std::fs::write(&bad, "x = [").expect("write");
    let (ok, _, err) = rotorsim(&["validate", "--out", s(&d.join("v")), "--config", s(&bad)]);
    assert!(
        !ok && err.contains("bad.toml") && err.contains("line 1"),
        "{err}"
    );
    let (ok, _, err) = rotorsim(&["validate", "--out", s(&d.join("v")), "--weight-kg", "5000"]);
    assert!(
        !ok && err.contains("--weight-kg") && err.contains("own condition"),
        "{err}"
    );
    let (ok, _, err) = rotorsim(&[
        "batch",
        "--out",
        s(&d.join("b0")),
        "--runs",
        "2",
        "--config",
        s(&bad),
    ]);
    assert!(!ok && err.contains("bad.toml"), "{err}");
    assert!(!d.join("b0").join("summary.csv").exists());
    let study = d.join("b");
    let (ok, _, err) = rotorsim(&["batch", "--out", s(&study), "--runs", "3"]);
    assert!(ok, "{err}");
    assert!(study.join("run-002.csv").exists());
    // A replacement that fails keeps what it has not replaced: with its summary unwritable
    // (a folder in the way) the earlier study's third run is still there.
    std::fs::remove_file(study.join("summary.csv")).expect("remove");
    std::fs::create_dir(study.join("summary.csv")).expect("folder");
    let (ok, _, err) = rotorsim(&["batch", "--out", s(&study), "--runs", "2", "--force"]);
    assert!(!ok && err.contains("summary.csv"), "{err}");
    assert!(study.join("run-002.csv").exists());
    std::fs::remove_dir(study.join("summary.csv")).expect("remove");
    // Runs without a summary (a study cut short) are an earlier study too.
    let (ok, _, err) = rotorsim(&["batch", "--out", s(&study), "--runs", "2"]);
    assert!(
        !ok && err.contains("3 run-NNN.csv recordings") && err.contains("--force"),
        "{err}"
    );
    let (ok, _, err) = rotorsim(&["batch", "--out", s(&study), "--runs", "2", "--force"]);
    assert!(ok, "{err}");
    assert!(study.join("run-001.csv").exists() && !study.join("run-002.csv").exists());
    // A run killed mid-study leaves its .partial: an earlier study too (it failed that run
    // and exited 0); --force replaces it.
    let fresh = d.join("b2");
    std::fs::create_dir_all(&fresh).expect("dir");
    std::fs::write(fresh.join("run-001.csv.partial"), "a killed run's rows\n").expect("write");
    let (ok, _, err) = rotorsim(&["batch", "--out", s(&fresh), "--runs", "2"]);
    assert!(
        !ok && err.contains("1 unfinished run-NNN.csv.partial") && err.contains("--force"),
        "{err}"
    );
    let (ok, out, err) = rotorsim(&["batch", "--out", s(&fresh), "--runs", "2", "--force"]);
    assert!(ok && out.contains("failed 0"), "{out}{err}");
    assert!(fresh.join("run-001.csv").exists() && !fresh.join("run-001.csv.partial").exists());
}

/// `analyze --input` read a recording cut short without saying so (every other reader warns).
#[test]
fn analyze_warns_of_an_incomplete_input_recording() {
    let d = Scratch::new("analyze-cut");
    let run = d.join("run.csv");
    assert!(simulate(&run, &[]).0);
    let text = std::fs::read_to_string(&run).expect("read");
    std::fs::write(&run, &text[..text.len() - 200]).expect("cut");
    let (_, _, err) = analyze_input(&run, &d.join("a"));
    assert!(
        err.contains("warning") && err.contains("incomplete"),
        "{err}"
    );
}

/// Out-of-range test inputs were clamped or gave no input, silently; messages printed their
/// cause twice, a wall of digits for 1e308, or a range that is not the option's
/// (hostile-input pass, 2026-12-17).
#[test]
fn test_input_ranges_are_checked_and_messages_say_things_once() {
    let d = Scratch::new("messages");
    let out = d.join("x.csv");
    for (opt, v) in [
        ("--amplitude-pct", "1e9"),
        ("--input-width-s", "0"),
        ("--input-width-s", "-1"),
        ("--input-start-s", "1e308"),
    ] {
        let (ok, _, err) = simulate(&out, &["--input", "doublet", opt, v]);
        assert!(!ok && err.contains(opt), "{opt} {v}: {err}");
        assert!(err.len() < 300, "{err}");
    }
    for (opt, v) in [("--amplitude-pct", "0"), ("--w-max", "1e308")] {
        let (ok, _, err) = rotorsim(&[
            "analyze",
            "--axis",
            "roll",
            opt,
            v,
            "--out",
            s(&d.join("a")),
        ]);
        assert!(
            !ok && err.contains("invalid sweep") && err.len() < 300,
            "{opt} {v}: {err}"
        );
    }
    let (ok, _, err) = rotorsim(&[
        "simulate",
        "--speed",
        "150",
        "--weight-kg",
        "12000",
        "--density-altitude-ft",
        "20000",
        "--duration",
        "1",
        "--out",
        s(&out),
    ]);
    assert!(
        !ok && err.matches("trim did not converge").count() == 1,
        "{err}"
    );
    let missing = d.join("missing.toml");
    let (ok, _, err) = rotorsim(&["batch", s(&missing), "--out", s(&d.join("b"))]);
    assert!(!ok && err.matches("missing.toml").count() == 1, "{err}");
    assert!(simulate(&out, &["--force"]).0);
    let (ok, _, err) = rotorsim(&["rate", s(&out), "--scale", "iai", "--value", "300"]);
    assert!(!ok && err.contains("1..=10"), "{err}");
}

/// A study's `max_duration_s = 3600` passed the study's own check and was then refused by the
/// recording-size check; `analyze --input` of a recording without an input on the axis exited
/// 0 with no metrics and said why only in results.json.
#[test]
fn a_study_too_long_to_record_and_an_unanalysable_input_say_why() {
    let d = Scratch::new("study-analyze-why");
    let study = d.join("long.toml");
    std::fs::write(
        &study,
        "[study]\nname = \"x\"\ncourse = \"vertical-remask\"\nruns = 2\nseed = 1\nmax_duration_s = 3600\n",
    )
    .expect("write");
    let (ok, _, err) = rotorsim(&["batch", s(&study), "--out", s(&d.join("b"))]);
    assert!(
        !ok && err.contains("max_duration_s") && err.contains("3000"),
        "{err}"
    );
    let run = d.join("run.csv");
    assert!(simulate(&run, &["--duration", "20"]).0);
    let (_, out, err) = analyze_input(&run, &d.join("a"));
    assert!(
        out.contains("no bandwidth metrics") && out.contains("coherence"),
        "{out}{err}"
    );
}

/// `--fgfs-out …?platform=…` was accepted and the platform ignored (FlightGear gets the
/// aircraft's own motion; only `--motion-out` washes out onto a platform).
#[test]
fn a_platform_on_the_flightgear_stream_is_refused() {
    let d = Scratch::new("fgfs-platform");
    let (ok, _, err) = simulate(
        &d.join("run.csv"),
        &["--fgfs-out", "udp://127.0.0.1:5500?platform=/nonexistent"],
    );
    assert!(!ok && err.contains("--motion-out only"), "{err}");
}

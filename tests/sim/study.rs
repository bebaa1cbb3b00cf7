//! Batch studies (`rotorsim batch`): results independent of `--jobs`, each summary row the
//! score of its own recording, a failing run a row with its error, the figure drawn from the
//! data, bad study files refused with the file and field named.
//!
//! No tolerances: the summaries are compared byte for byte, the scores value for value.

use std::path::Path;

use crate::common::{Scratch, rotorsim};

/// A three-run study of the bundled remask, turbulence and pilot varied.
const SMALL: &str = r#"
[study]
name = "small"
course = "vertical-remask"
runs = 3
seed = 7
[vary]
turbulence = ["none", "light"]
weight_kg = { min = 7000.0, max = 7600.0 }
pilot_speed_scale = { min = 0.9, max = 1.1 }
pilot_gain_scale = { min = 0.95, max = 1.05 }
"#;

/// The bundled parameter file without its `[sas]` section, written in `d`.
fn config_without_sas(d: &Scratch) -> std::path::PathBuf {
    let cfg = d.join("no-sas.toml");
    let bundled = rotorsim::model::UH60A_TOML;
    let cut = bundled.find("[sas]").expect("[sas] section");
    let rest = &bundled[cut + 5..];
    let next = rest.find("\n[").map_or(bundled.len(), |i| cut + 5 + i + 1);
    std::fs::write(&cfg, format!("{}{}", &bundled[..cut], &bundled[next..])).expect("write");
    cfg
}

/// `rotorsim batch STUDY --out OUT EXTRA…`.
fn batch(study: &Path, out: &Path, extra: &[&str]) -> (bool, String, String) {
    let mut args = vec![
        "batch",
        study.to_str().expect("path"),
        "--out",
        out.to_str().expect("path"),
    ];
    args.extend_from_slice(extra);
    rotorsim(&args)
}

fn column<'a>(header: &'a str, row: &'a str, name: &str) -> &'a str {
    let i = header
        .split(',')
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    row.split(',').nth(i).expect("field")
}

#[test]
fn a_study_gives_the_same_summary_for_any_jobs_and_each_row_is_its_recordings_score() {
    let d = Scratch::new("study-jobs");
    let study = d.join("small.toml");
    std::fs::write(&study, SMALL).expect("write study");
    let mut summaries = Vec::new();
    for jobs in ["1", "2"] {
        let out = d.join(format!("jobs{jobs}"));
        let (ok, stdout, stderr) = batch(&study, &out, &["--jobs", jobs]);
        assert!(ok, "{stderr}");
        assert!(stdout.contains("3 runs of 'vertical-remask'"), "{stdout}");
        // Off a terminal: whole lines, never a carriage return.
        assert!(
            !stderr.contains('\r') && stderr.contains("batch 100% 3/3 runs"),
            "{stderr}"
        );
        summaries.push(std::fs::read_to_string(out.join("summary.csv")).expect("summary"));
    }
    assert_eq!(summaries[0], summaries[1], "--jobs changed the results");
    // A run's draws are its own: the first two runs of a 2-run study are these two rows.
    let prefix = d.join("runs2");
    let (ok, _, stderr) = batch(&study, &prefix, &["--runs", "2"]);
    assert!(ok, "{stderr}");
    let two = std::fs::read_to_string(prefix.join("summary.csv")).expect("summary");
    assert!(summaries[0].starts_with(&two), "{two}");
    let lines: Vec<&str> = summaries[0].lines().collect();
    assert_eq!(lines.len(), 4, "a header and one row per run");
    let header = lines[0];
    for row in &lines[1..] {
        assert_eq!(column(header, row, "status"), "ok", "{row}");
        let file = d.join("jobs1").join(column(header, row, "recording"));
        let (ok, score, err) =
            rotorsim(&["score", file.to_str().expect("path"), "--format", "csv"]);
        assert!(ok, "{err}");
        // The manoeuvre's start and end are the scorer's, to the bit.
        let (ok, json, err) =
            rotorsim(&["score", file.to_str().expect("path"), "--format", "json"]);
        assert!(ok, "{err}");
        let json: serde_json::Value = serde_json::from_str(&json).expect("score json");
        for (col, key) in [("maneuver_start_s", "start_s"), ("maneuver_end_s", "end_s")] {
            let scored = json[key].as_f64().expect("every run here completes");
            let summary: f64 = column(header, row, col).parse().expect("a number");
            assert_eq!(summary.to_bits(), scored.to_bits(), "{col}: {row}");
        }
        for line in score.lines().skip(1) {
            let f: Vec<&str> = line.split(',').collect();
            if f[0] == "overall" {
                assert_eq!(column(header, row, "overall"), f[5]);
            } else {
                assert_eq!(
                    column(header, row, &format!("{}_worst", f[0])),
                    f[3],
                    "{line}"
                );
                assert_eq!(
                    column(header, row, &format!("{}_result", f[0])),
                    f[5],
                    "{line}"
                );
            }
        }
    }
    // The runs differ: the variations reach the flights.
    let worst: Vec<&str> = lines[1..]
        .iter()
        .map(|r| column(header, r, "heading_worst"))
        .collect();
    assert!(worst[0] != worst[1] && worst[1] != worst[2], "{worst:?}");

    // The figure: one strip per criterion with its shaded regions and a marker per run.
    let img = image::open(d.join("jobs1").join("summary.png"))
        .expect("png")
        .to_rgba8();
    let count = |c: [u8; 4]| img.pixels().filter(|p| p.0 == c).count();
    let shaded = [[215, 240, 215, 255], [255, 240, 190, 255]];
    for c in shaded {
        assert!(count(c) > 20_000, "region colour {c:?}: {} px", count(c));
    }
    // Marker interiors only: the limit lines share the marker colours but are at most two
    // pixels wide, so a pixel with the same colour two to either side is inside a marker.
    let (w, h) = img.dimensions();
    let mut interior = 0;
    for c in [[30, 150, 60, 255], [230, 140, 20, 255], [200, 40, 40, 255]] {
        for y in 0..h {
            for x in 2..w - 2 {
                if (x - 2..=x + 2).all(|k| img.get_pixel(k, y).0 == c) {
                    interior += 1;
                }
            }
        }
    }
    // 4 criteria x 3 runs, each a 9x9 marker (src/study/figure.rs: −4..4 px) whose 1 px black
    // edge leaves a 7x7 fill: 3 pixels a row with two fill pixels either side, 21 a marker.
    // Markers of close values may overlap in their strip; three quarters of the 12 x 21 must
    // be there (fewer than 9 whole markers fail).
    eprintln!("{interior} marker-interior pixels");
    assert!(
        interior * 4 >= 3 * (4 * 3 * 21),
        "{interior} marker-interior pixels"
    );

    // An earlier study is never replaced unasked.
    let (ok, _, err) = batch(&study, &d.join("jobs1"), &[]);
    assert!(
        !ok && err.contains("(summary.csv and 3 run-NNN.csv recordings)")
            && err.contains("--force"),
        "{err}"
    );
}

#[test]
fn a_run_that_cannot_fly_is_a_row_with_its_error() {
    let d = Scratch::new("study-fail");
    let study = d.join("heavy.toml");
    // 12 t at 19,000+ ft density altitude: the hover needs more than full collective.
    std::fs::write(
        &study,
        "[study]\nname = \"heavy\"\ncourse = \"vertical-remask\"\nruns = 2\nseed = 3\n[vary]\nweight_kg = { min = 11900.0, max = 12000.0 }\ndensity_altitude_ft = { min = 19000.0, max = 20000.0 }\n",
    )
    .expect("write");
    let out = d.join("out");
    // It replaces a study whose runs flew: their recordings go with it (the summary says
    // "no run, no file"; an earlier run-000.csv beside it would contradict that).
    let (ok, _, stderr) = rotorsim(&["batch", "--out", out.to_str().expect("path"), "--runs", "2"]);
    assert!(ok, "{stderr}");
    assert!(out.join("run-000.csv").exists() && out.join("run-001.csv").exists());
    let (ok, stdout, stderr) = batch(&study, &out, &["--force"]);
    assert!(ok, "a failing run does not abort the study: {stderr}");
    assert!(stdout.contains("failed 2"), "{stdout}");
    assert!(!out.join("run-000.csv").exists() && !out.join("run-001.csv").exists());
    let summary = std::fs::read_to_string(out.join("summary.csv")).expect("summary");
    let lines: Vec<&str> = summary.lines().collect();
    assert_eq!(lines.len(), 3);
    for row in &lines[1..] {
        assert_eq!(column(lines[0], row, "status"), "error");
        assert!(
            column(lines[0], row, "error").contains("cannot be trimmed"),
            "{row}"
        );
        assert_eq!(column(lines[0], row, "recording"), "", "no run, no file");
    }
}

#[test]
fn bad_study_files_name_the_file_and_field() {
    let d = Scratch::new("study-bad");
    for (text, expect) in [
        (
            "[study]\nname = \"x\"\ncourse = \"vertical-remask\"\nruns = 0\nseed = 1\n",
            "runs must be 1..=",
        ),
        (
            "[study]\nname = \"x\"\ncourse = \"vertical-remask\"\nruns = 2\nseed = 1\n[vary]\nturbulence = [\"gale\"]\n",
            "'gale' is not one of",
        ),
        (
            "[study]\nname = \"x\"\ncourse = \"vertical-remask\"\nruns = 2\nseed = 1\n[vary]\nweight_kg = { min = 8000.0, max = 7000.0 }\n",
            "[vary] weight_kg",
        ),
        (
            "[study]\nname = \"x\"\ncourse = \"vertical-remask\"\nruns = 2\nseed = 1\nwind = 3\n",
            "unknown field `wind`",
        ),
        (
            "[study]\nname = \"x\"\ncourse = \"no-such-course\"\nruns = 2\nseed = 1\n",
            "[study] course",
        ),
        (
            "[study]\nname = \"x\"\ncourse = \"hover\"\nruns = 2\nseed = 1\nmax_duration_s = nan\n",
            "[study] max_duration_s",
        ),
        (
            "[study]\nname = \"x\"\ncourse = \"hover\"\nruns = 2\nseed = 1\nsas = \"maybe\"\n",
            "unknown variant `maybe`",
        ),
        (
            "[study]\nname = \"x\"\ncourse = \"hover\"\nruns = 2\nseed = 1\nsas = \"on\"\n[vary]\nsas = [\"on\", \"off\"]\n",
            "[study] sas and [vary] sas both set",
        ),
        (
            "[study]\nname = \"x\"\ncourse = \"hover\"\nruns = 2\nseed = 1\n[vary]\nsas = \"on\"\n",
            "a [vary] key is a list",
        ),
    ] {
        let f = d.join("bad.toml");
        std::fs::write(&f, text).expect("write");
        let (ok, _, err) = batch(&f, &d.join("out"), &[]);
        assert!(!ok, "accepted: {text}");
        assert!(
            err.contains("bad.toml") && err.contains(expect),
            "{expect}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
}

/// The SAS in a study: `[study] sas`, overridden by `batch --sas`; each run's recording says
/// it (and replays with it), `summary.csv` has the setting in its `sas` column, and the runs
/// with the SAS differ from the runs without (the scripted pilot flies a different aircraft).
#[test]
fn a_study_flies_with_the_sas_its_file_or_the_command_sets() {
    let d = Scratch::new("study-sas");
    let study = d.join("sas.toml");
    std::fs::write(
        &study,
        "[study]\nname = \"sas\"\ncourse = \"vertical-remask\"\nruns = 1\nseed = 5\nsas = \"on\"\n",
    )
    .expect("write study");
    let mut rows = Vec::new();
    for (extra, expect) in [(None, "on"), (Some("off"), "off")] {
        let out = d.join(format!("out-{expect}"));
        let sas: Vec<&str> = extra.map(|s| ["--sas", s]).into_iter().flatten().collect();
        let (ok, _, stderr) = batch(&study, &out, &sas);
        assert!(ok, "{stderr}");
        let summary = std::fs::read_to_string(out.join("summary.csv")).expect("summary");
        let lines: Vec<&str> = summary.lines().collect();
        assert_eq!(column(lines[0], lines[1], "sas"), expect, "{summary}");
        assert_eq!(column(lines[0], lines[1], "status"), "ok", "{summary}");
        let run = out.join("run-000.csv");
        let text = std::fs::read_to_string(&run).expect("recording");
        assert_eq!(
            text.contains("# sas = on") && text.contains("sas_fade"),
            expect == "on",
            "the recording's SAS metadata and columns"
        );
        // The recording re-simulates bit for bit with the SAS it was flown with, not without.
        let rec = rotorsim::record::Recording::read(&run).expect("reads");
        let heli = |on: bool| {
            let mut p = rotorsim::model::HelicopterParams::uh60a();
            p.sas.as_mut().expect("[sas]").enabled = on;
            rotorsim::model::Helicopter::new(p)
        };
        rec.verify(&heli(expect == "on"))
            .expect("re-simulates bit for bit");
        assert!(rec.verify(&heli(expect != "on")).is_err());
        // Everything but the `sas` column: the SAS changed the flight.
        let i = lines[0].split(',').position(|h| h == "sas").expect("sas");
        let mut fields: Vec<&str> = lines[1].split(',').collect();
        fields.remove(i);
        rows.push(fields.join(","));
    }
    assert_ne!(rows[0], rows[1], "the SAS changed nothing in the run");
    // The SAS on (by the study file, or by --sas on over a study that does not set it) with
    // a parameter file that has no [sas]: refused once, before any run, naming who set it.
    let cfg = config_without_sas(&d);
    let plain = d.join("plain.toml");
    std::fs::write(
        &plain,
        "[study]\nname = \"plain\"\ncourse = \"vertical-remask\"\nruns = 1\nseed = 5\n",
    )
    .expect("write study");
    for (file, extra, who) in [
        (&study, None, "[study] sas = \"on\" in"),
        (&plain, Some("on"), "--sas on"),
    ] {
        let out = d.join("out-none");
        let mut args = vec!["--config", cfg.to_str().expect("path")];
        args.extend(extra.map(|s| ["--sas", s]).into_iter().flatten());
        let (ok, _, stderr) = batch(file, &out, &args);
        assert!(!ok, "a SAS study without [sas] flew");
        assert!(
            stderr.contains("no-sas.toml")
                && stderr.contains("[sas]")
                && stderr.contains(who)
                && !stderr.contains("panicked"),
            "{stderr}"
        );
        assert!(!out.join("run-000.csv").exists(), "a run started");
    }
    // --sas off flies it.
    let out = d.join("out-off-nosas");
    let (ok, _, stderr) = batch(
        &study,
        &out,
        &["--config", cfg.to_str().expect("path"), "--sas", "off"],
    );
    assert!(ok, "{stderr}");
}

/// An A/B study: `[vary] sas = ["on", "off"]` draws the SAS per run (after every other draw, so
/// a study without the key draws as before); each row's `sas` is its recording's, the draws do
/// not depend on `--jobs`, and `--sas off` overrides the draw.
#[test]
fn a_study_can_draw_the_sas_per_run() {
    let d = Scratch::new("study-sas-ab");
    let study = d.join("ab.toml");
    std::fs::write(
        &study,
        "[study]\nname = \"ab\"\ncourse = \"vertical-remask\"\nruns = 4\nseed = 11\n[vary]\nsas = [\"on\", \"off\"]\n",
    )
    .expect("write study");
    let mut summaries = Vec::new();
    for (jobs, extra) in [("1", None), ("2", None), ("2", Some("off"))] {
        let out = d.join(format!("out-{jobs}-{}", extra.unwrap_or("drawn")));
        let mut args = vec!["--jobs", jobs];
        args.extend(extra.map(|s| ["--sas", s]).into_iter().flatten());
        let (ok, _, stderr) = batch(&study, &out, &args);
        assert!(ok, "{stderr}");
        let summary = std::fs::read_to_string(out.join("summary.csv")).expect("summary");
        let lines: Vec<&str> = summary.lines().collect();
        let mut seen = Vec::new();
        for (i, row) in lines[1..].iter().enumerate() {
            let sas = column(lines[0], row, "sas").to_string();
            let text = std::fs::read_to_string(out.join(format!("run-{i:03}.csv"))).expect("run");
            assert_eq!(text.contains("# sas = on\n"), sas == "on", "run {i}");
            seen.push(sas);
        }
        match extra {
            // Seed 11 draws both settings (measured: on, on, off, on).
            None => assert!(
                seen.contains(&"on".into()) && seen.contains(&"off".into()),
                "{seen:?}"
            ),
            Some(s) => assert!(seen.iter().all(|x| x == s), "{seen:?}"),
        }
        summaries.push(summary);
    }
    assert_eq!(summaries[0], summaries[1], "--jobs changed the draws");
    // The figure splits an A/B study's strips in a band per setting, each tallied on its own
    // (seed 11: on, on, off, on); a study flown with one setting has no bands. The band
    // counts and, below, the run that never ends are regression snapshots of today's seeded
    // draws and flights: they pin the draw order and the model, not a reference value.
    for (extra, bands) in [(None, true), (Some("off"), false)] {
        let out = d.join(format!("svg-{}", extra.unwrap_or("drawn")));
        let mut args = vec!["--figure-format", "svg"];
        args.extend(extra.map(|s| ["--sas", s]).into_iter().flatten());
        let (ok, _, stderr) = batch(&study, &out, &args);
        assert!(ok, "{stderr}");
        let svg = std::fs::read_to_string(out.join("summary.svg")).expect("summary.svg");
        for text in [
            "SAS on (band 1 from the top): 3 runs, ",
            "SAS off (band 2 from the top): 1 run, ",
            "each band&apos;s median",
        ] {
            assert_eq!(svg.contains(text), bands, "{text:?} in {extra:?}'s figure");
        }
        // Every run here reaches the end hover: no hollow markers.
        assert!(!svg.contains("Hollow markers"), "{extra:?}");
    }
    // In moderate turbulence with the SAS on, run 3 of this study never reaches the end hover
    // (measured: its completion time is infinite): its markers are hollow and the header says why.
    let rough = d.join("rough.toml");
    std::fs::write(
        &rough,
        "[study]\nname = \"rough\"\ncourse = \"vertical-remask\"\nruns = 4\nseed = 5\n[vary]\nturbulence = [\"light\", \"moderate\"]\nweight_kg = { min = 7000.0, max = 7600.0 }\nsas = [\"on\", \"off\"]\n",
    )
    .expect("write study");
    let out = d.join("svg-rough");
    let (ok, _, stderr) = batch(&rough, &out, &["--figure-format", "svg"]);
    assert!(ok, "{stderr}");
    let summary = std::fs::read_to_string(out.join("summary.csv")).expect("summary");
    let lines: Vec<&str> = summary.lines().collect();
    assert_eq!(
        column(lines[0], lines[4], "completion_time_worst"),
        "inf",
        "{summary}"
    );
    // summary.csv says so too: that run alone has no manoeuvre end, and every run a start.
    for (i, row) in lines[1..].iter().enumerate() {
        let end = column(lines[0], row, "maneuver_end_s");
        assert_eq!(end.is_empty(), i == 3, "run {i}: {row}");
        let start: f64 = column(lines[0], row, "maneuver_start_s")
            .parse()
            .expect("a start");
        assert!(
            start > 0.0 && (end.is_empty() || end.parse::<f64>().expect("a number") > start),
            "{row}"
        );
    }
    let svg = std::fs::read_to_string(out.join("summary.svg")).expect("summary.svg");
    assert!(svg.contains("Hollow markers: runs that never reached the end hover"));
    // The same study without the key draws the same conditions, turbulence seeds and pilots
    // (every column before `sas`): the SAS's draw comes after them.
    let plain = d.join("plain.toml");
    std::fs::write(
        &plain,
        "[study]\nname = \"ab\"\ncourse = \"vertical-remask\"\nruns = 4\nseed = 11\n[vary]\nturbulence = [\"none\", \"light\"]\nweight_kg = { min = 7000.0, max = 7600.0 }\n",
    )
    .expect("write study");
    std::fs::write(
        &study,
        "[study]\nname = \"ab\"\ncourse = \"vertical-remask\"\nruns = 4\nseed = 11\n[vary]\nturbulence = [\"none\", \"light\"]\nweight_kg = { min = 7000.0, max = 7600.0 }\nsas = [\"on\", \"off\"]\n",
    )
    .expect("write study");
    let mut drawn = Vec::new();
    for (f, name) in [(&plain, "plain"), (&study, "ab")] {
        let out = d.join(format!("draws-{name}"));
        let (ok, _, stderr) = batch(f, &out, &[]);
        assert!(ok, "{stderr}");
        let summary = std::fs::read_to_string(out.join("summary.csv")).expect("summary");
        let header = summary.lines().next().expect("header").to_string();
        let k = header.split(',').position(|h| h == "sas").expect("sas");
        drawn.push(
            summary
                .lines()
                .map(|l| l.split(',').take(k).collect::<Vec<_>>().join(","))
                .collect::<Vec<_>>(),
        );
    }
    assert_eq!(drawn[0], drawn[1], "the SAS's draw moved the others");
    // A drawn "on" with a parameter file without [sas]: refused before any run, naming the key.
    let cfg = config_without_sas(&d);
    let out = d.join("out-nosas");
    let (ok, _, stderr) = batch(&study, &out, &["--config", cfg.to_str().expect("path")]);
    assert!(!ok, "an A/B study without [sas] flew");
    assert!(
        stderr.contains("no-sas.toml") && stderr.contains("[vary] sas") && stderr.contains("[sas]"),
        "{stderr}"
    );
    assert!(!out.join("run-000.csv").exists(), "a run started");
}

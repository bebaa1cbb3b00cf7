//! The `rotorsim` command line: formats, and bad input giving a clear error (never a panic).

use crate::common::{Scratch, rotorsim};

#[test]
fn trim_json_has_every_column_and_converges() {
    let (ok, stdout, stderr) = rotorsim(&["trim", "--speeds", "0,60", "--format", "json"]);
    assert!(ok, "{stderr}");
    let rows: serde_json::Value = serde_json::from_str(&stdout).expect("json");
    let rows = rows.as_array().expect("array");
    assert_eq!(rows.len(), 2);
    for key in [
        "airspeed_kt",
        "collective_pct",
        "lon_cyclic_pct",
        "lat_cyclic_pct",
        "pedal_pct",
        "theta0_75_deg",
        "theta1s_deg",
        "theta1c_deg",
        "theta_tr_deg",
        "pitch_deg",
        "roll_deg",
        "main_rotor_power_kw",
        "tail_rotor_power_kw",
        "beta0_deg",
        "beta1c_deg",
        "beta1s_deg",
        "stabilator_deg",
        "iterations",
        "converged",
    ] {
        assert!(rows[0].get(key).is_some(), "missing {key}");
    }
    assert_eq!(rows[1]["converged"], serde_json::Value::Bool(true));
}

/// The trim table's flapping is the trimmed rotor's: `simulate` starts from the same trim and
/// records the same angles in radians at t = 0 (two paths through the program, so a swapped or
/// mis-scaled column shows). The stabilator is the bundled schedule's: at its trailing-edge-down
/// limit (39°, TM-85890 Fig. 10) in hover and well below it at 100 kt.
#[test]
fn trim_flapping_is_the_recorded_trims() {
    let d = Scratch::new("trim-flapping");
    for kt in ["0", "100"] {
        let (ok, stdout, stderr) = rotorsim(&["trim", "--speeds", kt, "--format", "json"]);
        assert!(ok, "{stderr}");
        let rows: serde_json::Value = serde_json::from_str(&stdout).expect("json");
        let row = &rows[0];
        let out = d.join(format!("{kt}.csv"));
        let (ok, _, stderr) = rotorsim(&[
            "simulate",
            "--speed",
            kt,
            "--duration",
            "0.01",
            "--out",
            out.to_str().expect("path"),
        ]);
        assert!(ok, "{stderr}");
        let text = std::fs::read_to_string(&out).expect("recording");
        let recorded = rotorsim::record::parse(&text, "trim recording").expect("parse");
        let flapping = recorded.rows[0].flapping;
        for (deg, rad) in ["beta0_deg", "beta1c_deg", "beta1s_deg"]
            .iter()
            .zip(flapping)
        {
            let (t, r) = (row[deg].as_f64().expect(deg), rad.to_degrees());
            assert!(
                (t - r).abs() < 1e-9,
                "{kt} kt {deg}: trim {t}, recorded {r}"
            );
        }
        // Coning is a few degrees up at 1 g; the flapping is a few degrees at most.
        let b0 = row["beta0_deg"].as_f64().expect("beta0");
        assert!((1.0..6.0).contains(&b0), "{kt} kt coning {b0}");
        let stab = row["stabilator_deg"].as_f64().expect("stabilator");
        if kt == "0" {
            assert!((stab - 39.0).abs() < 1e-9, "hover stabilator {stab}");
        } else {
            assert!((-8.0..15.0).contains(&stab), "100 kt stabilator {stab}");
        }
    }
}

#[test]
fn trim_csv_has_a_header_and_one_line_per_speed() {
    let (ok, stdout, _) = rotorsim(&[
        "trim",
        "--speeds",
        "0,40,80",
        "--format",
        "csv",
        "--climb-fpm",
        "500",
    ]);
    assert!(ok);
    let lines: Vec<_> = stdout.lines().collect();
    assert_eq!(lines.len(), 4);
    assert!(lines[0].starts_with("airspeed_kt,collective_pct"));
}

#[test]
fn bad_arguments_are_clear_errors() {
    let (ok, _, err) = rotorsim(&["trim", "--speeds", "200"]);
    assert!(!ok && err.contains("0..150"), "{err}");
    let (ok, _, err) = rotorsim(&["trim", "--config", "/nonexistent/uh60.toml"]);
    assert!(!ok && err.contains("/nonexistent/uh60.toml"), "{err}");
    let (ok, _, err) = rotorsim(&[
        "simulate",
        "--duration",
        "1",
        "--out",
        "/nonexistent/dir/run.csv",
    ]);
    assert!(!ok && err.contains("/nonexistent/dir/run.csv"), "{err}");
    let (ok, _, err) = rotorsim(&["simulate", "--duration=0", "--out", "x.csv"]);
    assert!(!ok && err.contains("--duration"), "{err}");
    let (ok, _, err) = rotorsim(&["trim", "--speeds", "0", "--weight-kg", "nan"]);
    assert!(!ok && err.contains("weight"), "{err}");
}

#[test]
fn a_bad_config_file_names_its_key() {
    let dir = Scratch::new("cli-bad-config");
    let path = dir.join("bad.toml");
    std::fs::write(
        &path,
        rotorsim::model::UH60A_TOML.replace("chord_m = 0.527", "chord_m = \"wide\""),
    )
    .expect("write");
    let (ok, _, err) = rotorsim(&[
        "trim",
        "--speeds",
        "0",
        "--config",
        path.to_str().expect("utf8"),
    ]);
    assert!(
        !ok && err.contains("bad.toml") && err.contains("chord_m"),
        "{err}"
    );
}

#[test]
fn simulate_writes_one_row_per_step_and_reports_speed() {
    let dir = Scratch::new("cli-simulate");
    let path = dir.join("sim.csv");
    let (ok, stdout, err) = rotorsim(&[
        "simulate",
        "--speed",
        "60",
        "--duration",
        "2",
        "--autopilot",
        "hold",
        "--input",
        "doublet",
        "--axis",
        "lon",
        "--out",
        path.to_str().expect("utf8"),
    ]);
    assert!(ok, "{err}");
    assert!(
        stdout.contains("steps/s") && stdout.contains("real-time factor"),
        "{stdout}"
    );
    let text = std::fs::read_to_string(&path).expect("csv");
    let lines: Vec<_> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(lines.len(), 1 + 512, "header + 2 s × 256 steps");
    let cols = lines[0].split(',').count();
    assert!(lines.iter().all(|l| l.split(',').count() == cols));
    assert!(lines[0].contains("main_rotor_power_kw") && lines[0].contains("fin_fy_n"));
    // It is a recording: it parses, and it names the integration step.
    let r = rotorsim::record::parse(&text, "sim.csv").expect("recording");
    assert_eq!(r.rows.len(), 512);
    assert_eq!(r.meta.dt_s, rotorsim::session::DEFAULT_DT);
}

#[test]
fn linearize_json_lists_named_eigenvalues() {
    let (ok, stdout, err) = rotorsim(&["linearize", "--speed", "80", "--format", "json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("json");
    let eig = v["eigenvalues"].as_array().expect("eigenvalues");
    let states = v["states"].as_array().expect("states");
    // 14 body and actuator states and the flight model's 16 rotor states.
    assert_eq!(states.len(), 30);
    assert_eq!(eig.len(), states.len());
    assert!(
        eig.iter()
            .all(|e| e["name"].as_str().is_some_and(|n| !n.is_empty()))
    );
}

/// `linearize`, `validate` and `analyze` print a report, not one table: they offer the text
/// form and JSON, and refuse `--format csv` (which they used to accept and print as text).
#[test]
fn the_report_commands_refuse_csv_and_say_what_they_take() {
    for cmd in [
        &["linearize", "--format", "csv"][..],
        &["validate", "--out", "/nonexistent/v", "--format", "csv"][..],
        &["analyze", "--out", "/nonexistent/a", "--format", "csv"][..],
    ] {
        let (ok, _, err) = rotorsim(cmd);
        assert!(!ok, "{cmd:?} accepted csv");
        assert!(
            err.contains("invalid value 'csv'") && err.contains("table") && err.contains("json"),
            "{cmd:?}: {err}"
        );
    }
}

#[test]
fn score_plot_writes_a_readable_png() {
    let d = Scratch::new("plot");
    let run = d.join("hover.csv");
    let run_s = run.to_str().expect("utf8");
    let (ok, _, err) = rotorsim(&["autopilot", "--course", "hover", "--out", run_s]);
    assert!(ok, "{err}");
    let plots = d.join("plots");
    let (ok, table, err) = rotorsim(&["score", run_s, "--plot", plots.to_str().expect("utf8")]);
    assert!(ok, "{err}");
    assert!(table.contains("overall"), "{table}");
    let img = image::open(plots.join("score.png"))
        .expect("score.png decodes")
        .to_rgb8();
    assert!(
        img.width() >= 800 && img.height() >= 600,
        "{}x{}",
        img.width(),
        img.height()
    );
    // Below the ground track: each limit line (gold desired, red adequate) spans its
    // criterion's window (pale blue) and no more.
    let columns = |c: [u8; 3]| -> Vec<u32> {
        let mut xs: Vec<u32> = img
            .enumerate_pixels()
            .filter(|(_, y, p)| *y > 380 && p.0 == c)
            .map(|(x, _, _)| x)
            .collect();
        xs.sort_unstable();
        xs.dedup();
        xs
    };
    let window = columns([228, 236, 250]);
    let gold = columns([225, 175, 20]);
    assert!(
        !window.is_empty() && !gold.is_empty(),
        "window and limits drawn"
    );
    let (w0, w1) = (window[0], window[window.len() - 1]);
    assert!(
        gold[0] + 2 >= w0 && gold[gold.len() - 1] <= w1 + 2,
        "limit lines at x {}..{} outside the window {w0}..{w1}",
        gold[0],
        gold[gold.len() - 1]
    );
    assert!(
        w1 - w0 < img.width() * 3 / 4,
        "the window ({w0}..{w1}) is not the whole run"
    );
    // An unwritable plot directory is a clear error naming it.
    let blocker = d.join("not_a_dir");
    std::fs::write(&blocker, "x").expect("write");
    let (ok, _, err) = rotorsim(&["score", run_s, "--plot", blocker.to_str().expect("utf8")]);
    assert!(
        !ok && err.contains("not_a_dir") && !err.contains("panicked"),
        "{err}"
    );
}

#[test]
fn analyze_writes_the_report_plots_records_and_json_keys() {
    let d = Scratch::new("analyze");
    let out = d.join("roll");
    let (ok, json, err) = rotorsim(&[
        "analyze",
        "--axis",
        "roll",
        "--test",
        "all",
        "--records",
        "1",
        "--sweep-s",
        "60",
        "--format",
        "json",
        "--out",
        out.to_str().expect("utf8"),
    ]);
    assert!(ok, "{err}");
    // Off a terminal the progress is whole lines (one per 10 % per stage), never a `\r`.
    assert!(
        !err.contains('\r') && err.contains("sweeps 100%") && err.contains("captures 100%"),
        "{err:?}"
    );
    let v: serde_json::Value = serde_json::from_str(&json).expect("json");
    for key in [
        "w180_rad_s",
        "bandwidth_phase_rad_s",
        "bandwidth_gain_rad_s",
        "bandwidth_rad_s",
        "phase_delay_s",
        "min_coherence_in_band",
        "level",
    ] {
        assert!(v[key].is_number(), "{key} missing or not a number: {json}");
    }
    // Hover roll with the flight model at 16,400 lb: the default 3 × 90 s analysis gives
    // ω180 5.39 rad/s (Fletcher's flight data at 14,350 lb: 6.73; the thesis model: 10.07).
    let w180 = v["w180_rad_s"].as_f64().expect("w180");
    assert!((4.5..8.0).contains(&w180), "{w180}");
    let q = v["quickness"].as_array().expect("quickness list");
    assert!(q.len() >= 3);
    for p in q {
        for key in ["delta_min_deg", "peak_rate_deg_s", "quickness_per_s"] {
            assert!(p[key].as_f64().is_some_and(f64::is_finite), "{key}: {p}");
        }
    }
    for f in ["report.md", "results.json", "bode.png", "quickness.png"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    assert_eq!(
        serde_json::from_str::<serde_json::Value>(
            &std::fs::read_to_string(out.join("results.json")).expect("results")
        )
        .expect("results.json")["w180_rad_s"],
        v["w180_rad_s"]
    );
    let records: Vec<_> = std::fs::read_dir(out.join("records"))
        .expect("records")
        .collect();
    assert!(!records.is_empty());

    // Yaw at hover: every axis runs; a metric that cannot be found is reported, not invented.
    let (ok, json, err) = rotorsim(&[
        "analyze",
        "--axis",
        "yaw",
        "--records",
        "1",
        "--sweep-s",
        "60",
        "--format",
        "json",
        "--out",
        d.join("yaw").to_str().expect("utf8"),
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).expect("json");
    // Either the metrics or the reason there are none, never both and never neither; with
    // a reason, no metric is filled in. (Today the yaw phase does not reach −135° in the
    // coherent band, so the reason is given.)
    let (found, reported) = (v["w180_rad_s"].is_number(), v["error"].is_string());
    assert!(found != reported, "{json}");
    if reported {
        assert!(
            v["bandwidth_rad_s"].is_null() && v["phase_delay_s"].is_null(),
            "{json}"
        );
    }
}

#[test]
fn analyze_rejects_bad_input_clearly() {
    let d = Scratch::new("analyze-bad");
    let bad = d.join("bad.csv");
    std::fs::write(&bad, "time_s,lat_pct,roll_deg\n0.0,50,0\n0.1,NaN,0\n").expect("write");
    let out = d.join("out");
    let out_s = out.to_str().expect("utf8");
    for (args, needle) in [
        (
            vec![
                "analyze",
                "--axis",
                "roll",
                "--input",
                "/nonexistent/run.csv",
                "--out",
                out_s,
            ],
            "/nonexistent/run.csv",
        ),
        (
            vec![
                "analyze",
                "--axis",
                "roll",
                "--input",
                bad.to_str().expect("utf8"),
                "--out",
                out_s,
            ],
            "bad.csv",
        ),
        (
            vec![
                "analyze",
                "--axis",
                "roll",
                "--records",
                "0",
                "--out",
                out_s,
            ],
            "--records",
        ),
        (
            vec![
                "analyze", "--axis", "roll", "--w-min", "5", "--w-max", "2", "--out", out_s,
            ],
            "w_min",
        ),
    ] {
        let (ok, _, err) = rotorsim(&args);
        assert!(!ok, "{args:?} should fail");
        assert!(
            err.contains(needle) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn flight_conditions_are_applied_recorded_and_replayed() {
    let d = Scratch::new("conditions");
    let run = d.join("da.csv");
    let run_s = run.to_str().expect("utf8");
    let args = [
        "simulate",
        "--speed",
        "60",
        "--duration",
        "2",
        "--input",
        "doublet",
        "--density-altitude-ft",
        "5250",
        "--cg-fs-in",
        "351",
        "--cg-wl-in",
        "231.5",
        "--weight-kg",
        "7257.5",
        "--out",
        run_s,
    ];
    let (ok, _, err) = rotorsim(&args);
    assert!(ok, "{err}");
    let rec = rotorsim::record::Recording::read(&run).expect("recording");
    let extra = |k: &str| {
        rec.meta
            .extra
            .iter()
            .find(|(key, _)| key == k)
            .map(|(_, v)| v.clone())
    };
    assert_eq!(extra("density_altitude_ft").as_deref(), Some("5250"));
    assert_eq!(extra("cg_fs_in").as_deref(), Some("351"));
    let field: f64 = extra("field_elevation_m")
        .expect("field")
        .parse()
        .expect("number");
    assert!((field - (5250.0 * 0.3048 - 300.0)).abs() < 1e-9, "{field}");
    // Thinner air: more collective than at sea level for the same trim.
    let (_, sl, _) = rotorsim(&["trim", "--speeds", "60", "--format", "csv"]);
    let (_, da, _) = rotorsim(&[
        "trim",
        "--speeds",
        "60",
        "--format",
        "csv",
        "--density-altitude-ft",
        "5250",
    ]);
    let coll = |t: &str| -> f64 {
        t.lines()
            .nth(1)
            .expect("row")
            .split(',')
            .nth(1)
            .expect("cell")
            .parse()
            .expect("num")
    };
    assert!(coll(&da) > coll(&sl) + 1.0, "{da} vs {sl}");
    // The run re-simulates with the recorded condition, not with the file's.
    let at = rotorsim::model::HelicopterParams::from_toml_str_with_cg(
        rotorsim::model::UH60A_TOML,
        "uh60a",
        Some(351.0),
        Some(231.5),
    )
    .expect("params")
    .with_mass(7257.5);
    rec.verify(&rotorsim::model::Helicopter::new(at))
        .expect("verifies");
    assert!(rec.verify(&rotorsim::model::Helicopter::uh60a()).is_err());
    for bad in [["--cg-fs-in", "nan"], ["--density-altitude-ft", "1e9"]] {
        let (ok, _, err) = rotorsim(&["trim", "--speeds", "0", bad[0], bad[1]]);
        assert!(
            !ok && err.contains(bad[0]) && !err.contains("panicked"),
            "{err}"
        );
    }
}

/// `--altitude-ft` with `--temperature-c` sets the same air as the density altitude they
/// make: 5,000 ft at 25 °C (ISA + 19.9 °C) is 7,260 ft density altitude (by hand: p = 84,307
/// Pa, ρ = p/(R T) = 0.98505 kg/m³, σ = 0.8041, h = 44,331 m (1 − σ^0.235) = 2,213 m; the
/// pilot's rule of thumb, 120 ft per °C, gives about 7,400).
#[test]
fn pressure_altitude_and_temperature_give_the_density_altitude() {
    let trim_csv = |extra: &[&str]| {
        let mut args = vec!["trim", "--speeds", "60", "--format", "csv"];
        args.extend_from_slice(extra);
        let (ok, out, err) = rotorsim(&args);
        assert!(ok, "{err}");
        out
    };
    let da = rotorsim::model::density_altitude(5000.0 * 0.3048, 298.15) / 0.3048;
    assert!((da - 7260.0).abs() < 15.0, "{da}");
    let hot = trim_csv(&["--altitude-ft", "5000", "--temperature-c", "25"]);
    let same = trim_csv(&["--density-altitude-ft", &da.to_string()]);
    assert_eq!(hot, same);
    assert_ne!(hot, trim_csv(&[]));
    // One without the other, or with a density altitude too, is refused by name.
    for bad in [
        vec!["--altitude-ft", "5000"],
        vec!["--temperature-c", "25"],
        vec![
            "--altitude-ft",
            "5000",
            "--temperature-c",
            "25",
            "--density-altitude-ft",
            "0",
        ],
    ] {
        let mut args = vec!["trim", "--speeds", "0"];
        args.extend_from_slice(&bad);
        let (ok, _, err) = rotorsim(&args);
        assert!(
            !ok && err.contains("--") && !err.contains("panicked"),
            "{err}"
        );
    }
}

#[test]
fn trim_plot_draws_the_model_over_genhel_and_flight_test() {
    let d = Scratch::new("trim-plot");
    let dir = d.join("plots");
    let (ok, _, err) = rotorsim(&[
        "trim",
        "--speeds",
        "0,40,80,120",
        "--plot",
        dir.to_str().expect("utf8"),
    ]);
    assert!(ok, "{err}");
    let img = image::open(dir.join("trims.png")).expect("png").to_rgb8();
    let n = |c: [u8; 3]| img.pixels().filter(|p| p.0 == c).count();
    // Model line (blue), Table 4 squares (green: 6 speeds × 5 panels of 9 × 9 px, each at
    // least half visible where the model's line crosses it, and the legend's), Ballin's flight
    // points (red) and GENHEL curve (orange), in every panel.
    assert!(n([31, 90, 180]) > 6 * 400, "model {} px", n([31, 90, 180]));
    let green = n([30, 150, 60]);
    assert!((30 * 40..=31 * 81).contains(&green), "Table 4: {green} px");
    assert!(
        n([200, 40, 40]) > 6 * 5 * 30,
        "flight test {} px",
        n([200, 40, 40])
    );
    assert!(
        n([230, 140, 20]) > 6 * 300,
        "GENHEL {} px",
        n([230, 140, 20])
    );
    let (ok, _, err) = rotorsim(&["trim", "--speeds", "0", "--plot", "/proc/no/such/dir"]);
    assert!(!ok && err.contains("/proc/no/such/dir"), "{err}");
}

#[test]
fn validate_writes_its_report_and_names_a_bad_output() {
    let d = Scratch::new("validate");
    let out = d.join("v");
    let (ok, md, err) = rotorsim(&["validate", "--out", out.to_str().expect("utf8")]);
    assert!(ok, "{err}");
    assert!(
        md.contains("p_lat") && md.contains("q_lon") && md.contains("collective"),
        "{md}"
    );
    for f in [
        "summary.md",
        "results.json",
        "bode_p_lat.png",
        "bode_q_lon.png",
        "trims.png",
        "climbs.png",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).expect("json"))
            .expect("parses");
    let worst = j["frequency_responses"][0]["Ok"]["worst_phase_error_deg"].as_f64();
    assert!(worst.is_some_and(f64::is_finite), "{j}");
    // The summary gives each trim error where it is: model − flight at every flight point,
    // the same numbers as the JSON's rows (power in % of the flight value).
    let summary = std::fs::read_to_string(out.join("summary.md")).expect("summary");
    for t in j["level_trims"]["Ok"].as_array().expect("trims") {
        let q = t["quantity"].as_str().expect("quantity");
        let power = t["unit"] == "% of flight";
        let points: Vec<String> = t["rows"]
            .as_array()
            .expect("rows")
            .iter()
            .map(|r| {
                let [x, f, m] = [0, 1, 2].map(|i| r[i].as_f64().expect("number"));
                let e = if power { 100.0 * (m - f) / f } else { m - f };
                format!("{x:.0}: {e:+.2}")
            })
            .collect();
        assert!(points.len() >= 5, "{q}: {points:?}");
        let line = format!(
            "| {q} | {} | {} |",
            t["unit"].as_str().expect("unit"),
            points.join(" · ")
        );
        assert!(summary.contains(&line), "{line} not in\n{summary}");
    }
    // Off a terminal the progress is whole lines (one per stage), never a carriage return.
    assert!(
        !err.contains('\r')
            && err.contains("80% trim curves")
            && err.contains("validate 100% done"),
        "{err}"
    );
    // --figure-format svg: the same figures as SVG, and the summary links them.
    let svg = d.join("svg");
    let (ok, _, err) = rotorsim(&[
        "validate",
        "--out",
        svg.to_str().expect("utf8"),
        "--figure-format",
        "svg",
    ]);
    assert!(ok, "{err}");
    for f in [
        "bode_p_lat.svg",
        "bode_q_lon.svg",
        "trims.svg",
        "climbs.svg",
    ] {
        let text = std::fs::read_to_string(svg.join(f)).expect(f);
        assert!(
            text.starts_with("<svg") && text.contains("flight test"),
            "{f}"
        );
    }
    let md = std::fs::read_to_string(svg.join("summary.md")).expect("summary");
    assert!(
        md.contains("(trims.svg)") && md.contains("(climbs.svg)") && !md.contains(".png"),
        "{md}"
    );
    let blocker = d.join("file");
    std::fs::write(&blocker, "x").expect("write");
    let (ok, _, err) = rotorsim(&["validate", "--out", blocker.to_str().expect("utf8")]);
    assert!(
        !ok && err.contains("file") && !err.contains("panicked"),
        "{err}"
    );
}

//! The UH-60A SAS (`[sas]`, `--sas on`; `src/model/sas.rs`, GenHel CR-166309 Fig. 5.1.3).
//!
//! References and tolerances:
//! - a trim with the SAS sees the same blade pitch as without it, so the pilot's controls
//!   differ by exactly the SAS actuators' steady offsets: 1e-4 % of travel is the trim
//!   solver's convergence (its residual, at most 1e-7 m/s², moves the controls by less). This
//!   checks the trim's consistency, not the offsets' signs (it uses `controls`' own): the
//!   damping test and the unit tests check those;
//! - the SAS's own states are at rest in that trim: derivatives below 1e-9 of their units
//!   (the steady state is solved in closed form, so only rounding remains), but for the
//!   accelerometer, which reads the trim's residual acceleration (bound in the test);
//! - rate damping: with the SAS the hover's peak roll, pitch and yaw rates during and after a
//!   0.5 s pulse of 2 % cyclic or pedal are 22, 19 and 25 % lower than without (measured,
//!   `-- --nocapture` prints them); the test asks for 10 %: a wrong sign or a dead channel
//!   raises the peak instead;
//! - a recorded run re-simulates bit for bit (the recording's contract).

use rotorsim::io::units::MPS_PER_KT;
use rotorsim::model::{Environment, Helicopter, HelicopterParams, PilotInputs, TrimRequest, trim};

use crate::common::{DT, Scratch, rotorsim};

fn with_sas(on: bool) -> Helicopter {
    let mut p = HelicopterParams::uh60a();
    p.sas.as_mut().expect("uh60a.toml has [sas]").enabled = on;
    Helicopter::new(p)
}

#[test]
fn a_trim_with_the_sas_holds_its_steady_state_and_the_pilot_takes_up_its_offsets() {
    let (on, off) = (with_sas(true), with_sas(false));
    let env = Environment::default();
    for kt in [0.0, 40.0, 100.0, 140.0] {
        let req = TrimRequest::level(kt * MPS_PER_KT);
        let a = trim(&on, &req, &env).expect("trim with the SAS");
        let b = trim(&off, &req, &env).expect("trim without");
        let e = on.evaluate(&a.state, &a.inputs, &env);
        let d = on.sas_rate(&a.state, &e).expect("engaged");
        assert!(off.sas_rate(&b.state, &e).is_none());
        for (i, v) in d.0.iter().enumerate() {
            // The accelerometer reads the trim's residual acceleration (the solver stops at
            // 1e-7 m/s², 1e-8 rad/s² over the sensor's 3 m: 4.4e-7 ft/s²), which its filter's
            // rate state sees divided by a2 = 0.0254 s².
            let bound = if rotorsim::model::SAS_STATE_NAMES[i] == "sas_yaw_accel_rate_ft_s3" {
                4.4e-7 / 0.0254
            } else {
                1e-9
            };
            assert!(
                v.abs() < bound,
                "{kt} kt: {} rate {v}",
                rotorsim::model::SAS_STATE_NAMES[i]
            );
        }
        let o = on.params().sas.as_ref().expect("sas").offsets(&a.state.sas);
        let (ua, ub) = (a.inputs, b.inputs);
        let pairs = [
            ("collective", ua.collective_pct, ub.collective_pct),
            (
                "longitudinal",
                ua.lon_cyclic_pct - o.aft_pct,
                ub.lon_cyclic_pct,
            ),
            (
                "lateral",
                ua.lat_cyclic_pct + o.right_pct,
                ub.lat_cyclic_pct,
            ),
            ("pedal", ua.pedal_pct + o.pedal_right_pct, ub.pedal_pct),
        ];
        for (name, x, y) in pairs {
            assert!((x - y).abs() < 1e-4, "{kt} kt {name}: {x} vs {y} ({o:?})");
        }
        if kt >= 100.0 {
            // Above 60 kt the accelerometer and attitude paths hold an offset of their own.
            assert!(
                o.pedal_right_pct.abs() > 1e-3 && o.right_pct.abs() > 1e-3,
                "{o:?}"
            );
        }
    }
}

/// Peak |rate| (deg/s) of `axis` (0 roll, 1 pitch, 2 yaw) from the start of a 0.5 s pulse of
/// 2 % of travel on its control (lateral, longitudinal cyclic, pedal) at 1 s to 3 s, from the
/// hover trim.
fn rate_left_after_pulse(heli: &Helicopter, axis: usize) -> f64 {
    let env = Environment::default();
    let t = trim(heli, &TrimRequest::level(0.0), &env).expect("hover trim");
    let mut s = t.state;
    let mut worst: f64 = 0.0;
    for k in 0..(3.0 / DT) as usize {
        let time = k as f64 * DT;
        let mut u: PilotInputs = t.inputs;
        if (1.0..1.5).contains(&time) {
            match axis {
                0 => u.lat_cyclic_pct += 2.0,
                1 => u.lon_cyclic_pct += 2.0,
                _ => u.pedal_pct += 2.0,
            }
        }
        s = heli.step(&s, &u, &env, DT).expect("step").state;
        if time >= 1.0 {
            let w = s.angular_velocity_body;
            worst = worst.max([w.x, w.y, w.z][axis].abs().to_degrees());
        }
    }
    worst
}

#[test]
fn the_sas_damps_the_hover_rates_a_pulse_leaves() {
    let r: Vec<(f64, f64)> = (0..3)
        .map(|axis| {
            (
                rate_left_after_pulse(&with_sas(true), axis),
                rate_left_after_pulse(&with_sas(false), axis),
            )
        })
        .collect();
    eprintln!(
        "peak rate with / without the SAS (deg/s): roll {:?}, pitch {:?}, yaw {:?}",
        r[0], r[1], r[2]
    );
    for ((aug, bare), name) in r.into_iter().zip(["roll", "pitch", "yaw"]) {
        assert!(
            aug < 0.9 * bare,
            "{name}: {aug:.3} deg/s with the SAS, {bare:.3} without"
        );
    }
}

#[test]
fn the_linearised_hover_with_the_sas_has_its_modes_and_stays_within_rk4s_step() {
    let heli = with_sas(true);
    let t = trim(&heli, &TrimRequest::level(0.0), &Environment::default()).expect("trim");
    let lin = rotorsim::analysis::linearize(&heli, &t, &Environment::default());
    assert!(lin.names.iter().any(|n| n.starts_with("sas_")));
    assert!(!lin.modes.is_empty(), "eigenvalues converge");
    assert!(lin.modes.iter().any(|m| m.name == "SAS"), "{:?}", lin.modes);
    // RK4's stability region reaches |λ dt| ≈ 2.8 on the real axis: the fastest mode (a SAS
    // lag, −172 /s) must sit well inside it at the default step.
    let fastest = lin
        .modes
        .iter()
        .map(|m| m.natural_frequency())
        .fold(0.0, f64::max);
    assert!(fastest * DT < 1.5, "fastest mode {fastest} rad/s");
}

#[test]
fn a_run_with_sas_on_records_its_states_and_replays_bit_for_bit() {
    let dir = Scratch::new("sas-record");
    let out = dir.join("run.csv");
    let out_s = out.to_str().expect("utf8");
    let (ok, _, err) = rotorsim(&[
        "simulate",
        "--speed",
        "80",
        "--duration",
        "1.5",
        "--input",
        "doublet",
        "--axis",
        "lateral",
        "--input-start-s",
        "0.2",
        "--input-width-s",
        "0.5",
        "--sas",
        "on",
        "--out",
        out_s,
    ]);
    assert!(ok, "{err}");
    let rec = rotorsim::record::Recording::read(&out).expect("reads");
    assert_eq!(rec.meta.extra_value::<String>("sas").as_deref(), Some("on"));
    let text = std::fs::read_to_string(&out).expect("text");
    assert!(text.contains(",sas_yaw_actuator_pct,"), "SAS columns");
    assert!(
        text.contains("# format_version = 5\n"),
        "version 5 with the SAS columns"
    );
    // The SAS moved: its roll actuator is off zero during the doublet.
    let roll_actuator = rotorsim::model::SAS_STATE_NAMES
        .iter()
        .position(|n| *n == "sas_roll_actuator_pct")
        .expect("name");
    assert!(
        rec.rows
            .iter()
            .any(|r| r.state.sas.0[roll_actuator].abs() > 0.01),
        "roll SAS actuator never moved"
    );
    rec.verify(&with_sas(true))
        .expect("re-simulates bit for bit");
    assert!(rec.verify(&with_sas(false)).is_err());
    // Damage to the SAS columns is named: one of them missing from the header, and a NaN in
    // one of them.
    let bad = text.replacen(",sas_fade,", ",sas_fadeX,", 1);
    let e = rotorsim::record::parse(&bad, "bad.csv")
        .expect_err("refused")
        .to_string();
    assert!(e.contains("'sas_fade'") && e.contains("bad.csv"), "{e}");
    let header = text
        .lines()
        .find(|l| l.starts_with("time_s,"))
        .expect("header");
    let col = header
        .split(',')
        .position(|c| c == "sas_fade")
        .expect("column");
    let row = text
        .lines()
        .skip_while(|l| !l.starts_with("time_s,"))
        .nth(1)
        .expect("row");
    let mut cells: Vec<&str> = row.split(',').collect();
    cells[col] = "NaN";
    let bad = text.replacen(row, &cells.join(","), 1);
    let e = rotorsim::record::parse(&bad, "bad.csv")
        .expect_err("refused")
        .to_string();
    assert!(e.contains("'sas_fade'") && e.contains("NaN"), "{e}");
    // Without the SAS the recording has no SAS columns: the bytes of before.
    let (ok, _, err) = rotorsim(&[
        "simulate",
        "--speed",
        "80",
        "--duration",
        "0.1",
        "--out",
        out_s,
        "--force",
    ]);
    assert!(ok, "{err}");
    let text = std::fs::read_to_string(&out).expect("text");
    assert!(!text.contains("sas_"), "no SAS columns");
    assert!(text.contains("# format_version = 4\n"), "version 4 without");
    // With the SAS a step longer than 1/64 s is refused, naming the step and why; without
    // it, 0.02 s is a step.
    for sas in ["on", "off"] {
        let (ok, _, err) = rotorsim(&[
            "simulate",
            "--speed",
            "80",
            "--duration",
            "0.1",
            "--dt",
            "0.02",
            "--sas",
            sas,
            "--out",
            out_s,
            "--force",
        ]);
        if sas == "on" {
            assert!(
                !ok && err.contains("0.02") && err.contains("SAS") && !err.contains("panicked"),
                "{err}"
            );
        } else {
            assert!(ok, "without the SAS 0.02 s is a step: {err}");
        }
    }
}

#[test]
fn a_bad_sas_section_is_refused_by_key() {
    let base = rotorsim::model::UH60A_TOML;
    for (from, to, key) in [
        (
            "krqqpd_pct_per_deg_s = -0.5425",
            "",
            "sas.krqqpd_pct_per_deg_s",
        ),
        (
            "tlqqpd_s = 2.0",
            "tlqqpd_s = 2.0\nkrqqpx = 1.0",
            "sas.krqqpx",
        ),
        ("trqqpd_s = 0.023", "trqqpd_s = -0.023", "sas.trqqpd_s"),
        ("kphf1 = 0.0885", "kphf1 = \"x\"", "sas.kphf1"),
        ("kphf1 = 0.0885", "kphf1 = nan", "sas.kphf1"),
    ] {
        assert!(base.contains(from), "{from}");
        let text = base.replacen(from, to, 1);
        let err = HelicopterParams::from_toml_str(&text, "bad.toml")
            .expect_err("refused")
            .to_string();
        assert!(err.contains(key) && err.contains("bad.toml"), "{err}");
    }
    // `--sas on` with a file that has no [sas] says what to add.
    let dir = Scratch::new("sas-missing");
    let cfg = dir.join("nosas.toml");
    let start = base.find("\n[sas]").expect("[sas]");
    let end = base.find("\n[envelope]").expect("[envelope]");
    std::fs::write(&cfg, format!("{}{}", &base[..start], &base[end..])).expect("write");
    let (ok, _, err) = rotorsim(&[
        "trim",
        "--speeds",
        "0",
        "--sas",
        "on",
        "--config",
        cfg.to_str().expect("utf8"),
    ]);
    assert!(
        !ok && err.contains("[sas]") && !err.contains("panicked"),
        "{err}"
    );
    let (ok, _, err) = rotorsim(&[
        "trim",
        "--speeds",
        "0",
        "--config",
        cfg.to_str().expect("utf8"),
    ]);
    assert!(ok, "a file without [sas] still flies: {err}");
}

/// The fade is a ramp between 0 and 1 at 1/T_fade (GenHel's 2 s): a step that reaches an end
/// stops there. Without the end-of-step hold, the step from 0.9995 at 100 kt ended at
/// 1.00048 (measured: the stages read it clamped, so the last stage's rate is already 0).
#[test]
fn the_fade_stops_at_its_ends() {
    let heli = with_sas(true);
    let env = Environment::default();
    let fade = rotorsim::model::SAS_STATE_NAMES
        .iter()
        .position(|n| *n == "sas_fade")
        .expect("name");
    // Above 60 kt it ramps up to 1; in hover down to 0.
    for (kt, start, end) in [(100.0, 0.9995, 1.0), (0.0, 0.0005, 0.0)] {
        let t = trim(&heli, &TrimRequest::level(kt * MPS_PER_KT), &env).expect("trim");
        let mut s = t.state;
        s.sas.0[fade] = start;
        let next = heli.step(&s, &t.inputs, &env, DT).expect("step").state;
        assert_eq!(next.sas.0[fade], end, "{kt} kt");
        // Mid-ramp it moves by dt / T_fade, the ramp's rate.
        s.sas.0[fade] = 0.5;
        let mid = heli.step(&s, &t.inputs, &env, DT).expect("step").state;
        let moved = (mid.sas.0[fade] - 0.5).abs();
        assert!((moved - DT / 2.0).abs() < 1e-12, "{kt} kt: {moved}");
    }
}

/// The scripted remask with the SAS on (README, Studies): at the bundled pilot gains the
/// lateral loop is at its damping margin and the completion time is not adequate (61.2 s
/// measured); `--pilot-gain-scale 1.6` flies it adequately (25.4 s). The two ratings are a
/// regression snapshot of today's pilot and SAS (no reference says the bundled gains must
/// fail): a better pilot or SAS changes them, and this test with README. Both ways the recording
/// says what was flown. A scale outside 0.1..3 is refused, naming the option.
#[test]
fn the_scripted_remask_with_the_sas_needs_more_pilot_gain() {
    let d = Scratch::new("sas-remask");
    let mut results = Vec::new();
    for g in ["1.0", "1.6"] {
        let out = d.join(format!("remask-{g}.csv"));
        let (ok, stdout, err) = rotorsim(&[
            "autopilot",
            "--sas",
            "on",
            "--pilot-gain-scale",
            g,
            "--out",
            out.to_str().expect("utf8"),
        ]);
        assert!(ok, "{err}");
        let text = std::fs::read_to_string(&out).expect("recording");
        assert!(text.contains("# sas = on\n"), "SAS in the metadata");
        assert_eq!(text.contains("# pilot_gain_scale = 1.6\n"), g == "1.6");
        results.push(
            stdout
                .lines()
                .find(|l| l.starts_with("overall:"))
                .expect("overall")
                .to_string(),
        );
    }
    assert_eq!(results, ["overall: not_adequate", "overall: adequate"]);
    let (ok, _, err) = rotorsim(&[
        "autopilot",
        "--pilot-gain-scale",
        "5",
        "--out",
        d.join("x.csv").to_str().expect("utf8"),
    ]);
    assert!(
        !ok && err.contains("--pilot-gain-scale must be within [0.1, 3], got 5"),
        "{err}"
    );
}

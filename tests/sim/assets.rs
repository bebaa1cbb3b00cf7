//! Every bundled asset parses, and bad parameter files give errors that name the file, the
//! key and the reason.

use rotorsim::io::config::{ConfigError, load_helicopter, parse_toml};
use rotorsim::model::{HelicopterParams, ParamsError, UH60A_TOML};
use rotorsim::pilot::autopilot::{AutopilotGains, UH60A_GAINS_TOML};

#[test]
fn bundled_files_load() {
    HelicopterParams::from_toml_str(UH60A_TOML, "uh60a.toml").expect("helicopter");
    parse_toml::<AutopilotGains>(UH60A_GAINS_TOML, "autopilot").expect("gains");
    for entry in
        std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/helicopters")).expect("dir")
    {
        let path = entry.expect("entry").path();
        load_helicopter(Some(&path)).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}

#[test]
fn geometry_is_converted_to_body_axes() {
    // uh60a.md §1.2 with the S1 CG: hub 0.488 m forward and 1.722 m above the CG; tail rotor
    // 9.439 m aft and 1.968 m above.
    let p = HelicopterParams::uh60a();
    let hub = p.main_rotor.hub_body;
    assert!(
        (hub.x - 0.488).abs() < 1e-3 && (hub.z + 1.722).abs() < 1e-3,
        "{hub:?}"
    );
    let tr = p.tail_rotor.hub_body;
    assert!(
        (tr.x + 9.439).abs() < 1e-3 && (tr.z + 1.968).abs() < 1e-3,
        "{tr:?}"
    );
    // Hub stiffness Kβ = (λβ² − 1) Iβ Ω² ≈ 107 kN m/rad per blade.
    assert!(
        (p.main_rotor.hub_stiffness - 107_100.0).abs() < 1_000.0,
        "{}",
        p.main_rotor.hub_stiffness
    );
}

fn with_line_replaced(key_prefix: &str, new_line: &str) -> String {
    UH60A_TOML
        .lines()
        .map(|l| {
            if l.starts_with(key_prefix) {
                new_line.to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn unknown_key_names_file_and_key() {
    let text = UH60A_TOML.replace("[mass]\n", "[mass]\nmass_lb = 16400\n");
    let e = HelicopterParams::from_toml_str(&text, "my.toml").expect_err("unknown key");
    let msg = e.to_string();
    assert!(msg.contains("my.toml") && msg.contains("mass_lb"), "{msg}");
}

#[test]
fn malformed_toml_names_the_line() {
    let text = UH60A_TOML.replace("radius_m = 8.178", "radius_m = = 8.178");
    let msg = HelicopterParams::from_toml_str(&text, "bad.toml")
        .expect_err("syntax")
        .to_string();
    assert!(msg.contains("bad.toml") && msg.contains("line"), "{msg}");
}

#[test]
fn nan_and_out_of_range_values_name_the_key() {
    let text = with_line_replaced("radius_m = 8.178", "radius_m = nan");
    match HelicopterParams::from_toml_str(&text, "nan.toml") {
        Err(ParamsError::Invalid { key, reason, .. }) => {
            assert_eq!(key, "main_rotor.radius_m");
            assert!(reason.contains("finite"), "{reason}");
        }
        other => panic!("expected Invalid, got {other:?}"),
    }
    // 1e308 passed every check and surfaced as a trim that did not converge; 1e-300 passed
    // "> 0" and surfaced as a trim with an infinite residual (the mass) or an iteration limit
    // (the chord).
    for (line, key, value, says) in [
        ("mass_kg = 7438.9", "mass.mass_kg", "1e308", "1e12"),
        ("radius_m = 8.178", "main_rotor.radius_m", "1e308", "1e12"),
        (
            "mass_kg = 7438.9",
            "mass.mass_kg",
            "1e-300",
            "must be within [10, 200000]",
        ),
        (
            "chord_m = 0.527",
            "main_rotor.chord_m",
            "1e-300",
            "at least 1e-6",
        ),
    ] {
        let name = line.split(" =").next().expect("key");
        let text = with_line_replaced(line, &format!("{name} = {value}"));
        let msg = HelicopterParams::from_toml_str(&text, "odd.toml")
            .expect_err(value)
            .to_string();
        assert!(
            msg.contains(key) && msg.contains(value) && msg.contains(says),
            "{msg}"
        );
    }
    let text = with_line_replaced("mass_kg = 7438.9", "mass_kg = -5.0");
    let msg = HelicopterParams::from_toml_str(&text, "neg.toml")
        .expect_err("negative")
        .to_string();
    assert!(
        msg.contains("mass.mass_kg") && msg.contains("within [10, 200000]"),
        "{msg}"
    );
    // The optional hub drag (uh60a-ballin.toml): NaN and a negative area name the key.
    for bad in ["nan", "-1.0"] {
        let text = UH60A_TOML.replace(
            "[tailplane]",
            &format!("hub_drag_area_m2 = {bad}\n\n[tailplane]"),
        );
        match HelicopterParams::from_toml_str(&text, "hub.toml") {
            Err(ParamsError::Invalid { key, .. }) => assert_eq!(key, "fuselage.hub_drag_area_m2"),
            other => panic!("{bad}: expected Invalid, got {other:?}"),
        }
    }
    // The optional stabilator wash table (uh60a-ballin.toml): lengths that differ, a factor
    // outside [0, 3], NaN, breakpoints out of order, or only one of the two keys. A bad
    // breakpoint names the breakpoints' key; the rest name the values'.
    for (chi, k, key) in [
        (
            "[0.0, 50.0, 100.0]",
            "[0.4, 2.0]",
            "tailplane.downwash_factors",
        ),
        ("[0.0, 100.0]", "[0.4, 3.5]", "tailplane.downwash_factors"),
        ("[0.0, 100.0]", "[nan, 1.0]", "tailplane.downwash_factors"),
        ("[0.0, nan]", "[0.4, 1.0]", "tailplane.downwash_chi_deg"),
        ("[50.0, 0.0]", "[0.4, 1.0]", "tailplane.downwash_chi_deg"),
        ("[]", "[0.4, 1.0]", "tailplane.downwash_factors"),
    ] {
        let text = UH60A_TOML.replace(
            "[fin]",
            &format!("downwash_chi_deg = {chi}\ndownwash_factors = {k}\n\n[fin]"),
        );
        match HelicopterParams::from_toml_str(&text, "wash.toml") {
            Err(ParamsError::Invalid { key: got, .. }) => assert_eq!(got, key, "{chi} {k}"),
            other => panic!("{chi} {k}: expected Invalid, got {other:?}"),
        }
    }
    // The optional compressibility drag (uh60a-ballin.toml): the same checks, a Mach number
    // outside [0, 2], a negative increment; the message names the key that is wrong.
    for (mach, drag, key) in [
        (
            "[0.7, 0.8, 0.9]",
            "[0.0, 0.01]",
            "main_rotor.compressibility_drag",
        ),
        (
            "[0.7, 2.5]",
            "[0.0, 0.01]",
            "main_rotor.compressibility_mach",
        ),
        (
            "[0.7, 0.8]",
            "[0.0, -0.01]",
            "main_rotor.compressibility_drag",
        ),
        (
            "[0.7, nan]",
            "[0.0, 0.01]",
            "main_rotor.compressibility_mach",
        ),
        (
            "[0.8, 0.7]",
            "[0.0, 0.01]",
            "main_rotor.compressibility_mach",
        ),
        ("[0.7, 0.8]", "[]", "main_rotor.compressibility_drag"),
    ] {
        let text = UH60A_TOML.replace(
            "[tail_rotor]",
            &format!(
                "compressibility_mach = {mach}\ncompressibility_drag = {drag}\n\n[tail_rotor]"
            ),
        );
        match HelicopterParams::from_toml_str(&text, "mach.toml") {
            Err(ParamsError::Invalid { key: k, .. }) => assert_eq!(k, key, "{mach} {drag}"),
            other => panic!("{mach} {drag}: expected Invalid, got {other:?}"),
        }
    }
    let p = HelicopterParams::from_toml_str(UH60A_TOML, "default").expect("default");
    assert!(p.main_rotor.compressibility_drag.is_none());
    // The fuselage tables: breakpoints out of order or NaN name the breakpoints' key, a NaN
    // value or a length mismatch the values' key.
    let cx_alpha = "cx_alpha_deg = [-180.0, -160.0, -90.0, -30.0, 0.0, 20.0, 90.0, 160.0, 180.0]";
    let cx = "cx = [0.1, 0.08, 0.0, -0.07, -0.08, -0.07, 0.0, 0.08, 0.1]";
    for (from, to, key) in [
        (
            cx_alpha,
            cx_alpha.replace("-90.0", "-170.0"),
            "fuselage.cx_alpha_deg",
        ),
        (
            cx_alpha,
            cx_alpha.replace("20.0", "nan"),
            "fuselage.cx_alpha_deg",
        ),
        (cx, cx.replace("0.08, 0.1]", "0.08, inf]"), "fuselage.cx"),
        (cx, cx.replace(", 0.1]", "]"), "fuselage.cx"),
    ] {
        let text = with_line_replaced(from, &to);
        match HelicopterParams::from_toml_str(&text, "fus.toml") {
            Err(ParamsError::Invalid {
                key: got, reason, ..
            }) => {
                assert_eq!(got, key, "{to}: {reason}")
            }
            other => panic!("{to}: expected Invalid, got {other:?}"),
        }
    }
}

#[test]
fn missing_file_is_a_clear_error() {
    let e =
        load_helicopter(Some(std::path::Path::new("/nonexistent/heli.toml"))).expect_err("missing");
    assert!(matches!(e, ConfigError::Read(_)));
    assert!(e.to_string().contains("/nonexistent/heli.toml"));
}

#[test]
fn readme_pictures_are_small_valid_pngs_that_the_readme_shows() {
    // Issue 14: the README's pictures are committed small (PNG, at most 200 kB each) under
    // assets/screenshots/, written by `bash .ci/demo`; the README shows every one of them.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/screenshots");
    let readme =
        std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
            .expect("README.md");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .expect("assets/screenshots")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let want = [
        "bandwidth_chart.png",
        "bode.png",
        "chase.png",
        "cockpit.png",
        "replay.png",
        "score.png",
        "trims_ballin.png",
    ];
    assert_eq!(names, want, "the README's picture set");
    for n in want {
        let path = dir.join(n);
        let bytes = std::fs::metadata(&path).expect("size").len();
        assert!(bytes <= 200_000, "{n}: {bytes} bytes");
        let img = image::open(&path).expect("decodes");
        assert!(img.width() >= 600, "{n}: {} px wide", img.width());
        assert!(
            readme.contains(&format!("(assets/screenshots/{n})")),
            "README shows {n}"
        );
    }
}

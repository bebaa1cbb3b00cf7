//! The model against UH-60A flight test (`assets/flight-test/`, copied from the project's
//! reference data with their citation lines).
//!
//! What is asserted is the issue's own criteria that the model meets today; the ones it does
//! not yet meet (the collective, longitudinal, pitch and power trim bands for the default
//! file; the collective, longitudinal and pedal ones for the Ballin file) are reported by
//! `rotorsim validate` and in the README, not asserted here (asserting them would fail;
//! loosening them would hide the gap).
//! - Hover p/δlat and q/δlon (Fletcher 1995 Fig. 3), 1.5–10 rad/s where flight γ² ≥ 0.6:
//!   mean |gain error| ≤ 3 dB and worst phase error ≤ 20°: issue 10's acceptance bounds, set
//!   against the best validated open UH-60A model (0.9–1.6 dB gain RMS, 6–12° phase RMS on the
//!   same responses). What they leave room for: the digitized curves (about 1 dB), the
//!   14,350 lb / sea-level assumption (about 1 dB) and the model's own first-harmonic
//!   rotor; the model today sits at 1.2 / 1.3 dB and 19.7 / 9.9° (README), so the gain bound
//!   has slack and the phase bound little.
//! - Roll in hover: phase delay 0.05–0.12 s and bandwidth within 25 % of 3.5 rad/s, issue
//!   10's bounds around the flight test's 0.080 s and 3.51 rad/s as the issue gives them (the
//!   delay window is not symmetric about the flight value: it separates a rotor with its flap
//!   and inflow lag from the quasi-steady one's 0.018 s); the model's 0.080 s and 3.31 rad/s
//!   sit inside both.
//! - Level trims at Ballin's condition (16,000 lb, CG FS 351.0 / WL 231.5 in, 5,250 ft DA)
//!   against `aefa_test` from 50 kt: lateral within 12 %, pedal within 5.5 % of travel. These
//!   are issue 10's bands, taken from an independent JSBSim UH-60 model's agreement with
//!   GENHEL's Table 4 (the TM-85890 test uses them that way); against flight test, which
//!   scatters more than a GENHEL table, they are a demand, not a fit of this data.
//! - `uh60a-ballin.toml` (Ballin's flight-test configuration) meets the same hover, lateral
//!   and climb criteria (not the pedal band: 6.8 %, nor the longitudinal one at 140 kt: 8.6 %)
//!   and also the pitch band (within 1.5°) and the main-rotor power band (within 8 % of
//!   `aefa_test` from 50 kt), the bands; its collective and longitudinal errors are
//!   below uh60a.toml's.
//! - 100 kt climbs (Fig. B3): collective and power rise with climb rate, slopes within 15 % of
//!   the flight least-squares slopes (four flight points; B3 gives no weight or altitude, so
//!   the B1 condition is assumed). Issue 10 asks for the signs and slopes without a number;
//!   15 % is ours: the flight slopes themselves are uncertain by 12.8 % (collective, 14.25 %
//!   per 1000 ft/min) and 11.7 % (power, 483 hp), the standard errors of a least-squares
//!   slope from the four points' scatter about their line, so 15 % is a little more than
//!   one standard error.
//! - The comparison itself on known answers: a model equal to the flight data has zero
//!   error; one 3 dB high and lagging 10° more has exactly those errors.

use rotorsim::analysis::validation::{
    BALLIN_B1_CSV, BALLIN_B3_CSV, Condition, FLETCHER_FIG3_CSV, ModelFrf, ValidationReport,
    compare_frf, parse_data,
};
use rotorsim::model::{UH60A_BALLIN_TOML, UH60A_TOML};

#[test]
fn bundled_data_parse_and_cite_their_sources() {
    for (text, n) in [
        (FLETCHER_FIG3_CSV, 1500),
        (BALLIN_B1_CSV, 580),
        (BALLIN_B3_CSV, 300),
    ] {
        assert!(
            text.lines()
                .next()
                .is_some_and(|l| l.starts_with("# source:"))
        );
        let d = parse_data(text, "x.csv").expect("parses");
        assert!(d.len() > n, "{} points", d.len());
    }
    let bad = "# c\nresponse,quantity,frequency_rad_s,value,flag\np_lat,phase_deg,1.0,NaN,\n";
    let e = parse_data(bad, "bad.csv").expect_err("NaN");
    assert_eq!(e.line, 3);
    assert!(
        e.to_string().contains("bad.csv:3") && e.to_string().contains("value"),
        "{e}"
    );
}

#[test]
fn the_comparison_has_known_answers() {
    let data = parse_data(FLETCHER_FIG3_CSV, "fletcher").expect("data");
    let curve = |q: &str| -> Vec<(f64, f64)> {
        let mut v: Vec<(f64, f64)> = data
            .iter()
            .filter(|p| p.group == "p_lat" && p.quantity == q)
            .map(|p| (p.x, p.y))
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    };
    // A "model" sampled on the phase points, with the gain interpolated there.
    let ph = curve("phase_deg");
    let mag = curve("magnitude_db");
    let at = |pts: &[(f64, f64)], w: f64| {
        let k = pts
            .windows(2)
            .position(|p| p[0].0 <= w && w <= p[1].0)
            .expect("in range");
        let (a, b) = (pts[k], pts[k + 1]);
        a.1 + (w.ln() - a.0.ln()) / (b.0.ln() - a.0.ln()) * (b.1 - a.1)
    };
    let omega: Vec<f64> = ph
        .iter()
        .map(|p| p.0)
        .filter(|w| *w > 0.5 && *w < 15.0)
        .collect();
    let exact = ModelFrf {
        gain_db: omega.iter().map(|w| at(&mag, *w)).collect(),
        // One whole turn off: the comparison must move it to the flight's branch.
        phase_deg: omega.iter().map(|w| at(&ph, *w) + 360.0).collect(),
        coherence: vec![1.0; omega.len()],
        omega: omega.clone(),
    };
    let e = compare_frf(&exact, &data, "p_lat").expect("compare");
    assert!(e.points >= 15);
    assert!(
        e.mean_gain_error_db < 1e-9 && e.worst_phase_error_deg < 1e-9,
        "{e:?}"
    );
    let mut off = exact.clone();
    off.gain_db.iter_mut().for_each(|g| *g += 3.0);
    off.phase_deg.iter_mut().for_each(|p| *p -= 10.0);
    let e = compare_frf(&off, &data, "p_lat").expect("compare");
    assert!((e.mean_gain_error_db - 3.0).abs() < 1e-9, "{e:?}");
    assert!((e.worst_phase_error_deg - 10.0).abs() < 1e-9, "{e:?}");
    assert!((e.rms_phase_error_deg - 10.0).abs() < 1e-9, "{e:?}");
}

#[test]
fn a_condition_moves_the_cg_and_sets_the_weight() {
    let base = Condition {
        weight_lb: 16_400.0,
        cg_fs_in: 360.4,
        cg_wl_in: Some(247.2),
        density_altitude_ft: 0.0,
        sas_fps_off: false,
        stabilator_fixed_deg: None,
    };
    let fwd = Condition {
        cg_fs_in: 350.4,
        ..base
    };
    let a = base
        .helicopter(UH60A_TOML, "uh60a", Default::default())
        .expect("model");
    let b = fwd
        .helicopter(UH60A_TOML, "uh60a", Default::default())
        .expect("model");
    // Body x is forward: a CG 10 in further forward puts the hub 10 in further aft of it.
    let dx = b.params().main_rotor.hub_body.x - a.params().main_rotor.hub_body.x;
    assert!((dx + 10.0 * 0.0254).abs() < 1e-9, "{dx}");
    assert!((a.params().mass.mass - 16_400.0 * 0.453_592_37).abs() < 1e-9);
    // 5,250 ft density altitude at 300 m above the field: the field sits 300 m lower.
    assert!((Condition::BALLIN.field_elevation_m(300.0) - (5_250.0 * 0.3048 - 300.0)).abs() < 1e-9);
}

#[test]
fn the_model_meets_the_flight_test_criteria_it_is_held_to() {
    let rep = ValidationReport::run(UH60A_TOML, "uh60a.toml", Default::default(), &mut |_| {})
        .expect("data");
    let worst = hover_and_climb_criteria(&rep);
    assert!(worst("pedal") <= 5.5, "pedal {}", worst("pedal"));
}

/// The Ballin flight-test configuration (`uh60a-ballin.toml`: GenHel's collective rigging,
/// the whole aircraft's 35 ft² of drag, GenHel's rotor wash and dynamic-pressure ratio at the
/// stabilator, GenHel's compressibility drag rise and its main-rotor downwash correction
/// terms) meets the same hover and climb criteria and, unlike uh60a.toml, two more bands of
/// issue 10: the main-rotor power within 8 % of the flight test at every speed from 50 kt
/// (7.5 % worst; uh60a.toml: 30 % low at 140 kt) and the pitch attitude within 1.5° (1.44°
/// worst; uh60a.toml: 1.88°). Its pedal (6.8 % at 72 kt) and its longitudinal stick at 140 kt
/// (8.0 % forward of the flight test) are outside their bands, so those are not asserted for
/// it.
///
/// The roll attitude is held to 1° of Fig. B1(e)'s at every flight point from 50 kt (0.77°
/// worst). The bound is a quarter of what GenHel's downwash correction side force alone tilts
/// the trim at 140 kt (19.45 ft² of the free-stream dynamic pressure against the weight,
/// 3.96°: without the terms the model banked 0.4–3.6° left of the flight test, growing with
/// the dynamic pressure); the flight points themselves span −0.24 to +1.66° from 50 kt.
#[test]
fn the_ballin_configuration_meets_the_power_and_pitch_bands() {
    let rep = ValidationReport::run(
        UH60A_BALLIN_TOML,
        "uh60a-ballin.toml",
        Default::default(),
        &mut |_| {},
    )
    .expect("data");
    let worst = hover_and_climb_criteria(&rep);
    assert!(
        worst("main_rotor_power") <= 8.0,
        "power {}",
        worst("main_rotor_power")
    );
    assert!(
        worst("pitch_attitude") <= 1.5,
        "pitch {}",
        worst("pitch_attitude")
    );
    assert!(worst("roll_angle") <= 1.0, "roll {}", worst("roll_angle"));
    // README's claim: the collective and longitudinal errors (worst and mean) are below the
    // TM-85890 file's.
    let base = ValidationReport::run(UH60A_TOML, "uh60a.toml", Default::default(), &mut |_| {})
        .expect("data");
    let errors = |r: &ValidationReport, q: &str| {
        let t = r.level_trims.as_ref().expect("trims");
        let t = t.iter().find(|t| t.quantity == q).expect(q);
        (t.worst_error, t.mean_error)
    };
    for q in ["collective", "longitudinal_cyclic"] {
        let (b, a) = (errors(&base, q), errors(&rep, q));
        assert!(
            a.0 < b.0 && a.1 < b.1,
            "{q}: {a:?} against uh60a.toml's {b:?}"
        );
    }
    // The file's changes as loaded: the hub drag at the rotor hub, GenHel's wash table (in
    // radians of wake skew), its q ratio and its drag rise (against Mach number, unconverted);
    // the default file has none of them.
    let p = rotorsim::model::HelicopterParams::from_toml_str(UH60A_BALLIN_TOML, "ballin")
        .expect("params");
    assert!((p.fuselage.hub_drag_area - 1.065).abs() < 1e-12);
    assert_eq!(p.fuselage.hub_body, p.main_rotor.hub_body);
    let wash = p.tailplane.downwash_table.as_ref().expect("wash table");
    assert!((wash.eval(85f64.to_radians()) - 0.5 * (1.89 + 1.62)).abs() < 1e-12);
    assert_eq!(p.tailplane.dynamic_pressure_ratio, 0.75);
    let rise = p
        .main_rotor
        .compressibility_drag
        .as_ref()
        .expect("drag rise");
    assert!((rise.eval(0.85) - 0.5 * (0.0095 + 0.0425)).abs() < 1e-12);
    assert!(p.fuselage.downwash_correction.is_some());
    let d =
        rotorsim::model::HelicopterParams::from_toml_str(UH60A_TOML, "default").expect("params");
    assert!(d.tailplane.downwash_table.is_none());
    assert_eq!(d.tailplane.dynamic_pressure_ratio, 0.4);
    assert!(d.main_rotor.compressibility_drag.is_none());
    assert!(d.fuselage.downwash_correction.is_none());
}

/// Asserts the criteria both bundled files meet (hover responses and roll metrics, lateral
/// trims, climb slopes); returns the worst error per trim quantity.
fn hover_and_climb_criteria(rep: &ValidationReport) -> impl Fn(&str) -> f64 + '_ {
    for r in &rep.frequency_responses {
        let e = r.as_ref().expect("response compared");
        eprintln!(
            "{}: {} points, mean |dgain| {:.2} dB (signed {:+.2}), RMS phase {:.1} deg, worst {:.1} deg at {:.2} rad/s",
            e.response,
            e.points,
            e.mean_gain_error_db,
            e.mean_signed_gain_error_db,
            e.rms_phase_error_deg,
            e.worst_phase_error_deg,
            e.worst_phase_at_rad_s
        );
        assert!(e.points >= 15, "{}: {} points", e.response, e.points);
        assert!(
            e.mean_gain_error_db <= 3.0,
            "{}: {:.2} dB",
            e.response,
            e.mean_gain_error_db
        );
        // Issue 10's criterion: the worst phase error over the same band within 20°. The
        // digitised flight phase is good to a few degrees and the Pitt–Peters/multiblade
        // model's own approximations to about ±5–10° (design study), so 20° separates a rotor
        // with its flap and inflow lag from one without (the quasi-steady rotor misses by
        // 32° on p and 47° on q).
        assert!(
            e.worst_phase_error_deg <= 20.0,
            "{}: worst phase error {:.1} deg at {:.2} rad/s",
            e.response,
            e.worst_phase_error_deg,
            e.worst_phase_at_rad_s
        );
    }
    // Roll in hover (ADS-33E-PRF §3.3.2.1 metrics of the same p/δlat): phase delay between
    // 0.05 and 0.12 s, bandwidth within 25 % of 3.5 rad/s (flight: 0.080 s, 3.51 rad/s from
    // the data by the same code, checked here too).
    let r = rep.roll_hq.as_ref().expect("roll bandwidth");
    eprintln!("roll: {r:?}");
    assert!((0.075..0.085).contains(&r.flight_phase_delay_s), "{r:?}");
    assert!((3.4..3.6).contains(&r.flight_bandwidth_rad_s), "{r:?}");
    assert!((0.05..=0.12).contains(&r.model_phase_delay_s), "{r:?}");
    assert!((r.model_bandwidth_rad_s / 3.5 - 1.0).abs() <= 0.25, "{r:?}");
    let trims = rep.level_trims.as_ref().expect("trims");
    for t in trims {
        eprintln!(
            "{}: mean {:.2}, worst {:.2} {}",
            t.quantity, t.mean_error, t.worst_error, t.unit
        );
        assert!(t.rows.len() >= 4, "{}: {} points", t.quantity, t.rows.len());
    }
    let worst = move |q: &str| trims.iter().find(|t| t.quantity == q).expect(q).worst_error;
    assert!(
        worst("lateral_cyclic") <= 12.0,
        "lateral {}",
        worst("lateral_cyclic")
    );
    let c = rep.climbs.as_ref().expect("climbs");
    eprintln!("climb slopes: {c:?}");
    for (m, f) in [
        (c.model_collective, c.flight_collective),
        (c.model_power_hp, c.flight_power_hp),
    ] {
        assert!(m > 0.0 && f > 0.0, "{m} vs {f}");
        assert!((m - f).abs() <= 0.15 * f, "slope {m} vs flight {f}");
    }
    worst
}

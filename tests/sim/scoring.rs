//! The MTE scorer on synthetic vertical-remask trajectories: perfect, just inside desired,
//! just inside adequate, failing each criterion, a hesitating start, an unfinished run.
//! Limits come from the bundled course file (ADS-33E-PRF §3.11.10, recalled values); the
//! margins below (±0.05 of the limit) test the comparison, not the physics.

use rotorsim::scoring::{Rating, Sample, score};
use rotorsim::world::course::Course;

const DT: f64 = 0.05;

/// Piecewise-linear path through (t, north, east, wheel height) keyframes, heading 0.
fn path(keys: &[(f64, f64, f64, f64)]) -> Vec<Sample> {
    let mut out = Vec::new();
    let t_end = keys.last().expect("keys").0;
    let mut t = 0.0;
    while t <= t_end + 1e-9 {
        let i = keys
            .iter()
            .rposition(|k| k.0 <= t)
            .expect("key")
            .min(keys.len() - 2);
        let (a, b) = (keys[i], keys[i + 1]);
        let f = ((t - a.0) / (b.0 - a.0)).clamp(0.0, 1.0);
        let lerp = |x: f64, y: f64| x + f * (y - x);
        let span = b.0 - a.0;
        out.push(Sample {
            time_s: t,
            north_m: lerp(a.1, b.1),
            east_m: lerp(a.2, b.2),
            wheel_height_m: lerp(a.3, b.3),
            heading_rad: 0.0,
            pitch_rad: 0.05,
            roll_rad: 0.0,
            velocity_ned: [(b.1 - a.1) / span, (b.2 - a.2) / span, -(b.3 - a.3) / span],
        });
        t += DT;
    }
    out
}

/// A clean remask: 3 s hover, 5 s descent, translation, 5 s climb, then 10 s of hover.
fn clean(translate_s: f64) -> Vec<Sample> {
    let t2 = 8.0 + translate_s;
    path(&[
        (0.0, 0.0, 0.0, 22.86),
        (3.0, 0.0, 0.0, 22.86),
        (8.0, 0.0, 0.0, 7.62),
        (t2, 0.0, 91.44, 7.62),
        (t2 + 5.0, 0.0, 91.44, 22.86),
        (t2 + 15.0, 0.0, 91.44, 22.86),
    ])
}

fn course() -> Course {
    Course::builtin("vertical-remask").expect("course")
}

fn result(samples: &[Sample], name: &str) -> (Rating, f64) {
    let s = score(&course(), samples).expect("score");
    let c = s
        .criteria
        .iter()
        .find(|c| c.name == name)
        .expect("criterion");
    (c.result, c.worst)
}

#[test]
fn a_perfect_run_is_desired_with_the_right_time() {
    let s = score(&course(), &clean(10.0)).expect("score");
    assert_eq!(s.overall, Rating::Desired, "{s:#?}");
    // Departure from the 1.52 m start box at 3 s + 1.52/3.05 s = 3.50 s; stabilised end at 23 s.
    assert!((s.start_s - 3.5).abs() < 2.0 * DT, "start {}", s.start_s);
    let end = s.end_s.expect("end");
    assert!((end - 23.0).abs() < 2.0 * DT, "end {end}");
    assert!(s.provenance.contains("recalled"));
}

#[test]
fn longitudinal_limits_are_sharp() {
    for (offset, want) in [
        (3.0, Rating::Desired),
        (3.1, Rating::Adequate),
        (6.05, Rating::Adequate),
        (6.2, Rating::NotAdequate),
    ] {
        let mut s = clean(10.0);
        for x in s.iter_mut().filter(|x| (10.0..14.0).contains(&x.time_s)) {
            x.north_m = offset;
        }
        let (r, worst) = result(&s, "longitudinal_position");
        assert_eq!(r, want, "offset {offset}: worst {worst}");
        assert!((worst - offset).abs() < 1e-9);
    }
}

/// Each criterion is graded on its own signal: a heading excursion, a high final hover or a
/// slow completion moves that criterion's rating and leaves the others desired.
#[test]
fn heading_final_altitude_and_time_each_grade_alone() {
    let others_desired = |s: &[Sample], except: &str| {
        let sc = score(&course(), s).expect("score");
        for c in sc.criteria.iter().filter(|c| c.name != except) {
            assert_eq!(
                c.result,
                Rating::Desired,
                "{} with only {except} off",
                c.name
            );
        }
    };
    let mut s = clean(10.0);
    for x in s.iter_mut().filter(|x| (12.0..13.0).contains(&x.time_s)) {
        x.heading_rad = 16f64.to_radians();
    }
    assert_eq!(result(&s, "heading").0, Rating::NotAdequate);
    others_desired(&s, "heading");

    // Final hover 2 m high (adequate: desired ±1.52, adequate ±3.05); still inside the end box.
    let mut s = clean(10.0);
    let end_t = 23.0;
    for x in s.iter_mut().filter(|x| x.time_s > end_t + 1.5) {
        x.wheel_height_m += 2.0;
    }
    assert_eq!(result(&s, "final_hover_altitude").0, Rating::Adequate);
    others_desired(&s, "final_hover_altitude");

    // Completion (start 3.5 s, end = 13 s + translation): 18 s translation → 27.5 s
    // (adequate), 23 s → 32.5 s (not adequate).
    assert_eq!(result(&clean(18.0), "completion_time").0, Rating::Adequate);
    let (r, worst) = result(&clean(23.0), "completion_time");
    assert_eq!(r, Rating::NotAdequate, "worst {worst}");
}

#[test]
fn a_hesitating_start_does_not_start_the_clock() {
    // The pilot sinks 1 m (inside the 1.52 m start box), waits 6 s, climbs back, then flies.
    let s = path(&[
        (0.0, 0.0, 0.0, 22.86),
        (2.0, 0.0, 0.0, 21.86),
        (8.0, 0.0, 0.0, 21.86),
        (9.0, 0.0, 0.0, 22.86),
        (10.0, 0.0, 0.0, 22.86),
        (15.0, 0.0, 0.0, 7.62),
        (25.0, 0.0, 91.44, 7.62),
        (30.0, 0.0, 91.44, 22.86),
        (40.0, 0.0, 91.44, 22.86),
    ]);
    let sc = score(&course(), &s).expect("score");
    assert!((sc.start_s - 10.5).abs() < 2.0 * DT, "start {}", sc.start_s);
    assert_eq!(sc.overall, Rating::Desired, "{sc:#?}");
    // Leaving the box and coming back before going counts from the last exit, too.
    let s2 = path(&[
        (0.0, 0.0, 0.0, 22.86),
        (2.0, 0.0, 2.0, 22.86),
        (4.0, 0.0, 0.0, 22.86),
        (6.0, 0.0, 0.0, 22.86),
        (11.0, 0.0, 0.0, 7.62),
        (21.0, 0.0, 91.44, 7.62),
        (26.0, 0.0, 91.44, 22.86),
        (36.0, 0.0, 91.44, 22.86),
    ]);
    let sc2 = score(&course(), &s2).expect("score");
    assert!(sc2.start_s > 6.0, "start {}", sc2.start_s);
}

#[test]
fn an_unfinished_run_is_not_adequate_with_a_note() {
    let s = path(&[
        (0.0, 0.0, 0.0, 22.86),
        (3.0, 0.0, 0.0, 22.86),
        (8.0, 0.0, 0.0, 7.62),
        (20.0, 0.0, 60.0, 7.62),
    ]);
    let sc = score(&course(), &s).expect("score");
    assert_eq!(sc.overall, Rating::NotAdequate);
    assert!(sc.end_s.is_none() && sc.notes.iter().any(|n| n.contains("never reached")));
}

#[test]
fn bad_trajectories_are_errors() {
    assert!(score(&course(), &clean(10.0)[..1]).is_err());
    let mut s = clean(10.0);
    s[40].north_m = f64::NAN;
    assert!(
        score(&course(), &s)
            .unwrap_err()
            .to_string()
            .contains("non-finite")
    );
    let still = path(&[(0.0, 0.0, 0.0, 22.86), (10.0, 0.0, 0.0, 22.86)]);
    assert!(
        score(&course(), &still)
            .unwrap_err()
            .to_string()
            .contains("never started")
    );
    // A course without a [detection] block cannot be scored: a clear error, not a guess.
    let mut unscored = course();
    unscored.detection = None;
    let e = score(&unscored, &clean(10.0)).expect_err("no detection");
    assert!(e.to_string().contains("no [detection]"), "{e}");
}

#[test]
fn the_live_detector_finds_the_scorers_start_and_end() {
    // Clean, hesitating (inside the box), and out-of-the-box-and-back starts.
    let runs = [
        clean(10.0),
        path(&[
            (0.0, 0.0, 0.0, 22.86),
            (2.0, 0.0, 0.0, 21.86),
            (8.0, 0.0, 0.0, 21.86),
            (9.0, 0.0, 0.0, 22.86),
            (10.0, 0.0, 0.0, 22.86),
            (15.0, 0.0, 0.0, 7.62),
            (25.0, 0.0, 91.44, 7.62),
            (30.0, 0.0, 91.44, 22.86),
            (40.0, 0.0, 91.44, 22.86),
        ]),
        path(&[
            (0.0, 0.0, 0.0, 22.86),
            (2.0, 0.0, 2.0, 22.86),
            (4.0, 0.0, 0.0, 22.86),
            (6.0, 0.0, 0.0, 22.86),
            (11.0, 0.0, 0.0, 7.62),
            (21.0, 0.0, 91.44, 7.62),
            (26.0, 0.0, 91.44, 22.86),
            (36.0, 0.0, 91.44, 22.86),
        ]),
    ];
    let c = course();
    let d = c.detection.as_ref().expect("detection");
    for (k, samples) in runs.iter().enumerate() {
        let sc = score(&c, samples).expect("score");
        let mut live = rotorsim::scoring::LiveDetector::default();
        for s in samples {
            live.update(d, s);
        }
        assert_eq!(live.start_s, Some(sc.start_s), "run {k}: start");
        assert_eq!(live.end_s, sc.end_s, "run {k}: end");
        assert!(
            sc.end_s.is_some(),
            "run {k} must finish for the comparison to mean anything"
        );
    }
}

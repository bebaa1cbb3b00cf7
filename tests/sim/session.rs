//! The executive: the scripted vertical remask flown through a `Session` with the recorder
//! as a sink, read back by the one reader, scored, and verified bit for bit — the
//! autopilot → record → score → verify pipeline in the pure core. Also the session's own
//! contract: bounded real-time catch-up, reset, a model stop reported once, a failing sink
//! stopping the run with its name.
//!
//! References: the score is at least adequate, as the bundled remask's is (README, 26.59 s
//! adequate with `rotorsim autopilot`; the CLI path itself is tested in `cli.rs`);
//! verification is exact (bits), so there is no tolerance to choose.

use std::io::Write;
use std::sync::{Arc, Mutex};

use rotorsim::model::{Helicopter, PilotInputs};
use rotorsim::record::{Divergence, Meta, Recorder, parse};
use rotorsim::scoring::{Rating, score};
use rotorsim::session::{
    DEFAULT_DT, MAX_CATCH_UP_S, Scenario, ScriptedPilot, Session, SessionError, Sink, SinkError,
    StartCondition, StepCounter, StepData,
};
use rotorsim::world::course::Course;

/// A writer into a shared buffer.
#[derive(Clone, Default)]
struct Shared(Arc<Mutex<Vec<u8>>>);

impl Write for Shared {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        self.0
            .lock()
            .map_err(|_| std::io::Error::other("poisoned"))?
            .extend_from_slice(b);
        Ok(b.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// A trimmed hover with a recorder writing into the returned buffer.
fn recorded_hover(heli: &Helicopter) -> (Session, Shared) {
    let mut session =
        Session::new(heli.clone(), Scenario::new(None), StartCondition::Hover).expect("trim");
    let buf = Shared::default();
    let meta = Meta {
        format_version: rotorsim::record::FORMAT_VERSION,
        dt_s: DEFAULT_DT,
        course: "none".into(),
        ..Default::default()
    };
    session.attach(Box::new(
        Recorder::new(buf.clone(), &meta, heli).expect("header"),
    ));
    (session, buf)
}

fn remask_session(heli: &Helicopter) -> Session {
    let course = Course::builtin("vertical-remask").expect("course");
    let s = Session::new(
        heli.clone(),
        Scenario::new(Some(course.clone())),
        StartCondition::Hover,
    )
    .expect("trim");
    let pilot = ScriptedPilot::route(&course, 3.0, heli, s.start().reference);
    s.with_pilot(pilot)
}

#[test]
fn autopilot_record_score_verify_pipeline() {
    let heli = Helicopter::uh60a();
    let course = Course::builtin("vertical-remask").expect("course");
    let mut session = remask_session(&heli);
    let buf = Shared::default();
    let meta = Meta {
        format_version: rotorsim::record::FORMAT_VERSION,
        dt_s: DEFAULT_DT,
        course: course.name.clone(),
        ..Default::default()
    };
    session.attach(Box::new(
        Recorder::new(buf.clone(), &meta, &heli).expect("header"),
    ));
    let mut finished = None;
    while session.time() < 60.0 {
        session.step().expect("step");
        if session.route_finished() {
            let f = *finished.get_or_insert(session.time());
            if session.time() - f > 25.0 {
                break;
            }
        }
    }
    assert!(
        finished.is_some(),
        "the scripted pilot did not finish the route"
    );
    session.finish().expect("finish");
    let text = String::from_utf8(buf.0.lock().expect("buffer").clone()).expect("utf8");
    let rec = parse(&text, "remask.csv").expect("parse");
    assert!(!rec.truncated);
    let sc = score(&course, &rec.samples()).expect("score");
    assert!(
        matches!(sc.overall, Rating::Desired | Rating::Adequate),
        "remask scored {}",
        sc.overall
    );
    let v = rec.verify(&heli).expect("re-simulates bit for bit");
    assert_eq!(v.states.len(), rec.rows.len());

    // One recorded value changed in its last bit: verification names the field and time.
    let mut bad = rec.clone();
    let k = bad.rows.len() / 2;
    bad.rows[k].state.velocity_body.y =
        f64::from_bits(bad.rows[k].state.velocity_body.y.to_bits() ^ 1);
    match bad.verify(&heli) {
        Err(Divergence::Field { field, time_s, .. }) => {
            assert_eq!(field, "v_m_s");
            assert_eq!(time_s, bad.rows[k].state.time);
        }
        other => panic!("expected a divergence in v_m_s, got {other:?}"),
    }
    // A different model diverges too.
    let heavy = Helicopter::new(heli.params().clone().with_mass(7000.0));
    assert!(rec.verify(&heavy).is_err());
}

#[test]
fn advance_runs_the_owed_steps_with_a_bounded_catch_up() {
    let mut s = Session::new(
        Helicopter::uh60a(),
        Scenario::new(None),
        StartCondition::Hover,
    )
    .expect("trim");
    let counter = StepCounter::default();
    s.attach(Box::new(counter.clone()));
    let r = s.advance(1.0 / 64.0).expect("advance");
    assert_eq!(r.steps, 4);
    // A 2 s stall catches up at most MAX_CATCH_UP_S of simulated time.
    let r = s.advance(2.0).expect("advance");
    assert_eq!(r.steps as f64, (MAX_CATCH_UP_S / DEFAULT_DT).floor());
    assert_eq!(counter.count(), 4 + r.steps as u64);
    assert!((s.clock().dropped_s() - (2.0 - MAX_CATCH_UP_S)).abs() < 1e-12);
    // Paused: no steps.
    s.clock_mut().set_paused(true);
    assert_eq!(s.advance(1.0).expect("advance").steps, 0);
    // Reset: back to the start state, bit for bit.
    s.reset().expect("reset");
    assert_eq!(s.state().to_vector(), s.start().state.to_vector());
    assert_eq!(s.time(), s.start().state.time);
}

#[test]
fn a_model_stop_is_reported_once_and_cleared_by_reset() {
    let mut s = Session::new(
        Helicopter::uh60a(),
        Scenario::new(None),
        StartCondition::Hover,
    )
    .expect("trim");
    let mut u: PilotInputs = s.start().inputs;
    u.collective_pct = f64::NAN;
    s.set_inputs(u);
    let r = s.advance(0.1).expect("advance");
    assert!(r.stopped.is_some(), "a NaN input must stop the model");
    assert_eq!(r.steps, 0);
    let r = s.advance(0.1).expect("advance");
    assert!(
        r.stopped.is_none() && r.steps == 0,
        "reported once, then held"
    );
    assert!(s.stopped().is_some());
    assert!(matches!(s.step(), Err(SessionError::Model(_))));
    s.reset().expect("reset");
    s.set_inputs(s.start().inputs);
    assert!(s.stopped().is_none());
    assert!(s.step().is_ok());
}

struct Failing;

impl Sink for Failing {
    fn name(&self) -> &str {
        "failing sink"
    }
    fn on_step(&mut self, d: &StepData<'_>) -> Result<(), SinkError> {
        if d.state.time > 0.05 {
            Err("disk full".into())
        } else {
            Ok(())
        }
    }
}

#[test]
fn a_failing_sink_stops_the_run_with_its_name() {
    let mut s = Session::new(
        Helicopter::uh60a(),
        Scenario::new(None),
        StartCondition::Hover,
    )
    .expect("trim");
    s.attach(Box::new(Failing));
    let e = (0..100)
        .find_map(|_| s.step().err())
        .expect("the sink fails within 100 steps");
    let msg = e.to_string();
    assert!(
        msg.contains("failing sink") && msg.contains("disk full"),
        "{msg}"
    );
}

#[test]
fn start_conditions_parse_and_resolve() {
    for (text, ok) in [
        ("ground", true),
        ("hover", true),
        ("60", true),
        ("151", false),
        ("nan", false),
        ("fast", false),
    ] {
        assert_eq!(text.parse::<StartCondition>().is_ok(), ok, "{text}");
    }
    let heli = Helicopter::uh60a();
    let g =
        Session::new(heli.clone(), Scenario::new(None), StartCondition::Ground).expect("ground");
    assert!(heli.wheel_height(g.state()).abs() < 0.5, "on the wheels");
    assert_eq!(g.start().inputs.collective_pct, 0.0);
    let lvl = Session::new(heli, Scenario::new(None), "60".parse().expect("60")).expect("level");
    let v = lvl.state().velocity_body.x;
    assert!(
        (v - 60.0 * rotorsim::io::units::MPS_PER_KT).abs() < 0.5,
        "{v}"
    );
}

/// Engine failures through the session (the `fly` E key): the cycle none → engine 1 → both →
/// none, recorded in the `engines_failed` column, re-simulated bit for bit (so the failure
/// is part of the replayed run), the rotor speed falls once both are out, and a reset brings
/// the engines back.
#[test]
fn engine_failures_are_recorded_replayed_and_reset() {
    let heli = Helicopter::uh60a();
    let (mut session, buf) = recorded_hover(&heli);
    session.set_inputs(session.start().inputs);
    let steps = |s: &mut Session, n: usize| {
        for _ in 0..n {
            s.step().expect("step");
        }
    };
    steps(&mut session, 256);
    assert_eq!(session.cycle_engine_failure(), "ENGINE 1 FAILED");
    steps(&mut session, 256);
    assert_eq!(session.cycle_engine_failure(), "BOTH ENGINES FAILED");
    steps(&mut session, 512);
    assert_eq!(session.engines_failed(), [true, true]);
    let nr = 100.0 * session.state().rotor.omega / heli.params().main_rotor.omega;
    assert!(nr < 95.0, "NR {nr} % two seconds after both engines failed");
    session.finish().expect("finish");
    let text = String::from_utf8(buf.0.lock().expect("buffer").clone()).expect("utf8");
    let rec = parse(&text, "engines.csv").expect("parse");
    let masks: Vec<[bool; 2]> = [0, 300, 600]
        .iter()
        .map(|&k| rec.rows[k].engines_failed)
        .collect();
    assert_eq!(masks, [[false, false], [true, false], [true, true]]);
    rec.verify(&heli).expect("the failures replay bit for bit");
    session.reset().expect("reset");
    assert_eq!(session.engines_failed(), [false, false]);
    assert_eq!(session.cycle_engine_failure(), "ENGINE 1 FAILED");
    assert_eq!(session.cycle_engine_failure(), "BOTH ENGINES FAILED");
    assert_eq!(session.cycle_engine_failure(), "ENGINES RESTORED");
}

/// Issue 12: a reset while recording (fly's R) used to write times that go backwards, which
/// made the whole file unreadable. The recorder marks the reset; the reader keeps the last
/// attempt (the earlier one stays in the file), says so, and it still replays bit for bit.
#[test]
fn a_reset_while_recording_keeps_the_file_readable() {
    let heli = Helicopter::uh60a();
    let (mut session, buf) = recorded_hover(&heli);
    for _ in 0..100 {
        session.step().expect("step");
    }
    session.reset().expect("reset");
    for _ in 0..40 {
        session.step().expect("step");
    }
    session.finish().expect("finish");
    let text = String::from_utf8(buf.0.lock().expect("buffer").clone()).expect("utf8");
    assert_eq!(text.matches("\n# reset = after row 100\n").count(), 1);
    let rec = parse(&text, "reset.csv").expect("a reset file reads");
    assert_eq!((rec.rows.len(), rec.resets), (40, 1));
    assert!(rec.incomplete().is_none());
    assert!(rec.warnings()[0].contains("reset 1 times"));
    rec.verify(&heli)
        .expect("the last attempt replays bit for bit");
}

/// A sink that fails at its fifth step (a full disk, a closed pipe).
struct FailsAtFive(usize);

impl rotorsim::session::Sink for FailsAtFive {
    fn name(&self) -> &str {
        "fails at five"
    }
    fn on_step(
        &mut self,
        _: &rotorsim::session::StepData<'_>,
    ) -> Result<(), rotorsim::session::SinkError> {
        self.0 += 1;
        if self.0 == 5 {
            return Err("disk full".into());
        }
        Ok(())
    }
}

/// Issue 12 (review): a run stopped by a failing sink must not end its recording "complete".
#[test]
fn a_sink_failure_ends_the_recording_as_stopped() {
    let heli = Helicopter::uh60a();
    let (mut session, buf) = recorded_hover(&heli);
    session.attach(Box::new(FailsAtFive(0)));
    let err = (0..10)
        .find_map(|_| session.step().err())
        .expect("the sink fails");
    assert!(err.to_string().contains("disk full"), "{err}");
    session.finish().expect("finish");
    let text = String::from_utf8(buf.0.lock().expect("buffer").clone()).expect("utf8");
    let rec = parse(&text, "stopped.csv").expect("parse");
    let end = rec.end.clone().expect("end marker");
    assert!(
        end.starts_with("stopped rows=5") && end.contains("disk full"),
        "{end}"
    );
    assert!(rec.incomplete().is_some());
}

/// A writer into a shared buffer that refuses one write: the first that would take it past
/// `limit` bytes (as the recorder's write limit refuses a row), then takes writes again.
#[derive(Clone)]
struct RefusesOnce {
    buf: Shared,
    limit: usize,
    refused: Arc<Mutex<bool>>,
}

impl Write for RefusesOnce {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        let len = self.buf.0.lock().expect("buffer").len();
        let mut refused = self.refused.lock().expect("flag");
        if !*refused && len + b.len() > self.limit {
            *refused = true;
            return Err(std::io::Error::other("no space left on device"));
        }
        self.buf.write(b)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Fails on its `n`-th step.
struct FailsAt(usize, usize);

impl Sink for FailsAt {
    fn name(&self) -> &str {
        "fails at n"
    }
    fn on_step(&mut self, _: &StepData<'_>) -> Result<(), SinkError> {
        self.0 += 1;
        if self.0 == self.1 {
            return Err("the host stopped it".into());
        }
        Ok(())
    }
}

#[test]
fn the_background_recorder_writes_the_synchronous_recorders_bytes() {
    // The remask's phases, a host reset and a stop reason (a failing sink): every item kind
    // the writer thread takes. Both recorders see the same steps; the files must be the same
    // bytes.
    let heli = Helicopter::uh60a();
    let mut session = remask_session(&heli);
    let meta = Meta {
        format_version: rotorsim::record::FORMAT_VERSION,
        dt_s: DEFAULT_DT,
        course: "vertical-remask".into(),
        ..Default::default()
    };
    let (sync_buf, bg_buf) = (Shared::default(), Shared::default());
    session.attach(Box::new(
        Recorder::new(sync_buf.clone(), &meta, &heli).expect("header"),
    ));
    let bg = Recorder::new(bg_buf.clone(), &meta, &heli).expect("header");
    session.attach(Box::new(
        rotorsim::record::BackgroundRecorder::spawn(bg).expect("thread"),
    ));
    let batch = rotorsim::record::BATCH_ROWS;
    // Stops in the third batch after the reset: not a whole number of batches, so the last,
    // partial batch must arrive too.
    session.attach(Box::new(FailsAt(0, 1000 + 2 * batch + 8)));
    // 1,000 steps: through start_hover into the remask phase.
    for _ in 0..1000 {
        session.step().expect("step");
    }
    session.reset().expect("reset");
    let err = (0..3 * batch)
        .find_map(|_| session.step().err())
        .expect("the sink stops the run");
    assert!(err.to_string().contains("the host stopped it"), "{err}");
    session.finish().expect("finish");
    let a = sync_buf.0.lock().expect("buffer").clone();
    let b = bg_buf.0.lock().expect("buffer").clone();
    let text = String::from_utf8(b.clone()).expect("utf8");
    let rec = parse(&text, "bg.csv").expect("parse");
    // The reader keeps the run after the last reset; the end marker counts every row.
    // The recorders come before the failing sink: they wrote its step too.
    assert_eq!(rec.rows.len(), 2 * batch + 8);
    assert_eq!(rec.resets, 1);
    assert!(text.contains(",start_hover,") && text.contains(",remask,"));
    let end = rec.end.clone().expect("end marker");
    assert!(
        end.starts_with("stopped rows=1520") && end.contains("the host stopped it"),
        "{end}"
    );
    assert!(a == b, "the background recorder's file differs");
}

#[test]
fn a_failing_background_writer_stops_the_run_and_ends_its_file_as_the_synchronous_one() {
    // The writer refuses one row in the second batch (a full disc, the write limit): the run
    // stops with the writer's error, the rows before it stay, and the end marker says why,
    // byte for byte as with the synchronous recorder.
    let heli = Helicopter::uh60a();
    let mut files = Vec::new();
    for background in [false, true] {
        let mut session =
            Session::new(heli.clone(), Scenario::new(None), StartCondition::Hover).expect("trim");
        let meta = Meta {
            dt_s: DEFAULT_DT,
            ..Default::default()
        };
        let out = RefusesOnce {
            buf: Shared::default(),
            limit: 500_000,
            refused: Arc::new(Mutex::new(false)),
        };
        let rec = Recorder::new(out.clone(), &meta, &heli).expect("header");
        if background {
            session.attach(Box::new(
                rotorsim::record::BackgroundRecorder::spawn(rec).expect("thread"),
            ));
        } else {
            session.attach(Box::new(rec));
        }
        let err = (0..5000)
            .find_map(|_| session.step().err())
            .expect("the writer's failure reaches the session");
        assert!(err.to_string().contains("no space left on device"), "{err}");
        session.finish().expect("the end marker is written");
        let bytes = out.buf.0.lock().expect("buffer").clone();
        files.push(String::from_utf8(bytes).expect("utf8"));
    }
    let rec = parse(&files[1], "bg.csv").expect("parse");
    let end = rec.end.clone().expect("end marker");
    assert!(
        end.starts_with("stopped rows=") && end.contains("no space"),
        "{end}"
    );
    assert!(rec.rows.len() > 256, "{} rows", rec.rows.len());
    assert!(files[0] == files[1], "the files differ");
}

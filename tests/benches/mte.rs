//! MTE benchmarks: scoring a 60 s recorded run, parsing its CSV, and verifying it bit for
//! bit through a re-simulating session (criterion). Frame rendering throughput is in the `render` bench.

use criterion::Criterion;
use rotorsim::model::Helicopter;
use rotorsim::record::{Meta, Recorder, parse};
use rotorsim::scoring::score;
use rotorsim::session::{DEFAULT_DT, Scenario, ScriptedPilot, Session, StartCondition};
use rotorsim::world::course::Course;
use std::hint::black_box;
use std::io::Write;
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// A writer into a shared buffer, so the recording can be read after the session.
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

fn main() {
    let heli = Helicopter::uh60a();
    let course = Course::builtin("vertical-remask").expect("course");
    let meta = Meta {
        dt_s: DEFAULT_DT,
        course: course.name.clone(),
        ..Default::default()
    };
    let buf = Shared::default();
    let rec = Recorder::new(buf.clone(), &meta, &heli).expect("recorder");
    // The scripted remask flown in the solid airfield, as `rotorsim autopilot` flies it.
    let scenario = Scenario::new(Some(course.clone()));
    let mut session = Session::new(heli.clone(), scenario, StartCondition::Hover).expect("trim");
    let pilot = ScriptedPilot::route(&course, 3.0, &heli, session.start().reference);
    session = session.with_pilot(pilot);
    session.attach(Box::new(rec));
    while session.time() < 60.0 {
        session.step().expect("step");
    }
    session.finish().expect("finish");
    let bytes = buf.0.lock().expect("buffer").clone();
    let text = String::from_utf8(bytes).expect("utf8");
    let recording = parse(&text, "bench.csv").expect("parse");
    let samples = recording.samples();
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4))
        .sample_size(20)
        .configure_from_args();
    c.bench_function("score_60s_run", |b| {
        b.iter(|| score(black_box(&course), black_box(&samples)).expect("score"))
    });
    c.bench_function("parse_60s_recording", |b| {
        b.iter(|| parse(black_box(&text), "bench.csv").expect("parse"))
    });
    // The replay check: re-simulate through a session and compare every state bit for bit.
    c.bench_function("verify_60s_run", |b| {
        b.iter(|| black_box(&recording).verify(&heli).expect("verifies"))
    });
    c.final_summary();
}

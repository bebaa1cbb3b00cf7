//! MTE benchmarks: scoring a 60 s recorded run, parsing its CSV, and re-simulating it for the
//! bit-for-bit replay check (criterion). Frame rendering throughput is in the `render` bench.

use criterion::Criterion;
use rotorsim::autopilot::{Autopilot, AutopilotGains};
use rotorsim::course::Course;
use rotorsim::dynamics::{Environment, Helicopter};
use rotorsim::guidance::{RoutePilot, start_hover};
use rotorsim::record::{Meta, Recorder, parse};
use rotorsim::scoring::score;
use std::hint::black_box;
use std::time::Duration;

const DT: f64 = 1.0 / 256.0;

fn main() {
    let heli = Helicopter::uh60a();
    let env = Environment::default();
    let course = Course::builtin("vertical-remask").expect("course");
    let t = start_hover(&heli, &course, &env).expect("trim");
    let meta = Meta {
        dt_s: DT,
        course: course.name.clone(),
        ..Default::default()
    };
    let mut rec = Recorder::new(Vec::new(), &meta, &heli).expect("recorder");
    let mut pilot = RoutePilot::new(&course, 3.0, heli.params().gear.cg_above_wheels);
    let mut ap = Autopilot::new(AutopilotGains::uh60a(), t.inputs);
    let mut s = t.state;
    while s.time < 60.0 {
        let u = ap.update(&s, &pilot.targets(&s), &t.inputs, DT);
        let out = heli.step(&s, &u, &env, DT).expect("step");
        rec.write(&s, &u, &out.at_start, &env, pilot.phase(s.time), "")
            .expect("row");
        s = out.state;
    }
    let text = String::from_utf8(rec.finish().expect("finish")).expect("utf8");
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
    c.bench_function("resimulate_60s_run", |b| {
        b.iter(|| {
            let mut s = recording.rows[0].state;
            for r in &recording.rows[..recording.rows.len() - 1] {
                s = heli.step(&s, &r.inputs, &env, DT).expect("step").state;
            }
            s
        })
    });
    c.final_summary();
}

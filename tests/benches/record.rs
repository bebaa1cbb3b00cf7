//! Recorder benchmark: one row of the recording (97 values, shortest round-trip digits) into a
//! discarding writer and into a buffered file, and the physics thread's share when the recorder
//! runs on its own thread; from a hover trim and from a 100 kt trim (criterion).
//! Run with `cargo bench --bench record`; rows per second = 1 / the median.

use criterion::{Criterion, Throughput};
use rotorsim::io::units::MPS_PER_KT;
use rotorsim::model::{Environment, Helicopter, TrimRequest, trim};
use rotorsim::record::{Meta, Recorder};
use rotorsim::session::{DEFAULT_DT, Events};
use std::hint::black_box;
use std::time::Duration;

/// One row of the trim `t` (evaluated: `eval`), as a manoeuvre step.
fn write_row<W: std::io::Write>(
    rec: &mut Recorder<W>,
    t: &rotorsim::model::TrimPoint,
    eval: &rotorsim::model::Evaluation,
    env: &Environment<'_>,
) {
    rec.write(
        black_box(&t.state),
        &t.inputs,
        eval,
        env,
        "manoeuvre",
        &Events::NONE,
    )
    .expect("write")
}

fn main() {
    let heli = Helicopter::uh60a();
    let env = Environment::default();
    let meta = Meta {
        dt_s: DEFAULT_DT,
        ..Default::default()
    };
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .configure_from_args();
    let mut g = c.benchmark_group("record");
    g.throughput(Throughput::Elements(1));
    for kt in [0.0, 100.0] {
        let t = trim(&heli, &TrimRequest::level(kt * MPS_PER_KT), &env).expect("trim");
        let eval = heli.evaluate(&t.state, &t.inputs, &env);
        let mut rec = Recorder::new(std::io::sink(), &meta, &heli).expect("recorder");
        let mut rows = 0u64;
        g.bench_function(format!("row_{kt}kt_discarded"), |b| {
            b.iter(|| {
                rows += 1;
                // A new recorder now and then: one recording stops at the write limit.
                if rows.is_multiple_of(500_000) {
                    rec = Recorder::new(std::io::sink(), &meta, &heli).expect("recorder");
                }
                write_row(&mut rec, &t, &eval, &env)
            })
        });
    }
    // Into a real file (page cache), as `simulate --out` writes it.
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("rotorsim-bench-record-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("bench.csv");
    let t = trim(&heli, &TrimRequest::level(0.0), &env).expect("trim");
    let eval = heli.evaluate(&t.state, &t.inputs, &env);
    let file = std::fs::File::create(&path).expect("file");
    let mut rec =
        Recorder::new(rotorsim::record::file_writer(file), &meta, &heli).expect("recorder");
    let mut rows = 0u64;
    g.bench_function("row_0kt_file", |b| {
        b.iter(|| {
            rows += 1;
            // A new file now and then: the page cache does not grow without bound.
            if rows.is_multiple_of(200_000) {
                let f = std::fs::File::create(&path).expect("file");
                rec = Recorder::new(rotorsim::record::file_writer(f), &meta, &heli)
                    .expect("recorder");
            }
            write_row(&mut rec, &t, &eval, &env)
        })
    });
    // The physics thread's share with the recorder on its own thread (`simulate --out`,
    // `autopilot`, `fly --record`): copy the numbers into the batch; formatting and writing
    // happen on the writer thread (into a discarding writer here).
    let bg = Recorder::new(std::io::sink(), &meta, &heli).expect("recorder");
    let mut bg = rotorsim::record::BackgroundRecorder::spawn(bg).expect("thread");
    let events = Events::NONE;
    let step = rotorsim::session::StepData {
        model: &heli,
        state: &t.state,
        inputs: &t.inputs,
        env: &env,
        eval: &eval,
        phase: "manoeuvre",
        events: &events,
        next: &t.state,
        dt: DEFAULT_DT,
    };
    let mut rows = 0u64;
    g.bench_function("row_0kt_background_physics_thread", |b| {
        b.iter(|| {
            rows += 1;
            if rows.is_multiple_of(500_000) {
                use rotorsim::session::Sink;
                bg.finish().expect("finish");
                let r = Recorder::new(std::io::sink(), &meta, &heli).expect("recorder");
                bg = rotorsim::record::BackgroundRecorder::spawn(r).expect("thread");
            }
            rotorsim::session::Sink::on_step(&mut bg, black_box(&step)).expect("row")
        })
    });
    g.finish();
    drop(rec);
    let _ = std::fs::remove_dir_all(&dir);
    c.final_summary();
}

//! Dynamics benchmarks: one RK4 step (flat ground, returned or into a kept output; in the airfield; on the wheels), one trim, a 300 s batch simulation (criterion).
//! Run with `cargo bench --bench step`; README quotes the medians.

use criterion::Criterion;
use rotorsim::io::units::MPS_PER_KT;
use rotorsim::model::{Environment, Helicopter, TrimRequest, trim};
use rotorsim::pilot::autopilot::{Autopilot, AutopilotGains, Targets};
use rotorsim::session::{Scenario, Session, StartCondition};
use std::hint::black_box;
use std::time::Duration;

const DT: f64 = rotorsim::session::DEFAULT_DT;

fn benches(c: &mut Criterion) {
    let heli = Helicopter::uh60a();
    let env = Environment::default();
    // The default (flight) model, every option on (flap, inflow, servo and rotor-speed
    // states), against the thesis preset, same run.
    let thesis = Helicopter::new(
        rotorsim::model::HelicopterParams::uh60a()
            .with_preset(rotorsim::model::ModelPreset::Thesis),
    );
    // Every option on (issue 10's "≤ 3 µs"): uh60a-ballin.toml's hub drag, stabilator wash
    // table, drag rise and downwash correction terms, GenHel's dynamic twist (keys as
    // tests/sim/common.rs writes them) and the UH-60A SAS engaged.
    let twisted = rotorsim::model::UH60A_BALLIN_TOML.replacen(
        "[main_rotor]\n",
        "[main_rotor]\ndynamic_twist_speed_kt = [100.0, 150.0]\n\
         dynamic_twist_gain_deg_per_lbf = [-0.0003, -0.00052]\n\
         dynamic_twist_root_fraction = 0.28\n",
        1,
    );
    let mut p = rotorsim::model::HelicopterParams::from_toml_str(&twisted, "every option")
        .expect("bundled file");
    assert!(p.main_rotor.dynamic_twist.is_some());
    p.sas.as_mut().expect("[sas]").enabled = true;
    let every = Helicopter::new(p);
    for (name, h) in [("", &heli), ("_thesis", &thesis), ("_every_option", &every)] {
        for kt in [0.0, 100.0] {
            let t = trim(h, &TrimRequest::level(kt * MPS_PER_KT), &env).expect("trim");
            c.bench_function(&format!("rk4_step_{kt}kt{name}"), |b| {
                b.iter(|| {
                    h.step(black_box(&t.state), black_box(&t.inputs), &env, DT)
                        .expect("step")
                })
            });
        }
    }
    // `step_into`, as `Session` steps: the same hover step written into a kept output
    // instead of returned (the difference to rk4_step_0kt is the 2.4 kB move).
    let t = trim(&heli, &TrimRequest::level(0.0), &env).expect("trim");
    let mut kept = heli.step(&t.state, &t.inputs, &env, DT).expect("step");
    c.bench_function("rk4_step_into_0kt", |b| {
        b.iter(|| {
            heli.step_into(
                black_box(&t.state),
                black_box(&t.inputs),
                &env,
                DT,
                &mut kept,
            )
            .expect("step");
            black_box(&kept);
        })
    });
    // The same steps in the solid airfield of a course (160 reference shapes + the markers),
    // and on the ground (wheels in contact), as `fly` and `autopilot` run them.
    let course = rotorsim::world::course::Course::builtin("vertical-remask").expect("course");
    let world = rotorsim::world::airfield::contact_world(Some(&course));
    let env_world = Environment {
        ground: &world,
        ..Environment::default()
    };
    let t = trim(&heli, &TrimRequest::level(0.0), &env).expect("trim");
    c.bench_function("rk4_step_0kt_airfield", |b| {
        b.iter(|| {
            heli.step(black_box(&t.state), black_box(&t.inputs), &env_world, DT)
                .expect("step")
        })
    });
    let mut ground = heli.on_ground([0.0, 0.0], 0.0, 0.0, &t.inputs);
    for _ in 0..512 {
        ground = heli
            .step(&ground, &t.inputs, &env_world, DT)
            .expect("step")
            .state;
    }
    c.bench_function("rk4_step_on_the_wheels_airfield", |b| {
        b.iter(|| {
            heli.step(black_box(&ground), black_box(&t.inputs), &env_world, DT)
                .expect("step")
        })
    });
    c.bench_function("trim_hover_from_default_guess", |b| {
        b.iter(|| trim(&heli, black_box(&TrimRequest::level(0.0)), &env).expect("trim"))
    });
    let t = trim(&heli, &TrimRequest::level(0.0), &env).expect("trim");
    let (_, _, yaw) = t.state.euler();
    let targets = Targets {
        forward_speed: Some(0.0),
        lateral_speed: Some(0.0),
        heading: Some(yaw),
        height: Some(t.state.altitude()),
        ..Default::default()
    };
    // The same hover trim (300 m up, in the airfield's contact world) stepped through the
    // executive (pilot, sinks, events, live detector), back to the trim before each step: the
    // session's own cost is the difference to rk4_step_0kt_airfield.
    let trimmed = StartCondition::Trim(TrimRequest::level(0.0));
    let mut session = Session::new(heli.clone(), Scenario::new(None), trimmed).expect("trim");
    c.bench_function("session_step_0kt_airfield", |b| {
        b.iter(|| {
            session.reset().expect("reset");
            black_box(session.step().expect("step"))
        })
    });
    let mut g = c.benchmark_group("simulate");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    g.bench_function("hover_hold_300s", |b| {
        b.iter(|| {
            let mut ap = Autopilot::new(AutopilotGains::uh60a(), t.inputs);
            let mut s = t.state;
            for _ in 0..(300.0 / DT) as usize {
                let u = ap.update(&s, &targets, &t.inputs, DT);
                s = heli.step(&s, &u, &env, DT).expect("step").state;
            }
            s
        })
    });
    // `rotorsim simulate --autopilot hover --duration 300` through the executive, without and
    // with the recording file (the recorder on its own thread, into target/tmp): the ratio of
    // the medians is what recording costs.
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("rotorsim-bench-step-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch");
    for recorded in [false, true] {
        let name = if recorded {
            "session_hover_hold_300s_recorded"
        } else {
            "session_hover_hold_300s"
        };
        g.bench_function(name, |b| {
            b.iter(|| {
                let start = StartCondition::Trim(TrimRequest::level(0.0));
                let mut s = Session::new(heli.clone(), Scenario::new(None), start).expect("trim");
                let reference = s.start().reference;
                s = s.with_pilot(rotorsim::session::ScriptedPilot::hold(targets, reference));
                let file = recorded.then(|| {
                    let path = dir.join("hover.csv");
                    let meta = rotorsim::record::Meta::default();
                    rotorsim::record::RecordingFile::attach(&path, true, meta, &mut s)
                        .expect("recording")
                });
                for _ in 0..(300.0 / DT) as usize {
                    s.step().expect("step");
                }
                s.finish().expect("finish");
                if let Some(f) = file {
                    f.commit().expect("commit");
                }
            })
        });
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

fn main() {
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .configure_from_args();
    benches(&mut c);
    c.final_summary();
}

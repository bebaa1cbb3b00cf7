//! Motion-output benchmarks (criterion): per physics step, the pilot-station cue, the
//! classical washout and one RSMO packet (encoded), the same with an FGNetFDM packet, the
//! queue to the sender thread (the physics thread's only other cost), and the UDP send the
//! sender thread makes (a system call, to a loopback socket nobody reads).
//! Run with `cargo bench --bench motion`; README quotes the medians.

use std::hint::black_box;
use std::time::Duration;

use criterion::Criterion;
use rotorsim::model::{Environment, Helicopter, TrimRequest, trim};
use rotorsim::motion::cues::pilot_cue;
use rotorsim::motion::packet::{FdmData, fgnetfdm, rsmo};
use rotorsim::motion::platform::Platform;
use rotorsim::motion::washout::ClassicalWashout;

const DT: f64 = rotorsim::session::DEFAULT_DT;

fn benches(c: &mut Criterion) {
    let heli = Helicopter::uh60a();
    let env = Environment::default();
    let t = trim(&heli, &TrimRequest::level(30.0), &env).expect("trim");
    let eval = heli.evaluate(&t.state, &t.inputs, &env);
    let platform = Platform::by_name_or_file("hexapod").expect("bundled");
    let mut w = ClassicalWashout::new(&platform.file.washout, DT);
    let mut seq = 0u32;
    c.bench_function("cue_washout_rsmo_per_step", |b| {
        b.iter(|| {
            let cue = pilot_cue(&heli, black_box(&t.state), black_box(&eval));
            let cmd = w.step(&cue);
            seq = seq.wrapping_add(1);
            black_box(rsmo(seq, 0, &cue, Some(&cmd)))
        })
    });
    let fdm = FdmData::default();
    c.bench_function("cue_fgnetfdm_per_step", |b| {
        b.iter(|| {
            let cue = pilot_cue(&heli, black_box(&t.state), black_box(&eval));
            black_box(fgnetfdm(&cue, black_box(&fdm)))
        })
    });
    // What the physics thread pays per packet: a bounded-channel send (a thread drains it).
    let (tx, rx) = std::sync::mpsc::sync_channel::<[u8; 96]>(4096);
    let drain = std::thread::spawn(move || rx.into_iter().count());
    c.bench_function("queue_96_bytes", |b| {
        b.iter(|| black_box(tx.send(black_box([0u8; 96])).is_ok()))
    });
    drop(tx);
    black_box(drain.join().expect("drain"));
    // What the sender thread pays: the system call.
    let sink = std::net::UdpSocket::bind("127.0.0.1:0").expect("bind");
    let sock = std::net::UdpSocket::bind("127.0.0.1:0").expect("bind");
    sock.connect(sink.local_addr().expect("addr"))
        .expect("connect");
    sock.set_nonblocking(true).expect("nonblocking");
    let packet = [0u8; 96];
    c.bench_function("udp_send_96_bytes", |b| {
        b.iter(|| black_box(sock.send(black_box(&packet)).is_ok()))
    });
}

fn main() {
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .configure_from_args();
    benches(&mut c);
    c.final_summary();
}

//! Motion cueing and live outputs (issue 11). References: the cue kinematics (f = a − g at the
//! pilot station), the classical washout's own filters (Reid & Nahon 1985: a sustained input
//! washes out; the tilt settles at asin(f/g) within its rate limit; a first-order high-pass
//! decays as e^(−ωb t)), the hexapod's geometry by hand, and the wire layouts of
//! `shared/reference/motion.md` decoded here independently of the encoders. Tolerances: the
//! filters are discretised with Tustin at 1/256 s, so a decay matches e^(−ωb t) to 0.5 %;
//! trims leave residual accelerations below 1e-3 m/s².

use std::net::UdpSocket;
use std::time::Duration;

use nalgebra::Vector3;
use rotorsim::io::units::MPS_PER_KT;
use rotorsim::model::{G0, TrimRequest};
use rotorsim::motion::cues::{Cue, cue_at, pilot_cue};
use rotorsim::motion::platform::{Platform, WashoutParams};
use rotorsim::motion::washout::ClassicalWashout;
use rotorsim::session::{Scenario, Session, StartCondition};

use crate::common::{Scratch, rotorsim};

const DT: f64 = 1.0 / 256.0;

fn unit_washout() -> WashoutParams {
    let mut p = Platform::by_name_or_file("hexapod")
        .expect("bundled")
        .file
        .washout;
    p.specific_force_scale = [1.0; 3];
    p.angular_rate_scale = [1.0; 3];
    p
}

fn still(t: f64) -> Cue {
    Cue {
        time: t,
        specific_force: Vector3::new(0.0, 0.0, -G0),
        ..Default::default()
    }
}

#[test]
fn zero_input_gives_zero_command() {
    let mut w = ClassicalWashout::new(&unit_washout(), DT);
    for k in 0..2560 {
        let c = w.step(&still(k as f64 * DT));
        assert_eq!(c.pose, [0.0; 6], "step {k}");
        assert_eq!(c.delivered_specific_force, Vector3::new(0.0, 0.0, -G0));
    }
}

#[test]
fn a_sustained_surge_washes_out_and_is_held_by_tilt_within_its_rate_limit() {
    let p = unit_washout();
    let mut w = ClassicalWashout::new(&p, DT);
    let rate_limit = p.tilt_rate_limit_deg_s.to_radians();
    let mut last_tilt = 0.0;
    let mut worst_rate: f64 = 0.0;
    let mut c = w.step(&still(0.0));
    for k in 1..(120 * 256) {
        let mut cue = still(k as f64 * DT);
        cue.specific_force.x = 1.0;
        c = w.step(&cue);
        worst_rate = worst_rate.max((c.tilt[1] - last_tilt).abs() / DT);
        last_tilt = c.tilt[1];
    }
    assert!(
        worst_rate <= rate_limit * (1.0 + 1e-9),
        "{worst_rate} rad/s"
    );
    let expected = (1.0 / G0).asin();
    assert!(
        (c.tilt[1] - expected).abs() < 1e-4,
        "tilt {} vs {expected}",
        c.tilt[1]
    );
    assert!((c.pose[4] - expected).abs() < 1e-3, "pitch {}", c.pose[4]);
    // Back to neutral in translation: the third-order high-pass leaves no steady position.
    assert!(
        c.pose[0].abs() < 1e-3 && c.velocity[0].abs() < 1e-4,
        "{:?}",
        c.pose
    );
    // And the pilot feels the surge through gravity: f_x ≈ 1 m/s².
    assert!((c.delivered_specific_force.x - 1.0).abs() < 0.01);
}

#[test]
fn a_yaw_rate_step_washes_out_with_the_filter_time_constant() {
    let p = unit_washout();
    let wb = p.rotational_wb_rad_s[2];
    let mut w = ClassicalWashout::new(&p, DT);
    let r0 = 0.1;
    let n = (1.0 / wb / DT).round() as usize;
    let mut c = w.step(&still(0.0));
    for k in 1..=n {
        let mut cue = still(k as f64 * DT);
        cue.angular_rate.z = r0;
        c = w.step(&cue);
    }
    let expected = r0 * (-1.0f64).exp();
    let got = c.velocity[5];
    assert!((got - expected).abs() < 0.005 * r0, "{got} vs {expected}");
}

#[test]
fn hexapod_legs_match_hand_computed_lengths() {
    let hex = Platform::by_name_or_file("hexapod").expect("bundled");
    let h = hex.file.hexapod.clone().expect("geometry");
    // Leg 2 (pair 0, side +): base joint at +sep_b/2, platform joint at 60° − sep_p/2.
    let a = (0.5 * h.base_joint_separation_deg).to_radians();
    let leg = |beta: f64, height: f64| {
        let dx = h.platform_radius_m * beta.cos() - h.base_radius_m * a.cos();
        let dy = h.platform_radius_m * beta.sin() - h.base_radius_m * a.sin();
        (dx * dx + dy * dy + height * height).sqrt()
    };
    let beta = (60.0 - 0.5 * h.platform_joint_separation_deg).to_radians();
    let neutral = leg(beta, h.neutral_height_m);
    let l = hex.leg_lengths(&[0.0; 6]);
    assert!(
        l.iter().all(|x| (x - neutral).abs() < 1e-12),
        "{l:?} vs {neutral}"
    );
    // Heave 0.1 m up (z down): every leg longer, the same.
    let l = hex.leg_lengths(&[0.0, 0.0, -0.1, 0.0, 0.0, 0.0]);
    let up = leg(beta, h.neutral_height_m + 0.1);
    assert!(l.iter().all(|x| (x - up).abs() < 1e-12), "{l:?} vs {up}");
    // Yaw 10°: the platform joint turns on its circle; legs alternate long and short.
    let psi = 10f64.to_radians();
    let l = hex.leg_lengths(&[0.0, 0.0, 0.0, 0.0, 0.0, psi]);
    assert!((l[1] - leg(beta + psi, h.neutral_height_m)).abs() < 1e-12);
    let mirrored = leg(beta - psi, h.neutral_height_m);
    assert!((l[0] - mirrored).abs() < 1e-12, "{} vs {mirrored}", l[0]);
}

#[test]
fn the_hover_cue_is_one_g_up_and_a_30_degree_turn_is_1_155_g() {
    let s = Session::new(
        rotorsim::model::Helicopter::uh60a(),
        Scenario::new(None),
        StartCondition::Level { airspeed_kt: 0.0 },
    )
    .expect("hover");
    let o = s.outputs();
    let f = cue_at(Vector3::zeros(), o.state, &o.eval).specific_force;
    // (0, 0, −g) in the local-level frame; in body axes it leans by the hover attitude (the
    // UH-60A hovers about 5.7° nose up): f_body = Rᵀ (0, 0, −g).
    let level = o.state.world_from_body * f;
    assert!(
        (level - Vector3::new(0.0, 0.0, -G0)).norm() < 1e-3,
        "{level}"
    );
    let at_pilot = pilot_cue(o.model, o.state, &o.eval).specific_force;
    assert!(
        (at_pilot - f).norm() < 1e-3,
        "no rotation: the station feels the CG's {at_pilot}"
    );

    let v = 80.0 * MPS_PER_KT;
    let mut req = TrimRequest::level(v);
    req.turn_rate = G0 * 30f64.to_radians().tan() / v;
    req.altitude = 300.0;
    let s = Session::new(
        rotorsim::model::Helicopter::uh60a(),
        Scenario::new(None),
        StartCondition::Trim(req),
    )
    .expect("turn");
    let o = s.outputs();
    let f = cue_at(Vector3::zeros(), o.state, &o.eval).specific_force;
    let n = G0 / 30f64.to_radians().cos();
    // Kinematics of a level turn: |f| = g / cos 30°, vertical part g, horizontal g tan 30°;
    // in body axes it lies along −z to within the trim's pitch and zero-sideslip lean.
    assert!((f.norm() - n).abs() < 1e-3 * n, "|f| {} vs {n}", f.norm());
    let level = o.state.world_from_body * f;
    assert!((level.z + G0).abs() < 1e-3, "{level}");
    let horizontal = level.x.hypot(level.y);
    assert!(
        (horizontal - G0 * 30f64.to_radians().tan()).abs() < 5e-3 * G0,
        "{level}"
    );
    assert!(-f.z / n > 0.99, "{f}");
}

/// A loopback receiver collecting datagrams until 2 s of silence.
fn receiver() -> (u16, std::thread::JoinHandle<Vec<Vec<u8>>>) {
    let sock = UdpSocket::bind("127.0.0.1:0").expect("bind");
    sock.set_read_timeout(Some(Duration::from_secs(2)))
        .expect("timeout");
    let port = sock.local_addr().expect("addr").port();
    let h = std::thread::spawn(move || {
        let mut got = Vec::new();
        let mut buf = [0u8; 2048];
        while let Ok(n) = sock.recv(&mut buf) {
            got.push(buf[..n].to_vec());
        }
        got
    });
    (port, h)
}

fn f32_le(b: &[u8], at: usize) -> f32 {
    f32::from_le_bytes(b[at..at + 4].try_into().expect("4 bytes"))
}

/// Paced to the wall clock (`--realtime`), as a motion host gets it: 60 s. (Unpaced, a batch
/// run sends 25,000 packets/s, which can overflow a loopback receiver's default 208 kB buffer
/// on a loaded machine: UDP drops them there, after the sender.)
#[test]
fn every_rsmo_packet_of_a_60_s_autopilot_run_arrives_in_order() {
    let d = Scratch::new("motion-rsmo");
    let (port, rx) = receiver();
    let run = d.join("run.csv");
    let url = format!("udp://127.0.0.1:{port}?platform=hexapod");
    let (ok, _, err) = rotorsim(&[
        "autopilot",
        "--max-duration-s",
        "60",
        "--realtime",
        "--motion-out",
        &url,
        "--out",
        run.to_str().expect("utf8"),
    ]);
    assert!(ok, "{err}");
    let packets = rx.join().expect("receiver");
    let rows = rotorsim::record::Recording::read(&run).expect("run").rows;
    assert_eq!(packets.len(), rows.len(), "{err}");
    assert!(
        err.contains(&format!("{} packets sent, 0 dropped", rows.len())),
        "{err}"
    );
    for (k, (p, row)) in packets.iter().zip(&rows).enumerate() {
        assert_eq!(p.len(), 96);
        assert_eq!(&p[0..4], b"RSMO");
        assert_eq!(u16::from_le_bytes([p[4], p[5]]), 1);
        let flags = u16::from_le_bytes([p[6], p[7]]);
        assert_eq!(flags & 8, 8, "washout active");
        assert_eq!(
            u32::from_le_bytes(p[8..12].try_into().expect("4")),
            k as u32
        );
        assert_eq!(u32::from_le_bytes(p[12..16].try_into().expect("4")), 0);
        let t = f64::from_le_bytes(p[16..24].try_into().expect("8"));
        assert_eq!(t, row.state.time);
        // Body rates and Euler angles as f32 of the recorded state.
        assert_eq!(f32_le(p, 36), row.state.angular_velocity_body.x as f32);
        let (roll, pitch, yaw) = row.state.euler();
        assert_eq!(
            [f32_le(p, 60), f32_le(p, 64), f32_le(p, 68)],
            [roll as f32, pitch as f32, yaw as f32]
        );
    }
    // The trimmed hover start: one g at the pilot.
    let first = &packets[0];
    let f = [f32_le(first, 24), f32_le(first, 28), f32_le(first, 32)];
    let g = f.iter().map(|x| x * x).sum::<f32>().sqrt();
    assert!((g - G0 as f32).abs() < 0.01 && f[2] < -9.0, "{f:?}");
    // Translation at neutral; roll and pitch already render the hover attitude's steady
    // specific force through tilt (the washout starts primed), yaw at neutral.
    assert!(
        [72, 76, 80, 92]
            .iter()
            .all(|&at| f32_le(first, at).abs() < 1e-6)
    );
    let pitch = (0.5 * f[0] / G0 as f32).asin();
    assert!(
        (f32_le(first, 88) - pitch).abs() < 1e-4,
        "{} vs {pitch}",
        f32_le(first, 88)
    );
}

#[test]
fn flightgear_packets_decode_with_the_documented_layout() {
    let d = Scratch::new("motion-fgfs");
    let (port, rx) = receiver();
    let url = format!("udp://127.0.0.1:{port}?hz=60");
    let (ok, _, err) = rotorsim(&[
        "simulate",
        "--duration",
        "1",
        "--fgfs-out",
        &url,
        "--out",
        d.join("run.csv").to_str().expect("utf8"),
    ]);
    assert!(ok, "{err}");
    let packets = rx.join().expect("receiver");
    assert_eq!(packets.len(), 60, "60 Hz for 1 s");
    let p = &packets[0];
    assert_eq!(p.len(), 408);
    let u32_be = |at: usize| u32::from_be_bytes(p[at..at + 4].try_into().expect("4"));
    let f64_be = |at: usize| f64::from_be_bytes(p[at..at + 8].try_into().expect("8"));
    let f32_be = |at: usize| f32::from_be_bytes(p[at..at + 4].try_into().expect("4"));
    assert_eq!(u32_be(0), 24, "FG_NET_FDM_VERSION");
    // KSFO by default; 300 m above its 4 m elevation.
    assert!((f64_be(8).to_degrees() + 122.3571).abs() < 1e-4);
    assert!((f64_be(16).to_degrees() - 37.6135).abs() < 1e-4);
    assert!((f64_be(24) - 304.0).abs() < 0.5, "{}", f64_be(24));
    let a = [f32_be(100), f32_be(104), f32_be(108)];
    let g = a.iter().map(|x| x * x).sum::<f32>().sqrt();
    assert!(
        (g - 32.174).abs() < 0.05 && a[2] < -31.0,
        "pilot accelerations {a:?} ft/s²"
    );
    assert_eq!(u32_be(120), 2, "num_engines");
    assert_eq!([u32_be(124), u32_be(128)], [2, 2], "engines running");
    assert!(
        (f32_be(140) - 257.9).abs() < 1.0,
        "rotor rpm {}",
        f32_be(140)
    );
    assert_eq!(u32_be(304), 3, "num_wheels");
    assert_eq!(
        [u32_be(308), u32_be(312), u32_be(316)],
        [0, 0, 0],
        "airborne"
    );
}

#[test]
fn a_peer_that_is_not_listening_changes_nothing() {
    let d = Scratch::new("motion-deaf");
    let free = UdpSocket::bind("127.0.0.1:0")
        .expect("bind")
        .local_addr()
        .expect("addr")
        .port();
    let plain = d.join("plain.csv");
    let streamed = d.join("streamed.csv");
    let base = ["simulate", "--duration", "2", "--input", "doublet", "--out"];
    let (ok, _, err) = rotorsim(&[&base[..], &[plain.to_str().expect("utf8")]].concat());
    assert!(ok, "{err}");
    let url = format!("udp://127.0.0.1:{free}?platform=cms");
    let args = [
        &base[..],
        &[streamed.to_str().expect("utf8"), "--motion-out", &url],
    ]
    .concat();
    let (ok, _, err) = rotorsim(&args);
    assert!(ok, "{err}");
    // The stream ran (its report is printed) and refused packets changed nothing below.
    assert!(err.contains(&format!("motion-out {url}: ")), "{err}");
    assert_eq!(
        std::fs::read(&plain).expect("plain"),
        std::fs::read(&streamed).expect("streamed")
    );
}

#[test]
fn bad_urls_and_platform_files_are_clear_errors() {
    let d = Scratch::new("motion-bad-url");
    for (url, says) in [
        ("tcp://127.0.0.1:5500", "only udp://"),
        ("udp://127.0.0.1", "no :PORT"),
        ("udp://127.0.0.1:0", "port"),
        ("udp://127.0.0.1:5500?hz=0", "hz"),
        ("udp://127.0.0.1:5500?rate=5", "unknown parameter"),
        ("udp://127.0.0.1:5500?platform=stewart", "unknown platform"),
    ] {
        let out = d.join("x.csv");
        let out = out.to_str().expect("utf8");
        let (ok, _, err) = rotorsim(&[
            "simulate",
            "--duration",
            "0.1",
            "--out",
            out,
            "--motion-out",
            url,
        ]);
        assert!(!ok && err.contains(says), "{url}: {err}");
        // Refused before the recording was reserved: nothing left behind.
        assert_eq!(std::fs::read_dir(&d).expect("dir").count(), 0, "{url}");
    }
    let text = include_str!("../../assets/motion/hexapod.toml");
    let bad = text.replace("tilt_zeta = 1.0", "tilt_zeta = -1.0");
    let e = Platform::from_toml_str(&bad, "mine.toml").expect_err("negative");
    assert!(
        e.to_string().contains("mine.toml") && e.to_string().contains("washout.tilt_zeta"),
        "{e}"
    );
    let bad = text.replace("[perception]", "[perception]\ncolour = 1");
    let e = Platform::from_toml_str(&bad, "mine.toml").expect_err("unknown key");
    assert!(e.to_string().contains("colour"), "{e}");
}

#[test]
fn the_bundled_remask_stays_within_the_hexapod_and_cms_limits() {
    let d = Scratch::new("motion-cue");
    let run = d.join("remask.csv");
    let (ok, _, err) = rotorsim(&["autopilot", "--out", run.to_str().expect("utf8")]);
    assert!(ok, "{err}");
    for platform in ["hexapod", "cms"] {
        let out = d.join(platform);
        let (ok, json, err) = rotorsim(&[
            "cue",
            run.to_str().expect("utf8"),
            "--platform",
            platform,
            "--out",
            out.to_str().expect("utf8"),
            "--format",
            "json",
        ]);
        assert!(ok, "{err}");
        let v: serde_json::Value = serde_json::from_str(&json).expect("json");
        assert_eq!(v["within_limits"], true, "{platform}: {json}");
        assert_eq!(v["axes"].as_array().expect("axes").len(), 6);
        for f in [
            "cues.csv",
            "cue_force.png",
            "cue_rate.png",
            "workspace.png",
            "summary.json",
        ] {
            assert!(out.join(f).exists(), "{platform}: {f}");
        }
        // One bar per actuator and axis (blue inside its limit: within_limits is true).
        let img = image::open(out.join("workspace.png"))
            .expect("png")
            .to_rgb8();
        let blue = img.pixels().filter(|p| p.0 == [31, 90, 180]).count();
        let red = img.pixels().filter(|p| p.0 == [200, 40, 40]).count();
        assert!(
            blue > 2_000 && red == 0,
            "{platform}: bars {blue} blue, {red} red px"
        );
        let csv = std::fs::read_to_string(out.join("cues.csv")).expect("csv");
        let cols = csv.lines().next().expect("header").split(',').count();
        assert_eq!(cols, if platform == "hexapod" { 25 } else { 19 });
    }
}

#[test]
fn a_reset_is_flagged_in_the_next_rsmo_packet() {
    let (port, rx) = receiver();
    let mut s = Session::new(
        rotorsim::model::Helicopter::uh60a(),
        Scenario::new(None),
        StartCondition::Hover,
    )
    .expect("hover");
    let stream =
        rotorsim::motion::stream::UdpStream::motion(&format!("udp://:{port}"), DT).expect("stream");
    let handle = stream.handle();
    s.attach(Box::new(stream));
    for _ in 0..10 {
        s.step().expect("step");
    }
    s.reset().expect("reset");
    for _ in 0..10 {
        s.step().expect("step");
    }
    s.finish().expect("finish");
    let packets = rx.join().expect("receiver");
    assert_eq!(packets.len(), 20, "{}", handle.summary());
    let flags: Vec<u16> = packets
        .iter()
        .map(|p| u16::from_le_bytes([p[6], p[7]]) & 4)
        .collect();
    let mut expected = vec![0; 20];
    expected[10] = 4;
    assert_eq!(
        flags, expected,
        "bit 2 on the first packet after the reset only"
    );
}

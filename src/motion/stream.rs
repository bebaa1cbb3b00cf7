//! Live outputs as session sinks: RSMO motion packets and FlightGear FGNetFDM over UDP, and a
//! wall-clock pacer for batch runs.
//!
//! Sending never blocks or slows the physics: the step only queues the encoded packet (a
//! bounded channel, about 0.1 µs); a sender thread owns the non-blocking, connected socket and
//! makes the system call (about 3.6 µs on loopback). A packet the queue or the network refuses
//! (no listener, a full buffer) counts as dropped and the first failure is kept for the
//! report; no network error ever stops a run. `finish` drains the queue.

use std::net::{SocketAddr, ToSocketAddrs, UdpSocket};
use std::sync::{Arc, Mutex};

use super::cues::{Cue, pilot_cue};
use super::packet::{self, FdmData, GeodeticOrigin};
use super::platform::{Platform, PlatformError};
use super::washout::ClassicalWashout;
use crate::session::{Session, Sink, SinkError, StepData};

/// A stream that cannot be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StreamError {
    /// The URL is malformed.
    #[error("{option} {url}: {reason} (write it as udp://HOST:PORT[?hz=N][&platform=NAME])")]
    Url {
        /// The option.
        option: String,
        /// The URL given.
        url: String,
        /// What is wrong.
        reason: String,
    },
    /// The platform named in the URL.
    #[error(transparent)]
    Platform(#[from] PlatformError),
    /// The socket cannot be opened.
    #[error("{option}: cannot open a UDP socket to {addr}: {reason}")]
    Socket {
        /// The option.
        option: String,
        /// The peer.
        addr: String,
        /// The system's reason.
        reason: String,
    },
}

/// A parsed `udp://HOST:PORT?hz=N&platform=NAME` URL.
#[derive(Debug, Clone, PartialEq)]
pub struct StreamUrl {
    /// The peer.
    pub addr: SocketAddr,
    /// Packets per second of simulated time; `None`: one per physics step.
    pub hz: Option<f64>,
    /// Platform name or file, for the washout.
    pub platform: Option<String>,
}

impl StreamUrl {
    /// Parses `url` given to `option`; HOST may be empty (loopback, 127.0.0.1).
    pub fn parse(option: &str, url: &str) -> Result<StreamUrl, StreamError> {
        let bad = |reason: &str| StreamError::Url {
            option: option.into(),
            url: crate::io::files::excerpt(url, 120),
            reason: reason.into(),
        };
        let rest = url
            .strip_prefix("udp://")
            .ok_or_else(|| bad("only udp:// is supported"))?;
        let (hostport, query) = rest.split_once('?').unwrap_or((rest, ""));
        let (host, port) = hostport.rsplit_once(':').ok_or_else(|| bad("no :PORT"))?;
        let port: u16 = port
            .parse()
            .ok()
            .filter(|p| *p > 0)
            .ok_or_else(|| bad("the port must be 1..65535"))?;
        let host = if host.is_empty() { "127.0.0.1" } else { host };
        let host = host.trim_start_matches('[').trim_end_matches(']');
        let addr = (host, port)
            .to_socket_addrs()
            .ok()
            .and_then(|mut a| a.next())
            .ok_or_else(|| bad("the host does not resolve"))?;
        let mut out = StreamUrl {
            addr,
            hz: None,
            platform: None,
        };
        for kv in query.split('&').filter(|s| !s.is_empty()) {
            match kv.split_once('=') {
                Some(("hz", v)) => {
                    let hz: f64 = v.parse().map_err(|_| bad("hz must be a number"))?;
                    if !(hz.is_finite() && hz > 0.0) {
                        return Err(bad("hz must be a positive number"));
                    }
                    out.hz = Some(hz);
                }
                Some(("platform", v)) if !v.is_empty() => out.platform = Some(v.into()),
                _ => return Err(bad(&format!("unknown parameter '{kv}' (hz, platform)"))),
            }
        }
        Ok(out)
    }
}

/// Counts of one stream, shared with the host for its report.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StreamStats {
    /// Packets handed to the network.
    pub sent: u64,
    /// Packets the network refused (no listener, full buffer).
    pub dropped: u64,
    /// The first refusal.
    pub first_error: Option<String>,
}

/// A host's view of an attached stream.
#[derive(Debug, Clone)]
pub struct StreamHandle {
    /// `motion-out udp://…` or `fgfs-out udp://…`.
    pub name: String,
    /// Its counts.
    pub stats: Arc<Mutex<StreamStats>>,
}

impl StreamHandle {
    /// One line: packets sent and dropped, and why the first was dropped.
    pub fn summary(&self) -> String {
        let s = self.stats.lock().map(|s| s.clone()).unwrap_or_default();
        let mut line = format!(
            "{}: {} packets sent, {} dropped",
            self.name, s.sent, s.dropped
        );
        if let Some(e) = s.first_error {
            line.push_str(&format!(" (first: {e}; is the receiver running?)"));
        }
        line
    }
}

enum Format {
    Rsmo {
        seq: u32,
        washout: Option<Box<ClassicalWashout>>,
        platform: Option<Box<Platform>>,
    },
    Fgfs {
        origin: GeodeticOrigin,
    },
}

/// An encoded packet on its way to the sender thread.
enum Packet {
    Rsmo([u8; packet::RSMO_LEN]),
    Fdm(Box<[u8; packet::FGNETFDM_LEN]>),
}

/// Packets queued before the step drops them (16 s at 256 per second).
const QUEUE: usize = 4096;

fn count(stats: &Mutex<StreamStats>, r: Result<(), String>) {
    if let Ok(mut s) = stats.lock() {
        match r {
            Ok(()) => s.sent += 1,
            Err(e) => {
                s.dropped += 1;
                if s.first_error.is_none() {
                    s.first_error = Some(e);
                }
            }
        }
    }
}

/// A UDP stream sink.
pub struct UdpStream {
    name: String,
    queue: Option<std::sync::mpsc::SyncSender<Packet>>,
    sender: Option<std::thread::JoinHandle<()>>,
    hz: Option<f64>,
    next_send: f64,
    /// RSMO reset/crash flag pending (after a reset, a hard landing or a rotor strike).
    reset_pending: bool,
    format: Format,
    stats: Arc<Mutex<StreamStats>>,
}

impl Drop for UdpStream {
    fn drop(&mut self) {
        self.drain();
    }
}

impl std::fmt::Debug for UdpStream {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("UdpStream")
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

impl UdpStream {
    fn open(option: &str, url: &str, format: Format, hz: Option<f64>) -> Result<Self, StreamError> {
        let u = StreamUrl::parse(option, url)?;
        let sock_err = |e: std::io::Error| StreamError::Socket {
            option: option.into(),
            addr: u.addr.to_string(),
            reason: e.to_string(),
        };
        let local: SocketAddr = if u.addr.is_ipv4() {
            ([0, 0, 0, 0], 0).into()
        } else {
            (std::net::Ipv6Addr::UNSPECIFIED, 0).into()
        };
        let socket = UdpSocket::bind(local).map_err(sock_err)?;
        socket.connect(u.addr).map_err(sock_err)?;
        socket.set_nonblocking(true).map_err(sock_err)?;
        let stats: Arc<Mutex<StreamStats>> = Arc::default();
        let (queue, rx) = std::sync::mpsc::sync_channel::<Packet>(QUEUE);
        let worker_stats = stats.clone();
        let sender = std::thread::Builder::new()
            .name("rotorsim-udp".into())
            .spawn(move || {
                for p in rx {
                    let bytes: &[u8] = match &p {
                        Packet::Rsmo(b) => b,
                        Packet::Fdm(b) => &b[..],
                    };
                    let r = socket.send(bytes).map(|_| ()).map_err(|e| e.to_string());
                    count(&worker_stats, r);
                }
            })
            .map_err(sock_err)?;
        Ok(UdpStream {
            name: format!("{} {url}", option.trim_start_matches("--")),
            queue: Some(queue),
            sender: Some(sender),
            hz: u.hz.or(hz),
            next_send: f64::NEG_INFINITY,
            reset_pending: false,
            format,
            stats,
        })
    }

    /// An RSMO v1 stream to `url` (`?platform=` adds the washout) for steps of `dt` seconds.
    pub fn motion(url: &str, dt: f64) -> Result<Self, StreamError> {
        let u = StreamUrl::parse("--motion-out", url)?;
        let platform = u
            .platform
            .as_deref()
            .map(Platform::by_name_or_file)
            .transpose()?;
        let washout = platform
            .as_ref()
            .map(|p| Box::new(ClassicalWashout::new(&p.file.washout, dt)));
        let platform = platform.map(Box::new);
        let format = Format::Rsmo {
            seq: 0,
            washout,
            platform,
        };
        Self::open("--motion-out", url, format, None)
    }

    /// An FGNetFDM v24 stream to `url` (60 packets per second unless `?hz=`), positions
    /// from `origin`.
    pub fn flightgear(url: &str, origin: GeodeticOrigin) -> Result<Self, StreamError> {
        // FlightGear gets the aircraft's own motion: a platform (a washout) would be ignored.
        if StreamUrl::parse("--fgfs-out", url)?.platform.is_some() {
            return Err(StreamError::Url {
                option: "--fgfs-out".into(),
                url: crate::io::files::excerpt(url, 120),
                reason: "platform= applies to --motion-out only (FlightGear is sent the aircraft's own motion)".into(),
            });
        }
        Self::open("--fgfs-out", url, Format::Fgfs { origin }, Some(60.0))
    }

    /// The host's handle (name and counts).
    pub fn handle(&self) -> StreamHandle {
        StreamHandle {
            name: self.name.clone(),
            stats: self.stats.clone(),
        }
    }

    /// The platform of an RSMO stream with a washout.
    pub fn platform(&self) -> Option<&Platform> {
        match &self.format {
            Format::Rsmo { platform, .. } => platform.as_deref(),
            Format::Fgfs { .. } => None,
        }
    }

    fn send(&mut self, p: Packet) {
        if let Some(q) = &self.queue
            && q.try_send(p).is_err()
        {
            count(&self.stats, Err("the send queue is full".into()));
        }
    }

    /// Sends what is queued and stops the sender thread.
    fn drain(&mut self) {
        self.queue = None;
        if let Some(h) = self.sender.take() {
            let _ = h.join();
        }
    }
}

/// The FGNetFDM fields of one step.
pub fn fdm_data(d: &StepData<'_>, cue: &Cue, origin: &GeodeticOrigin) -> FdmData {
    let s = d.state;
    let (phi, theta) = (cue.euler[0], cue.euler[1]);
    let w = s.angular_velocity_body;
    let v_air = d.eval.air.velocity_air_body;
    let speed = v_air.norm();
    let v_ned = s.velocity_ned();
    let u = d.inputs;
    FdmData {
        geodetic: origin.geodetic(&s.position_ned),
        agl_m: d.model.wheel_height(s),
        alpha_beta: [
            v_air.z.atan2(v_air.x),
            if speed > 1e-6 {
                (v_air.y / speed).clamp(-1.0, 1.0).asin()
            } else {
                0.0
            },
        ],
        euler_rates: super::cues::euler_rates(&w, phi, theta).into(),
        airspeed_kt: d.eval.air.airspeed / crate::io::units::MPS_PER_KT,
        velocity_ned: [v_ned.x, v_ned.y, v_ned.z],
        velocity_body: [s.velocity_body.x, s.velocity_body.y, s.velocity_body.z],
        rotor_rpm: d.eval.drive.omega * 60.0 / std::f64::consts::TAU,
        engines_running: [!d.env.engines_failed[0], !d.env.engines_failed[1]],
        weight_on_wheels: std::array::from_fn(|i| d.eval.gear.wheels[i].normal_force > 0.0),
        controls: [
            (u.lon_cyclic_pct - 50.0) / 50.0,
            (u.lat_cyclic_pct - 50.0) / 50.0,
            (u.pedal_pct - 50.0) / 50.0,
            u.collective_pct / 100.0,
        ],
    }
}

impl Sink for UdpStream {
    fn name(&self) -> &str {
        &self.name
    }

    fn on_step(&mut self, d: &StepData<'_>) -> Result<(), SinkError> {
        let cue = pilot_cue(d.model, d.state, d.eval);
        use crate::session::Event;
        if d.events
            .iter()
            .any(|e| matches!(e, Event::HardLanding { .. } | Event::RotorStrike))
        {
            self.reset_pending = true;
        }
        // The washout runs every physics step whatever the packet rate.
        let command = match &mut self.format {
            Format::Rsmo { washout, .. } => washout.as_mut().map(|w| w.step(&cue)),
            Format::Fgfs { .. } => None,
        };
        if let Some(hz) = self.hz {
            if d.state.time + 1e-9 < self.next_send {
                return Ok(());
            }
            self.next_send = if self.next_send.is_finite() {
                self.next_send + 1.0 / hz
            } else {
                d.state.time + 1.0 / hz
            };
        }
        match &mut self.format {
            Format::Rsmo { seq, .. } => {
                let on_ground = d.eval.gear.wheels.iter().any(|w| w.normal_force > 0.0);
                let mut flags = if on_ground { packet::FLAG_ON_GROUND } else { 0 };
                if std::mem::take(&mut self.reset_pending) {
                    flags |= packet::FLAG_RESET;
                }
                let bytes = packet::rsmo(*seq, flags, &cue, command.as_ref());
                *seq = seq.wrapping_add(1);
                self.send(Packet::Rsmo(bytes));
            }
            Format::Fgfs { origin } => {
                let bytes = packet::fgnetfdm(&cue, &fdm_data(d, &cue, origin));
                self.send(Packet::Fdm(Box::new(bytes)));
            }
        }
        Ok(())
    }

    fn finish(&mut self) -> Result<(), SinkError> {
        self.drain();
        Ok(())
    }

    fn reset(&mut self) -> Result<(), SinkError> {
        if let Format::Rsmo { washout, .. } = &mut self.format
            && let Some(w) = washout
        {
            w.reset();
        }
        self.next_send = f64::NEG_INFINITY;
        self.reset_pending = true;
        Ok(())
    }
}

/// Paces a batch run to the wall clock: each step waits until its simulated time has passed.
#[derive(Debug, Default)]
pub struct Pacer {
    start: Option<(std::time::Instant, f64)>,
}

impl Sink for Pacer {
    fn name(&self) -> &str {
        "realtime"
    }

    fn on_step(&mut self, d: &StepData<'_>) -> Result<(), SinkError> {
        let (t0, sim0) = *self
            .start
            .get_or_insert((std::time::Instant::now(), d.state.time));
        let due = std::time::Duration::from_secs_f64((d.state.time + d.dt - sim0).max(0.0));
        if let Some(wait) = due.checked_sub(t0.elapsed()) {
            std::thread::sleep(wait);
        }
        Ok(())
    }

    fn reset(&mut self) -> Result<(), SinkError> {
        self.start = None;
        Ok(())
    }
}

/// The streams attached to a session (or run over a recording).
#[derive(Debug, Clone, Default)]
pub struct Streams(pub Vec<StreamHandle>);

impl Streams {
    /// One line per stream on stderr: packets sent and dropped, and the first failure.
    pub fn report(&self) {
        for h in &self.0 {
            eprintln!("{}", h.summary());
        }
    }
}

/// The live-output options of `fly`, `autopilot`, `simulate` and `replay`.
#[derive(Debug, Clone, Default, PartialEq, clap::Args)]
pub struct StreamOptions {
    /// Stream RSMO v1 motion packets (pilot-station specific force, rates, attitude; one per
    /// physics step, or `?hz=N`; `&platform=hexapod|cms|FILE` adds the washed-out platform
    /// command) to `udp://HOST:PORT` (HOST empty: 127.0.0.1).
    #[arg(long, value_name = "URL")]
    pub motion_out: Option<String>,
    /// Stream FlightGear native-FDM v24 packets (60 per second unless `?hz=N`) to
    /// `udp://HOST:PORT`, for `fgfs --fdm=null --native-fdm=socket,in,60,,5500,udp`.
    #[arg(long, value_name = "URL")]
    pub fgfs_out: Option<String>,
    /// Pace the run to the wall clock (batch commands otherwise run as fast as they can).
    #[arg(long)]
    pub realtime: bool,
}

impl StreamOptions {
    /// Opens the streams asked for and attaches them (and the pacer) to `session`; returns
    /// their handles for the report.
    pub fn attach(&self, session: &mut Session) -> Result<Streams, StreamError> {
        let mut handles = Vec::new();
        for s in self.open(session.dt(), session.scenario().course())? {
            handles.push(s.handle());
            session.attach(Box::new(s));
        }
        if self.realtime {
            session.attach(Box::new(Pacer::default()));
        }
        Ok(Streams(handles))
    }

    /// Streams a recording as it was flown, one packet per recorded step (or at `?hz=`),
    /// evaluating `heli` at each row for the cues; paced to the wall clock with `--realtime`,
    /// else as fast as it goes.
    pub fn replay(
        &self,
        rec: &crate::record::Recording,
        heli: &crate::model::Helicopter,
    ) -> Result<Streams, StreamError> {
        let scenario = rec
            .scenario()
            .unwrap_or_else(|_| crate::session::Scenario::new(None));
        let streams = self.open(rec.meta.row_dt_s(), scenario.course())?;
        let handles = Streams(streams.iter().map(UdpStream::handle).collect());
        let mut sinks: Vec<Box<dyn Sink>> = streams
            .into_iter()
            .map(|s| Box::new(s) as Box<dyn Sink>)
            .collect();
        if sinks.is_empty() {
            return Ok(handles);
        }
        if self.realtime {
            sinks.push(Box::new(Pacer::default()));
        }
        for (k, r) in rec.rows.iter().enumerate() {
            let env = scenario.environment(r.wind_ned, r.wheel_brake, r.engines_failed);
            let eval = heli.evaluate(&r.state, &r.inputs, &env);
            let data = StepData {
                model: heli,
                state: &r.state,
                inputs: &r.inputs,
                env: &env,
                eval: &eval,
                phase: &r.phase,
                events: &r.events,
                next: rec.rows.get(k + 1).map_or(&r.state, |n| &n.state),
                dt: rec.meta.row_dt_s(),
            };
            for s in &mut sinks {
                // These sinks never fail: a refused packet is counted, not an error.
                let _ = s.on_step(&data);
            }
        }
        for s in &mut sinks {
            let _ = s.finish();
        }
        Ok(handles)
    }

    /// The streams asked for, unattached (steps of `dt`; positions from `course`'s origin).
    pub fn open(
        &self,
        dt: f64,
        course: Option<&crate::world::course::Course>,
    ) -> Result<Vec<UdpStream>, StreamError> {
        let mut out = Vec::new();
        if let Some(url) = &self.motion_out {
            out.push(UdpStream::motion(url, dt)?);
        }
        if let Some(url) = &self.fgfs_out {
            let origin = course.and_then(|c| c.geodetic_origin).map_or(
                GeodeticOrigin::DEFAULT,
                |[lat, lon, elev]| GeodeticOrigin {
                    latitude_deg: lat,
                    longitude_deg: lon,
                    elevation_m: elev,
                },
            );
            out.push(UdpStream::flightgear(url, origin)?);
        }
        Ok(out)
    }
}

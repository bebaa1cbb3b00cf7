//! Wire formats: rotorsim's own motion packet RSMO v1 (the contract with motion-base hosts,
//! below) and FlightGear's native FDM, FGNetFDM v24 (`net_fdm.hxx`; 408 bytes, big-endian),
//! so FlightGear can be the outside visual and the instrument display.
//!
//! RSMO v1 ([`rsmo`]): one UDP datagram of 96 bytes, little-endian, per physics step (or at
//! the rate the sink asks for):
//!
//! | offset | type | field |
//! |---|---|---|
//! | 0 | 4 bytes | magic `RSMO` |
//! | 4 | u16 | version, 1 |
//! | 6 | u16 | flags: bit 0 paused, bit 1 on ground (weight on wheels), bit 2 reset or crash, bit 3 washout active |
//! | 8 | u32 | sequence number, +1 per packet, wraps |
//! | 12 | u32 | reserved, 0 |
//! | 16 | f64 | simulation time (s) |
//! | 24 | f32 × 3 | specific force at the pilot station, body x, y, z (m/s²) |
//! | 36 | f32 × 3 | body angular rate p, q, r (rad/s) |
//! | 48 | f32 × 3 | body angular acceleration (rad/s²) |
//! | 60 | f32 × 3 | Euler roll, pitch, yaw (rad) |
//! | 72 | f32 × 6 | platform command after washout: surge, sway, heave (m), roll, pitch, yaw (rad); zeros when no washout runs |

use super::cues::Cue;
use super::washout::PlatformCommand;

/// RSMO packet size (bytes).
pub const RSMO_LEN: usize = 96;
/// RSMO version written.
pub const RSMO_VERSION: u16 = 1;
/// FGNetFDM packet size (bytes).
pub const FGNETFDM_LEN: usize = 408;
/// FGNetFDM version (FlightGear rejects any other).
pub const FGNETFDM_VERSION: u32 = 24;

/// RSMO flag: the simulation is paused.
pub const FLAG_PAUSED: u16 = 1;
/// RSMO flag: weight on wheels.
pub const FLAG_ON_GROUND: u16 = 2;
/// RSMO flag: the run was reset or crashed (the motion base should go to neutral).
pub const FLAG_RESET: u16 = 4;
/// RSMO flag: the platform command (bytes 72..96) is a washout output.
pub const FLAG_WASHOUT: u16 = 8;

/// One RSMO v1 packet.
pub fn rsmo(seq: u32, flags: u16, cue: &Cue, command: Option<&PlatformCommand>) -> [u8; RSMO_LEN] {
    let mut b = [0u8; RSMO_LEN];
    b[0..4].copy_from_slice(b"RSMO");
    b[4..6].copy_from_slice(&RSMO_VERSION.to_le_bytes());
    let flags = flags | if command.is_some() { FLAG_WASHOUT } else { 0 };
    b[6..8].copy_from_slice(&flags.to_le_bytes());
    b[8..12].copy_from_slice(&seq.to_le_bytes());
    b[16..24].copy_from_slice(&cue.time.to_le_bytes());
    let mut at = 24;
    let mut put = |x: f64| {
        b[at..at + 4].copy_from_slice(&(x as f32).to_le_bytes());
        at += 4;
    };
    for v in [
        cue.specific_force,
        cue.angular_rate,
        cue.angular_acceleration,
    ] {
        v.iter().for_each(|x| put(*x));
    }
    cue.euler.iter().for_each(|x| put(*x));
    match command {
        Some(c) => c.pose.iter().for_each(|x| put(*x)),
        None => (0..6).for_each(|_| put(0.0)),
    }
    b
}

/// Where the airfield's NED origin is on the Earth (WGS-84).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeodeticOrigin {
    /// Latitude (deg, + north).
    pub latitude_deg: f64,
    /// Longitude (deg, + east).
    pub longitude_deg: f64,
    /// Ground elevation at the origin (m above mean sea level).
    pub elevation_m: f64,
}

impl GeodeticOrigin {
    /// The default origin: San Francisco International (KSFO), FlightGear's default airport
    /// and scenery, runway 28R threshold area [A: no airfield of the thesis is on a map].
    pub const DEFAULT: GeodeticOrigin = GeodeticOrigin {
        latitude_deg: 37.6135,
        longitude_deg: -122.3571,
        elevation_m: 4.0,
    };

    /// Latitude, longitude (rad) and altitude (m MSL) of the NED point `ned` (flat Earth about
    /// the origin with WGS-84 radii of curvature: well within a metre over an airfield).
    pub fn geodetic(&self, ned: &nalgebra::Vector3<f64>) -> (f64, f64, f64) {
        const A: f64 = 6_378_137.0;
        const E2: f64 = 6.694_379_990_14e-3;
        let lat0 = self.latitude_deg.to_radians();
        let s2 = lat0.sin().powi(2);
        let r_n = A / (1.0 - E2 * s2).sqrt();
        let r_m = A * (1.0 - E2) / (1.0 - E2 * s2).powf(1.5);
        (
            self.longitude_deg.to_radians() + ned.y / (r_n * lat0.cos()),
            lat0 + ned.x / r_m,
            self.elevation_m - ned.z,
        )
    }
}

/// What FGNetFDM needs beyond the cue.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FdmData {
    /// Longitude, latitude (rad), altitude (m MSL).
    pub geodetic: (f64, f64, f64),
    /// Height above the ground (m).
    pub agl_m: f64,
    /// Angle of attack and sideslip (rad).
    pub alpha_beta: [f64; 2],
    /// Euler angle rates (rad/s).
    pub euler_rates: [f64; 3],
    /// Airspeed (kt).
    pub airspeed_kt: f64,
    /// Velocity, NED (m/s).
    pub velocity_ned: [f64; 3],
    /// Velocity, body (m/s).
    pub velocity_body: [f64; 3],
    /// Main-rotor speed (rpm).
    pub rotor_rpm: f64,
    /// Engines running.
    pub engines_running: [bool; 2],
    /// Weight on the left, right main and tail wheels.
    pub weight_on_wheels: [bool; 3],
    /// Controls −1..1: longitudinal (elevator), lateral (aileron), pedal (rudder), collective
    /// 0..1 (sent as the speedbrake).
    pub controls: [f64; 4],
}

/// One FGNetFDM v24 packet.
pub fn fgnetfdm(cue: &Cue, d: &FdmData) -> [u8; FGNETFDM_LEN] {
    const FT: f64 = 1.0 / 0.3048;
    let mut b = [0u8; FGNETFDM_LEN];
    let u32_at = |b: &mut [u8; FGNETFDM_LEN], at: usize, x: u32| {
        b[at..at + 4].copy_from_slice(&x.to_be_bytes())
    };
    let f32_at = |b: &mut [u8; FGNETFDM_LEN], at: usize, x: f64| {
        b[at..at + 4].copy_from_slice(&(x as f32).to_be_bytes())
    };
    u32_at(&mut b, 0, FGNETFDM_VERSION);
    let (lon, lat, alt) = d.geodetic;
    b[8..16].copy_from_slice(&lon.to_be_bytes());
    b[16..24].copy_from_slice(&lat.to_be_bytes());
    b[24..32].copy_from_slice(&alt.to_be_bytes());
    f32_at(&mut b, 32, d.agl_m);
    for (i, x) in cue.euler.iter().enumerate() {
        f32_at(&mut b, 36 + 4 * i, *x);
    }
    f32_at(&mut b, 48, d.alpha_beta[0]);
    f32_at(&mut b, 52, d.alpha_beta[1]);
    for (i, x) in d.euler_rates.iter().enumerate() {
        f32_at(&mut b, 56 + 4 * i, *x);
    }
    f32_at(&mut b, 68, d.airspeed_kt);
    f32_at(&mut b, 72, -d.velocity_ned[2] * FT);
    for i in 0..3 {
        f32_at(&mut b, 76 + 4 * i, d.velocity_ned[i] * FT);
        f32_at(&mut b, 88 + 4 * i, d.velocity_body[i] * FT);
        f32_at(&mut b, 100 + 4 * i, cue.specific_force[i] * FT);
    }
    f32_at(&mut b, 116, d.alpha_beta[1].to_degrees());
    u32_at(&mut b, 120, 2);
    for (i, on) in d.engines_running.iter().enumerate() {
        u32_at(&mut b, 124 + 4 * i, if *on { 2 } else { 0 });
    }
    f32_at(&mut b, 140, d.rotor_rpm);
    u32_at(&mut b, 304, 3);
    for (i, w) in d.weight_on_wheels.iter().enumerate() {
        u32_at(&mut b, 308 + 4 * i, u32::from(*w));
        f32_at(&mut b, 320 + 4 * i, 1.0);
    }
    f32_at(&mut b, 364, 20_000.0);
    f32_at(&mut b, 368, d.controls[0]);
    f32_at(&mut b, 384, d.controls[1]);
    f32_at(&mut b, 388, -d.controls[1]);
    f32_at(&mut b, 392, d.controls[2]);
    f32_at(&mut b, 400, d.controls[3]);
    b
}

//! Vehicle state: rigid body, actuator positions, the inflow warm start and the rotor, servo
//! and drive-train states of the flight model.
//!
//! World frame: NED (x north, y east, z down, m) with the origin at the airfield origin on the
//! ground (ground at z = 0 on flat terrain). Body axes: x forward along the fuselage reference
//! line, y to starboard, z down, origin at the CG. Attitude: unit quaternion `world_from_body`;
//! Euler angles (ZYX: yaw ψ, pitch θ, roll φ) are derived for display only.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use super::controls::BladePitch;
use super::gear::GearMemory;
pub use super::sas::{SAS_STATE_LEN, SAS_STATE_NAMES, SasStates};

/// Number of states in the integration vector.
pub const STATE_LEN: usize = 34;

/// The flat integration vector: position (3), velocity (3), quaternion w,x,y,z (4), rates (3),
/// blade pitch θ0, θ1s, θ1c, θ0T (4), pitch-bias actuator (%) (1), then the rotor states of
/// [`RotorStates`] (16). Models that do not use a rotor state keep its derivative at zero.
/// The SAS states ([`SasStates`]) are integrated beside it, only when the SAS is engaged, so
/// that a model without it copies none of them through a step.
pub type StateVector = [f64; STATE_LEN];

/// Rotor, servo and drive-train states (used by the `flight` model; the `thesis` preset
/// leaves them at their start values).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RotorStates {
    /// Multiblade flapping β0, β1c, β1s (rad), hub axes (β1c + forward, β1s + to port).
    pub flap: [f64; 3],
    /// Their rates (rad/s).
    pub flap_rate: [f64; 3],
    /// Pitt–Peters inflow velocities λ0 ΩR, λ1s ΩR, λ1c ΩR (m/s, + down), hub axes; λ0
    /// includes ground effect.
    pub inflow: [f64; 3],
    /// Primary-servo rates dθ0/dt, dθ1s/dt, dθ1c/dt (rad/s).
    pub servo_rate: [f64; 3],
    /// Main-rotor speed Ω (rad/s).
    pub omega: f64,
    /// Power each engine delivers (W).
    pub engine_power: [f64; 2],
    /// Governor integral ∫(Ωref − Ω) dt (rad).
    pub governor_integral: f64,
}

impl RotorStates {
    /// Rotor at speed `omega`, everything else zero.
    pub fn at_speed(omega: f64) -> Self {
        Self {
            omega,
            ..Default::default()
        }
    }

    fn write(&self, x: &mut [f64]) {
        x[0..3].copy_from_slice(&self.flap);
        x[3..6].copy_from_slice(&self.flap_rate);
        x[6..9].copy_from_slice(&self.inflow);
        x[9..12].copy_from_slice(&self.servo_rate);
        x[12] = self.omega;
        x[13] = self.engine_power[0];
        x[14] = self.engine_power[1];
        x[15] = self.governor_integral;
    }

    fn read(x: &[f64]) -> Self {
        Self {
            flap: [x[0], x[1], x[2]],
            flap_rate: [x[3], x[4], x[5]],
            inflow: [x[6], x[7], x[8]],
            servo_rate: [x[9], x[10], x[11]],
            omega: x[12],
            engine_power: [x[13], x[14]],
            governor_integral: x[15],
        }
    }

    /// As the 16 numbers of the integration vector (flap, flap rates, inflow, servo rates,
    /// Ω, engine powers, governor integral).
    pub fn to_array(&self) -> [f64; ROTOR_STATE_LEN] {
        let mut x = [0.0; ROTOR_STATE_LEN];
        self.write(&mut x);
        x
    }

    /// From [`RotorStates::to_array`]'s layout.
    pub fn from_array(x: &[f64; ROTOR_STATE_LEN]) -> Self {
        Self::read(x)
    }
}

/// Number of [`RotorStates`] numbers.
pub const ROTOR_STATE_LEN: usize = 16;

/// Names with units of the [`RotorStates`] numbers, in [`RotorStates::to_array`] order (the
/// recording's column names).
pub const ROTOR_STATE_NAMES: [&str; ROTOR_STATE_LEN] = [
    "flap_beta0_rad",
    "flap_beta1c_rad",
    "flap_beta1s_rad",
    "flap_beta0_rate_rad_s",
    "flap_beta1c_rate_rad_s",
    "flap_beta1s_rate_rad_s",
    "inflow_v0_m_s",
    "inflow_v1s_m_s",
    "inflow_v1c_m_s",
    "servo_theta0_rate_rad_s",
    "servo_theta1s_rate_rad_s",
    "servo_theta1c_rate_rad_s",
    "rotor_speed_rad_s",
    "engine1_power_w",
    "engine2_power_w",
    "governor_integral_rad",
];

/// `N` names: the slices of `parts` one after another (for column lists built from shared
/// parts at compile time; fails to compile if the lengths do not add up to `N`).
pub const fn join_names<const N: usize>(parts: &[&[&'static str]]) -> [&'static str; N] {
    let mut out = [""; N];
    let mut k = 0;
    let mut i = 0;
    while i < parts.len() {
        let mut j = 0;
        while j < parts[i].len() {
            out[k] = parts[i][j];
            k += 1;
            j += 1;
        }
        i += 1;
    }
    assert!(k == N, "the parts do not add up to N names");
    out
}
/// Where the rotor states start in the integration vector.
pub const ROTOR_STATE_OFFSET: usize = STATE_LEN - ROTOR_STATE_LEN;

/// Full vehicle state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Simulation time (s).
    pub time: f64,
    /// CG position, world NED (m).
    pub position_ned: Vector3<f64>,
    /// CG velocity relative to the ground, body axes: u, v, w (m/s).
    pub velocity_body: Vector3<f64>,
    /// Attitude.
    pub world_from_body: UnitQuaternion<f64>,
    /// Angular velocity, body axes: p, q, r (rad/s).
    pub angular_velocity_body: Vector3<f64>,
    /// Actuator (blade-angle) states.
    pub blade_pitch: BladePitch,
    /// Pitch-bias actuator position (% of its travel, ±15).
    pub pitch_bias_pct: f64,
    /// Last converged main-rotor inflow λ0: the Newton warm start, not an integrated state.
    pub lambda0_main: f64,
    /// Last converged tail-rotor inflow λ0T (warm start).
    pub lambda0_tail: f64,
    /// Landing-gear friction anchors and rotor-strike flag: discrete memory, not integrated
    /// (default: airborne, nothing touching).
    pub gear: GearMemory,
    /// Rotor, servo and drive-train states.
    pub rotor: RotorStates,
    /// SAS states (zero when the model has no SAS engaged).
    pub sas: SasStates,
}

impl State {
    /// Packs the integrated states.
    pub fn to_vector(&self) -> StateVector {
        let q = self.world_from_body.quaternion();
        let b = self.blade_pitch.to_array();
        let body = [
            self.position_ned.x,
            self.position_ned.y,
            self.position_ned.z,
            self.velocity_body.x,
            self.velocity_body.y,
            self.velocity_body.z,
            q.w,
            q.i,
            q.j,
            q.k,
            self.angular_velocity_body.x,
            self.angular_velocity_body.y,
            self.angular_velocity_body.z,
            b[0],
            b[1],
            b[2],
            b[3],
            self.pitch_bias_pct,
        ];
        let mut x = [0.0; STATE_LEN];
        x[..ROTOR_STATE_OFFSET].copy_from_slice(&body);
        self.rotor.write(&mut x[ROTOR_STATE_OFFSET..]);
        x
    }

    /// Unpacks the integration vector (the quaternion is renormalised), keeping `self`'s
    /// time, inflow warm starts and SAS states.
    pub fn with_vector(&self, x: &StateVector) -> State {
        let mut s = *self;
        s.set_vector(x);
        s
    }

    /// [`State::with_vector`] in place: only the vector's fields are written (a step's stages
    /// copy no more of the state than that).
    pub fn set_vector(&mut self, x: &StateVector) {
        self.position_ned = Vector3::new(x[0], x[1], x[2]);
        self.velocity_body = Vector3::new(x[3], x[4], x[5]);
        self.world_from_body =
            UnitQuaternion::from_quaternion(Quaternion::new(x[6], x[7], x[8], x[9]));
        self.angular_velocity_body = Vector3::new(x[10], x[11], x[12]);
        self.blade_pitch = BladePitch::from_array([x[13], x[14], x[15], x[16]]);
        self.pitch_bias_pct = x[17];
        self.rotor = RotorStates::read(&x[ROTOR_STATE_OFFSET..]);
    }

    /// Euler angles (φ roll, θ pitch, ψ yaw), rad, ZYX.
    pub fn euler(&self) -> (f64, f64, f64) {
        self.world_from_body.euler_angles()
    }

    /// Velocity in the world frame (m/s, NED).
    pub fn velocity_ned(&self) -> Vector3<f64> {
        self.world_from_body * self.velocity_body
    }

    /// Height of the CG above flat ground at z = 0 (m).
    pub fn altitude(&self) -> f64 {
        -self.position_ned.z
    }

    /// Whether every number in the state is finite.
    pub fn is_finite(&self) -> bool {
        self.to_vector().iter().all(|v| v.is_finite())
            && self.sas.0.iter().all(|v| v.is_finite())
            && self.extras_finite()
    }

    /// Whether what [`State::is_finite`] checks beyond the state vector (the inflow warm
    /// starts and the time) is finite.
    pub(crate) fn extras_finite(&self) -> bool {
        self.lambda0_main.is_finite() && self.lambda0_tail.is_finite() && self.time.is_finite()
    }
}

/// Builds the attitude quaternion from Euler angles (rad).
pub fn attitude_from_euler(roll: f64, pitch: f64, yaw: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(roll, pitch, yaw)
}

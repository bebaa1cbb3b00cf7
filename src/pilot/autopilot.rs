//! PID holds after the thesis (ch. 3, Table 3-1), as a reusable autopilot (pure).
//!
//! Structure: PD on longitudinal velocity → pitch-rate reference → PI on q → longitudinal
//! cyclic; PD on lateral velocity → roll-rate reference → PI on p → lateral cyclic; PID on yaw
//! rate → pedal (with an outer heading loop); PID on vertical velocity → collective (with an
//! outer height loop). Outputs are increments on the trim controls. Velocities are taken in
//! the heading frame (horizontal, along and across the nose) rather than body axes, so that a
//! 5° hover pitch attitude does not couple the vertical speed into the longitudinal loop.
//! Gains are retuned for this model (the thesis's Table 3-1 gains act on blade angles of its
//! own implementation) and live in `assets/autopilot/uh60a.toml`.

use serde::Deserialize;

use crate::model::{PilotInputs, State};

/// PID gains; unused terms are zero. Signs are physical (see the gain file).
#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Pid {
    /// Proportional gain.
    #[serde(default)]
    pub kp: f64,
    /// Integral gain (per second).
    #[serde(default)]
    pub ki: f64,
    /// Derivative gain (seconds), on the measurement.
    #[serde(default)]
    pub kd: f64,
}

/// All autopilot gains and limits (`assets/autopilot/*.toml`).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AutopilotGains {
    /// Forward speed (m/s) → pitch-rate reference (rad/s): PD.
    pub u_to_q: Pid,
    /// Pitch-rate error (rad/s) → longitudinal cyclic (%): PI.
    pub q_to_lon: Pid,
    /// Lateral speed (m/s) → roll-rate reference (rad/s): PD.
    pub v_to_p: Pid,
    /// Roll-rate error (rad/s) → lateral cyclic (%): PI.
    pub p_to_lat: Pid,
    /// Yaw-rate error (rad/s) → pedal (%): PID.
    pub r_to_ped: Pid,
    /// Vertical-speed error (m/s, + down) → collective (%): PID.
    pub w_to_coll: Pid,
    /// Heading error (rad) → yaw-rate reference (rad/s): P.
    pub heading_to_r: f64,
    /// Height error (m) → climb-rate reference (m/s): P.
    pub height_to_w: f64,
    /// Limit on the pitch and roll rate references (rad/s).
    pub max_rate_ref_rad_s: f64,
    /// Limit on the pitch and roll attitude (rad): the rate reference is cut beyond it.
    pub max_attitude_rad: f64,
    /// Limit on the climb-rate reference (m/s).
    pub max_climb_rate_m_s: f64,
    /// Limit on the yaw-rate reference (rad/s).
    pub max_yaw_rate_rad_s: f64,
}

/// The bundled gains.
pub const UH60A_GAINS_TOML: &str = include_str!("../../assets/autopilot/uh60a.toml");

impl AutopilotGains {
    /// The bundled UH-60A gains.
    pub fn uh60a() -> Self {
        // Validated by tests/sim/assets.rs.
        toml::from_str(UH60A_GAINS_TOML)
            .unwrap_or_else(|e| panic!("bundled autopilot gains are invalid: {e}"))
    }

    /// Every loop gain (P, I, D of the six loops, the heading and height gains) times `k`; the
    /// limits stay. A study's "pilot gain scaling": k > 1 a tighter, k < 1 a looser pilot.
    pub fn scaled(mut self, k: f64) -> Self {
        for pid in [
            &mut self.u_to_q,
            &mut self.q_to_lon,
            &mut self.v_to_p,
            &mut self.p_to_lat,
            &mut self.r_to_ped,
            &mut self.w_to_coll,
        ] {
            pid.kp *= k;
            pid.ki *= k;
            pid.kd *= k;
        }
        self.heading_to_r *= k;
        self.height_to_w *= k;
        self
    }
}

/// What the autopilot holds. `None` leaves that axis to the pilot input passed in.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Targets {
    /// Speed along the heading (m/s).
    pub forward_speed: Option<f64>,
    /// Speed across the heading, + right (m/s).
    pub lateral_speed: Option<f64>,
    /// Heading (rad); when `None` and `yaw_rate` is `None`, yaw is free.
    pub heading: Option<f64>,
    /// Yaw rate (rad/s), used when `heading` is `None`.
    pub yaw_rate: Option<f64>,
    /// Height of the CG above z = 0 (m).
    pub height: Option<f64>,
    /// Climb rate (m/s, + up), used when `height` is `None`.
    pub climb_rate: Option<f64>,
}

/// The autopilot's memory (integrators and last measurements for the derivative terms).
#[derive(Debug, Clone, PartialEq)]
pub struct Autopilot {
    gains: AutopilotGains,
    trim: PilotInputs,
    i_q: f64,
    i_p: f64,
    i_r: f64,
    i_w: f64,
    last: Option<[f64; 4]>,
}

/// Wraps an angle to (−π, π].
fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    a - t * ((a + std::f64::consts::PI) / t).floor()
}

impl Targets {
    /// Hold a hover over `state`'s point on its heading, at its height or `min_height_m`
    /// (CG altitude, m) if that is higher.
    pub fn hover_over(state: &State, min_height_m: f64) -> Self {
        Targets {
            forward_speed: Some(0.0),
            lateral_speed: Some(0.0),
            heading: Some(state.euler().2),
            height: Some(state.altitude().max(min_height_m)),
            ..Default::default()
        }
    }
}

impl Autopilot {
    /// A fresh autopilot acting about the trim inputs `trim`.
    pub fn new(gains: AutopilotGains, trim: PilotInputs) -> Self {
        Self {
            gains,
            trim,
            i_q: 0.0,
            i_p: 0.0,
            i_r: 0.0,
            i_w: 0.0,
            last: None,
        }
    }

    /// Gains.
    pub fn gains(&self) -> &AutopilotGains {
        &self.gains
    }

    /// One control update at period `dt` (s): returns the pilot inputs to apply. Axes without a
    /// target take the corresponding axis of `pilot`.
    pub fn update(
        &mut self,
        state: &State,
        targets: &Targets,
        pilot: &PilotInputs,
        dt: f64,
    ) -> PilotInputs {
        let g = &self.gains;
        let (roll, pitch, yaw) = state.euler();
        let v_ned = state.velocity_ned();
        let (sy, cy) = yaw.sin_cos();
        let u_h = cy * v_ned.x + sy * v_ned.y;
        let v_h = -sy * v_ned.x + cy * v_ned.y;
        let w_h = v_ned.z;
        let w = state.angular_velocity_body;
        // Measurement derivatives for the D terms (first call: zero).
        let meas = [u_h, v_h, w_h, w.z];
        let d = match self.last {
            Some(l) => std::array::from_fn::<f64, 4, _>(|i| (meas[i] - l[i]) / dt),
            None => [0.0; 4],
        };
        self.last = Some(meas);
        let mut out = *pilot;

        // Conditional integration (anti-windup): an integrator only moves while its output is
        // inside the travel, or while the error drives the output back inside.
        let integrate = |i: &mut f64, e: f64, out: f64, gain: f64| {
            let pushes_out = (out >= 100.0 && e * gain > 0.0) || (out <= 0.0 && e * gain < 0.0);
            if !pushes_out {
                *i += e * dt;
            }
        };
        // The two cyclic cascades (thesis Fig. 3-3/3-4): PD on speed → rate reference, cut at
        // the attitude envelope; PI on rate → stick.
        let cascade = |outer: &Pid,
                       inner: &Pid,
                       speed_err: f64,
                       speed_rate: f64,
                       attitude: f64,
                       rate: f64,
                       i: &mut f64,
                       trim: f64| {
            let mut rate_ref = (outer.kp * speed_err - outer.kd * speed_rate)
                .clamp(-g.max_rate_ref_rad_s, g.max_rate_ref_rad_s);
            if (attitude > g.max_attitude_rad && rate_ref > 0.0)
                || (attitude < -g.max_attitude_rad && rate_ref < 0.0)
            {
                rate_ref = 0.0;
            }
            let e = rate_ref - rate;
            let o = trim + inner.kp * e + inner.ki * *i;
            integrate(i, e, o, inner.ki);
            o
        };
        if let Some(u_ref) = targets.forward_speed {
            out.lon_cyclic_pct = cascade(
                &g.u_to_q,
                &g.q_to_lon,
                u_ref - u_h,
                d[0],
                pitch,
                w.y,
                &mut self.i_q,
                self.trim.lon_cyclic_pct,
            );
        }
        if let Some(v_ref) = targets.lateral_speed {
            out.lat_cyclic_pct = cascade(
                &g.v_to_p,
                &g.p_to_lat,
                v_ref - v_h,
                d[1],
                roll,
                w.x,
                &mut self.i_p,
                self.trim.lat_cyclic_pct,
            );
        }
        let r_ref = match (targets.heading, targets.yaw_rate) {
            (Some(h), _) => Some(
                (g.heading_to_r * wrap(h - yaw)).clamp(-g.max_yaw_rate_rad_s, g.max_yaw_rate_rad_s),
            ),
            (None, r) => r,
        };
        if let Some(r_ref) = r_ref {
            let e = r_ref - w.z;
            let o = self.trim.pedal_pct + g.r_to_ped.kp * e + g.r_to_ped.ki * self.i_r
                - g.r_to_ped.kd * d[3];
            integrate(&mut self.i_r, e, o, g.r_to_ped.ki);
            out.pedal_pct = o;
        }
        let w_ref = match (targets.height, targets.climb_rate) {
            (Some(h), _) => Some(
                (-g.height_to_w * (h - state.altitude()))
                    .clamp(-g.max_climb_rate_m_s, g.max_climb_rate_m_s),
            ),
            (None, c) => c.map(|c| -c),
        };
        if let Some(w_ref) = w_ref {
            let e = w_ref - w_h;
            let o = self.trim.collective_pct + g.w_to_coll.kp * e + g.w_to_coll.ki * self.i_w
                - g.w_to_coll.kd * d[2];
            integrate(&mut self.i_w, e, o, g.w_to_coll.ki);
            out.collective_pct = o;
        }
        PilotInputs {
            collective_pct: out.collective_pct.clamp(0.0, 100.0),
            lon_cyclic_pct: out.lon_cyclic_pct.clamp(0.0, 100.0),
            lat_cyclic_pct: out.lat_cyclic_pct.clamp(0.0, 100.0),
            pedal_pct: out.pedal_pct.clamp(0.0, 100.0),
        }
    }
}

//! The time history the handling-qualities analysis works on (pure): time, the four pilot
//! inputs, body rates, Euler attitude and climb rate. Flown by the sweeps and captures, or
//! taken from a flight recording ([`TimeHistory::from_flight`]); recordings themselves are
//! read by [`crate::record::Recording::read`] only. [`TimeHistory::to_csv`] exports one
//! for other tools.

use std::fmt::Write;

/// A time history sampled at a constant step (SI inside: s, %, rad/s, rad, m/s).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TimeHistory {
    /// Time (s).
    pub time: Vec<f64>,
    /// Pilot inputs: collective, longitudinal, lateral, pedal (% of travel).
    pub inputs: Vec<[f64; 4]>,
    /// Body rates p, q, r (rad/s).
    pub rates: Vec<[f64; 3]>,
    /// Euler angles roll, pitch, yaw (rad).
    pub euler: Vec<[f64; 3]>,
    /// Climb rate ḣ (m/s, + up).
    pub climb_rate: Vec<f64>,
}

impl TimeHistory {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// The sample step (s), checked constant to 1e-6 relative.
    pub fn dt(&self) -> Option<f64> {
        if self.time.len() < 2 {
            return None;
        }
        let dt = (self.time[self.time.len() - 1] - self.time[0]) / (self.time.len() - 1) as f64;
        let ok = dt > 0.0
            && self
                .time
                .windows(2)
                .all(|w| ((w[1] - w[0]) - dt).abs() <= 1e-6 * dt.max(1e-3));
        ok.then_some(dt)
    }

    /// Appends one sample.
    pub fn push(&mut self, t: f64, inputs: [f64; 4], rates: [f64; 3], euler: [f64; 3], climb: f64) {
        self.time.push(t);
        self.inputs.push(inputs);
        self.rates.push(rates);
        self.euler.push(euler);
        self.climb_rate.push(climb);
    }

    /// The CSV text (header + one line per sample), in the recording's column names and units.
    pub fn to_csv(&self) -> String {
        let mut s = String::from(
            "time_s,collective_pct,lon_cyclic_pct,lat_cyclic_pct,pedal_pct,p_deg_s,q_deg_s,r_deg_s,roll_deg,pitch_deg,yaw_deg,climb_m_s\n",
        );
        for k in 0..self.len() {
            let d = f64::to_degrees;
            let (u, r, e) = (self.inputs[k], self.rates[k], self.euler[k]);
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{},{}",
                self.time[k],
                u[0],
                u[1],
                u[2],
                u[3],
                d(r[0]),
                d(r[1]),
                d(r[2]),
                d(e[0]),
                d(e[1]),
                d(e[2]),
                self.climb_rate[k]
            );
        }
        s
    }
}

impl TimeHistory {
    /// The analysis channels of a flight recording ([`crate::record`]: `simulate`,
    /// `autopilot`, `fly`): stick inputs, body rates, Euler attitude and climb rate.
    pub fn from_flight(flight: &crate::record::Recording) -> Self {
        let mut r = TimeHistory::default();
        for row in &flight.rows {
            let s = &row.state;
            let (roll, pitch, yaw) = s.euler();
            let w = s.angular_velocity_body;
            r.push(
                s.time,
                row.inputs.to_array(),
                [w.x, w.y, w.z],
                [roll, pitch, yaw],
                -s.velocity_ned().z,
            );
        }
        r
    }
}

//! The time history the handling-qualities analysis works on (pure): time, the four pilot
//! inputs, body rates, Euler attitude and climb rate. Flown by the sweeps and captures, or
//! taken from a flight recording ([`TimeHistory::from_flight`]); recordings themselves are
//! read by [`crate::record::Recording::read`] only. [`TimeHistory::to_csv`] exports one
//! for other tools.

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

    /// The CSV text (header + one line per sample, [`crate::io::csvfile`]; empty for no
    /// samples), in the recording's column names and units.
    pub fn to_csv(&self) -> Result<String, csv::Error> {
        /// One sample in the export's units.
        #[derive(serde::Serialize)]
        struct Sample {
            time_s: f64,
            collective_pct: f64,
            lon_cyclic_pct: f64,
            lat_cyclic_pct: f64,
            pedal_pct: f64,
            p_deg_s: f64,
            q_deg_s: f64,
            r_deg_s: f64,
            roll_deg: f64,
            pitch_deg: f64,
            yaw_deg: f64,
            climb_m_s: f64,
        }
        let d = f64::to_degrees;
        crate::io::csvfile::write_rows(
            &[],
            (0..self.len()).map(|k| {
                let (u, r, e) = (self.inputs[k], self.rates[k], self.euler[k]);
                Sample {
                    time_s: self.time[k],
                    collective_pct: u[0],
                    lon_cyclic_pct: u[1],
                    lat_cyclic_pct: u[2],
                    pedal_pct: u[3],
                    p_deg_s: d(r[0]),
                    q_deg_s: d(r[1]),
                    r_deg_s: d(r[2]),
                    roll_deg: d(e[0]),
                    pitch_deg: d(e[1]),
                    yaw_deg: d(e[2]),
                    climb_m_s: self.climb_rate[k],
                }
            }),
        )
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

//! A flight recording for handling-qualities analysis (pure): time, the four pilot inputs,
//! body rates, Euler attitude and climb rate; read from and written to the CSV columns of
//! `rotorsim simulate --out` (lines starting with `#` are metadata and skipped).

use std::fmt::Write;

/// A time history sampled at a constant step (SI inside: s, %, rad/s, rad, m/s).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Recording {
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

/// A recording that cannot be read; names the file, line and column.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}: {column}: {message}")]
pub struct RecordError {
    /// File name.
    pub file: String,
    /// 1-based line (0: the whole file).
    pub line: usize,
    /// Column name (or "-").
    pub column: String,
    /// What is wrong.
    pub message: String,
}

/// Columns written by [`Recording::to_csv`] and required by [`Recording::parse_csv`] (the
/// `simulate` names); `climb_m_s` is optional on input (derived from `down_m` when absent).
pub const COLUMNS: [&str; 11] = [
    "time_s",
    "collective_pct",
    "lon_cyclic_pct",
    "lat_cyclic_pct",
    "pedal_pct",
    "p_deg_s",
    "q_deg_s",
    "r_deg_s",
    "roll_deg",
    "pitch_deg",
    "yaw_deg",
];

impl Recording {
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

    /// The CSV text (header + one line per sample), in `simulate`'s column names and units.
    pub fn to_csv(&self) -> String {
        let mut s = COLUMNS.join(",");
        s.push_str(",climb_m_s\n");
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

    /// Parses CSV text with a header line naming at least [`COLUMNS`] (any order, extra
    /// columns ignored) and either `climb_m_s` or `down_m`. `file` names the source in errors.
    pub fn parse_csv(text: &str, file: &str) -> Result<Self, RecordError> {
        let err = |line: usize, column: &str, message: String| RecordError {
            file: file.into(),
            line,
            column: column.into(),
            message,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let (hline, header) = lines
            .next()
            .ok_or_else(|| err(0, "-", "no header line (the file is empty)".into()))?;
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let find = |c: &str| names.iter().position(|n| *n == c);
        let mut idx = [0usize; 11];
        for (i, c) in COLUMNS.iter().enumerate() {
            idx[i] = find(c).ok_or_else(|| {
                err(
                    hline,
                    c,
                    format!("missing column (header has: {})", names.join(", ")),
                )
            })?;
        }
        let climb = find("climb_m_s");
        let down = find("down_m");
        if climb.is_none() && down.is_none() {
            return Err(err(
                hline,
                "climb_m_s",
                "missing column: need climb_m_s or down_m".into(),
            ));
        }
        let mut rec = Recording::default();
        let mut downs = Vec::new();
        for (ln, l) in lines {
            let cells: Vec<&str> = l.split(',').map(str::trim).collect();
            if cells.len() != names.len() {
                return Err(err(
                    ln,
                    "-",
                    format!("{} fields, the header has {}", cells.len(), names.len()),
                ));
            }
            let num = |i: usize| -> Result<f64, RecordError> {
                let v: f64 = cells[i]
                    .parse()
                    .map_err(|_| err(ln, names[i], format!("`{}` is not a number", cells[i])))?;
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(err(ln, names[i], format!("`{}` is not finite", cells[i])))
                }
            };
            let v: Vec<f64> = idx.iter().map(|&i| num(i)).collect::<Result<_, _>>()?;
            let r = f64::to_radians;
            let c = match climb {
                Some(i) => num(i)?,
                None => 0.0,
            };
            if let (None, Some(i)) = (climb, down) {
                downs.push(num(i)?);
            }
            if let Some(&last) = rec.time.last()
                && v[0] <= last
            {
                return Err(err(
                    ln,
                    "time_s",
                    format!("time {} does not increase", v[0]),
                ));
            }
            rec.push(
                v[0],
                [v[1], v[2], v[3], v[4]],
                [r(v[5]), r(v[6]), r(v[7])],
                [r(v[8]), r(v[9]), r(v[10])],
                c,
            );
        }
        if rec.len() < 2 {
            return Err(err(0, "-", format!("only {} data lines", rec.len())));
        }
        if rec.dt().is_none() {
            return Err(err(0, "time_s", "the time step is not constant".into()));
        }
        if !downs.is_empty() {
            // ḣ = −d(down)/dt by central differences (one-sided at the ends).
            let n = downs.len();
            for k in 0..n {
                let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
                rec.climb_rate[k] = -(downs[b] - downs[a]) / (rec.time[b] - rec.time[a]);
            }
        }
        Ok(rec)
    }
}

impl Recording {
    /// The analysis channels of a flight recording ([`crate::record`]: `simulate`,
    /// `autopilot`, `fly`): stick inputs, body rates, Euler attitude and climb rate.
    pub fn from_flight(flight: &crate::record::Recording) -> Self {
        let mut r = Recording::default();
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

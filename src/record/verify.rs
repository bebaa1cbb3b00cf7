//! Bit-for-bit verification: a recording re-simulated through a [`Session`] from its first
//! state with its inputs, wind and brakes must reproduce every recorded state exactly.

use crate::model::{Helicopter, State, StepError};
use crate::session::{Session, SessionError, StartCondition};

use super::Recording;

/// Number of values compared by [`state_bits`]: the integrated state, the SAS states, the
/// two inflow warm starts and the time.
pub const N_FIELDS: usize = crate::model::STATE_LEN + crate::model::SAS_STATE_LEN + 3;

/// Names of the values compared by [`state_bits`], in order (recording column names).
pub const FIELD_NAMES: [&str; N_FIELDS] = crate::model::join_names(&[
    &[
        "north_m",
        "east_m",
        "down_m",
        "u_m_s",
        "v_m_s",
        "w_m_s",
        "qw",
        "qx",
        "qy",
        "qz",
        "p_rad_s",
        "q_rad_s",
        "r_rad_s",
        "theta0_rad",
        "theta1s_rad",
        "theta1c_rad",
        "theta0t_rad",
        "pitch_bias_pct",
    ],
    &crate::model::ROTOR_STATE_NAMES,
    &crate::model::SAS_STATE_NAMES,
    &["lambda0_main", "lambda0_tail", "time_s"],
]);

/// The exact bits of every recorded state value, in [`FIELD_NAMES`] order.
pub fn state_bits(s: &State) -> [u64; N_FIELDS] {
    let x = s.to_vector();
    let mut out = [0u64; N_FIELDS];
    for (o, v) in out.iter_mut().zip(
        x.iter()
            .chain(&s.sas.0)
            .chain([s.lambda0_main, s.lambda0_tail, s.time].iter()),
    ) {
        *o = v.to_bits();
    }
    out
}

/// A recording that re-simulates exactly.
#[derive(Debug, Clone)]
pub struct Verified {
    /// The re-simulated states, one per row (the first is the recorded first state).
    pub states: Vec<State>,
}

/// Where a re-simulation leaves the recording.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Divergence {
    /// A state value differs.
    #[error(
        "replay diverges from the recording at t = {time_s} s (row {row}): {field} recorded {recorded} but re-simulated {resimulated}; \
         the model, its parameters or rotorsim's version differ from the run's (use --from-states to render the recorded states)"
    )]
    Field {
        /// Time of the first diverging state (s).
        time_s: f64,
        /// Its 1-based data row.
        row: usize,
        /// The first diverging value's column.
        field: &'static str,
        /// Recorded value.
        recorded: f64,
        /// Re-simulated value.
        resimulated: f64,
    },
    /// The model stopped while re-simulating.
    #[error("re-simulating the step from data row {row}: {}", model_reason(error))]
    Model {
        /// 0-based step.
        step: usize,
        /// 1-based data row whose state and inputs the step started from.
        row: usize,
        /// Why.
        error: StepError,
    },
    /// The session could not be set up (bad step in the header).
    #[error("cannot re-simulate: {0}")]
    Setup(String),
}

/// A step error in a replay's words: nothing is recorded or kept there, and a state the
/// model cannot step from is more likely a damaged row than a diverging model.
fn model_reason(e: &StepError) -> String {
    match e {
        StepError::NonFinite { time } => format!(
            "the re-simulated state is or became non-finite at t = {time:.4} s: the recorded \
             state or inputs there are damaged, or the model differs from the run's"
        ),
        StepError::Envelope(x) => format!(
            "the re-simulated state left the model's validity envelope at t = {:.4} s: {} = \
             {:.4} beyond the limit {:.4}: the recorded state there is damaged, or the model \
             differs from the run's",
            x.time, x.quantity, x.value, x.limit
        ),
        other => other.to_string(),
    }
}

impl Recording {
    /// Re-simulates the recording with `heli` in the airfield of its course, from its first
    /// state with its recorded inputs, wind and brakes, and checks every state bit for bit.
    pub fn verify(&self, heli: &Helicopter) -> Result<Verified, Divergence> {
        let every = self.meta.output_every();
        if every > 1 {
            return Err(Divergence::Setup(format!(
                "the run was recorded every {every} steps (--output-hz); re-simulating it needs every step: record it without --output-hz (replay --from-states draws the recorded rows as they are)"
            )));
        }
        let first = &self.rows[0];
        let scenario = self
            .scenario()
            .map_err(|e| Divergence::Setup(format!("the recorded course: {e}")))?;
        let start = StartCondition::Exact {
            state: Box::new(first.state),
            inputs: first.inputs,
        };
        let mut session = Session::new(heli.clone(), scenario, start)
            .and_then(|s| s.with_dt(self.meta.dt_s))
            .map_err(|e| Divergence::Setup(e.to_string()))?;
        let mut states = Vec::with_capacity(self.rows.len());
        states.push(first.state);
        for (k, pair) in self.rows.windows(2).enumerate() {
            session.set_inputs(pair[0].inputs);
            session.set_wind(pair[0].wind_ned);
            session.set_wheel_brake(pair[0].wheel_brake);
            session.set_engines_failed(pair[0].engines_failed);
            match session.step() {
                Ok(_) => {}
                Err(SessionError::Model(error)) => {
                    return Err(Divergence::Model {
                        step: k,
                        row: k + 1,
                        error,
                    });
                }
                Err(e) => return Err(Divergence::Setup(e.to_string())),
            }
            let s = session.state();
            let (a, b) = (state_bits(s), state_bits(&pair[1].state));
            if let Some(i) = (0..a.len()).find(|&i| a[i] != b[i]) {
                return Err(Divergence::Field {
                    time_s: pair[1].state.time,
                    row: k + 2,
                    field: FIELD_NAMES[i],
                    recorded: f64::from_bits(b[i]),
                    resimulated: f64::from_bits(a[i]),
                });
            }
            states.push(*s);
        }
        Ok(Verified { states })
    }
}

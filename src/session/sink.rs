//! Per-step consumers: the recorder, and any output a host adds (motion cues, network
//! streams, a study's statistics). A new output is a new [`Sink`], not a new loop.

use crate::model::{Environment, Evaluation, Helicopter, PilotInputs, State};

use super::Events;

/// What one fixed step hands every sink: the state at the start of the step, the inputs and
/// environment applied over it, the model evaluated there, and the state it led to.
#[derive(Clone, Copy)]
pub struct StepData<'a> {
    /// The model.
    pub model: &'a Helicopter,
    /// The state at the start of the step (time `state.time`).
    pub state: &'a State,
    /// Inputs applied over the step (clamping happens in the model).
    pub inputs: &'a PilotInputs,
    /// Environment applied over the step (ground, wind, brakes).
    pub env: &'a Environment<'a>,
    /// The model evaluated at `state` (loads, rotor, air data, ẋ).
    pub eval: &'a Evaluation,
    /// MTE phase at `state` (route pilot's or live detector's), or empty.
    pub phase: &'a str,
    /// What the step *into* `state` reported.
    pub events: &'a Events,
    /// The state after the step.
    pub next: &'a State,
    /// Step size (s).
    pub dt: f64,
}

/// A sink's failure: a boxed error with the sink's own message.
pub type SinkError = Box<dyn std::error::Error + Send + Sync + 'static>;

/// A per-step consumer attached to a [`Session`](super::Session).
pub trait Sink {
    /// A short name for error messages (`recorder`, `motion-out`).
    fn name(&self) -> &str;
    /// Called once per fixed step, in attachment order, after the step succeeded.
    fn on_step(&mut self, step: &StepData<'_>) -> Result<(), SinkError>;
    /// Called when the host resets the run to its start ([`Session::reset`](super::Session::reset)):
    /// time starts again (the recorder marks it, so times never silently go backwards).
    fn reset(&mut self) -> Result<(), SinkError> {
        Ok(())
    }
    /// Called once when the run stops early (the model failed or left its validity envelope),
    /// with why; [`Sink::finish`] still follows.
    fn stopped(&mut self, _why: &str) {}
    /// Called when the host ends the session (flush, close). Must keep what was written.
    fn finish(&mut self) -> Result<(), SinkError> {
        Ok(())
    }
}

/// A sink that counts steps into a shared counter (for hosts and tests).
#[derive(Debug, Clone, Default)]
pub struct StepCounter(pub std::sync::Arc<std::sync::atomic::AtomicU64>);

impl StepCounter {
    /// Steps seen so far.
    pub fn count(&self) -> u64 {
        self.0.load(std::sync::atomic::Ordering::Relaxed)
    }
}

impl Sink for StepCounter {
    fn name(&self) -> &str {
        "step counter"
    }

    fn on_step(&mut self, _step: &StepData<'_>) -> Result<(), SinkError> {
        self.0.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        Ok(())
    }
}

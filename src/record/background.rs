//! The recorder on its own thread: the physics thread copies each step's numbers into a
//! reused batch (no formatting, no allocation per row), a writer thread formats and writes
//! them. Shortest round-trip formatting costs about as much as the RK4 step itself, so on a
//! machine with two cores a recorded run takes little longer than an unrecorded one.
//!
//! The file is the one [`Recorder`] writes on the caller's thread, byte for byte.

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, TryRecvError, sync_channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use super::{Recorder, RowValues, row_values};
use crate::session::{Events, Sink, SinkError, StepData};

/// Rows per batch handed to the writer thread (1 s at the default step, as
/// [`FLUSH_EVERY`](super::FLUSH_EVERY)).
pub const BATCH_ROWS: usize = 256;
/// Batches in flight to the writer (with the one being filled, a kill loses at most
/// `(BATCHES_IN_FLIGHT + 2) × BATCH_ROWS` rows more than the synchronous recorder).
const BATCHES_IN_FLIGHT: usize = 2;

/// What the physics thread hands the writer, in order.
#[expect(
    clippy::large_enum_variant,
    reason = "rows are nearly every item; boxing them would allocate per row"
)]
enum Item {
    /// One row's numbers and events, at the current phase.
    Row(RowValues, Events),
    /// The MTE phase from here on.
    Phase(String),
    /// The host reset the run ([`Sink::reset`]).
    Reset,
    /// The run stopped early, why ([`Sink::stopped`]).
    Stopped(String),
    /// The end: write the end marker.
    Finish,
}

/// A [`Recorder`] writing on a thread of its own. A failure of the writer (a full disc, the
/// write limit) reaches the session at the next step after the writer met it, which is up to
/// the batches in flight later than the synchronous recorder's; the rows written and the end
/// marker (`stopped rows=N: why`) are the same.
pub struct BackgroundRecorder {
    wheel_offset: f64,
    batch: Vec<Item>,
    rows_in_batch: usize,
    phase: String,
    to_writer: Option<SyncSender<Vec<Item>>>,
    spare: Receiver<Vec<Item>>,
    writer: Option<JoinHandle<std::io::Result<()>>>,
    /// Set by the writer thread at its first failure (checked every step), with its message.
    writer_failed: Arc<AtomicBool>,
    writer_message: Arc<Mutex<String>>,
    failed: Option<String>,
}

impl std::fmt::Debug for BackgroundRecorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BackgroundRecorder").finish_non_exhaustive()
    }
}

impl BackgroundRecorder {
    /// Moves `rec` (its header already written) onto a writer thread.
    pub fn spawn<W: Write + Send + 'static>(mut rec: Recorder<W>) -> std::io::Result<Self> {
        let wheel_offset = rec.wheel_offset;
        let (to_writer, from_physics) = sync_channel::<Vec<Item>>(BATCHES_IN_FLIGHT);
        let (to_physics, spare) = sync_channel::<Vec<Item>>(BATCHES_IN_FLIGHT + 1);
        let writer_failed = Arc::new(AtomicBool::new(false));
        let writer_message = Arc::new(Mutex::new(String::new()));
        let (flag, message) = (writer_failed.clone(), writer_message.clone());
        let writer = std::thread::Builder::new().name("recorder".into()).spawn(
            move || -> std::io::Result<()> {
                let mut phase = String::new();
                // After the first failure later rows and resets are dropped (the synchronous
                // recorder's session stops at its first); the stop reason and the end marker
                // still go to the file, as the synchronous recorder's do.
                let mut failed = false;
                for mut batch in from_physics {
                    for item in batch.drain(..) {
                        let wrote = match item {
                            Item::Row(..) | Item::Reset if failed => Ok(()),
                            Item::Row(values, events) => rec.write_values(&values, &phase, &events),
                            Item::Phase(p) => {
                                phase = p;
                                Ok(())
                            }
                            Item::Reset => rec.mark_reset(),
                            Item::Stopped(why) => {
                                rec.set_stopped(&why);
                                Ok(())
                            }
                            Item::Finish => return rec.end(),
                        };
                        if let Err(e) = wrote
                            && !failed
                        {
                            failed = true;
                            if let Ok(mut m) = message.lock() {
                                *m = format!("writing the recording failed: {e}");
                            }
                            flag.store(true, Ordering::Release);
                        }
                    }
                    // Back for reuse; the physics thread may already have gone.
                    let _ = to_physics.try_send(batch);
                }
                // The physics side went away without finishing (a panic): keep what was
                // written, with no end marker, so the file reads as cut off.
                rec.flush()
            },
        )?;
        Ok(Self {
            wheel_offset,
            batch: Vec::with_capacity(BATCH_ROWS + 4),
            rows_in_batch: 0,
            phase: String::new(),
            to_writer: Some(to_writer),
            spare,
            writer: Some(writer),
            writer_failed,
            writer_message,
            failed: None,
        })
    }

    /// Hands the batch to the writer; on failure, the writer's own error.
    fn send(&mut self) -> Result<(), SinkError> {
        if let Some(why) = &self.failed {
            return Err(why.clone().into());
        }
        let next = match self.spare.try_recv() {
            Ok(v) => v,
            Err(TryRecvError::Empty | TryRecvError::Disconnected) => {
                Vec::with_capacity(BATCH_ROWS + 4)
            }
        };
        let batch = std::mem::replace(&mut self.batch, next);
        self.rows_in_batch = 0;
        let sent = self.to_writer.as_ref().map(|tx| tx.send(batch));
        match sent {
            Some(Ok(())) => Ok(()),
            _ => Err(self.writer_error().into()),
        }
    }

    /// Ends the writer thread and returns what it failed with, in words.
    fn writer_error(&mut self) -> String {
        self.to_writer = None;
        let why = match self.writer.take().map(JoinHandle::join) {
            Some(Ok(Err(e))) => format!("writing the recording failed: {e}"),
            Some(Err(_)) => "the recorder thread panicked".to_string(),
            Some(Ok(Ok(()))) | None => self
                .failed
                .clone()
                .unwrap_or_else(|| "the recording was already finished".into()),
        };
        self.failed = Some(why.clone());
        why
    }
}

impl Sink for BackgroundRecorder {
    fn name(&self) -> &str {
        "recorder"
    }

    fn on_step(&mut self, d: &StepData<'_>) -> Result<(), SinkError> {
        if self.writer_failed.load(Ordering::Acquire) {
            // The writer thread stays up for the stop reason and the end marker.
            let why = self
                .writer_message
                .lock()
                .map_or_else(|_| "writing the recording failed".into(), |m| m.clone());
            return Err(why.into());
        }
        if d.phase != self.phase {
            self.phase.clear();
            self.phase.push_str(d.phase);
            self.batch.push(Item::Phase(d.phase.to_string()));
        }
        let values = row_values(self.wheel_offset, d.state, d.inputs, d.eval, d.env);
        self.batch.push(Item::Row(values, *d.events));
        self.rows_in_batch += 1;
        if self.rows_in_batch >= BATCH_ROWS {
            self.send()?;
        }
        Ok(())
    }

    fn reset(&mut self) -> Result<(), SinkError> {
        self.batch.push(Item::Reset);
        self.send()
    }

    fn stopped(&mut self, why: &str) {
        self.batch.push(Item::Stopped(why.to_string()));
    }

    fn finish(&mut self) -> Result<(), SinkError> {
        if self.writer.is_none() {
            return match &self.failed {
                Some(why) => Err(why.clone().into()),
                None => Ok(()),
            };
        }
        self.batch.push(Item::Finish);
        self.send()?;
        self.to_writer = None;
        match self.writer.take().map(JoinHandle::join) {
            Some(Ok(Ok(()))) | None => Ok(()),
            Some(Ok(Err(e))) => Err(format!("ending the recording failed: {e}").into()),
            Some(Err(_)) => Err("the recorder thread panicked".into()),
        }
    }
}

impl Drop for BackgroundRecorder {
    /// A session dropped without [`Sink::finish`] (a panic, an early return): the rows taken
    /// so far still reach the file, without an end marker.
    fn drop(&mut self) {
        if let Some(tx) = self.to_writer.take() {
            let batch = std::mem::take(&mut self.batch);
            let _ = tx.send(batch);
            drop(tx);
            if let Some(w) = self.writer.take() {
                let _ = w.join();
            }
        }
    }
}

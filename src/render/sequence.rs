//! Pipelined rendering of many frames to numbered PNG files (maneuver replays).
//!
//! [`FrameWriter`] overlaps the three stages of a frame: while the GPU (on the software
//! adapter: lavapipe's worker threads) draws frame N+1, the caller's thread reads back
//! frame N and a writer thread PNG-encodes and writes frame N−1. Up to
//! [`FrameWriter::IN_FLIGHT`] frames are in flight on the GPU (one readback buffer each)
//! and at most [`FrameWriter::QUEUED`] decoded frames wait for the writer (a bounded
//! channel: a slow disk slows the renderer down instead of filling memory).
//!
//! Every frame is either written or reported: a write error (e.g. a missing or read-only
//! directory) stops the writer and comes back from the next [`FrameWriter::push`] or from
//! [`FrameWriter::finish`] as [`RenderError::WritePng`] naming the path. The files are
//! byte-identical to [`save_png`] of [`Offscreen::render_image`] with the same renderer.
//!
//! [`render_sequence`] is the one-call form:
//!
//! ```no_run
//! use rotorsim::render::{AdapterChoice, Gpu, HelicopterPose, Msaa, Offscreen, SceneSnapshot};
//! use rotorsim::render::sequence::render_sequence;
//! # fn main() -> Result<(), rotorsim::render::RenderError> {
//! let gpu = Gpu::new(AdapterChoice::Auto)?;
//! // MSAA off: reaches 30 frames/s end to end at 640x480 on lavapipe (2 cores).
//! let mut renderer = Offscreen::renderer_with_msaa(&gpu, Msaa::Off);
//! let frames = (0..100).map(|i| {
//!     let pose = HelicopterPose::level([0.0, 0.0, -20.0 - f64::from(i)], 0.0);
//!     (SceneSnapshot::new(pose), format!("out/frame_{i:05}.png").into())
//! });
//! let stats = render_sequence(&gpu, &mut renderer, 640, 480, frames)?;
//! println!("{} frames at {:.1} frames/s", stats.frames, stats.frames_per_second());
//! # Ok(())
//! # }
//! ```
//!
//! [`save_png`]: crate::render::save_png
//! [`Offscreen::render_image`]: crate::render::Offscreen::render_image

use crate::render::gpu::{Gpu, check_size};
use crate::render::offscreen::{
    MapResult, color_target, encode_readback_copy, read_mapped, readback_buffer, request_map,
    save_png,
};
use crate::render::{RenderError, Renderer, SceneSnapshot};
use image::RgbaImage;
use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// What a finished sequence did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SequenceStats {
    /// Frames rendered and written (every frame pushed).
    pub frames: usize,
    /// Wall time from [`FrameWriter::new`] until the last file was written.
    pub elapsed: Duration,
}

impl SequenceStats {
    /// End-to-end throughput (render + readback + PNG encode + write), frames per second.
    pub fn frames_per_second(&self) -> f64 {
        let s = self.elapsed.as_secs_f64();
        if s > 0.0 { self.frames as f64 / s } else { 0.0 }
    }
}

/// A CPU pass applied to a read-back frame on the writer thread before it is encoded
/// (e.g. a HUD burned into replay frames).
pub type Overlay = Box<dyn FnOnce(&mut RgbaImage) + Send>;

/// A frame on the GPU: which readback buffer holds it, where it goes, and its map request.
struct InFlight {
    slot: usize,
    path: PathBuf,
    submission: wgpu::SubmissionIndex,
    mapped: MapResult,
    overlay: Option<Overlay>,
}

impl std::fmt::Debug for InFlight {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("InFlight")
            .field("slot", &self.slot)
            .field("path", &self.path)
            .finish_non_exhaustive()
    }
}

/// What the writer thread receives.
type ToWrite = (RgbaImage, PathBuf, Option<Overlay>);

/// The writer thread's result: frames written, or the first error.
type WriterResult = Result<usize, RenderError>;

/// Renders frames into its own target and writes them as PNG files, pipelined (see the
/// module docs). Create with [`FrameWriter::new`], [`push`](FrameWriter::push) each
/// frame, then call [`finish`](FrameWriter::finish): dropping a writer without `finish`
/// abandons the frames still in flight and any error.
#[derive(Debug)]
pub struct FrameWriter {
    width: u32,
    height: u32,
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    buffers: Vec<wgpu::Buffer>,
    in_flight: VecDeque<InFlight>,
    next_slot: usize,
    pushed: usize,
    to_writer: Option<SyncSender<ToWrite>>,
    writer: Option<JoinHandle<WriterResult>>,
    started: Instant,
    failed: bool,
}

impl FrameWriter {
    /// Frames on the GPU at once (one readback buffer each): 2 keeps the GPU busy while
    /// the previous frame is read back; 3 absorbs jitter between frames.
    pub const IN_FLIGHT: usize = 3;
    /// Read-back frames that may wait for the writer thread before `push` blocks.
    pub const QUEUED: usize = 2;

    /// A writer for `width`×`height` frames; errors if the size is 0 or beyond the device limit.
    pub fn new(gpu: &Gpu, width: u32, height: u32) -> Result<FrameWriter, RenderError> {
        check_size(&gpu.device, width, height)?;
        let texture = color_target(gpu, width, height);
        let view = texture.create_view(&Default::default());
        let buffers = (0..Self::IN_FLIGHT)
            .map(|_| readback_buffer(gpu, width, height))
            .collect();
        let (tx, rx) = sync_channel(Self::QUEUED);
        let writer = std::thread::Builder::new()
            .name("rotorsim png writer".to_owned())
            .spawn(move || write_frames(rx))
            .map_err(|e| RenderError::WritePng {
                path: "<writer thread>".to_owned(),
                reason: format!("cannot start the PNG writer thread: {e}"),
            })?;
        Ok(FrameWriter {
            width,
            height,
            texture,
            view,
            buffers,
            in_flight: VecDeque::with_capacity(Self::IN_FLIGHT),
            next_slot: 0,
            pushed: 0,
            to_writer: Some(tx),
            writer: Some(writer),
            started: Instant::now(),
            failed: false,
        })
    }

    /// Image width (px).
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Image height (px).
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Draw `scene` with `renderer` (one made by [`Offscreen::renderer`] or
    /// [`Offscreen::renderer_with_msaa`]) and queue it to be written to `path` as PNG.
    /// Returns once the frame is submitted; blocks only while [`Self::IN_FLIGHT`] frames
    /// are already on the GPU and the writer is [`Self::QUEUED`] frames behind.
    ///
    /// An error (this frame's or an earlier frame's write) ends the sequence: later calls
    /// fail too.
    ///
    /// [`Offscreen::renderer`]: crate::render::Offscreen::renderer
    /// [`Offscreen::renderer_with_msaa`]: crate::render::Offscreen::renderer_with_msaa
    pub fn push(
        &mut self,
        gpu: &Gpu,
        renderer: &mut Renderer,
        scene: &SceneSnapshot,
        path: impl Into<PathBuf>,
    ) -> Result<(), RenderError> {
        self.push_with_overlay(gpu, renderer, scene, path, None)
    }

    /// As [`Self::push`], with a CPU `overlay` drawn on the frame before it is encoded.
    pub fn push_with_overlay(
        &mut self,
        gpu: &Gpu,
        renderer: &mut Renderer,
        scene: &SceneSnapshot,
        path: impl Into<PathBuf>,
        overlay: Option<Overlay>,
    ) -> Result<(), RenderError> {
        self.check_not_failed()?;
        let result = self.push_inner(gpu, renderer, scene, path.into(), overlay);
        self.fail_on_error(result)
    }

    /// Wait until every pushed frame is written; the first error if any frame was not.
    pub fn finish(mut self, gpu: &Gpu) -> Result<SequenceStats, RenderError> {
        self.check_not_failed()?;
        let drained = (|| {
            while !self.in_flight.is_empty() {
                self.read_oldest(gpu)?;
            }
            Ok(())
        })();
        // Close the channel so the writer ends after the queued frames, then collect it.
        self.to_writer = None;
        let written = self.join_writer();
        drained?;
        let written = written?;
        if written != self.pushed {
            return Err(RenderError::WritePng {
                path: "<sequence>".to_owned(),
                reason: format!("{} frames pushed but {written} written", self.pushed),
            });
        }
        Ok(SequenceStats {
            frames: written,
            elapsed: self.started.elapsed(),
        })
    }

    fn push_inner(
        &mut self,
        gpu: &Gpu,
        renderer: &mut Renderer,
        scene: &SceneSnapshot,
        path: PathBuf,
        overlay: Option<Overlay>,
    ) -> Result<(), RenderError> {
        if self.in_flight.len() >= Self::IN_FLIGHT {
            self.read_oldest(gpu)?;
        }
        let slot = self.next_slot;
        self.next_slot = (slot + 1) % Self::IN_FLIGHT;
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("sequence frame"),
            });
        renderer.encode(
            &gpu.device,
            &gpu.queue,
            &mut encoder,
            scene,
            &self.view,
            self.width,
            self.height,
        )?;
        let buffer = &self.buffers[slot];
        encode_readback_copy(&mut encoder, &self.texture, buffer, self.width, self.height);
        let submission = gpu.queue.submit([encoder.finish()]);
        let mapped = request_map(buffer);
        self.in_flight.push_back(InFlight {
            slot,
            path,
            submission,
            mapped,
            overlay,
        });
        self.pushed += 1;
        Ok(())
    }

    /// Wait for the oldest frame on the GPU, read it back and hand it to the writer.
    fn read_oldest(&mut self, gpu: &Gpu) -> Result<(), RenderError> {
        let Some(frame) = self.in_flight.pop_front() else {
            return Ok(());
        };
        gpu.device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(frame.submission),
                timeout: None,
            })
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let image = read_mapped(
            &self.buffers[frame.slot],
            &frame.mapped,
            self.width,
            self.height,
        )?;
        let sent = self
            .to_writer
            .as_ref()
            .is_some_and(|tx| tx.send((image, frame.path, frame.overlay)).is_ok());
        if sent {
            return Ok(());
        }
        // The writer stopped: it failed on an earlier frame. Report its error.
        self.to_writer = None;
        match self.join_writer() {
            Err(e) => Err(e),
            Ok(_) => Err(RenderError::WritePng {
                path: "<writer thread>".to_owned(),
                reason: "the PNG writer stopped early".to_owned(),
            }),
        }
    }

    fn join_writer(&mut self) -> WriterResult {
        match self.writer.take() {
            Some(handle) => handle.join().unwrap_or_else(|_| {
                Err(RenderError::WritePng {
                    path: "<writer thread>".to_owned(),
                    reason: "the PNG writer thread panicked".to_owned(),
                })
            }),
            None => Err(RenderError::WritePng {
                path: "<writer thread>".to_owned(),
                reason: "the PNG writer already stopped after an earlier error".to_owned(),
            }),
        }
    }

    fn check_not_failed(&self) -> Result<(), RenderError> {
        if self.failed {
            return Err(RenderError::WritePng {
                path: "<sequence>".to_owned(),
                reason: "an earlier frame failed; start a new FrameWriter".to_owned(),
            });
        }
        Ok(())
    }

    fn fail_on_error<T>(&mut self, result: Result<T, RenderError>) -> Result<T, RenderError> {
        if result.is_err() {
            self.failed = true;
            self.in_flight.clear();
            self.to_writer = None;
        }
        result
    }
}

impl Drop for FrameWriter {
    /// Closes the channel and waits for the writer thread to finish the frames it was given
    /// (so no half-written file is left behind); errors are lost: call `finish` to see them.
    fn drop(&mut self) {
        self.to_writer = None;
        if let Some(handle) = self.writer.take() {
            // Errors were the caller's to collect with `finish`.
            let _ = handle.join();
        }
    }
}

/// The writer thread: encode and write frames until the channel closes or a write fails.
fn write_frames(rx: Receiver<ToWrite>) -> WriterResult {
    let mut written = 0;
    for (mut image, path, overlay) in rx {
        if let Some(draw) = overlay {
            draw(&mut image);
        }
        save_png(&image, &path)?;
        written += 1;
    }
    Ok(written)
}

/// Render `frames` (scene, output path) at `width`×`height` with `renderer` and write each
/// as PNG, pipelined with a [`FrameWriter`]. Stops at the first error (a write error
/// names the path); frames already handed to the writer thread are still written.
pub fn render_sequence<I>(
    gpu: &Gpu,
    renderer: &mut Renderer,
    width: u32,
    height: u32,
    frames: I,
) -> Result<SequenceStats, RenderError>
where
    I: IntoIterator<Item = (SceneSnapshot, PathBuf)>,
{
    let mut writer = FrameWriter::new(gpu, width, height)?;
    for (scene, path) in frames {
        writer.push(gpu, renderer, &scene, path)?;
    }
    writer.finish(gpu)
}

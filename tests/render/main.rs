//! render: renderer tests on the software adapter (Mesa lavapipe in CI): golden images,
//! camera math, readback row padding, shader validation, bad input, the pipelined sequence API and the
//! piloted window under Xvfb.

mod camera;
mod cli;
mod common;
mod errors;
mod golden;
mod readback;
mod replay;
mod scenes;
mod sequence;
mod shaders;
mod snapshots;
#[cfg(feature = "window")]
mod window;

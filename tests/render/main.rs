//! render: renderer tests on the software adapter (Mesa lavapipe in CI): golden images,
//! camera math, readback row padding, shader validation and bad input.

mod camera;
mod cli;
mod common;
mod errors;
mod golden;
mod readback;
mod scenes;
mod shaders;
mod snapshots;

//! GPU renderer (feature `render`): one entry point, [`Renderer::render`], draws a [`SceneSnapshot`] into any texture view.
//!
//! Layout: [`scene`] is the plain-data input (no wgpu types); [`frames`] holds the one
//! NED → GPU-world conversion; [`camera`] builds `clip_from_world`; [`gpu`] picks the
//! adapter; the `*_mesh` modules build geometry on the CPU; [`renderer`] owns the
//! pipelines and composes the passes; [`offscreen`] renders to images and PNG files;
//! [`sequence`] renders many frames to PNG files with readback and encoding pipelined.
//!
//! Pass order inside [`Renderer::encode`]: ground (pattern, runway, helipad, shadow)
//! → opaque meshes (environment, course, airframe, blades, force arrows) → sky (only where
//! nothing was drawn) → translucent rotor discs, all in one pass (MSAA 4× resolved into
//! the target by default; see [`Msaa`]). An overlay pass (HUD, text) is added later by
//! encoding after [`Renderer::encode`] into the same encoder with `LoadOp::Load` on the
//! resolved target.

pub mod airframe_mesh;
pub mod camera;
pub mod environment_mesh;
mod error;
pub mod force_mesh;
pub mod frames;
mod from_dynamics;
pub mod gpu;
pub mod instruments;
pub mod mesh;
pub mod offscreen;
pub mod overlay;
pub mod renderer;
pub mod rotor_mesh;
pub mod scene;
pub mod sequence;
pub mod shaders;
#[cfg(feature = "window")]
pub mod window;

pub use camera::Camera;
pub use error::RenderError;
pub use from_dynamics::{helicopter_pose, scene_of};
pub use gpu::{AdapterChoice, Gpu};
pub use offscreen::{Msaa, Offscreen, render_to_image, save_png};
pub use renderer::Renderer;
pub use scene::{CameraKind, Component, ForceArrow, HelicopterPose, RotorState, SceneSnapshot};
pub use sequence::{FrameWriter, SequenceStats, render_sequence};

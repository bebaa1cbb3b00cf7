//! `RenderError`: everything that can go wrong in the renderer, with what to do about it.

/// Renderer errors. Each message says what the user can do.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No adapter of the requested kind exists.
    #[error("{}", no_adapter(wanted, seen))]
    NoAdapter {
        /// What was asked for.
        wanted: String,
        /// Adapters that exist, as "name (type, backend)", or "none".
        seen: String,
    },
    /// The adapter refused to create a device.
    #[error(
        "the graphics adapter '{adapter}' could not create a device: {reason}; try ROTORSIM_ADAPTER=software"
    )]
    Device {
        /// Adapter name.
        adapter: String,
        /// wgpu's reason.
        reason: String,
    },
    /// An unknown adapter name (CLI or ROTORSIM_ADAPTER).
    #[error("unknown adapter '{0}'; valid names: auto, gpu, software")]
    UnknownAdapter(String),
    /// The window or its drawing surface could not be made.
    #[error("{0}")]
    Window(String),
    /// An unknown camera name.
    #[error("unknown camera '{0}'; valid names: chase, cockpit, ground")]
    UnknownCamera(String),
    /// Width or height is zero or beyond what the device supports.
    #[error(
        "image size {width}x{height} is not supported: width and height must be 1..={max} on this adapter"
    )]
    InvalidSize {
        /// Requested width (px).
        width: u32,
        /// Requested height (px).
        height: u32,
        /// The device's `max_texture_dimension_2d`.
        max: u32,
    },
    /// More pixels than a frame may have (colour, depth, MSAA and readback must fit memory).
    #[error(
        "image size {width}x{height} is {megapixels:.1} megapixels: at most {max_megapixels:.1} (7680x4320) are rendered; make it smaller"
    )]
    TooManyPixels {
        /// Requested width (px).
        width: u32,
        /// Requested height (px).
        height: u32,
        /// Its size (Mpx).
        megapixels: f64,
        /// The limit (Mpx).
        max_megapixels: f64,
    },
    /// Reading the rendered image back from the GPU failed.
    #[error("reading the frame back from the GPU failed: {0}")]
    Readback(String),
    /// The PNG could not be written.
    #[error("cannot write PNG {path}: {reason} (check that the directory exists and is writable)")]
    WritePng {
        /// The output path.
        path: String,
        /// Why.
        reason: String,
    },
}

/// What to do when no adapter of the kind asked for exists: a hardware GPU asked for on a
/// machine with only the software one is a choice to change, not an install.
fn no_adapter(wanted: &str, seen: &str) -> String {
    let what = if wanted == "gpu" && seen.contains("Cpu") {
        "the software (CPU) adapter is there: use --adapter software (or ROTORSIM_ADAPTER=software)"
            .to_string()
    } else {
        "for the software (CPU) renderer install Mesa lavapipe: `apt-get install \
         mesa-vulkan-drivers libvulkan1`; or choose another adapter with --adapter (or \
         ROTORSIM_ADAPTER) auto|gpu|software"
            .to_string()
    };
    format!("no {wanted} graphics adapter found (adapters seen: {seen}); {what}")
}

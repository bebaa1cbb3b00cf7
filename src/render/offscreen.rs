//! Off-screen rendering: `Offscreen` keeps the target and readback buffer for repeated frames; PNG output.
//!
//! Readback rows are padded to [`wgpu::COPY_BYTES_PER_ROW_ALIGNMENT`] (256 bytes) by the
//! copy; [`unpad_rows`] strips the padding.

use crate::render::gpu::{Gpu, check_size};
use crate::render::{RenderError, Renderer, SceneSnapshot};
use image::RgbaImage;
use std::path::Path;

/// Colour format of off-screen images: sRGB-encoded 8-bit RGBA (shaders output linear).
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// MSAA samples used off-screen by [`Offscreen::renderer`] (see [`Msaa`]).
pub const OFFSCREEN_SAMPLES: u32 = 4;

/// Multisample anti-aliasing of off-screen frames: the sample-count option.
///
/// On the software adapter (lavapipe) `X4` costs about 2.3× the CPU time of `Off` per
/// frame (640×480: ~85 vs ~37 ms of CPU over both cores). The fragment shaders run once
/// per pixel either way; the extra cost is lavapipe's per-sample rasterisation, depth test
/// and colour write (the full-screen ground and sky dominate) plus the clear and resolve
/// of the 4-sample targets. With 2 cores only `Off` reaches 30 frames/s end to end
/// (render, readback, PNG, file) through [`crate::render::sequence`]; use `X4` for stills
/// and golden images, or on a real GPU where it is nearly free.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Msaa {
    /// One sample per pixel: aliased edges, fastest.
    Off,
    /// Four samples per pixel, resolved into the target (`Msaa::default()`: what
    /// [`Offscreen::renderer`] and the stills use; `replay` defaults to `off`).
    #[default]
    X4,
}

impl Msaa {
    /// The MSAA sample count: 1 or 4.
    pub fn sample_count(self) -> u32 {
        match self {
            Msaa::Off => 1,
            Msaa::X4 => 4,
        }
    }
}

/// Bytes per readback row for `width` RGBA8 pixels, rounded up to the copy alignment.
pub fn padded_bytes_per_row(width: u32) -> u32 {
    let unpadded = width * 4;
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    unpadded.div_ceil(align) * align
}

/// Copy `height` rows of `width` RGBA8 pixels out of a buffer whose rows are `padded_bpr` bytes.
pub fn unpad_rows(padded: &[u8], width: u32, height: u32, padded_bpr: u32) -> Vec<u8> {
    let row = width as usize * 4;
    if padded_bpr as usize == row {
        // No padding (width a multiple of 64 px, e.g. 640 or 1280): one copy.
        return padded[..row * height as usize].to_vec();
    }
    let mut out = Vec::with_capacity(row * height as usize);
    for r in 0..height as usize {
        let start = r * padded_bpr as usize;
        out.extend_from_slice(&padded[start..start + row]);
    }
    out
}

/// A reusable off-screen target (resolved colour texture) and readback buffer of one size.
#[derive(Debug)]
pub struct Offscreen {
    width: u32,
    height: u32,
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    readback: wgpu::Buffer,
}

impl Offscreen {
    /// A `width`×`height` target; errors if the size is 0 or beyond the device limit.
    pub fn new(gpu: &Gpu, width: u32, height: u32) -> Result<Offscreen, RenderError> {
        check_size(&gpu.device, width, height)?;
        let texture = color_target(gpu, width, height);
        let view = texture.create_view(&Default::default());
        let readback = readback_buffer(gpu, width, height);
        Ok(Offscreen {
            width,
            height,
            texture,
            view,
            readback,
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

    /// The colour target (e.g. to record overlay passes after [`Renderer::encode`]).
    pub fn view(&self) -> &wgpu::TextureView {
        &self.view
    }

    /// A renderer whose pipelines match this target's format and sample count.
    pub fn renderer(gpu: &Gpu) -> Renderer {
        Offscreen::renderer_with_msaa(gpu, Msaa::default())
    }

    /// As [`Offscreen::renderer`] with a chosen anti-aliasing ([`Msaa::Off`] is about twice
    /// as fast on the software adapter, for long replays where speed beats edge quality).
    pub fn renderer_with_msaa(gpu: &Gpu, msaa: Msaa) -> Renderer {
        Renderer::new(
            &gpu.device,
            &gpu.queue,
            OFFSCREEN_FORMAT,
            msaa.sample_count(),
        )
    }

    /// Draw `scene` and wait until the GPU has finished (no readback).
    pub fn render(
        &mut self,
        gpu: &Gpu,
        renderer: &mut Renderer,
        scene: &SceneSnapshot,
    ) -> Result<(), RenderError> {
        renderer.render(
            &gpu.device,
            &gpu.queue,
            scene,
            &self.view,
            self.width,
            self.height,
        )?;
        gpu.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        Ok(())
    }

    /// Draw `scene` and read it back as an image.
    pub fn render_image(
        &mut self,
        gpu: &Gpu,
        renderer: &mut Renderer,
        scene: &SceneSnapshot,
    ) -> Result<RgbaImage, RenderError> {
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("offscreen frame"),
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
        encode_readback_copy(
            &mut encoder,
            &self.texture,
            &self.readback,
            self.width,
            self.height,
        );
        gpu.queue.submit([encoder.finish()]);
        let rx = request_map(&self.readback);
        gpu.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        read_mapped(&self.readback, &rx, self.width, self.height)
    }
}

/// The single-sample colour texture frames are resolved into and copied from.
pub(crate) fn color_target(gpu: &Gpu, width: u32, height: u32) -> wgpu::Texture {
    gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("offscreen colour"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: OFFSCREEN_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

/// A mappable buffer holding one padded `width`×`height` frame.
pub(crate) fn readback_buffer(gpu: &Gpu, width: u32, height: u32) -> wgpu::Buffer {
    gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: u64::from(padded_bytes_per_row(width)) * u64::from(height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    })
}

/// Record the copy of `texture` into `buffer` (rows padded to the copy alignment).
pub(crate) fn encode_readback_copy(
    encoder: &mut wgpu::CommandEncoder,
    texture: &wgpu::Texture,
    buffer: &wgpu::Buffer,
    width: u32,
    height: u32,
) {
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded_bytes_per_row(width)),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
}

/// The outcome of a `map_async` request, delivered when the device is polled.
pub(crate) type MapResult = std::sync::mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>;

/// Ask for `buffer` to be mapped for reading once the GPU work writing it is done (call
/// after submitting that work).
pub(crate) fn request_map(buffer: &wgpu::Buffer) -> MapResult {
    let (tx, rx) = std::sync::mpsc::channel();
    buffer.slice(..).map_async(wgpu::MapMode::Read, move |r| {
        // The receiver waits in `read_mapped`; a send error only means it gave up.
        let _ = tx.send(r);
    });
    rx
}

/// The image in a buffer whose mapping `rx` reports (the device must have been polled
/// past the submission that wrote it); unmaps the buffer.
pub(crate) fn read_mapped(
    buffer: &wgpu::Buffer,
    rx: &MapResult,
    width: u32,
    height: u32,
) -> Result<RgbaImage, RenderError> {
    rx.recv()
        .map_err(|e| RenderError::Readback(e.to_string()))?
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    let pixels = {
        let view = buffer
            .slice(..)
            .get_mapped_range()
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        unpad_rows(&view, width, height, padded_bytes_per_row(width))
    };
    buffer.unmap();
    RgbaImage::from_raw(width, height, pixels)
        .ok_or_else(|| RenderError::Readback("pixel buffer has the wrong length".to_owned()))
}

/// Render one scene to an image (creates the pipelines and target each call: for one-off
/// images; for many frames keep a [`Renderer`] and an [`Offscreen`]).
pub fn render_to_image(
    gpu: &Gpu,
    scene: &SceneSnapshot,
    width: u32,
    height: u32,
) -> Result<RgbaImage, RenderError> {
    let mut offscreen = Offscreen::new(gpu, width, height)?;
    let mut renderer = Offscreen::renderer(gpu);
    offscreen.render_image(gpu, &mut renderer, scene)
}

/// PNG bytes of an image (fast compression: replay writes thousands of frames).
///
/// Lossless; deflate is `fdeflate`'s ultra-fast mode with the `Sub` row filter: at
/// 640×480 about 2.2 ms per frame and ~136 KiB, as small as the adaptive filter (3.6 ms)
/// and half the size of `Up` (2.9 ms, 275 KiB); no compression is slower to write
/// (1.2 MB a frame).
pub fn encode_png(img: &RgbaImage) -> Result<Vec<u8>, RenderError> {
    let mut bytes = Vec::new();
    write_png(img, &mut bytes).map_err(|reason| RenderError::WritePng {
        path: "<memory>".to_owned(),
        reason,
    })?;
    Ok(bytes)
}

fn write_png(img: &RgbaImage, w: impl std::io::Write) -> Result<(), String> {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    let encoder = PngEncoder::new_with_quality(w, CompressionType::Fast, FilterType::Sub);
    img.write_with_encoder(encoder).map_err(|e| e.to_string())
}

/// Write an image as PNG; errors name the path.
pub fn save_png(img: &RgbaImage, path: &Path) -> Result<(), RenderError> {
    let err = |reason: String| RenderError::WritePng {
        path: path.display().to_string(),
        reason,
    };
    // Encoded in memory, then written whole (a `.partial` renamed into place): a killed run
    // never leaves a half PNG under the frame's name.
    let mut bytes = Vec::new();
    write_png(img, &mut bytes).map_err(err)?;
    crate::io::files::write_whole(path, &bytes).map_err(|e| err(e.to_string()))
}

//! The piloted window's drawing (feature `window`): a winit window with a wgpu surface, the
//! scene and the translucent HUD overlay drawn into it each frame, and screenshots through
//! the off-screen path (same renderer entry point).

use std::sync::Arc;

use winit::event_loop::ActiveEventLoop;
use winit::window::Window;

use crate::render::overlay::HudOverlay;
use crate::render::{AdapterChoice, Gpu, Msaa, Offscreen, RenderError, Renderer, SceneSnapshot};
use crate::viz::hud::HudFrame;
use crate::viz::plot::Canvas;

/// Window, surface and GPU state.
pub struct WindowGraphics {
    /// The window.
    pub window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    gpu: Gpu,
    renderer: Renderer,
    overlay: HudOverlay,
    canvas: Canvas,
}

impl std::fmt::Debug for WindowGraphics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WindowGraphics")
            .field("size", &(self.config.width, self.config.height))
            .finish_non_exhaustive()
    }
}

impl WindowGraphics {
    /// Opens a `width`×`height` window on `choice`'s adapter, with or without vertical sync.
    /// MSAA 4× on a real GPU; none on the software adapter (twice the frame rate).
    pub fn new(
        el: &ActiveEventLoop,
        width: u32,
        height: u32,
        choice: AdapterChoice,
        vsync: bool,
    ) -> Result<Self, RenderError> {
        let attrs = Window::default_attributes()
            .with_title("rotorsim - UH-60A")
            .with_inner_size(winit::dpi::PhysicalSize::new(width, height));
        let window = Arc::new(
            el.create_window(attrs)
                .map_err(|e| RenderError::Window(format!("creating the window: {e}")))?,
        );
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(
                Box::new(el.owned_display_handle()),
            ));
        let surface = instance.create_surface(window.clone()).map_err(|e| {
            RenderError::Window(format!("creating the window's drawing surface: {e}"))
        })?;
        let gpu = Gpu::with_instance(choice, instance, Some(&surface))?;
        let caps = surface.get_capabilities(&gpu.adapter);
        let format = caps
            .formats
            .iter()
            .copied()
            .find(wgpu::TextureFormat::is_srgb)
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| RenderError::Window("the surface offers no colour format".into()))?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: if !vsync {
                wgpu::PresentMode::AutoNoVsync
            } else {
                wgpu::PresentMode::AutoVsync
            },
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&gpu.device, &config);
        // MSAA 4× on a real GPU; none on the software adapter (twice the frame rate).
        let samples = if gpu.is_software() { 1 } else { 4 };
        let renderer = Renderer::new(&gpu.device, &gpu.queue, format, samples);
        let overlay = HudOverlay::new(&gpu.device, format);
        Ok(Self {
            window,
            surface,
            config,
            gpu,
            renderer,
            overlay,
            canvas: Canvas::new(1, 1, [0, 0, 0, 0]),
        })
    }

    /// Size (px) and adapter, for the start-up line.
    pub fn describe(&self) -> String {
        format!(
            "window {}x{} on {}",
            self.config.width,
            self.config.height,
            self.gpu.adapter_info()
        )
    }

    /// Follows a window resize.
    pub fn resize(&mut self, width: u32, height: u32) {
        if width > 0 && height > 0 {
            self.config.width = width;
            self.config.height = height;
            self.surface.configure(&self.gpu.device, &self.config);
        }
    }

    /// Draws `scene` with `hud` over it and presents; `false` when no frame was available
    /// (occluded, timed out or reconfigured).
    pub fn present(&mut self, scene: &SceneSnapshot, hud: &HudFrame) -> Result<bool, RenderError> {
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f)
            | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(false);
            }
            _ => {
                self.surface.configure(&self.gpu.device, &self.config);
                return Ok(false);
            }
        };
        let view = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        // One transparent HUD canvas, reused while the window keeps its size.
        if self.canvas.width != self.config.width || self.canvas.height != self.config.height {
            self.canvas = Canvas::new(self.config.width, self.config.height, [0, 0, 0, 0]);
        } else {
            self.canvas.pixels.fill(0);
        }
        crate::viz::hud::draw(&mut self.canvas, hud);
        self.overlay
            .upload(&self.gpu.device, &self.gpu.queue, &self.canvas);
        let mut enc = self
            .gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("window"),
            });
        self.renderer.encode(
            &self.gpu.device,
            &self.gpu.queue,
            &mut enc,
            scene,
            &view,
            self.config.width,
            self.config.height,
        )?;
        self.overlay.encode(&mut enc, &view);
        self.gpu.queue.submit([enc.finish()]);
        self.window.pre_present_notify();
        self.gpu.queue.present(frame);
        Ok(true)
    }

    /// The current frame through the off-screen path with the HUD burned in, as a PNG.
    pub fn screenshot(
        &self,
        path: &std::path::Path,
        scene: &SceneSnapshot,
        hud: &HudFrame,
    ) -> Result<(), RenderError> {
        let mut off = Offscreen::new(&self.gpu, self.config.width, self.config.height)?;
        let mut r = Offscreen::renderer_with_msaa(&self.gpu, Msaa::Off);
        let img = off.render_image(&self.gpu, &mut r, scene)?;
        let (w, h) = img.dimensions();
        let mut c = Canvas {
            width: w,
            height: h,
            pixels: img.into_raw(),
        };
        crate::viz::hud::draw(&mut c, hud);
        let img = image::RgbaImage::from_raw(w, h, c.pixels)
            .ok_or_else(|| RenderError::Window("screenshot buffer".into()))?;
        crate::render::save_png(&img, path)?;
        Ok(())
    }
}

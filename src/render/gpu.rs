//! Adapter and device selection: a real GPU when there is one, else the software (CPU) adapter.

use crate::render::RenderError;
use std::fmt;
use std::str::FromStr;

/// Environment variable that overrides [`AdapterChoice::Auto`]: `auto`, `gpu` or `software`.
pub const ADAPTER_ENV: &str = "ROTORSIM_ADAPTER";

/// Which kind of adapter to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AdapterChoice {
    /// A real GPU if there is one, else the software adapter; `ROTORSIM_ADAPTER` overrides.
    #[default]
    Auto,
    /// A real (discrete, integrated or virtual) GPU only.
    Gpu,
    /// The software (CPU) adapter only, e.g. Mesa lavapipe: reproducible images for tests.
    Software,
}

impl FromStr for AdapterChoice {
    type Err = RenderError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "auto" => Ok(AdapterChoice::Auto),
            "gpu" => Ok(AdapterChoice::Gpu),
            "software" | "cpu" => Ok(AdapterChoice::Software),
            _ => Err(RenderError::UnknownAdapter(s.to_owned())),
        }
    }
}

impl fmt::Display for AdapterChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            AdapterChoice::Auto => "auto",
            AdapterChoice::Gpu => "gpu",
            AdapterChoice::Software => "software",
        })
    }
}

impl AdapterChoice {
    /// `Auto` replaced by `ROTORSIM_ADAPTER` when that is set (an invalid value is an error).
    pub fn resolve_env(self) -> Result<AdapterChoice, RenderError> {
        match (self, std::env::var(ADAPTER_ENV)) {
            (AdapterChoice::Auto, Ok(v)) if !v.trim().is_empty() => v.parse(),
            (choice, _) => Ok(choice),
        }
    }

    /// The CLI's `--adapter`: the choice given, else `ROTORSIM_ADAPTER`, else auto.
    pub fn or_env(choice: Option<AdapterChoice>) -> Result<AdapterChoice, RenderError> {
        choice.map_or_else(|| AdapterChoice::Auto.resolve_env(), Ok)
    }
}

/// The wgpu instance, adapter, device and queue.
#[derive(Debug)]
pub struct Gpu {
    /// The instance (needed later to create a window surface).
    pub instance: wgpu::Instance,
    /// The chosen adapter.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
}

fn is_software(info: &wgpu::AdapterInfo) -> bool {
    info.device_type == wgpu::DeviceType::Cpu
}

fn is_real_gpu(info: &wgpu::AdapterInfo) -> bool {
    matches!(
        info.device_type,
        wgpu::DeviceType::DiscreteGpu
            | wgpu::DeviceType::IntegratedGpu
            | wgpu::DeviceType::VirtualGpu
    )
}

fn gpu_rank(info: &wgpu::AdapterInfo) -> u8 {
    match info.device_type {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        _ => 3,
    }
}

impl Gpu {
    /// Pick an adapter and create a device (blocking).
    pub fn new(choice: AdapterChoice) -> Result<Gpu, RenderError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        Self::with_instance(choice, instance, None)
    }

    /// As [`Gpu::new`] on a given `instance`, keeping only adapters that can present to
    /// `surface` when one is given (the window).
    pub fn with_instance(
        choice: AdapterChoice,
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Gpu, RenderError> {
        let choice = choice.resolve_env()?;
        let mut adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
        if let Some(surface) = surface {
            adapters.retain(|a| a.is_surface_supported(surface));
        }
        // Prefer the primary backends (Vulkan/Metal/DX12) over GL for the same device.
        adapters.sort_by_key(|a| {
            let info = a.get_info();
            (gpu_rank(&info), info.backend == wgpu::Backend::Gl)
        });
        let seen = if adapters.is_empty() {
            "none".to_owned()
        } else {
            adapters
                .iter()
                .map(|a| {
                    let i = a.get_info();
                    format!("{} ({:?}, {:?})", i.name, i.device_type, i.backend)
                })
                .collect::<Vec<_>>()
                .join("; ")
        };
        let pick = |want: fn(&wgpu::AdapterInfo) -> bool| {
            adapters.iter().position(|a| want(&a.get_info()))
        };
        let index = match choice {
            AdapterChoice::Gpu => pick(is_real_gpu),
            AdapterChoice::Software => pick(is_software),
            AdapterChoice::Auto => pick(is_real_gpu).or_else(|| pick(is_software)).or(
                // Anything else (e.g. `Other`) rather than nothing.
                if adapters.is_empty() { None } else { Some(0) },
            ),
        };
        let Some(index) = index else {
            return Err(RenderError::NoAdapter {
                wanted: choice.to_string(),
                seen,
            });
        };
        let adapter = adapters.swap_remove(index);
        let info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("rotorsim"),
            required_features: wgpu::Features::empty(),
            required_limits: adapter.limits(),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device {
            adapter: info.name.clone(),
            reason: e.to_string(),
        })?;
        Ok(Gpu {
            instance,
            adapter,
            device,
            queue,
        })
    }

    /// "name (device type, backend)", e.g. `llvmpipe (LLVM 15.0.6, 256 bits) (Cpu, Vulkan)`.
    pub fn adapter_info(&self) -> String {
        let i = self.adapter.get_info();
        format!("{} ({:?}, {:?})", i.name, i.device_type, i.backend)
    }

    /// True when running on a software (CPU) adapter.
    pub fn is_software(&self) -> bool {
        is_software(&self.adapter.get_info())
    }

    /// Check an image size against the device; `InvalidSize` names the limit.
    pub fn check_size(&self, width: u32, height: u32) -> Result<(), RenderError> {
        check_size(&self.device, width, height)
    }
}

/// Most pixels a frame may have: 8K UHD (7680×4320), about 1.3 GB of frame memory at 40 bytes
/// per pixel (4× MSAA colour and depth, resolve, readback). 12000×12000 aborted inside wgpu
/// (out of memory) on lavapipe here, where an error is wanted.
pub const MAX_PIXELS: u64 = 7680 * 4320;

/// Width and height must be 1..=`max_texture_dimension_2d`, and at most [`MAX_PIXELS`] in all.
pub fn check_size(device: &wgpu::Device, width: u32, height: u32) -> Result<(), RenderError> {
    let max = device.limits().max_texture_dimension_2d;
    if width == 0 || height == 0 || width > max || height > max {
        return Err(RenderError::InvalidSize { width, height, max });
    }
    let pixels = u64::from(width) * u64::from(height);
    if pixels > MAX_PIXELS {
        return Err(RenderError::TooManyPixels {
            width,
            height,
            megapixels: pixels as f64 / 1e6,
            max_megapixels: MAX_PIXELS as f64 / 1e6,
        });
    }
    Ok(())
}

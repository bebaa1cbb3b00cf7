//! The cockpit instrument panel on the GPU: the CPU-drawn gauge atlas
//! ([`crate::viz::instruments`]) uploaded as a texture each cockpit frame and mapped onto the
//! six instrument faces of the cockpit mesh, drawn in the scene pass (depth-tested, MSAA) with
//! the body's model transform.

use glam::DVec3;

use crate::render::airframe_mesh::{INSTRUMENT_HALF_M, instrument_face_centre};
use crate::render::mesh::Vertex;
use crate::render::overlay::{texture_group, texture_layout};
use crate::render::shaders;
use crate::viz::instruments::{CELL, GRID, InstrumentReadings, PanelPainter};

/// The panel pipeline, its atlas texture and the six textured quads.
#[derive(Debug)]
pub struct InstrumentPanel {
    pipeline: wgpu::RenderPipeline,
    texture: wgpu::Texture,
    group: wgpu::BindGroup,
    quads: wgpu::Buffer,
    count: u32,
    painter: PanelPainter,
}

/// The six quads in body axes, with the atlas uv in the vertex colour's x and y.
pub fn panel_vertices() -> Vec<Vertex> {
    let mut v = Vec::new();
    let h = INSTRUMENT_HALF_M;
    for row in 0..GRID.1 {
        for col in 0..GRID.0 {
            let c = instrument_face_centre(col, row);
            // Looking forward (+x): y is to the right, z down; the atlas runs the same way.
            let corner = |dy: f64, dz: f64| c + DVec3::new(0.0, dy * h, dz * h);
            let uv = |dy: f64, dz: f64| {
                [
                    ((f64::from(col) + 0.5 + 0.5 * dy) / f64::from(GRID.0)) as f32,
                    ((f64::from(row) + 0.5 + 0.5 * dz) / f64::from(GRID.1)) as f32,
                ]
            };
            for (dy, dz) in [
                (-1.0, -1.0),
                (1.0, -1.0),
                (1.0, 1.0),
                (-1.0, -1.0),
                (1.0, 1.0),
                (-1.0, 1.0),
            ] {
                let p = corner(dy, dz);
                let [u, w] = uv(dy, dz);
                v.push(Vertex {
                    position: [p.x as f32, p.y as f32, p.z as f32],
                    normal: [-1.0, 0.0, 0.0],
                    color: [u, w, 0.0, 1.0],
                });
            }
        }
    }
    v
}

impl InstrumentPanel {
    /// Pipeline for the scene pass (`color_format`, `sample_count`, the scene's globals and
    /// model bind-group layouts).
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        color_format: wgpu::TextureFormat,
        sample_count: u32,
        layouts: (&wgpu::BindGroupLayout, &wgpu::BindGroupLayout),
        depth_format: wgpu::TextureFormat,
    ) -> Self {
        let module = shaders::module(device, "instruments.wgsl");
        let tex_layout = texture_layout(device, "instruments");
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("instruments"),
            bind_group_layouts: &[Some(layouts.0), Some(layouts.1), Some(&tex_layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("instruments"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_panel"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &Vertex::ATTRIBUTES,
                })],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: depth_format,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Greater),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState {
                count: sample_count,
                mask: !0,
                alpha_to_coverage_enabled: false,
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_panel"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: color_format,
                    blend: Some(wgpu::BlendState::REPLACE),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let size = wgpu::Extent3d {
            width: CELL * GRID.0,
            height: CELL * GRID.1,
            depth_or_array_layers: 1,
        };
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("instruments"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8UnormSrgb,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("instruments"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let group = texture_group(device, "instruments", &tex_layout, &view, &sampler);
        let vertices = panel_vertices();
        let bytes: &[u8] = bytemuck::cast_slice(&vertices);
        let quads = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("instrument quads"),
            size: bytes.len() as u64,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        queue.write_buffer(&quads, 0, bytes);
        Self {
            pipeline,
            texture,
            group,
            quads,
            count: vertices.len() as u32,
            painter: PanelPainter::new(),
        }
    }

    /// Draws the gauges of `r` into the atlas (before the scene pass).
    pub fn upload(&mut self, queue: &wgpu::Queue, r: &InstrumentReadings) {
        let canvas = self.painter.paint(r);
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &self.texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            &canvas.pixels,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * canvas.width),
                rows_per_image: Some(canvas.height),
            },
            wgpu::Extent3d {
                width: canvas.width,
                height: canvas.height,
                depth_or_array_layers: 1,
            },
        );
    }

    /// Draws the six gauges (globals and the body's model slot already bound). Leaves its
    /// pipeline set: the caller sets the next one.
    pub fn draw<'a>(&'a self, pass: &mut wgpu::RenderPass<'a>) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(2, &self.group, &[]);
        pass.set_vertex_buffer(0, self.quads.slice(..));
        pass.draw(0..self.count, 0..1);
    }
}

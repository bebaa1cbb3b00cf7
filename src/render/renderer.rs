//! `Renderer`: pipelines, per-frame buffers and the pass composition behind the single entry point.

use crate::render::RenderError;
use crate::render::airframe_mesh::{self, MAIN_ROTOR_RADIUS_M, WHEEL_BOTTOM_BELOW_CG_M};
use crate::render::camera::Camera;
use crate::render::environment_mesh::{self, REFERENCE_SEED};
use crate::render::force_mesh;
use crate::render::frames::{GPU_FROM_NED, gpu_from_body, gpu_from_ned_mat4, heading_rad};
use crate::render::gpu::check_size;
use crate::render::instruments::InstrumentPanel;
use crate::render::mesh::{MeshBuilder, Vertex};
use crate::render::rotor_mesh;
use crate::render::scene::{CameraKind, SceneSnapshot};
use crate::render::shaders;
use crate::world::course::Course;
use bytemuck::{Pod, Zeroable};
use glam::{DMat4, DVec3};

/// Sun azimuth (deg clockwise from north): from the south-south-west, shadows fall north-north-east.
pub const SUN_AZIMUTH_DEG: f64 = 210.0;
/// Sun elevation above the horizon (deg).
pub const SUN_ELEVATION_DEG: f64 = 55.0;
/// Haze density (1/m): about 1/3 of the contrast is gone at 1.2 km.
pub const HAZE_PER_M: f64 = 1.0 / 3000.0;
/// Depth buffer format (reverse-Z).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

const SKY_ZENITH: [f32; 4] = [0.10, 0.25, 0.62, 1.0];
const SKY_HORIZON: [f32; 4] = [0.58, 0.68, 0.80, 1.0];
const MODEL_STRIDE: u64 = 256;

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct Globals {
    clip_from_world: [[f32; 4]; 4],
    world_from_clip: [[f32; 4]; 4],
    world_from_ned: [[f32; 4]; 4],
    eye_world: [f32; 4],
    sun_dir: [f32; 4],
    sun_color: [f32; 4],
    sky_zenith: [f32; 4],
    sky_horizon: [f32; 4],
    fog: [f32; 4],
    shadow_center: [f32; 4],
    shadow_shape: [f32; 4],
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct ModelUniform {
    world_from_model: [[f32; 4]; 4],
    params: [f32; 4],
}

/// Model-uniform slots (dynamic offsets into one buffer).
#[derive(Debug, Clone, Copy)]
enum Slot {
    World = 0,
    Body = 1,
    Arrows = 2,
}

#[derive(Debug)]
struct GpuMesh {
    buffer: wgpu::Buffer,
    count: u32,
    capacity_bytes: u64,
}

impl GpuMesh {
    fn new(device: &wgpu::Device, label: &str, capacity_bytes: u64) -> Self {
        let capacity_bytes = capacity_bytes.max(1024);
        GpuMesh {
            buffer: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: capacity_bytes,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            count: 0,
            capacity_bytes,
        }
    }

    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, mesh: &MeshBuilder) {
        let bytes: &[u8] = bytemuck::cast_slice(&mesh.vertices);
        if bytes.len() as u64 > self.capacity_bytes {
            *self = GpuMesh::new(device, "mesh", (bytes.len() as u64).next_power_of_two());
        }
        if !bytes.is_empty() {
            queue.write_buffer(&self.buffer, 0, bytes);
        }
        self.count = mesh.vertices.len() as u32;
    }

    fn draw<'a>(&'a self, pass: &mut wgpu::RenderPass<'a>) {
        if self.count > 0 {
            pass.set_vertex_buffer(0, self.buffer.slice(..));
            pass.draw(0..self.count, 0..1);
        }
    }
}

#[derive(Debug)]
struct FrameTargets {
    width: u32,
    height: u32,
    msaa_view: Option<wgpu::TextureView>,
    depth_view: wgpu::TextureView,
}

/// Draws [`SceneSnapshot`]s into texture views. Create once, render many frames.
#[derive(Debug)]
pub struct Renderer {
    color_format: wgpu::TextureFormat,
    sample_count: u32,
    globals_buffer: wgpu::Buffer,
    globals_group: wgpu::BindGroup,
    model_buffer: wgpu::Buffer,
    model_group: wgpu::BindGroup,
    sky: wgpu::RenderPipeline,
    ground: wgpu::RenderPipeline,
    mesh_opaque: wgpu::RenderPipeline,
    mesh_translucent: wgpu::RenderPipeline,
    airframe: GpuMesh,
    cockpit: GpuMesh,
    instruments: InstrumentPanel,
    world: GpuMesh,
    world_course: Option<Option<Course>>,
    blades: GpuMesh,
    arrows: GpuMesh,
    discs: GpuMesh,
    scratch: MeshBuilder,
    targets: Option<FrameTargets>,
}

impl Renderer {
    /// Pipelines for targets of `color_format` (use an `…Srgb` format: shaders output linear
    /// colour) drawn with `sample_count` MSAA samples (4 recommended, 1 for none).
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        color_format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> Renderer {
        let uniform_entry = |binding, dynamic| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: dynamic,
                min_binding_size: None,
            },
            count: None,
        };
        let globals_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[uniform_entry(0, false)],
        });
        let model_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("model"),
            entries: &[uniform_entry(0, true)],
        });
        let globals_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let model_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("models"),
            size: MODEL_STRIDE * 3,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let globals_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &globals_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals_buffer.as_entire_binding(),
            }],
        });
        let model_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("model"),
            layout: &model_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &model_buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(std::mem::size_of::<ModelUniform>() as u64),
                }),
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&globals_layout), Some(&model_layout)],
            immediate_size: 0,
        });
        let module = |name: &str| shaders::module(device, name);
        let (sky_module, ground_module, mesh_module) = (
            module("sky.wgsl"),
            module("ground.wgsl"),
            module("mesh.wgsl"),
        );
        let vertex_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &Vertex::ATTRIBUTES,
        };
        let pipeline = |label: &str,
                        module: &wgpu::ShaderModule,
                        vs: &str,
                        fs: &str,
                        buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
                        depth_write: bool,
                        depth_compare: wgpu::CompareFunction,
                        blend: wgpu::BlendState| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some(vs),
                    compilation_options: Default::default(),
                    buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(depth_write),
                    depth_compare: Some(depth_compare),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: sample_count,
                    mask: !0,
                    alpha_to_coverage_enabled: false,
                },
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some(fs),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: color_format,
                        blend: Some(blend),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        use wgpu::{BlendState, CompareFunction};
        let mesh_buffers = [Some(vertex_layout)];
        let sky = pipeline(
            "sky",
            &sky_module,
            "vs_sky",
            "fs_sky",
            &[],
            false,
            CompareFunction::Equal,
            BlendState::REPLACE,
        );
        let ground = pipeline(
            "ground",
            &ground_module,
            "vs_ground",
            "fs_ground",
            &[],
            true,
            CompareFunction::Greater,
            BlendState::REPLACE,
        );
        let mesh_opaque = pipeline(
            "mesh",
            &mesh_module,
            "vs_mesh",
            "fs_mesh",
            &mesh_buffers,
            true,
            CompareFunction::Greater,
            BlendState::REPLACE,
        );
        let mesh_translucent = pipeline(
            "mesh translucent",
            &mesh_module,
            "vs_mesh",
            "fs_mesh",
            &mesh_buffers,
            false,
            CompareFunction::Greater,
            BlendState::ALPHA_BLENDING,
        );

        let static_mesh = |label: &str, mesh: &MeshBuilder| {
            let mut m = GpuMesh::new(
                device,
                label,
                std::mem::size_of_val(mesh.vertices.as_slice()) as u64,
            );
            m.upload(device, queue, mesh);
            m
        };
        let airframe = static_mesh("airframe", &airframe_mesh::airframe());
        let cockpit = static_mesh("cockpit", &airframe_mesh::cockpit_frame());
        let instruments = InstrumentPanel::new(
            device,
            queue,
            color_format,
            sample_count,
            (&globals_layout, &model_layout),
            DEPTH_FORMAT,
        );
        Renderer {
            color_format,
            sample_count,
            globals_buffer,
            globals_group,
            model_buffer,
            model_group,
            sky,
            ground,
            mesh_opaque,
            mesh_translucent,
            airframe,
            cockpit,
            instruments,
            world: GpuMesh::new(device, "world", 1 << 20),
            world_course: None,
            blades: GpuMesh::new(device, "blades", 1 << 14),
            arrows: GpuMesh::new(device, "arrows", 1 << 16),
            discs: GpuMesh::new(device, "discs", 1 << 17),
            scratch: MeshBuilder::new(),
            targets: None,
        }
    }

    /// The MSAA sample count the pipelines were built for (1 = no MSAA).
    pub fn sample_count(&self) -> u32 {
        self.sample_count
    }

    /// The colour format the pipelines were built for.
    pub fn color_format(&self) -> wgpu::TextureFormat {
        self.color_format
    }

    /// Draw `scene` into `target` (a `width`×`height` view of [`Renderer::color_format`]) and submit.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &SceneSnapshot,
        target: &wgpu::TextureView,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("frame"),
        });
        self.encode(device, queue, &mut encoder, scene, target, width, height)?;
        queue.submit([encoder.finish()]);
        Ok(())
    }

    /// Record the scene passes into `encoder` without submitting, so that overlay passes
    /// (HUD, text) can be recorded after it with `LoadOp::Load` on the same `target`.
    #[expect(
        clippy::too_many_arguments,
        reason = "device, queue, encoder, scene, target and its size are all needed"
    )]
    pub fn encode(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        scene: &SceneSnapshot,
        target: &wgpu::TextureView,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        check_size(device, width, height)?;
        self.ensure_targets(device, width, height);
        if self.world_course.as_ref() != Some(&scene.course) {
            self.scratch.clear();
            environment_mesh::reference_shapes(REFERENCE_SEED, &mut self.scratch);
            if let Some(course) = &scene.course {
                environment_mesh::course_markers(course, &mut self.scratch);
            }
            self.world.upload(device, queue, &self.scratch);
            self.world_course = Some(scene.course.clone());
        }
        let camera = Camera::for_scene(scene, f64::from(width) / f64::from(height));
        queue.write_buffer(
            &self.globals_buffer,
            0,
            bytemuck::bytes_of(&globals(scene, &camera)),
        );
        let pose = &scene.helicopter;
        let body = gpu_from_body(pose.position_ned, pose.world_from_body);
        for (slot, model, params) in [
            (Slot::World, gpu_from_ned_mat4(), [0.0, 1.0, 0.0, 0.0]),
            (Slot::Body, body, [0.0, 1.0, 0.0, 0.0]),
            (Slot::Arrows, body, [0.6, 0.0, 0.0, 0.0]),
        ] {
            let u = ModelUniform {
                world_from_model: model.to_cols_array_2d(),
                params,
            };
            queue.write_buffer(
                &self.model_buffer,
                slot as u64 * MODEL_STRIDE,
                bytemuck::bytes_of(&u),
            );
        }
        self.scratch.clear();
        rotor_mesh::blades(&pose.rotor, &mut self.scratch);
        self.blades.upload(device, queue, &self.scratch);
        self.scratch.clear();
        if scene.show_forces {
            force_mesh::force_arrows(&pose.forces, &mut self.scratch);
        }
        self.arrows.upload(device, queue, &self.scratch);
        self.scratch.clear();
        rotor_mesh::rotor_discs(&pose.rotor, &mut self.scratch);
        self.discs.upload(device, queue, &self.scratch);

        let panel = scene
            .instruments
            .filter(|_| scene.camera == CameraKind::Cockpit);
        if let Some(r) = &panel {
            self.instruments.upload(queue, r);
        }
        let Some(targets) = &self.targets else {
            return Ok(());
        };
        let (view, resolve_target) = match &targets.msaa_view {
            Some(msaa) => (msaa, Some(target)),
            None => (target, None),
        };
        let h = SKY_HORIZON;
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: f64::from(h[0]),
                        g: f64::from(h[1]),
                        b: f64::from(h[2]),
                        a: 1.0,
                    }),
                    // With MSAA only the resolved target is kept.
                    store: if resolve_target.is_some() {
                        wgpu::StoreOp::Discard
                    } else {
                        wgpu::StoreOp::Store
                    },
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(0.0), // reverse-Z: 0 = infinitely far
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.globals_group, &[]);
        let slot = |pass: &mut wgpu::RenderPass<'_>, s: Slot| {
            pass.set_bind_group(1, &self.model_group, &[(s as u64 * MODEL_STRIDE) as u32]);
        };
        slot(&mut pass, Slot::World);
        pass.set_pipeline(&self.ground);
        pass.draw(0..6, 0..1);
        pass.set_pipeline(&self.mesh_opaque);
        self.world.draw(&mut pass);
        slot(&mut pass, Slot::Body);
        if scene.camera == CameraKind::Cockpit {
            self.cockpit.draw(&mut pass);
            if panel.is_some() {
                self.instruments.draw(&mut pass);
                pass.set_pipeline(&self.mesh_opaque);
            }
        } else {
            self.airframe.draw(&mut pass);
        }
        self.blades.draw(&mut pass);
        slot(&mut pass, Slot::Arrows);
        self.arrows.draw(&mut pass);
        // Sky last among the opaque passes: the Equal depth test at 0 (cleared, never
        // written) shades only uncovered pixels; the ground hides half the screen.
        pass.set_pipeline(&self.sky);
        pass.draw(0..3, 0..1);
        slot(&mut pass, Slot::Body);
        pass.set_pipeline(&self.mesh_translucent);
        self.discs.draw(&mut pass);
        Ok(())
    }

    fn ensure_targets(&mut self, device: &wgpu::Device, width: u32, height: u32) {
        if self
            .targets
            .as_ref()
            .is_some_and(|t| t.width == width && t.height == height)
        {
            return;
        }
        let texture = |label: &str, format| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width,
                        height,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: self.sample_count,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        };
        self.targets = Some(FrameTargets {
            width,
            height,
            msaa_view: (self.sample_count > 1).then(|| texture("msaa colour", self.color_format)),
            depth_view: texture("depth", DEPTH_FORMAT),
        });
    }
}

/// Unit vector towards the sun (NED).
pub fn sun_direction_ned() -> DVec3 {
    let (az, el) = (SUN_AZIMUTH_DEG.to_radians(), SUN_ELEVATION_DEG.to_radians());
    DVec3::new(el.cos() * az.cos(), el.cos() * az.sin(), -el.sin())
}

fn v4(v: DVec3, w: f64) -> [f32; 4] {
    [v.x as f32, v.y as f32, v.z as f32, w as f32]
}

fn globals(scene: &SceneSnapshot, camera: &Camera) -> Globals {
    let pose = &scene.helicopter;
    let cg = DVec3::from_array(pose.position_ned);
    let height = (-cg.z).max(0.0);
    let wheel_height = (height - WHEEL_BOTTOM_BELOW_CG_M).max(0.0);
    let sun = sun_direction_ned();
    // Project the CG onto the ground along the sun rays.
    let t = height / -sun.z;
    let psi = heading_rad(pose.world_from_body);
    let heading = DVec3::new(psi.cos(), psi.sin(), 0.0);
    let centre = cg - sun * t - heading * 1.5;
    // Fades with height (a hover cue: sharp and dark near the ground) and blurs as it fades.
    let darkness = 0.75 * (1.0 - wheel_height / 100.0).clamp(0.15, 1.0);
    let softness = 0.25 + 0.06 * wheel_height;
    let world_from_ned = DMat4::from_mat3(GPU_FROM_NED);
    Globals {
        clip_from_world: camera.clip_from_world_f32().to_cols_array_2d(),
        world_from_clip: camera
            .clip_from_world
            .inverse()
            .as_mat4()
            .to_cols_array_2d(),
        world_from_ned: world_from_ned.as_mat4().to_cols_array_2d(),
        eye_world: v4(GPU_FROM_NED * camera.eye_ned, scene.time_s),
        sun_dir: v4(GPU_FROM_NED * sun, 0.45),
        sun_color: [1.0, 0.95, 0.86, 1.0],
        sky_zenith: SKY_ZENITH,
        sky_horizon: SKY_HORIZON,
        fog: [HAZE_PER_M as f32, 0.0, 0.0, 0.0],
        shadow_center: [
            centre.x as f32,
            centre.y as f32,
            darkness as f32,
            softness as f32,
        ],
        shadow_shape: [
            heading.x as f32,
            heading.y as f32,
            (0.5 * airframe_mesh::FUSELAGE_LENGTH_M) as f32,
            MAIN_ROTOR_RADIUS_M as f32,
        ],
    }
}

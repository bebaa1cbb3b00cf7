// instruments.wgsl: the cockpit instrument panel, six quads textured from the CPU-drawn gauge
// atlas (sRGB texture: sampling gives linear colour). Backlit: no sun or fog, dimmed a little
// so the white markings do not clip.

struct Model {
    world_from_model: mat4x4<f32>,
    params: vec4<f32>,
};

@group(1) @binding(0) var<uniform> model: Model;
@group(2) @binding(0) var panel_texture: texture_2d<f32>;
@group(2) @binding(1) var panel_sampler: sampler;

struct PanelIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>, // xy: atlas uv
};

struct PanelOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_panel(v: PanelIn) -> PanelOut {
    let world = model.world_from_model * vec4<f32>(v.position, 1.0);
    var out: PanelOut;
    out.clip = g.clip_from_world * world;
    out.uv = v.color.xy;
    return out;
}

@fragment
fn fs_panel(in: PanelOut) -> @location(0) vec4<f32> {
    let c = textureSample(panel_texture, panel_sampler, in.uv);
    return vec4<f32>(c.rgb * 0.85, 1.0);
}

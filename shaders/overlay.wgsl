// HUD overlay: a full-screen triangle sampling the CPU-drawn HUD (sRGB texture, straight
// alpha), blended over the rendered scene.

@group(0) @binding(0) var hud_texture: texture_2d<f32>;
@group(0) @binding(1) var hud_sampler: sampler;

struct OverlayOut {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_overlay(@builtin(vertex_index) index: u32) -> OverlayOut {
    // (0,0) (2,0) (0,2) in uv covers the screen with one triangle.
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    var out: OverlayOut;
    out.position = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0);
    out.uv = uv;
    return out;
}

@fragment
fn fs_overlay(in: OverlayOut) -> @location(0) vec4<f32> {
    return textureSample(hud_texture, hud_sampler, in.uv);
}

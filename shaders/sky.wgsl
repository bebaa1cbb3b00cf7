// sky.wgsl: full-screen triangle with the sky gradient and sun glow. Drawn after the opaque
// geometry at depth 0 (infinitely far, reverse-Z) with an Equal test, so it only shades
// pixels nothing else covered.

struct SkyOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) ndc: vec2<f32>,
};

@vertex
fn vs_sky(@builtin(vertex_index) i: u32) -> SkyOut {
    let x = f32((i << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(i & 2u) * 2.0 - 1.0;
    var out: SkyOut;
    out.clip = vec4<f32>(x, y, 0.0, 1.0); // depth 0 = the far plane at infinity
    out.ndc = vec2<f32>(x, y);
    return out;
}

@fragment
fn fs_sky(in: SkyOut) -> @location(0) vec4<f32> {
    // Reverse-Z: ndc z = 1 is the near plane.
    let p = g.world_from_clip * vec4<f32>(in.ndc, 1.0, 1.0);
    let dir = normalize(p.xyz / p.w - g.eye_world.xyz);
    return vec4<f32>(sky_color(dir), 1.0);
}

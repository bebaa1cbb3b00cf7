// common.wgsl: uniforms, frames, sky colour, fog and the ground blob shadow, shared by every pass.
// Prepended to sky.wgsl, ground.wgsl and mesh.wgsl by src/render/shaders.rs.
// All colours are linear; the target is an sRGB texture, so the hardware encodes on write.

struct Globals {
    clip_from_world: mat4x4<f32>,
    world_from_clip: mat4x4<f32>,
    // NED -> GPU world rotation (GPU world: x east, y up, z south). The only frame convention.
    world_from_ned: mat4x4<f32>,
    eye_world: vec4<f32>,      // xyz camera position, w simulation time (s)
    sun_dir: vec4<f32>,        // xyz unit vector towards the sun (world), w ambient strength
    sun_color: vec4<f32>,      // rgb direct sunlight
    sky_zenith: vec4<f32>,     // rgb
    sky_horizon: vec4<f32>,    // rgb, also the haze colour
    fog: vec4<f32>,            // x haze density (1/m)
    shadow_center: vec4<f32>,  // x north, y east (m) of the shadow centre on the ground; z darkness 0..1; w edge softness (m)
    shadow_shape: vec4<f32>,   // xy heading unit vector (north, east); z fuselage half length (m); w rotor radius (m)
};

@group(0) @binding(0) var<uniform> g: Globals;

fn up_world() -> vec3<f32> {
    return (g.world_from_ned * vec4<f32>(0.0, 0.0, -1.0, 0.0)).xyz;
}

// World point -> NED (rotation only: the origins coincide). Inverse of a rotation = transpose.
fn ned_from_world(p: vec3<f32>) -> vec3<f32> {
    return (transpose(g.world_from_ned) * vec4<f32>(p, 0.0)).xyz;
}

fn sky_color(dir: vec3<f32>) -> vec3<f32> {
    let up = dot(dir, up_world());
    let t = sqrt(clamp(up, 0.0, 1.0));
    var c = mix(g.sky_horizon.rgb, g.sky_zenith.rgb, t);
    let s = max(dot(dir, g.sun_dir.xyz), 0.0);
    c += g.sun_color.rgb * (0.25 * pow(s, 8.0) + 4.0 * pow(s, 2000.0));
    // Below the horizon: a slightly darker haze (normally hidden by the ground).
    c = mix(c, g.sky_horizon.rgb * 0.85, smoothstep(0.0, -0.05, up));
    return c;
}

// Aerial perspective: exponential haze towards the horizon colour.
fn apply_fog(color: vec3<f32>, world_pos: vec3<f32>) -> vec3<f32> {
    let to_p = world_pos - g.eye_world.xyz;
    let d = length(to_p);
    let f = 1.0 - exp(-d * g.fog.x);
    // Haze brightens towards the sun (cheap: no per-fragment sky evaluation).
    let s = max(dot(to_p / max(d, 1e-3), g.sun_dir.xyz), 0.0);
    let haze = g.sky_horizon.rgb + g.sun_color.rgb * (0.12 * s * s);
    return mix(color, haze, f);
}

// Darkness (0..1) of the helicopter's blob shadow at a ground point (north, east): a fuselage
// ellipse along the heading plus a faint rotor disc, softened and faded with height (CPU side).
fn ground_shadow(ne: vec2<f32>) -> f32 {
    let strength = g.shadow_center.z;
    if (strength <= 0.0) {
        return 0.0;
    }
    let soft = g.shadow_center.w;
    let d = ne - g.shadow_center.xy;
    let h = g.shadow_shape.xy;
    let along = dot(d, h);
    let across = dot(d, vec2<f32>(-h.y, h.x));
    let half_len = g.shadow_shape.z;
    let half_width = 1.3;
    let r = length(vec2<f32>(along / half_len, across / half_width));
    let fuselage = 1.0 - smoothstep(-soft, soft, (r - 1.0) * half_width);
    let radius = g.shadow_shape.w;
    let disc = 1.0 - smoothstep(radius - soft, radius + soft, length(d));
    return strength * max(fuselage, 0.3 * disc);
}

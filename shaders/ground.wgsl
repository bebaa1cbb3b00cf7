// ground.wgsl: the ground plane (NED z = 0) with a procedural pattern for speed and height cues
// (noise at three scales, 50 m checker, 10 m and 100 m grid lines), the runway, the helipad
// and the helicopter's blob shadow. Patterns fade out with the pixel footprint (no moire).

// Airfield layout, NED metres (not course data: the same for every course).
const RUNWAY_EAST: f32 = -150.0;
const RUNWAY_NORTH_MIN: f32 = -300.0;
const RUNWAY_NORTH_MAX: f32 = 700.0;
const RUNWAY_HALF_WIDTH: f32 = 22.5;
const PAD_RADIUS: f32 = 15.0;

struct GroundOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
};

@vertex
fn vs_ground(@builtin(vertex_index) i: u32) -> GroundOut {
    // A 30 km square centred under the eye (snapped to 100 m so the pattern stays put).
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let eye_ne = ned_from_world(g.eye_world.xyz).xy;
    let c = floor(eye_ne / 100.0) * 100.0 + corners[i] * 15000.0;
    let world = (g.world_from_ned * vec4<f32>(c, 0.0, 1.0)).xyz;
    var out: GroundOut;
    out.clip = g.clip_from_world * vec4<f32>(world, 1.0);
    out.world = world;
    return out;
}

fn hash2(p: vec2<f32>) -> f32 {
    var q = fract(p * vec2<f32>(0.1031, 0.1030));
    q += dot(q, q.yx + 33.33);
    return fract((q.x + q.y) * q.x);
}

fn value_noise(p: vec2<f32>) -> f32 {
    let i = floor(p);
    let f = fract(p);
    let u = f * f * (3.0 - 2.0 * f);
    let a = hash2(i);
    let b = hash2(i + vec2<f32>(1.0, 0.0));
    let c = hash2(i + vec2<f32>(0.0, 1.0));
    let d = hash2(i + vec2<f32>(1.0, 1.0));
    return mix(mix(a, b, u.x), mix(c, d, u.x), u.y);
}

// Noise at cell size `scale` (m), faded to its mean 0.5 once a pixel covers ~a cell.
fn filtered_noise(ne: vec2<f32>, scale: f32, footprint: f32) -> f32 {
    let n = value_noise(ne / scale);
    return mix(n, 0.5, smoothstep(0.25 * scale, scale, footprint));
}

// 1 inside |d| <= half (antialiased over the footprint), 0 outside.
fn band(d: f32, half: f32, footprint: f32) -> f32 {
    let w = max(footprint, 1e-4);
    return clamp((half - abs(d)) / w + 0.5, 0.0, 1.0);
}

// Grid lines every `spacing` metres, faded out when the footprint approaches the spacing.
fn grid(coord: vec2<f32>, spacing: f32, half: f32, footprint: f32) -> f32 {
    let d = abs(fract(coord / spacing + 0.5) - 0.5) * spacing;
    let coverage = min(1.0, 2.0 * half / max(footprint, 1e-4));
    let line = max(band(d.x, max(half, 0.5 * footprint), footprint), band(d.y, max(half, 0.5 * footprint), footprint));
    return line * coverage * (1.0 - smoothstep(0.05 * spacing, 0.3 * spacing, footprint));
}

fn runway(ne: vec2<f32>, fp: f32, base: vec3<f32>) -> vec3<f32> {
    let e = ne.y - RUNWAY_EAST;
    let inside = band(e, RUNWAY_HALF_WIDTH, fp)
        * band(ne.x - 0.5 * (RUNWAY_NORTH_MIN + RUNWAY_NORTH_MAX), 0.5 * (RUNWAY_NORTH_MAX - RUNWAY_NORTH_MIN), fp);
    if (inside <= 0.0) {
        return base;
    }
    let asphalt = vec3<f32>(0.045, 0.045, 0.05) * (0.85 + 0.3 * filtered_noise(ne, 1.5, fp));
    let white = vec3<f32>(0.75, 0.75, 0.72);
    var paint = 0.0;
    // Dashed centre line: 30 m dashes, 20 m gaps.
    let dash = band(fract(ne.x / 50.0) - 0.3, 0.3, fp / 50.0);
    paint = max(paint, band(e, 0.45, fp) * dash);
    // Edge lines.
    paint = max(paint, band(abs(e) - (RUNWAY_HALF_WIDTH - 1.5), 0.45, fp));
    // Threshold bars at both ends: 1.8 m stripes every 4 m across, 30 m long.
    let from_end = min(ne.x - RUNWAY_NORTH_MIN, RUNWAY_NORTH_MAX - ne.x);
    let stripes = band(fract(e / 4.0 + 0.5) - 0.5, 0.225, fp / 4.0) * band(e, 19.0, fp);
    paint = max(paint, band(from_end - 21.0, 15.0, fp) * stripes);
    let c = mix(asphalt, white, paint);
    return mix(base, c, inside);
}

fn helipad(ne: vec2<f32>, fp: f32, base: vec3<f32>) -> vec3<f32> {
    let r = length(ne);
    let inside = band(r, PAD_RADIUS, fp);
    if (inside <= 0.0) {
        return base;
    }
    let concrete = vec3<f32>(0.32, 0.31, 0.29) * (0.9 + 0.2 * filtered_noise(ne, 0.8, fp));
    var paint = band(r - 10.5, 0.5, fp); // circle
    // The H: uprights 0.8 m wide at east +-1.8 m, 6 m tall (along north); crossbar 0.8 m.
    let upright = band(abs(ne.y) - 1.8, 0.4, fp) * band(ne.x, 3.0, fp);
    let crossbar = band(ne.x, 0.4, fp) * band(ne.y, 1.8, fp);
    paint = max(paint, max(upright, crossbar));
    let c = mix(concrete, vec3<f32>(0.8, 0.8, 0.78), paint);
    return mix(base, c, inside);
}

@fragment
fn fs_ground(in: GroundOut) -> @location(0) vec4<f32> {
    let ne = ned_from_world(in.world).xy;
    let fp = length(fwidth(ne)); // metres per pixel
    let n_fine = filtered_noise(ne, 3.0, fp);
    let n_mid = filtered_noise(ne, 25.0, fp);
    let n_big = filtered_noise(ne, 220.0, fp);
    var albedo = mix(vec3<f32>(0.085, 0.16, 0.04), vec3<f32>(0.19, 0.23, 0.07), n_big);
    albedo *= 0.78 + 0.44 * n_mid;
    albedo *= 0.88 + 0.24 * n_fine;
    // 50 m checker (mown strips), faded when a pixel covers several metres.
    let cell = floor(ne / 50.0);
    let checker = abs(cell.x + cell.y) % 2.0;
    albedo *= 1.0 + 0.08 * (checker - 0.5) * (1.0 - smoothstep(2.0, 12.0, fp));
    albedo *= 1.0 - 0.22 * grid(ne, 10.0, 0.08, fp);
    albedo = mix(albedo, vec3<f32>(0.30, 0.30, 0.18), 0.6 * grid(ne, 100.0, 0.25, fp));
    albedo = runway(ne, fp, albedo);
    albedo = helipad(ne, fp, albedo);

    let shadow = ground_shadow(ne);
    let up = up_world();
    let direct = g.sun_color.rgb * max(dot(up, g.sun_dir.xyz), 0.0) * (1.0 - shadow);
    let ambient = g.sun_dir.w * mix(g.sky_horizon.rgb, g.sky_zenith.rgb, 0.5) * (1.0 - 0.5 * shadow);
    let lit = albedo * (direct + ambient);
    return vec4<f32>(apply_fog(lit, in.world), 1.0);
}

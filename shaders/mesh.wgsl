// mesh.wgsl: lit, fogged triangle meshes (environment, course markers, airframe, arrows, rotor discs).
// Double-sided: the normal is flipped towards the viewer, so winding does not matter.

struct Model {
    world_from_model: mat4x4<f32>,
    params: vec4<f32>, // x: unlit amount 0..1 (arrows), y: 1 = receives the ground shadow
};

@group(1) @binding(0) var<uniform> model: Model;

struct MeshIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct MeshOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_mesh(v: MeshIn) -> MeshOut {
    let world = model.world_from_model * vec4<f32>(v.position, 1.0);
    var out: MeshOut;
    out.clip = g.clip_from_world * world;
    out.world = world.xyz;
    out.normal = (model.world_from_model * vec4<f32>(v.normal, 0.0)).xyz;
    out.color = v.color;
    return out;
}

@fragment
fn fs_mesh(in: MeshOut) -> @location(0) vec4<f32> {
    var n = normalize(in.normal);
    let to_eye = normalize(g.eye_world.xyz - in.world);
    if (dot(n, to_eye) < 0.0) {
        n = -n;
    }
    let up = up_world();
    var shadow = 0.0;
    if (model.params.y > 0.5) {
        let ned = ned_from_world(in.world);
        shadow = ground_shadow(ned.xy) * (1.0 - smoothstep(0.05, 0.5, -ned.z));
    }
    let diffuse = max(dot(n, g.sun_dir.xyz), 0.0);
    let hemi = mix(0.35, 1.0, 0.5 + 0.5 * dot(n, up));
    let sky = mix(g.sky_horizon.rgb, g.sky_zenith.rgb, 0.5);
    let half_v = normalize(g.sun_dir.xyz + to_eye);
    let spec = 0.08 * pow(max(dot(n, half_v), 0.0), 32.0);
    let lit = in.color.rgb * (g.sun_color.rgb * diffuse * (1.0 - shadow) + g.sun_dir.w * sky * hemi)
        + g.sun_color.rgb * spec * (1.0 - shadow);
    let c = mix(lit, in.color.rgb, model.params.x);
    return vec4<f32>(apply_fog(c, in.world), in.color.a);
}

//! WGSL sources: `shaders/common.wgsl` (uniforms, lighting, fog, shadow) is prepended to each pass's file.

/// Shared declarations included in front of every pass shader.
pub const COMMON: &str = include_str!("../../shaders/common.wgsl");

/// The pass shaders: (file name, source without the common prelude).
pub const PASSES: [(&str, &str); 5] = [
    ("sky.wgsl", include_str!("../../shaders/sky.wgsl")),
    ("ground.wgsl", include_str!("../../shaders/ground.wgsl")),
    ("mesh.wgsl", include_str!("../../shaders/mesh.wgsl")),
    ("overlay.wgsl", include_str!("../../shaders/overlay.wgsl")),
    (
        "instruments.wgsl",
        include_str!("../../shaders/instruments.wgsl"),
    ),
];

/// The shader module of a pass file name (its full source, labelled with the name): the one
/// place the renderer, the HUD overlay and the instrument panel build theirs.
pub fn module(device: &wgpu::Device, file_name: &str) -> wgpu::ShaderModule {
    let source = full_source(file_name).unwrap_or_default();
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(file_name),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    })
}

/// The full source the GPU compiles for a pass file name (`sky.wgsl`, `ground.wgsl`, `mesh.wgsl`),
/// or `None` for an unknown name.
pub fn full_source(file_name: &str) -> Option<String> {
    PASSES
        .iter()
        .find(|(name, _)| *name == file_name)
        .map(|(_, src)| format!("{COMMON}\n{src}"))
}

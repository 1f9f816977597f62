//! SPIR-V compiled from `glsl/` at build time.

/// Pipeline stage a shader runs in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ShaderStage {
    /// Vertex shader.
    Vertex,
    /// Fragment shader.
    Fragment,
    /// Compute shader.
    Compute,
}

/// One compiled shader variant.
#[derive(Debug)]
pub struct ShaderBinary {
    /// File name under `glsl/`.
    pub source: &'static str,
    /// Variant name (`default` when the shader declares none).
    pub variant: &'static str,
    /// Stage.
    pub stage: ShaderStage,
    /// Macro definitions the variant was compiled with.
    pub defines: &'static [(&'static str, &'static str)],
    /// SPIR-V words.
    pub spirv: &'static [u32],
}

include!(concat!(env!("OUT_DIR"), "/shader_registry.rs"));

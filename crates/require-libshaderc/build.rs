//! Fails fast, naming the Debian package, when the static shaderc libraries are missing.
//! Without this the link of lightshow's build script fails with a bare "cannot find -l..."
//! (and shaderc-sys, left to itself, would start a 12-minute cmake build from source).

use std::path::Path;

const LIBS: &[&str] = &[
    "shaderc_combined",
    "glslang",
    "MachineIndependent",
    "OSDependent",
    "GenericCodeGen",
    "OGLCompiler",
    "HLSL",
    "glslang-default-resource-limits",
    "SPIRV",
    "SPIRV-Tools-opt",
    "SPIRV-Tools",
];

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let arch = std::env::var("CARGO_CFG_TARGET_ARCH").unwrap_or_default();
    let dir = format!("/usr/lib/{arch}-linux-gnu");
    let paths: Vec<String> = LIBS.iter().map(|lib| format!("{dir}/lib{lib}.a")).collect();
    // Re-check when a library appears, changes or goes away (a missing path always re-runs).
    for path in &paths {
        println!("cargo:rerun-if-changed={path}");
    }
    let missing: Vec<String> = paths
        .into_iter()
        .filter(|path| !Path::new(path).exists())
        .collect();
    if !missing.is_empty() {
        eprintln!(
            "lightshow compiles its GLSL shaders at build time with shaderc, linked statically.\n\
             Missing: {}\n\
             Install Debian's static shaderc/glslang/SPIRV-Tools libraries:\n\
             \n    sudo apt-get install libshaderc-dev\n",
            missing.join(", ")
        );
        std::process::exit(1);
    }
}

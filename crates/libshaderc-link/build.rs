//! Links the static libraries shaderc needs on Debian and Ubuntu, and fails fast, naming the
//! package, when they are missing.
//!
//! Debian's `libshaderc_combined.a` holds only shaderc itself (and its `libshaderc.so` leaves
//! glslang's symbols undefined), so a build script that calls shaderc must also link glslang
//! and SPIRV-Tools. The `cargo:rustc-link-lib` lines below carry to every crate that links this
//! one, in this repository or outside it: nothing in a `.cargo/config.toml` is needed, which a
//! dependent crate would never read. shaderc-sys (with its `prefer-static-linking` feature)
//! links `shaderc_combined` itself. Without the check, a missing library would make shaderc-sys
//! start a 12-minute cmake build of shaderc from source.

use std::path::Path;

/// In link order: shaderc's dependencies, then theirs.
const LIBS: &[&str] = &[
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
    let paths: Vec<String> = std::iter::once("shaderc_combined")
        .chain(LIBS.iter().copied())
        .map(|lib| format!("{dir}/lib{lib}.a"))
        .collect();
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
    println!("cargo:rustc-link-search=native={dir}");
    for lib in LIBS {
        // Not bundled into this crate's rlib: the final link of the build script takes them
        // from the system folder.
        println!("cargo:rustc-link-lib=static:-bundle={lib}");
    }
    println!("cargo:rustc-link-lib=dylib=stdc++");
}

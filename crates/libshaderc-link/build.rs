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
    println!("cargo:rerun-if-env-changed=SHADERC_LIB_DIR");
    // shaderc-sys's own override, honoured here too: the folder holding the static libraries
    // (a Vulkan SDK's `lib`, another distribution's). Debian's multiarch folder otherwise.
    let dir = std::env::var("SHADERC_LIB_DIR").unwrap_or_else(|_| {
        let arch = match std::env::var("CARGO_CFG_TARGET_ARCH")
            .unwrap_or_default()
            .as_str()
        {
            "x86" => "i386".to_string(),
            "arm" => "arm".to_string(),
            other => other.to_string(),
        };
        let abi = if arch == "arm" {
            "linux-gnueabihf"
        } else {
            "linux-gnu"
        };
        format!("/usr/lib/{arch}-{abi}")
    });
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
             \n    sudo apt-get install libshaderc-dev\n\n\
             or point SHADERC_LIB_DIR at the folder that holds them.\n",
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

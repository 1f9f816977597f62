//! Empty on purpose: this crate exists for its build script. Linking it (lightshow's build
//! script does, `use libshaderc_link as _`) links Debian's static glslang and SPIRV-Tools
//! libraries, which Debian's `libshaderc_combined.a` leaves out, into whatever uses shaderc.

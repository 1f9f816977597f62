//! The shaders' interface as build.rs reflects it from their SPIR-V (`build/interface.rs`):
//! per program (file stem), each descriptor set's bindings as a struct with a field per
//! binding and their kinds, each binding's number, the push-constant size, and each block
//! struct as a `Pod` Rust struct with the GLSL offsets. Rust writes no binding number, block
//! offset or push-constant size by hand: it uses these.

include!(concat!(env!("OUT_DIR"), "/shader_interface.rs"));

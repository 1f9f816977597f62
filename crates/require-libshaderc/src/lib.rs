//! Empty on purpose: this crate exists for its build script, which checks that the static
//! libraries `.cargo/config.toml` links shaderc against are present, and fails the build with
//! the name of the package to install when they are not.

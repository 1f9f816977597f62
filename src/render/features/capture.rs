//! The environment capture: on the frame it is due, six views from the capture point into
//! the environment cube's faces (mirrors facing the point drawn as their opaque tint), then
//! the cube's mips, sphere map and image-based lighting.

use super::{FrameBuilder, FrameFeature};
use crate::error::Result;
use crate::gpu::Format;
use crate::graph::{ImageSize, TransientImageDesc};
use crate::render::passes::mirror::{MirrorInputs, add_mirror_opaque_pass};
use crate::render::passes::opaque::{OpaqueTargets, TargetLoad, add_named_opaque_pass};
use crate::render::view::{CubeFace, Viewport};

/// Captures the environment on the frames whose views include the six capture views.
pub(crate) struct EnvironmentCapture;

impl FrameFeature for EnvironmentCapture {
    fn name(&self) -> &str {
        "environment capture"
    }

    fn add_passes<'a>(&'a self, frame: &mut FrameBuilder<'a, '_>) -> Result<()> {
        let views = frame.views;
        if views.captures.is_empty() {
            return Ok(());
        }
        let (scene, environment) = (frame.scene, &frame.gpu.environment);
        let side = environment.side();
        let mut capture = OpaqueTargets {
            colour: frame.scene_nodes.environment,
            layer: 0,
            depth: frame.graph.create_image(
                "capture depth",
                TransientImageDesc::new(ImageSize::Absolute(side, side), Format::DepthStencil),
            ),
        };
        // Mirrors facing the capture point show as their opaque tint (a capture has no
        // stencil levels to spare).
        let centre = views.all[views.captures[0] as usize].eye;
        let facing: Vec<usize> = (0..scene.mirrors.len())
            .filter(|&m| scene.mirrors[m].plane().dot(centre.extend(1.0)) > 0.0)
            .collect();
        let mirrors = frame.mirrors;
        let (graph, inputs) = frame.parts();
        for (face, &index) in views.captures.iter().enumerate() {
            capture.layer = face as u32;
            let view = &views.all[index as usize];
            let load = TargetLoad::Clear(scene.background);
            let name = format!("environment capture {}", CubeFace::ALL[face].label());
            add_named_opaque_pass(graph, &name, inputs, index, view, &mut capture, load);
            if let (Some(pipelines), false) = (mirrors, facing.is_empty()) {
                let mirror_inputs = MirrorInputs {
                    scene: inputs,
                    mirrors: &scene.mirrors,
                    pipelines,
                    background: glam::Vec4::from(scene.background),
                };
                let whole = Viewport {
                    x: 0,
                    y: 0,
                    width: side,
                    height: side,
                };
                add_mirror_opaque_pass(graph, mirror_inputs, index, view, 0, &facing, whole, &mut capture);
            }
        }
        let mut sphere = frame.scene_nodes.sphere_map;
        let mut ibl = frame.scene_nodes.ibl;
        environment.add_maintenance_passes(frame.graph, &mut capture.colour, &mut sphere, Some(&mut ibl));
        frame.scene_nodes.ibl = ibl;
        frame.scene_nodes.environment = capture.colour;
        frame.scene_nodes.sphere_map = sphere;
        Ok(())
    }
}

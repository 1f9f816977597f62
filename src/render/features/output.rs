//! The frame's end: the HDR image read back when the target asks for it, the output
//! transform (tone mapping, sRGB encoding, straight alpha) into the target, and the
//! target's readback.

use super::{FrameBuilder, FrameFeature};
use crate::error::Result;
use crate::render::passes::output::{OutputPipeline, OutputTransform, add_output_pass};
use crate::render::passes::readback::add_readback_pass;

/// Copies the HDR image to the target's HDR readback, when it has one.
pub(crate) struct HdrReadback;

impl FrameFeature for HdrReadback {
    fn name(&self) -> &str {
        "HDR readback"
    }

    fn add_passes<'a>(&'a self, frame: &mut FrameBuilder<'a, '_>) -> Result<()> {
        if let Some(hdr) = &frame.target.hdr {
            let colour = frame.hdr(self.name())?;
            add_readback_pass(frame.graph, colour, hdr);
        }
        Ok(())
    }
}

/// The output transform, with its pipeline.
pub(crate) struct Output {
    pub(crate) pipeline: OutputPipeline,
}

impl FrameFeature for Output {
    fn name(&self) -> &str {
        "output transform"
    }

    fn add_passes<'a>(&'a self, frame: &mut FrameBuilder<'a, '_>) -> Result<()> {
        let colour = frame.hdr(self.name())?;
        let transform = OutputTransform {
            tonemap: frame.scene.tonemap,
            straight_alpha: frame.plan.transparent,
        };
        add_output_pass(frame.graph, &self.pipeline, transform, colour, &mut frame.output);
        Ok(())
    }
}

/// Reads the target back (a target of lightshow's own; an adopted one is left to its engine).
pub(crate) struct Readback;

impl FrameFeature for Readback {
    fn name(&self) -> &str {
        "readback"
    }

    fn add_passes<'a>(&'a self, frame: &mut FrameBuilder<'a, '_>) -> Result<()> {
        frame.target.add_readback_pass(frame.graph, frame.output);
        Ok(())
    }
}

//! Compile-time checks of a graph: every access against its resource's kind, desc, format
//! and the pass's queue type; conflicting accesses within a pass; stale writes; reads of
//! versions nobody wrote.

use rustc_hash::FxHashMap;

use super::compile::DeviceFormats;
use super::error::GraphError;
use super::{AccessDecl, FrameGraph, Handle, QueueType, ResourceKind};
use crate::gpu::{Access, Format, ShaderStage};

fn access_name(access: Access) -> String {
    format!("{access:?}")
}

/// The levels and layers of an image resource (1 and 1 for buffers).
pub(crate) fn shape(kind: &ResourceKind<'_>) -> (u32, u32) {
    match kind {
        ResourceKind::TransientImage(d) => (d.mip_levels.max(1), d.layers.max(1)),
        ResourceKind::ImportedImage { image, .. } => (image.mip_levels(), image.layers()),
        _ => (1, 1),
    }
}

fn format_of(kind: &ResourceKind<'_>) -> Option<Format> {
    match kind {
        ResourceKind::TransientImage(d) => Some(d.format),
        ResourceKind::ImportedImage { image, .. } => Some(image.format()),
        _ => None,
    }
}

impl FrameGraph<'_> {
    /// Checks every access; returns the writer of each version.
    pub(crate) fn validate(
        &self,
        formats: &DeviceFormats,
    ) -> Result<FxHashMap<Handle, (usize, usize)>, GraphError> {
        // Once, not per resource: building the list is itself linear in the resources.
        let extents = self.extents();
        for (r, resource) in self.resources.iter().enumerate() {
            if let ResourceKind::TransientImage(desc) = &resource.kind {
                let (w, h) = extents[r].expect("transient images have extents");
                if desc.cube && (w != h || desc.layers != 6) {
                    return Err(GraphError::InvalidResource {
                        resource: resource.name.clone(),
                        reason: format!(
                            "a cube map needs 6 square layers; this one is {w}x{h} with {} layers",
                            desc.layers
                        ),
                    });
                }
            }
        }
        let writes = self.passes.iter().map(|p| p.accesses.len()).sum();
        let mut writers: FxHashMap<Handle, (usize, usize)> =
            FxHashMap::with_capacity_and_hasher(writes, Default::default());
        for (p, pass) in self.passes.iter().enumerate() {
            for (i, decl) in pass.accesses.iter().enumerate() {
                self.check_access(p, decl, formats)?;
                if let Some(produced) = decl.writes {
                    let resource = &self.resources[decl.handle.resource];
                    let expected = Handle {
                        resource: decl.handle.resource,
                        version: decl.handle.version + 1,
                    };
                    if produced != expected.version {
                        let other = writers
                            .get(&expected)
                            .map(|&(w, _)| self.passes[w].name.clone())
                            .unwrap_or_default();
                        return Err(GraphError::StaleWrite {
                            pass: pass.name.clone(),
                            other,
                            resource: resource.name.clone(),
                            from: decl.handle.version,
                        });
                    }
                    writers.insert(
                        Handle {
                            resource: decl.handle.resource,
                            version: produced,
                        },
                        (p, i),
                    );
                }
            }
            self.check_conflicts(p)?;
        }
        // Reads of a version nobody wrote: version 0 of a transient (imports start defined).
        for pass in &self.passes {
            for decl in pass.accesses.iter().filter(|d| d.writes.is_none()) {
                let resource = &self.resources[decl.handle.resource];
                let written = decl.handle.version == 0 && resource.kind.is_imported()
                    || writers.contains_key(&decl.handle);
                if !written {
                    return Err(GraphError::ReadBeforeWrite {
                        pass: pass.name.clone(),
                        resource: resource.name.clone(),
                        version: decl.handle.version,
                    });
                }
            }
        }
        Ok(writers)
    }

    fn check_access(&self, p: usize, decl: &AccessDecl, formats: &DeviceFormats) -> Result<(), GraphError> {
        let pass = &self.passes[p];
        let resource = &self.resources[decl.handle.resource];
        let fail = |reason: String| GraphError::UnsupportedAccess {
            pass: pass.name.clone(),
            resource: resource.name.clone(),
            access: access_name(decl.access),
            reason,
        };
        let access = decl.access;
        let is_image = resource.kind.is_image();
        if is_image && !access.applies_to_images() {
            return Err(fail("it is an image, and this access is for buffers".into()));
        }
        if !is_image && !access.applies_to_buffers() {
            return Err(fail("it is a buffer, and this access is for images".into()));
        }
        if !is_image && decl.range.is_some() {
            return Err(fail("a buffer has no mip levels or layers".into()));
        }
        if access.is_write() && decl.writes.is_none() {
            return Err(fail(
                "a writing access must be declared with write, write_range or clear".into(),
            ));
        }
        if !access.is_write() && decl.writes.is_some() {
            return Err(fail("a read-only access cannot produce a new version".into()));
        }
        let stage_ok = match (pass.queue, access) {
            (QueueType::Graphics, _) => true,
            (
                QueueType::Compute,
                Access::ColourAttachment | Access::DepthStencilRead | Access::DepthStencilWrite,
            ) => false,
            (QueueType::Compute, Access::VertexBuffer | Access::IndexBuffer) => false,
            (
                QueueType::Compute,
                Access::SampledRead(s)
                | Access::StorageRead(s)
                | Access::StorageWrite(s)
                | Access::UniformBuffer(s),
            ) => s == ShaderStage::Compute,
            (QueueType::Compute, _) => true,
            (QueueType::Transfer, a) => {
                matches!(a, Access::TransferSrc | Access::TransferDst | Access::HostRead)
            }
        };
        if !stage_ok {
            return Err(fail(format!("a {:?} pass cannot do that", pass.queue)));
        }
        let Some(format) = format_of(&resource.kind) else {
            return Ok(());
        };
        if let ResourceKind::TransientImage(desc) = &resource.kind {
            if desc.samples != 1 {
                return Err(fail(format!(
                    "{} samples requested; multisampled transients are not supported",
                    desc.samples
                )));
            }
        }
        let (levels, layers) = shape(&resource.kind);
        let range = self.range_of(decl);
        if range.level_count == 0
            || range.layer_count == 0
            || range.base_level + range.level_count > levels
            || range.base_layer + range.layer_count > layers
        {
            return Err(fail(format!(
                "range {range:?} is outside its {levels} level(s) and {layers} layer(s)"
            )));
        }
        let features = formats.get(format);
        let (supported, what) = match access {
            Access::ColourAttachment => (
                !format.is_depth_stencil() && features.colour_attachment,
                "colour attachment",
            ),
            Access::DepthStencilRead | Access::DepthStencilWrite => (
                format.is_depth_stencil() && features.depth_stencil_attachment,
                "depth-stencil attachment",
            ),
            Access::SampledRead(_) => (features.sampled, "sampling"),
            Access::StorageRead(_) | Access::StorageWrite(_) => {
                (formats.get(format.storage_format()).storage, "storage")
            }
            Access::TransferSrc | Access::TransferDst => (features.transfer, "transfer"),
            _ => (true, ""),
        };
        if !supported {
            return Err(fail(format!(
                "format {format:?} does not support {what} on this device"
            )));
        }
        if access.is_attachment() && (range.level_count != 1 || range.layer_count != 1) {
            return Err(fail(
                "an attachment is one mip level of one layer; name it with a range".into(),
            ));
        }
        Ok(())
    }

    fn check_conflicts(&self, p: usize) -> Result<(), GraphError> {
        let pass = &self.passes[p];
        // Pairs within one resource only: a pass that samples 30,000 materials' resources
        // compared every access with every other (74% of a frame's CPU time).
        let mut by_resource: Vec<usize> = (0..pass.accesses.len()).collect();
        by_resource.sort_by_key(|&i| (pass.accesses[i].handle.resource, i));
        let groups = by_resource
            .chunk_by(|&x, &y| pass.accesses[x].handle.resource == pass.accesses[y].handle.resource);
        for group in groups {
            for (i, &x) in group.iter().enumerate() {
                let a = &pass.accesses[x];
                for &y in &group[i + 1..] {
                    let b = &pass.accesses[y];
                    let resource = &self.resources[a.handle.resource];
                    let overlap = !resource.kind.is_image() || self.range_of(a).overlaps(&self.range_of(b));
                    if !overlap {
                        continue;
                    }
                    let (sa, sb) = (a.access.state(), b.access.state());
                    let both_read = a.writes.is_none() && b.writes.is_none();
                    let storage_rw = matches!(
                        (a.access, b.access),
                        (
                            Access::StorageRead(_) | Access::StorageWrite(_),
                            Access::StorageRead(_) | Access::StorageWrite(_)
                        )
                    ) && (a.writes.is_none() || b.writes.is_none());
                    let compatible =
                        (both_read && (!resource.kind.is_image() || sa.same_layout(sb))) || storage_rw;
                    if !compatible {
                        return Err(GraphError::ConflictingAccess {
                            pass: pass.name.clone(),
                            resource: resource.name.clone(),
                            first: access_name(a.access),
                            second: access_name(b.access),
                        });
                    }
                }
            }
        }
        Ok(())
    }
}

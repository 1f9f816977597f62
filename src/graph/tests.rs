//! Graph compilation on synthetic graphs, with no GPU: culling, ordering, exact barrier
//! lists, load/store inference, lifetimes and every compile error.

use super::*;
use crate::gpu::{FormatFeatures, ImageUsage, LoadOp, ShaderStage, StoreOp};
use crate::render::add_mip_chain_passes;

const SAMPLED: Access = Access::SampledRead(ShaderStage::Fragment);

fn formats() -> DeviceFormats {
    let colour = FormatFeatures {
        sampled: true,
        linear_filter: true,
        storage: true,
        colour_attachment: true,
        depth_stencil_attachment: false,
        blit: true,
        transfer: true,
    };
    let depth = FormatFeatures {
        depth_stencil_attachment: true,
        sampled: true,
        transfer: true,
        ..Default::default()
    };
    // A format that can only be sampled, to test unsupported accesses.
    let srgb = FormatFeatures {
        sampled: true,
        linear_filter: true,
        ..Default::default()
    };
    DeviceFormats::from_table([
        (Format::Rgba8Unorm, colour),
        (Format::Rgba16Float, colour),
        (Format::DepthStencil, depth),
        (Format::Rgba8Srgb, srgb),
    ])
}

fn colour_desc() -> TransientImageDesc {
    TransientImageDesc::new(ImageSize::Output, Format::Rgba8Unorm)
}

fn clear_value() -> ClearValue {
    ClearValue::Colour([0.0; 4])
}

fn nothing(_: &mut PassContext<'_, '_>) -> crate::Result<()> {
    Ok(())
}

fn compile(graph: &FrameGraph<'_>) -> CompiledGraph {
    let compiled = graph.compile(&formats()).expect("the graph compiles");
    for plan in &compiled.passes {
        for b in plan.barriers.iter().chain(&compiled.final_barriers) {
            assert!(
                !(b.src.stage_names().contains("ALL_COMMANDS")
                    && b.dst.stage_names().contains("ALL_COMMANDS")),
                "ALL_COMMANDS -> ALL_COMMANDS barrier: {b:?}"
            );
        }
    }
    compiled
}

fn names(graph: &FrameGraph<'_>, compiled: &CompiledGraph) -> Vec<String> {
    compiled
        .passes
        .iter()
        .map(|p| graph.passes[p.pass].name.clone())
        .collect()
}

fn barrier(resource: impl Node, src: SyncState, dst: SyncState, range: Subresources) -> PlannedBarrier {
    PlannedBarrier {
        resource: resource.handle().resource,
        src,
        dst,
        range: Some(range),
    }
}

#[test]
fn culls_passes_nothing_uses_and_keeps_side_effects() {
    let mut g = FrameGraph::new(8, 8);
    let mut a = g.create_image("a", colour_desc());
    let mut unused = g.create_image("unused", colour_desc());
    g.pass("make a", QueueType::Graphics)
        .clear(&mut a, Access::ColourAttachment, clear_value())
        .record(nothing);
    let make_unused = g
        .pass("make unused", QueueType::Graphics)
        .clear(&mut unused, Access::ColourAttachment, clear_value())
        .record(nothing);
    g.pass("use a", QueueType::Graphics)
        .read(a, SAMPLED)
        .side_effect()
        .record(nothing);
    g.pass("side effect alone", QueueType::Compute)
        .side_effect()
        .record(nothing);
    let compiled = compile(&g);
    assert_eq!(names(&g, &compiled), ["make a", "use a", "side effect alone"]);
    assert_eq!(compiled.culled, vec![make_unused.index()]);
}

#[test]
fn a_clear_makes_the_previous_writer_dead() {
    let mut g = FrameGraph::new(8, 8);
    let mut t = g.create_image("t", colour_desc());
    let first = g
        .pass("first", QueueType::Graphics)
        .clear(&mut t, Access::ColourAttachment, clear_value())
        .record(nothing);
    g.pass("second", QueueType::Graphics)
        .clear(&mut t, Access::ColourAttachment, clear_value())
        .record(nothing);
    g.pass("reader", QueueType::Graphics)
        .read(t, SAMPLED)
        .side_effect()
        .record(nothing);
    let compiled = compile(&g);
    assert_eq!(names(&g, &compiled), ["second", "reader"]);
    assert_eq!(compiled.culled, vec![first.index()]);
}

#[test]
fn orders_by_dependencies_not_declaration() {
    let mut g = FrameGraph::new(8, 8);
    let t = g.create_image("t", colour_desc());
    // Declared first, but reads version 1, which the later-declared pass writes.
    g.pass("consumer", QueueType::Graphics)
        .read(t.at_version(1), SAMPLED)
        .side_effect()
        .record(nothing);
    let mut t1 = t;
    g.pass("producer", QueueType::Graphics)
        .clear(&mut t1, Access::ColourAttachment, clear_value())
        .record(nothing);
    // A later writer of `t` must wait for the consumer (write after read).
    g.pass("overwriter", QueueType::Graphics)
        .write(&mut t1, Access::ColourAttachment)
        .side_effect()
        .record(nothing);
    let compiled = compile(&g);
    assert_eq!(names(&g, &compiled), ["producer", "consumer", "overwriter"]);
}

#[test]
fn barriers_write_then_sample_then_sample() {
    let mut g = FrameGraph::new(8, 8);
    let t = g.create_image("t", colour_desc());
    let mut t1 = t;
    g.pass("draw", QueueType::Graphics)
        .clear(&mut t1, Access::ColourAttachment, clear_value())
        .record(nothing);
    for name in ["sample 1", "sample 2"] {
        g.pass(name, QueueType::Graphics)
            .read(t1, SAMPLED)
            .side_effect()
            .record(nothing);
    }
    let compiled = compile(&g);
    let one = Subresources::all(1, 1);
    let colour = Access::ColourAttachment.state();
    assert_eq!(
        compiled.passes[0].barriers,
        vec![barrier(t, SyncState::UNDEFINED, colour, one)]
    );
    assert_eq!(
        compiled.passes[1].barriers,
        vec![barrier(t, colour.write_part(), SAMPLED.state(), one)]
    );
    assert!(
        compiled.passes[2].barriers.is_empty(),
        "sample -> sample needs no barrier"
    );
    assert!(
        compiled.final_barriers.is_empty(),
        "a transient has no final state"
    );
    assert_eq!(compiled.barrier_count(), 2);
    // The masks are the narrow ones.
    let b = compiled.passes[1].barriers[0];
    assert_eq!(b.src.stage_names(), "COLOR_ATTACHMENT_OUTPUT");
    assert_eq!(b.src.access_names(), "COLOR_ATTACHMENT_WRITE");
    assert_eq!(b.dst.stage_names(), "FRAGMENT_SHADER");
    assert_eq!(b.dst.access_names(), "SHADER_SAMPLED_READ");
    assert_eq!(
        (b.src.layout_name().as_str(), b.dst.layout_name().as_str()),
        ("COLOR_ATTACHMENT_OPTIMAL", "SHADER_READ_ONLY_OPTIMAL")
    );
}

#[test]
fn barrier_attachment_to_transfer() {
    let mut g = FrameGraph::new(8, 8);
    let mut t = g.create_image("t", colour_desc());
    g.pass("draw", QueueType::Graphics)
        .clear(&mut t, Access::ColourAttachment, clear_value())
        .record(nothing);
    g.pass("copy", QueueType::Transfer)
        .read(t, Access::TransferSrc)
        .side_effect()
        .record(nothing);
    let compiled = compile(&g);
    let b = compiled.passes[1].barriers[0];
    assert_eq!(compiled.passes[1].barriers.len(), 1);
    assert_eq!(b.src, Access::ColourAttachment.state().write_part());
    assert_eq!(b.dst, Access::TransferSrc.state());
    assert_eq!(b.dst.layout_name(), "TRANSFER_SRC_OPTIMAL");
    assert_eq!(b.dst.stage_names(), "COPY | BLIT");
    assert_eq!(b.dst.access_names(), "TRANSFER_READ");
}

#[test]
fn barriers_of_a_mip_chain_level_by_level() {
    let mut g = FrameGraph::new(8, 8);
    let t = g.create_image(
        "t",
        TransientImageDesc::new(ImageSize::Absolute(8, 8), Format::Rgba8Unorm).with_mips(4),
    );
    let mut t1 = t;
    g.pass("upload", QueueType::Transfer)
        .write_range(&mut t1, Access::TransferDst, Subresources::level(0))
        .record(nothing);
    let chain = add_mip_chain_passes(&mut g, t1, 4);
    g.pass("sample", QueueType::Graphics)
        .read(chain, SAMPLED)
        .side_effect()
        .record(nothing);
    let compiled = compile(&g);
    assert_eq!(
        names(&g, &compiled),
        ["upload", "mip 1 (blit)", "mip 2 (blit)", "mip 3 (blit)", "sample"]
    );
    let (src, dst) = (Access::TransferSrc.state(), Access::TransferDst.state());
    for level in 1..4u32 {
        assert_eq!(
            compiled.passes[level as usize].barriers,
            vec![
                barrier(t, dst.write_part(), src, Subresources::level(level - 1)),
                barrier(t, SyncState::UNDEFINED, dst, Subresources::level(level)),
            ],
            "mip {level}"
        );
    }
    // Levels 0..2 were last read by blits (execution dependency only), level 3 was written.
    assert_eq!(
        compiled.passes[4].barriers,
        vec![
            barrier(
                t,
                src.execution_only(),
                SAMPLED.state(),
                Subresources {
                    level_count: 3,
                    ..Subresources::level(0)
                }
            ),
            barrier(t, dst.write_part(), SAMPLED.state(), Subresources::level(3)),
        ]
    );
}

#[test]
fn load_and_store_ops_follow_the_data() {
    let mut g = FrameGraph::new(8, 8);
    let mut colour = g.create_image("colour", colour_desc());
    let mut depth = g.create_image(
        "depth",
        TransientImageDesc::new(ImageSize::Output, Format::DepthStencil),
    );
    g.pass("draw", QueueType::Graphics)
        .clear(&mut colour, Access::ColourAttachment, clear_value())
        .clear(
            &mut depth,
            Access::DepthStencilWrite,
            ClearValue::DepthStencil(1.0, 0),
        )
        .record(nothing);
    g.pass("overlay", QueueType::Graphics)
        .write(&mut colour, Access::ColourAttachment)
        .record(nothing);
    let mut scratch = g.create_image("scratch", colour_desc());
    g.pass("scratch", QueueType::Graphics)
        .write(&mut scratch, Access::ColourAttachment)
        .read(colour, SAMPLED)
        .side_effect()
        .record(nothing);
    let compiled = compile(&g);
    let draw_plan = &compiled.passes[0];
    assert_eq!(draw_plan.attachments.len(), 2);
    let (c, d) = (draw_plan.attachments[0], draw_plan.attachments[1]);
    assert!(!c.depth && d.depth, "colour first, then depth");
    assert_eq!(
        (c.load, c.store),
        (LoadOp::Clear(clear_value()), StoreOp::Store),
        "kept for the overlay"
    );
    assert_eq!(d.store, StoreOp::DontCare, "depth is never read again");
    let overlay_plan = &compiled.passes[1].attachments[0];
    assert_eq!(
        (overlay_plan.load, overlay_plan.store),
        (LoadOp::Load, StoreOp::Store)
    );
    let scratch_plan = &compiled.passes[2].attachments[0];
    assert_eq!(
        (scratch_plan.load, scratch_plan.store),
        (LoadOp::DontCare, StoreOp::DontCare)
    );
}

#[test]
fn depth_and_stencil_load_ops_are_inferred_each() {
    // Pass 1 clears both and writes the stencil; pass 2 clears only depth (a mirror's reset)
    // and must load the stencil; pass 3 clears only the stencil and must load depth.
    let mut g = FrameGraph::new(8, 8);
    let mut colour = g.create_image("colour", colour_desc());
    let mut depth = g.create_image(
        "depth",
        TransientImageDesc::new(ImageSize::Output, Format::DepthStencil),
    );
    let ds = Access::DepthStencilWrite;
    g.pass("mark", QueueType::Graphics)
        .clear(&mut colour, Access::ColourAttachment, clear_value())
        .clear(&mut depth, ds, ClearValue::DepthStencil(1.0, 0))
        .record(nothing);
    let mark = depth;
    g.pass("reset depth", QueueType::Graphics)
        .write(&mut colour, Access::ColourAttachment)
        .clear(&mut depth, ds, ClearValue::Depth(1.0))
        .record(nothing);
    g.pass("reset stencil", QueueType::Graphics)
        .write(&mut colour, Access::ColourAttachment)
        .clear(&mut depth, ds, ClearValue::Stencil(3))
        .record(nothing);
    g.pass("readback", QueueType::Transfer)
        .read(colour, Access::TransferSrc)
        .side_effect()
        .record(nothing);
    let compiled = compile(&g);
    assert_eq!(
        names(&g, &compiled),
        ["mark", "reset depth", "reset stencil", "readback"]
    );
    let depth_plan = |p: usize| *compiled.passes[p].attachments.iter().find(|a| a.depth).unwrap();
    let mark_plan = depth_plan(0);
    assert_eq!(
        (mark_plan.load, mark_plan.stencil_load),
        (
            LoadOp::Clear(ClearValue::DepthStencil(1.0, 0)),
            LoadOp::Clear(ClearValue::DepthStencil(1.0, 0))
        )
    );
    assert_eq!(
        mark_plan.stencil_store,
        StoreOp::Store,
        "the stencil is needed by the next pass"
    );
    let reset = depth_plan(1);
    assert_eq!(
        (reset.load, reset.stencil_load),
        (LoadOp::Clear(ClearValue::Depth(1.0)), LoadOp::Load)
    );
    let stencil = depth_plan(2);
    assert_eq!(
        (stencil.load, stencil.stencil_load),
        (LoadOp::Load, LoadOp::Clear(ClearValue::Stencil(3)))
    );
    assert_eq!(
        stencil.store,
        StoreOp::DontCare,
        "nothing reads depth after the last pass"
    );
    // A depth-only clear keeps the stencil, so "mark" is not culled as dead.
    assert!(compiled.culled.is_empty());
    let _ = mark;
}

#[test]
fn a_cube_is_square_with_six_layers() {
    for desc in [
        TransientImageDesc::new(ImageSize::Absolute(4, 4), Format::Rgba8Unorm)
            .cube()
            .with_layers(1),
        TransientImageDesc::new(ImageSize::Absolute(4, 2), Format::Rgba8Unorm).cube(),
    ] {
        let mut g = FrameGraph::new(8, 8);
        let mut cube = g.create_image("cube", desc);
        g.pass("fill", QueueType::Graphics)
            .write(&mut cube, Access::TransferDst)
            .side_effect()
            .record(nothing);
        assert!(g.compile(&formats()).is_err(), "{desc:?} compiled");
    }
}

#[test]
fn layers_of_a_cube_are_rendered_and_sampled_one_by_one() {
    let mut g = FrameGraph::new(8, 8);
    let cube = g.create_image(
        "cube",
        TransientImageDesc::new(ImageSize::Absolute(4, 4), Format::Rgba8Unorm).cube(),
    );
    let mut faces = cube;
    for layer in 0..6 {
        let range = Subresources {
            base_layer: layer,
            ..Subresources::level(0)
        };
        g.pass(&format!("face {layer}"), QueueType::Graphics)
            .clear_range(&mut faces, Access::ColourAttachment, range, clear_value())
            .record(nothing);
    }
    g.pass("sample", QueueType::Graphics)
        .read(faces, SAMPLED)
        .side_effect()
        .record(nothing);
    let compiled = compile(&g);
    // A clear of one face keeps the others: no face pass is culled.
    assert_eq!(compiled.passes.len(), 7, "{:?}", compiled.culled);
    let colour = Access::ColourAttachment.state();
    for layer in 0..6u32 {
        let plan = &compiled.passes[layer as usize];
        let range = Subresources {
            base_layer: layer,
            ..Subresources::level(0)
        };
        assert_eq!(
            plan.barriers,
            vec![barrier(cube, SyncState::UNDEFINED, colour, range)],
            "face {layer}"
        );
        assert_eq!((plan.attachments[0].layer, plan.attachments[0].level), (layer, 0));
    }
    // One barrier moves all six faces to sampling.
    assert_eq!(
        compiled.passes[6].barriers,
        vec![barrier(
            cube,
            colour.write_part(),
            SAMPLED.state(),
            Subresources::all(1, 6)
        )]
    );
    assert_eq!(
        compiled.image_usage[cube.handle().resource],
        ImageUsage::COLOUR_ATTACHMENT | ImageUsage::SAMPLED
    );
}

#[test]
fn layered_levels_are_tracked_apart() {
    // Layer 1 level 1 written; layer 0 level 1 untouched: only layer 1's barrier waits.
    let mut g = FrameGraph::new(8, 8);
    let t = g.create_image(
        "array",
        TransientImageDesc::new(ImageSize::Absolute(8, 8), Format::Rgba8Unorm)
            .with_mips(2)
            .with_layers(2),
    );
    let at = |level: u32, layer: u32| Subresources {
        base_level: level,
        level_count: 1,
        base_layer: layer,
        layer_count: 1,
    };
    let mut t1 = t;
    g.pass("write 1/1", QueueType::Transfer)
        .write_range(&mut t1, Access::TransferDst, at(1, 1))
        .record(nothing);
    g.pass("read all", QueueType::Transfer)
        .read(t1, Access::TransferSrc)
        .side_effect()
        .record(nothing);
    let compiled = compile(&g);
    let (dst, src) = (Access::TransferDst.state(), Access::TransferSrc.state());
    let barriers = &compiled.passes[1].barriers;
    assert!(
        barriers.contains(&barrier(t, dst.write_part(), src, at(1, 1))),
        "{barriers:?}"
    );
    assert!(
        barriers
            .iter()
            .any(|b| b.src == SyncState::UNDEFINED && b.range.is_some_and(|r| r.base_layer == 0)),
        "layer 0 comes from nothing: {barriers:?}"
    );
}

#[test]
fn error_a_cube_that_is_not_square() {
    let mut g = FrameGraph::new(8, 4);
    let mut cube = g.create_image(
        "sky",
        TransientImageDesc::new(ImageSize::Output, Format::Rgba8Unorm).cube(),
    );
    g.pass("p", QueueType::Graphics)
        .clear_range(
            &mut cube,
            Access::ColourAttachment,
            Subresources::level(0),
            clear_value(),
        )
        .side_effect()
        .record(nothing);
    let e = error_of(&g);
    assert!(
        matches!(e, GraphError::InvalidResource { ref resource, .. } if resource == "sky"),
        "{e}"
    );
    assert!(e.to_string().contains("8x4"), "{e}");
}

#[test]
fn lifetimes_and_usage_are_inferred() {
    let mut g = FrameGraph::new(16, 8);
    let a = g.create_image("a", colour_desc());
    let b = g.create_image(
        "b",
        TransientImageDesc::new(ImageSize::Relative(0.5), Format::Rgba8Unorm),
    );
    let (mut a1, mut b1) = (a, b);
    g.pass("p0", QueueType::Graphics)
        .clear(&mut a1, Access::ColourAttachment, clear_value())
        .record(nothing);
    g.pass("p1", QueueType::Graphics)
        .read(a1, SAMPLED)
        .write(&mut b1, Access::ColourAttachment)
        .record(nothing);
    g.pass("p2", QueueType::Transfer)
        .read(b1, Access::TransferSrc)
        .side_effect()
        .record(nothing);
    let compiled = compile(&g);
    let (ra, rb) = (a.handle().resource, b.handle().resource);
    assert_eq!(compiled.lifetimes[ra], Some((0, 1)));
    assert_eq!(compiled.lifetimes[rb], Some((1, 2)));
    assert_eq!(compiled.extents[rb], Some((8, 4)));
    assert_eq!(
        compiled.image_usage[ra],
        ImageUsage::COLOUR_ATTACHMENT | ImageUsage::SAMPLED
    );
    assert_eq!(
        compiled.image_usage[rb],
        ImageUsage::COLOUR_ATTACHMENT | ImageUsage::TRANSFER_SRC
    );
}

fn error_of(graph: &FrameGraph<'_>) -> GraphError {
    graph.compile(&formats()).expect_err("the graph must not compile")
}

#[test]
fn error_read_before_write() {
    let mut g = FrameGraph::new(8, 8);
    let t = g.create_image("never written", colour_desc());
    g.pass("reader", QueueType::Graphics)
        .read(t, SAMPLED)
        .side_effect()
        .record(nothing);
    let e = error_of(&g);
    assert_eq!(
        e,
        GraphError::ReadBeforeWrite {
            pass: "reader".into(),
            resource: "never written".into(),
            version: 0
        }
    );
    assert!(e.to_string().contains("`reader` reads `never written`"));
}

#[test]
fn error_cycle() {
    let mut g = FrameGraph::new(8, 8);
    let mut x = g.create_image("x", colour_desc());
    let mut y = g.create_image("y", colour_desc());
    // a reads what b writes, and b what a writes.
    g.pass("a", QueueType::Graphics)
        .clear(&mut x, Access::ColourAttachment, clear_value())
        .read(y.at_version(1), SAMPLED)
        .side_effect()
        .record(nothing);
    g.pass("b", QueueType::Graphics)
        .clear(&mut y, Access::ColourAttachment, clear_value())
        .read(x, SAMPLED)
        .record(nothing);
    match error_of(&g) {
        GraphError::Cycle { passes } => {
            assert_eq!(passes.len(), 3);
            assert_eq!(passes.first(), passes.last());
            assert!(passes.contains(&"a".to_string()) && passes.contains(&"b".to_string()));
        }
        other => panic!("expected a cycle, got {other}"),
    }
}

#[test]
fn error_conflicting_accesses_in_one_pass() {
    let mut g = FrameGraph::new(8, 8);
    let mut t = g.create_image("t", colour_desc());
    g.pass("make", QueueType::Graphics)
        .clear(&mut t, Access::ColourAttachment, clear_value())
        .record(nothing);
    let t1 = t;
    g.pass("feedback", QueueType::Graphics)
        .read(t1, SAMPLED)
        .write(&mut t, Access::ColourAttachment)
        .side_effect()
        .record(nothing);
    let e = error_of(&g);
    assert!(
        matches!(e, GraphError::ConflictingAccess { ref pass, ref resource, .. } if pass == "feedback" && resource == "t"),
        "{e}"
    );
}

#[test]
fn disjoint_mip_levels_in_one_pass_do_not_conflict() {
    let mut g = FrameGraph::new(8, 8);
    let mut t = g.create_image(
        "t",
        TransientImageDesc::new(ImageSize::Absolute(8, 8), Format::Rgba8Unorm).with_mips(2),
    );
    g.pass("level 0", QueueType::Transfer)
        .write_range(&mut t, Access::TransferDst, Subresources::level(0))
        .record(nothing);
    let t1 = t;
    g.pass("level 1", QueueType::Transfer)
        .read_range(t1, Access::TransferSrc, Subresources::level(0))
        .write_range(&mut t, Access::TransferDst, Subresources::level(1))
        .side_effect()
        .record(nothing);
    compile(&g);
}

#[test]
fn error_unsupported_accesses() {
    type Build = Box<dyn Fn(&mut FrameGraph<'_>)>;
    let one =
        |access: Access, queue: QueueType, desc: TransientImageDesc, range: Option<Subresources>| -> Build {
            Box::new(move |g| {
                let mut t = g.create_image("t", desc);
                let pass = g.pass("p", queue);
                let pass = match (access, range) {
                    (Access::DepthStencilWrite, _) => {
                        pass.clear(&mut t, access, ClearValue::DepthStencil(1.0, 0))
                    }
                    (_, Some(range)) => pass.write_range(&mut t, access, range),
                    _ => pass.clear(&mut t, access, clear_value()),
                };
                pass.side_effect().record(nothing);
            })
        };
    let cases: Vec<(&str, Build)> = vec![
        (
            "depth attachment on a colour format",
            one(
                Access::DepthStencilWrite,
                QueueType::Graphics,
                colour_desc(),
                None,
            ),
        ),
        (
            "colour attachment on a sample-only format",
            one(
                Access::ColourAttachment,
                QueueType::Graphics,
                TransientImageDesc::new(ImageSize::Output, Format::Rgba8Srgb),
                None,
            ),
        ),
        (
            "a mip level the image does not have",
            one(
                Access::TransferDst,
                QueueType::Transfer,
                colour_desc(),
                Some(Subresources::level(3)),
            ),
        ),
        (
            "a buffer access on an image",
            Box::new(|g| {
                let mut t = g.create_image("t", colour_desc());
                g.pass("p0", QueueType::Transfer)
                    .write(&mut t, Access::TransferDst)
                    .record(nothing);
                g.pass("p", QueueType::Graphics)
                    .read(t, Access::VertexBuffer)
                    .side_effect()
                    .record(nothing);
            }),
        ),
        (
            "an attachment in a transfer pass",
            one(Access::ColourAttachment, QueueType::Transfer, colour_desc(), None),
        ),
        (
            "multisampled transient",
            one(
                Access::ColourAttachment,
                QueueType::Graphics,
                TransientImageDesc {
                    samples: 4,
                    ..colour_desc()
                },
                None,
            ),
        ),
        (
            "an attachment over several mip levels",
            one(
                Access::ColourAttachment,
                QueueType::Graphics,
                colour_desc().with_mips(3),
                None,
            ),
        ),
        (
            "an attachment over several layers",
            one(
                Access::ColourAttachment,
                QueueType::Graphics,
                colour_desc().with_layers(2),
                None,
            ),
        ),
    ];
    for (what, build) in cases {
        let mut g = FrameGraph::new(8, 8);
        build(&mut g);
        match g.compile(&formats()) {
            Err(GraphError::UnsupportedAccess { pass, resource, .. }) => {
                assert_eq!((pass.as_str(), resource.as_str()), ("p", "t"), "{what}");
            }
            other => panic!("{what}: expected UnsupportedAccess, got {other:?}"),
        }
    }
}

#[test]
fn error_stale_write() {
    let mut g = FrameGraph::new(8, 8);
    let mut t = g.create_image("t", colour_desc());
    g.pass("a", QueueType::Graphics)
        .clear(&mut t, Access::ColourAttachment, clear_value())
        .record(nothing);
    let mut stale = t;
    g.pass("b", QueueType::Graphics)
        .write(&mut t, Access::ColourAttachment)
        .record(nothing);
    g.pass("c", QueueType::Graphics)
        .write(&mut stale, Access::ColourAttachment)
        .side_effect()
        .record(nothing);
    let e = error_of(&g);
    assert_eq!(
        e,
        GraphError::StaleWrite {
            pass: "c".into(),
            other: "b".into(),
            resource: "t".into(),
            from: 1
        }
    );
}

#[test]
fn dot_shows_passes_versions_culling_and_barriers() {
    let mut g = FrameGraph::new(8, 8);
    let mut t = g.create_image("scene", colour_desc());
    g.pass("draw", QueueType::Graphics)
        .clear(&mut t, Access::ColourAttachment, clear_value())
        .record(nothing);
    let mut u = g.create_image("u", colour_desc());
    g.pass("unused", QueueType::Graphics)
        .clear(&mut u, Access::ColourAttachment, clear_value())
        .record(nothing);
    g.pass("post", QueueType::Graphics)
        .read(t, SAMPLED)
        .side_effect()
        .record(nothing);
    let dot = g.to_dot(&compile(&g));
    assert!(dot.starts_with("digraph frame {"));
    assert!(dot.contains("1. draw (Graphics)") && dot.contains("2. post (Graphics)"));
    assert!(dot.contains("unused (culled)") && dot.contains("style=\"rounded,dashed\""));
    assert!(dot.contains("scene v1"));
    assert!(dot.contains("barrier: scene: COLOR_ATTACHMENT_OPTIMAL -> SHADER_READ_ONLY_OPTIMAL"));
}

#[test]
fn nodes_name_their_resource_and_version() {
    let mut g = FrameGraph::new(8, 8);
    let mut a = g.create_image("first", colour_desc());
    let b = g.create_image("second", colour_desc());
    assert_eq!((a.handle().resource(), a.handle().version()), (0, 0));
    assert_eq!((b.handle().resource(), b.handle().version()), (1, 0));
    let pass = g
        .pass("draw", QueueType::Graphics)
        .read(b, SAMPLED)
        .write(&mut a, Access::ColourAttachment)
        .record(nothing);
    assert_eq!(
        (a.handle().resource(), a.handle().version()),
        (0, 1),
        "a write moves the node on"
    );
    assert_eq!((g.resource_name(a), g.resource_name(b)), ("first", "second"));
    assert_eq!(g.pass_name(pass), "draw");
    let debug = format!("{g:?}");
    assert!(
        debug.contains("first") && debug.contains("second") && debug.contains("draw"),
        "{debug}"
    );
}

#[test]
fn a_bound_set_declares_what_the_calls_it_stands_for_would() {
    let compute = ShaderStage::Compute;
    let chain = TransientImageDesc::new(ImageSize::Absolute(8, 8), Format::Rgba8Unorm).with_mips(3);
    let declare = |bound: bool| {
        let mut graph = FrameGraph::new(8, 8);
        let source = graph.create_image("source", colour_desc());
        let mut target = graph.create_image("target", chain);
        let mut buffer = graph.create_buffer("buffer", TransientBufferDesc { size: 64 });
        let pass = graph.pass("p", QueueType::Compute);
        let pass = if bound {
            pass.bind([
                Bind::storage_read(source, compute),
                Bind::storage_range(&mut target, Subresources::level(1), compute),
                Bind::storage_buffer_write(&mut buffer, compute),
            ])
            .0
        } else {
            pass.read(source, Access::StorageRead(compute))
                .write_range(&mut target, Access::StorageWrite(compute), Subresources::level(1))
                .write(&mut buffer, Access::StorageWrite(compute))
        };
        pass.record(nothing);
        (graph.passes[0].accesses.clone(), target, buffer)
    };
    let (bound, bound_target, bound_buffer) = declare(true);
    let (called, called_target, called_buffer) = declare(false);
    assert_eq!(bound, called);
    assert_eq!(bound.len(), 3);
    // The written nodes moved to the versions the pass produces.
    assert_eq!((bound_target, bound_buffer), (called_target, called_buffer));
    assert_eq!(bound_target.handle().version(), 1);
}

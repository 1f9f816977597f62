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

fn barrier(resource: Handle, src: SyncState, dst: SyncState, range: Subresources) -> PlannedBarrier {
    PlannedBarrier {
        resource: resource.resource,
        src,
        dst,
        range: Some(range),
    }
}

#[test]
fn culls_passes_nothing_uses_and_keeps_side_effects() {
    let mut g = FrameGraph::new(8, 8);
    let a = g.create_image("a", colour_desc());
    let unused = g.create_image("unused", colour_desc());
    let make_a = g.add_pass("make a", QueueType::Graphics);
    let a1 = g.clear(make_a, a, Access::ColourAttachment, clear_value());
    let make_unused = g.add_pass("make unused", QueueType::Graphics);
    g.clear(make_unused, unused, Access::ColourAttachment, clear_value());
    let use_a = g.add_pass("use a", QueueType::Graphics);
    g.read(use_a, a1, SAMPLED);
    g.set_side_effect(use_a);
    let alone = g.add_pass("side effect alone", QueueType::Compute);
    g.set_side_effect(alone);
    let compiled = compile(&g);
    assert_eq!(names(&g, &compiled), ["make a", "use a", "side effect alone"]);
    assert_eq!(compiled.culled, vec![make_unused.index()]);
}

#[test]
fn a_clear_makes_the_previous_writer_dead() {
    let mut g = FrameGraph::new(8, 8);
    let t = g.create_image("t", colour_desc());
    let first = g.add_pass("first", QueueType::Graphics);
    let t1 = g.clear(first, t, Access::ColourAttachment, clear_value());
    let second = g.add_pass("second", QueueType::Graphics);
    let t2 = g.clear(second, t1, Access::ColourAttachment, clear_value());
    let reader = g.add_pass("reader", QueueType::Graphics);
    g.read(reader, t2, SAMPLED);
    g.set_side_effect(reader);
    let compiled = compile(&g);
    assert_eq!(names(&g, &compiled), ["second", "reader"]);
    assert_eq!(compiled.culled, vec![first.index()]);
}

#[test]
fn orders_by_dependencies_not_declaration() {
    let mut g = FrameGraph::new(8, 8);
    let t = g.create_image("t", colour_desc());
    // Declared first, but reads what the later-declared pass writes.
    let consumer = g.add_pass("consumer", QueueType::Graphics);
    let producer = g.add_pass("producer", QueueType::Graphics);
    let t1 = g.clear(producer, t, Access::ColourAttachment, clear_value());
    g.read(consumer, t1, SAMPLED);
    g.set_side_effect(consumer);
    // A later writer of `t` must wait for the consumer (write after read).
    let overwriter = g.add_pass("overwriter", QueueType::Graphics);
    let t2 = g.write(overwriter, t1, Access::ColourAttachment);
    g.set_side_effect(overwriter);
    let _ = t2;
    let compiled = compile(&g);
    assert_eq!(names(&g, &compiled), ["producer", "consumer", "overwriter"]);
}

#[test]
fn barriers_write_then_sample_then_sample() {
    let mut g = FrameGraph::new(8, 8);
    let t = g.create_image("t", colour_desc());
    let draw = g.add_pass("draw", QueueType::Graphics);
    let t1 = g.clear(draw, t, Access::ColourAttachment, clear_value());
    let first = g.add_pass("sample 1", QueueType::Graphics);
    g.read(first, t1, SAMPLED);
    g.set_side_effect(first);
    let second = g.add_pass("sample 2", QueueType::Graphics);
    g.read(second, t1, SAMPLED);
    g.set_side_effect(second);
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
    let t = g.create_image("t", colour_desc());
    let draw = g.add_pass("draw", QueueType::Graphics);
    let t1 = g.clear(draw, t, Access::ColourAttachment, clear_value());
    let copy = g.add_pass("copy", QueueType::Transfer);
    g.read(copy, t1, Access::TransferSrc);
    g.set_side_effect(copy);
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
    let upload = g.add_pass("upload", QueueType::Transfer);
    let t1 = g.write_range(upload, t, Access::TransferDst, Subresources::level(0));
    let chain = add_mip_chain_passes(&mut g, t1, 4);
    let sample = g.add_pass("sample", QueueType::Graphics);
    g.read(sample, chain, SAMPLED);
    g.set_side_effect(sample);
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
    let colour = g.create_image("colour", colour_desc());
    let depth = g.create_image(
        "depth",
        TransientImageDesc::new(ImageSize::Output, Format::DepthStencil),
    );
    let draw = g.add_pass("draw", QueueType::Graphics);
    let c1 = g.clear(draw, colour, Access::ColourAttachment, clear_value());
    g.clear(
        draw,
        depth,
        Access::DepthStencilWrite,
        ClearValue::DepthStencil(1.0, 0),
    );
    let overlay = g.add_pass("overlay", QueueType::Graphics);
    let c2 = g.write(overlay, c1, Access::ColourAttachment);
    let scratch = g.create_image("scratch", colour_desc());
    let scratch_pass = g.add_pass("scratch", QueueType::Graphics);
    g.write(scratch_pass, scratch, Access::ColourAttachment);
    g.read(scratch_pass, c2, SAMPLED);
    g.set_side_effect(scratch_pass);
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
fn lifetimes_and_usage_are_inferred() {
    let mut g = FrameGraph::new(16, 8);
    let a = g.create_image("a", colour_desc());
    let b = g.create_image(
        "b",
        TransientImageDesc::new(ImageSize::Relative(0.5), Format::Rgba8Unorm),
    );
    let p0 = g.add_pass("p0", QueueType::Graphics);
    let a1 = g.clear(p0, a, Access::ColourAttachment, clear_value());
    let p1 = g.add_pass("p1", QueueType::Graphics);
    g.read(p1, a1, SAMPLED);
    let b1 = g.write(p1, b, Access::ColourAttachment);
    let p2 = g.add_pass("p2", QueueType::Transfer);
    g.read(p2, b1, Access::TransferSrc);
    g.set_side_effect(p2);
    let compiled = compile(&g);
    assert_eq!(compiled.lifetimes[a.resource], Some((0, 1)));
    assert_eq!(compiled.lifetimes[b.resource], Some((1, 2)));
    assert_eq!(compiled.extents[b.resource], Some((8, 4)));
    assert_eq!(
        compiled.image_usage[a.resource],
        ImageUsage::COLOUR_ATTACHMENT | ImageUsage::SAMPLED
    );
    assert_eq!(
        compiled.image_usage[b.resource],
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
    let p = g.add_pass("reader", QueueType::Graphics);
    g.read(p, t, SAMPLED);
    g.set_side_effect(p);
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
    let x = g.create_image("x", colour_desc());
    let y = g.create_image("y", colour_desc());
    let a = g.add_pass("a", QueueType::Graphics);
    let b = g.add_pass("b", QueueType::Graphics);
    let x1 = g.clear(a, x, Access::ColourAttachment, clear_value());
    let y1 = g.clear(b, y, Access::ColourAttachment, clear_value());
    g.read(a, y1, SAMPLED);
    g.read(b, x1, SAMPLED);
    g.set_side_effect(a);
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
    let t = g.create_image("t", colour_desc());
    let p0 = g.add_pass("make", QueueType::Graphics);
    let t1 = g.clear(p0, t, Access::ColourAttachment, clear_value());
    let p1 = g.add_pass("feedback", QueueType::Graphics);
    g.read(p1, t1, SAMPLED);
    g.write(p1, t1, Access::ColourAttachment);
    g.set_side_effect(p1);
    let e = error_of(&g);
    assert!(
        matches!(e, GraphError::ConflictingAccess { ref pass, ref resource, .. } if pass == "feedback" && resource == "t"),
        "{e}"
    );
}

#[test]
fn disjoint_mip_levels_in_one_pass_do_not_conflict() {
    let mut g = FrameGraph::new(8, 8);
    let t = g.create_image(
        "t",
        TransientImageDesc::new(ImageSize::Absolute(8, 8), Format::Rgba8Unorm).with_mips(2),
    );
    let p0 = g.add_pass("level 0", QueueType::Transfer);
    let t1 = g.write_range(p0, t, Access::TransferDst, Subresources::level(0));
    let p1 = g.add_pass("level 1", QueueType::Transfer);
    g.read_range(p1, t1, Access::TransferSrc, Subresources::level(0));
    g.write_range(p1, t1, Access::TransferDst, Subresources::level(1));
    g.set_side_effect(p1);
    compile(&g);
}

#[test]
fn error_unsupported_accesses() {
    type Build = Box<dyn Fn(&mut FrameGraph<'_>)>;
    let cases: Vec<(&str, Build)> = vec![
        (
            "depth attachment on a colour format",
            Box::new(|g| {
                let t = g.create_image("t", colour_desc());
                let p = g.add_pass("p", QueueType::Graphics);
                g.clear(p, t, Access::DepthStencilWrite, ClearValue::DepthStencil(1.0, 0));
                g.set_side_effect(p);
            }),
        ),
        (
            "colour attachment on a sample-only format",
            Box::new(|g| {
                let t = g.create_image("t", TransientImageDesc::new(ImageSize::Output, Format::Rgba8Srgb));
                let p = g.add_pass("p", QueueType::Graphics);
                g.clear(p, t, Access::ColourAttachment, clear_value());
                g.set_side_effect(p);
            }),
        ),
        (
            "a mip level the image does not have",
            Box::new(|g| {
                let t = g.create_image("t", colour_desc());
                let p = g.add_pass("p", QueueType::Transfer);
                g.write_range(p, t, Access::TransferDst, Subresources::level(3));
                g.set_side_effect(p);
            }),
        ),
        (
            "a buffer access on an image",
            Box::new(|g| {
                let t = g.create_image("t", colour_desc());
                let p0 = g.add_pass("p0", QueueType::Transfer);
                let t1 = g.write(p0, t, Access::TransferDst);
                let p = g.add_pass("p", QueueType::Graphics);
                g.read(p, t1, Access::VertexBuffer);
                g.set_side_effect(p);
            }),
        ),
        (
            "an attachment in a transfer pass",
            Box::new(|g| {
                let t = g.create_image("t", colour_desc());
                let p = g.add_pass("p", QueueType::Transfer);
                g.clear(p, t, Access::ColourAttachment, clear_value());
                g.set_side_effect(p);
            }),
        ),
        (
            "multisampled transient",
            Box::new(|g| {
                let t = g.create_image(
                    "t",
                    TransientImageDesc {
                        samples: 4,
                        ..colour_desc()
                    },
                );
                let p = g.add_pass("p", QueueType::Graphics);
                g.clear(p, t, Access::ColourAttachment, clear_value());
                g.set_side_effect(p);
            }),
        ),
        (
            "an attachment over several mip levels",
            Box::new(|g| {
                let t = g.create_image("t", colour_desc().with_mips(3));
                let p = g.add_pass("p", QueueType::Graphics);
                g.clear(p, t, Access::ColourAttachment, clear_value());
                g.set_side_effect(p);
            }),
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
    let t = g.create_image("t", colour_desc());
    let a = g.add_pass("a", QueueType::Graphics);
    let t1 = g.clear(a, t, Access::ColourAttachment, clear_value());
    let b = g.add_pass("b", QueueType::Graphics);
    g.write(b, t1, Access::ColourAttachment);
    let c = g.add_pass("c", QueueType::Graphics);
    g.write(c, t1, Access::ColourAttachment);
    g.set_side_effect(c);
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
    let t = g.create_image("scene", colour_desc());
    let draw = g.add_pass("draw", QueueType::Graphics);
    let t1 = g.clear(draw, t, Access::ColourAttachment, clear_value());
    let unused = g.add_pass("unused", QueueType::Graphics);
    let u = g.create_image("u", colour_desc());
    g.clear(unused, u, Access::ColourAttachment, clear_value());
    let post = g.add_pass("post", QueueType::Graphics);
    g.read(post, t1, SAMPLED);
    g.set_side_effect(post);
    let dot = g.to_dot(&compile(&g));
    assert!(dot.starts_with("digraph frame {"));
    assert!(dot.contains("1. draw (Graphics)") && dot.contains("2. post (Graphics)"));
    assert!(dot.contains("unused (culled)") && dot.contains("style=\"rounded,dashed\""));
    assert!(dot.contains("scene v1"));
    assert!(dot.contains("barrier: scene: COLOR_ATTACHMENT_OPTIMAL -> SHADER_READ_ONLY_OPTIMAL"));
}

//! Graphviz export: passes (in execution order, culled ones dashed), resource versions, the
//! reads and writes between them, and the barriers recorded before each pass.

use std::fmt::Write as _;

use super::compile::{CompiledGraph, PlannedBarrier};
use super::{FrameGraph, ResourceKind};

fn escape(text: &str) -> String {
    text.replace('\\', "\\\\").replace('"', "\\\"")
}

impl FrameGraph<'_> {
    fn barrier_line(&self, b: &PlannedBarrier) -> String {
        let name = &self.resources[b.resource].name;
        let range = match b.range {
            Some(r) if r.level_count > 1 || r.base_level > 0 => {
                format!(" mips {}..{}", r.base_level, r.base_level + r.level_count - 1)
            }
            _ => String::new(),
        };
        let layout = if b.range.is_some() && b.src.layout_name() != b.dst.layout_name() {
            format!(" {} -> {}", b.src.layout_name(), b.dst.layout_name())
        } else {
            String::new()
        };
        format!(
            "{name}{range}:{layout} [{} -> {}]",
            b.src.stage_names(),
            b.dst.stage_names()
        )
    }

    /// The graph in Graphviz dot, as `compiled` plans it (`dot -Tpng` draws it).
    pub fn to_dot(&self, compiled: &CompiledGraph) -> String {
        let mut out =
            String::from("digraph frame {\n  rankdir=TB;\n  node [fontname=\"Helvetica\", fontsize=10];\n");
        out.push_str("  edge [fontname=\"Helvetica\", fontsize=9];\n");
        for (position, plan) in compiled.passes.iter().enumerate() {
            let pass = &self.passes[plan.pass];
            let mut label = format!("{}. {} ({:?})\\l", position + 1, escape(&pass.name), pass.queue);
            if pass.side_effect {
                label.push_str("side effect\\l");
            }
            for b in &plan.barriers {
                let _ = write!(label, "barrier: {}\\l", escape(&self.barrier_line(b)));
            }
            for a in &plan.attachments {
                let name = escape(&self.resources[a.resource].name);
                let _ = if a.depth {
                    write!(
                        label,
                        "attachment {name}: depth load {:?}, store {:?}; stencil load {:?}, store {:?}\\l",
                        a.load, a.store, a.stencil_load, a.stencil_store
                    )
                } else {
                    write!(
                        label,
                        "attachment {name}: load {:?}, store {:?}\\l",
                        a.load, a.store
                    )
                };
            }
            let _ = writeln!(
                out,
                "  p{} [shape=box, style=\"rounded,filled\", fillcolor=\"#cfe2ff\", label=\"{label}\"];",
                plan.pass
            );
        }
        for &p in &compiled.culled {
            let _ = writeln!(
                out,
                "  p{p} [shape=box, style=\"rounded,dashed\", color=gray50, fontcolor=gray50, label=\"{} (culled)\"];",
                escape(&self.passes[p].name)
            );
        }
        // One node per resource version that some pass touches.
        let mut versions = std::collections::BTreeSet::new();
        for pass in &self.passes {
            for a in &pass.accesses {
                if a.writes.is_none() || (!self.discards(a) && a.handle.version > 0) {
                    versions.insert(a.handle);
                }
                if let Some(v) = a.writes {
                    versions.insert(super::Handle {
                        resource: a.handle.resource,
                        version: v,
                    });
                }
            }
        }
        for h in &versions {
            let resource = &self.resources[h.resource];
            let (shape, colour) = match resource.kind {
                ResourceKind::ImportedImage { .. } | ResourceKind::ImportedBuffer { .. } => {
                    ("doubleoctagon", "#ffe8b3")
                }
                ResourceKind::TransientImage(_) | ResourceKind::TransientBuffer(_) => ("ellipse", "#e2f0d9"),
            };
            let _ = writeln!(
                out,
                "  r{}v{} [shape={shape}, style=filled, fillcolor=\"{colour}\", label=\"{} v{}\"];",
                h.resource,
                h.version,
                escape(&resource.name),
                h.version
            );
        }
        for (p, pass) in self.passes.iter().enumerate() {
            let culled = compiled.culled.contains(&p);
            let style = if culled {
                ", style=dashed, color=gray50"
            } else {
                ""
            };
            for a in &pass.accesses {
                let access = format!("{:?}", a.access);
                match a.writes {
                    None => {
                        let _ = writeln!(
                            out,
                            "  r{}v{} -> p{p} [label=\"{access}\"{style}];",
                            a.handle.resource, a.handle.version
                        );
                    }
                    Some(v) => {
                        if !self.discards(a) && a.handle.version > 0 {
                            let _ = writeln!(
                                out,
                                "  r{}v{} -> p{p} [label=\"keeps\", style=dotted];",
                                a.handle.resource, a.handle.version
                            );
                        }
                        let verb = if a.clear.is_some() {
                            format!("clear + {access}")
                        } else {
                            access
                        };
                        let _ = writeln!(
                            out,
                            "  p{p} -> r{}v{v} [label=\"{verb}\"{style}];",
                            a.handle.resource
                        );
                    }
                }
            }
        }
        if !compiled.final_barriers.is_empty() {
            let mut label = String::from("end of frame\\l");
            for b in &compiled.final_barriers {
                let _ = write!(label, "barrier: {}\\l", escape(&self.barrier_line(b)));
            }
            let _ = writeln!(out, "  end [shape=note, label=\"{label}\"];");
            if let Some(last) = compiled.passes.last() {
                let _ = writeln!(out, "  p{} -> end [style=invis];", last.pass);
            }
        }
        out.push_str(
            "  legend [shape=note, fontsize=9, label=\"passes: boxes, numbered in execution order; dashed: culled\\l\
             imported resources: double octagons; transients: ellipses; vN: version N\\l\
             barrier: resource: old layout -> new layout [source stages -> destination stages]\\l\"];\n",
        );
        out.push_str("}\n");
        out
    }
}

//! Per-subresource synchronization state, and the barriers each new access needs.
//!
//! For each mip level of each layer the tracker keeps the image layout, the last write (its
//! stages and write accesses), the reads since that write, and which reads a barrier has
//! already made the write visible to. A new access then needs:
//! - a layout transition when the layout changes (waiting for the last write and every read
//!   since, making the write available);
//! - for a write in the same layout: a barrier after the last write (write-after-write) and
//!   an execution dependency on the reads since (write-after-read);
//! - for a read in the same layout: a barrier after the last write, unless one already made
//!   it visible to this stage and access. Two reads need nothing between them.

use crate::gpu::{Subresources, SyncState};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct SubState {
    layout: SyncState,
    /// Stages and write accesses of the last write; `UNDEFINED` when none is pending.
    write: SyncState,
    /// Stages (and accesses) of the reads since the last write.
    reads: SyncState,
    /// What barriers since the last write already made it visible to.
    visible: SyncState,
}

pub(crate) struct SubresourceTracker {
    levels: u32,
    /// One per (layer, level); inline for the usual single subresource (no allocation).
    states: smallvec::SmallVec<[SubState; 1]>,
}

impl SubresourceTracker {
    pub(crate) fn new(levels: u32, layers: u32, initial: SyncState) -> Self {
        let state = if initial.writes() {
            SubState {
                layout: initial,
                write: initial.write_part(),
                reads: SyncState::UNDEFINED,
                visible: SyncState::UNDEFINED,
            }
        } else {
            SubState {
                layout: initial,
                write: SyncState::UNDEFINED,
                reads: initial.execution_only(),
                visible: SyncState::UNDEFINED,
            }
        };
        Self {
            levels,
            states: smallvec::smallvec![state; (levels * layers) as usize],
        }
    }

    /// The stages (and pending writes) of everything since the last barrier-relevant write,
    /// over all subresources: what must finish before the memory can be reused.
    pub(crate) fn pending(&self) -> SyncState {
        self.states
            .iter()
            .fold(SyncState::UNDEFINED, |acc, s| acc.union(s.write).union(s.reads))
    }

    /// Applies an access to `range`; returns the barriers it needs, merged over runs of
    /// levels (then layers) that need the same one.
    #[cfg(test)]
    pub(crate) fn access(
        &mut self,
        range: Subresources,
        next: SyncState,
        writes: bool,
    ) -> Vec<(Subresources, SyncState, SyncState)> {
        let mut barriers = Vec::new();
        self.access_each(range, next, writes, |sub, src, dst| {
            barriers.push((sub, src, dst))
        });
        barriers
    }

    /// [`access`](Self::access), handing each barrier to `emit` instead of returning them.
    pub(crate) fn access_each(
        &mut self,
        range: Subresources,
        next: SyncState,
        writes: bool,
        mut emit: impl FnMut(Subresources, SyncState, SyncState),
    ) {
        // Most accesses touch one subresource: no runs to merge, and no allocation (a
        // returned Vec per access was a third of the allocations of a compile).
        if range.level_count == 1 && range.layer_count == 1 {
            let index = (range.base_layer * self.levels + range.base_level) as usize;
            if let Some((src, dst)) = step(&mut self.states[index], next, writes) {
                emit(range, src, dst);
            }
            return;
        }
        let mut per_layer: Vec<Vec<(Subresources, SyncState, SyncState)>> = Vec::new();
        for layer in range.base_layer..range.base_layer + range.layer_count {
            let mut runs: Vec<(Subresources, SyncState, SyncState)> = Vec::new();
            for level in range.base_level..range.base_level + range.level_count {
                let index = (layer * self.levels + level) as usize;
                let Some((src, dst)) = step(&mut self.states[index], next, writes) else {
                    continue;
                };
                match runs.last_mut() {
                    Some((sub, s, d))
                        if *s == src && *d == dst && sub.base_level + sub.level_count == level =>
                    {
                        sub.level_count += 1;
                    }
                    _ => runs.push((
                        Subresources {
                            base_level: level,
                            level_count: 1,
                            base_layer: layer,
                            layer_count: 1,
                        },
                        src,
                        dst,
                    )),
                }
            }
            per_layer.push(runs);
        }
        // Merge a layer into the previous one when their runs are identical but for the layer.
        let mut merged: Vec<Vec<(Subresources, SyncState, SyncState)>> = Vec::new();
        for runs in per_layer {
            let same = merged
                .last()
                .is_some_and(|prev: &Vec<(Subresources, SyncState, SyncState)>| {
                    prev.len() == runs.len()
                        && prev.iter().zip(&runs).all(|(a, b)| {
                            a.1 == b.1
                                && a.2 == b.2
                                && a.0.base_level == b.0.base_level
                                && a.0.level_count == b.0.level_count
                                && a.0.base_layer + a.0.layer_count == b.0.base_layer
                        })
                });
            if same {
                for run in merged.last_mut().unwrap() {
                    run.0.layer_count += 1;
                }
            } else {
                merged.push(runs);
            }
        }
        for (sub, src, dst) in merged.into_iter().flatten() {
            emit(sub, src, dst);
        }
    }
}

/// Advances one subresource; returns the barrier (src, dst) the access needs, if any.
fn step(state: &mut SubState, next: SyncState, writes: bool) -> Option<(SyncState, SyncState)> {
    let layout_change = !state.layout.same_layout(next);
    let pending = state.write.union(state.reads.execution_only());
    let barrier = if layout_change {
        // The transition waits for everything since the last write, and makes that write
        // available; from a fresh resource it waits for nothing.
        Some((pending.with_layout_of(state.layout), next))
    } else if writes {
        (!pending.is_undefined_stage()).then_some((pending.with_layout_of(state.layout), next))
    } else if !state.write.is_undefined_stage() && !state.visible.covers(next) {
        Some((state.write.with_layout_of(state.layout), next))
    } else {
        None
    };
    if writes {
        *state = SubState {
            layout: next,
            write: next.write_part(),
            reads: SyncState::UNDEFINED,
            visible: SyncState::UNDEFINED,
        };
    } else if layout_change {
        // The transition is itself a write, visible to `next` already; later readers in
        // other stages chain on `next`'s stages.
        *state = SubState {
            layout: next,
            write: next.execution_only(),
            reads: next,
            visible: next,
        };
    } else {
        state.reads = state.reads.union(next);
        if barrier.is_some() {
            state.visible = state.visible.union(next);
        }
    }
    barrier
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::{Access, ShaderStage};

    fn one() -> Subresources {
        Subresources::all(1, 1)
    }

    #[test]
    fn write_then_sample_then_sample() {
        let mut t = SubresourceTracker::new(1, 1, SyncState::UNDEFINED);
        let colour = Access::ColourAttachment.state();
        let sampled = Access::SampledRead(ShaderStage::Fragment).state();
        let first = t.access(one(), colour, true);
        assert_eq!(first, vec![(one(), SyncState::UNDEFINED, colour)]);
        let second = t.access(one(), sampled, false);
        assert_eq!(second, vec![(one(), colour.write_part(), sampled)]);
        assert!(
            t.access(one(), sampled, false).is_empty(),
            "sample after sample needs no barrier"
        );
    }

    #[test]
    fn read_in_a_second_stage_gets_its_own_visibility() {
        let mut t = SubresourceTracker::new(1, 1, SyncState::UNDEFINED);
        let storage = Access::StorageWrite(ShaderStage::Compute).state();
        t.access(one(), storage, true);
        let compute_read = Access::StorageRead(ShaderStage::Compute).state();
        assert_eq!(t.access(one(), compute_read, false).len(), 1);
        let vertex_read = Access::StorageRead(ShaderStage::Vertex).state();
        assert_eq!(
            t.access(one(), vertex_read, false),
            vec![(one(), storage.write_part(), vertex_read)]
        );
        assert!(t.access(one(), compute_read, false).is_empty());
    }

    #[test]
    fn storage_writes_in_one_layout_are_ordered_and_made_visible() {
        // Compute write, then a compute read-modify-write, then a compute read, all in
        // GENERAL: no transition, so only these barriers order them.
        let mut t = SubresourceTracker::new(1, 1, SyncState::UNDEFINED);
        let write = Access::StorageWrite(ShaderStage::Compute).state();
        let read = Access::StorageRead(ShaderStage::Compute).state();
        assert_eq!(
            t.access(one(), write, true).len(),
            1,
            "the transition from UNDEFINED"
        );
        assert_eq!(
            t.access(one(), write, true),
            vec![(one(), write.write_part(), write)],
            "write after write waits for the first write and makes it visible"
        );
        assert_eq!(
            t.access(one(), read, false),
            vec![(one(), write.write_part(), read)],
            "read after write"
        );
        assert!(
            t.access(one(), read, false).is_empty(),
            "a second read needs nothing"
        );
        let again = t.access(one(), write, true);
        assert_eq!(again.len(), 1, "write after read");
        assert!(again[0].1.covers(read.execution_only()), "waits for the read");
    }

    #[test]
    fn write_after_read_waits_for_the_readers_only() {
        let mut t = SubresourceTracker::new(1, 1, SyncState::UNDEFINED);
        let dst = Access::TransferDst.state();
        t.access(one(), dst, true);
        let src = Access::TransferSrc.state();
        t.access(one(), src, false);
        let again = t.access(one(), dst, true);
        // Layout changes back, so it is a transition that waits for the copy read.
        assert_eq!(again.len(), 1);
        assert_eq!(again[0].1.stage_names(), src.stage_names());
        assert_eq!(again[0].1.access_names(), "NONE");
    }

    fn range(levels: (u32, u32), layers: (u32, u32)) -> Subresources {
        Subresources {
            base_level: levels.0,
            level_count: levels.1,
            base_layer: layers.0,
            layer_count: layers.1,
        }
    }

    #[test]
    fn barriers_merge_over_layers_whose_runs_match() {
        let mut t = SubresourceTracker::new(3, 6, SyncState::UNDEFINED);
        let colour = Access::ColourAttachment.state();
        let dst = Access::TransferDst.state();
        let sampled = Access::SampledRead(ShaderStage::Fragment).state();
        assert_eq!(
            t.access(range((0, 3), (0, 6)), colour, true),
            vec![(range((0, 3), (0, 6)), SyncState::UNDEFINED, colour)],
            "one barrier for every level of every layer"
        );
        assert_eq!(
            t.access(range((0, 3), (2, 1)), dst, true),
            vec![(range((0, 3), (2, 1)), colour.write_part(), dst)]
        );
        // Level 1 of every layer: layer 2 comes from another state, so three ranges.
        assert_eq!(
            t.access(range((1, 1), (0, 6)), sampled, false),
            vec![
                (range((1, 1), (0, 2)), colour.write_part(), sampled),
                (range((1, 1), (2, 1)), dst.write_part(), sampled),
                (range((1, 1), (3, 3)), colour.write_part(), sampled),
            ]
        );
        // Every level of layers 0 and 1: level 1 needs nothing now, so each layer has two
        // runs (levels 0 and 2), and the layers merge run by run.
        assert_eq!(
            t.access(range((0, 3), (0, 2)), sampled, false),
            vec![
                (range((0, 1), (0, 2)), colour.write_part(), sampled),
                (range((2, 1), (0, 2)), colour.write_part(), sampled),
            ]
        );
    }
}

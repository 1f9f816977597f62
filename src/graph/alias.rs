//! Memory aliasing for transient images: those whose lifetimes (first to last pass that uses
//! them) don't overlap may share memory. Planning is pure arithmetic on sizes and alignments.

use super::compile::CompiledGraph;
use crate::gpu::SyncState;

/// One transient image that needs memory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AliasRequest {
    /// Index of the resource.
    pub resource: usize,
    /// First and last pass position using it (inclusive).
    pub lifetime: (usize, usize),
    /// Bytes.
    pub size: u64,
    /// Offset alignment.
    pub alignment: u64,
}

/// Where each transient lives: a block and an offset in it.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct AliasPlan {
    /// `(resource, block, offset)` for each request.
    pub placements: Vec<(usize, usize, u64)>,
    /// Size of each block.
    pub block_sizes: Vec<u64>,
    /// What the requests add up to without aliasing.
    pub requested: u64,
    requests: Vec<AliasRequest>,
}

impl AliasPlan {
    /// Bytes allocated.
    pub fn allocated(&self) -> u64 {
        self.block_sizes.iter().sum()
    }

    /// Bytes saved by aliasing.
    pub fn saved(&self) -> u64 {
        self.requested - self.allocated()
    }

    /// Resources placed earlier in overlapping memory of the same block (and so finished
    /// before `resource` starts).
    pub fn predecessors(&self, resource: usize) -> Vec<usize> {
        let Some(&(_, block, offset)) = self.placements.iter().find(|p| p.0 == resource) else {
            return Vec::new();
        };
        let me = self
            .requests
            .iter()
            .find(|r| r.resource == resource)
            .expect("placed requests are kept");
        self.placements
            .iter()
            .filter(|&&(other, b, o)| {
                let them = self
                    .requests
                    .iter()
                    .find(|r| r.resource == other)
                    .expect("placed requests are kept");
                other != resource
                    && b == block
                    && o < offset + me.size
                    && offset < o + them.size
                    && them.lifetime.1 < me.lifetime.0
            })
            .map(|p| p.0)
            .collect()
    }
}

fn overlaps(a: (usize, usize), b: (usize, usize)) -> bool {
    a.0 <= b.1 && b.0 <= a.1
}

fn align_up(value: u64, alignment: u64) -> u64 {
    value.div_ceil(alignment.max(1)) * alignment.max(1)
}

/// Places the requests in one block, largest first, each at the lowest aligned offset that no
/// placed resource with an overlapping lifetime occupies. With `enabled` false, each request
/// gets a block of its own.
pub fn plan_aliasing(requests: &[AliasRequest], enabled: bool) -> AliasPlan {
    let requested = requests.iter().map(|r| r.size).sum();
    let mut plan = AliasPlan {
        requested,
        requests: requests.to_vec(),
        ..AliasPlan::default()
    };
    if !enabled {
        for (block, r) in requests.iter().enumerate() {
            plan.placements.push((r.resource, block, 0));
            plan.block_sizes.push(r.size);
        }
        return plan;
    }
    let mut sorted: Vec<&AliasRequest> = requests.iter().collect();
    sorted.sort_by_key(|r| (std::cmp::Reverse(r.size), r.resource));
    let mut placed: Vec<(&AliasRequest, u64)> = Vec::new();
    for request in sorted {
        let mut busy: Vec<(u64, u64)> = placed
            .iter()
            .filter(|(other, _)| overlaps(other.lifetime, request.lifetime))
            .map(|(other, offset)| (*offset, offset + other.size))
            .collect();
        busy.sort_unstable();
        let mut offset = 0;
        for (start, end) in busy {
            if offset + request.size <= start {
                break;
            }
            offset = offset.max(align_up(end, request.alignment));
        }
        placed.push((request, offset));
    }
    let size = placed.iter().map(|(r, o)| o + r.size).max().unwrap_or(0);
    if !placed.is_empty() {
        plan.block_sizes.push(size);
    }
    plan.placements = placed.into_iter().map(|(r, o)| (r.resource, 0, o)).collect();
    plan.placements.sort_unstable();
    plan
}

/// Makes each aliased image's first barrier also wait for the last use of the images that
/// used its memory before it.
pub(crate) fn apply(compiled: &mut CompiledGraph, plan: &AliasPlan, last_use: &[SyncState]) {
    for &(resource, _, _) in &plan.placements {
        let predecessors = plan.predecessors(resource);
        if predecessors.is_empty() {
            continue;
        }
        let Some((first, _)) = compiled.lifetimes[resource] else {
            continue;
        };
        let before = predecessors.iter().fold(SyncState::UNDEFINED, |acc, &p| {
            acc.union(last_use[p].write_part())
        });
        for barrier in compiled.passes[first]
            .barriers
            .iter_mut()
            .filter(|b| b.resource == resource)
        {
            barrier.src = barrier.src.union(before);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn req(resource: usize, lifetime: (usize, usize), size: u64) -> AliasRequest {
        AliasRequest {
            resource,
            lifetime,
            size,
            alignment: 256,
        }
    }

    #[test]
    fn disjoint_lifetimes_share_memory() {
        let requests = [req(0, (0, 1), 1000), req(1, (1, 2), 1000), req(2, (2, 3), 1000)];
        let plan = plan_aliasing(&requests, true);
        // 0 and 2 never live at once; 1 overlaps both.
        let offset = |r| plan.placements.iter().find(|p| p.0 == r).unwrap().2;
        assert_eq!(offset(0), offset(2));
        assert_ne!(offset(0), offset(1));
        assert_eq!(plan.allocated(), 1024 + 1000);
        assert_eq!(plan.saved(), 3000 - 2024);
        assert_eq!(plan.predecessors(2), vec![0]);
        assert!(plan.predecessors(0).is_empty());
    }

    #[test]
    fn overlapping_lifetimes_never_share() {
        let requests = [req(0, (0, 3), 512), req(1, (1, 2), 512), req(2, (3, 3), 512)];
        let plan = plan_aliasing(&requests, true);
        let span = |r: usize| {
            let (_, _, o) = *plan.placements.iter().find(|p| p.0 == r).unwrap();
            (o, o + 512)
        };
        for (a, b) in [(0, 1), (0, 2)] {
            let (sa, sb) = (span(a), span(b));
            assert!(
                sa.1 <= sb.0 || sb.1 <= sa.0,
                "{a} and {b} overlap in memory and in time"
            );
        }
        assert_eq!(span(1), span(2), "1 ends before 2 starts, so they share");
    }

    #[test]
    fn alignment_is_respected() {
        let requests = [
            req(0, (0, 0), 100),
            AliasRequest {
                resource: 1,
                lifetime: (0, 0),
                size: 10,
                alignment: 4096,
            },
        ];
        let plan = plan_aliasing(&requests, true);
        assert!(
            plan.placements
                .iter()
                .all(|&(r, _, o)| o % requests[r].alignment == 0)
        );
    }

    #[test]
    fn disabled_gives_each_its_own_block() {
        let requests = [req(0, (0, 1), 1000), req(1, (2, 3), 1000)];
        let plan = plan_aliasing(&requests, false);
        assert_eq!(plan.block_sizes, vec![1000, 1000]);
        assert_eq!(plan.saved(), 0);
    }

    #[test]
    fn predecessors_overlap_in_memory_and_end_before() {
        // Block 0: 0 [0, 100) and 1 [100, 200) touch without overlapping; 2 [50, 200)
        // overlaps both and starts after both end; 5 [60, 70) ends in the pass 2 starts;
        // 6 [200, 210) starts where 2 ends. Block 1: 3, overlapping 2's offsets only.
        let placed = [
            (0, (0, 0), 0, 0, 100),
            (1, (1, 1), 0, 100, 100),
            (2, (2, 2), 0, 50, 150),
            (3, (0, 0), 1, 60, 10),
            (5, (1, 2), 0, 60, 10),
            (6, (0, 0), 0, 200, 10),
        ];
        let plan = AliasPlan {
            placements: placed.iter().map(|&(r, _, b, o, _)| (r, b, o)).collect(),
            block_sizes: vec![210, 70],
            requested: placed.iter().map(|p| p.4).sum(),
            requests: placed
                .iter()
                .map(|&(resource, lifetime, _, _, size)| AliasRequest {
                    resource,
                    lifetime,
                    size,
                    alignment: 1,
                })
                .collect(),
        };
        assert_eq!(plan.predecessors(2), vec![0, 1]);
        assert_eq!(
            plan.predecessors(1),
            Vec::<usize>::new(),
            "0 ends where 1 begins in memory"
        );
        assert_eq!(plan.predecessors(5), vec![0]);
        assert!(plan.predecessors(6).is_empty());
        assert!(plan.predecessors(4).is_empty(), "not placed");
    }
}

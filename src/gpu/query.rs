//! Timestamp queries, for per-pass GPU timings.

use std::sync::Arc;

use ash::vk;

use super::context::{DeviceShared, GpuContext};
use crate::error::{Result, vk_error};

/// A pool of timestamp queries.
pub struct TimestampQueries {
    shared: Arc<DeviceShared>,
    pub(crate) raw: vk::QueryPool,
    count: u32,
}

impl TimestampQueries {
    /// A pool of `count` timestamps, or `None` when the graphics queue has no timestamps.
    pub fn new(ctx: &GpuContext, count: u32) -> Result<Option<Self>> {
        if ctx.capabilities().timestamp_valid_bits == 0 || count == 0 {
            return Ok(None);
        }
        let info = vk::QueryPoolCreateInfo::default()
            .query_type(vk::QueryType::TIMESTAMP)
            .query_count(count);
        // SAFETY: valid device and create info.
        let raw = unsafe { ctx.shared.device.create_query_pool(&info, None) }
            .map_err(vk_error("vkCreateQueryPool"))?;
        Ok(Some(Self {
            shared: ctx.shared.clone(),
            raw,
            count,
        }))
    }

    /// Number of queries.
    pub fn count(&self) -> u32 {
        self.count
    }

    /// The first `count` results in nanoseconds, after the submission that wrote them
    /// finished.
    pub fn read_ns(&self, count: u32) -> Result<Vec<f64>> {
        let mut ticks = vec![0u64; count as usize];
        // SAFETY: the queries were written by a submission the caller waited for.
        unsafe {
            self.shared.device.get_query_pool_results(
                self.raw,
                0,
                &mut ticks,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
            )
        }
        .map_err(vk_error("vkGetQueryPoolResults"))?;
        let caps = &self.shared.info.capabilities;
        let mask = if caps.timestamp_valid_bits >= 64 {
            u64::MAX
        } else {
            (1u64 << caps.timestamp_valid_bits) - 1
        };
        Ok(ticks
            .into_iter()
            .map(|t| (t & mask) as f64 * f64::from(caps.timestamp_period))
            .collect())
    }
}

impl Drop for TimestampQueries {
    fn drop(&mut self) {
        // SAFETY: no pending submission uses the pool.
        unsafe { self.shared.device.destroy_query_pool(self.raw, None) };
    }
}

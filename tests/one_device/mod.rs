//! One GPU test at a time in a test binary. The Khronos validation layer of Debian 12
//! (1.3.239) races when one thread creates or destroys a VkInstance or VkDevice while another
//! calls into a different device: its global table of dispatch keys is read and written
//! without a lock (KhronosGroup/Vulkan-ValidationLayers#4391). Tests run on threads, each with
//! its own context, so without this the suite crashes now and then (a SIGSEGV in the layer's
//! vkCreateSampler while another test's vkCreateDevice ran, from a core dump). Real programs
//! with one device, or without validation, are not affected.

use std::sync::{Mutex, MutexGuard};

static GPU: Mutex<()> = Mutex::new(());

/// Held for a test's whole run; a test that failed (and so poisoned the lock) does not stop
/// the others.
pub fn one_at_a_time() -> MutexGuard<'static, ()> {
    GPU.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

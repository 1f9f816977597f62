//! The validation canary: a debug-utils messenger that counts and logs every warning and error
//! the validation layers raise, so tests can assert that a run was clean.

use std::ffi::{CStr, c_void};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use ash::vk;

/// Most messages kept verbatim; the count keeps going past it.
const KEPT_MESSAGES: usize = 64;

#[derive(Default)]
struct CanaryState {
    count: AtomicUsize,
    messages: Mutex<Vec<String>>,
}

/// Counts validation warnings and errors for one Vulkan instance and everything created from
/// it. Clone it before dropping the context to read what teardown (object tracking) reported.
#[derive(Clone, Default)]
pub struct ValidationCanary(Arc<CanaryState>);

impl ValidationCanary {
    /// Number of warnings and errors raised so far.
    pub fn count(&self) -> usize {
        self.0.count.load(Ordering::SeqCst)
    }

    /// The first messages raised (up to 64), verbatim.
    pub fn messages(&self) -> Vec<String> {
        self.0.messages.lock().map(|m| m.clone()).unwrap_or_default()
    }

    /// Forgets what was counted so far (for a test that provokes an error on purpose).
    pub fn reset(&self) {
        self.0.count.store(0, Ordering::SeqCst);
        if let Ok(mut messages) = self.0.messages.lock() {
            messages.clear();
        }
    }

    fn record(&self, message: String) {
        self.0.count.fetch_add(1, Ordering::SeqCst);
        if let Ok(mut messages) = self.0.messages.lock() {
            if messages.len() < KEPT_MESSAGES {
                messages.push(message);
            }
        }
    }

    /// The pointer handed to Vulkan as the messenger's user data. It stays valid while the
    /// instance owns a clone of the canary, which outlives the messenger.
    pub(crate) fn as_user_data(&self) -> *mut c_void {
        Arc::as_ptr(&self.0) as *mut c_void
    }
}

impl std::fmt::Debug for ValidationCanary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ValidationCanary")
            .field("count", &self.count())
            .finish()
    }
}

/// Creation info for the messenger: warnings and errors of every type are counted; info and
/// verbose messages are only logged.
pub(crate) fn messenger_info(canary: &ValidationCanary) -> vk::DebugUtilsMessengerCreateInfoEXT<'static> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(
            vk::DebugUtilsMessageSeverityFlagsEXT::ERROR
                | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
                | vk::DebugUtilsMessageSeverityFlagsEXT::INFO,
        )
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(on_message))
        .user_data(canary.as_user_data())
}

unsafe extern "system" fn on_message(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: Vulkan passes valid callback data for the duration of the call; the user data is
    // the `CanaryState` behind an `Arc` the instance keeps alive (see `as_user_data`).
    let (text, state) = unsafe {
        let text = if data.is_null() || (*data).p_message.is_null() {
            String::from("(no message)")
        } else {
            CStr::from_ptr((*data).p_message).to_string_lossy().into_owned()
        };
        (text, &*(user_data as *const CanaryState))
    };
    let counted = severity.intersects(
        vk::DebugUtilsMessageSeverityFlagsEXT::ERROR | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING,
    );
    if counted {
        let canary = ValidationCanary(
            // SAFETY: `state` came from `Arc::as_ptr`; bump the count before re-wrapping so the
            // temporary Arc's drop leaves the instance's reference intact.
            unsafe {
                Arc::increment_strong_count(state);
                Arc::from_raw(state)
            },
        );
        if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
            log::error!("[vulkan {kind:?}] {text}");
        } else {
            log::warn!("[vulkan {kind:?}] {text}");
        }
        canary.record(text);
    } else {
        log::debug!("[vulkan {kind:?}] {text}");
    }
    vk::FALSE
}

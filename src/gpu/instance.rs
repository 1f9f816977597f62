//! The Vulkan instance: loader, validation layer and messenger, and the list of devices.

use std::ffi::{CStr, c_char};
use std::sync::Arc;

use ash::vk;

use super::capabilities::DeviceInfo;
use super::validation::{ValidationCanary, messenger_info};
use crate::error::{Error, Result, vk_error};

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// Owns the loader, the instance and the validation messenger. Shared (behind an `Arc`) by
/// the device, so it is destroyed last.
pub(crate) struct InstanceShared {
    /// Keeps the loader library loaded while the instance lives (and makes window surfaces,
    /// with the `window` feature).
    #[cfg_attr(not(feature = "window"), allow(dead_code))]
    pub(crate) entry: ash::Entry,
    pub(crate) instance: ash::Instance,
    pub(crate) debug_utils: Option<ash::ext::debug_utils::Instance>,
    messenger: vk::DebugUtilsMessengerEXT,
    pub(crate) canary: ValidationCanary,
    pub(crate) validation: bool,
    /// Whether dropping this destroys the instance (not when an engine's was adopted).
    pub(crate) owned: bool,
}

impl InstanceShared {
    /// Loads Vulkan and creates a 1.3 instance, with validation (and synchronization
    /// validation) when `validation` is set, and the instance extensions `extra` (a
    /// window's surface extensions).
    pub(crate) fn new(validation: bool, extra: &[&'static CStr]) -> Result<Arc<Self>> {
        // SAFETY: loading the system loader runs its initialisers; nothing else is in flight.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| Error::LoaderMissing(e.to_string()))?;

        // SAFETY: plain queries on a loaded entry.
        let layers = unsafe { entry.enumerate_instance_layer_properties() }
            .map_err(vk_error("vkEnumerateInstanceLayerProperties"))?;
        let has_layer = layers
            .iter()
            .any(|l| l.layer_name_as_c_str().is_ok_and(|n| n == VALIDATION_LAYER));
        if validation && !has_layer {
            return Err(Error::ValidationLayerMissing);
        }
        // SAFETY: as above.
        let extensions = unsafe { entry.enumerate_instance_extension_properties(None) }
            .map_err(vk_error("vkEnumerateInstanceExtensionProperties"))?;
        let has_extension = |name: &CStr| {
            extensions
                .iter()
                .any(|e| e.extension_name_as_c_str().is_ok_and(|n| n == name))
        };

        let mut layer_names: Vec<*const c_char> = Vec::new();
        let mut extension_names: Vec<*const c_char> = Vec::new();
        // Debug utils gives object names and pass labels even without validation.
        let debug_utils = has_extension(ash::ext::debug_utils::NAME) || validation;
        if debug_utils {
            extension_names.push(ash::ext::debug_utils::NAME.as_ptr());
        }
        for &name in extra {
            if !has_extension(name) {
                return Err(Error::Unsupported {
                    device: "the Vulkan loader".into(),
                    what: format!(
                        "instance extension {} (needed to present to a window; is the driver's WSI support installed?)",
                        name.to_string_lossy()
                    ),
                });
            }
            extension_names.push(name.as_ptr());
        }
        let mut validation_features_available = false;
        if validation {
            layer_names.push(VALIDATION_LAYER.as_ptr());
            // SAFETY: as above.
            let layer_extensions =
                unsafe { entry.enumerate_instance_extension_properties(Some(VALIDATION_LAYER)) }
                    .map_err(vk_error("vkEnumerateInstanceExtensionProperties"))?;
            validation_features_available = layer_extensions.iter().any(|e| {
                e.extension_name_as_c_str()
                    .is_ok_and(|n| n == ash::ext::validation_features::NAME)
            });
            if validation_features_available {
                extension_names.push(ash::ext::validation_features::NAME.as_ptr());
            } else {
                log::warn!("VK_EXT_validation_features is missing: synchronization validation is off");
            }
        }

        let canary = ValidationCanary::default();
        let app = vk::ApplicationInfo::default()
            .application_name(c"lightshow")
            .engine_name(c"lightshow")
            .api_version(vk::API_VERSION_1_3);
        let enabled = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enabled);
        // Chained into the create info so instance creation and destruction are covered too.
        let mut creation_messenger = messenger_info(&canary);
        let mut info = vk::InstanceCreateInfo::default()
            .application_info(&app)
            .enabled_layer_names(&layer_names)
            .enabled_extension_names(&extension_names);
        if validation {
            info = info.push_next(&mut creation_messenger);
            if validation_features_available {
                info = info.push_next(&mut features);
            }
        }
        // SAFETY: every pointer in `info` refers to locals that outlive the call.
        let instance = unsafe { entry.create_instance(&info, None) }.map_err(|result| match result {
            vk::Result::ERROR_INCOMPATIBLE_DRIVER => Error::NoDevice,
            result => Error::Vulkan {
                call: "vkCreateInstance",
                result: result.into(),
            },
        })?;

        let owned = true;
        Self::around(entry, instance, debug_utils, validation, owned, canary)
    }

    /// Wraps an instance an engine created. With `debug_utils` enabled on it, lightshow adds
    /// its own messenger (destroyed on drop) so validation messages reach its canary;
    /// `owned` says whether the instance is destroyed on drop.
    pub(crate) fn adopt(
        entry: ash::Entry,
        instance: ash::Instance,
        debug_utils: bool,
        validation: bool,
        owned: bool,
    ) -> Result<Arc<Self>> {
        Self::around(
            entry,
            instance,
            debug_utils,
            validation,
            owned,
            ValidationCanary::default(),
        )
    }

    /// The wrapper around a created or adopted instance: the debug-utils loader when the
    /// extension is enabled, and a messenger feeding `canary` when validation is on
    /// (without debug utils the layer cannot be heard, so validation counts as off).
    fn around(
        entry: ash::Entry,
        instance: ash::Instance,
        debug_utils: bool,
        validation: bool,
        owned: bool,
        canary: ValidationCanary,
    ) -> Result<Arc<Self>> {
        let (debug_utils, messenger) = if debug_utils {
            let loader = ash::ext::debug_utils::Instance::new(&entry, &instance);
            let messenger = if validation {
                // SAFETY: the canary the messenger points at is owned by `Self`, which
                // destroys the messenger before dropping it.
                unsafe { loader.create_debug_utils_messenger(&messenger_info(&canary), None) }
                    .map_err(vk_error("vkCreateDebugUtilsMessengerEXT"))?
            } else {
                vk::DebugUtilsMessengerEXT::null()
            };
            (Some(loader), messenger)
        } else {
            (None, vk::DebugUtilsMessengerEXT::null())
        };
        let validation = validation && debug_utils.is_some();
        Ok(Arc::new(Self {
            entry,
            instance,
            debug_utils,
            messenger,
            canary,
            validation,
            owned,
        }))
    }

    /// Every physical device with its properties and lightshow's view of its capabilities.
    pub(crate) fn devices(&self) -> Result<Vec<(vk::PhysicalDevice, DeviceInfo)>> {
        // SAFETY: the instance is alive for the call.
        let physical = unsafe { self.instance.enumerate_physical_devices() }
            .map_err(vk_error("vkEnumeratePhysicalDevices"))?;
        Ok(physical
            .into_iter()
            .enumerate()
            .map(|(index, pd)| (pd, DeviceInfo::query(&self.instance, pd, index)))
            .collect())
    }
}

impl Drop for InstanceShared {
    fn drop(&mut self) {
        // SAFETY: the device (which holds an Arc to this) is already gone; nothing else uses
        // the messenger or the instance.
        unsafe {
            if let Some(loader) = &self.debug_utils {
                if self.messenger != vk::DebugUtilsMessengerEXT::null() {
                    loader.destroy_debug_utils_messenger(self.messenger, None);
                }
            }
            if self.owned {
                self.instance.destroy_instance(None);
            }
        }
    }
}

/// Lists the Vulkan devices the loader sees, without creating a logical device.
pub fn list_devices() -> Result<Vec<DeviceInfo>> {
    let instance = InstanceShared::new(false, &[])?;
    Ok(instance.devices()?.into_iter().map(|(_, info)| info).collect())
}

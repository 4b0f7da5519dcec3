//! The GPU: instance, adapter and device, chosen from the environment (`WGPU_BACKEND`, `WGPU_ADAPTER_NAME`).

/// The apt line that installs Mesa's software Vulkan (lavapipe), for machines without a GPU.
pub const LAVAPIPE_INSTALL: &str =
    "apt-get install -y mesa-vulkan-drivers libvulkan1 libegl1 libegl-mesa0 libgl1-mesa-dri";

/// Why rendering could not start or finish.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No usable GPU adapter.
    #[error(
        "no GPU adapter found{detail}; for software rendering install Mesa lavapipe ({LAVAPIPE_INSTALL}) and try \
         WGPU_BACKEND=vulkan"
    )]
    NoAdapter {
        /// What was asked for and what was seen.
        detail: String,
    },
    /// The adapter refused to make a device.
    #[error("the GPU adapter '{adapter}' could not open a device: {message}")]
    Device {
        /// The adapter's name.
        adapter: String,
        /// wgpu's reason.
        message: String,
    },
    /// Reading a frame back failed.
    #[error("reading the frame back from the GPU failed: {0}")]
    Readback(String),
    /// A frame size of zero or beyond the device's limits.
    #[error("frame size {width}x{height} is not possible (1 to {max} pixels a side)")]
    Size {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
        /// The device's limit.
        max: u32,
    },
}

/// An open GPU device.
pub struct GpuContext {
    /// The wgpu instance (a window's surface is made from it).
    pub instance: wgpu::Instance,
    /// The adapter in use.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
}

impl GpuContext {
    /// A device for offscreen rendering, on the backends `WGPU_BACKEND` names (all by default).
    pub fn headless() -> Result<Self, RenderError> {
        Self::headless_on(None)
    }

    /// A device for offscreen rendering on `backends` when given (`WGPU_BACKEND` still wins when set), so golden
    /// images can pin one backend.
    pub fn headless_on(backends: Option<wgpu::Backends>) -> Result<Self, RenderError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if let (Some(b), None) = (backends, std::env::var_os("WGPU_BACKEND")) {
            desc.backends = b;
        }
        pollster::block_on(Self::with_instance(wgpu::Instance::new(desc), None))
    }

    /// A device that can present to `surface`, made from `instance`.
    pub fn for_surface(instance: wgpu::Instance, surface: &wgpu::Surface<'_>) -> Result<Self, RenderError> {
        pollster::block_on(Self::with_instance(instance, Some(surface)))
    }

    async fn with_instance(instance: wgpu::Instance, surface: Option<&wgpu::Surface<'_>>) -> Result<Self, RenderError> {
        let adapter = Self::choose_adapter(&instance, surface).await?;
        let info = adapter.get_info();
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("footfall"),
                required_features: wgpu::Features::empty(),
                required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
                ..Default::default()
            })
            .await
            .map_err(|e| RenderError::Device { adapter: info.name.clone(), message: e.to_string() })?;
        Ok(Self { instance, adapter, device, queue })
    }

    /// `WGPU_ADAPTER_NAME` (a case-insensitive substring) when set, else wgpu's default choice.
    async fn choose_adapter(
        instance: &wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<wgpu::Adapter, RenderError> {
        let adapters = instance.enumerate_adapters(wgpu::Backends::all()).await;
        let seen: Vec<String> =
            adapters.iter().map(|a| format!("{} ({:?})", a.get_info().name, a.get_info().backend)).collect();
        let usable = |a: &wgpu::Adapter| surface.is_none_or(|s| a.is_surface_supported(s));
        if let Ok(wanted) = std::env::var("WGPU_ADAPTER_NAME") {
            let wanted = wanted.to_lowercase();
            return adapters
                .into_iter()
                .find(|a| usable(a) && a.get_info().name.to_lowercase().contains(&wanted))
                .ok_or_else(|| RenderError::NoAdapter {
                    detail: format!(" matching WGPU_ADAPTER_NAME='{wanted}' (adapters seen: {})", list(&seen)),
                });
        }
        instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::from_env().unwrap_or_default(),
                compatible_surface: surface,
                ..Default::default()
            })
            .await
            .map_err(|e| RenderError::NoAdapter { detail: format!(" ({e}; adapters seen: {})", list(&seen)) })
    }

    /// One line naming the adapter, its backend and device type, for reports.
    pub fn describe(&self) -> String {
        let i = self.adapter.get_info();
        format!("{} ({:?}, {:?}, driver {} {})", i.name, i.backend, i.device_type, i.driver, i.driver_info)
    }
}

fn list(seen: &[String]) -> String {
    if seen.is_empty() { "none".into() } else { seen.join(", ") }
}

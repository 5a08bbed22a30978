//! Headless GPU access and frame readback: the device with no window (the software Vulkan adapter,
//! Mesa's lavapipe, on machines without a GPU), an offscreen colour texture, and its copy back
//! into an [`Image`] with wgpu's 256-byte row alignment undone.

use std::path::Path;

/// The format of offscreen frames: 8-bit sRGB, what a PNG holds.
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// What stops us getting a GPU.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    /// No adapter at all.
    #[error(
        "no GPU adapter found ({0}); install a Vulkan driver — on a machine without a GPU, Mesa's \
         software one: `apt-get install mesa-vulkan-drivers` — or choose one with WGPU_BACKEND / \
         WGPU_ADAPTER_NAME"
    )]
    NoAdapter(String),
    /// `WGPU_BACKEND` names no backend wgpu knows.
    #[error("WGPU_BACKEND={0:?} names no backend; use vulkan, gl, metal or dx12 (or unset it)")]
    NoSuchBackend(String),
    /// `WGPU_ADAPTER_NAME` names no adapter.
    #[error("WGPU_ADAPTER_NAME={0:?} matches none of the adapters: {1}")]
    NoSuchAdapter(String, String),
    /// The adapter refused a device.
    #[error("the GPU adapter {0} refused a device: {1}")]
    Device(String, String),
}

/// A device and queue, with the adapter they came from.
pub struct Gpu {
    /// The instance (kept for surfaces).
    pub instance: wgpu::Instance,
    /// The adapter chosen.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
}

impl Gpu {
    /// A device with no window: backends from `WGPU_BACKEND`, the adapter named by
    /// `WGPU_ADAPTER_NAME` if set, else the default one (`WGPU_POWER_PREF` honoured).
    pub fn headless() -> Result<Self, GpuError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: default_backends(),
            ..wgpu::InstanceDescriptor::new_without_display_handle_from_env()
        });
        Self::from_instance(instance, None)
    }

    /// The adapter and device for `instance`, compatible with `surface` if given.
    pub fn from_instance(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Self, GpuError> {
        pollster::block_on(Self::from_instance_async(instance, surface))
    }

    /// [`Gpu::from_instance`] without blocking: a browser page cannot block on the adapter's
    /// promise, so the web build awaits this in the page's event loop.
    pub async fn from_instance_async(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Self, GpuError> {
        let adapter = choose_adapter(&instance, surface).await?;
        let info = adapter.get_info();
        // WebGL2 offers less than the downlevel defaults (no storage buffers, smaller textures);
        // the renderer needs none of that, so the page asks for WebGL2's own limits there.
        let base = if cfg!(target_arch = "wasm32") && info.backend == wgpu::Backend::Gl {
            wgpu::Limits::downlevel_webgl2_defaults()
        } else {
            wgpu::Limits::downlevel_defaults()
        };
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("quadgait"),
                required_limits: base.using_resolution(adapter.limits()),
                ..Default::default()
            })
            .await
            .map_err(|e| GpuError::Device(info.name.clone(), e.to_string()))?;
        Ok(Gpu {
            instance,
            adapter,
            device,
            queue,
        })
    }

    /// One line naming the adapter: "llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)".
    pub fn describe(&self) -> String {
        let info = self.adapter.get_info();
        format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type)
    }
}

/// `WGPU_BACKEND` if set, else the primary backends (Vulkan, Metal, DX12): the GL backend's EGL
/// probing prints Wayland errors on machines without a display and adds no adapter that lavapipe
/// does not already give.
pub fn default_backends() -> wgpu::Backends {
    wgpu::Backends::from_env().unwrap_or(wgpu::Backends::PRIMARY)
}

async fn choose_adapter(
    instance: &wgpu::Instance,
    surface: Option<&wgpu::Surface<'_>>,
) -> Result<wgpu::Adapter, GpuError> {
    if let Ok(backend) = std::env::var("WGPU_BACKEND")
        && default_backends().is_empty()
    {
        return Err(GpuError::NoSuchBackend(backend));
    }
    if let Ok(wanted) = std::env::var("WGPU_ADAPTER_NAME") {
        let adapters = instance.enumerate_adapters(wgpu::Backends::all()).await;
        let names: Vec<String> = adapters.iter().map(|a| a.get_info().name).collect();
        return adapters
            .into_iter()
            .filter(|a| surface.is_none_or(|s| a.is_surface_supported(s)))
            .find(|a| {
                a.get_info()
                    .name
                    .to_lowercase()
                    .contains(&wanted.to_lowercase())
            })
            .ok_or_else(|| GpuError::NoSuchAdapter(wanted, names.join(", ")));
    }
    instance
        .request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::from_env().unwrap_or_default(),
            compatible_surface: surface,
            force_fallback_adapter: false,
            apply_limit_buckets: false,
        })
        .await
        .map_err(|e| GpuError::NoAdapter(e.to_string()))
}

/// An 8-bit RGBA image, rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height × 4` bytes.
    pub rgba: Vec<u8>,
}

/// Reading or writing a PNG.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// The file.
    #[error("{path}: {source}")]
    Io {
        /// Which file.
        path: std::path::PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Encoding.
    #[error("{path}: {why}")]
    Png {
        /// Which file.
        path: std::path::PathBuf,
        /// Why.
        why: String,
    },
}

impl Image {
    /// The pixel at (x, y).
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = ((y * self.width + x) * 4) as usize;
        [
            self.rgba[i],
            self.rgba[i + 1],
            self.rgba[i + 2],
            self.rgba[i + 3],
        ]
    }

    /// Writes the image as an 8-bit RGBA PNG (sRGB), through a temp file renamed into place once
    /// whole, so a full disk leaves no broken PNG.
    pub fn save_png(&self, path: &Path) -> Result<(), ImageError> {
        let io = |source| ImageError::Io {
            path: path.to_owned(),
            source,
        };
        let png = |e: png::EncodingError| ImageError::Png {
            path: path.to_owned(),
            why: e.to_string(),
        };
        let tmp = quadgait_run::output::TempFile::beside(path, "").map_err(io)?;
        let file = std::fs::File::create(tmp.path()).map_err(io)?;
        let mut buffered = std::io::BufWriter::new(file);
        let mut enc = png::Encoder::new(&mut buffered, self.width, self.height);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        let mut writer = enc.write_header().map_err(png)?;
        writer.write_image_data(&self.rgba).map_err(png)?;
        writer.finish().map_err(png)?;
        let file = buffered.into_inner().map_err(|e| io(e.into_error()))?;
        file.sync_all().map_err(io)?;
        tmp.commit().map_err(io)
    }

    /// Reads an 8-bit RGB or RGBA PNG.
    pub fn load_png(path: &Path) -> Result<Self, ImageError> {
        let bad = |why: String| ImageError::Png {
            path: path.to_owned(),
            why,
        };
        let file = std::fs::File::open(path).map_err(|source| ImageError::Io {
            path: path.to_owned(),
            source,
        })?;
        let mut reader = png::Decoder::new(std::io::BufReader::new(file))
            .read_info()
            .map_err(|e| bad(e.to_string()))?;
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader
            .next_frame(&mut buf)
            .map_err(|e| bad(e.to_string()))?;
        if info.bit_depth != png::BitDepth::Eight {
            return Err(bad(format!(
                "{:?} bits per channel, want 8",
                info.bit_depth
            )));
        }
        let rgba = match info.color_type {
            png::ColorType::Rgba => buf[..info.buffer_size()].to_vec(),
            png::ColorType::Rgb => buf[..info.buffer_size()]
                .chunks_exact(3)
                .flat_map(|p| [p[0], p[1], p[2], 255])
                .collect(),
            other => return Err(bad(format!("colour type {other:?}, want RGB or RGBA"))),
        };
        Ok(Image {
            width: info.width,
            height: info.height,
            rgba,
        })
    }
}

/// An offscreen colour texture of [`OFFSCREEN_FORMAT`] and the buffer it is read back through.
pub struct OffscreenTarget {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    raw_view: Option<wgpu::TextureView>,
    readback: Readback,
    size: (u32, u32),
}

/// A buffer that 8-bit RGBA or BGRA frames of one size are copied into and read back from:
/// an offscreen target's, or a window surface's (when it allows copies out).
pub struct Readback {
    buffer: wgpu::Buffer,
    padded_row_bytes: u32,
    size: (u32, u32),
    bgra: bool,
}

impl OffscreenTarget {
    /// A target of `size` (each side ≥ 1), usable as a render attachment and a texture.
    pub fn new(device: &wgpu::Device, size: (u32, u32)) -> Self {
        Self::with_format(device, size, OFFSCREEN_FORMAT).unwrap_or_else(|| unreachable!())
    }

    /// A target of another format (a window surface's twin, for screenshots): 8-bit RGBA or BGRA
    /// only, `None` for others.
    pub fn with_format(
        device: &wgpu::Device,
        size: (u32, u32),
        format: wgpu::TextureFormat,
    ) -> Option<Self> {
        Self::build(device, size, format, false)
    }

    /// An sRGB target that can also be read as plain 8-bit values ([`Self::raw_view`]): its
    /// encoded bytes as they are, for a non-sRGB window to show unchanged. Needs the device's
    /// `VIEW_FORMATS` downlevel flag.
    pub fn with_raw_view(device: &wgpu::Device, size: (u32, u32)) -> Self {
        Self::build(device, size, OFFSCREEN_FORMAT, true).unwrap_or_else(|| unreachable!())
    }

    fn build(
        device: &wgpu::Device,
        size: (u32, u32),
        format: wgpu::TextureFormat,
        raw_view: bool,
    ) -> Option<Self> {
        use wgpu::TextureFormat as F;
        if !matches!(
            format,
            F::Rgba8Unorm | F::Rgba8UnormSrgb | F::Bgra8Unorm | F::Bgra8UnormSrgb
        ) {
            return None;
        }
        let bgra = matches!(format, F::Bgra8Unorm | F::Bgra8UnormSrgb);
        let size = (size.0.max(1), size.1.max(1));
        let raw_format = [format.remove_srgb_suffix()];
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("offscreen frame"),
            size: wgpu::Extent3d {
                width: size.0,
                height: size.1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: if raw_view { &raw_format } else { &[] },
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let raw_view = raw_view.then(|| {
            texture.create_view(&wgpu::TextureViewDescriptor {
                format: Some(format.remove_srgb_suffix()),
                ..Default::default()
            })
        });
        Some(OffscreenTarget {
            texture,
            view,
            raw_view,
            readback: Readback::new(device, size, bgra),
            size,
        })
    }

    /// The view to draw into.
    pub fn view(&self) -> &wgpu::TextureView {
        &self.view
    }

    /// The same texels as plain 8-bit values (a target made [`Self::with_raw_view`]).
    pub fn raw_view(&self) -> Option<&wgpu::TextureView> {
        self.raw_view.as_ref()
    }

    /// The texture (e.g. to show it in egui).
    pub fn texture(&self) -> &wgpu::Texture {
        &self.texture
    }

    /// Width and height.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Records the copy of the texture into the readback buffer.
    pub fn copy_to_readback(&self, encoder: &mut wgpu::CommandEncoder) {
        self.readback.copy_from(encoder, &self.texture);
    }

    /// Waits for the GPU and reads back what `copy_to_readback` copied, rows unpadded.
    pub fn read(&self, device: &wgpu::Device) -> Image {
        self.readback.read(device)
    }
}

impl Readback {
    /// A readback of `size` frames, BGRA (`bgra`) or RGBA.
    pub fn new(device: &wgpu::Device, size: (u32, u32), bgra: bool) -> Self {
        let padded_row_bytes = (size.0 * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame readback"),
            size: u64::from(padded_row_bytes) * u64::from(size.1),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Readback {
            buffer,
            padded_row_bytes,
            size,
            bgra,
        }
    }

    /// Width and height.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Records the copy of `texture` (of this size, made with `COPY_SRC`) into the buffer.
    pub fn copy_from(&self, encoder: &mut wgpu::CommandEncoder, texture: &wgpu::Texture) {
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &self.buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row_bytes),
                    rows_per_image: Some(self.size.1),
                },
            },
            wgpu::Extent3d {
                width: self.size.0,
                height: self.size.1,
                depth_or_array_layers: 1,
            },
        );
    }

    /// Waits for the GPU and reads back what `copy_from` copied, rows unpadded, as RGBA.
    pub fn read(&self, device: &wgpu::Device) -> Image {
        let slice = self.buffer.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        // Waiting on the device runs the map callback; a lost device leaves the mapping unset,
        // which `get_mapped_range` would panic on, so that case reads as a black frame.
        let ok = device.poll(wgpu::PollType::wait_indefinitely()).is_ok();
        let (w, h) = self.size;
        let mut rgba = vec![0u8; (w * h * 4) as usize];
        if ok {
            let Ok(data) = slice.get_mapped_range() else {
                return Image {
                    width: w,
                    height: h,
                    rgba,
                };
            };
            for (row, out) in rgba.chunks_exact_mut((w * 4) as usize).enumerate() {
                let start = row * self.padded_row_bytes as usize;
                out.copy_from_slice(&data[start..start + (w * 4) as usize]);
            }
            drop(data);
            self.buffer.unmap();
            if self.bgra {
                for p in rgba.chunks_exact_mut(4) {
                    p.swap(0, 2);
                }
            }
        }
        Image {
            width: w,
            height: h,
            rgba,
        }
    }
}

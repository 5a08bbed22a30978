//! The app as a web page (wasm32 only): the same [`App`] — panels, renderer, worker protocol —
//! on a canvas that winit appends to the page. What differs from the window is only what a
//! browser forces:
//!
//! - the GPU comes from a promise, so the window is made at `resumed` and the rest of
//!   [`App::finish_init`] runs when the adapter arrives ([`App::poll_page_start`]); WebGPU where
//!   the browser grants an adapter, WebGL2 otherwise (`new_instance_with_webgpu_detection`);
//! - there are no threads, so the worker is the frame-driven `LocalWorker` (worker/local.rs);
//! - the page's script reads the state ([`state_json`]) and moves the sliders ([`set_params`])
//!   through the shell crate's exported functions (crates/quadgait-web), which is how the
//!   browser test drives it.
//!
//! Screenshots, clips and the CSV export write files, which a page has not: they answer with
//! their error as a notice.

use std::cell::RefCell;
use std::sync::Arc;
use std::sync::mpsc::{Receiver, TryRecvError};

use anyhow::{Context, Result};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::platform::web::{EventLoopExtWebSys, WindowAttributesExtWebSys};
use winit::window::{Window, WindowAttributes};

use super::{App, AppOptions, UserEvent};
use crate::render::offscreen::Gpu;
use quadgait_core::controller::GaitParams;
use quadgait_core::model::Robot;

/// The window while its GPU is on its way.
pub(super) struct Starting {
    window: Arc<Window>,
    gpu: Receiver<Result<(wgpu::Surface<'static>, Gpu), String>>,
}

/// What the page's script sees and asks between frames.
#[derive(Default)]
struct Page {
    /// The latest state, as JSON ([`state_json`]).
    state: String,
    /// Why the app could not start or stopped.
    error: Option<String>,
    /// Slider values the script set, applied at the next frame.
    params: Option<GaitParams>,
}

thread_local! {
    static PAGE: RefCell<Page> = RefCell::new(Page::default());
}

/// Starts the app on the page and returns at once; the browser's event loop runs it.
pub fn start(robot: Robot, options: AppOptions) -> Result<()> {
    let event_loop = EventLoop::<UserEvent>::with_user_event()
        .build()
        .context("cannot start the page's event loop")?;
    let app = App::new(robot, options, event_loop.create_proxy());
    event_loop.spawn_app(app);
    Ok(())
}

/// The page's state as one JSON object: simulated time, steps, the gait label, the phases (and
/// their unwrapped turns), the rates, the frame time, θ′, T1, σ′, the graphics backend, and the
/// error if the app stopped. `{}`-shaped with `"started": false` until the first frame.
pub fn state_json() -> String {
    PAGE.with_borrow(|p| match (&p.error, p.state.is_empty()) {
        (Some(e), _) => format!("{{\"started\":false,\"error\":{}}}", json_string(e)),
        (None, true) => "{\"started\":false}".into(),
        (None, false) => p.state.clone(),
    })
}

/// Moves the θ′, T1 and σ′ sliders (a value left out keeps the slider's); the next frame sends
/// them as a slider drag would. Refuses values the rule does not accept, saying why.
pub fn set_params(
    theta_deg: Option<f64>,
    t1_ms: Option<f64>,
    sigma_ms_per_n: Option<f64>,
) -> Result<(), String> {
    PAGE.with_borrow_mut(|p| {
        let mut params = p.params.unwrap_or(GaitParams::PAPER_WALK);
        if p.params.is_none()
            && let Some(current) = current_params(&p.state)
        {
            params = current;
        }
        params.theta_deg = theta_deg.unwrap_or(params.theta_deg);
        params.t1_ms = t1_ms.unwrap_or(params.t1_ms);
        params.sigma_ms_per_n = sigma_ms_per_n.unwrap_or(params.sigma_ms_per_n);
        params.validate().map_err(|e| e.to_string())?;
        p.params = Some(params);
        Ok(())
    })
}

/// The sliders' values in the last state published.
fn current_params(state: &str) -> Option<GaitParams> {
    let number = |key: &str| -> Option<f64> {
        let rest = &state[state.find(&format!("\"{key}\":"))? + key.len() + 3..];
        rest[..rest.find([',', '}'])?].parse().ok()
    };
    Some(GaitParams {
        theta_deg: number("theta_deg")?,
        t1_ms: number("t1_ms")?,
        sigma_ms_per_n: number("sigma_ms_per_n")?,
    })
}

/// The canvas winit makes, appended to the page's body and sized by the page's style sheet
/// (not by the window size, which is the desktop's).
pub(super) fn attributes(mut attributes: WindowAttributes) -> WindowAttributes {
    attributes.inner_size = None;
    attributes.fullscreen = None;
    attributes.with_append(true)
}

fn report(error: &str) {
    web_sys::console::error_1(&error.into());
    PAGE.with_borrow_mut(|p| p.error = Some(error.to_owned()));
}

/// The page's instance (WebGPU if the browser grants an adapter, else WebGL2), surface and GPU.
async fn page_gpu(window: Arc<Window>) -> Result<(wgpu::Surface<'static>, Gpu)> {
    let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle();
    descriptor.backends = wgpu::Backends::BROWSER_WEBGPU | wgpu::Backends::GL;
    let instance = wgpu::util::new_instance_with_webgpu_detection(descriptor).await;
    let surface = instance
        .create_surface(window)
        .context("cannot draw on the page's canvas")?;
    let gpu = Gpu::from_instance_async(instance, Some(&surface)).await?;
    Ok((surface, gpu))
}

impl App {
    /// Makes the canvas and asks for its GPU; [`App::poll_page_start`] finishes when it comes.
    pub(super) fn start_page(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        if self.starting.is_some() {
            return Ok(());
        }
        let window = self.create_window(event_loop).inspect_err(|e| {
            report(&format!("{e:#}"));
        })?;
        let (tx, rx) = std::sync::mpsc::channel();
        let proxy = self.proxy.clone();
        let for_gpu = window.clone();
        wasm_bindgen_futures::spawn_local(async move {
            let _ = tx.send(page_gpu(for_gpu).await.map_err(|e| format!("{e:#}")));
            let _ = proxy.send_event(UserEvent::Telemetry);
        });
        self.starting = Some(Starting { window, gpu: rx });
        Ok(())
    }

    /// Finishes starting once the GPU has come (a user event follows it).
    pub(super) fn poll_page_start(&mut self, event_loop: &ActiveEventLoop) {
        let Some(starting) = &self.starting else {
            return;
        };
        let result = match starting.gpu.try_recv() {
            Ok(r) => r,
            Err(TryRecvError::Empty) => return,
            Err(TryRecvError::Disconnected) => Err("the GPU request was dropped".into()),
        };
        let Some(Starting { window, .. }) = self.starting.take() else {
            return;
        };
        let started = result.and_then(|(surface, gpu)| {
            self.finish_init(window, surface, gpu)
                .map_err(|e| format!("{e:#}"))
        });
        match started {
            Ok(()) => {
                if let Some(gfx) = &self.gfx {
                    gfx.window.request_redraw();
                }
            }
            Err(e) => {
                report(&e);
                event_loop.exit();
            }
        }
    }

    /// Per frame: the script's slider values into the panels (sent at the next UI pass, as a
    /// drag is), and the state it reads.
    pub(super) fn page_frame(&mut self) {
        if let Some(p) = PAGE.with_borrow_mut(|p| p.params.take()) {
            self.ui.params = p;
        }
        let backend = self.gfx.as_ref().map_or_else(String::new, |g| {
            format!("{:?}", g.gpu.adapter.get_info().backend)
        });
        let ui = &self.ui;
        let Some(snapshot) = &ui.snapshot else {
            return;
        };
        let phases = snapshot.phases.map(|p| p.0);
        let turns = ui.phase_turns.turns;
        PAGE.with_borrow_mut(|page| {
            let list = |v: &[f64]| {
                v.iter()
                    .map(|x| format!("{x:.6}"))
                    .collect::<Vec<_>>()
                    .join(",")
            };
            page.state = format!(
                "{{\"started\":true,\"t_s\":{:.4},\"step_index\":{},\"gait\":{},\"gait_cycles\":{},\
                 \"phases\":[{}],\"phase_turns\":[{}],\"real_time_factor\":{:.4},\
                 \"steps_per_s\":{:.2},\"frame_ms\":{:.3},\"frames\":{},\"theta_deg\":{},\
                 \"t1_ms\":{},\"sigma_ms_per_n\":{},\"status\":{},\"backend\":{}}}",
                snapshot.t_s,
                snapshot.step_index,
                ui.gait
                    .gait
                    .map_or_else(|| "null".into(), |g| json_string(g.name())),
                ui.gait.cycles,
                list(&phases),
                list(&turns),
                ui.real_time_factor,
                ui.steps_per_s,
                ui.frame_ms,
                self.frames,
                ui.params.theta_deg,
                ui.params.t1_ms,
                ui.params.sigma_ms_per_n,
                json_string(&format!("{:?}", ui.status)),
                json_string(&backend),
            );
        });
    }
}

/// `s` as a JSON string literal.
fn json_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

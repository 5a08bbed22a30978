//! quadgait as a web page: a thin shell over `quadgait-gui`'s app (`app::web`), whose panels,
//! renderer and worker protocol are the desktop window's. This crate only starts it when the
//! page loads the module and exports what the page's script calls:
//!
//! - `quadgait_state()`: the state as JSON — simulated time, gait label, phases, rates, frame
//!   time, θ′/T1/σ′, the graphics backend (what the browser test reads, tests/it/web.rs);
//! - `quadgait_set_params(theta_deg, t1_ms, sigma_ms_per_n)`: moves the sliders (any may be
//!   `undefined`), refusing values the rule does not take.
//!
//! Built by `tools/build_web.sh` into a folder of static files (docs/app.md, "In a browser").
//! Natively this crate is empty, so the workspace's native build, lints and tests pass over it.

#![cfg(target_arch = "wasm32")]

use wasm_bindgen::prelude::*;

use quadgait_core::controller::GaitParams;
use quadgait_core::model::Robot;
use quadgait_gui::app::AppOptions;
use quadgait_gui::app::worker::WorkerStart;

/// Runs when the page instantiates the module: the default robot at the app's opening condition
/// (the paper's walk condition, 0.99°), at real time.
#[wasm_bindgen(start)]
pub fn start() -> Result<(), JsValue> {
    // A panic aborts the module; say why in the console and the state before it does.
    std::panic::set_hook(Box::new(|info| {
        let text = format!("quadgait panicked: {info}");
        web_sys::console::error_1(&text.as_str().into());
    }));
    let robot = Robot::load_default().map_err(|e| JsValue::from_str(&e.to_string()))?;
    let options = AppOptions {
        params: GaitParams::PAPER_WALK,
        start: WorkerStart::default(),
        size: (1280, 720),
        fullscreen: false,
        ui_scale: 1.0,
        exit_after_frames: None,
        screenshot: None,
        record: None,
        report_frame_times: false,
        scrub_to_s: None,
        plot_span_s: Some(20.0),
        overlays: Default::default(),
    };
    quadgait_gui::app::web::start(robot, options).map_err(|e| JsValue::from_str(&format!("{e:#}")))
}

/// The page's state as a JSON string (`JSON.parse` it): see `quadgait_gui::app::web::state_json`.
#[wasm_bindgen]
pub fn quadgait_state() -> String {
    quadgait_gui::app::web::state_json()
}

/// Moves the θ′ (degrees), T1 (ms) and σ′ (ms/N) sliders; `undefined` keeps one as it is.
/// Throws, saying why, for values the rule refuses.
#[wasm_bindgen]
pub fn quadgait_set_params(
    theta_deg: Option<f64>,
    t1_ms: Option<f64>,
    sigma_ms_per_n: Option<f64>,
) -> Result<(), JsValue> {
    quadgait_gui::app::web::set_params(theta_deg, t1_ms, sigma_ms_per_n)
        .map_err(|e| JsValue::from_str(&e))
}

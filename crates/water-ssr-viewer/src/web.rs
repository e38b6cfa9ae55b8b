//! The viewer in a web page: winit's canvas, the browser's WebGPU (or WebGL2 where it has
//! none), and what the page and its test read back. The `water-ssr-web` crate starts it from the page's URL query.
//!
//! The browser hands out the GPU asynchronously and a page must never block, so the viewer is
//! set up in a spawned future ([`Viewer::new`] is the native code path too, run there with
//! `pollster`); events before it is ready are dropped. A scripted run (`frames`) stops
//! drawing after its last frame, pauses the animation and publishes `done`; from then on
//! only input (a drag, a key) draws a frame, so what the page shows stays put for a
//! screenshot and changes only with the camera.
//!
//! The page reads `window.waterSsr` ([`PageState`]) and shows failures in its
//! `#water-ssr-message` element; panics and `log` records go to the browser's console.

use std::cell::{Cell, RefCell};
use std::rc::Rc;
use std::sync::Arc;

use serde::Serialize;
use wasm_bindgen::{JsCast, JsValue};
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::platform::web::{EventLoopExtWebSys, WindowAttributesExtWebSys};
use winit::window::{Window, WindowAttributes, WindowId};

use crate::viewer::{Flow, Viewer};
use crate::{ViewerOptions, ViewerScene};

/// The id of the page's canvas.
pub const CANVAS_ID: &str = "water-ssr";
/// The id of the page element that shows errors.
pub const MESSAGE_ID: &str = "water-ssr-message";

/// What the page (and its test) can read as `window.waterSsr`.
#[derive(Debug, Default, Clone, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct PageState {
    /// `starting`, `running`, `done` (a scripted run's frames are drawn) or `failed`.
    pub state: &'static str,
    /// The GPU adapter and its backend, e.g. `SwiftShader Device (BrowserWebGpu)`, or `(Gl)`
    /// on WebGL2.
    pub adapter: String,
    /// Frames presented so far.
    pub frames: u32,
    /// Why the viewer failed, or the last model load's error.
    pub error: Option<String>,
    /// The last message about a dropped model (loaded or refused).
    pub model: Option<String>,
    /// Whether the device has timestamp queries (GPU times in the panel).
    pub timestamps: bool,
    /// Whether the device has primitive indices (the exact hit test).
    pub primitive_index: bool,
    /// Whether the device has compute shaders and storage buffers (not on WebGL2).
    pub compute: bool,
    /// The tracing methods the panel offers.
    pub methods: Vec<&'static str>,
    /// The method side A traces with.
    pub method: &'static str,
    /// The panel's lines on what the adapter lacks.
    pub notes: Vec<String>,
    /// wgpu validation errors counted.
    pub validation_errors: usize,
    /// The camera's eye, metres.
    pub camera_eye: [f32; 3],
    /// The canvas's drawing buffer (the surface) in device pixels, at the last frame.
    pub surface: [u32; 2],
    /// The 3D render size in pixels, at the last frame.
    pub render: [u32; 2],
    /// Side A's GPU time over the last frames read back, ms (`None` before any, or without
    /// timestamp queries).
    pub gpu_ms: Option<f64>,
}

thread_local! {
    /// Models dropped on the page, waiting for the next frame.
    static DROPPED: RefCell<Vec<(String, Vec<u8>)>> = const { RefCell::new(Vec::new()) };
    /// The viewer's window, to wake it when a model is dropped.
    static WINDOW: RefCell<Option<Arc<Window>>> = const { RefCell::new(None) };
    /// Whether the browser's WebGPU gives an adapter ([`start`] finds out).
    static WEBGPU: Cell<bool> = const { Cell::new(true) };
}

/// Whether the viewer may take the browser's WebGPU; otherwise wgpu's WebGL2 backend.
pub(crate) fn webgpu_usable() -> bool {
    WEBGPU.with(Cell::get)
}

/// Sends panics to the console and the page, and `log` records at `level` or above to the
/// console. Call once, before [`start`].
pub fn init(level: log::LevelFilter) {
    std::panic::set_hook(Box::new(|info| {
        let message = format!("water-ssr panicked: {info}");
        web_sys::console::error_1(&message.clone().into());
        show_message(&message);
    }));
    if log::set_logger(&ConsoleLog).is_ok() {
        log::set_max_level(level);
    }
}

/// `log` to the browser's console, each level to its console method.
struct ConsoleLog;

impl log::Log for ConsoleLog {
    fn enabled(&self, metadata: &log::Metadata<'_>) -> bool {
        metadata.level() <= log::max_level()
    }

    fn log(&self, record: &log::Record<'_>) {
        if !self.enabled(record.metadata()) {
            return;
        }
        let line: JsValue = format!("{}: {}", record.target(), record.args()).into();
        match record.level() {
            log::Level::Error => web_sys::console::error_1(&line),
            log::Level::Warn => web_sys::console::warn_1(&line),
            log::Level::Info => web_sys::console::info_1(&line),
            log::Level::Debug | log::Level::Trace => web_sys::console::debug_1(&line),
        }
    }

    fn flush(&self) {}
}

/// Shows `text` in the page's message element (the page has one; without it, the console
/// has the message anyway).
pub fn show_message(text: &str) {
    let element = web_sys::window().and_then(|w| w.document()).and_then(|d| d.get_element_by_id(MESSAGE_ID));
    if let Some(element) = element {
        element.set_text_content(Some(text));
        let _ = element.set_attribute("class", "shown");
    }
}

/// Publishes `state` as `window.waterSsr`.
fn publish(state: &PageState) {
    let Some(window) = web_sys::window() else { return };
    let Ok(json) = serde_json::to_string(state) else { return };
    if let Ok(value) = js_sys::JSON::parse(&json) {
        let _ = js_sys::Reflect::set(&window, &"waterSsr".into(), &value);
    }
}

/// Fails the page: the error in the page, the console and `window.waterSsr`.
fn fail(state: &mut PageState, error: &anyhow::Error) {
    let message = format!("water-ssr: {error:#}");
    log::error!("{message}");
    show_message(&message);
    state.state = "failed";
    state.error = Some(message);
    publish(state);
}

/// Queues a model file dropped on the page (its name and bytes); the viewer loads it before
/// its next frame.
pub fn drop_model(name: String, bytes: Vec<u8>) {
    DROPPED.with(|d| d.borrow_mut().push((name, bytes)));
    WINDOW.with(|w| {
        if let Some(w) = w.borrow().as_ref() {
            w.request_redraw();
        }
    });
}

/// The window attributes for the page's canvas: it follows the page's size (the style sheet
/// sizes it) unless `options.fixed_size` asks for `width` x `height` CSS pixels.
pub(crate) fn canvas_attributes(attributes: WindowAttributes, options: &ViewerOptions) -> anyhow::Result<WindowAttributes> {
    let canvas = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id(CANVAS_ID))
        .ok_or_else(|| anyhow::anyhow!("the page has no element with id `{CANVAS_ID}`"))?
        .dyn_into::<web_sys::HtmlCanvasElement>()
        .map_err(|_| anyhow::anyhow!("the page's `{CANVAS_ID}` element is not a canvas"))?;
    let mut attributes = attributes.with_canvas(Some(canvas)).with_prevent_default(true).with_focusable(true);
    if !options.fixed_size {
        attributes.inner_size = None;
    }
    Ok(attributes)
}

/// Starts the viewer in the page: returns at once; the browser then runs the event loop. The
/// browser's WebGPU is taken where it gives an adapter, WebGL2 otherwise: a browser may have
/// `navigator.gpu` and no adapter behind it (Chromium on Linux without its unsafe flag), which
/// `wgpu::Instance::new` alone would pick.
pub fn start(options: ViewerOptions, scene: ViewerScene) {
    let mut state = PageState { state: "starting", ..Default::default() };
    publish(&state);
    wasm_bindgen_futures::spawn_local(async move {
        let webgpu = wgpu::util::is_browser_webgpu_supported().await;
        if !webgpu {
            log::info!("no WebGPU adapter in this browser: drawing with WebGL2");
        }
        WEBGPU.with(|w| w.set(webgpu));
        match EventLoop::new() {
            Ok(event_loop) => {
                event_loop.spawn_app(WebApp { options, scene: Some(scene), pending: Rc::default(), viewer: None, done: false, state })
            }
            Err(e) => fail(&mut state, &anyhow::anyhow!("the browser's event loop could not start: {e}")),
        }
    });
}

/// The page's event loop handler.
struct WebApp {
    options: ViewerOptions,
    scene: Option<ViewerScene>,
    /// Where the future that sets the viewer up leaves it.
    pending: Rc<RefCell<Option<anyhow::Result<Viewer>>>>,
    viewer: Option<Viewer>,
    /// A scripted run's frames are drawn: draw only on input from now on.
    done: bool,
    state: PageState,
}

impl WebApp {
    /// Takes the viewer once its future has finished.
    fn take_pending(&mut self) {
        let Some(result) = self.pending.borrow_mut().take() else { return };
        match result {
            Ok(viewer) => {
                self.state.state = "running";
                self.state.adapter = viewer.ctx.adapter_name();
                let features = viewer.ctx.device.features();
                self.state.timestamps = features.contains(wgpu::Features::TIMESTAMP_QUERY);
                self.state.primitive_index = features.contains(wgpu::Features::PRIMITIVE_INDEX);
                self.state.compute = viewer.ctx.capabilities().compute;
                self.state.methods = viewer.panel.methods.iter().map(|m| m.name()).collect();
                self.state.method = viewer.panel.ssr.method.name();
                self.state.notes = viewer.notes.clone();
                WINDOW.with(|w| *w.borrow_mut() = Some(viewer.window.clone()));
                viewer.window.request_redraw();
                self.viewer = Some(viewer);
                publish(&self.state);
            }
            Err(e) => fail(&mut self.state, &e),
        }
    }

    /// Loads the models dropped since the last frame.
    fn load_dropped(&mut self) {
        let Some(viewer) = &mut self.viewer else { return };
        for (name, bytes) in DROPPED.with(|d| std::mem::take(&mut *d.borrow_mut())) {
            match viewer.replace_model(&name, &bytes) {
                Ok(summary) => {
                    log::info!("{summary}");
                    self.state.model = Some(summary);
                    self.state.error = None;
                    show_message("");
                }
                Err(message) => {
                    // The user's file: an error to show, not a failure of the page.
                    log::warn!("{message}");
                    show_message(&message);
                    self.state.model = Some(message.clone());
                    self.state.error = Some(message);
                }
            }
        }
    }
}

impl ApplicationHandler for WebApp {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        let Some(scene) = self.scene.take() else { return };
        match Viewer::open(event_loop, &self.options) {
            Ok(opened) => {
                let (pending, options) = (self.pending.clone(), self.options.clone());
                let window = opened.window.clone();
                wasm_bindgen_futures::spawn_local(async move {
                    let viewer = Viewer::new(opened, options, scene).await;
                    *pending.borrow_mut() = Some(viewer);
                    // Wakes the loop, which then takes the viewer.
                    window.request_redraw();
                });
            }
            Err(e) => fail(&mut self.state, &e),
        }
    }

    fn window_event(&mut self, _event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        if self.viewer.is_none() {
            self.take_pending();
        }
        self.load_dropped();
        let Some(viewer) = &mut self.viewer else { return };
        let redraw = matches!(event, WindowEvent::RedrawRequested);
        let flow = viewer.on_window_event(&event);
        match flow {
            Ok(Flow::Continue) => {}
            Ok(Flow::Exit) if viewer.script_finished() => {
                if !self.done {
                    self.done = true;
                    viewer.panel.paused = true;
                    if let Err(e) = viewer.finish() {
                        self.state.error = Some(format!("{e:#}"));
                        log::error!("{e:#}");
                    }
                    self.state.state = "done";
                }
            }
            Ok(Flow::Exit) => {
                viewer.status = Some(("a web page does not quit: close the tab".into(), web_time::Instant::now()));
            }
            Err(e) => {
                self.viewer = None;
                fail(&mut self.state, &e);
                return;
            }
        }
        if redraw {
            self.state.frames = viewer.report.frames;
            self.state.validation_errors = viewer.ctx.error_count();
            self.state.camera_eye = viewer.camera.camera().eye.to_array();
            self.state.surface = viewer.report.window;
            self.state.render = viewer.scene.size().into();
            let (passes, _) = viewer.stats.mean_gpu(30);
            self.state.gpu_ms = (!passes.is_empty()).then(|| passes.iter().map(|p| p.1).sum());
            publish(&self.state);
        } else if self.done {
            // Input after a scripted run: one frame to show what it changed.
            viewer.window.request_redraw();
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        match &self.viewer {
            Some(viewer) if !self.done => viewer.about_to_wait(event_loop),
            _ => event_loop.set_control_flow(winit::event_loop::ControlFlow::Wait),
        }
    }
}

impl Viewer {
    /// Whether a scripted run (`frames`) has drawn all its frames.
    fn script_finished(&self) -> bool {
        self.script.frames.is_some_and(|n| self.report.frames >= n)
    }

    /// Puts a dropped model into the scene (with the CLI's loader and defaults), rebuilding
    /// the renderers; the user's file is refused with the loader's error.
    fn replace_model(&mut self, name: &str, bytes: &[u8]) -> Result<String, String> {
        let mut scene = self.scene.scene().clone();
        let summary = crate::model::load_dropped(name, bytes, &mut scene).map_err(|e| e.to_string())?;
        let (format, ssr, size) = (self.surface.scene_format(), self.panel.ssr.clone(), self.scene.size());
        self.scene = crate::scene::SceneView::new(&self.ctx, format, scene, ssr, size).map_err(|e| format!("{name}: {e}"))?;
        Ok(summary)
    }
}

/// The page's URL query as key-value pairs.
pub fn query_pairs() -> Vec<(String, String)> {
    let search = web_sys::window().and_then(|w| w.location().search().ok()).unwrap_or_default();
    let Ok(params) = web_sys::UrlSearchParams::new_with_str(&search) else { return Vec::new() };
    let mut pairs = Vec::new();
    let entries = js_sys::try_iter(&params.entries()).ok().flatten();
    for entry in entries.into_iter().flatten().flatten() {
        let entry: js_sys::Array = entry.unchecked_into();
        let (k, v) = (entry.get(0).as_string().unwrap_or_default(), entry.get(1).as_string().unwrap_or_default());
        pairs.push((k, v));
    }
    pairs
}

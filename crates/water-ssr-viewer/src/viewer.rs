//! The viewer's state and its input handling: window, GPU, egui, scene, camera and panel.
//! Drawing a frame is in [`crate::frame`]; the overlays in [`crate::overlay`].

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use anyhow::Context;
use glam::Vec3;
// The platform's clock: `std::time::Instant` natively; on the web, where std's panics, the
// browser's `performance.now()`.
use water_ssr::passes::debug_view::DebugView;
use water_ssr::GpuContext;
use web_time::Instant;
use winit::dpi::{LogicalSize, PhysicalSize};
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::ActiveEventLoop;
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::Window;

use crate::camera::{CameraController, CameraMode};
use crate::frame::Report;
use crate::keys::{self, Action};
use crate::panel::PanelState;
use crate::scene::SceneView;
use crate::stats::FrameStats;
use crate::surface::WindowSurface;
use crate::{no_display, ViewerOptions, ViewerScene};

/// What the event loop should do after an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Keep running.
    Continue,
    /// Close the viewer (successfully).
    Exit,
}

/// A mouse drag in progress.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Drag {
    Rotate,
    Pan,
    /// The A/B divider.
    Divider,
}

/// Keyboard and mouse state between events.
#[derive(Debug, Default)]
pub(crate) struct Input {
    held: Vec<KeyCode>,
    pub(crate) shift: bool,
    drag: Option<Drag>,
    cursor: Option<(f64, f64)>,
}

impl Input {
    /// The fly direction of the held keys (x right, y up, z forward).
    pub(crate) fn fly_direction(&self) -> Vec3 {
        self.held.iter().filter_map(|k| keys::fly_direction(*k)).sum()
    }
}

/// Non-interactive runs: `--frames`, `--screenshot` and the test hooks.
#[derive(Debug, Clone, Default)]
pub(crate) struct Script {
    pub frames: Option<u32>,
    pub screenshot: Option<PathBuf>,
    // Read where files are written: natively.
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    pub force: bool,
    pub resize_storm: Option<u32>,
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    pub stats: Option<PathBuf>,
    pub lose_device_after: Option<u32>,
}

/// The running viewer.
pub struct Viewer {
    // Dropped in this order: the surface before the window it presents to.
    pub(crate) surface: WindowSurface,
    pub(crate) egui_renderer: egui_wgpu::Renderer,
    pub(crate) scene: SceneView,
    pub(crate) ctx: GpuContext,
    pub(crate) window: Arc<Window>,
    pub(crate) egui_ctx: egui::Context,
    pub(crate) egui_state: egui_winit::State,
    pub(crate) panel: PanelState,
    pub(crate) camera: CameraController,
    pub(crate) input: Input,
    pub(crate) stats: FrameStats,
    pub(crate) lost: Arc<Mutex<Option<String>>>,
    pub(crate) last_frame: Option<Instant>,
    /// The area egui leaves for the 3D view, in points.
    pub(crate) central: egui::Rect,
    /// The 3D viewport in window pixels: x, y, width, height.
    pub(crate) viewport: [u32; 4],
    /// The window size before the resize-storm test hook.
    pub(crate) storm_start: Option<PhysicalSize<u32>>,
    /// A message shown over the scene for a few seconds.
    pub(crate) status: Option<(String, Instant)>,
    pub(crate) screenshot_requested: bool,
    pub(crate) occluded: bool,
    pub(crate) script: Script,
    pub(crate) report: Report,
    /// What the adapter lacks, for the panel.
    pub(crate) notes: Vec<String>,
}

impl Viewer {
    /// Opens the window (on the web: takes the page's canvas) and the GPU surface for it; the
    /// rest of the set-up waits for the GPU, in [`Self::new`].
    pub fn open(event_loop: &ActiveEventLoop, options: &ViewerOptions) -> anyhow::Result<Opened> {
        let attributes = Window::default_attributes()
            .with_title("water-ssr")
            .with_inner_size(LogicalSize::new(f64::from(options.width), f64::from(options.height)));
        #[cfg(target_arch = "wasm32")]
        let attributes = crate::web::canvas_attributes(attributes, options)?;
        let window =
            Arc::new(event_loop.create_window(attributes).map_err(|e| no_display(&format!("the window could not be created ({e})")))?);
        let display = Box::new(event_loop.owned_display_handle());
        #[cfg_attr(not(target_arch = "wasm32"), allow(unused_mut))]
        let mut desc = wgpu::InstanceDescriptor::new_with_display_handle_from_env(display);
        #[cfg(target_arch = "wasm32")]
        if !crate::web::webgpu_usable() {
            desc.backends.remove(wgpu::Backends::BROWSER_WEBGPU);
        }
        let instance = wgpu::Instance::new(desc);
        let surface = instance.create_surface(window.clone()).context("cannot create a GPU surface for the window")?;
        Ok(Opened { window, instance, surface })
    }

    /// Sets up the GPU, egui and the scene for an [`Opened`] window. Asynchronous because the
    /// browser hands out the GPU asynchronously; natively it is run with `pollster`.
    pub async fn new(opened: Opened, args: ViewerOptions, resolved: ViewerScene) -> anyhow::Result<Self> {
        let Opened { window, instance, surface } = opened;
        let ctx = GpuContext::with_instance_limits_async(instance, Some(&surface), water_ssr::LimitsRequest::from_env())
            .await
            .context("cannot start the GPU")?;
        let capabilities = ctx.capabilities();
        log_adapter(&ctx);
        let lost = watch_device_loss(&ctx.device);
        let surface = WindowSurface::new(&ctx, window.clone(), surface, !args.no_vsync)?;

        let egui_ctx = egui::Context::default();
        let max_texture = ctx.device.limits().max_texture_dimension_2d as usize;
        let egui_state = egui_winit::State::new(
            egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            window.theme(),
            Some(max_texture),
        );
        let egui_renderer = egui_wgpu::Renderer::new(&ctx.device, surface.format(), egui_wgpu::RendererOptions::default());

        let ViewerScene { scene, camera, mut ssr } = resolved;
        if let Err(e) = capabilities.check_method(ssr.method) {
            // The panel then offers only the methods that run, and says why.
            log::info!("{e}; tracing with dda instead");
            ssr.method = water_ssr::TraceMethod::Dda;
        }
        let mut panel = PanelState::new(&scene, ssr.clone(), camera.fov_y_deg);
        panel.methods = capabilities.methods();
        panel.time = args.time;
        panel.paused = args.paused;
        panel.view = args.debug_view;
        panel.visible = !args.hide_panel;
        panel.vsync = !args.no_vsync;
        panel.render_scale = args.render_scale;
        if let Some(preset) = args.split {
            panel.split = true;
            panel.ssr_b = preset.apply(&ssr);
        }
        let size = window.inner_size();
        let scene = SceneView::new(&ctx, surface.scene_format(), scene, ssr, (size.width.max(1), size.height.max(1)))?;
        let script = Script {
            frames: args.frames,
            screenshot: args.screenshot,
            force: args.force,
            resize_storm: args.resize_storm,
            stats: args.stats,
            lose_device_after: args.lose_device_after,
        };
        let notes = crate::panel::capability_notes(&capabilities);
        Ok(Self {
            surface,
            egui_renderer,
            scene,
            ctx,
            window,
            egui_ctx,
            egui_state,
            panel,
            camera: CameraController::new(camera),
            input: Input::default(),
            stats: FrameStats::default(),
            lost,
            last_frame: None,
            central: egui::Rect::NOTHING,
            viewport: [0; 4],
            storm_start: None,
            status: None,
            screenshot_requested: false,
            occluded: false,
            script,
            report: Report::default(),
            notes,
        })
    }

    /// Handles one window event.
    pub fn on_window_event(&mut self, event: &WindowEvent) -> anyhow::Result<Flow> {
        let response = self.egui_state.on_window_event(&self.window, event);
        match event {
            WindowEvent::CloseRequested => return Ok(Flow::Exit),
            WindowEvent::Resized(size) => self.resize(*size),
            WindowEvent::Occluded(hidden) => self.occluded = *hidden,
            WindowEvent::Focused(false) => {
                self.input.held.clear();
                self.input.drag = None;
            }
            WindowEvent::ModifiersChanged(m) => self.input.shift = m.state().shift_key(),
            WindowEvent::KeyboardInput { event, .. } => {
                let PhysicalKey::Code(code) = event.physical_key else { return Ok(Flow::Continue) };
                // While a text field has the focus, keys are typing, not shortcuts.
                if self.egui_ctx.text_edit_focused() {
                    return Ok(Flow::Continue);
                }
                return Ok(self.on_key(code, event.state == ElementState::Pressed, event.repeat));
            }
            WindowEvent::MouseInput { state, button, .. } => self.on_mouse_button(*state, *button, response.consumed),
            WindowEvent::CursorMoved { position, .. } => self.on_cursor((position.x, position.y)),
            WindowEvent::CursorLeft { .. } => self.input.cursor = None,
            WindowEvent::MouseWheel { delta, .. } if !response.consumed => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => *y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 50.0,
                };
                self.camera.zoom(steps);
            }
            WindowEvent::RedrawRequested => return self.redraw(),
            _ => {}
        }
        Ok(Flow::Continue)
    }

    /// Asks for the next frame unless the window cannot show one.
    pub fn about_to_wait(&self, event_loop: &ActiveEventLoop) {
        let (w, h) = self.surface.size();
        let storm = self.storm_pending();
        if storm || (w > 0 && h > 0 && !self.occluded) {
            self.window.request_redraw();
            event_loop.set_control_flow(winit::event_loop::ControlFlow::Wait);
        } else {
            // Minimised or hidden: poll now and then rather than spin.
            let later = Instant::now() + std::time::Duration::from_millis(100);
            event_loop.set_control_flow(winit::event_loop::ControlFlow::WaitUntil(later));
        }
    }

    /// Follows a new window size; zero (minimised) stops drawing until it has an area again.
    pub(crate) fn resize(&mut self, size: PhysicalSize<u32>) {
        self.report.resize_events += 1;
        if size.width == 0 || size.height == 0 {
            self.report.zero_size_events += 1;
        }
        self.surface.resize(&self.ctx.device, (size.width, size.height));
    }

    fn on_key(&mut self, code: KeyCode, pressed: bool, repeat: bool) -> Flow {
        if keys::fly_direction(code).is_some() {
            self.input.held.retain(|k| *k != code);
            if pressed {
                self.input.held.push(code);
            }
            return Flow::Continue;
        }
        if !pressed || repeat {
            return Flow::Continue;
        }
        match keys::action_for(code) {
            // Esc first closes what is open (a menu, the help), as elsewhere; then it quits.
            Some(Action::Quit) if egui::Popup::is_any_open(&self.egui_ctx) => Flow::Continue,
            Some(Action::Quit) if self.panel.help => {
                self.panel.help = false;
                Flow::Continue
            }
            Some(action) => self.apply(action),
            None => Flow::Continue,
        }
    }

    pub(crate) fn apply(&mut self, action: Action) -> Flow {
        let p = &mut self.panel;
        match action {
            Action::Help => p.help = !p.help,
            Action::TogglePanel => p.visible = !p.visible,
            Action::Quit => return Flow::Exit,
            Action::Screenshot => self.screenshot_requested = true,
            Action::ToggleFly => self.camera.toggle_mode(),
            Action::ResetCamera => {
                self.camera.reset();
                p.fov = self.camera.fov_y_deg();
            }
            Action::PrintCamera => {
                let message = print_camera(&crate::camera_options(&self.camera.camera()));
                self.status = Some((message, Instant::now()));
            }
            Action::ToggleVsync => p.vsync = !p.vsync,
            Action::TogglePause => p.paused = !p.paused,
            Action::ToggleSplit => p.split = !p.split,
            Action::DebugView(i) => p.view = DebugView::ALL.get(i).copied().unwrap_or_default(),
        }
        Flow::Continue
    }

    fn on_mouse_button(&mut self, state: ElementState, button: MouseButton, consumed: bool) {
        match state {
            ElementState::Pressed if !consumed && self.input.drag.is_none() => {
                self.input.drag = match button {
                    MouseButton::Left if self.on_divider() => Some(Drag::Divider),
                    MouseButton::Left => Some(Drag::Rotate),
                    MouseButton::Right | MouseButton::Middle => Some(Drag::Pan),
                    _ => None,
                };
            }
            ElementState::Released => self.input.drag = None,
            _ => {}
        }
    }

    /// Whether the cursor is on the A/B divider, which egui drags instead of the camera.
    fn on_divider(&self) -> bool {
        let Some((x, y)) = self.input.cursor else { return false };
        let ppp = self.egui_ctx.pixels_per_point();
        crate::overlay::on_divider(&self.egui_ctx, egui::pos2(x as f32 / ppp, y as f32 / ppp), self.panel.split)
    }

    fn on_cursor(&mut self, at: (f64, f64)) {
        if let (Some(drag), Some(from)) = (self.input.drag, self.input.cursor) {
            let (dx, dy) = ((at.0 - from.0) as f32, (at.1 - from.1) as f32);
            match drag {
                Drag::Rotate => self.camera.drag_rotate(dx, dy),
                Drag::Pan => self.camera.pan(dx, dy, self.viewport[3] as f32),
                Drag::Divider => self.panel.divider = divider_at(at.0 as f32, self.viewport),
            }
        }
        self.input.cursor = Some(at);
    }

    /// Fails with a clear message once the GPU device is gone.
    pub(crate) fn check_device(&self) -> anyhow::Result<()> {
        let lost = self.lost.lock().map(|l| l.clone()).unwrap_or_else(|_| Some("reason unknown".into()));
        match lost {
            None => Ok(()),
            Some(why) => anyhow::bail!(
                "the GPU device was lost ({why}); the viewer cannot continue. Restart it, or render headless with `water-ssr render`"
            ),
        }
    }

    /// The camera mode, for the panel.
    pub(crate) fn camera_mode(&self) -> CameraMode {
        self.camera.mode
    }
}

/// A window and its GPU surface, before the GPU is set up.
pub struct Opened {
    pub(crate) window: Arc<Window>,
    instance: wgpu::Instance,
    surface: wgpu::Surface<'static>,
}

/// Reports the adapter: on standard error natively (as `water-ssr view` always did), in the
/// browser's console on the web.
fn log_adapter(ctx: &GpuContext) {
    #[cfg(not(target_arch = "wasm32"))]
    eprintln!("adapter: {}", ctx.adapter_name());
    #[cfg(target_arch = "wasm32")]
    log::info!("adapter: {}", ctx.adapter_name());
}

/// Prints the camera's options and returns what to show over the scene. Natively on standard
/// output, one line per press: the options reproduce this view in `water-ssr render` (or a
/// later `view`), and scripts can read them. Not println!, which panics where standard output
/// is closed; the line is shown over the scene either way. On the web, in the console.
fn print_camera(line: &str) -> String {
    #[cfg(not(target_arch = "wasm32"))]
    {
        use std::io::Write;
        let mut out = std::io::stdout().lock();
        match writeln!(out, "{line}").and_then(|()| out.flush()) {
            Ok(()) => format!("camera printed: {line}"),
            Err(e) => format!("camera: {line} (standard output: {e})"),
        }
    }
    #[cfg(target_arch = "wasm32")]
    {
        log::info!("camera: {line}");
        format!("camera printed to the console: {line}")
    }
}

/// The divider position (0..1 across `viewport`, in window pixels) under pixel column `x`.
fn divider_at(x: f32, viewport: [u32; 4]) -> f32 {
    let [x0, _, w, _] = viewport;
    if w == 0 {
        return 0.5;
    }
    ((x - x0 as f32) / w as f32).clamp(0.0, 1.0)
}

/// Records the reason when the device is lost (driver reset, GPU removed, destroyed).
fn watch_device_loss(device: &wgpu::Device) -> Arc<Mutex<Option<String>>> {
    let lost = Arc::new(Mutex::new(None));
    let flag = lost.clone();
    device.set_device_lost_callback(move |reason, message| {
        let why = if message.is_empty() { format!("{reason:?}") } else { format!("{reason:?}: {message}") };
        log::error!("GPU device lost: {why}");
        if let Ok(mut l) = flag.lock() {
            *l = Some(why);
        }
    });
    lost
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_divider_follows_the_cursor_inside_the_viewport() {
        let viewport = [100, 0, 200, 50];
        assert_eq!(divider_at(150.0, viewport), 0.25);
        assert_eq!((divider_at(0.0, viewport), divider_at(999.0, viewport)), (0.0, 1.0));
        assert_eq!(divider_at(10.0, [0, 0, 0, 0]), 0.5);
    }

    #[test]
    fn held_fly_keys_add_up() {
        let input = Input { held: vec![KeyCode::KeyW, KeyCode::KeyD, KeyCode::KeyE], ..Default::default() };
        assert_eq!(input.fly_direction(), Vec3::new(1.0, 1.0, 1.0));
    }
}

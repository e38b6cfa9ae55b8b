//! Drawing one viewer frame: the egui pass first (it decides the 3D viewport), then the
//! scene renderers, the viewport, egui on top, present; screenshots draw the same passes
//! into a texture that is read back.

use serde::Serialize;
use water_ssr::FrameInput;
use web_time::Instant;

#[cfg(not(target_arch = "wasm32"))]
use crate::files::{write_file, write_png};
use crate::overlay;
use crate::panel::{self, PanelInfo};
#[cfg(not(target_arch = "wasm32"))]
use crate::screenshot::save_numbered;
use crate::viewer::{Flow, Viewer};

/// Sizes the resize-storm test hook cycles through: zero areas as a minimised window
/// reports, one-pixel windows, and odd sizes.
const STORM_SIZES: [(u32, u32); 10] = [(0, 0), (160, 120), (1, 1), (0, 240), (320, 0), (97, 61), (400, 300), (2, 300), (0, 0), (250, 180)];

/// Live wgpu objects held by the program (wgpu-core's registries).
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Live {
    /// Textures.
    pub textures: usize,
    /// Buffers.
    pub buffers: usize,
    /// Texture views.
    pub texture_views: usize,
    /// Bind groups.
    pub bind_groups: usize,
}

impl Live {
    /// What wgpu-core counts; `None` on the web, where the browser's WebGPU holds the objects.
    #[cfg(target_arch = "wasm32")]
    fn of(_instance: &wgpu::Instance) -> Option<Self> {
        None
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn of(instance: &wgpu::Instance) -> Option<Self> {
        let hub = instance.generate_report()?.hub;
        Some(Self {
            textures: hub.textures.num_kept_from_user,
            buffers: hub.buffers.num_kept_from_user,
            texture_views: hub.texture_views.num_kept_from_user,
            bind_groups: hub.bind_groups.num_kept_from_user,
        })
    }

    fn max(self, o: Self) -> Self {
        Self {
            textures: self.textures.max(o.textures),
            buffers: self.buffers.max(o.buffers),
            texture_views: self.texture_views.max(o.texture_views),
            bind_groups: self.bind_groups.max(o.bind_groups),
        }
    }
}

/// A run of consecutive frames presented at one surface and 3D render size.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PresentedSize {
    /// Surface (window) texture size, pixels.
    pub surface: [u32; 2],
    /// 3D render size, pixels (0x0 when the viewport had no room for the scene).
    pub render: [u32; 2],
    /// Frames presented in a row at these sizes.
    pub frames: u32,
}

/// What the `--stats` test hook writes.
#[derive(Debug, Default, Serialize)]
pub struct Report {
    /// Window (surface) size in pixels at the last frame.
    pub window: [u32; 2],
    /// 3D viewport in window pixels: x, y, width, height.
    pub viewport: [u32; 4],
    /// 3D render size in pixels.
    pub render_size: [u32; 2],
    /// egui points to pixels.
    pub pixels_per_point: f32,
    /// Frames presented.
    pub frames: u32,
    /// Redraws that drew nothing (zero size, timeouts, reconfigured surfaces).
    pub skipped: u32,
    /// Size changes handled (events and the storm's own).
    pub resize_events: u32,
    /// Of which to a zero width or height.
    pub zero_size_events: u32,
    /// Resize-storm steps done.
    pub storm_steps: u32,
    /// Whether the storm restored the starting size.
    pub storm_restored: bool,
    /// Frames presented after the storm restored the starting size.
    pub frames_after_storm: u32,
    /// Every run of frames presented at one size, in order: what the renderer really drew.
    pub presented_sizes: Vec<PresentedSize>,
    /// Live objects after the first frame.
    pub live_first: Option<Live>,
    /// Live objects after the last frame.
    pub live_last: Option<Live>,
    /// Most live objects seen after any frame.
    pub live_max: Option<Live>,
    /// wgpu validation errors.
    pub validation_errors: usize,
    /// Surface format.
    pub surface_format: String,
    /// Format of the view the scene is drawn through.
    pub scene_format: String,
    /// Present mode asked for.
    pub present_mode: String,
    /// GPU adapter.
    pub adapter: String,
    /// Camera eye at the end, metres.
    pub camera_eye: [f32; 3],
    /// Camera target at the end, metres.
    pub camera_target: [f32; 3],
}

impl Viewer {
    /// Draws (or skips) one frame.
    pub(crate) fn redraw(&mut self) -> anyhow::Result<Flow> {
        self.check_device()?;
        let now = Instant::now();
        let interval = self.last_frame.map_or(0.0, |t| now.duration_since(t).as_secs_f32());
        self.last_frame = Some(now);
        // Clamped so that a stall (a window drag, a rebuild) does not become a jump.
        self.camera.fly(self.input.fly_direction(), interval.min(0.5), self.input.shift);

        let mut output = self.run_ui();
        let flow = self.apply_ui();
        let mut textures = std::mem::take(&mut output.textures_delta);
        for (id, deltas) in textures.set.drain() {
            for delta in &deltas {
                self.egui_renderer.update_texture(&self.ctx.device, &self.ctx.queue, id, delta);
            }
        }
        let shapes = std::mem::take(&mut output.shapes);
        let presented = self.draw(shapes, output.pixels_per_point, interval);
        for id in textures.free.drain() {
            self.egui_renderer.free_texture(&id);
        }
        let presented = presented?;
        if presented && !self.panel.paused {
            let step = if self.script.frames.is_some() { 1.0 / 60.0 } else { interval.min(0.5) };
            self.panel.time += step * self.panel.speed;
        }
        let after = self.after_frame(presented)?;
        Ok(if flow == Flow::Exit { Flow::Exit } else { after })
    }

    fn run_ui(&mut self) -> egui::FullOutput {
        let mut input = self.egui_state.take_egui_input(&self.window);
        let viewport = input.viewports.entry(egui::ViewportId::ROOT).or_default();
        egui_winit::update_viewport_info(viewport, &self.egui_ctx, &self.window, false);
        let adapter = self.ctx.adapter_name();
        let info = PanelInfo {
            stats: &self.stats,
            camera_mode: self.camera_mode(),
            adapter: &adapter,
            notes: &self.notes,
            timestamps: self.ctx.has_timestamps(),
            render_size: self.scene.size(),
        };
        let status = self.status.as_ref().filter(|s| s.1.elapsed().as_secs() < 4).map(|s| s.0.clone());
        let (panel_state, egui_ctx) = (&mut self.panel, &self.egui_ctx);
        let mut central = egui::Rect::NOTHING;
        let mut output = egui_ctx.run_ui(input, |ui| {
            panel::show(ui, panel_state, &info);
            central = ui.available_rect_before_wrap();
            overlay::show(ui, panel_state, central, status.as_deref());
        });
        self.egui_state.handle_platform_output(&self.window, std::mem::take(&mut output.platform_output));
        self.central = central;
        output
    }

    /// Acts on the panel's edits and button presses.
    fn apply_ui(&mut self) -> Flow {
        let requests = std::mem::take(&mut self.panel.requests);
        self.screenshot_requested |= requests.screenshot;
        if requests.reset_camera {
            self.camera.reset();
            self.panel.fov = self.camera.fov_y_deg();
        }
        if requests.toggle_fly {
            self.camera.toggle_mode();
        }
        self.surface.set_vsync(&self.ctx.device, self.panel.vsync);
        self.camera.set_fov(self.panel.fov);
        self.panel.error = self.scene.sync(&self.ctx, &self.panel.wants()).err().map(|e| e.to_string());
        if requests.quit {
            Flow::Exit
        } else {
            Flow::Continue
        }
    }

    /// The viewport in pixels of a `size` target: egui's free area, clamped to the target.
    fn viewport_px(&self, size: (u32, u32), pixels_per_point: f32) -> [u32; 4] {
        let r = self.central;
        if !r.is_positive() {
            return [0, 0, 0, 0];
        }
        let px = |v: f32, max: u32| ((v * pixels_per_point).round().max(0.0) as u32).min(max);
        let (x0, y0) = (px(r.min.x, size.0), px(r.min.y, size.1));
        let (x1, y1) = (px(r.max.x, size.0).max(x0), px(r.max.y, size.1).max(y0));
        [x0, y0, x1 - x0, y1 - y0]
    }

    fn draw(&mut self, shapes: Vec<egui::epaint::ClippedShape>, ppp: f32, interval: f32) -> anyhow::Result<bool> {
        let jobs = self.egui_ctx.tessellate(shapes, ppp);
        let frame = match self.surface.acquire(&self.ctx)? {
            Ok(frame) => frame,
            Err(skip) => {
                log::debug!("frame skipped: {skip:?}");
                self.report.skipped += 1;
                return Ok(false);
            }
        };
        let size = (frame.texture.width(), frame.texture.height());
        self.viewport = self.viewport_px(size, ppp);
        let [_, _, vw, vh] = self.viewport;
        let has_scene = vw > 0 && vh > 0;
        if has_scene {
            let scale = self.panel.render_scale.clamp(0.25, 1.0);
            let scaled = |v: u32| ((v as f32 * scale).round() as u32).max(1);
            self.scene.resize(&self.ctx.device, (scaled(vw), scaled(vh)))?;
        }
        let screen = egui_wgpu::ScreenDescriptor { size_in_pixels: [size.0, size.1], pixels_per_point: ppp };
        let views = FrameViews::of(&frame.texture, self.surface.scene_format());
        let mut encoder = self.ctx.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("Viewer::encoder") });
        if has_scene {
            let input = FrameInput { camera: self.camera.camera(), time: self.panel.time };
            self.scene.render(&self.ctx.queue, &mut encoder, &input, self.panel.view, self.panel.pyramid_level);
        }
        let egui_commands = self.egui_renderer.update_buffers(&self.ctx.device, &self.ctx.queue, &mut encoder, &jobs, &screen);
        self.compose(&mut encoder, &views, &jobs, &screen, has_scene);
        let shot = self.wants_screenshot().then(|| {
            let texture = screenshot_texture(&self.ctx.device, size, self.surface.format(), self.surface.scene_format());
            self.compose(&mut encoder, &FrameViews::of(&texture, self.surface.scene_format()), &jobs, &screen, has_scene);
            texture
        });
        self.ctx.queue.submit(egui_commands.into_iter().chain([encoder.finish()]));
        self.window.pre_present_notify();
        self.ctx.queue.present(frame);

        // Read back without stalling: the times shown are a frame or more old.
        let (a, b) = if has_scene {
            self.scene.end_frame();
            self.scene.poll_timings()
        } else {
            (None, None)
        };
        self.stats.push(f64::from(interval) * 1000.0, a.as_ref(), b.as_ref());
        if let Some(shot) = shot {
            self.save_screenshot(&shot)?;
        }
        self.report.window = [size.0, size.1];
        self.report.pixels_per_point = ppp;
        let render = if has_scene { self.scene.size().into() } else { [0, 0] };
        self.note_presented([size.0, size.1], render);
        Ok(true)
    }

    /// The scene viewport, then egui over the whole window.
    fn compose(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &FrameViews,
        jobs: &[egui::ClippedPrimitive],
        screen: &egui_wgpu::ScreenDescriptor,
        has_scene: bool,
    ) {
        let attachment = |view, load| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations { load, store: wgpu::StoreOp::Store },
            })
        };
        {
            let color = [attachment(&target.scene, wgpu::LoadOp::Clear(wgpu::Color::BLACK))];
            let mut pass = encoder.begin_render_pass(&describe("Viewer::scene_pass", &color));
            if has_scene {
                let [x, _, w, _] = self.viewport;
                let divider = self.panel.split.then(|| x + (self.panel.divider.clamp(0.0, 1.0) * w as f32).round() as u32);
                self.scene.draw(&mut pass, self.viewport, divider);
            }
        }
        let color = [attachment(&target.ui, wgpu::LoadOp::Load)];
        let mut pass = encoder.begin_render_pass(&describe("Viewer::egui_pass", &color)).forget_lifetime();
        self.egui_renderer.render(&mut pass, jobs, screen);
    }

    fn wants_screenshot(&mut self) -> bool {
        let last_scripted = match (self.script.frames, &self.script.screenshot) {
            (Some(n), Some(_)) => self.report.frames + 1 >= n && !self.storm_pending(),
            _ => false,
        };
        if cfg!(target_arch = "wasm32") && self.screenshot_requested {
            // Reading the frame back would block, which a web page cannot; the browser saves
            // the canvas itself.
            self.screenshot_requested = false;
            self.status = Some(("screenshots: right-click the canvas and save the image (the browser's)".into(), Instant::now()));
        }
        self.screenshot_requested || last_scripted
    }

    #[cfg(target_arch = "wasm32")]
    fn save_screenshot(&mut self, _shot: &wgpu::Texture) -> anyhow::Result<()> {
        anyhow::bail!("screenshots are not read back on the web")
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn save_screenshot(&mut self, shot: &wgpu::Texture) -> anyhow::Result<()> {
        let image = water_ssr::readback::read_rgba8(&self.ctx.device, &self.ctx.queue, shot)?;
        if self.screenshot_requested {
            self.screenshot_requested = false;
            let message = match std::env::current_dir().map_err(anyhow::Error::from).and_then(|dir| save_numbered(&dir, &image)) {
                Ok(path) => format!("saved {}", path.display()),
                Err(e) => format!("screenshot failed: {e:#}"),
            };
            eprintln!("{message}");
            self.status = Some((message, Instant::now()));
        } else if let Some(path) = &self.script.screenshot {
            write_png(path, image.width, image.height, &image.data, self.script.force)?;
            eprintln!("wrote {} ({}x{})", path.display(), image.width, image.height);
        }
        Ok(())
    }

    /// Counts the frame, runs the test hooks and decides whether a scripted run is over.
    fn after_frame(&mut self, presented: bool) -> anyhow::Result<Flow> {
        if presented {
            self.report.frames += 1;
            if let Some(live) = Live::of(&self.ctx.instance) {
                self.report.live_first.get_or_insert(live);
                self.report.live_last = Some(live);
                self.report.live_max = Some(self.report.live_max.map_or(live, |m| m.max(live)));
            }
            if self.script.lose_device_after == Some(self.report.frames) {
                self.ctx.device.destroy();
                let _ = self.ctx.device.poll(wgpu::PollType::Poll);
            }
        }
        if self.report.frames >= 1 {
            self.storm_step();
        }
        match self.script.frames {
            Some(n) if self.report.frames >= n && !self.storm_pending() => Ok(Flow::Exit),
            _ => Ok(Flow::Continue),
        }
    }

    /// Whether the resize storm still runs: until its steps are done, the starting size is
    /// asked for again, and a frame has been presented after that.
    pub(crate) fn storm_pending(&self) -> bool {
        let r = &self.report;
        self.script.resize_storm.is_some_and(|n| r.storm_steps < n || !r.storm_restored || r.frames_after_storm == 0)
    }

    /// Counts a presented frame into [`Report::presented_sizes`].
    fn note_presented(&mut self, surface: [u32; 2], render: [u32; 2]) {
        let r = &mut self.report;
        if r.storm_restored {
            r.frames_after_storm += 1;
        }
        match r.presented_sizes.last_mut() {
            Some(last) if last.surface == surface && last.render == render => last.frames += 1,
            _ => r.presented_sizes.push(PresentedSize { surface, render, frames: 1 }),
        }
    }

    /// One step of the resize storm: the window is asked for a new size (X11 applies it
    /// later, with its own resize events) and the viewer handles it at once, as it handles a
    /// resize event; zero sizes cannot be asked of X11 and are handled directly.
    fn storm_step(&mut self) {
        let Some(n) = self.script.resize_storm else { return };
        let start = self.storm_start.get_or_insert(self.window.inner_size());
        let start = *start;
        let size = if self.report.storm_steps < n {
            let (w, h) = STORM_SIZES[self.report.storm_steps as usize % STORM_SIZES.len()];
            self.report.storm_steps += 1;
            winit::dpi::PhysicalSize::new(w, h)
        } else if !self.report.storm_restored {
            self.report.storm_restored = true;
            start
        } else {
            return;
        };
        if size.width > 0 && size.height > 0 {
            let _ = self.window.request_inner_size(size);
        }
        self.resize(size);
    }

    /// Writes the `--stats` report and fails on wgpu validation errors.
    pub fn finish(&mut self) -> anyhow::Result<()> {
        let r = &mut self.report;
        r.viewport = self.viewport;
        r.render_size = self.scene.size().into();
        r.validation_errors = self.ctx.error_count();
        r.surface_format = format!("{:?}", self.surface.format());
        r.scene_format = format!("{:?}", self.surface.scene_format());
        r.present_mode = format!("{:?}", self.surface.present_mode());
        r.adapter = self.ctx.adapter_name();
        let camera = self.camera.camera();
        (r.camera_eye, r.camera_target) = (camera.eye.to_array(), camera.target.to_array());
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(path) = &self.script.stats {
            write_file(path, serde_json::to_string_pretty(&self.report)?.as_bytes(), self.script.force)?;
        }
        if self.ctx.error_count() > 0 {
            anyhow::bail!("{} wgpu validation error(s) were reported (see log)", self.ctx.error_count());
        }
        Ok(())
    }
}

fn describe<'a>(label: &'a str, color: &'a [Option<wgpu::RenderPassColorAttachment<'a>>]) -> wgpu::RenderPassDescriptor<'a> {
    wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: color,
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    }
}

/// The two views of a frame: the scene's sRGB view and egui's view in the surface format
/// (the same format where the surface has no view formats).
struct FrameViews {
    scene: wgpu::TextureView,
    ui: wgpu::TextureView,
}

impl FrameViews {
    fn of(texture: &wgpu::Texture, scene_format: wgpu::TextureFormat) -> Self {
        let scene = texture.create_view(&wgpu::TextureViewDescriptor { format: Some(scene_format), ..Default::default() });
        Self { scene, ui: texture.create_view(&wgpu::TextureViewDescriptor::default()) }
    }
}

/// A texture like the surface's frames that can be read back.
fn screenshot_texture(
    device: &wgpu::Device,
    size: (u32, u32),
    format: wgpu::TextureFormat,
    scene_format: wgpu::TextureFormat,
) -> wgpu::Texture {
    let view_formats = [scene_format];
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("Viewer::screenshot"),
        size: wgpu::Extent3d { width: size.0, height: size.1, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: if scene_format == format { &[] } else { &view_formats },
    })
}

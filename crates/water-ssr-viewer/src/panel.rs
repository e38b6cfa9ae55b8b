//! The settings panel: every SSR, water, sun and sky setting with its documented range, the
//! animation clock, the debug view, the A/B split and the frame-time graph.
//!
//! The widgets edit a [`PanelState`]; [`PanelState::wants`] turns it into what the scene
//! renderers should draw, and [`crate::scene::SceneView::sync`] applies that. The settings
//! structs are destructured without `..` below, so adding a field to one of them does not
//! compile until the panel has a widget for it.

use egui::{Slider, SliderClamping, Ui};
use water_ssr::passes::debug_view::DebugView;
use water_ssr::{
    Fallback, HitValidation, ProbeLookup, SkySettings, SsrSettings, SunSettings, TraceMethod, TraceResolution, WaterMeshKind,
    WaterSettings, Wave, MAX_WAVES,
};

use crate::camera::CameraMode;
use crate::scene::SceneWants;
use crate::stats::{pass_color, FrameStats};
use crate::SplitPreset;

/// Width of the panel in points when it opens.
pub const PANEL_WIDTH: f32 = 290.0;

type Range<T> = std::ops::RangeInclusive<T>;

// The widget ranges: the documented ranges of the settings' `validate()`. Where a range is
// open at 0, the slider starts at a small positive value instead.
const MAX_STEPS: Range<u32> = 1..=4096;
const STEP_SIZE: Range<f32> = 0.001..=100.0;
const BIAS: Range<f32> = 0.001..=100.0;
const REFINE_STEPS: Range<u32> = 0..=64;
const THICKNESS: Range<f32> = 0.001..=100.0;
const ITERATIONS: Range<u32> = 1..=8192;
const STRIDE: Range<u32> = 1..=64;
const START_STEPS: Range<u32> = 0..=16;
const PROBE_SCALE: Range<f32> = 0.125..=1.0;
const PROBE_MARGIN: Range<f32> = 0.0..=2.0;
const PROBE_STEPS: Range<u32> = 1..=64;
/// Every level a pyramid can have; the pass clamps to the levels the size has.
const PYRAMID_LEVELS: Range<u32> = 0..=(water_ssr::passes::ssr::pyramid::MAX_PYRAMID_LEVELS as u32 - 1);
const UNIT: Range<f32> = 0.0..=1.0;
const SPECULAR: Range<f32> = 0.0..=10.0;
const SHININESS: Range<f32> = 1.0..=10_000.0;
const GRID: Range<u32> = 8..=2048;
const CELL_PIXELS: Range<f32> = 2.0..=64.0;
const EXTENT: Range<f32> = 1.0..=100_000.0;
const AMPLITUDE: Range<f32> = 0.0..=10.0;
const WAVELENGTH: Range<f32> = 0.01..=10_000.0;
const ANGLE: Range<f32> = -360.0..=360.0;
const WAVE_SPEED: Range<f32> = 0.0..=1000.0;
const ELEVATION: Range<f32> = -90.0..=90.0;
const INTENSITY: Range<f32> = 0.0..=100.0;
const SUN_SIZE: Range<f32> = 0.05..=20.0;
const SUN_BRIGHTNESS: Range<f32> = 0.0..=1000.0;
const AMBIENT: Range<f32> = 0.0..=4.0;
const CUBE_SIZES: Range<u32> = 2..=12;

/// One-shot requests from buttons, handled by the viewer after the frame's UI pass.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct Requests {
    /// Save a screenshot.
    pub screenshot: bool,
    /// Reset the camera.
    pub reset_camera: bool,
    /// Switch orbit / fly.
    pub toggle_fly: bool,
    /// Quit.
    pub quit: bool,
}

/// Everything the panel edits.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelState {
    /// Side A's (or the only) tracing settings.
    pub ssr: SsrSettings,
    /// Side B's tracing settings.
    pub ssr_b: SsrSettings,
    /// Water surface.
    pub water: WaterSettings,
    /// Sun.
    pub sun: SunSettings,
    /// Sky.
    pub sky: SkySettings,
    /// Animation time, seconds.
    pub time: f32,
    /// Animation paused.
    pub paused: bool,
    /// Animation speed multiplier.
    pub speed: f32,
    /// What the viewport shows.
    pub view: DebugView,
    /// The depth pyramid level the pyramid view shows (0 = full size).
    pub pyramid_level: u32,
    /// Split-screen A/B on.
    pub split: bool,
    /// Divider position, 0 (left) to 1 (right) of the viewport.
    pub divider: f32,
    /// Vertical sync on.
    pub vsync: bool,
    /// 3D resolution relative to the window's.
    pub render_scale: f32,
    /// Vertical field of view, degrees.
    pub fov: f32,
    /// The panel is shown.
    pub visible: bool,
    /// The help overlay is shown.
    pub help: bool,
    /// The last settings the renderer refused, shown in red.
    pub error: Option<String>,
    /// Button presses to handle.
    pub requests: Requests,
    /// The tracing methods the device runs, which the method menus offer (all of them unless
    /// the device has no compute: [`water_ssr::Capabilities::methods`]). Without Hi-Z there
    /// is no depth pyramid, and the debug views leave the pyramid out too.
    pub methods: Vec<TraceMethod>,
}

impl PanelState {
    /// The panel for `scene`'s water and lighting, tracing with `ssr`.
    pub fn new(scene: &water_ssr::Scene, ssr: SsrSettings, fov: f32) -> Self {
        Self {
            ssr_b: SplitPreset::Seed.apply(&ssr),
            ssr,
            water: scene.water.clone(),
            sun: scene.sun.clone(),
            sky: scene.sky.clone(),
            time: 0.0,
            paused: false,
            speed: 1.0,
            view: DebugView::Final,
            pyramid_level: 2,
            split: false,
            divider: 0.5,
            vsync: true,
            render_scale: 1.0,
            fov,
            visible: true,
            help: false,
            error: None,
            requests: Requests::default(),
            methods: TraceMethod::ALL.to_vec(),
        }
    }

    /// What the renderers should draw.
    pub fn wants(&self) -> SceneWants<'_> {
        SceneWants {
            ssr_a: &self.ssr,
            ssr_b: self.split.then_some(&self.ssr_b),
            water: &self.water,
            sun: &self.sun,
            sky: &self.sky,
            view: self.view,
        }
    }
}

/// Read-only facts the panel shows.
pub struct PanelInfo<'a> {
    /// Frame history.
    pub stats: &'a FrameStats,
    /// The camera's mode.
    pub camera_mode: CameraMode,
    /// GPU adapter name.
    pub adapter: &'a str,
    /// What this adapter lacks that changes what is drawn, one line each.
    pub notes: &'a [String],
    /// Whether the device times passes (timestamp queries).
    pub timestamps: bool,
    /// 3D render size in pixels.
    pub render_size: (u32, u32),
}

/// One line for each feature the device lacks that the image depends on. Timestamp queries
/// only change the panel, whose performance section says so itself.
pub fn capability_notes(capabilities: &water_ssr::Capabilities) -> Vec<String> {
    let mut notes = Vec::new();
    if !capabilities.compute {
        notes.push(NO_COMPUTE_NOTE.into());
    }
    if !capabilities.primitive_index {
        notes.push("exact hit test off: this adapter has no primitive index; hits use the thickness test".into());
    } else if !capabilities.compute {
        notes.push("exact hit test off: this adapter has no storage buffers to read the mesh from; hits use the thickness test".into());
    }
    notes
}

/// The panel's line where the device has no compute (WebGL2).
pub const NO_COMPUTE_NOTE: &str =
    "Hi-Z and the pyramid view off: this adapter has no compute shaders or storage buffers (WebGL2), which the depth pyramid needs";

/// Adds the panel on the right of `ui` when it is visible.
pub fn show(ui: &mut Ui, state: &mut PanelState, info: &PanelInfo<'_>) {
    if !state.visible {
        return;
    }
    egui::Panel::right("settings").default_size(PANEL_WIDTH).min_size(200.0).show(ui, |ui| {
        egui::ScrollArea::vertical().show(ui, |ui| {
            header(ui, state, info);
            section(ui, "Performance", true, |ui| performance(ui, state, info));
            section(ui, "View", true, |ui| view(ui, state, info));
            section(ui, "Screen-space reflections", true, |ui| {
                ui.push_id("ssr_a", |ui| ssr_ui(ui, &mut state.ssr, &state.methods));
                ui.small(state.ssr.method.description());
            });
            section(ui, "A/B split screen", true, |ui| split(ui, state));
            section(ui, "Animation", true, |ui| animation(ui, state));
            section(ui, "Water", true, |ui| water_ui(ui, &mut state.water));
            section(ui, "Sun", false, |ui| sun_ui(ui, &mut state.sun));
            section(ui, "Sky", false, |ui| sky_ui(ui, &mut state.sky));
        });
    });
}

fn section(ui: &mut Ui, title: &str, open: bool, add: impl FnOnce(&mut Ui)) {
    egui::CollapsingHeader::new(title).default_open(open).show(ui, add);
}

fn header(ui: &mut Ui, state: &mut PanelState, info: &PanelInfo<'_>) {
    ui.heading("water-ssr");
    ui.small(info.adapter);
    for note in info.notes {
        ui.small(note);
    }
    ui.horizontal(|ui| {
        state.help ^= ui.button("Help (F1)").clicked();
        state.requests.screenshot |= ui.button("Screenshot (F12)").clicked();
        state.requests.quit |= ui.button("Quit").clicked();
    });
    if let Some(e) = &state.error {
        ui.colored_label(egui::Color32::from_rgb(255, 110, 90), e);
    }
}

fn performance(ui: &mut Ui, _state: &mut PanelState, info: &PanelInfo<'_>) {
    let stats = info.stats;
    let fps = stats.fps().map_or("-".into(), |f| format!("{f:.1}"));
    let frame = stats.mean_interval(30).map_or("-".into(), |ms| format!("{ms:.1} ms"));
    ui.label(format!("{fps} FPS, frame {frame}, render {}x{}", info.render_size.0, info.render_size.1));
    let (passes, b) = stats.mean_gpu(30);
    if !info.timestamps {
        ui.label("GPU times: this adapter has no timestamp queries");
    } else if passes.is_empty() {
        // They come back a frame or more late (on the web, when the browser maps them).
        ui.label("GPU times: none read back yet");
    } else {
        ui.horizontal_wrapped(|ui| {
            for (k, (name, ms)) in passes.iter().enumerate() {
                ui.colored_label(pass_color(k), format!("{name} {ms:.2}"));
            }
        });
        let total: f64 = passes.iter().map(|p| p.1).sum();
        let b = b.map_or(String::new(), |ms| format!(", B {ms:.2}"));
        ui.label(format!("GPU ms: A {total:.2}{b}"));
    }
    stats.graph(ui, 60.0);
}

fn view(ui: &mut Ui, state: &mut PanelState, info: &PanelInfo<'_>) {
    egui::ComboBox::from_label("debug view").selected_text(state.view.name()).show_ui(ui, |ui| {
        let pyramid = state.methods.contains(&TraceMethod::HiZ);
        for (i, v) in DebugView::ALL.into_iter().enumerate() {
            if v != DebugView::Pyramid || pyramid {
                ui.selectable_value(&mut state.view, v, format!("{} {}", i + 1, v.name()));
            }
        }
    });
    ui.small(state.view.description());
    if state.view == DebugView::Pyramid {
        ui.add(Slider::new(&mut state.pyramid_level, PYRAMID_LEVELS).text("pyramid level"));
    }
    ui.add(Slider::new(&mut state.render_scale, 0.25..=1.0).text("render scale"));
    ui.checkbox(&mut state.vsync, "vsync (V)");
    ui.horizontal(|ui| {
        let fly = info.camera_mode == CameraMode::Fly;
        let orbit_clicked = ui.selectable_label(!fly, "orbit").clicked();
        let fly_clicked = ui.selectable_label(fly, "fly (F)").clicked();
        state.requests.toggle_fly |= (orbit_clicked && fly) || (fly_clicked && !fly);
        state.requests.reset_camera |= ui.button("reset (R)").clicked();
    });
    ui.add(Slider::new(&mut state.fov, 1.0..=170.0).text("field of view (°)"));
}

fn split(ui: &mut Ui, state: &mut PanelState) {
    ui.checkbox(&mut state.split, "split screen: A left, B right (B)");
    ui.add_enabled(state.split, Slider::new(&mut state.divider, 0.0..=1.0).text("divider"));
    ui.horizontal_wrapped(|ui| {
        ui.label("B =");
        for (preset, label) in [
            (SplitPreset::Seed, "the seed"),
            (SplitPreset::NoRefine, "A without binary search"),
            (SplitPreset::NoSsr, "A without SSR"),
            (SplitPreset::Same, "A"),
        ] {
            if ui.small_button(label).clicked() {
                state.ssr_b = preset.apply(&state.ssr);
            }
        }
    });
    egui::CollapsingHeader::new("B's reflections").default_open(false).show(ui, |ui| {
        ui.push_id("ssr_b", |ui| ssr_ui(ui, &mut state.ssr_b, &state.methods));
    });
}

fn animation(ui: &mut Ui, state: &mut PanelState) {
    ui.horizontal(|ui| {
        ui.checkbox(&mut state.paused, "paused (Space)");
        ui.add(egui::DragValue::new(&mut state.time).speed(0.02).suffix(" s").range(-1.0e6..=1.0e6));
    });
    ui.add(Slider::new(&mut state.speed, -2.0..=4.0).text("speed"));
}

fn float(ui: &mut Ui, v: &mut f32, range: Range<f32>, log: bool, text: &str) {
    ui.add(Slider::new(v, range).logarithmic(log).clamping(SliderClamping::Edits).text(text));
}

fn int(ui: &mut Ui, v: &mut u32, range: Range<u32>, log: bool, text: &str) {
    ui.add(Slider::new(v, range).logarithmic(log).clamping(SliderClamping::Edits).text(text));
}

fn color(ui: &mut Ui, c: &mut [f32; 3], text: &str) {
    ui.horizontal(|ui| {
        ui.color_edit_button_rgb(c);
        ui.label(text);
    });
}

/// The ranges are [`SsrSettings::validate`]'s; a slider's lower end stands in for "above 0".
/// The method menu offers `methods`.
fn ssr_ui(ui: &mut Ui, s: &mut SsrSettings, methods: &[TraceMethod]) {
    let SsrSettings {
        enabled,
        method,
        resolution,
        max_steps,
        step_size,
        bias,
        refine,
        refine_steps,
        refine_bias,
        thickness,
        stride,
        jitter,
        max_iterations,
        hiz_start_steps,
        validation,
        fallback,
        planar,
        reshade,
    } = s;
    ui.checkbox(enabled, "trace reflections");
    egui::ComboBox::from_label("fallback").selected_text(fallback.name()).show_ui(ui, |ui| {
        for f in Fallback::ALL {
            ui.selectable_value(fallback, f, f.name());
        }
    });
    if *fallback == Fallback::Planar {
        float(ui, &mut planar.scale, PROBE_SCALE, false, "probe scale");
        float(ui, &mut planar.margin, PROBE_MARGIN, false, "probe margin");
        int(ui, &mut planar.steps, PROBE_STEPS, false, "probe steps");
        egui::ComboBox::from_label("probe lookup").selected_text(planar.lookup.name()).show_ui(ui, |ui| {
            for l in ProbeLookup::ALL {
                ui.selectable_value(&mut planar.lookup, l, l.name());
            }
        });
    }
    ui.add_enabled_ui(*enabled, |ui| {
        ui.checkbox(reshade, "hits seen from the water")
            .on_hover_text("the hit's specular seen along the reflected ray, not from the camera");
        egui::ComboBox::from_label("method").selected_text(method.name()).show_ui(ui, |ui| {
            for &m in methods {
                ui.selectable_value(method, m, m.name()).on_hover_text(m.description());
            }
        });
        egui::ComboBox::from_label("trace resolution").selected_text(resolution.name()).show_ui(ui, |ui| {
            for r in TraceResolution::ALL {
                ui.selectable_value(resolution, r, r.name());
            }
        });
        if *method != TraceMethod::Linear {
            float(ui, thickness, THICKNESS, true, "thickness (m)");
            int(ui, max_iterations, ITERATIONS, true, "max iterations");
        }
        if *method == TraceMethod::Dda {
            int(ui, stride, STRIDE, false, "stride (px)");
            float(ui, jitter, UNIT, false, "jitter");
        }
        if *method == TraceMethod::HiZ {
            int(ui, hiz_start_steps, START_STEPS, false, "start steps");
        }
        let mut on = *validation != HitValidation::off();
        if ui.checkbox(&mut on, "hit validation").changed() {
            *validation = if on { HitValidation::default() } else { HitValidation::off() };
        }
        if *method != TraceMethod::Linear {
            ui.checkbox(&mut validation.exact, "exact hit test");
        }
        if *method != TraceMethod::Linear {
            return;
        }
        int(ui, max_steps, MAX_STEPS, true, "max steps");
        float(ui, step_size, STEP_SIZE, true, "step size (m)");
        float(ui, bias, BIAS, true, "hit bias δ (m)");
        ui.checkbox(refine, "binary search refinement");
        ui.add_enabled_ui(*refine, |ui| {
            int(ui, refine_steps, REFINE_STEPS, false, "refine steps");
            // Refinement ends at a smaller threshold than the hit test: at most the bias.
            *refine_bias = refine_bias.min(*bias);
            float(ui, refine_bias, (0.0001f32).min(*bias)..=*bias, true, "refine bias (m)");
        });
    });
}

/// The ranges are [`WaterSettings::validate`]'s.
fn water_ui(ui: &mut Ui, w: &mut WaterSettings) {
    let WaterSettings {
        waves,
        color: body,
        diffuse,
        specular,
        specular_color,
        shininess,
        reflectivity,
        fresnel,
        fresnel_f0,
        mesh,
        cell_pixels,
        grid_resolution,
        extent,
    } = w;
    ui.checkbox(fresnel, "Schlick Fresnel");
    if *fresnel {
        float(ui, fresnel_f0, UNIT, false, "F0");
    } else {
        float(ui, reflectivity, UNIT, false, "reflectivity");
    }
    color(ui, body, "body colour");
    float(ui, diffuse, UNIT, false, "diffuse k_d");
    float(ui, specular, SPECULAR, false, "specular k_S");
    color(ui, specular_color, "specular colour");
    float(ui, shininess, SHININESS, true, "shininess m");
    egui::ComboBox::from_label("water mesh").selected_text(mesh.name()).show_ui(ui, |ui| {
        for kind in WaterMeshKind::ALL {
            ui.selectable_value(mesh, kind, kind.name());
        }
    });
    match mesh {
        WaterMeshKind::Projected => float(ui, cell_pixels, CELL_PIXELS, false, "cell size on screen (px)"),
        WaterMeshKind::Fixed => int(ui, grid_resolution, GRID, true, "grid cells per side"),
    }
    float(ui, extent, EXTENT, true, "water reach (m)");
    ui.separator();
    let mut remove = None;
    for (i, wave) in waves.iter_mut().enumerate() {
        ui.push_id(i, |ui| {
            ui.horizontal(|ui| {
                ui.strong(format!("wave {}", i + 1));
                if ui.small_button("remove").clicked() {
                    remove = Some(i);
                }
            });
            wave_ui(ui, wave);
        });
    }
    if let Some(i) = remove {
        waves.remove(i);
    }
    if ui.add_enabled(waves.len() < MAX_WAVES, egui::Button::new("add wave")).clicked() {
        waves.push(Wave::deep_water(0.04, 4.0, 45.0 * waves.len() as f32, 0.5));
    }
}

/// The ranges are those of `Wave`'s validation in [`WaterSettings::validate`].
fn wave_ui(ui: &mut Ui, wave: &mut Wave) {
    let Wave { amplitude, wavelength, direction_deg, steepness, speed } = wave;
    float(ui, amplitude, AMPLITUDE, true, "amplitude (m)");
    float(ui, wavelength, WAVELENGTH, true, "wavelength (m)");
    float(ui, direction_deg, ANGLE, false, "direction (°)");
    float(ui, steepness, UNIT, false, "steepness Q");
    ui.horizontal(|ui| {
        float(ui, speed, WAVE_SPEED, true, "speed (m/s)");
        if ui.small_button("deep").on_hover_text("deep-water speed for this wavelength").clicked() {
            *speed = Wave::deep_water(*amplitude, *wavelength, *direction_deg, *steepness).speed;
        }
    });
}

/// The ranges are [`SunSettings::validate`]'s.
fn sun_ui(ui: &mut Ui, s: &mut SunSettings) {
    let SunSettings { azimuth_deg, elevation_deg, color: light, intensity } = s;
    float(ui, azimuth_deg, ANGLE, false, "azimuth (°)");
    float(ui, elevation_deg, ELEVATION, false, "elevation (°)");
    color(ui, light, "colour");
    float(ui, intensity, INTENSITY, true, "intensity");
}

/// The ranges are [`SkySettings::validate`]'s; the cube size is offered in powers of two.
fn sky_ui(ui: &mut Ui, s: &mut SkySettings) {
    let SkySettings { zenith, horizon, ground, sun_size_deg, sun_brightness, ambient, resolution } = s;
    color(ui, zenith, "zenith");
    color(ui, horizon, "horizon");
    color(ui, ground, "ground");
    float(ui, sun_size_deg, SUN_SIZE, true, "sun disc radius (°)");
    float(ui, sun_brightness, SUN_BRIGHTNESS, true, "sun disc brightness");
    float(ui, ambient, AMBIENT, false, "ambient");
    egui::ComboBox::from_label("cube face size").selected_text(resolution.to_string()).show_ui(ui, |ui| {
        for r in CUBE_SIZES.map(|p| 1u32 << p) {
            ui.selectable_value(resolution, r, r.to_string());
        }
    });
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use egui::{Event, PointerButton, Pos2, Rect, Shape};

    fn info(stats: &FrameStats) -> PanelInfo<'_> {
        PanelInfo { stats, camera_mode: CameraMode::Orbit, adapter: "test", notes: &[], timestamps: false, render_size: (32, 24) }
    }

    fn find_text(shapes: &[egui::epaint::ClippedShape], text: &str) -> Option<Rect> {
        fn walk(shape: &Shape, text: &str) -> Option<Rect> {
            match shape {
                Shape::Text(t) if t.galley.text() == text => Some(t.visual_bounding_rect()),
                Shape::Vec(v) => v.iter().find_map(|s| walk(s, text)),
                _ => None,
            }
        }
        shapes.iter().find_map(|c| walk(&c.shape, text))
    }

    /// A headless egui that runs the real panel and clicks its widgets by their text.
    struct Harness {
        ctx: egui::Context,
        state: PanelState,
        stats: FrameStats,
        shapes: Vec<egui::epaint::ClippedShape>,
    }

    impl Harness {
        /// The panel for the linear march (whose widgets the tests click), Fresnel off.
        fn new() -> Self {
            let mut scene = water_ssr::Scene::default();
            scene.water.fresnel = false;
            Self::with(&scene, SsrSettings { method: TraceMethod::Linear, ..SsrSettings::default() })
        }

        fn with(scene: &water_ssr::Scene, ssr: SsrSettings) -> Self {
            let state = PanelState::new(scene, ssr, 50.0);
            let mut h = Self { ctx: egui::Context::default(), state, stats: FrameStats::default(), shapes: Vec::new() };
            h.pass(Vec::new());
            h
        }

        fn pass(&mut self, events: Vec<Event>) {
            let input = egui::RawInput {
                screen_rect: Some(Rect::from_min_size(Pos2::ZERO, egui::vec2(900.0, 6000.0))),
                events,
                ..Default::default()
            };
            let (state, info) = (&mut self.state, info(&self.stats));
            let mut out = self.ctx.run_ui(input, |ui| show(ui, state, &info));
            out.textures_delta.clear();
            self.shapes = std::mem::take(&mut out.shapes);
        }

        fn click(&mut self, text: &str) {
            let at = find_text(&self.shapes, text).unwrap_or_else(|| panic!("`{text}` is not in the panel")).center();
            let button = |pressed| Event::PointerButton { pos: at, button: PointerButton::Primary, pressed, modifiers: Default::default() };
            self.pass(vec![Event::PointerMoved(at)]);
            self.pass(vec![button(true)]);
            self.pass(vec![button(false)]);
            self.pass(Vec::new());
        }
    }

    /// The default panel after unticking the binary search and adding a wave with the mouse.
    pub(crate) fn edited_through_the_ui() -> PanelState {
        let mut h = Harness::new();
        h.click("binary search refinement");
        h.click("add wave");
        h.state
    }

    #[test]
    fn clicks_edit_the_state() {
        let mut h = Harness::new();
        let before = h.state.clone();
        h.click("binary search refinement");
        assert!(!h.state.ssr.refine);
        h.click("add wave");
        assert_eq!(h.state.water.waves.len(), before.water.waves.len() + 1);
        h.click("remove");
        assert_eq!(h.state.water.waves.len(), before.water.waves.len());
        assert_ne!(h.state.water.waves[0], before.water.waves[0], "the first wave was removed");
        h.click("split screen: A left, B right (B)");
        assert!(h.state.split);
        h.click("A without SSR");
        assert!(!h.state.ssr_b.enabled);
        h.click("Screenshot (F12)");
        assert!(h.state.requests.screenshot);
        assert_eq!(h.state.wants().ssr_b, Some(&h.state.ssr_b));
    }

    #[test]
    fn without_compute_the_menus_offer_only_what_runs() {
        let pyramid = format!("{} pyramid", DebugView::ALL.iter().position(|&v| v == DebugView::Pyramid).unwrap() + 1);
        for (methods, offered) in [(TraceMethod::ALL.to_vec(), true), (water_ssr::Capabilities::WEBGL2.methods(), false)] {
            let mut h = Harness::with(&water_ssr::Scene::default(), SsrSettings { method: TraceMethod::Dda, ..SsrSettings::default() });
            h.state.methods = methods;
            h.pass(Vec::new());
            h.click("dda");
            assert!(find_text(&h.shapes, "linear").is_some(), "the method menu is open");
            assert_eq!(find_text(&h.shapes, "hiz").is_some(), offered, "hiz offered: {offered}");
            h.click("final");
            assert!(find_text(&h.shapes, "1 final").is_some(), "the debug view menu is open");
            assert_eq!(find_text(&h.shapes, &pyramid).is_some(), offered, "the pyramid view offered: {offered}");
        }
    }

    #[test]
    fn the_notes_say_what_the_adapter_lacks_one_line_each() {
        use water_ssr::Capabilities;
        assert!(capability_notes(&Capabilities::FULL).is_empty());
        let webgl2 = capability_notes(&Capabilities::WEBGL2);
        assert_eq!(webgl2.len(), 2, "{webgl2:?}");
        assert_eq!(webgl2[0], NO_COMPUTE_NOTE);
        assert!(webgl2[1].contains("no primitive index"), "{webgl2:?}");
        let storage = capability_notes(&Capabilities { compute: false, ..Capabilities::FULL });
        assert!(storage[1].contains("no storage buffers"), "{storage:?}");
        assert!(NO_COMPUTE_NOTE.contains("Hi-Z") && NO_COMPUTE_NOTE.contains("WebGL2"));
    }

    #[test]
    fn every_setting_section_is_shown_with_its_widgets() {
        let h = Harness::new();
        for text in [
            "max steps",
            "step size (m)",
            "hit bias δ (m)",
            "refine steps",
            "refine bias (m)",
            "reflectivity",
            "shininess m",
            "wave 4",
            "debug view",
            "speed",
        ] {
            assert!(find_text(&h.shapes, text).is_some(), "`{text}` missing");
        }
    }

    #[test]
    fn the_default_method_shows_its_own_widgets() {
        let h = Harness::with(&water_ssr::Scene::default(), SsrSettings::default());
        for text in ["method", "hiz", "thickness (m)", "max iterations", "start steps", "hit validation", "Schlick Fresnel", "F0"] {
            assert!(find_text(&h.shapes, text).is_some(), "`{text}` missing");
        }
        for text in ["max steps", "stride (px)", "reflectivity"] {
            assert!(find_text(&h.shapes, text).is_none(), "`{text}` belongs to another method or to Fresnel off");
        }
        let mut h = h;
        h.click("hit validation");
        assert_eq!(h.state.ssr.validation, water_ssr::HitValidation::off(), "unticking turns every step off");
    }

    #[test]
    fn the_slider_ranges_are_the_documented_ones() {
        // Each widget range's ends validate; one step beyond a closed end does not.
        let (ssr, water, sun, sky) = (SsrSettings::default(), WaterSettings::default(), SunSettings::default(), SkySettings::default());
        let ssr_at = |f: &dyn Fn(&mut SsrSettings)| {
            let mut s = SsrSettings { refine_bias: 0.0005, ..ssr.clone() };
            f(&mut s);
            s.validate()
        };
        for v in [*MAX_STEPS.start(), *MAX_STEPS.end()] {
            ssr_at(&|s| s.max_steps = v).unwrap();
        }
        assert!(ssr_at(&|s| s.max_steps = MAX_STEPS.end() + 1).is_err() && ssr_at(&|s| s.max_steps = 0).is_err());
        for v in [*REFINE_STEPS.start(), *REFINE_STEPS.end()] {
            ssr_at(&|s| s.refine_steps = v).unwrap();
        }
        assert!(ssr_at(&|s| s.refine_steps = REFINE_STEPS.end() + 1).is_err());
        for v in [*STEP_SIZE.start(), *STEP_SIZE.end()] {
            ssr_at(&|s| s.step_size = v).unwrap();
        }
        for v in [*BIAS.start(), *BIAS.end()] {
            ssr_at(&|s| s.bias = v).unwrap();
        }
        assert!(ssr_at(&|s| s.step_size = STEP_SIZE.end() * 1.01).is_err() && ssr_at(&|s| s.bias = 0.0).is_err());

        let water_at = |f: &dyn Fn(&mut WaterSettings)| {
            let mut w = water.clone();
            f(&mut w);
            w.validate()
        };
        type WaterField = fn(&mut WaterSettings, f32);
        let fields: [(WaterField, Range<f32>); 11] = [
            (|w, v| w.reflectivity = v, UNIT),
            (|w, v| w.cell_pixels = v, CELL_PIXELS),
            (|w, v| w.diffuse = v, UNIT),
            (|w, v| w.specular = v, SPECULAR),
            (|w, v| w.shininess = v, SHININESS),
            (|w, v| w.extent = v, EXTENT),
            (|w, v| w.waves[0].amplitude = v, AMPLITUDE),
            (|w, v| w.waves[0].wavelength = v, WAVELENGTH),
            (|w, v| w.waves[0].steepness = v, UNIT),
            (|w, v| w.waves[0].speed = v, WAVE_SPEED),
            (|w, v| w.waves[0].direction_deg = v, ANGLE),
        ];
        for (set, range) in fields {
            for v in [*range.start(), *range.end()] {
                water_at(&|w| set(w, v)).unwrap();
            }
        }
        for v in [*GRID.start(), *GRID.end()] {
            water_at(&|w| w.grid_resolution = v).unwrap();
        }
        assert!(
            water_at(&|w| w.grid_resolution = GRID.start() - 1).is_err() && water_at(&|w| w.shininess = SHININESS.end() + 1.0).is_err()
        );

        for (el, i) in [(*ELEVATION.start(), *INTENSITY.start()), (*ELEVATION.end(), *INTENSITY.end())] {
            SunSettings { elevation_deg: el, intensity: i, azimuth_deg: *ANGLE.start(), ..sun.clone() }.validate().unwrap();
        }
        assert!(SunSettings { elevation_deg: ELEVATION.end() + 0.1, ..sun }.validate().is_err());
        for p in CUBE_SIZES {
            SkySettings { resolution: 1 << p, ..sky.clone() }.validate().unwrap();
        }
        for (size, brightness, ambient) in
            [(SUN_SIZE.start(), SUN_BRIGHTNESS.start(), AMBIENT.start()), (SUN_SIZE.end(), SUN_BRIGHTNESS.end(), AMBIENT.end())]
        {
            SkySettings { sun_size_deg: *size, sun_brightness: *brightness, ambient: *ambient, ..sky.clone() }.validate().unwrap();
        }
        assert!(SkySettings { sun_size_deg: SUN_SIZE.start() * 0.9, ..sky }.validate().is_err());
    }
}

//! The 3D part of a viewer frame: one [`Renderer`] per side of the A/B split, each drawing
//! into its own texture, then shown through the library's [`DebugViewPass`] (which is a
//! plain copy for the final image) into the window's viewport.

use water_ssr::passes::debug_view::{DebugView, DebugViewBindings, DebugViewFrame, DebugViewPass};
use water_ssr::targets::Target;
use water_ssr::{
    FrameInput, GpuContext, PassTimings, Renderer, RendererConfig, RendererError, Scene, SettingsError, SizeError, SkySettings,
    SsrSettings, SunSettings, WaterSettings, OFFSCREEN_FORMAT,
};

/// Everything the panel decides about the 3D image.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneWants<'a> {
    /// Side A's tracing settings.
    pub ssr_a: &'a SsrSettings,
    /// Side B's, when the split screen is on.
    pub ssr_b: Option<&'a SsrSettings>,
    /// Water shared by both sides.
    pub water: &'a WaterSettings,
    /// Sun shared by both sides.
    pub sun: &'a SunSettings,
    /// Sky shared by both sides.
    pub sky: &'a SkySettings,
    /// What the viewport shows.
    pub view: DebugView,
}

/// One renderer and the texture it draws into.
struct Side {
    renderer: Renderer,
    color: Target,
    bindings: DebugViewBindings,
}

impl Side {
    fn new(
        ctx: &GpuContext,
        pass: &DebugViewPass,
        scene: Scene,
        ssr: SsrSettings,
        size: (u32, u32),
        debug: bool,
        label: &str,
    ) -> Result<Self, RendererError> {
        let config = RendererConfig { size, output_format: OFFSCREEN_FORMAT, debug_outputs: debug };
        let renderer = Renderer::new(ctx, config, scene, ssr)?;
        let color = Target::new(&ctx.device, label, size, OFFSCREEN_FORMAT);
        let bindings = pass.bind(&ctx.device, &color.view, &renderer);
        Ok(Self { renderer, color, bindings })
    }

    fn resize(&mut self, device: &wgpu::Device, pass: &DebugViewPass, size: (u32, u32), label: &str) -> Result<(), SizeError> {
        self.renderer.resize(size)?;
        self.color = Target::new(device, label, size, OFFSCREEN_FORMAT);
        self.bindings = pass.bind(device, &self.color.view, &self.renderer);
        Ok(())
    }

    fn apply(&mut self, ssr: &SsrSettings, wants: &SceneWants<'_>) -> Result<(), SettingsError> {
        if self.renderer.ssr() != ssr {
            self.renderer.set_ssr(ssr.clone())?;
        }
        let scene = self.renderer.scene();
        if &scene.water != wants.water {
            self.renderer.set_water(wants.water.clone())?;
        }
        let scene = self.renderer.scene();
        if (&scene.sun, &scene.sky) != (wants.sun, wants.sky) {
            self.renderer.set_lighting(wants.sun.clone(), wants.sky.clone())?;
        }
        Ok(())
    }
}

/// Renderers for side A and (in split mode) side B, and the pass that shows them.
pub struct SceneView {
    a: Side,
    b: Option<Side>,
    pass: DebugViewPass,
    size: (u32, u32),
    debug_outputs: bool,
}

const LABEL_A: &str = "SceneView::color_a";
const LABEL_B: &str = "SceneView::color_b";

impl SceneView {
    /// Side A for `scene` at `size`; the viewport is drawn into `frame_format` views.
    pub fn new(
        ctx: &GpuContext,
        frame_format: wgpu::TextureFormat,
        scene: Scene,
        ssr: SsrSettings,
        size: (u32, u32),
    ) -> Result<Self, RendererError> {
        let pass = DebugViewPass::new(&ctx.device, frame_format);
        let a = Side::new(ctx, &pass, scene, ssr, size, false, LABEL_A)?;
        Ok(Self { a, b: None, pass, size, debug_outputs: false })
    }

    /// Side A's renderer.
    #[cfg(test)]
    pub fn renderer_a(&self) -> &Renderer {
        &self.a.renderer
    }

    /// Side B's renderer, in split mode.
    #[cfg(test)]
    pub fn renderer_b(&self) -> Option<&Renderer> {
        self.b.as_ref().map(|b| &b.renderer)
    }

    /// The scene drawn, with the panel's edits.
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    pub fn scene(&self) -> &Scene {
        self.a.renderer.scene()
    }

    /// Render size in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Brings the renderers to what `wants` says: settings, split on or off, and debug
    /// outputs when the view needs them (which rebuilds the renderers).
    pub fn sync(&mut self, ctx: &GpuContext, wants: &SceneWants<'_>) -> Result<(), RendererError> {
        let debug = wants.view.needs_debug_outputs();
        if debug != self.debug_outputs {
            let scene = self.a.renderer.scene().clone();
            self.a = Side::new(ctx, &self.pass, scene, wants.ssr_a.clone(), self.size, debug, LABEL_A)?;
            self.b = None;
            self.debug_outputs = debug;
        }
        self.a.apply(wants.ssr_a, wants)?;
        match (wants.ssr_b, &mut self.b) {
            (None, b) => *b = None,
            (Some(ssr), Some(b)) => b.apply(ssr, wants)?,
            (Some(ssr), b @ None) => {
                let scene = self.a.renderer.scene().clone();
                *b = Some(Side::new(ctx, &self.pass, scene, ssr.clone(), self.size, debug, LABEL_B)?);
            }
        }
        Ok(())
    }

    /// Recreates the size-dependent textures; zero sizes are refused and change nothing.
    pub fn resize(&mut self, device: &wgpu::Device, size: (u32, u32)) -> Result<(), SizeError> {
        if size == self.size {
            return Ok(());
        }
        water_ssr::targets::check_size(device, size)?;
        self.a.resize(device, &self.pass, size, LABEL_A)?;
        if let Some(b) = &mut self.b {
            b.resize(device, &self.pass, size, LABEL_B)?;
        }
        self.size = size;
        Ok(())
    }

    /// Records both sides' frames and uploads what the viewport will show.
    pub fn render(
        &mut self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        frame: &FrameInput,
        view: DebugView,
        pyramid_level: u32,
    ) {
        for side in std::iter::once(&mut self.a).chain(self.b.as_mut()) {
            side.renderer.render(encoder, &side.color.view, frame);
            let ssr = side.renderer.ssr().clone();
            self.pass.prepare(
                queue,
                &side.bindings,
                &DebugViewFrame {
                    view,
                    camera: &frame.camera,
                    size: self.size,
                    ssr: &ssr,
                    pyramid_level,
                    probe_region: side.renderer.probe_region(),
                },
            );
        }
    }

    /// Draws into `pass` over `viewport` (x, y, width, height in pixels of the target): side A
    /// left of `divider` (a pixel column inside the viewport), side B right of it.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, viewport: [u32; 4], divider: Option<u32>) {
        let [x, y, w, h] = viewport;
        if w == 0 || h == 0 {
            return;
        }
        pass.set_viewport(x as f32, y as f32, w as f32, h as f32, 0.0, 1.0);
        let split = match (&self.b, divider) {
            (Some(b), Some(d)) => Some((b, d.clamp(x, x + w))),
            _ => None,
        };
        let a_width = split.map_or(w, |(_, d)| d - x);
        if a_width > 0 {
            pass.set_scissor_rect(x, y, a_width, h);
            self.pass.draw(pass, &self.a.bindings);
        }
        if let Some((b, d)) = split {
            if x + w > d {
                pass.set_scissor_rect(d, y, x + w - d, h);
                self.pass.draw(pass, &b.bindings);
            }
        }
    }

    /// Ends the frame on each side's timings; call after submitting the frame's encoder.
    pub fn end_frame(&mut self) {
        self.a.renderer.end_frame();
        if let Some(b) = &mut self.b {
            b.renderer.end_frame();
        }
    }

    /// GPU times of each side's newest finished frame, without waiting for the GPU (a frame
    /// or more late; `None` until one has finished).
    pub fn poll_timings(&mut self) -> (Option<PassTimings>, Option<PassTimings>) {
        (self.a.renderer.poll_timings(), self.b.as_mut().and_then(|b| b.renderer.poll_timings()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use water_ssr::uniforms::{ssr_flags, LightUniform, SsrUniform, WaterUniform};

    use water_ssr_test_support::{assert_clean, context};

    #[test]
    fn sync_applies_settings_split_and_debug_outputs_and_refuses_zero_sizes() {
        let ctx = context();
        let scene = Scene::default();
        let mut view = SceneView::new(&ctx, OFFSCREEN_FORMAT, scene.clone(), SsrSettings::default(), (32, 24)).unwrap();
        let ssr_a = SsrSettings { max_steps: 40, ..Default::default() };
        let ssr_b = SsrSettings { refine: false, ..ssr_a.clone() };
        let mut water = scene.water.clone();
        water.waves.pop();
        let sun = SunSettings { elevation_deg: 60.0, ..scene.sun.clone() };
        let wants = SceneWants { ssr_a: &ssr_a, ssr_b: Some(&ssr_b), water: &water, sun: &sun, sky: &scene.sky, view: DebugView::HitMask };
        view.sync(&ctx, &wants).unwrap();
        let (a, b) = (view.renderer_a(), view.renderer_b().unwrap());
        assert_eq!((a.ssr(), b.ssr()), (&ssr_a, &ssr_b));
        for r in [a, b] {
            assert_eq!((&r.scene().water, &r.scene().sun), (&water, &sun));
            assert!(r.targets().debug.is_some(), "the hit mask needs the debug outputs");
        }
        view.sync(&ctx, &SceneWants { ssr_b: None, view: DebugView::Final, ..wants.clone() }).unwrap();
        assert!(view.renderer_b().is_none() && view.renderer_a().targets().debug.is_none());
        assert_eq!(view.renderer_a().scene().water, water, "rebuilding for the view keeps the edited scene");
        assert!(view.resize(&ctx.device, (0, 24)).is_err());
        assert_eq!((view.size(), view.renderer_a().size()), ((32, 24), (32, 24)));
        assert_clean(&ctx);
    }

    /// The panel's state, edited as its widgets edit it, reaches the GPU uniforms.
    #[test]
    fn panel_edits_reach_the_uniforms() {
        let ctx = context();
        let mut panel = crate::panel::tests::edited_through_the_ui();
        let mut view = SceneView::new(&ctx, OFFSCREEN_FORMAT, Scene::default(), SsrSettings::default(), (32, 24)).unwrap();
        panel.split = true;
        view.sync(&ctx, &panel.wants()).unwrap();
        let ssr = SsrUniform::from(view.renderer_a().ssr());
        assert_eq!(
            (ssr.flags & (ssr_flags::ENABLED | ssr_flags::REFINE), ssr.refine_steps),
            (ssr_flags::ENABLED, 0),
            "binary search was unticked in the panel"
        );
        let b = view.renderer_b().unwrap().ssr();
        assert_eq!((b.method, b.validation), (water_ssr::TraceMethod::Linear, water_ssr::HitValidation::off()), "B starts as the seed");
        let validation = ssr_flags::REJECT_OFFSCREEN | ssr_flags::REJECT_BACKGROUND | ssr_flags::REJECT_BACKFACES | ssr_flags::CONFIDENCE;
        assert_eq!(SsrUniform::from(b).flags & validation, 0, "the seed's uniform has no validation step");
        let water = WaterUniform::new(&view.renderer_a().scene().water, 0.0);
        assert_eq!(water.wave_count as usize, panel.water.waves.len());
        assert_eq!(water.wave_count, 5, "a wave was added in the panel");
        assert_eq!(water.reflectivity, panel.water.reflectivity);
        let light = LightUniform::new(&view.renderer_a().scene().sun, &view.renderer_a().scene().sky);
        let expected = LightUniform::new(&panel.sun, &panel.sky);
        assert_eq!(light.sun_dir, expected.sun_dir);
        assert_clean(&ctx);
        panel.ssr.max_steps = 4097;
        assert!(view.sync(&ctx, &panel.wants()).is_err(), "out-of-range values are refused, not drawn");
        assert_eq!(view.renderer_a().ssr().max_steps, SsrSettings::default().max_steps);
    }
}

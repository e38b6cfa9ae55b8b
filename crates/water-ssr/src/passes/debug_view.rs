//! Debug views: the renderer's intermediate data drawn as an image (reflection layer, hit
//! mask, coverage, fetch heat map, hit distance, depth, normals), for viewers and tests.
//!
//! The pass reads a [`Renderer`]'s final colour and its targets; views that need the water pass's trace data need a renderer made with
//! `debug_outputs` ([`DebugView::needs_debug_outputs`]) and show the dimmed scene otherwise.
//! It draws one triangle covering the current viewport of a caller's render pass, so a
//! viewer can place it anywhere and split the screen with scissor rectangles.

use bytemuck::{Pod, Zeroable};

use super::{linear_sampler, sampler_entry, texture_entry, uniform_buffer, uniform_entry};
use crate::camera::Camera;
use crate::renderer::Renderer;
use crate::settings::SsrSettings;
use crate::targets::DEBUG_FORMAT;

/// What the debug pass shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum DebugView {
    /// The final image, unchanged.
    #[default]
    Final,
    /// The SSR colour alone on visible water (premultiplied by coverage; misses are black).
    Reflection,
    /// Visible water where the ray hit something (green) or missed (red).
    HitMask,
    /// Coverage of the reflected colour, 0 (sky) to 1 (fully the hit surface), as grey.
    Coverage,
    /// Depth fetches per water pixel, from none (dark blue) to the march's maximum (red).
    FetchHeat,
    /// Distance along the reflected ray to the hit, up to the march's reach; misses black.
    HitDistance,
    /// Distance from the eye on a log scale, 1 m white to the far plane black; sky black.
    Depth,
    /// World-space normals of what the image shows (`n * 0.5 + 0.5`; up is green): the
    /// water's analytic wave normal and the scene's camera-facing normal, from their
    /// targets; sky black.
    Normals,
    /// One level of the scene depth's min pyramid (the Hi-Z input), log scale like
    /// [`DebugView::Depth`]; [`DebugViewFrame::pyramid_level`] picks the level.
    Pyramid,
}

impl DebugView {
    /// Every view, in menu order.
    pub const ALL: [DebugView; 9] = [
        DebugView::Final,
        DebugView::Reflection,
        DebugView::HitMask,
        DebugView::Coverage,
        DebugView::FetchHeat,
        DebugView::HitDistance,
        DebugView::Depth,
        DebugView::Normals,
        DebugView::Pyramid,
    ];

    /// Short name for menus and command lines, e.g. `hit-mask`.
    pub fn name(self) -> &'static str {
        match self {
            DebugView::Final => "final",
            DebugView::Reflection => "reflection",
            DebugView::HitMask => "hit-mask",
            DebugView::Coverage => "coverage",
            DebugView::FetchHeat => "fetch-heat",
            DebugView::HitDistance => "hit-distance",
            DebugView::Depth => "depth",
            DebugView::Normals => "normals",
            DebugView::Pyramid => "pyramid",
        }
    }

    /// One line saying how to read the view.
    pub fn description(self) -> &'static str {
        match self {
            DebugView::Final => "the final image",
            DebugView::Reflection => "SSR colour only, premultiplied by coverage; misses black",
            DebugView::HitMask => "water whose reflected ray hit the scene (green) or missed (red)",
            DebugView::Coverage => "coverage (confidence) of the reflected colour, black 0 to white 1",
            DebugView::FetchHeat => "depth fetches per pixel, blue none to red the maximum steps",
            DebugView::HitDistance => "distance to the hit along the ray, blue near to red at the march's reach",
            DebugView::Depth => "distance from the eye, log scale, white at 1 m to black at the far plane",
            DebugView::Normals => "world-space normals of the water and the scene, from their targets (up = green)",
            DebugView::Pyramid => "depth pyramid level (min depth per cell), log scale like the depth view",
        }
    }

    /// The view called `name` (see [`Self::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|v| v.name() == name)
    }

    /// Whether the view reads the water pass's reflection layer and trace data.
    pub fn needs_debug_outputs(self) -> bool {
        !matches!(self, DebugView::Final | DebugView::Depth | DebugView::Normals | DebugView::Pyramid)
    }

    fn code(self) -> u32 {
        Self::ALL.iter().position(|v| *v == self).unwrap_or(0) as u32
    }

    /// `const VIEW_<NAME>: u32` for every view, the codes `debug_view.wgsl` switches on.
    pub fn wgsl_constants() -> String {
        Self::ALL.iter().map(|v| format!("const VIEW_{}: u32 = {}u;\n", v.name().replace('-', "_").to_uppercase(), v.code())).collect()
    }
}

/// `struct DebugParams` in `debug_view.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct DebugViewUniform {
    /// Clip to view.
    pub inv_proj: [[f32; 4]; 4],
    /// View to world.
    pub inv_view: [[f32; 4]; 4],
    /// Index of the view in [`DebugView::ALL`].
    pub mode: u32,
    /// Fetch count at the top of the heat scale.
    pub max_fetches: f32,
    /// Hit distance at the top of its scale, metres.
    pub max_distance: f32,
    /// Near plane, metres.
    pub near: f32,
    /// Far plane, metres.
    pub far: f32,
    /// Pyramid level shown by [`DebugView::Pyramid`], clamped to the pyramid's levels.
    pub pyramid_level: u32,
    /// Padding to 16 bytes.
    pub _pad: [f32; 2],
}

impl DebugViewUniform {
    /// Parameters of `frame`.
    pub fn new(frame: &DebugViewFrame<'_>) -> Self {
        let (w, h) = (frame.size.0.max(1) as f32, frame.size.1.max(1) as f32);
        let ssr = frame.ssr;
        let refine = if ssr.refine { ssr.refine_steps } else { 0 };
        Self {
            inv_proj: frame.camera.projection(w / h).inverse().to_cols_array_2d(),
            inv_view: frame.camera.view().inverse().to_cols_array_2d(),
            mode: frame.view.code(),
            max_fetches: (ssr.max_steps + refine) as f32,
            max_distance: ssr.max_steps as f32 * ssr.step_size,
            near: frame.camera.near,
            far: frame.camera.far,
            pyramid_level: frame.pyramid_level,
            _pad: [0.0; 2],
        }
    }
}

/// What one debug draw shows and how its data is scaled.
#[derive(Debug, Clone, Copy)]
pub struct DebugViewFrame<'a> {
    /// The view.
    pub view: DebugView,
    /// The camera the renderer drew with.
    pub camera: &'a Camera,
    /// The renderer's size in pixels (for the projection's aspect ratio).
    pub size: (u32, u32),
    /// The SSR settings the renderer traced with. The heat maps are scaled by the linear
    /// march's budget (`max_steps` + refinement, and its reach in metres) whatever the method,
    /// so that methods compare on one scale.
    pub ssr: &'a SsrSettings,
    /// Level shown by [`DebugView::Pyramid`] (0 = full size).
    pub pyramid_level: u32,
}

/// One renderer's inputs and parameters; make it again when the renderer's targets change.
pub struct DebugViewBindings {
    uniform: wgpu::Buffer,
    group: wgpu::BindGroup,
}

/// Draws a [`DebugView`] of a renderer's output into a caller's render pass.
pub struct DebugViewPass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    sampler: wgpu::Sampler,
    blank: wgpu::TextureView,
}

impl DebugViewPass {
    /// The pipeline for render passes whose colour attachment has `output_format`.
    pub fn new(device: &wgpu::Device, output_format: wgpu::TextureFormat) -> Self {
        let float = wgpu::TextureSampleType::Float { filterable: true };
        let unfilterable = wgpu::TextureSampleType::Float { filterable: false };
        let d2 = wgpu::TextureViewDimension::D2;
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("DebugViewPass::bind_group_layout"),
            entries: &[
                uniform_entry(0, wgpu::ShaderStages::FRAGMENT),
                texture_entry(1, float, d2),
                texture_entry(2, float, d2),
                texture_entry(3, float, d2),
                texture_entry(4, wgpu::TextureSampleType::Depth, d2),
                sampler_entry(5),
                texture_entry(6, wgpu::TextureSampleType::Depth, d2),
                texture_entry(7, unfilterable, d2),
                texture_entry(8, unfilterable, d2),
                texture_entry(9, unfilterable, d2),
                wgpu::BindGroupLayoutEntry {
                    binding: 10,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Storage { read_only: true },
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                uniform_entry(11, wgpu::ShaderStages::FRAGMENT),
            ],
        });
        let pipeline = pipeline(device, &layout, output_format);
        // Zero: "no water here" where the debug targets are absent.
        let blank = super::texel_view(device, "DebugViewPass::blank", DEBUG_FORMAT, wgpu::TextureUsages::empty());
        Self { layout, pipeline, sampler: linear_sampler(device, "DebugViewPass::sampler"), blank }
    }

    /// Binds `final_color` (the view the renderer drew into, any filterable float format)
    /// and `renderer`'s targets.
    pub fn bind(&self, device: &wgpu::Device, final_color: &wgpu::TextureView, renderer: &Renderer) -> DebugViewBindings {
        let (targets, water) = (renderer.targets(), renderer.water_targets());
        let uniform = uniform_buffer::<DebugViewUniform>(device, "DebugViewPass::params");
        let (reflection, aux) = match &targets.debug {
            Some(d) => (&d.reflection.view, &d.aux.view),
            None => (&self.blank, &self.blank),
        };
        let view = wgpu::BindingResource::TextureView;
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("DebugViewPass::bind_group"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: uniform.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: view(final_color) },
                wgpu::BindGroupEntry { binding: 2, resource: view(reflection) },
                wgpu::BindGroupEntry { binding: 3, resource: view(aux) },
                wgpu::BindGroupEntry { binding: 4, resource: view(&targets.output_depth.view) },
                wgpu::BindGroupEntry { binding: 5, resource: wgpu::BindingResource::Sampler(&self.sampler) },
                wgpu::BindGroupEntry { binding: 6, resource: view(&targets.scene_depth.view) },
                wgpu::BindGroupEntry { binding: 7, resource: view(&targets.scene_normal.view) },
                wgpu::BindGroupEntry { binding: 8, resource: view(&water.surface_position.view) },
                wgpu::BindGroupEntry { binding: 9, resource: view(&water.surface_normal.view) },
                wgpu::BindGroupEntry { binding: 10, resource: water.ssr.pyramid.buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 11, resource: water.ssr.pyramid.layout_buffer.as_entire_binding() },
            ],
        });
        DebugViewBindings { uniform, group }
    }

    /// Uploads what `bindings` will show. Each bindings has its own parameters, so several
    /// renderers can be shown in one frame.
    pub fn prepare(&self, queue: &wgpu::Queue, bindings: &DebugViewBindings, frame: &DebugViewFrame<'_>) {
        queue.write_buffer(&bindings.uniform, 0, bytemuck::bytes_of(&DebugViewUniform::new(frame)));
    }

    /// Draws over the whole current viewport of `pass` (clipped by its scissor rectangle).
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, bindings: &DebugViewBindings) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &bindings.group, &[]);
        pass.draw(0..3, 0..1);
    }

    /// Fills all of `output` with the view: a render pass of its own.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, bindings: &DebugViewBindings, output: &wgpu::TextureView) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("DebugViewPass::pass"),
            color_attachments: &[super::color_attachment(output, Some(wgpu::Color::BLACK))],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        self.draw(&mut pass, bindings);
    }
}

fn pipeline(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, format: wgpu::TextureFormat) -> wgpu::RenderPipeline {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("DebugViewPass::shader"),
        source: wgpu::ShaderSource::Wgsl(crate::shaders::debug_view_module().into()),
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("DebugViewPass::pipeline_layout"),
        bind_group_layouts: &[Some(layout)],
        immediate_size: 0,
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("DebugViewPass::pipeline"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState { module: &module, entry_point: Some("vs_main"), compilation_options: Default::default(), buffers: &[] },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(format.into())],
        }),
        multiview_mask: None,
        cache: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::readback::{read_rgba8, Image};
    use crate::targets::Target;
    use crate::{FrameInput, GpuContext, Renderer, RendererConfig, Scene, OFFSCREEN_FORMAT};

    const SIZE: (u32, u32) = (96, 64);

    fn context() -> GpuContext {
        GpuContext::new_headless().expect("no GPU adapter: install mesa-vulkan-drivers (lavapipe) and set WGPU_BACKEND=vulkan")
    }

    /// A frame with debug outputs, and every view of it: in sRGB (as a window shows it) and in
    /// linear 8-bit (for decoding the values).
    struct Views {
        color: Image<u8>,
        reflection: Image<f32>,
        aux: Image<f32>,
        srgb: Vec<Image<u8>>,
        linear: Vec<Image<u8>>,
    }

    fn render_views(ctx: &GpuContext, scene: Scene, ssr: SsrSettings) -> Views {
        let camera = Camera::default();
        let config = RendererConfig { size: SIZE, output_format: OFFSCREEN_FORMAT, debug_outputs: true };
        let mut renderer = Renderer::new(ctx, config, scene, ssr.clone()).unwrap();
        let output = Target::new(&ctx.device, "DebugViewTest::output", SIZE, OFFSCREEN_FORMAT);
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        renderer.render(&mut encoder, &output.view, &FrameInput { camera, time: 0.0 });
        ctx.queue.submit([encoder.finish()]);
        let color = read_rgba8(&ctx.device, &ctx.queue, &output.texture).unwrap();
        let (reflection, aux) = crate::offscreen::read_debug(ctx, &renderer).unwrap().unwrap();
        let draw_all = |format| {
            let pass = DebugViewPass::new(&ctx.device, format);
            let bindings = pass.bind(&ctx.device, &output.view, &renderer);
            DebugView::ALL
                .iter()
                .map(|&view| {
                    let target = Target::new(&ctx.device, "DebugViewTest::view", SIZE, format);
                    pass.prepare(&ctx.queue, &bindings, &DebugViewFrame { view, camera: &camera, size: SIZE, ssr: &ssr, pyramid_level: 2 });
                    let mut encoder = ctx.device.create_command_encoder(&Default::default());
                    pass.record(&mut encoder, &bindings, &target.view);
                    ctx.queue.submit([encoder.finish()]);
                    read_rgba8(&ctx.device, &ctx.queue, &target.texture).unwrap()
                })
                .collect::<Vec<_>>()
        };
        let srgb = draw_all(OFFSCREEN_FORMAT);
        let linear = draw_all(wgpu::TextureFormat::Rgba8Unorm);
        assert_eq!(ctx.error_count(), 0, "wgpu validation errors");
        Views { color, reflection, aux, srgb, linear }
    }

    fn view_index(view: DebugView) -> usize {
        DebugView::ALL.iter().position(|v| *v == view).unwrap()
    }

    fn pixels(size: (u32, u32)) -> impl Iterator<Item = (u32, u32)> {
        (0..size.1).flat_map(move |y| (0..size.0).map(move |x| (x, y)))
    }

    fn near(a: [u8; 4], rgb: [f32; 3]) -> bool {
        (0..3).all(|i| (f32::from(a[i]) - rgb[i] * 255.0).abs() <= 1.5)
    }

    #[test]
    fn names_round_trip_and_uniform_matches_wgsl() {
        for v in DebugView::ALL {
            assert_eq!(DebugView::from_name(v.name()), Some(v));
            assert!(!v.description().is_empty());
        }
        assert_eq!(DebugView::from_name("nope"), None);
        assert_eq!(std::mem::size_of::<DebugViewUniform>(), 2 * 64 + 32);
        let ssr = SsrSettings { max_steps: 50, step_size: 0.2, refine_steps: 6, ..Default::default() };
        let u = DebugViewUniform::new(&DebugViewFrame {
            view: DebugView::FetchHeat,
            camera: &Camera::default(),
            size: SIZE,
            ssr: &ssr,
            pyramid_level: 0,
        });
        assert_eq!((u.mode, u.max_fetches, u.max_distance), (4, 56.0, 10.0));
        let no_refine = SsrSettings { refine: false, ..ssr };
        let u = DebugViewUniform::new(&DebugViewFrame {
            view: DebugView::Final,
            camera: &Camera::default(),
            size: SIZE,
            ssr: &no_refine,
            pyramid_level: 0,
        });
        assert_eq!((u.mode, u.max_fetches), (0, 50.0));
    }

    #[test]
    fn final_view_is_the_renderer_output_and_the_others_differ() {
        let ctx = context();
        let v = render_views(&ctx, Scene::default(), SsrSettings::default());
        assert_eq!(v.srgb[0], v.color, "the final view must reproduce the image exactly");
        for (view, image) in DebugView::ALL.iter().zip(&v.srgb).skip(1) {
            assert_ne!(image, &v.color, "{view:?} shows the final image");
        }
    }

    #[test]
    fn hit_mask_and_coverage_follow_the_trace_data() {
        let ctx = context();
        let v = render_views(&ctx, Scene::default(), SsrSettings::default());
        let (mask, coverage) = (&v.linear[view_index(DebugView::HitMask)], &v.linear[view_index(DebugView::Coverage)]);
        let (mut hits, mut misses) = (0, 0);
        for (x, y) in pixels(SIZE) {
            let (m, c) = (mask.pixel(x, y), coverage.pixel(x, y));
            if v.aux.pixel(x, y)[0] < 0.5 {
                assert!(m[0] == m[1] && m[1] == m[2], "non-water pixel ({x},{y}) must be grey context, got {m:?}");
                continue;
            }
            let a = v.reflection.pixel(x, y)[3];
            if a > 0.0 {
                hits += 1;
                assert!(near(m, [0.1, 0.8, 0.1]), "hit at ({x},{y}) must be green, got {m:?}");
            } else {
                misses += 1;
                assert!(near(m, [0.8, 0.08, 0.05]), "miss at ({x},{y}) must be red, got {m:?}");
            }
            assert!(near(c, [a; 3]), "coverage at ({x},{y}) must be {a}, got {c:?}");
        }
        assert!(hits > 20 && misses > 20, "the default view reflects the boat on some water: {hits} hits, {misses} misses");
    }

    #[test]
    fn fetch_heat_is_the_bottom_of_the_scale_without_tracing() {
        let ctx = context();
        let off = render_views(&ctx, Scene::default(), SsrSettings { enabled: false, ..Default::default() });
        let on = render_views(&ctx, Scene::default(), SsrSettings::default());
        let heat = view_index(DebugView::FetchHeat);
        let water: Vec<(u32, u32)> = pixels(SIZE).filter(|&(x, y)| off.aux.pixel(x, y)[0] >= 0.5).collect();
        assert!(!water.is_empty());
        for &(x, y) in &water {
            assert!(near(off.linear[heat].pixel(x, y), [0.02, 0.02, 0.25]), "({x},{y}) traced nothing");
        }
        let warm = water.iter().filter(|&&(x, y)| !near(on.linear[heat].pixel(x, y), [0.02, 0.02, 0.25])).count();
        assert!(warm * 2 > water.len(), "tracing must show fetches on most water: {warm} of {}", water.len());
    }

    #[test]
    fn depth_view_is_black_for_the_sky_and_brighter_when_nearer() {
        let ctx = context();
        let v = render_views(&ctx, Scene::default(), SsrSettings::default());
        let depth = &v.linear[view_index(DebugView::Depth)];
        let (cx, w, h) = (SIZE.0 / 2, SIZE.0, SIZE.1);
        assert_eq!(depth.pixel(cx, 0)[..3], [0, 0, 0], "the top row is sky");
        // Columns at the image edges see open water from the bottom up to the horizon.
        for x in [2, w - 3] {
            let bottom = depth.pixel(x, h - 1)[0];
            let water_rows: Vec<u32> = (0..h).filter(|&y| v.aux.pixel(x, y)[0] >= 0.5).collect();
            let far = depth.pixel(x, *water_rows.first().unwrap())[0];
            assert!(bottom > far && far > 0, "column {x}: near water {bottom} must be brighter than far water {far}");
        }
    }

    #[test]
    fn normals_of_flat_water_point_up() {
        let ctx = context();
        let mut scene = Scene::default();
        scene.water = scene.water.flat();
        let v = render_views(&ctx, scene, SsrSettings::default());
        let normals = &v.linear[view_index(DebugView::Normals)];
        let water = |x: u32, y: u32| v.aux.pixel(x, y)[0] >= 0.5;
        let decode = |p: [u8; 4]| glam::Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) / 127.5 - 1.0;
        let (mut inner, mut up) = (0, 0);
        for (x, y) in pixels(SIZE) {
            let interior = x > 0 && y > 0 && x + 1 < SIZE.0 && y + 1 < SIZE.1;
            if interior && water(x, y) && water(x - 1, y) && water(x + 1, y) && water(x, y - 1) && water(x, y + 1) {
                inner += 1;
                up += usize::from(decode(normals.pixel(x, y)).y > 0.97);
            }
        }
        assert!(inner > 500 && up * 100 >= inner * 99, "{up} of {inner} flat water pixels point up");
        // The hull's sides face sideways: the view is not "up" everywhere.
        let sideways = pixels(SIZE).filter(|&(x, y)| !water(x, y) && normals.pixel(x, y)[..3] != [0, 0, 0]);
        assert!(sideways.filter(|&(x, y)| decode(normals.pixel(x, y)).y.abs() < 0.5).count() > 10, "no sideways boat normals");
    }
}

//! The water's colour: a full-screen pass over the water pixels combining Blinn-Phong, the
//! traced reflection and the sky (`docs/method.md`, "Shading").

use super::ProbeViews;
use crate::passes::{
    color_attachment, depth_attachment, fullscreen_pipeline_with, linear_sampler, opaque, read_only_depth_attachment, sampler_entry,
    span_two_passes, texture_entry, uniform_buffer, uniform_entry, untouched, Coverage, DepthReads, WaterRows,
};
use crate::targets::DEBUG_FORMAT;
use crate::uniforms::{CameraUniform, LightUniform, ProbeUniform, WaterUniform};

/// The textures shading reads, all of the output's size except the sky cube.
pub struct ShadeInputs<'a> {
    /// Water world position, w = 1 on water.
    pub surface_position: &'a wgpu::TextureView,
    /// Water world normal.
    pub surface_normal: &'a wgpu::TextureView,
    /// The trace's hit texture.
    pub ssr_hit: &'a wgpu::TextureView,
    /// The trace's fetch counts.
    pub ssr_fetches: &'a wgpu::TextureView,
    /// The scene colour the hits read.
    pub scene_color: &'a wgpu::TextureView,
    /// The scene depth (for the visible-water debug mask).
    pub scene_depth: &'a wgpu::TextureView,
    /// Environment cube for what SSR cannot see.
    pub environment: &'a wgpu::TextureView,
    /// The planar probe's colour, depth and faces' depth, or stand-ins for none.
    pub probe: ProbeViews<'a>,
    /// The scene's normals turned toward the camera (float, xyz), or a zero texel.
    pub scene_normal: &'a wgpu::TextureView,
    /// [`WANTED_FORMAT`], of the output's size: where the fallback's first pass wanted the
    /// probe lookup ([`ShadeTargets::wanted`]), read by its second pass.
    pub wanted: &'a wgpu::TextureView,
}

/// Format of the fallback's "lookup wanted" target (r = 1 where wanted).
pub const WANTED_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R8Unorm;

/// The shading's bind groups over one set of [`ShadeInputs`]: group 1, and the wanted
/// target for the fallback's marking (group 2).
pub struct ShadeGroups {
    input: wgpu::BindGroup,
    wanted: wgpu::BindGroup,
}

/// A shading pass's colour attachments, in the order of its pipelines' targets.
struct ShadeColors<'a> {
    /// The output (loaded).
    color: &'a wgpu::TextureView,
    /// The reflection layer and trace data, if written.
    debug: Option<(&'a wgpu::TextureView, &'a wgpu::TextureView)>,
    /// The debug targets' clear colour; `None` loads them.
    clear: Option<wgpu::Color>,
    /// The fallback's wanted target, last, cleared, if written.
    wanted: Option<&'a wgpu::TextureView>,
}

/// The shading's attachments besides the output and the debug outputs.
pub struct ShadeTargets<'a> {
    /// The water surface pass's depth (`Depth32Float`, read only): without the fallback,
    /// shading runs where it holds water.
    pub water: &'a wgpu::TextureView,
    /// A `Depth32Float` target of the output's size, cleared and written: with the fallback,
    /// the water pixels that need the probe lookup.
    pub mask: &'a wgpu::TextureView,
    /// [`WANTED_FORMAT`], of the output's size, cleared and written with the fallback on:
    /// where the first pass wants the lookup (bound for reading in [`ShadeInputs::wanted`]).
    pub wanted: &'a wgpu::TextureView,
    /// The trace's mask (`Depth32Float`, read only), where it holds every pixel whose hit
    /// texel the trace may have written (marked with the near plane, the rest far): the
    /// marked pixels are shaded with the hit and the others without reading it (with the
    /// fallback, in its first pass). `None`: every water pixel reads it.
    pub hits: Option<&'a wgpu::TextureView>,
}

/// The name of the override constant in `water_shade.wgsl` that turns the reading of the
/// trace's hit off.
const SHADE_HITS_OVERRIDE: &str = "SHADE_HITS";

/// The group and binding of the nearest sampler that reads the scene's and the probe's depth
/// where depth is read as float ([`crate::shaders::depth_reads`]).
pub const DEPTH_SAMPLER: (u32, u32) = (1, 11);

/// Shades the water pixels over a colour target.
pub struct WaterShadePass {
    depth: DepthReads,
    camera: wgpu::Buffer,
    light: wgpu::Buffer,
    water: wgpu::Buffer,
    probe: wgpu::Buffer,
    uniform_group: wgpu::BindGroup,
    input_layout: wgpu::BindGroupLayout,
    wanted_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    /// The shading without the planar fallback's lookup.
    without_probe: FirstPassPipelines,
    /// With the fallback on: the first pass writing where the lookup is needed, and the
    /// second pass marking those pixels and shading them with it.
    with_probe: ProbePipelines,
    /// Whether this frame's probe uniform turns the fallback on.
    probe_on: bool,
    /// The rows that can show water this frame ([`Self::prepare`]).
    rows: WaterRows,
}

/// One fragment entry's pipelines: into the output, and with the debug outputs.
struct ShadePipelines {
    main: wgpu::RenderPipeline,
    debug: wgpu::RenderPipeline,
}

impl ShadePipelines {
    fn get(&self, debug: bool) -> &wgpu::RenderPipeline {
        if debug {
            &self.debug
        } else {
            &self.main
        }
    }
}

/// The first shading pass's pipelines, one set or the other by whether the trace gives a
/// mask ([`ShadeTargets::hits`]).
struct FirstPassPipelines {
    /// Wherever the surface pass drew water (no mask: the trace at half resolution).
    whole: ShadePipelines,
    /// Split by the trace's mask.
    split: SplitPipelines,
}

/// The shading with the fallback on: the first pass's shading without the lookup, which also
/// writes where the lookup is wanted ([`ShadeTargets::wanted`]), over the water or split by
/// the trace's mask; then the fallback's pass, which marks the shading mask
/// ([`ShadeTargets::mask`]) from it and shades the marked pixels again with the lookup
/// (`fs_main_wanting` and `fs_mark_wanted` in `water_shade.wgsl`).
struct ProbePipelines {
    /// The shading without the lookup, writing where it is wanted.
    wanting: FirstPassPipelines,
    /// Marks the mask from the wanted target; writes no colour.
    mark: ShadePipelines,
    /// The shading with the lookup, on the marked pixels: it replaces the first pass's colour
    /// there.
    marked: ShadePipelines,
}

/// The shading without the fallback, split by the trace's mask: where no hit can have been
/// written it reads neither the hit nor what a hit needs (the scene's colour, depth and
/// normal at the hit), which on llvmpipe every pixel of the pass pays for whether it hit or
/// not. About four water pixels in five at the default view are unmarked.
struct SplitPipelines {
    /// The pixels the mask leaves unmarked, shaded as misses (`SHADE_HITS` false).
    unmarked: ShadePipelines,
    /// The marked pixels, shaded with the hit.
    marked: ShadePipelines,
}

impl WaterShadePass {
    /// Pipelines writing `output_format` (and, for debugging, the reflection layer and
    /// trace data).
    pub fn new(device: &wgpu::Device, output_format: wgpu::TextureFormat) -> Self {
        let fragment = wgpu::ShaderStages::FRAGMENT;
        let uniform_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("WaterShadePass::uniform_layout"),
            entries: &[uniform_entry(0, fragment), uniform_entry(1, fragment), uniform_entry(2, fragment), uniform_entry(3, fragment)],
        });
        let camera = uniform_buffer::<CameraUniform>(device, "WaterShadePass::camera");
        let light = uniform_buffer::<LightUniform>(device, "WaterShadePass::light");
        let water = uniform_buffer::<WaterUniform>(device, "WaterShadePass::water");
        let probe = uniform_buffer::<ProbeUniform>(device, "WaterShadePass::probe");
        let uniform_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("WaterShadePass::uniform_group"),
            layout: &uniform_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: camera.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: light.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: water.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: probe.as_entire_binding() },
            ],
        });
        let caps = crate::context::Capabilities::of(device);
        let depth = DepthReads::new(device, "WaterShadePass::depth_sampler", DEPTH_SAMPLER.1, wgpu::ShaderStages::FRAGMENT);
        let unfilterable = wgpu::TextureSampleType::Float { filterable: false };
        let float = wgpu::TextureSampleType::Float { filterable: true };
        let (d2, cube) = (wgpu::TextureViewDimension::D2, wgpu::TextureViewDimension::Cube);
        let mut entries = vec![
            texture_entry(0, unfilterable, d2),
            texture_entry(1, unfilterable, d2),
            texture_entry(2, unfilterable, d2),
            texture_entry(3, unfilterable, d2),
            texture_entry(4, float, d2),
            texture_entry(5, depth.sample_type(), d2),
            texture_entry(6, float, cube),
            sampler_entry(7),
            texture_entry(8, float, d2),
            texture_entry(9, depth.sample_type(), d2),
            texture_entry(10, unfilterable, d2),
            texture_entry(12, unfilterable, d2),
        ];
        entries.extend(depth.layout_entry());
        let input_layout = device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some("WaterShadePass::input_layout"), entries: &entries });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("WaterShadePass::pipeline_layout"),
            bind_group_layouts: &[Some(&uniform_layout), Some(&input_layout)],
            immediate_size: 0,
        });
        let wanted_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("WaterShadePass::wanted_layout"),
            entries: &[texture_entry(0, unfilterable, d2)],
        });
        let mark_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("WaterShadePass::mark_pipeline_layout"),
            bind_group_layouts: &[Some(&uniform_layout), Some(&input_layout), Some(&wanted_layout)],
            immediate_size: 0,
        });
        let module = |probe: bool| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(if probe { "WaterShadePass::shader_probe" } else { "WaterShadePass::shader" }),
                source: wgpu::ShaderSource::Wgsl(crate::shaders::water_shade_module(probe, &caps).into()),
            })
        };
        let (plain, with_lookup) = (module(false), module(true));
        let main_targets = vec![opaque(output_format)];
        let debug_targets = vec![opaque(output_format), opaque(DEBUG_FORMAT), opaque(DEBUG_FORMAT)];
        let with_wanted = |targets: &Vec<Option<wgpu::ColorTargetState>>| {
            let mut targets = targets.clone();
            targets.push(opaque(WANTED_FORMAT));
            targets
        };
        // Every shading entry comes as a pair, into the output and with the debug outputs
        // (`ShadePipelines`), so each pipeline here is built twice.
        type Targets = Vec<Option<wgpu::ColorTargetState>>;
        let pipelines_with = |name: &str,
                              (layout, module): (&wgpu::PipelineLayout, &wgpu::ShaderModule),
                              (main_entry, debug_entry): (&str, &str),
                              (main, debug): (Targets, Targets),
                              coverage,
                              constants: &[(&str, f64)]| {
            let label = |suffix: &str| format!("WaterShadePass::{name}{suffix}");
            let build = |label: &str, entry, targets: &Targets| {
                fullscreen_pipeline_with(device, label, (layout, module), entry, targets, coverage, constants)
            };
            ShadePipelines {
                main: build(&label("_pipeline"), main_entry, &main),
                debug: build(&label("_debug_pipeline"), debug_entry, &debug),
            }
        };
        let pipelines =
            |name: &str, module, entries, targets, coverage| pipelines_with(name, (&layout, module), entries, targets, coverage, &[]);
        let shading = ("fs_main", "fs_debug");
        let wanting = ("fs_main_wanting", "fs_debug_wanting");
        let colour = (main_targets.clone(), debug_targets.clone());
        let colour_wanted = (with_wanted(&main_targets), with_wanted(&debug_targets));
        let no_hits = [(SHADE_HITS_OVERRIDE, 0.0)];
        // Over the trace's mask, so not limited to the water by a depth test: the shader
        // discards what is not water (the marked pixels are all water).
        let split = |name: &str, entries, targets: (Targets, Targets)| SplitPipelines {
            unmarked: pipelines_with(
                &format!("{name}_unmarked"),
                (&layout, &plain),
                entries,
                targets.clone(),
                Coverage::Unmarked,
                &no_hits,
            ),
            marked: pipelines(&format!("{name}_traced"), &plain, entries, targets, Coverage::Depth),
        };
        Self {
            // Shading runs only where the surface pass drew water.
            without_probe: FirstPassPipelines {
                whole: pipelines("plain", &plain, shading, colour.clone(), Coverage::Depth),
                split: split("split", shading, colour.clone()),
            },
            with_probe: ProbePipelines {
                wanting: FirstPassPipelines {
                    whole: pipelines("wanting", &plain, wanting, colour_wanted.clone(), Coverage::Depth),
                    split: split("wanting_split", wanting, colour_wanted),
                },
                mark: pipelines_with(
                    "mark",
                    (&mark_layout, &plain),
                    ("fs_mark_wanted", "fs_mark_wanted"),
                    (untouched(&main_targets), untouched(&debug_targets)),
                    Coverage::Marks,
                    &[],
                ),
                marked: pipelines("marked", &with_lookup, shading, colour, Coverage::Depth),
            },
            probe_on: false,
            rows: WaterRows::default(),
            depth,
            camera,
            light,
            water,
            probe,
            uniform_group,
            input_layout,
            wanted_layout,
            sampler: linear_sampler(device, "WaterShadePass::sampler"),
        }
    }

    /// The bind group over `inputs`.
    pub fn bind(&self, device: &wgpu::Device, inputs: &ShadeInputs<'_>) -> ShadeGroups {
        let view = wgpu::BindingResource::TextureView;
        let mut entries = vec![
            wgpu::BindGroupEntry { binding: 0, resource: view(inputs.surface_position) },
            wgpu::BindGroupEntry { binding: 1, resource: view(inputs.surface_normal) },
            wgpu::BindGroupEntry { binding: 2, resource: view(inputs.ssr_hit) },
            wgpu::BindGroupEntry { binding: 3, resource: view(inputs.ssr_fetches) },
            wgpu::BindGroupEntry { binding: 4, resource: view(inputs.scene_color) },
            wgpu::BindGroupEntry { binding: 5, resource: view(inputs.scene_depth) },
            wgpu::BindGroupEntry { binding: 6, resource: view(inputs.environment) },
            wgpu::BindGroupEntry { binding: 7, resource: wgpu::BindingResource::Sampler(&self.sampler) },
            wgpu::BindGroupEntry { binding: 8, resource: view(inputs.probe.color) },
            wgpu::BindGroupEntry { binding: 9, resource: view(inputs.probe.depth) },
            wgpu::BindGroupEntry { binding: 10, resource: view(inputs.scene_normal) },
            wgpu::BindGroupEntry { binding: 12, resource: view(inputs.probe.surface) },
        ];
        entries.extend(self.depth.group_entry());
        let input = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("WaterShadePass::input_group"),
            layout: &self.input_layout,
            entries: &entries,
        });
        let wanted = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("WaterShadePass::wanted_group"),
            layout: &self.wanted_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: view(inputs.wanted) }],
        });
        ShadeGroups { input, wanted }
    }

    /// Uploads this frame's uniforms; a zeroed `probe` leaves the fallback off.
    pub fn prepare(
        &mut self,
        queue: &wgpu::Queue,
        camera: &CameraUniform,
        light: &LightUniform,
        water: &WaterUniform,
        probe: &ProbeUniform,
        rows: WaterRows,
    ) {
        self.probe_on = probe.box_min[3] > 0.5;
        self.rows = rows;
        queue.write_buffer(&self.camera, 0, bytemuck::bytes_of(camera));
        queue.write_buffer(&self.probe, 0, bytemuck::bytes_of(probe));
        queue.write_buffer(&self.light, 0, bytemuck::bytes_of(light));
        queue.write_buffer(&self.water, 0, bytemuck::bytes_of(water));
    }

    /// Shades the water over `color` (loaded), where `targets.water` holds water (split by
    /// `targets.hits` where given); with `debug`, also writes the reflection layer and trace
    /// data (cleared to zero first). With the fallback on, the first pass also writes
    /// `targets.wanted` where the lookup is needed, and a second pass marks `targets.mask`
    /// from it and shades those pixels again with the lookup; the timestamps span both.
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        groups: &ShadeGroups,
        color: &wgpu::TextureView,
        targets: ShadeTargets<'_>,
        debug: Option<(&wgpu::TextureView, &wgpu::TextureView)>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let (first, second) = if self.probe_on { span_two_passes(timestamps) } else { (timestamps, None) };
        let clear = Some(wgpu::Color::TRANSPARENT);
        let wanted = self.probe_on.then_some(targets.wanted);
        let colors = ShadeColors { color, debug, clear, wanted };
        let first_pass = if self.probe_on { &self.with_probe.wanting } else { &self.without_probe };
        let groups_first = [&groups.input];
        match targets.hits {
            None => {
                let water = read_only_depth_attachment(targets.water);
                self.shade_pass(encoder, "WaterShadePass::pass", &groups_first, colors, water, &[&first_pass.whole], first);
            }
            Some(hits) => {
                let mask = read_only_depth_attachment(hits);
                let split = &first_pass.split;
                self.shade_pass(encoder, "WaterShadePass::pass", &groups_first, colors, mask, &[&split.unmarked, &split.marked], first);
            }
        }
        if self.probe_on {
            let p = &self.with_probe;
            let colors = ShadeColors { color, debug, clear: None, wanted: None };
            let mask = depth_attachment(targets.mask, true);
            let groups = [&groups.input, &groups.wanted];
            self.shade_pass(encoder, "WaterShadePass::fallback_pass", &groups, colors, mask, &[&p.mark, &p.marked], second);
        }
    }

    /// One render pass drawing each of `pipelines` in turn over `colors`, with `groups` bound
    /// from group 1 on.
    #[allow(clippy::too_many_arguments)]
    fn shade_pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        label: &str,
        groups: &[&wgpu::BindGroup],
        colors: ShadeColors<'_>,
        depth: Option<wgpu::RenderPassDepthStencilAttachment<'_>>,
        pipelines: &[&ShadePipelines],
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let debug = colors.debug.is_some();
        let mut attachments = vec![color_attachment(colors.color, None)];
        if let Some((reflection, aux)) = colors.debug {
            attachments.push(color_attachment(reflection, colors.clear));
            attachments.push(color_attachment(aux, colors.clear));
        }
        if let Some(wanted) = colors.wanted {
            attachments.push(color_attachment(wanted, Some(wgpu::Color::TRANSPARENT)));
        }
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(label),
            color_attachments: &attachments,
            depth_stencil_attachment: depth,
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        // Over the frame's size, not the texture's: the output may be a view of part of one.
        self.rows.scissor(&mut pass);
        pass.set_bind_group(0, &self.uniform_group, &[]);
        for (i, group) in groups.iter().enumerate() {
            pass.set_bind_group(1 + i as u32, *group, &[]);
        }
        for pipelines in pipelines {
            pass.set_pipeline(pipelines.get(debug));
            pass.draw(0..3, 0..1);
        }
    }
}

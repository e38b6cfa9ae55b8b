//! `WaterPass` used on its own, as another wgpu program would: its own scene (a magenta
//! wall), its own targets and environment cube, the water recorded into its own encoder.
//! The wall must appear mirrored in the water, and the sky elsewhere.

mod common;

use glam::Vec3;
use water_ssr::passes::{WaterFrame, WaterInputs, WaterPass, WaterTargets};
use water_ssr::targets::{Target, DEPTH_FORMAT, SCENE_COLOR_FORMAT};
use water_ssr::{Camera, SkySettings, SsrSettings, SunSettings, WaterSettings, OFFSCREEN_FORMAT};
use wgpu::util::DeviceExt;

const SIZE: (u32, u32) = (160, 90);

const WALL: &str = r"
@group(0) @binding(0) var<uniform> view_proj: mat4x4<f32>;
@vertex fn vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let corners = array(vec2(-2.0, 0.0), vec2(2.0, 0.0), vec2(2.0, 3.0), vec2(-2.0, 0.0), vec2(2.0, 3.0), vec2(-2.0, 3.0));
    return view_proj * vec4(corners[i].x, corners[i].y, 0.0, 1.0);
}
@fragment fn fs() -> @location(0) vec4<f32> { return vec4(1.0, 0.0, 1.0, 1.0); }
";

fn draw_wall(ctx: &water_ssr::GpuContext, camera: &Camera, color: &Target, depth: &Target) {
    let d = &ctx.device;
    let view_proj = camera.projection(SIZE.0 as f32 / SIZE.1 as f32) * camera.view();
    let buffer = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("wall::view_proj"),
        contents: bytemuck::cast_slice(&view_proj.to_cols_array()),
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let module =
        d.create_shader_module(wgpu::ShaderModuleDescriptor { label: Some("wall::shader"), source: wgpu::ShaderSource::Wgsl(WALL.into()) });
    let pipeline = d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("wall::pipeline"),
        layout: None,
        vertex: wgpu::VertexState { module: &module, entry_point: Some("vs"), compilation_options: Default::default(), buffers: &[] },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs"),
            compilation_options: Default::default(),
            targets: &[Some(SCENE_COLOR_FORMAT.into())],
        }),
        multiview_mask: None,
        cache: None,
    });
    let group = d.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("wall::group"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[wgpu::BindGroupEntry { binding: 0, resource: buffer.as_entire_binding() }],
    });
    let mut encoder = d.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("wall::pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &color.view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT), store: wgpu::StoreOp::Store },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth.view,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.draw(0..6, 0..1);
    }
    ctx.queue.submit([encoder.finish()]);
}

/// A one-texel cube of uniform sky blue.
fn blue_cube(ctx: &water_ssr::GpuContext) -> wgpu::TextureView {
    let texel = [0.1f32, 0.3, 0.9, 1.0].map(half::f16::from_f32);
    let data: Vec<half::f16> = (0..6).flat_map(|_| texel).collect();
    let texture = ctx.device.create_texture_with_data(
        &ctx.queue,
        &wgpu::TextureDescriptor {
            label: Some("standalone::sky"),
            size: wgpu::Extent3d { width: 1, height: 1, depth_or_array_layers: 6 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba16Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        bytemuck::cast_slice(&data),
    );
    texture.create_view(&wgpu::TextureViewDescriptor { dimension: Some(wgpu::TextureViewDimension::Cube), ..Default::default() })
}

/// What one frame of the water over the wall left: the final image, and the reflection layer
/// and trace data when `debug`.
struct WallFrame {
    image: water_ssr::readback::Image<u8>,
    debug: Option<(water_ssr::readback::Image<f32>, water_ssr::readback::Image<f32>)>,
}

/// The water's frame over the magenta wall, seen by `camera`, with the scene's far bound
/// `scene_far`.
fn water_over_the_wall(ctx: &water_ssr::GpuContext, camera: &Camera, scene_far: Option<f32>, debug: bool) -> WallFrame {
    let (scene_color, scene_depth) = (
        Target::new(&ctx.device, "standalone::color", SIZE, SCENE_COLOR_FORMAT),
        Target::new(&ctx.device, "standalone::depth", SIZE, DEPTH_FORMAT),
    );
    draw_wall(ctx, camera, &scene_color, &scene_depth);
    let sky = blue_cube(ctx);
    let frame = Target::new(&ctx.device, "standalone::frame", SIZE, OFFSCREEN_FORMAT);
    let frame_depth = Target::new(&ctx.device, "standalone::frame_depth", SIZE, DEPTH_FORMAT);
    let debug_format = water_ssr::targets::DEBUG_FORMAT;
    let debug_targets = debug.then(|| {
        (
            Target::new(&ctx.device, "standalone::reflection", SIZE, debug_format),
            Target::new(&ctx.device, "standalone::aux", SIZE, debug_format),
        )
    });

    // The constant reflectivity: the colours checked below are the wall's times 0.8.
    let water = WaterSettings { fresnel: false, ..WaterSettings::default() }.flat();
    let mut pass = WaterPass::new(&ctx.device, &ctx.queue, OFFSCREEN_FORMAT);
    let inputs = WaterInputs {
        size: SIZE,
        scene_color: &scene_color.view,
        scene_depth: &scene_depth.view,
        scene_normal: None,
        clip_depth: None,
        environment: &sky,
        triangles: None,
        probe: None,
    };
    let bindings = pass.bind(&ctx.device, &inputs);
    let (sun, sky_settings, ssr) = (SunSettings::default(), SkySettings::default(), SsrSettings::default());
    pass.prepare(
        &ctx.device,
        &ctx.queue,
        &bindings,
        &WaterFrame {
            camera,
            size: SIZE,
            time: 0.0,
            water: &water,
            sun: &sun,
            sky: &sky_settings,
            ssr: &ssr,
            probe: &water_ssr::uniforms::ProbeUniform::off(),
            scene_material: None,
            scene_far,
        },
    );
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    let debug_views = debug_targets.as_ref().map(|(r, a)| (&r.view, &a.view));
    pass.record(
        &mut encoder,
        &bindings,
        &WaterTargets { color: &frame.view, depth: &frame_depth.view, debug: debug_views },
        Default::default(),
    );
    ctx.queue.submit([encoder.finish()]);
    let read = |t: &Target| water_ssr::readback::read_rgba16f(&ctx.device, &ctx.queue, &t.texture).unwrap();
    WallFrame {
        image: water_ssr::readback::read_rgba8(&ctx.device, &ctx.queue, &frame.texture).unwrap(),
        debug: debug_targets.as_ref().map(|(r, a)| (read(r), read(a))),
    }
}

#[test]
fn water_pass_reflects_any_scene_it_is_given() {
    let ctx = common::context();
    let camera = Camera { eye: Vec3::new(0.0, 1.5, 8.0), target: Vec3::new(0.0, 0.8, 0.0), ..Camera::default() };
    let image = water_over_the_wall(&ctx, &camera, None, false).image;
    // The wall's base projects above the image centre; its mirror image lies just below the
    // waterline, in the middle columns. The outer columns see no wall, only sky.
    let (cx, y) = (SIZE.0 / 2, SIZE.1 * 3 / 4);
    let mirrored = image.pixel(cx, y);
    let sky_only = image.pixel(4, y);
    assert!(mirrored[0] > mirrored[1] + 60 && mirrored[2] > mirrored[1] + 60, "wall reflected as magenta: {mirrored:?}");
    assert!(sky_only[2] > sky_only[0] + 40, "sky reflected as blue beside the wall: {sky_only:?}");
    common::assert_clean(&ctx);
}

/// With the scene's far bound given, Hi-Z skips the rays that start beyond it going away
/// (`WaterFrame::scene_far`): the same reflection everywhere, fewer depth fetches. Seen from
/// above, the water beyond the wall is visible, and its rays climb the screen through the
/// wall's rectangle, behind it.
#[test]
fn a_far_bound_skips_rays_beyond_the_scene_and_changes_no_reflection() {
    let ctx = common::context();
    let camera = Camera { eye: Vec3::new(0.5, 7.0, 9.0), target: Vec3::new(0.0, 0.5, 0.0), ..Camera::default() };
    let view = camera.view();
    let corners = [(-2.0, 0.0), (2.0, 0.0), (2.0, 3.0), (-2.0, 3.0)];
    let far = corners.iter().map(|&(x, y)| -view.transform_point3(Vec3::new(x, y, 0.0)).z).fold(0.0, f32::max);
    let unbounded = water_over_the_wall(&ctx, &camera, None, true).debug.unwrap();
    let bounded = water_over_the_wall(&ctx, &camera, Some(far), true).debug.unwrap();
    let fetches = |aux: &water_ssr::readback::Image<f32>| {
        (0..SIZE.1).flat_map(|y| (0..SIZE.0).map(move |x| (x, y))).map(|(x, y)| aux.pixel(x, y)[2]).sum::<f32>()
    };
    let mut hits = 0;
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let (a, b) = (unbounded.0.pixel(x, y), bounded.0.pixel(x, y));
            assert_eq!(a, b, "reflection at ({x}, {y})");
            assert_eq!(unbounded.1.pixel(x, y)[1], bounded.1.pixel(x, y)[1], "hit distance at ({x}, {y})");
            hits += usize::from(a[3] > 0.0);
        }
    }
    let (before, after) = (fetches(&unbounded.1), fetches(&bounded.1));
    assert!(hits > 100, "the wall is reflected: {hits} pixels");
    // Without the bound's effect the two frames read the same texels, exactly.
    assert!(after < before, "fetches with the bound {after}, without {before}");
    common::assert_clean(&ctx);
}

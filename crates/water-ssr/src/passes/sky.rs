//! The skybox: bakes the procedural sky into a cube map and draws it behind everything.
//! The cube also serves the water pass as the environment for reflections SSR misses.

use wgpu::util::DeviceExt;

use super::{
    color_attachment, fullscreen_pipeline, linear_sampler, opaque, sampler_entry, texture_entry, uniform_buffer, uniform_entry, Coverage,
};
use crate::settings::{SkySettings, SunSettings};
use crate::uniforms::CameraUniform;

/// Sky cube map and the full-screen pass that shows it.
pub struct SkyPass {
    camera: wgpu::Buffer,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    cube_view: wgpu::TextureView,
    bind_group: wgpu::BindGroup,
    pipeline: wgpu::RenderPipeline,
}

impl SkyPass {
    /// Bakes the cube for `sky` and `sun`; the pass draws into `output_format`.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        sky: &SkySettings,
        sun: &SunSettings,
        output_format: wgpu::TextureFormat,
    ) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("SkyPass::bind_group_layout"),
            entries: &[
                uniform_entry(0, wgpu::ShaderStages::FRAGMENT),
                texture_entry(1, wgpu::TextureSampleType::Float { filterable: true }, wgpu::TextureViewDimension::Cube),
                sampler_entry(2),
            ],
        });
        let camera = uniform_buffer::<CameraUniform>(device, "SkyPass::camera");
        let sampler = linear_sampler(device, "SkyPass::sampler");
        let cube_view = bake(device, queue, sky, sun);
        let bind_group = bind(device, &layout, &camera, &cube_view, &sampler);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("SkyPass::shader"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::sky_module().into()),
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("SkyPass::pipeline_layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        // On the far plane, passing "less or equal" only where the water left the depth
        // cleared: the sky costs nothing under the water.
        let targets = [opaque(output_format)];
        let pipeline = fullscreen_pipeline(device, "SkyPass::pipeline", &pipeline_layout, &module, "fs_main", &targets, Coverage::Unmarked);
        Self { camera, layout, sampler, cube_view, bind_group, pipeline }
    }

    /// Re-bakes the cube after the sky or the sun changed. Bind groups made from the old
    /// [`Self::cube_view`] (the water pass's) must be made again.
    pub fn set_sky(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, sky: &SkySettings, sun: &SunSettings) {
        self.cube_view = bake(device, queue, sky, sun);
        self.bind_group = bind(device, &self.layout, &self.camera, &self.cube_view, &self.sampler);
    }

    /// The sky cube map (Rgba16Float, linear radiance).
    pub fn cube_view(&self) -> &wgpu::TextureView {
        &self.cube_view
    }

    /// Uploads this frame's camera.
    pub fn prepare(&self, queue: &wgpu::Queue, camera: &CameraUniform) {
        queue.write_buffer(&self.camera, 0, bytemuck::bytes_of(camera));
    }

    /// Draws the sky into `output` where `water_depth` (`Depth32Float`, read only) is still at
    /// the far plane, leaving every other pixel as it is: the caller has written those (the
    /// renderer's water shading covers exactly the pixels with water depth).
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        output: &wgpu::TextureView,
        water_depth: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("SkyPass::pass"),
            color_attachments: &[color_attachment(output, None)],
            depth_stencil_attachment: super::read_only_depth_attachment(water_depth),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
}

fn bake(device: &wgpu::Device, queue: &wgpu::Queue, sky: &SkySettings, sun: &SunSettings) -> wgpu::TextureView {
    let n = sky.resolution;
    let texels = crate::sky::bake_cube(sky, sun);
    let texture = device.create_texture_with_data(
        queue,
        &wgpu::TextureDescriptor {
            label: Some("SkyPass::cube"),
            size: wgpu::Extent3d { width: n, height: n, depth_or_array_layers: 6 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba16Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        bytemuck::cast_slice(&texels),
    );
    texture.create_view(&wgpu::TextureViewDescriptor {
        label: Some("SkyPass::cube_view"),
        dimension: Some(wgpu::TextureViewDimension::Cube),
        ..Default::default()
    })
}

fn bind(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    camera: &wgpu::Buffer,
    cube: &wgpu::TextureView,
    sampler: &wgpu::Sampler,
) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("SkyPass::bind_group"),
        layout,
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: camera.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(cube) },
            wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::Sampler(sampler) },
        ],
    })
}

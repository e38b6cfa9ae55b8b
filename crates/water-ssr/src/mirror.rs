//! The exact answer for flat water: the boat reflected about the water plane, drawn with
//! the same camera. SSR on a flat mirror should reproduce this image wherever it can.

use crate::camera::Camera;
use crate::context::GpuContext;
use crate::error::{ReadbackError, SizeError};
use crate::passes::BoatPass;
use crate::readback::{read_rgba16f, Image};
use crate::scene::{Mesh, Scene};
use crate::targets::{check_size, Target, DEPTH_FORMAT, NORMAL_FORMAT, SCENE_COLOR_FORMAT, TRIANGLE_FORMAT};
use crate::uniforms::{BoatUniform, CameraUniform, LightUniform};

/// Rendering the planar-mirror image failed.
#[derive(Debug, thiserror::Error)]
pub enum MirrorError {
    /// The size was refused.
    #[error(transparent)]
    Size(#[from] SizeError),
    /// Reading the image back failed.
    #[error(transparent)]
    Readback(#[from] ReadbackError),
}

/// The boat at time `t` reflected about the plane y = `plane`, as `camera` sees it: rgb is
/// the reflected colour in linear light (lit as the real boat is, the specular seen from the
/// mirrored eye), a is coverage (0 where nothing is reflected). Parts of the boat below the
/// plane are not reflected.
pub fn render_planar_mirror(
    ctx: &GpuContext,
    scene: &Scene,
    camera: &Camera,
    t: f32,
    plane: f32,
    size: (u32, u32),
) -> Result<Image<f32>, MirrorError> {
    check_size(&ctx.device, size)?;
    let color = Target::new(&ctx.device, "mirror::color", size, SCENE_COLOR_FORMAT);
    let depth = Target::new(&ctx.device, "mirror::depth", size, DEPTH_FORMAT);
    let normal = Target::new(&ctx.device, "mirror::normal", size, NORMAL_FORMAT);
    let triangle = Target::new(&ctx.device, "mirror::triangle", size, TRIANGLE_FORMAT);
    let pass = BoatPass::new(&ctx.device, &ctx.queue, &scene.boat, &Mesh::default());
    let boat = BoatUniform::new(scene.boat_transform(t), camera, &scene.material, Some(plane));
    pass.prepare(&ctx.queue, &CameraUniform::new(camera, size.0, size.1), &LightUniform::new(&scene.sun, &scene.sky), &boat);
    let mut encoder = ctx.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("mirror::encoder") });
    pass.record_scene(&mut encoder, &color.view, &normal.view, &triangle.view, &depth.view, None);
    ctx.queue.submit([encoder.finish()]);
    Ok(read_rgba16f(&ctx.device, &ctx.queue, &color.texture)?)
}

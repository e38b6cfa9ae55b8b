//! The planar reflection probe: the boat drawn mirrored about the mean water plane, at
//! reduced resolution through a frustum widened past the screen, for the water shading to
//! fall back on where the trace has no answer (`docs/method.md`, "The planar fallback").
//! The boat's own pipeline layout, mesh and textures are reused; only the uniforms (the
//! probe's camera, the mirror) and the target differ.

use glam::{Mat4, Vec2, Vec3};

use super::{color_attachment, depth_attachment, depth_state, fullscreen_pipeline, opaque, uniform_buffer, untouched, BoatPass, Coverage};
use crate::camera::Camera;
use crate::settings::{Fallback, PlanarSettings, ProbeLookup, SsrSettings};
use crate::targets::{Target, DEPTH_FORMAT, SCENE_COLOR_FORMAT};
use crate::uniforms::{BoatUniform, CameraUniform, LightUniform, ProbeUniform};

/// The mean water plane the probe mirrors about (the waves' rest level).
pub const PROBE_PLANE: f32 = 0.0;

/// The format of [`ProbeTargets::surface`].
pub const PROBE_SURFACE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;

/// The probe's targets: premultiplied colour (alpha = coverage, cleared to transparent), the
/// depth of the boat's edges and faces together, and the depth of its faces alone. With the
/// fallback on only the frame's [`ProbeRegion`] is cleared and drawn; the texels outside it
/// hold older frames.
pub struct ProbeTargets {
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// [`SCENE_COLOR_FORMAT`], cleared to transparent black.
    pub color: Target,
    /// [`DEPTH_FORMAT`], cleared to far: the nearest of the faces that cover each texel's
    /// centre and the edges that cross the texel, which the ray lookup marches against.
    pub depth: Target,
    /// [`PROBE_SURFACE_FORMAT`], cleared to 1 (far): the NDC depth of the face drawn at the
    /// texel (the colour's), for the offset lookup, for telling a crossing of the surface
    /// shown from one of an edge in front of it, and for the surface's normal.
    pub surface: Target,
}

impl ProbeTargets {
    /// Targets for an output of `size` ([`ProbeGrid`]); 1 x 1 with [`Fallback::None`], so that
    /// a frame without the fallback neither holds nor clears a full-size probe.
    pub fn new(device: &wgpu::Device, size: (u32, u32), ssr: &SsrSettings) -> Self {
        let size = if ssr.fallback == Fallback::None { (1, 1) } else { ProbeGrid::new(size, &ssr.planar).size };
        Self {
            size,
            color: Target::new(device, "ProbeTargets::color", size, SCENE_COLOR_FORMAT),
            depth: Target::new(device, "ProbeTargets::depth", size, DEPTH_FORMAT),
            surface: Target::new(device, "ProbeTargets::surface", size, PROBE_SURFACE_FORMAT),
        }
    }
}

/// The probe's texel grid for an output of `size`: the screen at `scale` (rounded, at least
/// one texel) plus a border of whole texels on each side for the margin, so that the probe's
/// texel centres fall on the screen's own sample grid (at scale 1, on its pixel centres: flat
/// water then reads the probe exactly where its pixel lies, with no half-texel shift).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProbeGrid {
    /// Width and height in texels.
    pub size: (u32, u32),
    /// How much the probe's NDC shrinks the screen's, per axis: the screen's [-1, 1] is the
    /// probe's [-s, s].
    pub ndc_scale: (f32, f32),
}

impl ProbeGrid {
    /// The grid for an output of `size` with `planar`'s scale and margin.
    pub fn new(size: (u32, u32), planar: &PlanarSettings) -> Self {
        let axis = |v: u32| {
            let inner = ((v as f32 * planar.scale).round() as u32).max(1);
            let border = (planar.margin * inner as f32 / 2.0).round() as u32;
            (inner + 2 * border, inner as f32 / (inner + 2 * border) as f32)
        };
        let ((w, sx), (h, sy)) = (axis(size.0), axis(size.1));
        Self { size: (w, h), ndc_scale: (sx, sy) }
    }
}

/// What one frame of the probe needs.
pub struct ProbeFrame<'a> {
    /// The view's camera.
    pub camera: &'a Camera,
    /// Output size in pixels (for the aspect ratio).
    pub size: (u32, u32),
    /// The boat's object-to-world transform this frame.
    pub model: Mat4,
    /// The boat mesh's object-space bounds, `None` for an empty mesh.
    pub bounds: Option<(Vec3, Vec3)>,
    /// The boat's material.
    pub material: &'a crate::scene::BoatMaterial,
    /// Sun and ambient light.
    pub light: &'a LightUniform,
    /// The fallback and probe settings (and the trace's thickness, reused by the lookup).
    pub ssr: &'a SsrSettings,
    /// The lowest height the water reaches ([`crate::WaterSettings::lowest_level`]): with the
    /// ray lookup the probe keeps what lies above it.
    pub water_floor: f32,
}

/// Draws the mirrored boat into [`ProbeTargets`].
pub struct PlanarProbePass {
    camera: wgpu::Buffer,
    light: wgpu::Buffer,
    boat: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    pipeline: wgpu::RenderPipeline,
    /// The boat's sharp edges as lines, into the depth alone (`fs_probe_edges`).
    edge_pipeline: wgpu::RenderPipeline,
    /// Clears [`Self::region`] (`planar_probe_clear.wgsl`).
    clear_pipeline: wgpu::RenderPipeline,
    /// The texels this frame draws ([`Self::prepare`]).
    region: ProbeRegion,
}

/// The probe's texels that a frame draws: the image of the mirrored boat's box with a texel
/// round it, which the lookup reads ([`ProbeUniform::region`]), and one more that the clear
/// covers, so that the lookup's filtering reads cleared texels at the region's edge. The whole
/// probe where the box reaches behind the eye. Clearing only these is the probe pass's saving
/// (`planar_probe_clear.wgsl`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProbeRegion {
    /// The cleared texels: x, y, width, height.
    pub clear: [u32; 4],
    /// The UV rectangle the lookup reads: min u, min v, max u, max v.
    pub uv: [f32; 4],
}

impl ProbeRegion {
    /// Every texel of a probe of `size`.
    pub fn whole(size: (u32, u32)) -> Self {
        Self { clear: [0, 0, size.0.max(1), size.1.max(1)], uv: [0.0, 0.0, 1.0, 1.0] }
    }

    /// The region of the world box `bounds` seen through `view_proj` on a probe of `size`
    /// texels.
    pub fn of_box(view_proj: Mat4, bounds: (Vec3, Vec3), size: (u32, u32)) -> Self {
        let (w, h) = (size.0.max(1) as f32, size.1.max(1) as f32);
        let Some((lo, hi)) = super::box_on_screen(view_proj, bounds, (size.0.max(1), size.1.max(1))) else {
            return Self::whole(size);
        };
        let grow =
            |by: f32| (((lo - by).floor()).max(Vec2::ZERO).min(Vec2::new(w, h)), ((hi + by).ceil()).max(Vec2::ZERO).min(Vec2::new(w, h)));
        let (read_lo, read_hi) = grow(1.0);
        let (clear_lo, clear_hi) = grow(2.0);
        let extent = (clear_hi - clear_lo).max(Vec2::ONE);
        let clear_lo = clear_lo.min(Vec2::new(w, h) - 1.0);
        Self {
            clear: [clear_lo.x as u32, clear_lo.y as u32, extent.x as u32, extent.y as u32],
            uv: [read_lo.x / w, read_lo.y / h, read_hi.x / w, read_hi.y / h],
        }
    }
}

impl PlanarProbePass {
    /// The probe's pipeline, on `boat`'s layouts.
    pub fn new(device: &wgpu::Device, boat: &BoatPass) -> Self {
        let camera = uniform_buffer::<CameraUniform>(device, "PlanarProbePass::camera");
        let light = uniform_buffer::<LightUniform>(device, "PlanarProbePass::light");
        let boat_uniform = uniform_buffer::<BoatUniform>(device, "PlanarProbePass::boat");
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("PlanarProbePass::bind_group"),
            layout: boat.uniform_layout(),
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: camera.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: light.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: boat_uniform.as_entire_binding() },
            ],
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("PlanarProbePass::shader"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::planar_probe_module().into()),
        });
        let pipeline = probe_pipeline(device, "PlanarProbePass::pipeline", boat.pipeline_layout(), &module, ProbeDraw::Faces);
        // The edges read no texture: group 0 alone.
        let edge_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("PlanarProbePass::edge_layout"),
            bind_group_layouts: &[Some(boat.uniform_layout())],
            immediate_size: 0,
        });
        let edge_pipeline = probe_pipeline(device, "PlanarProbePass::edge_pipeline", &edge_layout, &module, ProbeDraw::Edges);
        let clear_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("PlanarProbePass::clear_shader"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::planar_probe_clear_module().into()),
        });
        let clear_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("PlanarProbePass::clear_layout"),
            bind_group_layouts: &[],
            immediate_size: 0,
        });
        let clear_pipeline = fullscreen_pipeline(
            device,
            "PlanarProbePass::clear_pipeline",
            &clear_layout,
            &clear_module,
            "fs_clear",
            &[opaque(SCENE_COLOR_FORMAT), opaque(PROBE_SURFACE_FORMAT)],
            Coverage::Clears,
        );
        Self { camera, light, boat: boat_uniform, bind_group, pipeline, edge_pipeline, clear_pipeline, region: ProbeRegion::whole((1, 1)) }
    }

    /// The UV rectangle of the probe that the last [`Self::prepare`] drew ([`ProbeRegion::uv`]).
    pub fn region(&self) -> [f32; 4] {
        self.region.uv
    }

    /// Uploads this frame's probe camera, light and mirrored boat; returns how the water
    /// shading reads the probe (zeroed, the probe off, with [`Fallback::None`] or when no
    /// part of the boat is above the plane).
    pub fn prepare(&mut self, queue: &wgpu::Queue, frame: &ProbeFrame<'_>) -> ProbeUniform {
        let (w, h) = frame.size;
        let aspect = w.max(1) as f32 / h.max(1) as f32;
        let grid = ProbeGrid::new(frame.size, &frame.ssr.planar);
        let proj = probe_projection(frame.camera, aspect, grid.ndc_scale);
        let camera = CameraUniform::with_projection(frame.camera, proj, w, h);
        queue.write_buffer(&self.camera, 0, bytemuck::bytes_of(&camera));
        queue.write_buffer(&self.light, 0, bytemuck::bytes_of(frame.light));
        // The ray lookup cuts at the lowest the water reaches, not at the plane: from a trough
        // the reflected ray meets the hull below the plane (from above, the contact rim of
        // `top-down`: measured, hiz+planar's false hits 0.32% -> 0.19% against Hi-Z's 0.22%,
        // FLIP over hits 0.213 -> 0.209, no other case changed). The peers' offset lookup keeps
        // their cut at the plane.
        let floor = match frame.ssr.planar.lookup {
            ProbeLookup::Ray => frame.water_floor,
            ProbeLookup::Offset => PROBE_PLANE,
        };
        let boat = BoatUniform::new(frame.model, frame.camera, frame.material, Some(PROBE_PLANE)).cut_below(floor);
        queue.write_buffer(&self.boat, 0, bytemuck::bytes_of(&boat));
        let on = frame.ssr.fallback == Fallback::Planar;
        self.region = ProbeRegion::whole(grid.size);
        let Some(bounds) = frame.bounds.and_then(|b| mirrored_box(frame.model, b, floor)).filter(|_| on) else {
            return bytemuck::Zeroable::zeroed();
        };
        let view_proj = proj * frame.camera.view();
        self.region = ProbeRegion::of_box(view_proj, bounds, grid.size);
        // glam's right-handed [0, 1] perspective: clip.z = a' z + b', clip.w = -z, so the view
        // distance of NDC depth d is b' / (d + a') with a' = proj.z_axis.z, b' = proj.w_axis.z
        // (both negative).
        let (a, b) = (proj.z_axis.z, proj.w_axis.z);
        ProbeUniform {
            view_proj: view_proj.to_cols_array_2d(),
            inv_view_proj: view_proj.inverse().to_cols_array_2d(),
            box_min: bounds.0.extend(1.0).to_array(),
            box_max: bounds.1.extend(frame.ssr.planar.steps as f32).to_array(),
            params: [frame.ssr.planar.lookup.code() as f32, frame.ssr.thickness, a, b],
            region: self.region.uv,
        }
    }

    /// Clears `targets` and, when `on`, draws the mirrored boat into them: then only the
    /// region of the last [`Self::prepare`] is cleared (by a scissored draw) and drawn, its
    /// faces and then its sharp edges. Recorded every frame so that the pass is timed even
    /// when off (then it only clears).
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        boat: &BoatPass,
        targets: &ProbeTargets,
        on: bool,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let clear = (!on).then_some(wgpu::Color::TRANSPARENT);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("PlanarProbePass::pass"),
            color_attachments: &[
                color_attachment(&targets.color.view, clear),
                color_attachment(&targets.surface.view, (!on).then_some(wgpu::Color::WHITE)),
            ],
            depth_stencil_attachment: depth_attachment(&targets.depth.view, !on),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        if on {
            // Clamped to the targets: the region was found for the size `prepare` was given.
            let [x, y, width, height] = self.region.clear;
            let (x, y) = (x.min(targets.size.0 - 1), y.min(targets.size.1 - 1));
            pass.set_scissor_rect(x, y, width.min(targets.size.0 - x), height.min(targets.size.1 - y));
            pass.set_pipeline(&self.clear_pipeline);
            pass.draw(0..3, 0..1);
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &self.bind_group, &[]);
            boat.draw_textured(&mut pass);
            // After every face, so that the depth test keeps an edge only where it lies in
            // front of the face drawn there.
            pass.set_pipeline(&self.edge_pipeline);
            boat.draw_edges(&mut pass);
        }
    }
}

/// What a probe pipeline draws of the boat.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ProbeDraw {
    /// Its triangles, lit, with their depth also written to [`ProbeTargets::surface`]
    /// (`fs_probe`).
    Faces,
    /// Its sharp edges as lines, into the depth alone (`fs_probe_edges`): a line owns every
    /// texel it crosses, where a face owns only those whose centre it covers.
    Edges,
}

fn probe_pipeline(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    draw: ProbeDraw,
) -> wgpu::RenderPipeline {
    let faces = [opaque(SCENE_COLOR_FORMAT), opaque(PROBE_SURFACE_FORMAT)];
    let (topology, fs, targets): (_, _, &[_]) = match draw {
        ProbeDraw::Faces => (wgpu::PrimitiveTopology::TriangleList, "fs_probe", &faces),
        ProbeDraw::Edges => (wgpu::PrimitiveTopology::LineList, "fs_probe_edges", &untouched(&faces)),
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[Some(BoatPass::vertex_layout())],
        },
        // The mirror flips the winding; the open hull is drawn from both sides anyway.
        primitive: wgpu::PrimitiveState { topology, cull_mode: None, ..Default::default() },
        depth_stencil: Some(depth_state(wgpu::CompareFunction::Less, true)),
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState { module, entry_point: Some(fs), compilation_options: Default::default(), targets }),
        multiview_mask: None,
        cache: None,
    })
}

/// The camera's projection with the frustum widened past each edge: NDC x and y scaled by
/// `ndc_scale` ([`ProbeGrid::ndc_scale`]).
pub fn probe_projection(camera: &Camera, aspect: f32, ndc_scale: (f32, f32)) -> Mat4 {
    Mat4::from_scale(Vec3::new(ndc_scale.0, ndc_scale.1, 1.0)) * camera.projection(aspect)
}

/// The world bounding box of the boat's mirror image (object-space `bounds` under `model`,
/// reflected about [`PROBE_PLANE`]); only what lies above `floor` (at or below the plane) is
/// reflected, so the box ends at the floor's mirror image. `None` when nothing of the boat is
/// above the floor.
pub fn mirrored_box(model: Mat4, bounds: (Vec3, Vec3), floor: f32) -> Option<(Vec3, Vec3)> {
    let (mut min, mut max) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for c in super::box_corners(bounds) {
        let c = model.transform_point3(c);
        min = min.min(c);
        max = max.max(c);
    }
    let floor = floor.min(PROBE_PLANE);
    if max.y <= floor {
        return None;
    }
    let mirror = |y: f32| 2.0 * PROBE_PLANE - y;
    Some((Vec3::new(min.x, mirror(max.y), min.z), Vec3::new(max.x, mirror(min.y.max(floor)), max.z)))
}

#[cfg(test)]
mod tests {
    use glam::Vec4;

    use super::*;

    #[test]
    fn the_mirrored_box_ends_at_the_floor_and_flips() {
        let model = Mat4::from_translation(Vec3::new(1.0, -0.5, 0.0));
        let (lo, hi) = mirrored_box(model, (Vec3::new(-1.0, 0.0, -2.0), Vec3::new(1.0, 3.0, 2.0)), 0.0).unwrap();
        assert_eq!((lo, hi), (Vec3::new(0.0, -2.5, -2.0), Vec3::new(2.0, 0.0, 2.0)));
        // Cut 0.25 m below the plane: the box reaches 0.25 m above it.
        let (_, hi) = mirrored_box(model, (Vec3::new(-1.0, 0.0, -2.0), Vec3::new(1.0, 3.0, 2.0)), -0.25).unwrap();
        assert_eq!(hi, Vec3::new(2.0, 0.25, 2.0));
        // A floor above the plane is the plane.
        assert_eq!(mirrored_box(model, (Vec3::new(-1.0, 0.0, -2.0), Vec3::new(1.0, 3.0, 2.0)), 0.5).unwrap().1.y, 0.0);
        assert!(mirrored_box(Mat4::from_translation(Vec3::new(0.0, -5.0, 0.0)), (Vec3::ZERO, Vec3::ONE), -0.25).is_none());
    }

    #[test]
    fn the_region_holds_the_box_image_and_is_whole_when_the_box_reaches_behind_the_eye() {
        let camera = Camera::default();
        let size = (400, 225);
        let view_proj = probe_projection(&camera, 16.0 / 9.0, (0.8, 0.8)) * camera.view();
        let bounds = (Vec3::new(-3.0, -4.3, -1.2), Vec3::new(3.0, 0.1, 1.2));
        let region = ProbeRegion::of_box(view_proj, bounds, size);
        let [x, y, w, h] = region.clear;
        assert!(x + w <= size.0 && y + h <= size.1 && w < size.0 && h < size.1, "{region:?}");
        for (i, corner) in crate::passes::box_corners(bounds).into_iter().enumerate() {
            let clip = view_proj * corner.extend(1.0);
            let uv = Vec2::new(0.5 + 0.5 * clip.x / clip.w, 0.5 - 0.5 * clip.y / clip.w);
            // The lookup's region holds the corner's image, and the cleared texels a texel
            // more round it.
            let [u0, v0, u1, v1] = region.uv;
            assert!(uv.x >= u0 && uv.y >= v0 && uv.x <= u1 && uv.y <= v1, "corner {i} at {uv} outside {region:?}");
            let texel = uv * Vec2::new(size.0 as f32, size.1 as f32);
            // A texel in from each edge of the cleared texels, unless that edge is the probe's.
            let within =
                |t: f32, lo: u32, n: u32, all: u32| (lo == 0 || t >= lo as f32 + 1.0) && (lo + n == all || t <= (lo + n) as f32 - 1.0);
            assert!(within(texel.x, x, w, size.0) && within(texel.y, y, h, size.1), "corner {i} at texel {texel}: {region:?}");
        }
        let behind = (camera.eye - Vec3::splat(1.0), camera.eye + Vec3::splat(1.0));
        assert_eq!(ProbeRegion::of_box(view_proj, behind, size), ProbeRegion::whole(size));
    }

    #[test]
    fn the_widened_frustum_holds_the_screen_inside_its_margin() {
        let camera = Camera::default();
        let p = probe_projection(&camera, 16.0 / 9.0, (0.8, 0.8));
        let screen = camera.projection(16.0 / 9.0);
        let x = Vec4::new(3.0, -1.0, -10.0, 1.0);
        let (a, b) = (p * x, screen * x);
        assert!(((a.x / a.w) * 1.25 - b.x / b.w).abs() < 1e-5);
        assert!((a.z / a.w - b.z / b.w).abs() < 1e-6, "depth unchanged");
        let grid = |size, scale, margin| ProbeGrid::new(size, &PlanarSettings { scale, margin, ..Default::default() });
        assert_eq!(grid((1280, 720), 0.5, 0.0), ProbeGrid { size: (640, 360), ndc_scale: (1.0, 1.0) });
        // 0.25 of the half-size past each edge: 80 and 45 texels.
        assert_eq!(grid((1280, 720), 0.5, 0.25), ProbeGrid { size: (800, 450), ndc_scale: (0.8, 0.8) });
        assert_eq!(grid((1, 1), 0.125, 2.0).size, (3, 3));
    }
}

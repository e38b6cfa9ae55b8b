//! User-facing settings: SSR tracing, water surface and lighting, sun, sky.
//!
//! Every struct has a `Default` that reproduces the seed report's scene and method, and a
//! `validate()` that rejects values the GPU code cannot handle, naming the field. The
//! corresponding GPU uniforms are built with `From<&Settings>` in [`crate::uniforms`].

use crate::error::SettingsError;

/// Most waves a water surface can sum; the uniform array in `gerstner.wgsl` has this length.
pub const MAX_WAVES: usize = 8;

/// How reflected rays are traced against the depth buffer (`docs/method.md`, "Tracing").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum TraceMethod {
    /// The seed's view-space linear march with a depth bias and binary-search refinement.
    /// Reach: `max_steps * step_size` metres. Cost: one depth fetch per step, every step for
    /// a miss.
    Linear,
    /// Perspective-correct screen-space DDA (McGuire & Mara 2014): one depth fetch per
    /// `stride` pixels, up to the screen edge.
    Dda,
    /// Hierarchical tracing over a min-depth pyramid: empty space is crossed a whole mip cell
    /// at a time, up to the screen edge. The default: the fewest fetches and the best
    /// agreement with the reference (`docs/quality.md`).
    #[default]
    HiZ,
}

impl TraceMethod {
    /// Every method, in report order.
    pub const ALL: [TraceMethod; 3] = [TraceMethod::Linear, TraceMethod::Dda, TraceMethod::HiZ];

    /// Name on command lines and in scene files and results.
    pub fn name(self) -> &'static str {
        match self {
            TraceMethod::Linear => "linear",
            TraceMethod::Dda => "dda",
            TraceMethod::HiZ => "hiz",
        }
    }

    /// The method called `name` (see [`Self::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    /// One line for menus and reports.
    pub fn description(self) -> &'static str {
        match self {
            TraceMethod::Linear => "view-space linear march, depth bias, binary-search refinement (the seed)",
            TraceMethod::Dda => "perspective-correct screen-space DDA with stride, jitter and thickness (McGuire & Mara 2014)",
            TraceMethod::HiZ => "hierarchical min-depth pyramid traversal to the screen edge",
        }
    }

    /// The shader constant that selects this method (`METHOD_*` in the generated WGSL).
    pub(crate) fn code(self) -> u32 {
        match self {
            TraceMethod::Linear => 0,
            TraceMethod::Dda => 1,
            TraceMethod::HiZ => 2,
        }
    }
}

/// How many rays the trace casts (`docs/method.md`, "Half-resolution tracing").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum TraceResolution {
    /// One ray per pixel.
    #[default]
    Full,
    /// One ray per 2x2 pixels, then a depth- and normal-aware upsample to full resolution.
    /// Cost: about a quarter of the trace, plus the upsample (up to twelve texel reads per
    /// pixel whose own ray may hit) and the retrace of the pixels no blend serves; on lavapipe
    /// about what full resolution costs (`docs/performance.md`).
    Half,
}

impl TraceResolution {
    /// Every resolution, default first.
    pub const ALL: [TraceResolution; 2] = [TraceResolution::Full, TraceResolution::Half];

    /// Name on command lines, in scene files and in results.
    pub fn name(self) -> &'static str {
        match self {
            TraceResolution::Full => "full",
            TraceResolution::Half => "half",
        }
    }

    /// The resolution called `name` (see [`Self::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Pixels per ray along each axis.
    pub fn scale(self) -> u32 {
        match self {
            TraceResolution::Full => 1,
            TraceResolution::Half => 2,
        }
    }
}

/// How the water surface is meshed (`docs/method.md`, "The water mesh").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum WaterMeshKind {
    /// A projected grid rebuilt for every view: cells of about `cell_pixels` on screen from
    /// the boat to the horizon, nothing drawn outside the view, short waves faded out of the
    /// displacement where cells are too large for them. The default.
    #[default]
    Projected,
    /// The world-space grid of `grid_resolution` cells per side over `±extent`, the same
    /// for every view: fine at the boat, sub-pixel near the horizon. Kept for comparison.
    Fixed,
}

impl WaterMeshKind {
    /// Every kind, default first.
    pub const ALL: [WaterMeshKind; 2] = [WaterMeshKind::Projected, WaterMeshKind::Fixed];

    /// Name on command lines and in scene files.
    pub fn name(self) -> &'static str {
        match self {
            WaterMeshKind::Projected => "projected",
            WaterMeshKind::Fixed => "fixed",
        }
    }

    /// The kind called `name` (see [`Self::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }
}

impl std::fmt::Display for TraceMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// How far past grazing a hit surface may be met from behind before the back-face test
/// refuses it: the cosine between its camera-facing normal and the ray. The normal target
/// holds interpolated vertex normals, which lean across hard edges such as a chine, so a small
/// positive cosine is still a front face. Shared with WGSL (`trace.wgsl`) and the reference.
pub const BACKFACE_TOLERANCE: f32 = 0.3;

/// How far a depth buffer's surface may lie in front of a point, in metres, before the point
/// counts as hidden behind it: `DEPTH_SLACK.0 + DEPTH_SLACK.1 * distance`, the precision of a
/// 32-bit depth buffer at that distance with room for interpolation. Shared with WGSL (the
/// planar fallback's test of what the screen holds, `water_shade.wgsl`) and the reference's
/// classification of misses.
pub const DEPTH_SLACK: (f32, f32) = (0.02, 0.01);

/// Tests that refuse or weaken doubtful hits, for every method (`docs/method.md`, "Hit
/// validation"). Each can be switched off to show the seed's behaviour; [`Self::off`] turns
/// them all off. Their cost is a few arithmetic operations and at most one extra texture read
/// per pixel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HitValidation {
    /// Refuse samples outside the screen. Off: off-screen samples read the nearest edge
    /// texel (clamp to edge), so rays leaving the screen hit a stretched copy of its edge.
    pub offscreen: bool,
    /// Refuse hits on the background (depth at the far plane: nothing was drawn there).
    pub background: bool,
    /// Refuse hits on surfaces seen from behind: `dot(n, ray) > 0` with `n` the hit surface's
    /// camera-facing normal. This removes the inside of an open hull showing in the water
    /// when seen from above. Needs the scene's normal target; without one it does nothing.
    pub backfaces: bool,
    /// Weigh each hit by how close the ray passed to the surface:
    /// `(1 - smoothstep(0, thickness, gap))^2`, `gap` the depth difference in metres.
    pub confidence: bool,
    /// Check each hit the thickness test accepts against the scene's triangles: the ray must
    /// meet a triangle shown in the 3x3 pixels around the hit, or one a short walk over the
    /// mesh reaches from there, and the hit moves to it; a ray proven to pass beside the
    /// surface is refused and the march goes on (`docs/method.md`, "Exact hits"). This
    /// refuses rays that pass beside a thin surface or just past an edge. Dda and Hi-Z only;
    /// needs triangle ids (the device's `primitive_index` and
    /// [`crate::passes::SceneTriangles`]), and without them does nothing. Costs nine id reads
    /// and up to nine triangle tests per candidate hit, then up to eight for the walk.
    pub exact: bool,
    /// Fade hits within this fraction of the screen size from its edge, in [0, 0.5]; 0 = off,
    /// the default: against the reference the fade only removes right answers (a boat cut by
    /// the screen edge reflects up to that edge), so it is for taste, softening the seam where
    /// the hit point leaves the screen (`docs/method.md`, "Hit validation").
    pub edge_fade: f32,
    /// Fade hits farther than this along the ray, in metres, in [0, 100000]: from full at
    /// 0.8x this distance to none at 1x; 0 = off.
    pub distance_fade: f32,
    /// Fade rays that point back toward the camera: full up to this view-space z component of
    /// the unit ray, none at 1; in [0, 1], 1 = off. Such rays meet the back of what the camera
    /// sees, which the depth buffer does not hold.
    pub camera_fade: f32,
}

impl Default for HitValidation {
    fn default() -> Self {
        Self {
            offscreen: true,
            background: true,
            backfaces: true,
            confidence: true,
            exact: true,
            edge_fade: 0.0,
            distance_fade: 0.0,
            camera_fade: 1.0,
        }
    }
}

impl HitValidation {
    /// Every test off: the seed's behaviour.
    pub fn off() -> Self {
        Self {
            offscreen: false,
            background: false,
            backfaces: false,
            confidence: false,
            exact: false,
            edge_fade: 0.0,
            distance_fade: 0.0,
            camera_fade: 1.0,
        }
    }

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        range("ssr.validation.edge_fade", self.edge_fade, 0.0, 0.5)?;
        range("ssr.validation.distance_fade", self.distance_fade, 0.0, 100_000.0)?;
        range("ssr.validation.camera_fade", self.camera_fade, 0.0, 1.0)?;
        Ok(())
    }
}

/// What fills the reflection where the trace has no answer (`docs/method.md`, "The planar
/// fallback").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Fallback {
    /// Nothing: the sky shows wherever the trace missed or was unsure.
    #[default]
    None,
    /// A planar reflection probe: the boat drawn mirrored about the mean water plane at
    /// reduced resolution, sampled along each reflected ray where the trace's confidence is
    /// below 1. Cost: one more boat pass at [`PlanarSettings::scale`] and up to
    /// [`PlanarSettings::steps`] probe-depth fetches on the water pixels whose ray meets the
    /// mirrored boat's bounding box.
    Planar,
}

impl Fallback {
    /// Every fallback, default first.
    pub const ALL: [Fallback; 2] = [Fallback::None, Fallback::Planar];

    /// Name on command lines, in scene files and in results.
    pub fn name(self) -> &'static str {
        match self {
            Fallback::None => "none",
            Fallback::Planar => "planar",
        }
    }

    /// The fallback called `name` (see [`Self::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// How the planar probe is read for a water pixel (`docs/method.md`, "The planar fallback").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ProbeLookup {
    /// March the reflected ray, mirrored, against the probe's depth: the probe texel is the
    /// one the ray really meets, for any wave normal. The default.
    #[default]
    Ray,
    /// The peers' way (wgpu's `water` example, three.js `Water`): the probe at this pixel,
    /// shifted by the wave normal's horizontal part, `n.xz * (0.001 + 1 / d) * 3.7` in UV
    /// (`d` the distance from the eye). Right only for flat water.
    Offset,
}

impl ProbeLookup {
    /// Every lookup, default first.
    pub const ALL: [ProbeLookup; 2] = [ProbeLookup::Ray, ProbeLookup::Offset];

    /// Name in results and the generated WGSL constants (`PROBE_LOOKUP_*`).
    pub fn name(self) -> &'static str {
        match self {
            ProbeLookup::Ray => "ray",
            ProbeLookup::Offset => "offset",
        }
    }

    /// The shader constant that selects this lookup.
    pub(crate) fn code(self) -> u32 {
        match self {
            ProbeLookup::Ray => 0,
            ProbeLookup::Offset => 1,
        }
    }
}

/// The planar reflection probe of [`Fallback::Planar`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarSettings {
    /// Probe resolution as a fraction of the output's, per axis, in [0.125, 1]. Cost: the
    /// probe pass shades about `scale^2` of the boat pass's pixels (times the margin's area).
    /// The default is 1: at 0.5 the probe's texels are two pixels wide, its outline is off by
    /// up to a pixel, and each pixel it adds just outside the true outline is a false hit
    /// (measured: `calm`'s false-hit rate 0.071 at 0.5, 0.030 at 1, Hi-Z's own 0.031;
    /// `docs/method.md`, "The planar fallback").
    pub scale: f32,
    /// How far the probe's frustum reaches past the screen on each side, as a fraction of the
    /// screen's half-size in NDC, in [0, 2]: waves tilt reflected rays toward points the
    /// camera's own frustum, mirrored, would not hold. The margin is a border of whole texels
    /// of the screen's size (at `scale` 1): cost, the probe's pixels grow by `(1 + margin)^2`.
    pub margin: f32,
    /// [`ProbeLookup::Ray`]: march steps along the mirrored ray inside the mirrored boat's
    /// bounding box, in 1..=64, then six bisection steps (`PROBE_BISECTIONS` in
    /// `planar.wgsl`). Cost: one probe-depth fetch each, only where the ray meets the box.
    pub steps: u32,
    /// How the probe is read.
    pub lookup: ProbeLookup,
}

impl Default for PlanarSettings {
    fn default() -> Self {
        Self { scale: 1.0, margin: 0.25, steps: 16, lookup: ProbeLookup::Ray }
    }
}

impl PlanarSettings {
    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        range("ssr.planar.scale", self.scale, 0.125, 1.0)?;
        range("ssr.planar.margin", self.margin, 0.0, 2.0)?;
        int_range("ssr.planar.steps", self.steps, 1, 64)
    }
}

/// Screen-space reflection tracing: the method, its parameters and hit validation.
#[derive(Debug, Clone, PartialEq)]
pub struct SsrSettings {
    /// Trace reflections at all. Off: every reflection shows the sky (environment map only).
    pub enabled: bool,
    /// The tracing method.
    pub method: TraceMethod,
    /// Rays per pixel: full, or one per 2x2 pixels with an upsample (every method).
    pub resolution: TraceResolution,
    /// [`TraceMethod::Linear`]: march iterations per water pixel. Range 1..=4096. Cost: linear
    /// in this, one depth fetch per step.
    pub max_steps: u32,
    /// [`TraceMethod::Linear`]: length of one march step along the reflected ray, in
    /// view-space metres. Range (0, 100]. Reach is `max_steps * step_size`; larger steps skip
    /// thin geometry.
    pub step_size: f32,
    /// [`TraceMethod::Linear`]: the seed's hit threshold δ: a sample hits when
    /// `|z(x) - d(x_s)| < bias`, in metres. Range (0, 100]. Too small: rays step over
    /// surfaces (holes); too large: false hits behind silhouettes.
    pub bias: f32,
    /// [`TraceMethod::Linear`]: run the binary-search refinement after the first hit.
    pub refine: bool,
    /// [`TraceMethod::Linear`]: refinement iterations, each halving the step. Range 0..=64.
    /// Cost: one depth fetch each.
    pub refine_steps: u32,
    /// [`TraceMethod::Linear`]: smaller threshold that ends the refinement early, in metres.
    /// Range (0, bias].
    pub refine_bias: f32,
    /// [`TraceMethod::Dda`] and [`TraceMethod::HiZ`]: assumed thickness of every surface in
    /// the depth buffer, in metres. Range (0, 100]. A ray counts as hitting when it passes at
    /// most this far behind the surface; it also scales the confidence fade.
    pub thickness: f32,
    /// [`TraceMethod::Dda`]: pixels
    /// advanced per step along the major axis. Range 1..=64. Cost: fetches fall as 1/stride;
    /// a hit is refined pixel by pixel (at most `stride - 1` more fetches). The default, 1,
    /// samples every pixel: at 2, surfaces one pixel wide fall between the samples
    /// (`grazing`'s DDA missed 3.0% of the true hits at 640x360, against 1.7% at 1).
    pub stride: u32,
    /// [`TraceMethod::Dda`]: per-pixel offset of the first step, as a fraction of `stride`,
    /// in [0, 1]. Hides the banding of large strides behind noise; 0 = off.
    pub jitter: f32,
    /// [`TraceMethod::Dda`] and [`TraceMethod::HiZ`]: most loop iterations per ray. Range
    /// 1..=8192. A ray still going when they run out misses.
    pub max_iterations: u32,
    /// [`TraceMethod::HiZ`]: iterations walked at the finest level before the traversal may
    /// climb the pyramid, in 0..=16. They find contact hits next to the ray's origin.
    pub hiz_start_steps: u32,
    /// Tests that refuse or weaken doubtful hits.
    pub validation: HitValidation,
    /// What fills the reflection where the trace has no answer (misses, low confidence).
    pub fallback: Fallback,
    /// The planar probe of [`Fallback::Planar`] (ignored with [`Fallback::None`]).
    pub planar: PlanarSettings,
    /// See each hit from the water point: the scene colour was lit for the camera, so the
    /// shading swaps its specular for the same term seen back along the reflected ray
    /// (`docs/method.md`, "Hits seen from the water"). Needs the scene's normals and its
    /// material ([`crate::WaterFrame::scene_material`]); off, or without them, the hit shows
    /// the camera's colour as in the seed. Cost: two texel reads and two `pow` per hit pixel.
    pub reshade: bool,
}

impl Default for SsrSettings {
    fn default() -> Self {
        Self {
            enabled: true,
            method: TraceMethod::default(),
            resolution: TraceResolution::Full,
            max_steps: 160,
            step_size: 0.08,
            bias: 0.12,
            refine: true,
            refine_steps: 8,
            refine_bias: 0.01,
            thickness: 0.8,
            stride: 1,
            jitter: 0.0,
            max_iterations: 400,
            hiz_start_steps: 2,
            validation: HitValidation::default(),
            fallback: Fallback::default(),
            planar: PlanarSettings::default(),
            reshade: true,
        }
    }
}

impl SsrSettings {
    /// The seed's method exactly: the linear march with every hit-validation step off, and
    /// the hits shown in the colour the camera sees.
    pub fn seed() -> Self {
        Self { method: TraceMethod::Linear, validation: HitValidation::off(), reshade: false, ..Self::default() }
    }

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        int_range("ssr.max_steps", self.max_steps, 1, 4096)?;
        positive("ssr.step_size", self.step_size, 100.0)?;
        positive("ssr.bias", self.bias, 100.0)?;
        int_range("ssr.refine_steps", self.refine_steps, 0, 64)?;
        positive("ssr.refine_bias", self.refine_bias, self.bias)?;
        positive("ssr.thickness", self.thickness, 100.0)?;
        int_range("ssr.stride", self.stride, 1, 64)?;
        range("ssr.jitter", self.jitter, 0.0, 1.0)?;
        int_range("ssr.max_iterations", self.max_iterations, 1, 8192)?;
        int_range("ssr.hiz_start_steps", self.hiz_start_steps, 0, 16)?;
        self.planar.validate()?;
        self.validation.validate()
    }
}

/// One Gerstner wave (GPU Gems 1, ch. 1, eq. 9).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wave {
    /// Crest height above the mean level, in metres. Range [0, 10]; all zero = flat mirror.
    pub amplitude: f32,
    /// Crest-to-crest distance, in metres. Range (0, 10000].
    pub wavelength: f32,
    /// Travel direction in degrees, counter-clockwise from +X toward -Z as seen from above.
    /// Any finite value.
    pub direction_deg: f32,
    /// Crest sharpness Q in [0, 1]: 0 = sine wave, 1 = cusps. Divided by the wave count so the
    /// sum never loops over itself.
    pub steepness: f32,
    /// Phase speed in metres per second. Range [0, 1000]. Deep water: `sqrt(g L / 2π)`.
    pub speed: f32,
}

impl Wave {
    /// A wave whose speed follows deep-water dispersion, `c = sqrt(g λ / 2π)`.
    pub fn deep_water(amplitude: f32, wavelength: f32, direction_deg: f32, steepness: f32) -> Self {
        let speed = (9.81 * wavelength / std::f32::consts::TAU).sqrt();
        Self { amplitude, wavelength, direction_deg, steepness, speed }
    }

    fn validate(&self, i: usize) -> Result<(), SettingsError> {
        let f = |name: &str| format!("water.waves[{i}].{name}");
        range(&f("amplitude"), self.amplitude, 0.0, 10.0)?;
        positive(&f("wavelength"), self.wavelength, 10_000.0)?;
        finite(&f("direction_deg"), self.direction_deg)?;
        range(&f("steepness"), self.steepness, 0.0, 1.0)?;
        range(&f("speed"), self.speed, 0.0, 1000.0)?;
        Ok(())
    }
}

/// The water surface: waves, tessellation and Blinn-Phong material.
#[derive(Debug, Clone, PartialEq)]
pub struct WaterSettings {
    /// The Gerstner waves summed, at most [`MAX_WAVES`]. Empty or all amplitudes zero: flat.
    pub waves: Vec<Wave>,
    /// Base (body) colour of the water, linear RGB in [0, 1].
    pub color: [f32; 3],
    /// Diffuse coefficient k_d of the Lambert term, in [0, 1].
    pub diffuse: f32,
    /// Specular coefficient k_S of the seed's `I_S = k_S M_S I_L (n·h)^m`, in [0, 10].
    pub specular: f32,
    /// Specular colour M_S, linear RGB in [0, 1].
    pub specular_color: [f32; 3],
    /// Blinn-Phong exponent m, in [1, 10000]. Higher = tighter sun glint.
    pub shininess: f32,
    /// Weight of the reflected colour (SSR hit or sky) added to the water, in [0, 1], when
    /// `fresnel` is off (the seed's constant factor).
    pub reflectivity: f32,
    /// Weight the reflection by Schlick's Fresnel term `F0 + (1 - F0)(1 - n.v)^5` instead of
    /// the constant `reflectivity`: faint looking down, a mirror at grazing angles.
    pub fresnel: bool,
    /// Reflectance at normal incidence F0 of Schlick's term, in [0, 1]; water is about 0.02.
    pub fresnel_f0: f32,
    /// How the water is meshed: a projected grid per view (the default) or the fixed grid.
    pub mesh: WaterMeshKind,
    /// [`WaterMeshKind::Projected`]: side of a grid cell on screen, in pixels, in [2, 64].
    /// Cost: about `width * height / cell_pixels^2` cells, two triangles each; larger cells
    /// fade more of the short waves out of the geometry (they stay in the normals).
    pub cell_pixels: f32,
    /// [`WaterMeshKind::Fixed`]: grid cells per side, in [8, 2048]. Cost: `(n+1)^2`
    /// vertices each running the wave sum, whatever the view; spacing grows with distance so
    /// the grid reaches `extent`.
    pub grid_resolution: u32,
    /// How far the water reaches, in metres, in [1, 100000]: half the side of the fixed
    /// grid, or the greatest view depth of the projected one (which also stops short of the
    /// camera's far plane). Large enough to reach the horizon of the default camera.
    pub extent: f32,
}

impl Default for WaterSettings {
    fn default() -> Self {
        Self {
            waves: vec![
                Wave::deep_water(0.10, 9.0, 20.0, 0.45),
                Wave::deep_water(0.06, 5.3, -35.0, 0.5),
                Wave::deep_water(0.035, 3.1, 75.0, 0.55),
                Wave::deep_water(0.02, 1.7, 140.0, 0.6),
            ],
            color: [0.02, 0.09, 0.13],
            diffuse: 0.35,
            specular: 1.0,
            specular_color: [1.0, 1.0, 1.0],
            shininess: 400.0,
            reflectivity: 0.8,
            fresnel: true,
            fresnel_f0: 0.02,
            mesh: WaterMeshKind::Projected,
            cell_pixels: 6.0,
            grid_resolution: 512,
            extent: 4000.0,
        }
    }
}

impl WaterSettings {
    /// The lowest height the surface can reach, in metres: the rest level (0) less the sum of
    /// the waves' amplitudes (each adds at most `A sin θ` to the height).
    pub fn lowest_level(&self) -> f32 {
        -self.waves.iter().map(|w| w.amplitude).sum::<f32>()
    }

    /// The highest height the surface can reach, in metres: the sum of the waves' amplitudes.
    pub fn highest_level(&self) -> f32 {
        self.waves.iter().map(|w| w.amplitude).sum()
    }

    /// The same water with every wave amplitude set to zero: a flat mirror at y = 0.
    pub fn flat(mut self) -> Self {
        for w in &mut self.waves {
            w.amplitude = 0.0;
        }
        self
    }

    /// Whether every wave is flat, so the surface is exactly the plane y = 0.
    pub fn is_flat(&self) -> bool {
        self.waves.iter().all(|w| w.amplitude == 0.0)
    }

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        if self.waves.len() > MAX_WAVES {
            return Err(SettingsError::new("water.waves", format!("{} waves", self.waves.len()), format!("at most {MAX_WAVES} waves")));
        }
        for (i, w) in self.waves.iter().enumerate() {
            w.validate(i)?;
        }
        color("water.color", self.color)?;
        range("water.diffuse", self.diffuse, 0.0, 1.0)?;
        range("water.specular", self.specular, 0.0, 10.0)?;
        color("water.specular_color", self.specular_color)?;
        range("water.shininess", self.shininess, 1.0, 10_000.0)?;
        range("water.reflectivity", self.reflectivity, 0.0, 1.0)?;
        range("water.fresnel_f0", self.fresnel_f0, 0.0, 1.0)?;
        range("water.cell_pixels", self.cell_pixels, 2.0, 64.0)?;
        int_range("water.grid_resolution", self.grid_resolution, 8, 2048)?;
        range("water.extent", self.extent, 1.0, 100_000.0)?;
        Ok(())
    }
}

/// The sun: a directional light.
#[derive(Debug, Clone, PartialEq)]
pub struct SunSettings {
    /// Compass angle of the sun in degrees, counter-clockwise from +X toward -Z. Any finite value.
    pub azimuth_deg: f32,
    /// Height of the sun above the horizon in degrees, in [-90, 90].
    pub elevation_deg: f32,
    /// Light colour, linear RGB in [0, 1].
    pub color: [f32; 3],
    /// Light intensity I_L, a multiplier on `color`, in [0, 100].
    pub intensity: f32,
}

impl Default for SunSettings {
    fn default() -> Self {
        Self { azimuth_deg: 200.0, elevation_deg: 28.0, color: [1.0, 0.95, 0.85], intensity: 1.6 }
    }
}

impl SunSettings {
    /// Unit vector pointing from the scene toward the sun.
    pub fn direction(&self) -> glam::Vec3 {
        let (az, el) = (self.azimuth_deg.to_radians(), self.elevation_deg.to_radians());
        glam::Vec3::new(el.cos() * az.cos(), el.sin(), -el.cos() * az.sin()).normalize()
    }

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        finite("sun.azimuth_deg", self.azimuth_deg)?;
        range("sun.elevation_deg", self.elevation_deg, -90.0, 90.0)?;
        color("sun.color", self.color)?;
        range("sun.intensity", self.intensity, 0.0, 100.0)?;
        Ok(())
    }
}

/// The procedural sky: a gradient with a horizon band and a sun disc, baked into a cube map.
#[derive(Debug, Clone, PartialEq)]
pub struct SkySettings {
    /// Colour straight up, linear RGB in [0, 1].
    pub zenith: [f32; 3],
    /// Colour at the horizon, linear RGB in [0, 1].
    pub horizon: [f32; 3],
    /// Colour below the horizon (seen only in reflections off steep waves), linear RGB in [0, 1].
    pub ground: [f32; 3],
    /// Angular radius of the sun disc, in degrees, in [0.05, 20].
    pub sun_size_deg: f32,
    /// Brightness of the sun disc relative to the sun colour, in [0, 1000].
    pub sun_brightness: f32,
    /// Ambient light on the boat and water as a fraction of the horizon colour, in [0, 4].
    pub ambient: f32,
    /// Cube face size in texels, in [4, 4096]. Cost: six faces baked once at start-up.
    pub resolution: u32,
}

impl Default for SkySettings {
    fn default() -> Self {
        Self {
            zenith: [0.10, 0.24, 0.55],
            horizon: [0.62, 0.72, 0.82],
            ground: [0.20, 0.24, 0.28],
            sun_size_deg: 1.2,
            sun_brightness: 12.0,
            ambient: 0.55,
            resolution: 256,
        }
    }
}

impl SkySettings {
    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        color("sky.zenith", self.zenith)?;
        color("sky.horizon", self.horizon)?;
        color("sky.ground", self.ground)?;
        range("sky.sun_size_deg", self.sun_size_deg, 0.05, 20.0)?;
        range("sky.sun_brightness", self.sun_brightness, 0.0, 1000.0)?;
        range("sky.ambient", self.ambient, 0.0, 4.0)?;
        int_range("sky.resolution", self.resolution, 4, 4096)?;
        Ok(())
    }
}

fn finite(field: &str, v: f32) -> Result<(), SettingsError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(SettingsError::new(field, v, "must be a finite number".into()))
    }
}

fn range(field: &str, v: f32, lo: f32, hi: f32) -> Result<(), SettingsError> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(SettingsError { field: field.to_owned(), value: v.to_string(), allowed: format!("must be a finite number in [{lo}, {hi}]") })
    }
}

fn positive(field: &str, v: f32, hi: f32) -> Result<(), SettingsError> {
    if v.is_finite() && v > 0.0 && v <= hi {
        Ok(())
    } else {
        Err(SettingsError::new(field, v, format!("must be a finite number in (0, {hi}]")))
    }
}

fn int_range(field: &str, v: u32, lo: u32, hi: u32) -> Result<(), SettingsError> {
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(SettingsError { field: field.to_owned(), value: v.to_string(), allowed: format!("must be an integer in [{lo}, {hi}]") })
    }
}

fn color(field: &str, c: [f32; 3]) -> Result<(), SettingsError> {
    for (i, v) in c.into_iter().enumerate() {
        range(&format!("{field}[{i}]"), v, 0.0, 1.0)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field_of<T>(r: Result<T, SettingsError>) -> String {
        r.err().expect("must be refused").field
    }

    #[test]
    fn defaults_are_valid() {
        SsrSettings::default().validate().unwrap();
        WaterSettings::default().validate().unwrap();
        WaterSettings::default().flat().validate().unwrap();
        SunSettings::default().validate().unwrap();
        SkySettings::default().validate().unwrap();
    }

    #[test]
    fn ssr_rejects_each_kind_of_bad_value_naming_the_field() {
        let d = SsrSettings::default();
        let cases = [
            (SsrSettings { step_size: f32::NAN, ..d.clone() }, "ssr.step_size"),
            (SsrSettings { step_size: f32::INFINITY, ..d.clone() }, "ssr.step_size"),
            (SsrSettings { step_size: 0.0, ..d.clone() }, "ssr.step_size"),
            (SsrSettings { step_size: -0.1, ..d.clone() }, "ssr.step_size"),
            (SsrSettings { max_steps: 0, ..d.clone() }, "ssr.max_steps"),
            (SsrSettings { max_steps: 5000, ..d.clone() }, "ssr.max_steps"),
            (SsrSettings { bias: f32::NEG_INFINITY, ..d.clone() }, "ssr.bias"),
            (SsrSettings { bias: 0.0, ..d.clone() }, "ssr.bias"),
            (SsrSettings { refine_steps: 65, ..d.clone() }, "ssr.refine_steps"),
            (SsrSettings { refine_bias: d.bias * 2.0, ..d.clone() }, "ssr.refine_bias"),
            (SsrSettings { refine_bias: f32::NAN, ..d.clone() }, "ssr.refine_bias"),
        ];
        for (s, field) in cases {
            let err = s.validate().unwrap_err();
            assert_eq!(err.field, field, "{s:?}");
            assert!(err.to_string().contains(field) && !err.allowed.is_empty(), "{err}");
        }
    }

    /// Every validated field, set just outside its range: each is refused, naming itself.
    #[test]
    fn every_validated_field_is_refused_out_of_range() {
        type Ssr = fn(&mut SsrSettings);
        let ssr: [(&str, Ssr); 16] = [
            ("ssr.max_steps", |s| s.max_steps = 4097),
            ("ssr.step_size", |s| s.step_size = 100.5),
            ("ssr.bias", |s| s.bias = -0.1),
            ("ssr.refine_steps", |s| s.refine_steps = 65),
            ("ssr.refine_bias", |s| s.refine_bias = 0.0),
            ("ssr.thickness", |s| s.thickness = 0.0),
            ("ssr.thickness", |s| s.thickness = f32::NAN),
            ("ssr.stride", |s| s.stride = 0),
            ("ssr.stride", |s| s.stride = 65),
            ("ssr.jitter", |s| s.jitter = 1.01),
            ("ssr.max_iterations", |s| s.max_iterations = 0),
            ("ssr.max_iterations", |s| s.max_iterations = 8193),
            ("ssr.hiz_start_steps", |s| s.hiz_start_steps = 17),
            ("ssr.validation.edge_fade", |s| s.validation.edge_fade = 0.6),
            ("ssr.validation.distance_fade", |s| s.validation.distance_fade = -1.0),
            ("ssr.validation.camera_fade", |s| s.validation.camera_fade = 1.5),
        ];
        for (field, set) in ssr {
            let mut s = SsrSettings::default();
            set(&mut s);
            assert_eq!(field_of(s.validate()), field);
        }
        type Water = fn(&mut WaterSettings);
        let water: [(&str, Water); 12] = [
            ("water.color[2]", |w| w.color[2] = 1.1),
            ("water.diffuse", |w| w.diffuse = 1.1),
            ("water.specular", |w| w.specular = 10.1),
            ("water.specular_color[0]", |w| w.specular_color[0] = -0.1),
            ("water.shininess", |w| w.shininess = 10_001.0),
            ("water.reflectivity", |w| w.reflectivity = 1.1),
            ("water.fresnel_f0", |w| w.fresnel_f0 = 1.1),
            ("water.grid_resolution", |w| w.grid_resolution = 2049),
            ("water.cell_pixels", |w| w.cell_pixels = 1.5),
            ("water.cell_pixels", |w| w.cell_pixels = f32::NAN),
            ("water.extent", |w| w.extent = 0.5),
            ("water.waves[0].speed", |w| w.waves[0].speed = 1001.0),
        ];
        for (field, set) in water {
            let mut w = WaterSettings::default();
            set(&mut w);
            assert_eq!(field_of(w.validate()), field);
        }
        type Sky = fn(&mut SkySettings);
        let sky: [(&str, Sky); 6] = [
            ("sky.horizon[1]", |s| s.horizon[1] = 2.0),
            ("sky.ground[0]", |s| s.ground[0] = -1.0),
            ("sky.sun_size_deg", |s| s.sun_size_deg = 0.01),
            ("sky.sun_brightness", |s| s.sun_brightness = 1001.0),
            ("sky.ambient", |s| s.ambient = 4.5),
            ("sky.resolution", |s| s.resolution = 4097),
        ];
        for (field, set) in sky {
            let mut s = SkySettings::default();
            set(&mut s);
            assert_eq!(field_of(s.validate()), field);
        }
        assert_eq!(field_of(SunSettings { color: [0.0, 1.5, 0.0], ..Default::default() }.validate()), "sun.color[1]");
    }

    #[test]
    fn water_rejects_bad_waves_and_materials() {
        let d = WaterSettings::default();
        let mut w = d.clone();
        w.waves[2].wavelength = 0.0;
        assert_eq!(field_of(w.validate()), "water.waves[2].wavelength");
        let mut w = d.clone();
        w.waves[0].amplitude = -1.0;
        assert_eq!(field_of(w.validate()), "water.waves[0].amplitude");
        let mut w = d.clone();
        w.waves[1].steepness = 1.5;
        assert_eq!(field_of(w.validate()), "water.waves[1].steepness");
        let mut w = d.clone();
        w.waves[3].direction_deg = f32::NAN;
        assert_eq!(field_of(w.validate()), "water.waves[3].direction_deg");
        let mut w = d.clone();
        w.waves = vec![Wave::deep_water(0.1, 3.0, 0.0, 0.5); MAX_WAVES + 1];
        assert_eq!(field_of(w.validate()), "water.waves");
        assert_eq!(field_of(WaterSettings { color: [0.1, 1.2, 0.0], ..d.clone() }.validate()), "water.color[1]");
        assert_eq!(field_of(WaterSettings { reflectivity: f32::INFINITY, ..d.clone() }.validate()), "water.reflectivity");
        assert_eq!(field_of(WaterSettings { shininess: 0.0, ..d.clone() }.validate()), "water.shininess");
        assert_eq!(field_of(WaterSettings { grid_resolution: 4, ..d.clone() }.validate()), "water.grid_resolution");
        assert_eq!(field_of(WaterSettings { extent: f32::NAN, ..d }.validate()), "water.extent");
    }

    #[test]
    fn sun_sky_and_camera_reject_bad_values() {
        assert_eq!(field_of(SunSettings { elevation_deg: 91.0, ..Default::default() }.validate()), "sun.elevation_deg");
        assert_eq!(field_of(SunSettings { intensity: -1.0, ..Default::default() }.validate()), "sun.intensity");
        assert_eq!(field_of(SunSettings { azimuth_deg: f32::INFINITY, ..Default::default() }.validate()), "sun.azimuth_deg");
        assert_eq!(field_of(SkySettings { resolution: 0, ..Default::default() }.validate()), "sky.resolution");
        assert_eq!(field_of(SkySettings { zenith: [f32::NAN, 0.0, 0.0], ..Default::default() }.validate()), "sky.zenith[0]");
        let c = crate::Camera::default();
        assert_eq!(field_of(crate::Camera { target: c.eye, ..c }.validate()), "camera.target");
        assert_eq!(field_of(crate::Camera { eye: glam::Vec3::NAN, ..c }.validate()), "camera.eye");
        assert_eq!(field_of(crate::Camera { fov_y_deg: 0.0, ..c }.validate()), "camera.fov_y_deg");
        assert_eq!(field_of(crate::Camera { near: 0.0, ..c }.validate()), "camera.near");
        assert_eq!(field_of(crate::Camera { far: 0.05, ..c }.validate()), "camera.far");
    }
}

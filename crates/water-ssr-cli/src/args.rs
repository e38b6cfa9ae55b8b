//! Command-line options shared by the rendering subcommands.

use clap::Args;
use glam::Vec3;
use water_ssr::{Camera, Fallback, HitValidation, PlanarSettings, SsrSettings, TraceMethod, TraceResolution};

/// Parses `x,y,z`.
pub fn parse_vec3(s: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [x, y, z] = parts.as_slice() else {
        return Err(format!("`{s}` is not three comma-separated numbers like 10,3,8"));
    };
    let num = |t: &str| t.parse::<f32>().ok().filter(|v| v.is_finite()).ok_or_else(|| format!("`{t}` in `{s}` is not a finite number"));
    Ok(Vec3::new(num(x)?, num(y)?, num(z)?))
}

/// Camera placement.
#[derive(Args, Debug, Clone)]
pub struct CameraArgs {
    /// Eye position in metres, `x,y,z` [default: 10,3.2,8.5].
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub eye: Option<Vec3>,
    /// Point looked at, `x,y,z` [default: 0,0.6,0].
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub target: Option<Vec3>,
    /// Vertical field of view in degrees, 1..170 [default: 50].
    #[arg(long, allow_negative_numbers = true)]
    pub fov: Option<f32>,
}

impl CameraArgs {
    /// `base` with the given overrides, validated.
    pub fn apply(&self, base: Camera) -> Result<Camera, water_ssr::SettingsError> {
        let mut c = base;
        c.eye = self.eye.unwrap_or(c.eye);
        c.target = self.target.unwrap_or(c.target);
        c.fov_y_deg = self.fov.unwrap_or(c.fov_y_deg);
        c.validate()?;
        Ok(c)
    }
}

/// Parses a tracing method name.
pub fn parse_method(s: &str) -> Result<TraceMethod, String> {
    TraceMethod::from_name(s).ok_or_else(|| {
        let known: Vec<&str> = TraceMethod::ALL.iter().map(|m| m.name()).collect();
        format!("unknown method `{s}`; known: {}", known.join(", "))
    })
}

/// Parses a trace resolution name.
pub fn parse_resolution(s: &str) -> Result<TraceResolution, String> {
    TraceResolution::from_name(s).ok_or_else(|| {
        let known: Vec<&str> = TraceResolution::ALL.iter().map(|r| r.name()).collect();
        format!("unknown trace resolution `{s}`; known: {}", known.join(", "))
    })
}

/// Parses a fallback name.
pub fn parse_fallback(s: &str) -> Result<Fallback, String> {
    Fallback::from_name(s).ok_or_else(|| {
        let known: Vec<&str> = Fallback::ALL.iter().map(|f| f.name()).collect();
        format!("unknown fallback `{s}`; known: {}", known.join(", "))
    })
}

/// SSR options; unset ones keep the defaults.
#[derive(Args, Debug, Clone)]
pub struct SsrArgs {
    #[command(flatten)]
    pub choice: SsrChoiceArgs,
    #[command(flatten)]
    pub tuning: SsrTuningArgs,
}

/// Which tracer runs, at which resolution, with which fallback: what `compare`'s own
/// `--method` list chooses for each of its runs, so it takes only [`SsrTuningArgs`].
#[derive(Args, Debug, Clone, Default)]
pub struct SsrChoiceArgs {
    /// Tracing method: linear (the seed's view-space march), dda (screen-space DDA) or hiz
    /// (min-depth pyramid) [default: hiz].
    #[arg(long, value_parser = parse_method, value_name = "linear|dda|hiz")]
    pub method: Option<TraceMethod>,
    /// Rays per pixel: full, or half (one per 2x2 pixels, then a depth- and normal-aware
    /// upsample) [default: full].
    #[arg(long, value_parser = parse_resolution, value_name = "full|half")]
    pub trace_res: Option<TraceResolution>,
    /// What fills the reflection where the trace has no answer: none (the sky) or planar (a
    /// mirrored, reduced-resolution render of the boat, read along each reflected ray)
    /// [default: none].
    #[arg(long, value_parser = parse_fallback, value_name = "none|planar")]
    pub fallback: Option<Fallback>,
}

/// How the tracers and the fallback work, whichever runs.
#[derive(Args, Debug, Clone)]
pub struct SsrTuningArgs {
    /// dda/hiz: assumed surface thickness in metres [default: 0.8].
    #[arg(long, allow_negative_numbers = true)]
    pub thickness: Option<f32>,
    /// dda: pixels per step, 1..64 [default: 1].
    #[arg(long, allow_negative_numbers = true)]
    pub stride: Option<u32>,
    /// dda: per-pixel start jitter, fraction of the stride, 0..1 [default: 0].
    #[arg(long, allow_negative_numbers = true)]
    pub jitter: Option<f32>,
    /// dda/hiz: loop iterations per ray, 1..8192 [default: 400].
    #[arg(long, allow_negative_numbers = true)]
    pub max_iterations: Option<u32>,
    /// Turn every hit-validation step off (the seed's behaviour).
    #[arg(long)]
    pub no_validation: bool,
    /// dda/hiz: turn the exact hit test off, keeping the thickness test alone (the ray is no
    /// longer checked against the triangles shown around each hit).
    #[arg(long, conflicts_with = "no_validation")]
    pub no_exact: bool,
    /// Fade hits within this fraction of the screen size from its edge, 0..0.5; 0 = off
    /// [default: 0].
    #[arg(long, allow_negative_numbers = true, conflicts_with = "no_validation")]
    pub edge_fade: Option<f32>,
    /// Linear march steps, 1..4096 [default: 160].
    #[arg(long, allow_negative_numbers = true)]
    pub max_steps: Option<u32>,
    /// March step length in view-space metres [default: 0.08].
    #[arg(long, allow_negative_numbers = true)]
    pub step_size: Option<f32>,
    /// Hit threshold |z - d| < bias, metres [default: 0.12].
    #[arg(long, allow_negative_numbers = true)]
    pub bias: Option<f32>,
    /// Binary-search refinement steps, 0..64 [default: 8].
    #[arg(long, allow_negative_numbers = true)]
    pub refine_steps: Option<u32>,
    /// Threshold that ends the refinement, metres, at most --bias [default: 0.01].
    #[arg(long, allow_negative_numbers = true)]
    pub refine_bias: Option<f32>,
    /// Show each hit in the colour the camera sees it (as the seed does) instead of seen from
    /// the water point: its specular is then the camera's, not the reflected ray's.
    #[arg(long)]
    pub no_reshade: bool,
    /// Turn screen-space reflections off (sky reflection only).
    #[arg(long)]
    pub no_ssr: bool,
    /// Turn the binary-search refinement off.
    #[arg(long)]
    pub no_refine: bool,
    /// planar: probe resolution as a fraction of the output's per axis, 0.125..1 [default: 1].
    #[arg(long, allow_negative_numbers = true)]
    pub probe_scale: Option<f32>,
    /// planar: how far the probe's frustum reaches past each screen edge, as a fraction of
    /// the screen's half-size, 0..2 [default: 0.25].
    #[arg(long, allow_negative_numbers = true)]
    pub probe_margin: Option<f32>,
}

impl SsrArgs {
    /// `d` with the given overrides, validated.
    pub fn apply(&self, d: SsrSettings) -> Result<SsrSettings, water_ssr::SettingsError> {
        let choice = &self.choice;
        let s = SsrSettings {
            method: choice.method.unwrap_or(d.method),
            resolution: choice.trace_res.unwrap_or(d.resolution),
            fallback: choice.fallback.unwrap_or(d.fallback),
            ..self.tuning.apply(d)
        };
        s.validate()?;
        Ok(s)
    }
}

impl SsrTuningArgs {
    /// `d` with the tuning overrides; not validated ([`SsrArgs::apply`] validates).
    fn apply(&self, d: SsrSettings) -> SsrSettings {
        SsrSettings {
            thickness: self.thickness.unwrap_or(d.thickness),
            stride: self.stride.unwrap_or(d.stride),
            jitter: self.jitter.unwrap_or(d.jitter),
            max_iterations: self.max_iterations.unwrap_or(d.max_iterations),
            validation: if self.no_validation {
                HitValidation::off()
            } else {
                HitValidation {
                    edge_fade: self.edge_fade.unwrap_or(d.validation.edge_fade),
                    exact: d.validation.exact && !self.no_exact,
                    ..d.validation
                }
            },
            enabled: d.enabled && !self.no_ssr,
            max_steps: self.max_steps.unwrap_or(d.max_steps),
            step_size: self.step_size.unwrap_or(d.step_size),
            bias: self.bias.unwrap_or(d.bias),
            refine: d.refine && !self.no_refine,
            refine_steps: self.refine_steps.unwrap_or(d.refine_steps),
            refine_bias: self.refine_bias.unwrap_or(d.refine_bias),
            reshade: d.reshade && !self.no_reshade,
            planar: PlanarSettings {
                scale: self.probe_scale.unwrap_or(d.planar.scale),
                margin: self.probe_margin.unwrap_or(d.planar.margin),
                ..d.planar
            },
            ..d
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vec3_parsing() {
        assert_eq!(parse_vec3("1, -2.5,3").unwrap(), Vec3::new(1.0, -2.5, 3.0));
        assert!(parse_vec3("1,2").is_err());
        assert!(parse_vec3("1,2,x").is_err());
        assert!(parse_vec3("1,2,NaN").is_err());
    }

    #[test]
    fn printed_camera_options_parse_back_to_the_same_camera() {
        use water_ssr_viewer::camera_options;
        #[derive(clap::Parser)]
        struct Cli {
            #[command(flatten)]
            camera: CameraArgs,
        }
        use clap::Parser;
        // Negative and long fractional coordinates: the hyphen and the digits must survive.
        let camera = Camera {
            eye: Vec3::new(-3.25, 0.1 + 0.2, 1e-3),
            target: Vec3::new(7.0, -0.6, 1.0 / 3.0),
            fov_y_deg: 47.5,
            ..Camera::default()
        };
        let line = camera_options(&camera);
        let cli = Cli::try_parse_from(std::iter::once("x").chain(line.split(' '))).unwrap_or_else(|e| panic!("{line}: {e}"));
        assert_eq!(cli.camera.apply(Camera::default()).unwrap(), camera, "{line}");
    }
}

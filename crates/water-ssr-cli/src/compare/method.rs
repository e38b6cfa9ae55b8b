//! The GPU reflection methods `compare` can judge. Each is a way of producing the water
//! pass's reflection layer; add a variant (and its settings mapping) to compare another.

use water_ssr::{Fallback, HitValidation, PlanarSettings, ProbeLookup, SsrSettings, TraceMethod, TraceResolution};

use crate::UsageError;

/// A GPU reflection method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The seed's view-space linear march with depth bias and binary-search refinement, and
    /// no hit validation: the seed exactly.
    Linear,
    /// The same march with every hit-validation step on.
    LinearValidated,
    /// Screen-space DDA with hit validation.
    Dda,
    /// Hi-Z traversal with hit validation.
    HiZ,
    /// Hi-Z traced at half resolution (one ray per 2x2 pixels) and upsampled.
    HiZHalf,
    /// Hi-Z with the planar probe filling what it leaves (`docs/method.md`, "The planar
    /// fallback").
    HiZPlanar,
    /// The planar probe alone, read as wgpu's `water` example and three.js `Water` read
    /// theirs: this pixel shifted by the wave normal; no trace.
    Planar,
}

impl Method {
    /// Every method, in report order.
    pub const ALL: [Method; 7] =
        [Method::Linear, Method::LinearValidated, Method::Dda, Method::HiZ, Method::HiZHalf, Method::HiZPlanar, Method::Planar];

    /// Name on the command line and in results.
    pub fn name(self) -> &'static str {
        match self {
            Method::Linear => "linear",
            Method::LinearValidated => "linear+validation",
            Method::Dda => "dda",
            Method::HiZ => "hiz",
            Method::HiZHalf => "hiz+half",
            Method::HiZPlanar => "hiz+planar",
            Method::Planar => "planar",
        }
    }

    /// One line for the report.
    pub fn description(self) -> &'static str {
        match self {
            Method::Linear => "the seed: view-space linear march, depth bias hit test, binary-search refinement, no validation",
            Method::LinearValidated => "the seed's march with hit validation (off-screen, background, back-face, confidence, fades)",
            Method::Dda => TraceMethod::Dda.description(),
            Method::HiZ => TraceMethod::HiZ.description(),
            Method::HiZHalf => "Hi-Z at half resolution, one ray per 2x2 pixels, depth- and normal-aware upsample",
            Method::HiZPlanar => {
                "Hi-Z, and where its weight is below 1 and the screen cannot answer (the point off screen or hidden from the camera) the planar probe (the boat mirrored about the water plane) marched along the mirrored reflected ray; on flat water the probe, the exact mirror"
            }
            Method::Planar => {
                "the planar probe alone, as wgpu's water example and three.js Water do it: the probe at the pixel, shifted by the wave normal; no trace"
            }
        }
    }

    /// The tracer, its resolution and the fallback of this method, whatever the user's
    /// settings say (a scene file's `[ssr]` table may name others): each row of the report is
    /// the method it is named after.
    fn pinned(self) -> (TraceMethod, TraceResolution, Fallback) {
        use {Fallback::*, TraceMethod::*, TraceResolution::*};
        match self {
            Method::Linear | Method::LinearValidated => (Linear, Full, None),
            Method::Dda => (Dda, Full, None),
            Method::HiZ => (HiZ, Full, None),
            Method::HiZHalf => (HiZ, Half, None),
            // The trace is off: the method is only what the settings hold.
            Method::HiZPlanar | Method::Planar => (HiZ, Full, Planar),
        }
    }

    /// The SSR settings that run this method, starting from the user's (flag-adjusted) ones:
    /// the tracer, resolution and fallback of [`Self::pinned`]; for `linear`, validation off
    /// and the camera's colour at hits; for `planar`, the trace off and the peers' lookup;
    /// everything else as the user set it.
    pub fn settings(self, user: &SsrSettings) -> SsrSettings {
        let (method, resolution, fallback) = self.pinned();
        let s = SsrSettings { method, resolution, fallback, ..user.clone() };
        match self {
            Method::Linear => SsrSettings { validation: HitValidation::off(), reshade: false, ..s },
            Method::Planar => SsrSettings { enabled: false, planar: PlanarSettings { lookup: ProbeLookup::Offset, ..s.planar }, ..s },
            _ => s,
        }
    }

    /// `all`, or method names separated by commas.
    pub fn parse_list(spec: &str) -> Result<Vec<Method>, UsageError> {
        if spec.trim() == "all" {
            return Ok(Self::ALL.to_vec());
        }
        spec.split(',')
            .map(str::trim)
            .map(|name| {
                Self::ALL.into_iter().find(|m| m.name() == name).ok_or_else(|| {
                    let known: Vec<&str> = Self::ALL.iter().map(|m| m.name()).collect();
                    UsageError(format!("--method: unknown method `{name}`; known: all, {}", known.join(", ")))
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn method_lists() {
        assert_eq!(Method::parse_list("all").unwrap(), Method::ALL.to_vec());
        assert_eq!(Method::parse_list("linear").unwrap(), vec![Method::Linear]);
        assert_eq!(Method::parse_list("linear, hiz").unwrap(), vec![Method::Linear, Method::HiZ]);
        let err = Method::parse_list("linear,ray").unwrap_err().to_string();
        assert!(err.contains("`ray`") && err.contains("hiz"), "{err}");
        let user = SsrSettings::default();
        assert_eq!(Method::Linear.settings(&user), SsrSettings::seed());
        assert_eq!(Method::HiZ.settings(&user).validation, HitValidation::default());
        assert_eq!(Method::parse_list("hiz+planar,planar").unwrap(), vec![Method::HiZPlanar, Method::Planar]);
        let planar = Method::Planar.settings(&user);
        assert!(!planar.enabled && planar.fallback == Fallback::Planar && planar.planar.lookup == ProbeLookup::Offset);
        assert_eq!(Method::HiZPlanar.settings(&user), SsrSettings { fallback: Fallback::Planar, ..user });
    }

    #[test]
    fn a_scene_files_tracer_choice_does_not_change_what_a_method_runs() {
        // What a scene file's [ssr] table may hold: another tracer, half resolution, the
        // fallback on.
        let user = SsrSettings {
            method: TraceMethod::Dda,
            resolution: TraceResolution::Half,
            fallback: Fallback::Planar,
            thickness: 0.5,
            ..SsrSettings::default()
        };
        for m in Method::ALL {
            let s = m.settings(&user);
            let d = m.settings(&SsrSettings::default());
            assert_eq!((s.method, s.resolution, s.fallback), (d.method, d.resolution, d.fallback), "{}", m.name());
            // The tuning is the user's.
            assert_eq!(s.thickness, 0.5, "{}", m.name());
        }
        // The names say what runs.
        assert_eq!(Method::HiZ.settings(&user).fallback, Fallback::None);
        assert_eq!(Method::HiZHalf.settings(&user).resolution, TraceResolution::Half);
        assert_eq!(Method::Dda.settings(&user).resolution, TraceResolution::Full);
    }
}

//! The comparison suite: cases of waves, sun, camera and time, stored as TOML data.
//!
//! [`Suite::builtin`] is `suite.toml` at the root of this crate, embedded. A suite file is a
//! list of `[[case]]` tables; see that file for the fields.

use serde::Deserialize;
use water_ssr::{Camera, Scene, SettingsError, Wave};

/// The embedded suite's TOML text.
pub const BUILTIN_SUITE: &str = include_str!("../suite.toml");

/// Loading or using a suite failed.
#[derive(Debug, thiserror::Error)]
pub enum SuiteError {
    /// The text is not a valid suite file.
    #[error("{origin}: {message}")]
    Parse {
        /// Where the text came from (a file name).
        origin: String,
        /// The TOML parser's message, with the line.
        message: String,
    },
    /// The file has no cases.
    #[error("{origin}: no [[case]] tables")]
    Empty {
        /// Where the text came from.
        origin: String,
    },
    /// A case name is unusable (it names output files).
    #[error("{origin}: case name `{name}` must be 1 to 64 characters of a-z, 0-9 and '-'")]
    BadName {
        /// Where the text came from.
        origin: String,
        /// The name.
        name: String,
    },
    /// Two cases share a name.
    #[error("{origin}: case name `{name}` is used twice")]
    Duplicate {
        /// Where the text came from.
        origin: String,
        /// The name.
        name: String,
    },
    /// A case's settings are out of range.
    #[error("case `{case}`: {source}")]
    Invalid {
        /// The case.
        case: String,
        /// What is wrong.
        source: SettingsError,
    },
    /// A requested case does not exist.
    #[error("no case `{name}` in the suite; known: all, {known}")]
    UnknownCase {
        /// The requested name.
        name: String,
        /// The suite's case names, comma separated.
        known: String,
    },
}

/// Camera of a case; near and far planes are the library defaults.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSpec {
    /// Eye position, metres.
    pub eye: [f32; 3],
    /// Point looked at, metres.
    pub target: [f32; 3],
    /// Vertical field of view, degrees.
    #[serde(default = "default_fov")]
    pub fov_y_deg: f32,
}

fn default_fov() -> f32 {
    Camera::default().fov_y_deg
}

/// One Gerstner wave of a case.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaveSpec {
    /// Amplitude, metres.
    pub amplitude: f32,
    /// Wavelength, metres.
    pub wavelength: f32,
    /// Direction, degrees.
    pub direction_deg: f32,
    /// Steepness Q in [0, 1].
    pub steepness: f32,
    /// Phase speed, m/s; deep-water dispersion when absent.
    pub speed: Option<f32>,
}

/// Sun overrides of a case.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SunSpec {
    /// Compass angle, degrees.
    pub azimuth_deg: Option<f32>,
    /// Elevation, degrees.
    pub elevation_deg: Option<f32>,
}

/// One case of the suite.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Unique name (a-z, 0-9, '-'); names the heat-map file.
    pub name: String,
    /// What the case exercises.
    pub description: String,
    /// Animation time, seconds.
    #[serde(default)]
    pub time: f32,
    /// The camera.
    pub camera: CameraSpec,
    /// The waves; empty = flat water.
    pub waves: Vec<WaveSpec>,
    /// Sun overrides.
    #[serde(default)]
    pub sun: SunSpec,
}

impl Case {
    /// The case's camera.
    pub fn camera(&self) -> Camera {
        let c = self.camera;
        Camera { eye: c.eye.into(), target: c.target.into(), fov_y_deg: c.fov_y_deg, ..Camera::default() }
    }

    /// `base` with this case's waves and sun, validated with the camera and time.
    pub fn scene(&self, base: &Scene) -> Result<Scene, SuiteError> {
        let invalid = |source| SuiteError::Invalid { case: self.name.clone(), source };
        let mut scene = base.clone();
        scene.water.waves = self
            .waves
            .iter()
            .map(|w| {
                let deep = Wave::deep_water(w.amplitude, w.wavelength, w.direction_deg, w.steepness);
                Wave { speed: w.speed.unwrap_or(deep.speed), ..deep }
            })
            .collect();
        scene.sun.azimuth_deg = self.sun.azimuth_deg.unwrap_or(scene.sun.azimuth_deg);
        scene.sun.elevation_deg = self.sun.elevation_deg.unwrap_or(scene.sun.elevation_deg);
        scene.validate().map_err(invalid)?;
        self.camera().validate().map_err(invalid)?;
        if !self.time.is_finite() {
            return Err(invalid(SettingsError { field: "time".into(), value: self.time.to_string(), allowed: "must be finite".into() }));
        }
        Ok(scene)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SuiteFile {
    #[serde(default)]
    case: Vec<Case>,
}

/// An ordered list of uniquely named cases.
#[derive(Debug, Clone, PartialEq)]
pub struct Suite {
    /// The cases, in file order.
    pub cases: Vec<Case>,
}

impl Suite {
    /// The embedded suite (`suite.toml`), checked by this crate's tests.
    pub fn builtin() -> Self {
        Self::from_toml(BUILTIN_SUITE, "suite.toml (embedded)").expect("the embedded suite.toml is valid (see the suite tests)")
    }

    /// Parses and checks a suite; `origin` names the text in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, SuiteError> {
        let file: SuiteFile = toml::from_str(text).map_err(|e| SuiteError::Parse { origin: origin.into(), message: e.to_string() })?;
        if file.case.is_empty() {
            return Err(SuiteError::Empty { origin: origin.into() });
        }
        for (i, case) in file.case.iter().enumerate() {
            let ok_char = |c: char| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-';
            if case.name.is_empty() || case.name.len() > 64 || !case.name.chars().all(ok_char) || case.name == "all" {
                return Err(SuiteError::BadName { origin: origin.into(), name: case.name.clone() });
            }
            if file.case[..i].iter().any(|c| c.name == case.name) {
                return Err(SuiteError::Duplicate { origin: origin.into(), name: case.name.clone() });
            }
            case.scene(&Scene::default())?;
        }
        Ok(Self { cases: file.case })
    }

    /// The cases named by `spec`: `all`, or names separated by commas, in the order given.
    pub fn select(&self, spec: &str) -> Result<Vec<&Case>, SuiteError> {
        if spec.trim() == "all" {
            return Ok(self.cases.iter().collect());
        }
        spec.split(',')
            .map(str::trim)
            .map(|name| {
                self.cases.iter().find(|c| c.name == name).ok_or_else(|| SuiteError::UnknownCase {
                    name: name.into(),
                    known: self.cases.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(", "),
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_suite_has_the_required_cases() {
        let suite = Suite::builtin();
        assert!(suite.cases.len() >= 8);
        for word in ["calm", "gentle", "choppy", "grazing", "top-down", "off-screen", "close-up", "far-away", "low-sun"] {
            assert!(suite.cases.iter().any(|c| c.name.contains(word)), "no case named like `{word}`");
        }
        let calm = &suite.select("calm").unwrap()[0];
        assert!(calm.scene(&Scene::default()).unwrap().water.is_flat());
        let low = &suite.select("low-sun").unwrap()[0];
        assert!(low.scene(&Scene::default()).unwrap().sun.elevation_deg < 10.0);
    }

    #[test]
    fn selection_by_name_and_errors() {
        let suite = Suite::builtin();
        let picked = suite.select("top-down, calm").unwrap();
        assert_eq!(picked.iter().map(|c| c.name.as_str()).collect::<Vec<_>>(), ["top-down", "calm"]);
        let err = suite.select("calm,nope").unwrap_err().to_string();
        assert!(err.contains("`nope`") && err.contains("top-down"), "{err}");
    }

    #[test]
    fn bad_files_name_the_problem() {
        let case = |name: &str, extra: &str| {
            format!("[[case]]\nname = \"{name}\"\ndescription = \"d\"\ncamera = {{ eye = [1, 2, 3], target = [0, 0, 0] }}\nwaves = []\n{extra}\n")
        };
        let err = Suite::from_toml(&case("a", "colour = 1"), "x.toml").unwrap_err().to_string();
        assert!(err.starts_with("x.toml:") && err.contains("colour"), "{err}");
        let err = Suite::from_toml(&case("Bad Name", ""), "x.toml").unwrap_err().to_string();
        assert!(err.contains("Bad Name"), "{err}");
        let err = Suite::from_toml(&(case("a", "") + &case("a", "")), "x.toml").unwrap_err().to_string();
        assert!(err.contains("twice"), "{err}");
        let err = Suite::from_toml(&case("a", "sun = { elevation_deg = 95.0 }"), "x.toml").unwrap_err().to_string();
        assert!(err.contains("case `a`") && err.contains("sun.elevation_deg"), "{err}");
        assert!(matches!(Suite::from_toml("", "x.toml"), Err(SuiteError::Empty { .. })));
    }
}

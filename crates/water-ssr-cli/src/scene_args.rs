//! Where the scene comes from: the embedded default, optionally changed by flags. Every
//! rendering subcommand flattens [`SceneArgs`], [`CameraArgs`] and [`SsrArgs`] and calls
//! [`SceneArgs::resolve`], so they all accept the same options.

use clap::Args;
use water_ssr::{Camera, Scene, SsrSettings};

use crate::args::{CameraArgs, SsrArgs};

/// Scene options.
#[derive(Args, Debug, Clone, Default)]
pub struct SceneArgs {
    /// Flat water: every wave amplitude zero (a mirror).
    #[arg(long)]
    pub flat: bool,
}

/// A scene with the camera and SSR settings to render it with.
#[derive(Debug, Clone)]
pub struct ResolvedScene {
    /// The scene.
    pub scene: Scene,
    /// The camera, after command-line overrides.
    pub camera: Camera,
    /// SSR settings, after command-line overrides.
    pub ssr: SsrSettings,
}

impl SceneArgs {
    /// Builds the scene, then applies the camera and SSR flags on top.
    pub fn resolve(&self, camera: &CameraArgs, ssr: &SsrArgs) -> anyhow::Result<ResolvedScene> {
        let mut scene = Scene::default();
        if self.flat {
            scene.water = scene.water.flat();
        }
        Ok(ResolvedScene { scene, camera: camera.apply(Camera::default())?, ssr: ssr.apply(SsrSettings::default())? })
    }
}

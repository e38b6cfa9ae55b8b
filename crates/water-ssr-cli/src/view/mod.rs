//! Placeholder while the viewer is being built.

/// Options.
#[derive(clap::Args, Debug, Default)]
pub struct ViewArgs {}

/// Runs the viewer.
pub fn run(_a: ViewArgs) -> anyhow::Result<()> {
    anyhow::bail!("the viewer is not built yet; use `water-ssr render`")
}

//! Placeholder while this subcommand is being built.

/// Options.
#[derive(clap::Args, Debug, Default)]
pub struct SceneCmdArgs {}

/// Runs the subcommand.
pub fn run(_a: SceneCmdArgs) -> anyhow::Result<()> {
    anyhow::bail!("this subcommand is not built yet")
}

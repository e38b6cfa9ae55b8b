//! Placeholder while this subcommand is being built.

/// Options.
#[derive(clap::Args, Debug, Default)]
pub struct CompareArgs {}

/// Runs the subcommand.
pub fn run(_a: CompareArgs) -> anyhow::Result<()> {
    anyhow::bail!("this subcommand is not built yet")
}

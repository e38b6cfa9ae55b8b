//! `water-ssr`: render the SSR water scene to PNG, compare with the reference, benchmark.

mod args;
mod output;
mod render;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Real-time screen-space reflections on water, with wgpu.
#[derive(Parser)]
#[command(name = "water-ssr", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render the scene headless to a PNG file, printing per-pass GPU times.
    Render(render::RenderArgs),
}

/// An error caused by the user's input: reported in one line with exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(a) => render::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            if is_usage(&e) {
                ExitCode::from(2)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}

fn is_usage(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.is::<UsageError>()
            || c.is::<water_ssr::SettingsError>()
            || c.is::<water_ssr::SizeError>()
            || matches!(c.downcast_ref::<water_ssr::RendererError>(), Some(water_ssr::RendererError::Settings(_) | water_ssr::RendererError::Size(_) | water_ssr::RendererError::EmptyMesh))
    })
}

//! `water-ssr`: render the SSR water scene to PNG, compare with the reference, benchmark.

mod args;
mod compare;
mod output;
mod render;
mod scene_args;
mod scene_cmd;
mod view;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Real-time screen-space reflections on water, with wgpu.
#[derive(Parser)]
#[command(name = "water-ssr", version, about, long_about = None)]
struct Cli {
    /// What to do; without one, open the interactive viewer.
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Render the scene headless to a PNG file, printing per-pass GPU times.
    Render(render::RenderArgs),
    /// Open the interactive viewer (the default without a subcommand).
    View(view::ViewArgs),
    /// Render cases with SSR and with the CPU ray-traced reference, and measure the error.
    Compare(compare::CompareArgs),
    /// Scene files: print the default scene as a starting point.
    Scene(scene_cmd::SceneCmdArgs),
}

/// An error caused by the user's input: reported in one line with exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Render(a)) => render::run(a),
        Some(Command::View(a)) => view::run(a),
        Some(Command::Compare(a)) => compare::run(a),
        Some(Command::Scene(a)) => scene_cmd::run(a),
        None => view::run(view::ViewArgs::default()),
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
            || matches!(
                c.downcast_ref::<water_ssr::RendererError>(),
                Some(water_ssr::RendererError::Settings(_) | water_ssr::RendererError::Size(_) | water_ssr::RendererError::EmptyMesh)
            )
    })
}

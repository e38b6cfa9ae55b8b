//! `water-ssr`: render the SSR water scene to PNG, compare with the reference, benchmark.

mod args;
mod bench;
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
    /// Time every method's frame and passes on this GPU, per resolution (table and JSON).
    Bench(bench::BenchArgs),
    /// Scene files: print the default scene as a starting point.
    Scene(scene_cmd::SceneCmdArgs),
}

/// Turns Mesa's implicit `VK_LAYER_MESA_device_select` Vulkan layer off for the commands that
/// open no window, unless the user chose otherwise: it connects to a Wayland display while
/// listing GPUs, which prints `error: XDG_RUNTIME_DIR is invalid or not set` twice on a
/// machine without a desktop session, though nothing failed. The layer only reorders GPUs for
/// windows; wgpu picks the adapter itself.
fn quiet_headless_vulkan() {
    if std::env::var_os("NODEVICE_SELECT").is_none() {
        // Before any thread is started: nothing else reads the environment concurrently.
        std::env::set_var("NODEVICE_SELECT", "1");
    }
}

/// An error caused by the user's input: reported in one line with exit code 2. The viewer's
/// type, so that what the viewer refuses counts as a usage error too.
pub use water_ssr_viewer::UsageError;

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_exit(&e),
    };
    if matches!(cli.command, Some(Command::Render(_) | Command::Compare(_) | Command::Bench(_))) {
        quiet_headless_vulkan();
    }
    let result = match cli.command {
        Some(Command::Render(a)) => render::run(a),
        Some(Command::View(a)) => view::run(a),
        Some(Command::Compare(a)) => compare::run(a),
        Some(Command::Bench(a)) => bench::run(a),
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

/// Help and version go to stdout as clap writes them; a usage error becomes one line on
/// stderr (clap's first line and a pointer to `--help`) and exit code 2.
fn clap_exit(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand) {
        let _ = e.print();
        return if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand { ExitCode::from(2) } else { ExitCode::SUCCESS };
    }
    let text = e.render().to_string();
    let first = text.lines().find(|l| !l.trim().is_empty()).unwrap_or("invalid arguments");
    let first = first.strip_prefix("error: ").unwrap_or(first);
    eprintln!("error: {first} (see `water-ssr --help`)");
    ExitCode::from(2)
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

#[cfg(test)]
mod tests {
    /// clap's own consistency checks (unique names and flags, valid defaults), which a debug
    /// build runs on every parse and a release build never.
    #[test]
    fn the_command_line_definition_is_consistent() {
        use clap::CommandFactory;
        super::Cli::command().debug_assert();
    }
}

//! `raggio`: render and check scene files.

#![forbid(unsafe_code)]

mod check;
mod limits;
mod output;
mod render;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// raggio, a ray tracer that is correct to the last ulp.
///
/// Scenes are TOML files (or JSON with the same schema, by the `.json` extension, or
/// NFF scenes by `.nff`); the format is documented in docs/scene-format.md.
#[derive(Parser, Debug)]
#[command(
    name = "raggio",
    version,
    propagate_version = true,
    after_help = "Examples:\n  raggio render scenes/seed/multiple-objects.toml -o out.png\n  raggio render scenes/seed/resolution.toml -o small.png --width 12 --height 8\n  raggio render scenes/seed/multiple-objects-lit.toml -o lit.exr --samples 64 --seed 7\n  raggio check scenes/seed/single-sphere.toml"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Render a scene to an image (.png, .pfm or .exr, by OUT's extension).
    ///
    /// The image is written to a temporary file beside OUT and renamed into place, so OUT
    /// is never left half-written. A progress bar is shown on a terminal; a last line
    /// reports the time, the rays cast by kind and the speed in Mrays/s.
    Render(render::RenderArgs),
    /// Validate a scene and print a one-screen summary of it.
    Check {
        /// The scene file (.toml, .json, or .nff for an NFF scene).
        scene: PathBuf,
        #[command(flatten)]
        limits: limits::LimitArgs,
    },
}

/// A failure reported as `error: …` with exit code 2.
pub struct Failure(pub String);

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => render::run(&args),
        Command::Check { scene, limits } => check::run(&scene, &limits.limits()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
    }
}

//! `raggio`: render and check scene files.

#![forbid(unsafe_code)]

mod check;
mod output;
mod render;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// raggio, a ray tracer that is correct to the last ulp.
///
/// Scenes are TOML files (or JSON with the same schema, by the `.json` extension); the
/// format is documented in docs/scene-format.md.
#[derive(Parser, Debug)]
#[command(name = "raggio", version, about, long_about = None, propagate_version = true)]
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
        /// The scene file (.toml, or .json).
        scene: PathBuf,
    },
}

/// A failure reported as `error: …` with exit code 2.
pub struct Failure(pub String);

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => render::run(&args),
        Command::Check { scene } => check::run(&scene),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
    }
}

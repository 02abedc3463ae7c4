//! `raggio`: render and check scene files.

#![forbid(unsafe_code)]

mod check;
mod explain;
mod interrupt;
mod limits;
mod output;
mod progress;
mod render;
mod staging;
mod stream;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use stream::{Stream, StreamError};

/// raggio, a ray tracer that is correct to the last ulp.
///
/// Scenes are TOML files (or JSON with the same schema, by the `.json` extension, or
/// NFF scenes by `.nff`); the format is documented in docs/scene-format.md.
#[derive(Parser, Debug)]
#[command(
    name = "raggio",
    version,
    propagate_version = true,
    after_help = "Examples:\n  raggio render scenes/seed/multiple-objects.toml -o out.png\n  raggio render scenes/seed/resolution.toml -o small.png --width 12 --height 8\n  raggio render scenes/seed/multiple-objects-lit.toml -o lit.exr --samples 64 --seed 7\n  raggio check scenes/seed/single-sphere.toml\n  raggio explain scenes/seed/multiple-objects-lit.toml --pixel 40,150 --svg section.svg\n\nExit status:\n  0    done (also when standard output is a pipe closed early, as in `| head`)\n  1    standard output or standard error could not be written\n  2    a bad scene or argument: one line `error: …` on standard error\n  130  interrupted by SIGINT (the process dies by the signal; 143 for SIGTERM)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Render a scene to an image (.png, .pfm or .exr, by OUT's extension).
    ///
    /// OUT is checked before the scene is loaded: a file name with a known extension, in
    /// an existing directory where a file can be created; it must not be the scene
    /// (under any name: a link, `./x`). The image is written
    /// to a temporary file in OUT's directory and then put in place as OUT, so OUT is
    /// never half-written; a symbolic link at OUT is replaced, not written through. On
    /// Linux the temporary file has no name until it is complete, so nothing is left
    /// behind even by SIGKILL (except, when OUT already exists, in the microseconds
    /// between naming it `.raggio-XXXXXX.tmp` and renaming it to OUT). SIGINT or SIGTERM stops the render or the write, leaves OUT as it
    /// was and no temporary file. A progress bar is shown on a terminal; a last line
    /// reports the load and the render time apart, the rays cast by kind and the speed
    /// in Mrays/s.
    Render(render::RenderArgs),
    /// Explain one pixel: the seed's algorithm step by step (the primary ray, every
    /// object's roots, the nearest hit, each light's terms and shadow ray, the secondary
    /// rays), and with --svg the scene's cross-section through the ray.
    ///
    /// One sample, at the pixel centre. Every number is the renderer's own (the shapes'
    /// intersection code, the shadow rays, the materials' terms); the last line is the
    /// renderer's radiance for that sample. What goes beyond the seed and the book's
    /// Whitted materials (the roots of other shapes, area and environment lights, the
    /// path and direct integrators) is tested and found but marked "not explained in
    /// detail". See README.md, "Explaining
    /// one pixel".
    Explain(explain::ExplainArgs),
    /// Validate a scene and print a one-screen summary of it.
    Check {
        /// The scene file (.toml, .json, or .nff for an NFF scene).
        scene: PathBuf,
        #[command(flatten)]
        limits: limits::LimitArgs,
    },
}

/// A failure reported as `error: …` with exit code 2.
#[derive(Debug)]
pub struct Failure(pub String);

/// Why a command stopped before it was done.
pub enum Stop {
    /// A bad scene or argument: `error: …`, exit code 2.
    Failure(Failure),
    /// A standard stream could not be written: exit code 0 or 1 ([`stream`]).
    Stream(StreamError),
    /// SIGINT or SIGTERM: everything is cleaned up; die by the signal ([`interrupt`]).
    Signal(i32),
}

impl From<Failure> for Stop {
    fn from(f: Failure) -> Stop {
        Stop::Failure(f)
    }
}

impl From<StreamError> for Stop {
    fn from(e: StreamError) -> Stop {
        Stop::Stream(e)
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return argument_error(&e),
    };
    let result = match cli.command {
        Command::Render(args) => render::run(&args),
        Command::Check { scene, limits } => check::run(&scene, &limits.limits()),
        Command::Explain(args) => explain::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Stop::Failure(Failure(msg))) => {
            stream::error_line(&msg);
            ExitCode::from(2)
        }
        Err(Stop::Stream(e)) => e.exit(),
        Err(Stop::Signal(signal)) => interrupt::die(signal),
    }
}

/// clap's report of bad arguments (exit code 2, whether or not standard error can take
/// it), or its `--help` and `--version` text, which goes to standard output and fails
/// as any write there does.
fn argument_error(e: &clap::Error) -> ExitCode {
    let printed = e.print();
    let code = u8::try_from(e.exit_code()).unwrap_or(2);
    match printed {
        Err(error) if !e.use_stderr() => StreamError {
            stream: Stream::Stdout,
            error,
        }
        .exit(),
        _ => ExitCode::from(code),
    }
}

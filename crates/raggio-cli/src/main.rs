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

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use stream::{Stream, StreamError};

/// The end of `raggio --help` (before the docs' path, [`docs_help`]).
const AFTER_HELP: &str = "Examples:\n  raggio render scenes/seed/multiple-objects.toml -o out.png\n  raggio render scenes/seed/resolution.toml -o small.png --width 12 --height 8\n  raggio render scenes/seed/multiple-objects-lit.toml -o lit.exr --samples 64 --seed 7\n  raggio check scenes/seed/single-sphere.toml\n  raggio explain scenes/seed/multiple-objects-lit.toml --pixel 40,150 --svg section.svg\n  raggio render - -o - < scene.toml > image.png\n  raggio render scenes/book/textures-image.toml -o renders/ --format jpeg\n\nExit status:\n  0    done (also when standard output is a pipe closed early, as in `| head`)\n  1    standard output or standard error could not be written\n  2    a bad scene or argument: one line `error: …` on standard error\n  130  interrupted by SIGINT (the process dies by the signal; 143 for SIGTERM)";

/// raggio, a ray tracer that is correct to the last ulp.
///
/// Scenes are TOML files (or JSON with the same schema, by the `.json` extension, or
/// NFF scenes by `.nff`); the format is documented in docs/scene-format.md of the
/// source tree (its full path is at the end of `raggio --help`).
#[derive(Parser, Debug)]
#[command(name = "raggio", version, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Render a scene to an image (.png, .jpg, .pfm or .exr, by OUT's extension or
    /// --format).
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
    /// Print a completion script for SHELL to standard output, e.g.
    /// `raggio completions bash > ~/.local/share/bash-completion/completions/raggio`,
    /// `raggio completions zsh > ~/.zfunc/_raggio`,
    /// `raggio completions fish > ~/.config/fish/completions/raggio.fish`.
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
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
        /// The scene file (.toml, .json, or .nff for an NFF scene); `-` reads a TOML
        /// scene from standard input, as `render` does.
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

/// The root of the source tree this binary was built from, as an absolute path: two
/// levels above this crate's manifest (`crates/raggio-cli`), fixed at build time, so it
/// is right from any directory (and `cargo install --path` keeps the tree it built).
fn source_root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest
        .parent()
        .and_then(Path::parent)
        .unwrap_or(manifest)
        .to_path_buf()
}

/// The lines of `--help` that say where the docs are, and whether they are still there.
fn docs_help() -> String {
    let root = source_root();
    let mut out = String::from("Documentation (in the source tree raggio was built from):");
    for doc in ["README.md", "docs/scene-format.md"] {
        let path = root.join(doc);
        let gone = match path.is_file() {
            true => "",
            false => " (not found: the tree has moved)",
        };
        out += &format!("\n  {}{gone}", path.display());
    }
    out
}

/// The command line as clap knows it, with the docs' path after the help.
fn command() -> clap::Command {
    let help = format!("{}\n\n{}", AFTER_HELP, docs_help());
    Cli::command().after_help(help)
}

fn main() -> ExitCode {
    let parsed = command()
        .try_get_matches()
        .and_then(|mut m| Cli::from_arg_matches_mut(&mut m));
    let cli = match parsed {
        Ok(cli) => cli,
        Err(e) => return argument_error(&e),
    };
    let result = match cli.command {
        Command::Completions { shell } => completions(shell),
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

/// `raggio completions SHELL`: clap_complete's script, written in one piece.
fn completions(shell: clap_complete::Shell) -> Result<(), Stop> {
    let mut script = Vec::new();
    clap_complete::generate(shell, &mut command(), "raggio", &mut script);
    stream::out_bytes(&script)?;
    Ok(())
}

/// clap's report of bad arguments as one line `error: …` (exit code 2, whether or not
/// standard error can take it), or its `--help` and `--version` text, which goes to
/// standard output and fails as any write there does.
fn argument_error(e: &clap::Error) -> ExitCode {
    if e.use_stderr()
        && e.kind() != clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    {
        stream::error_line(&one_line(&e.render().to_string()));
        return ExitCode::from(2);
    }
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

/// clap's error text (`error: MESSAGE`, a blank line, `  tip: …` lines, the usage and
/// `For more information, try '--help'.`) as one line: the message, the tips after `;`,
/// and where help is: `error: unexpected argument '--fromat' found; a similar argument
/// exists: '--format'; see `raggio render --help``.
fn one_line(text: &str) -> String {
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let first = lines.next().unwrap_or_default();
    let mut out = first.strip_prefix("error: ").unwrap_or(first).to_owned();
    // The subcommand's help when the line names one (clap's usage, read below, says
    // which when it is there).
    let mut command = std::env::args()
        .skip(1)
        .find(|a| !a.starts_with('-'))
        .filter(|a| self::command().find_subcommand(a).is_some())
        .map_or_else(|| "raggio".to_owned(), |a| format!("raggio {a}"));
    let mut listed = Vec::new();
    for l in lines {
        if let Some(tip) = l.strip_prefix("tip: ") {
            out += "; ";
            out += tip;
        } else if let Some(usage) = l.strip_prefix("Usage: ") {
            // `raggio render [OPTIONS] …`: the words before the first argument.
            let words: Vec<&str> = usage
                .split_whitespace()
                .take_while(|w| !w.starts_with(['[', '<', '-']))
                .collect();
            if !words.is_empty() {
                command = words.join(" ");
            }
        } else if !l.starts_with("For more information") {
            // The indented list under a message ending in `:` (missing arguments).
            listed.push(l);
        }
    }
    if !listed.is_empty() {
        out = format!("{} {}", out, listed.join(", "));
    }
    format!("{out}; see `{command} --help`")
}

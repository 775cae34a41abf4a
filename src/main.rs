//! `monolayer`: the command-line front end of the suite. This file is the dispatcher: the
//! arguments of each command are in `cli/args.rs`, what each command does in `cli/commands/`,
//! progress reporting in `cli/progress.rs`.

mod cli;

use anyhow::Result;
use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "monolayer",
    version = concat!(env!("CARGO_PKG_VERSION"), " (git ", env!("MONOLAYER_GIT_REV"), ")"),
    about = "3D apicobasal vertex model of epithelial monolayers",
    after_help = "Exit status: 0 success, 1 error, 2 bad command line, 3 a relaxation did not converge (FIRE out of its budget)."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Write a regular (optionally perturbed) honeycomb state file.
    Honeycomb(cli::args::HoneycombArgs),
    /// Generate a disordered (or, at small σ, ordered) initial tissue: line-tension noise with T1s.
    Disorder(cli::args::DisorderArgs),
    /// Print a scene file's scenes as they run (every default filled in) with their cache keys, or
    /// the reference of every scene field (`--reference`, `--schema`).
    Scene(cli::args::SceneArgs),
    /// Run scenes (TOML files) through the run cache, in parallel, and print their observables;
    /// or, with `--plan FILE --index I`, exactly one line of a plan (a cluster task).
    Run(cli::args::RunArgs),
    /// List the runs figures need that the cache lacks, one self-contained line each, by level.
    Plan(cli::args::PlanArgs),
    /// Write a SLURM job array for the runs figures need (plan.txt, array.sbatch, submit.sh).
    Slurm(cli::args::SlurmArgs),
    /// Compute and render a figure (`--list` shows them).
    Figure(cli::args::FigureArgs),
    /// Check the paper's claims 1–11 on a preset's runs and locate the 2D model's rigidity
    /// transition; writes `claims.md` and `claims.json` beside the preset's figures.
    Claims(cli::args::ClaimsArgs),
    /// Run a named hard case (numerical stability scene) and print its JSON report.
    HardCase(cli::args::HardCaseArgs),
    /// Print the energy per term, mean shape indices and max |force| of a state.
    Energy(cli::args::EnergyArgs),
    /// Write a tissue as VTK XML (.vtu, for ParaView, VisIt, VTK): a state file, or the end
    /// state of a cached run named by its scene file or its key.
    Export(cli::args::ExportArgs),
    /// Relax a state with explicit Euler (for a time) or FIRE (to a force tolerance); at fixed
    /// topology unless `--t1` (Euler with the paper's T1 transitions), with line-tension noise
    /// if `--sigma`; a FIRE run out of its budget writes the state it reached and exits 3.
    Relax(cli::args::RelaxArgs),
}

/// A closed stdout (`monolayer figure --list | head -1`) ends the process quietly, as `cat` and
/// ripgrep do, instead of a panic in `println!`: SIGPIPE gets back its default action, which the
/// Rust runtime replaces by "ignore" at start-up.
fn quiet_on_closed_pipe() {
    #[cfg(unix)]
    // SAFETY: called first in `main`, before any thread exists; SIG_DFL is a valid disposition.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// Exit status when a relaxation did not converge (FIRE out of its budget), so that scripts can
/// tell it from other errors (1) and from a bad command line (2, clap's).
const EXIT_NOT_CONVERGED: u8 = 3;

fn main() -> std::process::ExitCode {
    quiet_on_closed_pipe();
    match run(Cli::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            report(&e);
            let not_converged = e.chain().any(|c| {
                matches!(
                    c.downcast_ref::<monolayer::error::DynamicsError>(),
                    Some(monolayer::error::DynamicsError::NotConverged { .. })
                )
            });
            std::process::ExitCode::from(if not_converged { EXIT_NOT_CONVERGED } else { 1 })
        }
    }
}

/// Prints an error and its causes, as anyhow's `{:?}` does but without a backtrace: the errors that
/// reach here are the user's (a bad value, a missing file), and `RUST_BACKTRACE=1`, set for a
/// panic's sake, would bury each under forty frames of the engine's internals.
fn report(e: &anyhow::Error) {
    eprintln!("Error: {e}");
    let causes: Vec<String> = e.chain().skip(1).map(|c| c.to_string()).collect();
    if !causes.is_empty() {
        eprintln!("\nCaused by:");
        for (k, c) in causes.iter().enumerate() {
            if causes.len() == 1 {
                eprintln!("    {c}");
            } else {
                eprintln!("    {k}: {c}");
            }
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Honeycomb(a) => cli::commands::honeycomb(a),
        Command::Disorder(a) => cli::commands::disorder(a),
        Command::Scene(a) => cli::commands::scene(a),
        Command::Run(a) => cli::commands::run(a),
        Command::Plan(a) => cli::commands::plan(a),
        Command::Slurm(a) => cli::commands::slurm(a),
        Command::Figure(a) => cli::commands::figure(a),
        Command::Claims(a) => cli::commands::claims(a),
        Command::HardCase(a) => cli::commands::hard_case(a),
        Command::Energy(a) => cli::commands::energy(a),
        Command::Export(a) => cli::commands::export(a),
        Command::Relax(a) => cli::commands::relax(a),
    }
}

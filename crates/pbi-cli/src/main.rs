//! `pbi`: footbridge vibration under walking people, with pedestrian-bridge interaction.
//!
//! Parse, validate, run, report: each command's arguments and work are in its own module of
//! [`commands`]; the studies themselves are the `pbi-study` library.

mod commands;
mod progress;

use clap::{CommandFactory, Parser, Subcommand};
use commands::{
    check, compare, export, identify, lateral, merge, modes, run, spectrogram, sweep, tmd,
};

#[derive(Parser)]
#[command(
    name = "pbi",
    version,
    about = "Footbridge vibration under walking people, with pedestrian-bridge interaction"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    Export(export::Args),
    Modes(modes::Args),
    Run(run::Args),
    Compare(compare::Args),
    Sweep(sweep::Args),
    Merge(merge::Args),
    Identify(identify::Args),
    Spectrogram(spectrogram::Args),
    Tmd(tmd::Args),
    Check(check::Args),
    Lateral(lateral::Args),
    Completions(Completions),
    Manpage(Manpage),
}

/// Print a completion script for this shell (e.g. `pbi completions bash >
/// ~/.local/share/bash-completion/completions/pbi`).
#[derive(clap::Args)]
struct Completions {
    /// The shell.
    shell: clap_complete::Shell,
}

/// Print the manual page (roff), e.g. `pbi manpage > pbi.1 && man ./pbi.1`.
#[derive(clap::Args)]
struct Manpage {}

fn main() {
    // Rust ignores SIGPIPE, so a closed pipe (`pbi sweep | head`) would make every print panic;
    // with the default action the process ends quietly, as Unix tools do.
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to the default before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let result = match Cli::parse().command {
        Command::Export(args) => export::run(args),
        Command::Modes(args) => modes::run(args),
        Command::Run(args) => run::run(args),
        Command::Compare(args) => compare::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Merge(args) => merge::run(args),
        Command::Identify(args) => identify::run(args),
        Command::Spectrogram(args) => spectrogram::run(args),
        Command::Tmd(args) => tmd::run(args),
        Command::Check(args) => check::run(args),
        Command::Lateral(args) => lateral::run(args),
        Command::Completions(c) => {
            clap_complete::generate(c.shell, &mut Cli::command(), "pbi", &mut std::io::stdout());
            Ok(())
        }
        Command::Manpage(_) => clap_mangen::Man::new(Cli::command())
            .render(&mut std::io::stdout())
            .map_err(Into::into),
    };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

//! `quadctl`: run, inspect and validate quadrotor control scenarios (see the README).
//!
//! Exit status: 0 done; 1 a run diverged (its files are still written); 2 bad input.

mod builtin;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "quadctl",
    version,
    about = "Integral predictive / nonlinear H-infinity control of a quadrotor (Raffo, Ortega & Rubio 2010)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the built-in scenarios.
    Scenarios,
    /// Print a built-in scenario file (start your own from a copy).
    Show {
        /// Built-in scenario name.
        name: String,
    },
}

/// A failure with the exit status it maps to.
struct Failure {
    code: u8,
    message: String,
}

fn bad_input(message: impl Into<String>) -> Failure {
    Failure {
        code: 2,
        message: message.into(),
    }
}

fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Scenarios => {
            for (name, text) in builtin::BUILTIN {
                let description = text
                    .parse::<toml::Table>()
                    .ok()
                    .and_then(|t| t.get("description")?.as_str().map(str::to_string))
                    .unwrap_or_default();
                println!("{name:<12} {description}");
            }
            Ok(())
        }
        Command::Show { name } => match builtin::find(&name) {
            Some(text) => {
                print!("{text}");
                Ok(())
            }
            None => Err(bad_input(format!(
                "no built-in scenario named \"{name}\" (built-in: {})",
                builtin::names()
            ))),
        },
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("quadctl: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}

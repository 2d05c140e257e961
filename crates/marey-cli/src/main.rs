//! `marey`: the command line.
//!
//! `marey demo` prints the lecture's interpolation chapter worked out by the engine: the quiz
//! rotations, lerp against slerp, and a Hermite curve with its velocity. Exit status 0 on
//! success, 1 on a user error with a one-line message.

use clap::{Parser, Subcommand};

mod demo;

/// marey: character-animation kinematics.
#[derive(Parser)]
#[command(name = "marey", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print the built-in demonstration: the lecture's quiz rotations, lerp against slerp as a
    /// table, and a Hermite curve sampled with its velocity.
    Demo,
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Demo => demo::run(&mut std::io::stdout().lock()),
    };
    if let Err(error) = result {
        eprintln!("marey: {error:#}");
        std::process::exit(1);
    }
}

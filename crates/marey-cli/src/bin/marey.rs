//! The `marey` binary: [`marey_cli::main_with_args`] on this process's arguments.

fn main() {
    std::process::exit(marey_cli::main_with_args(std::env::args_os()));
}

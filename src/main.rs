//! The `shoal` command line: the only place that prints or exits.

mod cli;

fn main() {
    std::process::exit(cli::main());
}

//! The `gundamq` command line: a thin layer over the library.

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    // What is still buffered is written here, so its failure is seen too.
    let result = cli::run(args).and_then(|()| std::io::Write::flush(&mut std::io::stdout()).map_err(cli::stdout_error));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if cli::is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            // A closed stderr must not turn the error into a panic.
            let _ = std::io::Write::write_fmt(&mut std::io::stderr(), format_args!("error: {e:#}\n"));
            ExitCode::FAILURE
        }
    }
}

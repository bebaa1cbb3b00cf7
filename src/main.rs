//! The `rotorsim` command-line tool: thin; each subcommand lives in `cli/`.

mod cli;

use clap::{CommandFactory, FromArgMatches};

fn main() -> std::process::ExitCode {
    let argv: Vec<String> = std::env::args().collect();
    if let Some(msg) = rotorsim::io::units::non_finite_argument(&argv) {
        eprintln!("error: {msg}");
        return std::process::ExitCode::from(2);
    }
    let command = command();
    let matches = match command.try_get_matches_from(argv) {
        Ok(m) => m,
        Err(e) => return clap_exit(&e),
    };
    let args = match cli::Cli::from_arg_matches(&matches) {
        Ok(a) => a,
        Err(e) => return clap_exit(&e),
    };
    match cli::run(args) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        // The reader went away (`rotorsim trim | head -1`): stop quietly, as Unix tools do.
        Err(e)
            if e.chain().any(|c| {
                c.downcast_ref::<std::io::Error>()
                    .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            }) =>
        {
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}

/// clap's own exit (a usage error on stderr, or `--help` / `--version` on stdout), except that
/// help or version text that cannot be written says so: clap's `exit` drops that error.
fn clap_exit(e: &clap::Error) -> std::process::ExitCode {
    use std::io::Write as _;
    if e.use_stderr() {
        e.exit();
    }
    let written = e.print().and_then(|()| std::io::stdout().flush());
    match written {
        Ok(()) => std::process::ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(1)),
        // `rotorsim --help | head -1`: quiet, as for the commands' own output.
        Err(io) if io.kind() == std::io::ErrorKind::BrokenPipe => std::process::ExitCode::SUCCESS,
        Err(io) => {
            eprintln!("error: cannot write to stdout: {io}");
            std::process::ExitCode::FAILURE
        }
    }
}

/// The command line, with negative numbers accepted as values on every option that takes one.
fn command() -> clap::Command {
    // Negative numbers are values (`--climb-fpm -500`), not unknown flags, on every option.
    let mut command = cli::Cli::command();
    let names: Vec<String> = command
        .get_subcommands()
        .map(|s| s.get_name().to_string())
        .collect();
    for n in names {
        command = command.mut_subcommand(n, |s| {
            s.mut_args(|a| {
                // Only options that take values (clap refuses the setting on a flag); a list
                // (`--speeds -10,0`) is not one number: let it start with a hyphen.
                if !a.get_action().takes_values() {
                    return a;
                }
                let list = a.get_value_delimiter().is_some();
                a.allow_negative_numbers(true).allow_hyphen_values(list)
            })
        });
    }
    command
}

#[cfg(test)]
mod tests {
    /// clap's own consistency checks (they run in debug builds, where a setting on the wrong
    /// kind of argument panics at start-up).
    #[test]
    fn the_command_line_passes_clap_debug_asserts() {
        super::command().debug_assert();
    }
}

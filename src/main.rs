//! `cspace`: explore and plan in the configuration space of planar robot arms.

/// `println!` for every module of the binary (declared before them, it shadows the standard
/// one): a closed stdout (`cspace check | head -c1`) ends the run quietly with exit 0, as
/// `ripgrep` does, where the standard macro panics (exit 101). Printing happens outside
/// [`cli::output`]'s writing of files, so no temporary file is left by the early exit.
macro_rules! println {
    ($($arg:tt)*) => {{
        use ::std::io::Write as _;
        let mut out = ::std::io::stdout().lock();
        if let Err(e) = ::std::writeln!(out, $($arg)*) {
            $crate::stdout_failed(e);
        }
    }};
}

mod cli;

/// Ends the process after a failed write to stdout: quietly with exit 0 when the reader has
/// gone (a broken pipe), with a message and exit 1 otherwise (a full disk under a redirect).
fn stdout_failed(e: std::io::Error) -> ! {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    eprintln!("error: cannot write to stdout: {e}");
    std::process::exit(i32::from(cli::error::EXIT_FAILURE));
}

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use cli::error::{CliError, EXIT_BAD_INPUT};
use std::process::ExitCode;

/// Explore and plan in the configuration space of planar robot arms.
#[derive(Parser, Debug)]
#[command(name = "cspace", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Does a configuration collide? Per link, which obstacles it touches, by each back end.
    Check(cli::check::CheckArgs),
    /// The collision back ends side by side on random configurations: speed and agreement.
    Compare(cli::compare::CompareArgs),
    /// The C-space and task-space maps: figures, PGM grids and a JSON summary.
    Map(cli::map::MapArgs),
    /// The arm at one configuration: the workspace figure and the three spaces side by side.
    Show(cli::show::ShowArgs),
    /// Plan a path from the scene's start to its goal (PRM, PRM*, lazy PRM, RRT-Connect or grid A*).
    Plan(cli::plan::PlanArgs),
    /// The main job on the seed scene: both maps, a certified PRM plan, the grid reference,
    /// every figure, and a summary table.
    Demo(cli::demo::DemoArgs),
    /// Benchmarks: collision back ends over tree depths, planners in OMPL's benchmark log format.
    Bench(cli::bench::BenchArgs),
    /// The original study reproduced: each of its figures at its own settings, the corrected
    /// versions, its argument for PRM measured, and the report study.md.
    Study(cli::study::StudyArgs),
    /// The interactive explorer: draw obstacles, move the arm, watch the C-space live, plan.
    #[cfg(feature = "gui")]
    Explore(cli::explore::ExploreArgs),
}

/// The command line, with negative numbers read as values by every subcommand: `--samples -3`
/// then gets the flag's own message ("invalid value '-3' ...") instead of clap's tip about
/// `-- -3`, which does not apply to options.
fn command() -> clap::Command {
    fn allow_negative_numbers(cmd: clap::Command) -> clap::Command {
        cmd.allow_negative_numbers(true)
            .mut_subcommands(allow_negative_numbers)
    }
    allow_negative_numbers(Cli::command())
}

fn parse() -> Result<Cli, clap::Error> {
    let mut matches = command().try_get_matches()?;
    Cli::from_arg_matches_mut(&mut matches)
}

fn main() -> ExitCode {
    let cli = match parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { EXIT_BAD_INPUT } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    cli::output::install_interrupt_handler();
    cli::output::signal_point("start");
    let result = match cli.command {
        Command::Check(a) => cli::check::run(a),
        Command::Compare(a) => cli::compare::run(a),
        Command::Map(a) => cli::map::run(a),
        Command::Show(a) => cli::show::run(a),
        Command::Plan(a) => cli::plan::run(a),
        Command::Demo(a) => cli::demo::run(a),
        Command::Study(a) => cli::study::run(a),
        #[cfg(feature = "gui")]
        Command::Explore(a) => cli::explore::run(a),
        Command::Bench(a) => cli::bench::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => report(e),
    }
}

fn report(e: CliError) -> ExitCode {
    eprintln!("error: {e}");
    ExitCode::from(e.exit_code())
}

#[cfg(test)]
mod tests {
    use super::command;

    /// Every option that takes a value, in every subcommand: `-3` reaches the option's own
    /// parser (accepted, or refused with that option's message), never clap's "unexpected
    /// argument" with its `-- -3` tip.
    #[test]
    fn every_option_reads_a_negative_number_as_its_value() {
        fn visit(cmd: &clap::Command, path: &mut Vec<String>, checked: &mut usize) {
            let subs: Vec<&clap::Command> = cmd.get_subcommands().collect();
            if !subs.is_empty() {
                for sub in subs {
                    path.push(sub.get_name().to_string());
                    visit(sub, path, checked);
                    path.pop();
                }
                return;
            }
            for arg in cmd.get_arguments() {
                let Some(long) = arg.get_long() else { continue };
                if !arg.get_action().takes_values() {
                    continue;
                }
                let mut argv = vec!["cspace".to_string()];
                argv.extend(path.iter().cloned());
                argv.push(format!("--{long}"));
                argv.push("-3".to_string());
                if let Err(e) = command().try_get_matches_from(&argv) {
                    let text = e.to_string();
                    assert!(
                        !text.contains("tip: to pass")
                            && e.kind() != clap::error::ErrorKind::UnknownArgument,
                        "{}: {text}",
                        argv.join(" ")
                    );
                }
                *checked += 1;
            }
        }
        let mut checked = 0;
        visit(&command(), &mut Vec::new(), &mut checked);
        assert!(checked > 30, "only {checked} options visited");
    }
}

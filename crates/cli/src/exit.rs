//! How `glider-range` ends: its exit codes, its error output (text, or one JSON object for
//! scripts with `--errors json`), and standard output that fails without a panic.
//!
//! | code | meaning |
//! |---|---|
//! | 0 | success (also when the reader of standard output closed it early, `… \| head`) |
//! | 1 | bad input: a file, spec, plan, episode or value that cannot be used, an infeasible mission, an outside planner that failed |
//! | 2 | usage: an unknown command or option, a missing or malformed argument (clap's), options that cannot go together |
//! | 3 | a mission violation the command was asked to fail on (`bench --fail-on-violation`, the strict presets) |
//! | 70 | internal error: a bug (a panic), reported as such (EX_SOFTWARE) |
//! | 74 | output error: an output directory that cannot be made, writing a file or standard output failed, a full disk say (EX_IOERR) |
//!
//! `println!` panics when standard output is closed or full, so the commands print with
//! [`outln!`] and [`out!`], which return the failure as an error instead: a closed pipe
//! ends the command quietly with 0, as `rg` and `git log` do, and any other write error is
//! code 74 naming standard output.

use std::io::ErrorKind;

/// Prints a line to standard output, or returns from the enclosing function with the
/// write's error (see the module doc).
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($arg)*).map_err($crate::exit::stdout_error)?
    }};
}

/// [`outln!`] without the newline.
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout(), $($arg)*).map_err($crate::exit::stdout_error)?
    }};
}

pub(crate) use {out, outln};

/// Standard output's reader went away: no one is left to tell, so the command ends with 0.
#[derive(Debug, thiserror::Error)]
#[error("standard output was closed")]
pub struct StdoutClosed;

/// Writing to standard output failed otherwise.
#[derive(Debug, thiserror::Error)]
#[error("writing to standard output: {0}")]
pub struct StdoutFailed(std::io::Error);

/// Options that cannot be used together, or a value a command cannot take, found after
/// clap has parsed them (code 2, as clap's own).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// A file or directory the command was to write could not be made (code 74).
#[derive(Debug, thiserror::Error)]
#[error("creating {path}: {error}")]
pub struct OutputFailed {
    path: String,
    error: std::io::Error,
}

/// Creates an output directory (and its parents): failing is an output error, code 74,
/// naming the path.
pub fn create_out_dir(path: &std::path::Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(path).map_err(|error| {
        OutputFailed {
            path: path.display().to_string(),
            error,
        }
        .into()
    })
}

/// A mission violated what the command was asked to hold it to (code 3).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct MissionViolation(pub String);

/// Turns a write error on standard output into the command's error.
pub fn stdout_error(e: std::io::Error) -> anyhow::Error {
    if e.kind() == ErrorKind::BrokenPipe {
        StdoutClosed.into()
    } else {
        StdoutFailed(e).into()
    }
}

/// What an error is, by the table above.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Closed,
    Input,
    Usage,
    Violation,
    Internal,
    Output,
}

impl Kind {
    /// The exit code.
    pub fn code(self) -> u8 {
        match self {
            Kind::Closed => 0,
            Kind::Input => 1,
            Kind::Usage => 2,
            Kind::Violation => 3,
            Kind::Internal => 70,
            Kind::Output => 74,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Kind::Closed => "closed",
            Kind::Input => "input",
            Kind::Usage => "usage",
            Kind::Violation => "violation",
            Kind::Internal => "internal",
            Kind::Output => "output",
        }
    }
}

/// The kind of a command's error: a closed or failed standard output, a violation, a
/// write that ran out of room, else bad input.
pub fn kind(e: &anyhow::Error) -> Kind {
    for cause in e.chain() {
        if cause.is::<StdoutClosed>() {
            return Kind::Closed;
        }
        if cause.is::<StdoutFailed>() || cause.is::<OutputFailed>() {
            return Kind::Output;
        }
        if cause.is::<UsageError>() {
            return Kind::Usage;
        }
        if cause.is::<MissionViolation>() {
            return Kind::Violation;
        }
        if let Some(io) = cause.downcast_ref::<std::io::Error>()
            && matches!(
                io.kind(),
                ErrorKind::StorageFull | ErrorKind::QuotaExceeded | ErrorKind::FileTooLarge | ErrorKind::WriteZero
            )
        {
            return Kind::Output;
        }
    }
    Kind::Input
}

/// How errors are printed on standard error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum ErrorFormat {
    /// `Error: …` and a `caused by: …` line per cause.
    #[default]
    Text,
    /// One line of JSON: `{"error":{"code":1,"kind":"input","message":…,"causes":[…]}}`.
    Json,
}

/// Prints an error of `kind` (nothing for a closed standard output) and gives its code.
pub fn report(kind: Kind, message: &str, causes: &[String], format: ErrorFormat) -> u8 {
    if kind == Kind::Closed {
        return kind.code();
    }
    match format {
        ErrorFormat::Text => {
            eprintln!("Error: {message}");
            for cause in causes {
                eprintln!("  caused by: {cause}");
            }
        }
        ErrorFormat::Json => {
            let v = serde_json::json!({"error": {
                "code": kind.code(), "kind": kind.name(), "message": message, "causes": causes,
            }});
            eprintln!("{v}");
        }
    }
    kind.code()
}

/// The error format asked for on the command line, read before clap parses it (a usage
/// error must be reported in it too).
pub fn requested_format(args: &[String]) -> ErrorFormat {
    let json =
        args.windows(2).any(|w| w[0] == "--errors" && w[1] == "json") || args.iter().any(|a| a == "--errors=json");
    if json { ErrorFormat::Json } else { ErrorFormat::Text }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_are_classified_through_their_causes() {
        let closed = stdout_error(std::io::Error::from(ErrorKind::BrokenPipe));
        assert_eq!(kind(&closed.context("printing the planners")), Kind::Closed);
        let full = stdout_error(std::io::Error::from(ErrorKind::StorageFull));
        assert_eq!(kind(&full), Kind::Output);
        let file = anyhow::Error::from(std::io::Error::from(ErrorKind::StorageFull)).context("writing out/result.json");
        assert_eq!(kind(&file), Kind::Output);
        assert_eq!(kind(&MissionViolation("2 missions".into()).into()), Kind::Violation);
        assert_eq!(kind(&anyhow::anyhow!("`atlantis` is not an episode")), Kind::Input);
        let missing = anyhow::Error::from(std::io::Error::from(ErrorKind::NotFound)).context("reading plan.json");
        assert_eq!(kind(&missing), Kind::Input, "a missing input file is bad input");
    }

    #[test]
    fn the_format_is_read_in_both_spellings() {
        let args = |s: &str| s.split(' ').map(str::to_owned).collect::<Vec<_>>();
        assert_eq!(
            requested_format(&args("glider-range --errors json run")),
            ErrorFormat::Json
        );
        assert_eq!(
            requested_format(&args("glider-range run --errors=json")),
            ErrorFormat::Json
        );
        assert_eq!(
            requested_format(&args("glider-range run --errors text")),
            ErrorFormat::Text
        );
    }
}

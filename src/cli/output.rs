//! Everything the CLI prints goes through here, so that a broken standard
//! output (a closed pipe, a full disk) never aborts a command.
//!
//! `println!` panics when stdout cannot be written ("failed printing to
//! stdout", exit status 101), and a command that prints before it writes its
//! results would lose them. Instead, `out!` and `outln!` write to stdout and, on the first error, remember it
//! and drop every later message: the command runs to its end and writes its
//! files regardless. `main` then calls [`finish`]: a closed pipe (the reader
//! stopped reading, as `tribobed run x | head` does) ends quietly, any other
//! error is reported on stderr with exit status 1. Messages for stderr go
//! through [`warn`], which never panics either.

use std::fmt;
use std::io::{self, Write};
use std::sync::Mutex;

/// The first error writing stdout (later messages are dropped).
static FAILED: Mutex<Option<io::Error>> = Mutex::new(None);

/// Writes a message to stdout (flushed); never panics.
pub fn print(args: fmt::Arguments<'_>) {
    let mut failed = FAILED.lock().unwrap_or_else(|p| p.into_inner());
    if failed.is_some() {
        return;
    }
    let mut out = io::stdout().lock();
    if let Err(e) = out.write_fmt(args).and_then(|()| out.flush()) {
        *failed = Some(e);
    }
}

/// Writes a line to stderr; never panics (a broken stderr is ignored: there is
/// nowhere left to report it).
pub fn warn(args: fmt::Arguments<'_>) {
    let mut err = io::stderr().lock();
    let _ = err.write_fmt(args).and_then(|()| err.write_all(b"\n"));
}

/// How writing stdout went.
#[derive(Debug)]
pub enum Stdout {
    /// Every message was written.
    Written,
    /// The reader closed the pipe: later messages were dropped (not an error,
    /// as for any filter in a pipeline).
    Closed,
    /// Writing failed otherwise (e.g. "No space left on device").
    Failed(io::Error),
}

/// Flushes stdout and says how writing it went.
pub fn finish() -> Stdout {
    let mut failed = FAILED.lock().unwrap_or_else(|p| p.into_inner());
    if failed.is_none() {
        if let Err(e) = io::stdout().lock().flush() {
            *failed = Some(e);
        }
    }
    match failed.take() {
        None => Stdout::Written,
        Some(e) if e.kind() == io::ErrorKind::BrokenPipe => Stdout::Closed,
        Some(e) => Stdout::Failed(e),
    }
}

/// `print!` through [`print`]: never panics on a broken stdout.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::cli::output::print(format_args!($($arg)*))
    };
}

/// `println!` through [`print`]: never panics on a broken stdout.
macro_rules! outln {
    () => {
        $crate::cli::output::print(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::cli::output::print(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// `eprintln!` through [`warn`]: never panics on a broken stderr.
macro_rules! warnln {
    ($($arg:tt)*) => {
        $crate::cli::output::warn(format_args!($($arg)*))
    };
}

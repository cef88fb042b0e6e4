//! Everything a command prints goes through [`Output`]: results to standard
//! output, messages to standard error, and the typed [`ExitCode`].
//!
//! Two promises live here. Writing never panics: a closed pipe
//! (`oscillate solve | head -1`) ends the command quietly with exit code
//! 141, and any other write error (a full disk, or standard output closed
//! before the command started, `>&-`) is one line on stderr and exit code
//! 2. And nothing a user typed reaches a terminal raw: messages
//! are passed through [`escape_keeping_lines`], JSON strings through
//! [`safe_json`], so control characters and bidirectional overrides are
//! shown as escapes.

use oscillate::render::error::InputError;
use oscillate::render::safe_json;
use oscillate::syntax::diagnostic::{self, escape_keeping_lines};
use oscillate::syntax::ParseError;
use std::io::{self, Write};
use std::sync::atomic::{AtomicBool, Ordering};

/// Whether standard output was closed when the process started (`>&-`).
/// Rust's runtime reopens a closed standard descriptor (0, 1 or 2) on
/// /dev/null before `main`, so that no file opened later takes its number:
/// with standard error closed (`2>&-`), `grade --out report.csv` would
/// otherwise open the report as descriptor 2 and write every warning into
/// it. After that every write succeeds and the output vanishes, which is
/// right for standard error (the exit status still tells a failure) but
/// not for standard output, whose output is the command's result. So the
/// descriptors are looked at before that, by [`look_at_descriptors`] from
/// the program's `.init_array`.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Whether standard input was closed when the process started (`<&-`): it
/// reads as /dev/null afterwards, as empty, and [`stdin_closed`] lets a
/// command that reads `-` say why instead.
static STDIN_CLOSED: AtomicBool = AtomicBool::new(false);

/// Whether standard input was closed when the process started (`<&-`),
/// before the runtime put /dev/null there.
pub fn stdin_closed() -> bool {
    STDIN_CLOSED.load(Ordering::Relaxed)
}

/// Records whether descriptors 0 and 1 are open. Runs before `main`.
#[cfg(target_os = "linux")]
extern "C" fn look_at_descriptors() {
    let closed = |fd| {
        // SAFETY: the descriptor is only borrowed for one F_GETFD, which
        // reads its flags and fails (EBADF) exactly when it is not open.
        let fd = unsafe { rustix::fd::BorrowedFd::borrow_raw(fd) };
        rustix::io::fcntl_getfd(fd).is_err()
    };
    STDIN_CLOSED.store(closed(0), Ordering::Relaxed);
    STDOUT_CLOSED.store(closed(1), Ordering::Relaxed);
}

/// The loader runs the functions of `.init_array` before `main`, and so
/// before Rust's runtime sanitises the standard descriptors.
#[cfg(target_os = "linux")]
#[used]
#[link_section = ".init_array"]
static LOOK_AT_DESCRIPTORS: extern "C" fn() = look_at_descriptors;

/// The process exit code, the same for every command.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExitCode {
    /// 0: the command did what was asked (and a checked answer is right).
    Success,
    /// 1: a checked answer is wrong (`check`) or an identity fails
    /// (`identities`).
    Wrong,
    /// 2: the command could not run as asked: its input is bad (it does not
    /// parse, a file is missing, a value is out of range) or its output
    /// cannot be written. The reason is on stderr.
    BadInput,
    /// 141 (128 + SIGPIPE): the reader of standard output went away, as
    /// `head -1` does. This is the status a shell reports for programs that
    /// die of SIGPIPE (`yes | head -1`), so pipelines with `pipefail` see
    /// the same thing from this program as from any other; nothing is
    /// printed.
    OutputClosed,
}

impl ExitCode {
    /// The number the process exits with.
    pub fn code(self) -> i32 {
        match self {
            ExitCode::Success => 0,
            ExitCode::Wrong => 1,
            ExitCode::BadInput => 2,
            ExitCode::OutputClosed => 141,
        }
    }

    /// `Success` when `ok`, else `Wrong`.
    pub fn verdict(ok: bool) -> ExitCode {
        if ok {
            ExitCode::Success
        } else {
            ExitCode::Wrong
        }
    }
}

/// Output formats shared by the commands that print one result.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// For a person in a terminal.
    Text,
    /// Machine-readable JSON.
    Json,
}

/// Standard output and standard error for one command. The first error
/// writing standard output is remembered and later writes are skipped;
/// [`Output::finish`] turns it into the exit code.
pub struct Output {
    stdout: io::BufWriter<io::StdoutLock<'static>>,
    failed: Option<io::Error>,
    /// Every warning given so far, for a report that carries them too
    /// (`grade --format json`'s `warnings`).
    warned: Vec<String>,
}

impl Output {
    /// Standard output (buffered) and standard error.
    pub fn new() -> Output {
        Output {
            stdout: io::BufWriter::new(io::stdout().lock()),
            failed: None,
            warned: Vec::new(),
        }
    }

    /// Writes `text` to standard output as it is (a result: CSV, LaTeX, a
    /// table). Text that comes from input is escaped by whoever built it.
    pub fn print(&mut self, text: &str) {
        let _ = self.write_all(text.as_bytes());
    }

    /// Writes `text` to standard output with unsafe characters escaped
    /// (line breaks kept): for text meant for a terminal that may quote
    /// input, such as an exercise's statement.
    pub fn print_text(&mut self, text: &str) {
        self.print(&escape_keeping_lines(text));
    }

    /// Prints a value as indented JSON with a trailing newline, every
    /// string escaped ([`safe_json`]).
    pub fn json<T: serde::Serialize + ?Sized>(&mut self, value: &T) {
        let text = safe_json::pretty(value) + "\n";
        self.print(&text);
    }

    /// Writes a message to standard error, escaped (line breaks kept), with
    /// a newline. Errors writing standard error are ignored: there is
    /// nowhere left to report them.
    pub fn note(&mut self, message: &str) {
        // Whatever was printed so far goes first, so that a message appears
        // after the output it follows when both streams are one terminal.
        let _ = self.flush();
        let mut stderr = io::stderr().lock();
        let _ = writeln!(stderr, "{}", escape_keeping_lines(message));
    }

    /// `warning: <message>` on standard error.
    pub fn warn(&mut self, message: &str) {
        self.note(&format!("warning: {message}"));
        self.warned.push(message.to_string());
    }

    /// The warnings given so far, in order, without their `warning: `.
    pub fn warnings(&self) -> &[String] {
        &self.warned
    }

    /// `error: <message>` on standard error.
    pub fn error(&mut self, message: &str) {
        self.note(&format!("error: {message}"));
    }

    /// Reports a parse error of `source` (given as `what`): the caret
    /// diagnostic on stderr, and with JSON output also `{"error": …}` on
    /// stdout. Returns [`ExitCode::BadInput`].
    pub fn parse_failure(
        &mut self,
        what: &str,
        source: &str,
        error: &ParseError,
        format: Format,
    ) -> ExitCode {
        self.note(&format!("{what}:\n{}", diagnostic::render(source, error)));
        if format == Format::Json {
            self.json(&serde_json::json!({
                "error": {
                    "message": error.to_string(),
                    "start": error.span.start,
                    "end": error.span.end,
                    "input": what,
                }
            }));
        }
        ExitCode::BadInput
    }

    /// Reports a plain error (no span): stderr, and `{"error": …}` on stdout
    /// with JSON output. Returns [`ExitCode::BadInput`].
    pub fn failure(&mut self, message: &str, format: Format) -> ExitCode {
        self.error(message);
        if format == Format::Json {
            self.json(&serde_json::json!({ "error": { "message": message } }));
        }
        ExitCode::BadInput
    }

    /// Reports bad input as an [`InputError`] (the type the request
    /// functions shared with the web server return): its rendering on
    /// stderr (the caret diagnostic for a parse error), and with JSON output
    /// its `{"error": …}` on stdout. Returns [`ExitCode::BadInput`].
    pub fn input_failure(&mut self, error: &InputError, format: Format) -> ExitCode {
        self.note(&error.text());
        if format == Format::Json {
            self.json(&error.json());
        }
        ExitCode::BadInput
    }

    /// Flushes standard output and decides the exit code: `code` when every
    /// write succeeded, [`ExitCode::OutputClosed`] (silently) when the reader
    /// closed the pipe, else one line on stderr and [`ExitCode::BadInput`].
    pub fn finish(mut self, code: ExitCode) -> ExitCode {
        let _ = self.flush();
        match self.failed.take() {
            None => code,
            Some(e) if e.kind() == io::ErrorKind::BrokenPipe => ExitCode::OutputClosed,
            Some(e) => {
                let mut stderr = io::stderr().lock();
                let _ = writeln!(stderr, "error: cannot write to standard output: {e}");
                ExitCode::BadInput
            }
        }
    }

    /// Refuses the first write of any bytes to a standard output that was
    /// closed when the command started ([`STDOUT_CLOSED`]): otherwise they
    /// would go to /dev/null and the command would exit 0.
    fn refuse_if_closed(&mut self, buf: &[u8]) -> io::Result<()> {
        if !buf.is_empty() && STDOUT_CLOSED.load(Ordering::Relaxed) {
            return self.remember(Err(io::Error::other("it is closed")));
        }
        Ok(())
    }

    fn remember<T>(&mut self, result: io::Result<T>) -> io::Result<T> {
        if let Err(e) = &result {
            if self.failed.is_none() {
                self.failed = Some(io::Error::new(e.kind(), e.to_string()));
            }
        }
        result
    }
}

/// Standard output as a writer, for commands that stream (`grade`). Errors
/// are returned to the caller and remembered for [`Output::finish`].
impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if self.failed.is_some() {
            return Err(io::Error::other("standard output has failed"));
        }
        self.refuse_if_closed(buf)?;
        let result = self.stdout.write(buf);
        self.remember(result)
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        if self.failed.is_some() {
            return Err(io::Error::other("standard output has failed"));
        }
        self.refuse_if_closed(buf)?;
        let result = self.stdout.write_all(buf);
        self.remember(result)
    }

    fn flush(&mut self) -> io::Result<()> {
        if self.failed.is_some() {
            return Ok(());
        }
        let result = self.stdout.flush();
        self.remember(result)
    }
}

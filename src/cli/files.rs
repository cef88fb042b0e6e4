//! Reading exercise files and submissions, and writing reports safely.
//!
//! What writing a report (`--out FILE`) guarantees:
//!
//! - `-` is standard output.
//! - A path that is an input of the run (the submissions or an exercise
//!   file, compared by device and inode, so links and `./` spellings are
//!   caught) is refused before anything is read or written.
//! - A path that is not a regular file (`/dev/null`, a FIFO, a terminal), or
//!   that names a file descriptor (`/dev/stdout`, `/dev/fd/N`,
//!   `/proc/self/fd/N`), is opened and written in place, appending to a
//!   regular file behind it: it is never replaced, so `/dev/null` stays
//!   `/dev/null` even when the program runs as root.
//! - Any other path is replaced atomically: the report is written to an
//!   unnamed temporary file in the same directory (Linux `O_TMPFILE`), which
//!   gets a name only when it is complete and synced, and is then renamed
//!   over the target (through symlinks: the link stays a link). A reader
//!   never sees half a report; a failed write leaves the previous report as
//!   it was; a run killed at any moment, even by SIGKILL, leaves no
//!   temporary file, except in the microseconds between naming the finished
//!   file and renaming it (a `.NAME.PID.tmp` beside the target). Where
//!   `O_TMPFILE` is not available the temporary file is named from the
//!   start and removed on every error path, but a kill can leave it.

use oscillate::grade::exercise::{check_unique_ids, parse_exercise, Exercise};
use oscillate::grade::prepare::{prepare, PreparedExercise};
use std::fs::{self, File, OpenOptions};
use std::io::{self, BufRead, BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use super::encoding::{decode_line, ByteOrder, Utf16};
use oscillate::grade::submission::MAX_RECORD_BYTES;

/// The section's exercises, built into the binary so that `exercises` and
/// `grade` work without the repository at hand.
pub const EMBEDDED: [(&str, &str); 11] = [
    (
        "ex-critical.toml",
        include_str!("../../exercises/ex-critical.toml"),
    ),
    (
        "ex-overdamped.toml",
        include_str!("../../exercises/ex-overdamped.toml"),
    ),
    (
        "ex-pendulum.toml",
        include_str!("../../exercises/ex-pendulum.toml"),
    ),
    (
        "ex-undamped.toml",
        include_str!("../../exercises/ex-undamped.toml"),
    ),
    (
        "ex-underdamped.toml",
        include_str!("../../exercises/ex-underdamped.toml"),
    ),
    ("p1.toml", include_str!("../../exercises/p1.toml")),
    ("p2.toml", include_str!("../../exercises/p2.toml")),
    ("p3.toml", include_str!("../../exercises/p3.toml")),
    ("p4.toml", include_str!("../../exercises/p4.toml")),
    ("p5.toml", include_str!("../../exercises/p5.toml")),
    ("p6.toml", include_str!("../../exercises/p6.toml")),
];

/// The homework set (exercises/homework/): per-student versions of the
/// section's Problems 3-6 and worked examples. Built into the binary too,
/// as the set `@homework`, but not part of the default set, so that a
/// `grade` run without `--exercises` grades the section's exercises alone,
/// as it always has.
pub const HOMEWORK: [(&str, &str); 9] = [
    (
        "hw-critical.toml",
        include_str!("../../exercises/homework/hw-critical.toml"),
    ),
    (
        "hw-overdamped.toml",
        include_str!("../../exercises/homework/hw-overdamped.toml"),
    ),
    (
        "hw-p3.toml",
        include_str!("../../exercises/homework/hw-p3.toml"),
    ),
    (
        "hw-p4.toml",
        include_str!("../../exercises/homework/hw-p4.toml"),
    ),
    (
        "hw-p5.toml",
        include_str!("../../exercises/homework/hw-p5.toml"),
    ),
    (
        "hw-p6.toml",
        include_str!("../../exercises/homework/hw-p6.toml"),
    ),
    (
        "hw-pendulum.toml",
        include_str!("../../exercises/homework/hw-pendulum.toml"),
    ),
    (
        "hw-undamped.toml",
        include_str!("../../exercises/homework/hw-undamped.toml"),
    ),
    (
        "hw-underdamped.toml",
        include_str!("../../exercises/homework/hw-underdamped.toml"),
    ),
];

/// The built-in sets by name: `@section` (the default) and `@homework`.
fn builtin(name: &str) -> Option<Vec<(String, String)>> {
    let (folder, files): (&str, &[(&str, &str)]) = match name {
        "@section" => ("exercises", &EMBEDDED),
        "@homework" => ("exercises/homework", &HOMEWORK),
        _ => return None,
    };
    Some(
        files
            .iter()
            .map(|(n, t)| (format!("{folder}/{n}"), t.to_string()))
            .collect(),
    )
}

/// The built-in set (`@section` or `@homework`) holding the exercise `id`,
/// if one does: what an error about an unknown exercise can point to when
/// the set was not loaded (`hw-p3` without `--exercises @homework`). Every
/// built-in file is named after its exercise's id.
pub fn builtin_set_of(id: &str) -> Option<&'static str> {
    let file = format!("{id}.toml");
    [("@section", &EMBEDDED[..]), ("@homework", &HOMEWORK[..])]
        .into_iter()
        .find(|(_, files)| files.iter().any(|(name, _)| *name == file))
        .map(|(set, _)| set)
}

/// Whether `path` names a built-in set (`@section`, `@homework`) rather than
/// a file.
fn is_builtin(path: &Path) -> bool {
    path.to_string_lossy().starts_with('@')
}

/// The exercise files `paths` name: files as given, and every `*.toml` of
/// a directory in name order (built-in sets, `@homework`, are no files).
pub fn exercise_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    for path in paths {
        if is_builtin(path) {
            continue;
        }
        if path.is_dir() {
            let mut files: Vec<PathBuf> = fs::read_dir(path)
                .map_err(|e| format!("{}: cannot read the directory: {e}", path.display()))?
                .filter_map(|entry| entry.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "toml"))
                // Regular files only (through links): a FIFO or a device
                // named `*.toml` in a directory would block or never end.
                .filter(|p| fs::metadata(p).is_ok_and(|m| m.is_file()))
                .collect();
            files.sort();
            if files.is_empty() {
                return Err(format!(
                    "{}: no .toml exercise files in this directory",
                    path.display()
                ));
            }
            out.extend(files);
        } else {
            out.push(path.clone());
        }
    }
    Ok(out)
}

/// Loads exercises from files and directories and built-in sets
/// (`@section`, `@homework`), or the section's built-in exercises when
/// `paths` is empty.
pub fn load_exercises(paths: &[PathBuf]) -> Result<Vec<Exercise>, String> {
    let mut sources: Vec<(String, String)> = Vec::new();
    if paths.is_empty() {
        sources.extend(builtin("@section").unwrap_or_default());
    }
    for path in paths {
        if is_builtin(path) {
            let name = path.to_string_lossy();
            let set = builtin(&name).ok_or_else(|| {
                format!(
                    "`{name}` is not a built-in set; the sets are @section and @homework (write ./{name} for a file of that name)"
                )
            })?;
            sources.extend(set);
        } else {
            for f in exercise_files(std::slice::from_ref(path))? {
                sources.push((f.display().to_string(), read(&f)?));
            }
        }
    }
    let mut exercises = Vec::with_capacity(sources.len());
    for (name, text) in &sources {
        exercises.push(parse_exercise(name, text).map_err(|e| e.to_string())?);
    }
    check_unique_ids(&exercises).map_err(|e| e.to_string())?;
    Ok(exercises)
}

/// [`load_exercises`], with `seed` (`--seed`) as every exercise's course seed
/// when given, and every part's reference prepared by the library's
/// [`prepare`]: what `grade` grades with, and what `exercises` checks before it
/// shows, keys or hands out anything, so that a file `grade` refuses (a
/// reference that does not parse, an unknown name, a number that is not
/// finite) is refused by every command with the same `file:line` message.
pub fn load_prepared(
    paths: &[PathBuf],
    seed: Option<&str>,
) -> Result<(Vec<Exercise>, Vec<PreparedExercise>), String> {
    let mut exercises = load_exercises(paths)?;
    if let Some(seed) = seed {
        for e in &mut exercises {
            e.seed = Some(seed.to_string());
        }
    }
    let prepared = exercises
        .iter()
        .map(prepare)
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    Ok((exercises, prepared))
}

/// The longest text file [`read`] takes: an exercise file is a few
/// kilobytes, and a path such as `/dev/zero` would otherwise fill memory.
pub const MAX_TEXT_FILE_BYTES: u64 = 4 << 20;

/// Reads a text file (UTF-8, at most [`MAX_TEXT_FILE_BYTES`]), with an error
/// that names it.
pub fn read(path: &Path) -> Result<String, String> {
    let cannot = |e: &dyn std::fmt::Display| format!("{}: cannot read: {e}", path.display());
    let file = File::open(path).map_err(|e| cannot(&e))?;
    if file.metadata().is_ok_and(|m| m.is_dir()) {
        return Err(cannot(&"it is a directory"));
    }
    let mut bytes = Vec::new();
    file.take(MAX_TEXT_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| cannot(&e))?;
    if bytes.len() as u64 > MAX_TEXT_FILE_BYTES {
        return Err(cannot(&format!(
            "it is longer than {} MiB, which no exercise file is",
            MAX_TEXT_FILE_BYTES >> 20
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        cannot(&format!(
            "it is not UTF-8 text (byte {} of it); save it as UTF-8",
            e.utf8_error().valid_up_to() + 1
        ))
    })
}

/// A file's lines, one at a time, without their line breaks, decoded as
/// [`super::encoding`] says: UTF-16 after its byte-order mark, else UTF-8
/// line by line, and a line that is not UTF-8 as Windows-1252 (counted in
/// [`Lines::legacy`], so the command can say so) rather than with its bytes
/// replaced, which could make two students one. A UTF-8 byte-order mark at
/// the start is dropped. A read error ends the lines and is kept in
/// [`Lines::error`].
pub struct Lines {
    reader: BufReader<Box<dyn Read>>,
    buf: Vec<u8>,
    first: bool,
    number: usize,
    /// What ends a line: LF (and a CR before it is dropped by the readers),
    /// or CR alone in a file that has no LF.
    delimiter: u8,
    /// The read error that ended the lines, if one did.
    pub error: Option<io::Error>,
    /// The lines (1-based) that were not UTF-8 and were read as
    /// Windows-1252: the first few, and how many in all.
    pub legacy: (Vec<usize>, usize),
}

impl Lines {
    /// Opens `path` for reading line by line; `-` is standard input (a
    /// class piped in). Standard input closed when the command started
    /// (`<&-`) is an error rather than an empty input: it reads as
    /// /dev/null, and "no rows" would not say why.
    pub fn open(path: &Path) -> Result<Lines, String> {
        let input: Box<dyn Read> = if path.as_os_str() == "-" {
            if super::output::stdin_closed() {
                return Err("-: cannot read: standard input is closed (the command was started with `<&-`); pipe the input in, or give its path".to_string());
            }
            Box::new(io::stdin())
        } else {
            let file =
                File::open(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
            if file.metadata().is_ok_and(|m| m.is_dir()) {
                return Err(format!(
                    "{}: cannot read: it is a directory",
                    path.display()
                ));
            }
            Box::new(file)
        };
        let mut reader = BufReader::with_capacity(1 << 16, input);
        // A UTF-16 byte-order mark: the two bytes are read first (a pipe may
        // give one at a time), then the rest is decoded.
        let mut mark = Vec::with_capacity(2);
        while mark.len() < 2 {
            match reader.fill_buf() {
                Ok([]) => break,
                Ok(bytes) => {
                    let n = (2 - mark.len()).min(bytes.len());
                    if ByteOrder::of_mark(&[mark.as_slice(), &bytes[..n]].concat()).is_none()
                        && !matches!(bytes[0], 0xFF | 0xFE)
                    {
                        break;
                    }
                    mark.extend_from_slice(&bytes[..n]);
                    reader.consume(n);
                }
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(format!("{}: cannot read: {e}", path.display())),
            }
        }
        let reader = match ByteOrder::of_mark(&mark) {
            Some(order) => {
                let decoded: Box<dyn Read> = Box::new(Utf16::new(reader, order));
                BufReader::with_capacity(1 << 16, decoded)
            }
            // One or two bytes taken that are no mark: they go back in front.
            None if !mark.is_empty() => {
                let rest: Box<dyn Read> = Box::new(io::Cursor::new(mark).chain(reader));
                BufReader::with_capacity(1 << 16, rest)
            }
            None => reader,
        };
        let mut reader = reader;
        // Lines ended by CR alone (old Mac exports): a first buffer with a CR
        // that is not its last byte and no LF at all.
        let delimiter = match reader.fill_buf() {
            Ok(bytes)
                if !bytes.contains(&b'\n')
                    && bytes
                        .iter()
                        .position(|&b| b == b'\r')
                        .is_some_and(|i| i + 1 < bytes.len()) =>
            {
                b'\r'
            }
            _ => b'\n',
        };
        Ok(Lines {
            reader,
            buf: Vec::new(),
            first: true,
            number: 0,
            delimiter,
            error: None,
            legacy: (Vec::new(), 0),
        })
    }

    /// The first bytes to come (up to 1 KB, fewer if the input has fewer
    /// ready), as text, without taking them from the lines: to tell CSV from
    /// JSON Lines, for a file or a pipe alike.
    pub fn peek(&mut self) -> Result<String, io::Error> {
        let buf = self.reader.fill_buf()?;
        Ok(String::from_utf8_lossy(&buf[..buf.len().min(1024)]).into_owned())
    }

    /// A warning for the lines read as Windows-1252, if there were any:
    /// `what` names the file.
    pub fn legacy_warning(&self, what: &str) -> Option<String> {
        let (first, count) = &self.legacy;
        if *count == 0 {
            return None;
        }
        let mut listed: Vec<String> = first.iter().map(usize::to_string).collect();
        if *count > first.len() {
            listed.push(format!("and {} more", count - first.len()));
        }
        Some(format!(
            "{what}: {} not UTF-8 and {} read as Windows-1252, the encoding of Excel's \"CSV (Comma delimited)\" (line{} {}); if a name or a sign looks wrong in the report, save the file as \"CSV UTF-8\" and run again",
            if *count == 1 { "a line is" } else { "lines are" },
            if *count == 1 { "was" } else { "were" },
            if *count == 1 { "" } else { "s" },
            listed.join(", "),
        ))
    }
}

/// The most bytes of a line that are kept: one more than the longest
/// record the readers take ([`MAX_RECORD_BYTES`]), so that a longer line is
/// still seen to be too long (an error row) while memory stays bounded by
/// this whatever the input: `/dev/zero` or a file without line breaks is
/// one long line, read through and dropped.
const LINE_CAP: usize = MAX_RECORD_BYTES + 4;

/// Reads one line (up to and including `delimiter`) into `buf`, keeping at
/// most `cap` bytes of it and reading the rest through. Returns how many
/// bytes were read, 0 at the end of the input.
fn read_line_capped(
    reader: &mut impl BufRead,
    buf: &mut Vec<u8>,
    cap: usize,
    delimiter: u8,
) -> io::Result<usize> {
    let mut read = 0;
    loop {
        let available = match reader.fill_buf() {
            Ok(bytes) => bytes,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if available.is_empty() {
            return Ok(read);
        }
        let (line, done) = match available.iter().position(|&b| b == delimiter) {
            Some(i) => (&available[..=i], true),
            None => (available, false),
        };
        let room = cap.saturating_sub(buf.len());
        buf.extend_from_slice(&line[..line.len().min(room)]);
        let n = line.len();
        read += n;
        reader.consume(n);
        if done {
            return Ok(read);
        }
    }
}

/// How many lines read as Windows-1252 a warning lists by number.
const LEGACY_LISTED: usize = 5;

impl Iterator for Lines {
    type Item = String;

    fn next(&mut self) -> Option<String> {
        if self.error.is_some() {
            return None;
        }
        self.buf.clear();
        match read_line_capped(&mut self.reader, &mut self.buf, LINE_CAP, self.delimiter) {
            Ok(0) => None,
            Ok(read) => {
                self.number += 1;
                if read > self.buf.len() {
                    // Cut short: a character cut in two is dropped, so that
                    // the line is not taken for Windows-1252.
                    if let Err(e) = std::str::from_utf8(&self.buf) {
                        if e.error_len().is_none() {
                            self.buf.truncate(e.valid_up_to());
                        }
                    }
                }
                if self.buf.last() == Some(&self.delimiter) {
                    self.buf.pop();
                }
                let (mut text, legacy) = decode_line(std::mem::take(&mut self.buf));
                if legacy {
                    if self.legacy.0.len() < LEGACY_LISTED {
                        self.legacy.0.push(self.number);
                    }
                    self.legacy.1 += 1;
                }
                if std::mem::take(&mut self.first) && text.starts_with('\u{feff}') {
                    text.drain(..'\u{feff}'.len_utf8());
                }
                Some(text)
            }
            Err(e) => {
                self.error = Some(e);
                None
            }
        }
    }
}

/// Where `--out` sends a report.
pub enum Destination {
    /// `-`: standard output.
    Stdout,
    /// A path.
    File(PathBuf),
}

impl Destination {
    /// `-` is standard output; anything else a path.
    pub fn of(path: &Path) -> Destination {
        if path.as_os_str() == "-" {
            Destination::Stdout
        } else {
            Destination::File(path.to_path_buf())
        }
    }
}

/// Refuses an output path that is one of `inputs` (the same file by device
/// and inode, however it is spelt or linked). An input `-` is standard
/// input, which is compared by what it reads: `grade --submissions - --out
/// sub.csv < sub.csv` would replace the submissions with their report.
/// `what` names the output in the message (`--out report.csv`).
pub fn refuse_inputs(out: &Path, inputs: &[PathBuf], what: &str) -> Result<(), String> {
    let Ok(target) = fs::metadata(out) else {
        // Not there yet: it cannot be an input.
        return Ok(());
    };
    if !target.is_file() {
        return Ok(());
    }
    for input in inputs {
        let (read, shown) = if input.as_os_str() == "-" {
            (Path::new("/dev/stdin"), "standard input".to_string())
        } else {
            (input.as_path(), input.display().to_string())
        };
        if fs::metadata(read).is_ok_and(|m| same_file(&m, &target)) {
            return Err(format!(
                "{what} is the input file {shown}; write it somewhere else (nothing was written)",
            ));
        }
    }
    Ok(())
}

#[cfg(unix)]
fn same_file(a: &fs::Metadata, b: &fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    a.dev() == b.dev() && a.ino() == b.ino()
}

#[cfg(not(unix))]
fn same_file(a: &fs::Metadata, b: &fs::Metadata) -> bool {
    a.len() == b.len()
        && a.modified().ok() == b.modified().ok()
        && a.created().ok() == b.created().ok()
}

/// Whether `path` names a file descriptor or a device rather than a file
/// (`/dev/stdout`, `/dev/fd/1`, `/proc/self/fd/1`, `/dev/null`): such a path
/// is written in place even when what is behind it is a regular file (the
/// file a shell redirected standard output to).
fn names_a_descriptor(path: &Path) -> bool {
    path.starts_with("/dev") || path.starts_with("/proc")
}

/// A report file being written (see the module's documentation for what
/// is guaranteed). Write to it, then [`OutFile::commit`]; dropping it
/// without committing leaves the previous file as it was.
pub struct OutFile {
    out: BufWriter<File>,
    shown: PathBuf,
    kind: Kind,
}

enum Kind {
    InPlace,
    /// An unnamed file in the target's directory.
    #[cfg(target_os = "linux")]
    Anonymous {
        target: PathBuf,
    },
    /// A named temporary file, removed unless committed.
    Named {
        temp: PathBuf,
        target: PathBuf,
        committed: bool,
    },
}

impl OutFile {
    /// Starts writing the report `path`.
    pub fn create(path: &Path) -> Result<OutFile, String> {
        OutFile::create_with(path, true)
    }

    /// [`OutFile::create`], with the unnamed temporary file allowed or not
    /// (the tests take the other path too).
    fn create_with(path: &Path, unnamed: bool) -> Result<OutFile, String> {
        let cannot = |e: io::Error| format!("{}: cannot write: {e}", path.display());
        let existing = fs::metadata(path).ok();
        if names_a_descriptor(path) || existing.as_ref().is_some_and(|m| !m.is_file()) {
            let regular = existing.as_ref().is_some_and(fs::Metadata::is_file);
            let file = OpenOptions::new()
                .write(true)
                .append(regular)
                .open(path)
                .map_err(cannot)?;
            return Ok(OutFile {
                out: BufWriter::with_capacity(1 << 16, file),
                shown: path.to_path_buf(),
                kind: Kind::InPlace,
            });
        }
        // The file that will be replaced: through symlinks, so that a link
        // to a report stays a link to the new report.
        let target = match &existing {
            Some(_) => fs::canonicalize(path).map_err(cannot)?,
            None => {
                let name = path
                    .file_name()
                    .ok_or_else(|| format!("{}: cannot write: not a file name", path.display()))?;
                let parent = path
                    .parent()
                    .filter(|p| !p.as_os_str().is_empty())
                    .unwrap_or(Path::new("."));
                fs::canonicalize(parent).map_err(cannot)?.join(name)
            }
        };
        let dir = target.parent().unwrap_or(Path::new("/")).to_path_buf();
        let (file, kind) = match anonymous(&dir).filter(|_| unnamed) {
            Some(file) => (file, anonymous_kind(target)),
            None => {
                let temp = temp_name(&target);
                let file = OpenOptions::new()
                    .write(true)
                    .create_new(true)
                    .open(&temp)
                    .map_err(cannot)?;
                (
                    file,
                    Kind::Named {
                        temp,
                        target,
                        committed: false,
                    },
                )
            }
        };
        if let Some(m) = &existing {
            // The new report keeps the old one's permissions.
            let _ = file.set_permissions(m.permissions());
        }
        Ok(OutFile {
            out: BufWriter::with_capacity(1 << 16, file),
            shown: path.to_path_buf(),
            kind,
        })
    }

    /// Finishes the report: flushed and synced, then put in place.
    pub fn commit(mut self) -> Result<(), String> {
        let shown = self.shown.clone();
        let cannot = |e: io::Error| format!("{}: cannot write: {e}", shown.display());
        self.out.flush().map_err(cannot)?;
        match &mut self.kind {
            Kind::InPlace => Ok(()),
            #[cfg(target_os = "linux")]
            Kind::Anonymous { target } => {
                let target = target.clone();
                self.out.get_ref().sync_all().map_err(cannot)?;
                let temp = temp_name(&target);
                if link_anonymous(self.out.get_ref(), &temp).is_err() {
                    // No /proc to name the file through: copy it instead.
                    return copy_then_rename(self.out.get_mut(), &temp, &target).map_err(cannot);
                }
                fs::rename(&temp, &target).map_err(|e| {
                    let _ = fs::remove_file(&temp);
                    cannot(e)
                })
            }
            Kind::Named {
                temp,
                target,
                committed,
            } => {
                self.out.get_ref().sync_all().map_err(cannot)?;
                fs::rename(&*temp, &*target).map_err(cannot)?;
                *committed = true;
                Ok(())
            }
        }
    }
}

impl Write for OutFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.out.write(buf)
    }
    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.out.write_all(buf)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

impl Drop for OutFile {
    fn drop(&mut self) {
        if let Kind::Named {
            temp,
            committed: false,
            ..
        } = &self.kind
        {
            let _ = fs::remove_file(temp);
        }
    }
}

/// `.NAME.PID.tmp` beside `target`.
fn temp_name(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "report".to_string());
    target.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

#[cfg(target_os = "linux")]
fn anonymous(dir: &Path) -> Option<File> {
    use rustix::fs::{openat, Mode, OFlags, CWD};
    let fd = openat(
        CWD,
        dir,
        // Read and write, so that the fallback of `commit` can copy it.
        OFlags::RDWR | OFlags::TMPFILE | OFlags::CLOEXEC,
        Mode::from_bits_truncate(0o666),
    )
    .ok()?;
    Some(File::from(fd))
}

#[cfg(not(target_os = "linux"))]
fn anonymous(_dir: &Path) -> Option<File> {
    None
}

#[cfg(target_os = "linux")]
fn anonymous_kind(target: PathBuf) -> Kind {
    Kind::Anonymous { target }
}

#[cfg(not(target_os = "linux"))]
fn anonymous_kind(target: PathBuf) -> Kind {
    // `anonymous` never gives a file here.
    Kind::Named {
        temp: temp_name(&target),
        target,
        committed: false,
    }
}

/// Gives the unnamed file `file` the name `temp`, through its
/// `/proc/self/fd` entry (linking it by descriptor directly needs a
/// privilege).
#[cfg(target_os = "linux")]
fn link_anonymous(file: &File, temp: &Path) -> io::Result<()> {
    use rustix::fs::{linkat, AtFlags, CWD};
    use std::os::fd::AsRawFd;
    let proc_path = format!("/proc/self/fd/{}", file.as_raw_fd());
    linkat(CWD, proc_path.as_str(), CWD, temp, AtFlags::SYMLINK_FOLLOW)?;
    Ok(())
}

/// Copies a finished unnamed file into a named temporary one, then renames
/// that over `target`; the temporary file is removed on any error.
#[cfg(target_os = "linux")]
fn copy_then_rename(file: &mut File, temp: &Path, target: &Path) -> io::Result<()> {
    use std::io::Seek;
    let result = (|| {
        file.rewind()?;
        let mut named = OpenOptions::new().write(true).create_new(true).open(temp)?;
        io::copy(file, &mut named)?;
        named.sync_all()?;
        fs::rename(temp, target)
    })();
    if result.is_err() {
        let _ = fs::remove_file(temp);
    }
    result
}

/// Writes `contents` to `path` as a report is written (see the module's
/// documentation): for files written whole, such as figures.
pub fn write_atomically(path: &Path, contents: &[u8]) -> Result<(), String> {
    let mut file = OutFile::create(path)?;
    file.write_all(contents)
        .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    file.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn both_kinds_of_temporary_file_replace_only_on_commit() {
        for unnamed in [true, false] {
            let dir = tempfile::tempdir().unwrap();
            let report = dir.path().join("report.csv");
            fs::write(&report, "old\n").unwrap();
            // Dropped unfinished: the old report stays, nothing is left.
            let mut file = OutFile::create_with(&report, unnamed).unwrap();
            file.write_all(b"half a rep").unwrap();
            drop(file);
            assert_eq!(fs::read_to_string(&report).unwrap(), "old\n");
            assert_eq!(names(dir.path()), ["report.csv"], "unnamed: {unnamed}");
            // Committed: replaced.
            let mut file = OutFile::create_with(&report, unnamed).unwrap();
            file.write_all(b"new\n").unwrap();
            file.commit().unwrap();
            assert_eq!(fs::read_to_string(&report).unwrap(), "new\n");
            assert_eq!(names(dir.path()), ["report.csv"]);
        }
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn the_copy_fallback_puts_the_whole_file_in_place() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("r.csv");
        let mut file = anonymous(dir.path()).expect("O_TMPFILE on the test's file system");
        file.write_all(b"all of it\n").unwrap();
        copy_then_rename(&mut file, &temp_name(&target), &target).unwrap();
        assert_eq!(fs::read_to_string(&target).unwrap(), "all of it\n");
        assert_eq!(names(dir.path()), ["r.csv"]);
    }
}

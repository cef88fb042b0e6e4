//! The text encodings a class's files come in, decoded to UTF-8 so that no
//! line is lost and no two students are merged.
//!
//! Spreadsheets do not all save UTF-8. Excel's "CSV (Comma delimited)" on
//! Windows writes Windows-1252, where `José` is the bytes `4A 6F 73 E9`;
//! read as UTF-8 with bad bytes replaced, `José` and `Josè` would both
//! become `Jos�`, one student, one's answers replacing the other's. Its
//! "Unicode Text" writes UTF-16 with a byte-order mark, tab-separated.
//!
//! So a file's lines are decoded like this (see [`super::files::Lines`]):
//!
//! - A file that starts with a UTF-16 byte-order mark (`FF FE` or `FE FF`)
//!   is decoded as UTF-16 throughout ([`Utf16`]); an unpaired surrogate
//!   becomes U+FFFD.
//! - Otherwise each line that is valid UTF-8 is taken as it is (a UTF-8
//!   byte-order mark at the start is dropped), and a line that is not is
//!   decoded as Windows-1252 ([`windows_1252`]) and counted, so the command
//!   can say so. Decoding a byte per character can never merge two
//!   different lines into one text: distinct ids stay distinct even when a
//!   file was saved in another single-byte code page (then the names look
//!   wrong, and the warning says how to save the file as UTF-8).
//!
//! A table of 32 characters rather than a crate such as `encoding_rs`: one
//! legacy encoding is decoded, and nothing is encoded; the table is
//! WHATWG's for bytes 80–9F, and bytes A0–FF are U+00A0–U+00FF.

use std::io::{self, Read};

/// Windows-1252's characters for bytes 0x80–0x9F (the five bytes it leaves
/// undefined map to the C1 controls of the same value, as WHATWG's
/// decoder does); every other byte is the Unicode character of its value.
const WINDOWS_1252_HIGH: [char; 32] = [
    '\u{20AC}', '\u{81}', '\u{201A}', '\u{192}', '\u{201E}', '\u{2026}', '\u{2020}', '\u{2021}',
    '\u{2C6}', '\u{2030}', '\u{160}', '\u{2039}', '\u{152}', '\u{8D}', '\u{17D}', '\u{8F}',
    '\u{90}', '\u{2018}', '\u{2019}', '\u{201C}', '\u{201D}', '\u{2022}', '\u{2013}', '\u{2014}',
    '\u{2DC}', '\u{2122}', '\u{161}', '\u{203A}', '\u{153}', '\u{9D}', '\u{17E}', '\u{178}',
];

/// Decodes bytes as Windows-1252: one character per byte, never failing.
pub fn windows_1252(bytes: &[u8]) -> String {
    bytes
        .iter()
        .map(|&b| match b {
            0x80..=0x9F => WINDOWS_1252_HIGH[usize::from(b - 0x80)],
            _ => char::from(b),
        })
        .collect()
}

/// A line's bytes as text: UTF-8 when they are, else Windows-1252, with
/// whether the fallback was taken.
pub fn decode_line(bytes: Vec<u8>) -> (String, bool) {
    match String::from_utf8(bytes) {
        Ok(text) => (text, false),
        Err(e) => (windows_1252(e.as_bytes()), true),
    }
}

/// The byte order of a UTF-16 file, from its byte-order mark.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ByteOrder {
    /// `FF FE`: what Windows writes.
    Little,
    /// `FE FF`.
    Big,
}

impl ByteOrder {
    /// The byte order a file's first bytes announce, if they are a UTF-16
    /// byte-order mark.
    pub fn of_mark(start: &[u8]) -> Option<ByteOrder> {
        match start {
            [0xFF, 0xFE, ..] => Some(ByteOrder::Little),
            [0xFE, 0xFF, ..] => Some(ByteOrder::Big),
            _ => None,
        }
    }
}

/// A reader of UTF-16 text (after its byte-order mark) that gives UTF-8
/// bytes, streaming: a class of any size is decoded a buffer at a time.
pub struct Utf16<R> {
    inner: R,
    order: ByteOrder,
    /// UTF-8 bytes decoded but not yet read.
    ready: Vec<u8>,
    taken: usize,
    /// A high surrogate waiting for its low half.
    high: Option<u16>,
    /// An odd byte left at the end of the last read.
    odd: Option<u8>,
    done: bool,
}

impl<R: Read> Utf16<R> {
    /// Decodes `inner`, which is positioned just after the byte-order mark.
    pub fn new(inner: R, order: ByteOrder) -> Utf16<R> {
        Utf16 {
            inner,
            order,
            ready: Vec::new(),
            taken: 0,
            high: None,
            odd: None,
            done: false,
        }
    }

    fn push(&mut self, c: char) {
        let mut buf = [0u8; 4];
        self.ready
            .extend_from_slice(c.encode_utf8(&mut buf).as_bytes());
    }

    fn unit(&mut self, unit: u16) {
        match (self.high.take(), unit) {
            (Some(high), 0xDC00..=0xDFFF) => {
                let code =
                    0x10000 + ((u32::from(high) - 0xD800) << 10) + (u32::from(unit) - 0xDC00);
                self.push(char::from_u32(code).unwrap_or('\u{FFFD}'));
            }
            (high, _) => {
                if high.is_some() {
                    self.push('\u{FFFD}');
                }
                match unit {
                    0xD800..=0xDBFF => self.high = Some(unit),
                    0xDC00..=0xDFFF => self.push('\u{FFFD}'),
                    _ => self.push(char::from_u32(u32::from(unit)).unwrap_or('\u{FFFD}')),
                }
            }
        }
    }

    /// Decodes the next buffer of input into `ready`.
    fn fill(&mut self) -> io::Result<()> {
        self.ready.clear();
        self.taken = 0;
        let mut raw = [0u8; 1 << 14];
        while self.ready.is_empty() && !self.done {
            let n = self.inner.read(&mut raw)?;
            if n == 0 {
                self.done = true;
                if self.high.take().is_some() || self.odd.take().is_some() {
                    self.push('\u{FFFD}');
                }
                break;
            }
            let mut bytes = &raw[..n];
            if let Some(first) = self.odd.take() {
                let pair = [first, bytes[0]];
                self.unit(self.join(pair));
                bytes = &bytes[1..];
            }
            let mut pairs = bytes.chunks_exact(2);
            for pair in pairs.by_ref() {
                self.unit(self.join([pair[0], pair[1]]));
            }
            self.odd = pairs.remainder().first().copied();
        }
        Ok(())
    }

    fn join(&self, pair: [u8; 2]) -> u16 {
        match self.order {
            ByteOrder::Little => u16::from_le_bytes(pair),
            ByteOrder::Big => u16::from_be_bytes(pair),
        }
    }
}

impl<R: Read> Read for Utf16<R> {
    fn read(&mut self, out: &mut [u8]) -> io::Result<usize> {
        if self.taken == self.ready.len() {
            self.fill()?;
        }
        let n = out.len().min(self.ready.len() - self.taken);
        out[..n].copy_from_slice(&self.ready[self.taken..self.taken + n]);
        self.taken += n;
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_1252_decodes_the_names_and_signs_excel_writes() {
        assert_eq!(windows_1252(b"Jos\xe9"), "José");
        assert_eq!(windows_1252(b"Jos\xe8"), "Josè");
        assert_eq!(windows_1252(b"-5/4 \xb1 sqrt(13)/4"), "-5/4 ± sqrt(13)/4");
        assert_eq!(windows_1252(b"\x80 \x93x\x94 \x96"), "€ “x” –");
        assert_eq!(
            decode_line(b"Jos\xc3\xa9".to_vec()),
            ("José".to_string(), false)
        );
        assert_eq!(decode_line(b"Jos\xe9".to_vec()), ("José".to_string(), true));
    }

    fn utf16(text: &str, order: ByteOrder, chunk: usize) -> String {
        let units: Vec<u16> = text.encode_utf16().collect();
        let bytes: Vec<u8> = units
            .iter()
            .flat_map(|u| match order {
                ByteOrder::Little => u.to_le_bytes(),
                ByteOrder::Big => u.to_be_bytes(),
            })
            .collect();
        // A reader that gives `chunk` bytes at a time, so that pairs and
        // surrogates are split across reads.
        struct Trickle(Vec<u8>, usize, usize);
        impl Read for Trickle {
            fn read(&mut self, out: &mut [u8]) -> io::Result<usize> {
                let n = self.2.min(out.len()).min(self.0.len() - self.1);
                out[..n].copy_from_slice(&self.0[self.1..self.1 + n]);
                self.1 += n;
                Ok(n)
            }
        }
        let mut out = String::new();
        Utf16::new(Trickle(bytes, 0, chunk), order)
            .read_to_string(&mut out)
            .expect("UTF-8 out");
        out
    }

    #[test]
    fn utf16_in_either_order_and_any_split_is_the_same_text() {
        let text = "student\texercise\tpart\tanswer\r\nJosé\tp3\tx\t10 e^(−t/4) 𝑥\r\n";
        for order in [ByteOrder::Little, ByteOrder::Big] {
            for chunk in [1, 2, 3, 7, 4096] {
                assert_eq!(utf16(text, order, chunk), text, "{order:?} {chunk}");
            }
        }
        assert_eq!(
            ByteOrder::of_mark(b"\xff\xfes\x00"),
            Some(ByteOrder::Little)
        );
        assert_eq!(ByteOrder::of_mark(b"\xfe\xff\x00s"), Some(ByteOrder::Big));
        assert_eq!(ByteOrder::of_mark(b"stud"), None);
        // An unpaired surrogate and an odd last byte are U+FFFD, not lost.
        let mut out = String::new();
        Utf16::new(&[0x00, 0xD8, b'a', 0x00, b'b'][..], ByteOrder::Little)
            .read_to_string(&mut out)
            .expect("UTF-8 out");
        assert_eq!(out, "\u{FFFD}a\u{FFFD}");
    }
}

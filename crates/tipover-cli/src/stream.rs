//! IMU samples from CSV text, one line at a time, with every line bounded:
//! the reader behind `tipover monitor`, in the library target so that tests
//! and the fuzz target can call it.
//!
//! The first non-empty line is the header; it must name `t_s,ax,ay,az,gx,gy,gz`
//! and may name `speed_m_s`, `articulation_deg` and `steer_deg`. Every later
//! line is a sample, or a corrupt line (a number that does not parse, a
//! missing field, bytes that are not UTF-8, or more than [`MAX_LINE_BYTES`]):
//! the reader says which, and goes on. Memory stays bounded whatever the
//! input: a line longer than the limit is skipped without being stored.

use std::io::{self, BufRead};

use anyhow::{bail, Context, Result};
use tipover::monitor::Sample;
use tipover::DVec3;

/// The longest line read, bytes, without its line ending (64 KiB: a sample
/// line is under 200 bytes; a header with a few hundred columns fits).
pub const MAX_LINE_BYTES: usize = 64 * 1024;

/// Where each input column is.
#[derive(Debug, Clone)]
pub struct Columns {
    t: usize,
    accel: [usize; 3],
    gyro: [usize; 3],
    speed: Option<usize>,
    articulation: Option<usize>,
    steer: Option<usize>,
}

/// The columns named by a header row.
pub fn columns(header: &str) -> Result<Columns> {
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let find = |n: &str| names.iter().position(|c| *c == n);
    let need = |n: &str| {
        find(n).with_context(|| {
            format!("the header has no `{n}` column; it needs t_s,ax,ay,az,gx,gy,gz (and may have speed_m_s, articulation_deg, steer_deg)")
        })
    };
    Ok(Columns {
        t: need("t_s")?,
        accel: [need("ax")?, need("ay")?, need("az")?],
        gyro: [need("gx")?, need("gy")?, need("gz")?],
        speed: find("speed_m_s"),
        articulation: find("articulation_deg"),
        steer: find("steer_deg"),
    })
}

/// Parse one data line. A number that does not parse is an error naming the
/// column; `nan` and `inf` parse, and the monitor reports them.
pub fn parse_sample(c: &Columns, line: &str) -> Result<Sample> {
    let fields: Vec<&str> = line.split(',').map(str::trim).collect();
    let get = |i: usize, name: &str| -> Result<f64> {
        let text = fields
            .get(i)
            .with_context(|| format!("missing field `{name}`"))?;
        text.parse::<f64>()
            .with_context(|| format!("`{name}` = {text:?} is not a number"))
    };
    let optional = |i: Option<usize>, name: &str| -> Result<Option<f64>> {
        match i {
            Some(i) if fields.get(i).is_some_and(|f| !f.is_empty()) => get(i, name).map(Some),
            _ => Ok(None),
        }
    };
    let v = |ix: [usize; 3], n: [&str; 3]| -> Result<DVec3> {
        Ok(DVec3::new(
            get(ix[0], n[0])?,
            get(ix[1], n[1])?,
            get(ix[2], n[2])?,
        ))
    };
    Ok(Sample {
        t_s: get(c.t, "t_s")?,
        accel_m_s2: v(c.accel, ["ax", "ay", "az"])?,
        gyro_rad_s: v(c.gyro, ["gx", "gy", "gz"])?,
        speed_m_s: optional(c.speed, "speed_m_s")?,
        articulation_rad: optional(c.articulation, "articulation_deg")?.map(f64::to_radians),
        steer_rad: optional(c.steer, "steer_deg")?.map(f64::to_radians),
    })
}

/// One line as read.
#[derive(Debug, PartialEq, Eq)]
enum RawLine {
    /// The line, without its ending.
    Text(String),
    /// Longer than the limit (the length read, bytes).
    TooLong(u64),
    /// Not UTF-8.
    NotUtf8,
}

/// Read one line of at most `max` bytes (without the ending) into `buf`;
/// a longer one is consumed without being kept. `Ok(None)` at the end.
fn read_bounded<R: BufRead>(
    r: &mut R,
    buf: &mut Vec<u8>,
    max: usize,
) -> io::Result<Option<RawLine>> {
    buf.clear();
    let mut length: u64 = 0;
    let mut any = false;
    loop {
        let chunk = match r.fill_buf() {
            Ok(c) => c,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if chunk.is_empty() {
            break;
        }
        any = true;
        let (take, done) = match chunk.iter().position(|&b| b == b'\n') {
            Some(i) => (i + 1, true),
            None => (chunk.len(), false),
        };
        length = length.saturating_add(take as u64);
        // Room for the line, a CR and the LF.
        if length <= max as u64 + 2 {
            buf.extend_from_slice(&chunk[..take]);
        }
        r.consume(take);
        if done {
            break;
        }
    }
    if !any {
        return Ok(None);
    }
    if length > max as u64 + 2 {
        return Ok(Some(RawLine::TooLong(length)));
    }
    if buf.last() == Some(&b'\n') {
        buf.pop();
    }
    if buf.last() == Some(&b'\r') {
        buf.pop();
    }
    if buf.len() > max {
        return Ok(Some(RawLine::TooLong(length)));
    }
    Ok(Some(match std::str::from_utf8(buf) {
        Ok(s) => RawLine::Text(s.to_owned()),
        Err(_) => RawLine::NotUtf8,
    }))
}

/// What the reader found next.
#[derive(Debug)]
pub enum Event {
    /// A sample, from line `line` (1-based).
    Sample {
        /// Line number, from 1.
        line: u64,
        /// The sample.
        sample: Sample,
    },
    /// A line that is not a sample: skipped, with the reason.
    Corrupt {
        /// Line number, from 1.
        line: u64,
        /// Why, for a person.
        reason: String,
    },
}

/// Samples from CSV text, line by line.
#[derive(Debug)]
pub struct SampleReader<R> {
    reader: R,
    buf: Vec<u8>,
    columns: Option<Columns>,
    line: u64,
}

impl<R: BufRead> SampleReader<R> {
    /// A reader of `reader`'s lines.
    pub fn new(reader: R) -> Self {
        Self {
            reader,
            buf: Vec::new(),
            columns: None,
            line: 0,
        }
    }

    /// True once the header has been read.
    pub fn has_header(&self) -> bool {
        self.columns.is_some()
    }

    /// The next sample or corrupt line; `Ok(None)` at the end. An error is
    /// an I/O error or a header that is unreadable or lacks a column.
    pub fn next_event(&mut self) -> Result<Option<Event>> {
        loop {
            let Some(raw) = read_bounded(&mut self.reader, &mut self.buf, MAX_LINE_BYTES)? else {
                return Ok(None);
            };
            self.line += 1;
            let line = self.line;
            let text = match raw {
                RawLine::Text(t) => t,
                RawLine::TooLong(n) => {
                    if self.columns.is_none() {
                        bail!(
                            "line {line}: the header is longer than {MAX_LINE_BYTES} bytes ({n})"
                        );
                    }
                    return Ok(Some(Event::Corrupt {
                        line,
                        reason: format!("{n} bytes, more than the limit of {MAX_LINE_BYTES}"),
                    }));
                }
                RawLine::NotUtf8 => {
                    if self.columns.is_none() {
                        bail!("line {line}: the header is not UTF-8 text");
                    }
                    return Ok(Some(Event::Corrupt {
                        line,
                        reason: "not UTF-8 text".into(),
                    }));
                }
            };
            if text.trim().is_empty() {
                continue;
            }
            let Some(c) = &self.columns else {
                self.columns = Some(columns(&text).with_context(|| format!("line {line}"))?);
                continue;
            };
            return Ok(Some(match parse_sample(c, &text) {
                Ok(sample) => Event::Sample { line, sample },
                Err(e) => Event::Corrupt {
                    line,
                    reason: format!("{e:#}"),
                },
            }));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn events(text: &[u8]) -> Vec<Event> {
        let mut r = SampleReader::new(text);
        let mut out = Vec::new();
        while let Some(e) = r.next_event().unwrap() {
            out.push(e);
        }
        out
    }

    #[test]
    fn a_corrupt_line_is_reported_and_the_next_is_read() {
        let e = events(
            b"t_s,ax,ay,az,gx,gy,gz\n0,0,0,9.8,0,0,0\n0.01,0,zero,9.8,0,0,0\n0.02,0,0,9.8,0,0,0\n",
        );
        assert!(matches!(e[0], Event::Sample { line: 2, .. }));
        match &e[1] {
            Event::Corrupt { line: 3, reason } => assert!(reason.contains("`ay`"), "{reason}"),
            other => panic!("{other:?}"),
        }
        assert!(matches!(e[2], Event::Sample { line: 4, .. }));
    }

    #[test]
    fn a_line_over_the_limit_is_corrupt_and_not_kept() {
        let mut text = b"t_s,ax,ay,az,gx,gy,gz\n".to_vec();
        text.extend(std::iter::repeat_n(b'1', 3 * MAX_LINE_BYTES));
        text.extend(b"\n0,0,0,9.8,0,0,0\n\xff\xfe\n");
        let mut r = SampleReader::new(&text[..]);
        assert!(matches!(
            r.next_event().unwrap(),
            Some(Event::Corrupt { line: 2, .. })
        ));
        assert!(r.buf.capacity() < 2 * MAX_LINE_BYTES);
        assert!(matches!(
            r.next_event().unwrap(),
            Some(Event::Sample { line: 3, .. })
        ));
        assert!(matches!(
            r.next_event().unwrap(),
            Some(Event::Corrupt { line: 4, .. })
        ));
        assert!(r.next_event().unwrap().is_none());
    }

    #[test]
    fn a_line_at_the_limit_is_read() {
        let mut line = b"0,0,0,9.8,0,0,0,".to_vec();
        line.resize(MAX_LINE_BYTES, b'x');
        let mut text = b"t_s,ax,ay,az,gx,gy,gz\n".to_vec();
        text.extend(&line);
        text.extend(b"\r\n");
        text.extend(&line);
        text.push(b'y');
        assert!(matches!(
            events(&text)[..],
            [Event::Sample { .. }, Event::Corrupt { .. }]
        ));
    }

    #[test]
    fn a_header_without_the_columns_is_an_error() {
        let mut r = SampleReader::new(&b"a,b\n1,2\n"[..]);
        assert!(r.next_event().is_err());
    }
}

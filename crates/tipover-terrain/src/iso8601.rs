//! ISO 8601 date-times as GPX writes them (`2024-05-01T10:00:00Z`), read
//! into seconds since 1970. Read a character at a time: any character
//! out of place, ASCII or not, is a time that does not parse, never a
//! slice through the middle of one.

use core::iter::Peekable;
use core::str::Chars;

/// Seconds since 1970-01-01T00:00:00Z of an ISO 8601 date-time in its
/// extended form: `YYYY-MM-DD`, `T` (or a space), `hh:mm:ss`, an optional
/// fraction of up to nine digits (`.` or `,`), and `Z` or a UTC offset
/// `+hh:mm`, `+hhmm` or `+hh` (`-` too); no zone is taken as UTC. The
/// date must exist (no 30 February); a leap second (`:60`) is allowed.
pub fn unix_seconds(s: &str) -> Option<f64> {
    let mut c = s.chars().peekable();
    let y = digits(&mut c, 4)?;
    expect(&mut c, &['-'])?;
    let mo = digits(&mut c, 2)?;
    expect(&mut c, &['-'])?;
    let d = digits(&mut c, 2)?;
    expect(&mut c, &['T', 't', ' '])?;
    let h = digits(&mut c, 2)?;
    expect(&mut c, &[':'])?;
    let mi = digits(&mut c, 2)?;
    expect(&mut c, &[':'])?;
    let se = digits(&mut c, 2)?;
    if !(1..=12).contains(&mo) || !(1..=days_in_month(y, mo)).contains(&d) {
        return None;
    }
    if h > 23 || mi > 59 || se > 60 {
        return None;
    }
    let mut frac = 0.0;
    if c.next_if(|&ch| ch == '.' || ch == ',').is_some() {
        let mut scale = 0.1;
        let mut n = 0;
        while let Some(v) = c
            .next_if(char::is_ascii_digit)
            .and_then(|ch| ch.to_digit(10))
        {
            n += 1;
            if n > 9 {
                return None;
            }
            frac += f64::from(v) * scale;
            scale /= 10.0;
        }
        if n == 0 {
            return None;
        }
    }
    let offset_s = match c.next() {
        None | Some('Z') | Some('z') => 0,
        Some(sign @ ('+' | '-')) => {
            let oh = digits(&mut c, 2)?;
            let colon = c.next_if_eq(&':').is_some();
            let om = match c.peek() {
                Some(_) => digits(&mut c, 2)?,
                None if colon => return None,
                None => 0,
            };
            if oh > 23 || om > 59 {
                return None;
            }
            let sign = if sign == '-' { -1 } else { 1 };
            sign * (oh * 3600 + om * 60)
        }
        Some(_) => return None,
    };
    if c.next().is_some() {
        return None;
    }
    let days = days_from_civil(y, mo, d);
    Some((days * 86_400 + h * 3600 + mi * 60 + se - offset_s) as f64 + frac)
}

/// Exactly `n` ASCII digits as a number.
fn digits(c: &mut Peekable<Chars<'_>>, n: usize) -> Option<i64> {
    let mut v = 0i64;
    for _ in 0..n {
        let d = c.next()?;
        if !d.is_ascii_digit() {
            return None;
        }
        v = 10 * v + i64::from(d.to_digit(10)?);
    }
    Some(v)
}

/// The next character, one of `allowed`.
fn expect(c: &mut Peekable<Chars<'_>>, allowed: &[char]) -> Option<()> {
    c.next().filter(|ch| allowed.contains(ch)).map(|_| ())
}

fn is_leap(y: i64) -> bool {
    (y % 4 == 0 && y % 100 != 0) || y % 400 == 0
}

fn days_in_month(y: i64, m: i64) -> i64 {
    match m {
        2 if is_leap(y) => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

/// Days since 1970-01-01 of a date in the proleptic Gregorian calendar
/// (H. Hinnant's days_from_civil).
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y2 = if m <= 2 { y - 1 } else { y };
    let era = y2.div_euclid(400);
    let yoe = y2 - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Days since 1970 counted a day at a time, an independent route to
    /// the calendar arithmetic.
    fn days_by_counting(y: i64, m: i64, d: i64) -> i64 {
        let mut n = 0;
        for yy in 1970..y {
            n += if is_leap(yy) { 366 } else { 365 };
        }
        for mm in 1..m {
            n += days_in_month(y, mm);
        }
        n + d - 1
    }

    #[test]
    fn the_calendar_agrees_with_counting_days() {
        for y in [1970, 1999, 2000, 2023, 2024, 2100] {
            for m in 1..=12 {
                for d in [1, 15, days_in_month(y, m)] {
                    assert_eq!(
                        days_from_civil(y, m, d),
                        days_by_counting(y, m, d),
                        "{y}-{m}-{d}"
                    );
                }
            }
        }
    }

    // Whole and half seconds are exact in f64.
    #[allow(clippy::float_cmp)]
    #[test]
    fn forms_and_offsets_give_the_same_instant() {
        let t = unix_seconds("2024-05-01T10:00:00Z").unwrap();
        assert_eq!(t, (days_by_counting(2024, 5, 1) * 86_400 + 36_000) as f64);
        for s in [
            "2024-05-01T10:00:00",
            "2024-05-01 10:00:00z",
            "2024-05-01T12:00:00+02:00",
            "2024-05-01T12:00:00+0200",
            "2024-05-01T12:00:00+02",
            "2024-05-01T08:30:00-01:30",
        ] {
            assert_eq!(unix_seconds(s), Some(t), "{s}");
        }
        assert_eq!(unix_seconds("2024-05-01T10:00:00.5Z"), Some(t + 0.5));
        assert_eq!(unix_seconds("2024-05-01T10:00:00,25Z"), Some(t + 0.25));
        assert_eq!(
            unix_seconds("2024-02-29T00:00:00Z").map(|x| x > 0.0),
            Some(true)
        );
    }

    #[test]
    fn anything_out_of_place_is_none() {
        for s in [
            "",
            "noon",
            "2024-05-01",
            "2024-05-01T10:00",
            "2024-13-01T00:00:00Z",
            "2023-02-29T00:00:00Z",
            "2024-04-31T00:00:00Z",
            "2024-05-01T24:00:00Z",
            "2024-05-01T10:00:00.Z",
            "2024-05-01T10:00:00.1234567890Z",
            "2024-05-01T10:00:00+0é00",
            "2024-05-01T10:00:00+é0:00",
            "2024-05-01T10:00:00+02:",
            "2024-05-01T10:00:00+2:00",
            "2024-05-01T10:00:00+24:00",
            "2024-05-01T10:00:00Zé",
            "2024-05-01T10:00:00Z ",
            "2024-05-0é10:00:00Z",
            "２０２４-05-01T10:00:00Z",
            "+2024-05-01T10:00:00Z",
        ] {
            assert_eq!(unix_seconds(s), None, "{s:?}");
        }
    }
}

//! Cell parsing: a number ([`number`]), a time in seconds or ISO-8601 ([`time_cell`],
//! [`parse_iso8601`]) and the calendar arithmetic behind it, each failure a [`LogError`]
//! naming line and column.

use super::LogError;

/// Parse a number cell (trimmed), with a typed error naming line and column.
pub(crate) fn number(text: &str, line: usize, column: &str) -> Result<f64, LogError> {
    let t = text.trim();
    // A decimal comma (`12,5`, from a semicolon- or tab-separated export) is read too.
    let v: f64 = t
        .parse()
        .ok()
        .or_else(|| {
            (t.matches(',').count() == 1 && !t.contains('.'))
                .then(|| t.replace(',', ".").parse().ok())
                .flatten()
        })
        .ok_or_else(|| LogError::BadNumber {
            line,
            column: column.into(),
            text: t.into(),
        })?;
    if !v.is_finite() {
        return Err(LogError::NonFinite {
            line,
            column: column.into(),
            value: v,
        });
    }
    Ok(v)
}

/// A time cell: a number of seconds (times `factor`), or ISO-8601 date-time (absolute, s
/// since 1970 UTC), or a time of day `hh:mm:ss[.f]` (s since midnight). Returns seconds
/// and whether the value is absolute.
pub(crate) fn time_cell(
    text: &str,
    factor: f64,
    line: usize,
    column: &str,
) -> Result<(f64, bool), LogError> {
    let t = text.trim();
    if let Ok(v) = t.parse::<f64>() {
        if !v.is_finite() {
            return Err(LogError::NonFinite {
                line,
                column: column.into(),
                value: v,
            });
        }
        return Ok((v * factor, v * factor > 1.0e8));
    }
    parse_iso8601(t).ok_or_else(|| LogError::BadTime {
        line,
        column: column.into(),
        text: t.into(),
    })
}

/// Days since 1970-01-01 of a proleptic Gregorian date (Howard Hinnant's algorithm).
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = if y >= 0 { y } else { y - 399 } / 400;
    let yoe = y - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// `hh:mm[:ss[.fff]]` → seconds.
fn parse_clock(s: &str) -> Option<f64> {
    let mut parts = s.split(':');
    let h: f64 = parts.next()?.parse().ok()?;
    let m: f64 = parts.next()?.parse().ok()?;
    let sec: f64 = match parts.next() {
        Some(p) => p.parse().ok()?,
        None => 0.0,
    };
    if parts.next().is_some()
        || !(0.0..24.0).contains(&h)
        || !(0.0..60.0).contains(&m)
        || !(0.0..61.0).contains(&sec)
    {
        return None;
    }
    Some(h * 3600.0 + m * 60.0 + sec)
}

/// ISO-8601 date-time (`2025-05-24T10:15:30.25Z`, `…+02:00`, a space for `T`, no zone =
/// UTC) → (seconds since 1970 UTC, true); a bare time of day → (seconds since midnight,
/// false).
pub(crate) fn parse_iso8601(s: &str) -> Option<(f64, bool)> {
    let s = s.trim();
    let Some(tpos) = s.find(['T', 't', ' ']) else {
        return parse_clock(s).map(|v| (v, false));
    };
    let (date, rest) = (&s[..tpos], &s[tpos + 1..]);
    let mut dp = date.split('-');
    let y: i64 = dp.next()?.parse().ok()?;
    let mo: i64 = dp.next()?.parse().ok()?;
    let d: i64 = dp.next()?.parse().ok()?;
    if dp.next().is_some() || !(1..=12).contains(&mo) || !(1..=31).contains(&d) {
        return None;
    }
    // Zone: Z, or ±hh:mm / ±hhmm / ±hh after the clock.
    let (clock, offset_s) = if let Some(c) = rest.strip_suffix(['Z', 'z']) {
        (c, 0.0)
    } else if let Some(p) = rest.rfind(['+', '-']) {
        let (c, z) = (&rest[..p], &rest[p..]);
        let sign = if z.starts_with('-') { -1.0 } else { 1.0 };
        let digits: String = z[1..].chars().filter(|c| *c != ':').collect();
        let (hh, mm) = match digits.len() {
            2 => (digits.parse::<f64>().ok()?, 0.0),
            4 => (
                digits[..2].parse::<f64>().ok()?,
                digits[2..].parse::<f64>().ok()?,
            ),
            _ => return None,
        };
        (c, sign * (hh * 3600.0 + mm * 60.0))
    } else {
        (rest, 0.0)
    };
    let secs = parse_clock(clock)?;
    let days = days_from_civil(y, mo, d) as f64;
    Some((days * 86_400.0 + secs - offset_s, true))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iso8601_parses_zones_and_fractions() {
        let (t, abs) = parse_iso8601("1970-01-02T00:00:01.5Z").unwrap();
        assert!(abs && (t - 86_401.5).abs() < 1e-9);
        let (a, _) = parse_iso8601("2025-05-24T12:15:30+02:00").unwrap();
        let (b, _) = parse_iso8601("2025-05-24T10:15:30Z").unwrap();
        assert_eq!(a, b);
        assert_eq!(parse_iso8601("10:00:01").unwrap(), (36_001.0, false));
        assert!(parse_iso8601("yesterday").is_none());
        // 2000-03-01 is day 11017 since 1970.
        assert_eq!(days_from_civil(2000, 3, 1), 11_017);
    }
}

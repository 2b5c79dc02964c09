//! CF time coordinates: `<unit> since <reference>` with a calendar, converted to Unix
//! seconds (UTC), from which importers subtract the mission epoch.
//!
//! `standard`/`gregorian` is Julian before 1582-10-15 and Gregorian after, as CF and
//! cftime define it; `proleptic_gregorian` and `julian` are one rule throughout. Those
//! three name real instants, so values are converted exactly through Julian day
//! numbers. Model calendars (`noleap`/`365_day`, `all_leap`/`366_day`, `360_day`) are
//! turned into a date in their own calendar and that date is read as the same UTC
//! date-time; a date the real calendar lacks (30 February) is an error naming it.

/// A CF calendar.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Calendar {
    /// Mixed Julian/Gregorian (`standard`, `gregorian`, or no attribute).
    Standard,
    /// Gregorian rules for all dates.
    ProlepticGregorian,
    /// Julian rules for all dates.
    Julian,
    /// 365 days every year (`noleap`, `365_day`).
    NoLeap,
    /// 366 days every year (`all_leap`, `366_day`).
    AllLeap,
    /// Twelve 30-day months (`360_day`).
    Day360,
}

impl Calendar {
    /// Parses a CF `calendar` attribute (case-insensitive); `None` means standard.
    pub fn parse(attr: Option<&str>) -> Result<Self, String> {
        let Some(a) = attr else { return Ok(Self::Standard) };
        Ok(match a.trim().to_ascii_lowercase().as_str() {
            "" | "standard" | "gregorian" => Self::Standard,
            "proleptic_gregorian" => Self::ProlepticGregorian,
            "julian" => Self::Julian,
            "noleap" | "365_day" => Self::NoLeap,
            "all_leap" | "366_day" => Self::AllLeap,
            "360_day" => Self::Day360,
            other => return Err(format!("unknown calendar `{other}`")),
        })
    }

    fn is_model(self) -> bool {
        matches!(self, Self::NoLeap | Self::AllLeap | Self::Day360)
    }
}

/// A calendar date and time of day.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DateTime {
    /// Year (astronomical: year 0 exists).
    pub year: i64,
    /// Month 1..=12.
    pub month: u32,
    /// Day 1..=31.
    pub day: u32,
    /// Seconds into the day.
    pub seconds: f64,
}

/// Parsed `units` and `calendar` of a time coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeUnits {
    /// Seconds per unit.
    pub unit_s: f64,
    /// Reference date in the file's calendar, in UTC.
    pub reference: DateTime,
    /// Calendar.
    pub calendar: Calendar,
}

fn unit_seconds(word: &str) -> Option<f64> {
    Some(match word.to_ascii_lowercase().as_str() {
        "s" | "sec" | "secs" | "second" | "seconds" => 1.0,
        "ms" | "msec" | "millisecond" | "milliseconds" => 1e-3,
        "min" | "mins" | "minute" | "minutes" => 60.0,
        "h" | "hr" | "hrs" | "hour" | "hours" => 3600.0,
        "d" | "day" | "days" => 86_400.0,
        "week" | "weeks" => 604_800.0,
        _ => return None,
    })
}

fn num<T: std::str::FromStr>(s: &str, what: &str) -> Result<T, String> {
    s.trim().parse().map_err(|_| format!("cannot read {what} `{s}`"))
}

/// Parses `1950-1-1`, `2000-12-31 00:00:00`, `1970-01-01T00:00:00Z`,
/// `2016-02-01 00:00:00 +01:00`, `1950-01-01 00:00:00 UTC`.
fn parse_reference(text: &str) -> Result<DateTime, String> {
    let t = text.trim();
    let (date, rest) = t.split_once(['T', ' ']).unwrap_or((t, ""));
    let neg_year = date.starts_with('-');
    let mut parts = date.trim_start_matches('-').splitn(3, '-');
    let year: i64 = num(parts.next().unwrap_or(""), "year")?;
    let month: u32 = parts.next().map_or(Ok(1), |m| num(m, "month"))?;
    let day: u32 = parts.next().map_or(Ok(1), |d| num(d, "day"))?;
    if !(1..=12).contains(&month) || !(1..=31).contains(&day) {
        return Err(format!("no such date `{date}`"));
    }
    let mut rest = rest.trim();
    let mut offset_s = 0.0;
    for zone in ["UTC", "GMT", "Z"] {
        if let Some(r) = rest.strip_suffix(zone) {
            rest = r.trim();
        }
    }
    // A clock never holds a sign, so any sign starts the zone.
    if let Some(pos) = rest.rfind(['+', '-']) {
        let (clock, zone) = rest.split_at(pos);
        let sign = if zone.starts_with('-') { -1.0 } else { 1.0 };
        let z = zone[1..].replace(':', "");
        let (hh, mm) = if z.len() > 2 {
            z.split_at(z.len() - 2)
        } else {
            (z.as_str(), "0")
        };
        offset_s = sign * (num::<f64>(hh, "zone hours")? * 3600.0 + num::<f64>(mm, "zone minutes")? * 60.0);
        rest = clock.trim();
    }
    let mut seconds = 0.0;
    if !rest.is_empty() {
        let mut hms = rest.splitn(3, ':');
        let h: f64 = num(hms.next().unwrap_or("0"), "hour")?;
        let m: f64 = hms.next().map_or(Ok(0.0), |m| num(m, "minute"))?;
        let s: f64 = hms.next().map_or(Ok(0.0), |s| num(s, "second"))?;
        seconds = h * 3600.0 + m * 60.0 + s;
    }
    Ok(DateTime {
        year: if neg_year { -year } else { year },
        month,
        day,
        // The zone offset is subtracted to give UTC; whole-day carries are handled by
        // the day-number arithmetic, which accepts seconds outside 0..86400.
        seconds: seconds - offset_s,
    })
}

/// Julian day number of a date under Gregorian (`true`) or Julian rules.
fn jdn(year: i64, month: u32, day: u32, gregorian: bool) -> i64 {
    let a = i64::from(14 - month as i32).div_euclid(12);
    let y = year + 4800 - a;
    let m = i64::from(month) + 12 * a - 3;
    let base = i64::from(day) + (153 * m + 2).div_euclid(5) + 365 * y + y.div_euclid(4);
    if gregorian {
        base - y.div_euclid(100) + y.div_euclid(400) - 32045
    } else {
        base - 32083
    }
}

fn is_leap_gregorian(y: i64) -> bool {
    (y % 4 == 0 && y % 100 != 0) || y % 400 == 0
}

/// Gregorian date of a Julian day number.
fn gregorian_from_jdn(j: i64) -> (i64, u32, u32) {
    let a = j + 32044;
    let b = (4 * a + 3).div_euclid(146_097);
    let c = a - 146_097 * b / 4;
    let d = (4 * c + 3).div_euclid(1461);
    let e = c - 1461 * d / 4;
    let m = (5 * e + 2).div_euclid(153);
    let day = e - (153 * m + 2) / 5 + 1;
    let month = m + 3 - 12 * (m / 10);
    let year = 100 * b + d - 4800 + m / 10;
    (year, month as u32, day as u32)
}

/// Julian date of a Julian day number.
fn julian_from_jdn(j: i64) -> (i64, u32, u32) {
    let c = j + 32082;
    let d = (4 * c + 3).div_euclid(1461);
    let e = c - 1461 * d / 4;
    let m = (5 * e + 2).div_euclid(153);
    let day = e - (153 * m + 2) / 5 + 1;
    let month = m + 3 - 12 * (m / 10);
    let year = d - 4800 + m / 10;
    (year, month as u32, day as u32)
}

const JDN_UNIX_EPOCH: i64 = 2_440_588;
/// 15 October 1582, the first Gregorian day of the standard calendar.
const JDN_GREGORIAN_REFORM: i64 = 2_299_161;

/// Days in each month of a model calendar.
fn model_month_days(calendar: Calendar) -> [u32; 12] {
    match calendar {
        Calendar::NoLeap => [31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31],
        Calendar::AllLeap => [31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31],
        _ => [30; 12],
    }
}

impl TimeUnits {
    /// Parses CF time `units` and an optional `calendar` attribute.
    ///
    /// ```
    /// use glider_formats::cf::TimeUnits;
    /// let t = TimeUnits::parse("days since 2000-12-31 00:00:00", None).unwrap();
    /// // 2024-10-28T00:00Z, the first RTOFS time in the shared Washington file.
    /// assert_eq!(t.to_unix_s(8702.0).unwrap(), 1_730_073_600.0);
    /// ```
    pub fn parse(units: &str, calendar: Option<&str>) -> Result<Self, String> {
        let lower = units.to_ascii_lowercase();
        let pos = lower
            .find(" since ")
            .ok_or_else(|| format!("units `{units}` are not `<unit> since <date>`"))?;
        let word = units[..pos].trim();
        let unit_s = unit_seconds(word).ok_or_else(|| format!("unknown time unit `{word}` in `{units}`"))?;
        let reference = parse_reference(&units[pos + 7..])?;
        let calendar = Calendar::parse(calendar)?;
        let dim = if calendar.is_model() {
            model_month_days(calendar)[reference.month as usize - 1]
        } else {
            31
        };
        if reference.day > dim {
            return Err(format!(
                "reference date in `{units}` does not exist in the {calendar:?} calendar"
            ));
        }
        Ok(Self {
            unit_s,
            reference,
            calendar,
        })
    }

    fn real_day_number(&self, d: DateTime) -> i64 {
        let gregorian = match self.calendar {
            Calendar::ProlepticGregorian => true,
            Calendar::Julian => false,
            _ => (d.year, d.month, d.day) >= (1582, 10, 15),
        };
        jdn(d.year, d.month, d.day, gregorian)
    }

    /// The date and time a coordinate value names, in the file's own calendar.
    pub fn to_date(&self, value: f64) -> Result<DateTime, String> {
        if !value.is_finite() {
            return Err(format!("time value {value} is not finite"));
        }
        let elapsed = value * self.unit_s + self.reference.seconds;
        let whole_days = (elapsed / 86_400.0).floor();
        let seconds = elapsed - whole_days * 86_400.0;
        if !self.calendar.is_model() {
            let j = self.real_day_number(self.reference) + whole_days as i64;
            let gregorian = match self.calendar {
                Calendar::ProlepticGregorian => true,
                Calendar::Julian => false,
                _ => j >= JDN_GREGORIAN_REFORM,
            };
            let (year, month, day) = if gregorian {
                gregorian_from_jdn(j)
            } else {
                julian_from_jdn(j)
            };
            return Ok(DateTime {
                year,
                month,
                day,
                seconds,
            });
        }
        let months = model_month_days(self.calendar);
        let year_days: i64 = months.iter().map(|&d| i64::from(d)).sum();
        let r = self.reference;
        let doy0: i64 = months[..r.month as usize - 1]
            .iter()
            .map(|&d| i64::from(d))
            .sum::<i64>()
            + i64::from(r.day)
            - 1;
        let total = r.year * year_days + doy0 + whole_days as i64;
        let (year, mut doy) = (total.div_euclid(year_days), total.rem_euclid(year_days));
        let mut month = 1u32;
        for &d in &months {
            if doy < i64::from(d) {
                break;
            }
            doy -= i64::from(d);
            month += 1;
        }
        Ok(DateTime {
            year,
            month,
            day: doy as u32 + 1,
            seconds,
        })
    }

    /// Converts a coordinate value to Unix seconds (UTC).
    pub fn to_unix_s(&self, value: f64) -> Result<f64, String> {
        if !self.calendar.is_model() {
            if !value.is_finite() {
                return Err(format!("time value {value} is not finite"));
            }
            let day0 = self.real_day_number(self.reference);
            return Ok((day0 - JDN_UNIX_EPOCH) as f64 * 86_400.0 + value * self.unit_s + self.reference.seconds);
        }
        let d = self.to_date(value)?;
        let feb = if is_leap_gregorian(d.year) { 29 } else { 28 };
        let real_dim = [31, feb, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31][d.month as usize - 1];
        if d.day > real_dim {
            return Err(format!(
                "{:04}-{:02}-{:02} in the {:?} calendar has no real-calendar date",
                d.year, d.month, d.day, self.calendar
            ));
        }
        Ok((jdn(d.year, d.month, d.day, true) - JDN_UNIX_EPOCH) as f64 * 86_400.0 + d.seconds)
    }
}

/// The UTC date of Unix seconds, for messages and provenance.
pub fn unix_to_date(unix_s: f64) -> DateTime {
    let days = (unix_s / 86_400.0).floor();
    let (year, month, day) = gregorian_from_jdn(days as i64 + JDN_UNIX_EPOCH);
    DateTime {
        year,
        month,
        day,
        seconds: unix_s - days * 86_400.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jdn_round_trips_and_matches_the_unix_epoch() {
        assert_eq!(jdn(1970, 1, 1, true), JDN_UNIX_EPOCH);
        // The Gregorian reform: 4 October 1582 (Julian) is followed by 15 October (Gregorian).
        assert_eq!(jdn(1582, 10, 4, false) + 1, jdn(1582, 10, 15, true));
        for j in [2_299_161, 2_440_588, 2_451_545, 2_460_000] {
            let (y, m, d) = gregorian_from_jdn(j);
            assert_eq!(jdn(y, m, d, true), j);
        }
    }

    #[test]
    fn reference_dates_in_the_spellings_real_files_use() {
        let t = TimeUnits::parse("seconds since 1970-01-01T00:00:00Z", None).unwrap();
        assert_eq!(t.to_unix_s(86_400.0).unwrap(), 86_400.0);
        let t = TimeUnits::parse("hours since 1970-01-01 00:00:00 +01:00", None).unwrap();
        assert_eq!(t.to_unix_s(1.0).unwrap(), 0.0);
        let t = TimeUnits::parse("days since 1900-1-1", None).unwrap();
        assert_eq!(t.to_unix_s(25_567.0).unwrap(), 0.0);
        assert!(TimeUnits::parse("fortnights since 2000-01-01", None).is_err());
        assert!(TimeUnits::parse("days after 2000-01-01", None).is_err());
        assert!(TimeUnits::parse("days since 2000-13-01", None).is_err());
    }

    #[test]
    fn model_calendar_dates_without_a_real_date_are_refused() {
        let t = TimeUnits::parse("days since 2001-02-01", Some("360_day")).unwrap();
        assert!(t.to_unix_s(29.0).unwrap_err().contains("2001-02-30"));
    }
}

//! Slocum glider binary data: the Dinkum Binary Data files a Slocum writes (`.dbd`,
//! `.sbd` flight, `.ebd`, `.tbd` science), from bytes (the page) or files (the CLI).
//!
//! A file is an ASCII header of `key: value` tags, the sensor list (`s: T 12 3 4 name
//! units` lines: in this file?, sensor number, index in the cycle, bytes, name, units)
//! unless `sensor_list_factored: 1` moved it to a cache file `<sensor_list_crc>.cac`,
//! then a known-bytes cycle that fixes the byte order (`s`, `a`, int16 0x1234, float32
//! 123.456, float64 123456789.12345), then data cycles: `d`, two state bits per sensor
//! in the cycle (0 not updated, 1 updated to the same value, 2 new value follows), the
//! new values, and finally `X`. Values are int8, int16, float32 or float64 by their byte
//! count. As dbdreader 0.6.3 does by default, a series holds the updated values (state 2,
//! and state 1 repeating the sensor's last value),
//! timed by `m_present_time` (flight) or `sci_m_present_time` (science), the file's first
//! cycle is skipped (it repeats the previous file's last values), and NMEA `ddmm.mm`
//! positions (`*_lat`, `*_lon`) are turned into decimal degrees.
//!
//! Written here because no Rust crate reads the format; the layout follows Teledyne
//! Webb's DBD documentation as dbdreader implements it, and the tests cross-check it
//! with dbdreader on real files.

/// Errors reading Slocum files.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SlocumError {
    /// The bytes do not start with a DBD header.
    #[error("{file}: not a Slocum DBD file (no `dbd_label:` header)")]
    NotDbd {
        /// File name.
        file: String,
    },
    /// A header tag is missing or malformed.
    #[error("{file}: header tag `{tag}` is missing or invalid")]
    BadHeader {
        /// File name.
        file: String,
        /// The tag.
        tag: &'static str,
    },
    /// The sensor list lives in a cache file that was not supplied.
    #[error(
        "{file}: its sensor list is in cache file {crc}.cac, which was not found: give its cache too (the glider's cac folder; `--cache DIR` on the command line)"
    )]
    MissingCache {
        /// File name.
        file: String,
        /// The cache's CRC name.
        crc: String,
    },
    /// A sensor-list line is malformed or disagrees with the header.
    #[error("{file}: sensor list: {why}")]
    BadSensorList {
        /// File name.
        file: String,
        /// What is wrong.
        why: String,
    },
    /// The known-bytes cycle is wrong.
    #[error("{file}: the known-bytes cycle at byte {offset} is corrupt")]
    BadKnownBytes {
        /// File name.
        file: String,
        /// Where it starts.
        offset: usize,
    },
    /// The data ends inside a cycle, or without the end tag.
    #[error("{file}: truncated at byte {offset} after {cycles} complete cycles")]
    Truncated {
        /// File name.
        file: String,
        /// Where the data stopped.
        offset: usize,
        /// Complete cycles read.
        cycles: usize,
    },
    /// A cycle starts with an unknown tag.
    #[error("{file}: unknown cycle tag 0x{tag:02x} at byte {offset}")]
    BadCycleTag {
        /// File name.
        file: String,
        /// The byte.
        tag: u8,
        /// Where.
        offset: usize,
    },
    /// The `.scd/.tcd/.dcd/.ecd` compressed forms are not read.
    #[error("{file}: compressed Slocum files (.?cd) are not supported; decompress them with Teledyne's tools first")]
    Compressed {
        /// File name.
        file: String,
    },
}

/// One sensor of the glider's list.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Sensor {
    /// Sensor name (`m_depth`).
    pub name: String,
    /// Units (`m`).
    pub units: String,
    /// Bytes per value (1, 2, 4 or 8).
    pub bytes: usize,
    /// Position in this file's cycle, if the file carries it.
    pub index_in_cycle: Option<usize>,
}

/// A sensor list, from a file or a `.cac` cache.
pub type SensorList = Vec<Sensor>;

/// Parses the `s: …` lines of a sensor list (a `.cac` file or a file's own list).
///
/// ```
/// let list = glider_formats::slocum::parse_sensor_list("s: T    0    0 8 m_present_time timestamp\ns: F    1   -1 4 m_depth m\n").unwrap();
/// assert_eq!(list.len(), 2);
/// assert_eq!(list[0].index_in_cycle, Some(0));
/// assert_eq!(list[1].index_in_cycle, None);
/// ```
pub fn parse_sensor_list(text: &str) -> Result<SensorList, String> {
    text.lines()
        .filter(|l| l.starts_with("s:"))
        .enumerate()
        .map(|(i, line)| {
            let f: Vec<&str> = line.split_whitespace().collect();
            if f.len() < 7 {
                return Err(format!("line {}: `{line}` has {} fields, expected 7", i + 1, f.len()));
            }
            let index: i64 = f[3]
                .parse()
                .map_err(|_| format!("line {}: bad cycle index `{}`", i + 1, f[3]))?;
            let bytes: usize = f[4]
                .parse()
                .map_err(|_| format!("line {}: bad byte count `{}`", i + 1, f[4]))?;
            if ![1, 2, 4, 8].contains(&bytes) {
                return Err(format!(
                    "line {}: sensor {} has {bytes} bytes (1, 2, 4 or 8)",
                    i + 1,
                    f[5]
                ));
            }
            let index_in_cycle = if f[1] == "T" && index >= 0 {
                Some(index as usize)
            } else {
                None
            };
            Ok(Sensor {
                name: f[5].to_string(),
                units: f[6].to_string(),
                bytes,
                index_in_cycle,
            })
        })
        .collect()
}

/// A decoded Slocum file.
#[derive(Debug, Clone, PartialEq)]
pub struct DbdFile {
    /// Header tags, in file order.
    pub header: Vec<(String, String)>,
    /// The sensors in this file's cycle, in cycle order.
    pub sensors: Vec<Sensor>,
    /// Complete data cycles (including the skipped first one).
    pub cycles: usize,
    /// The data ended with the `X` end tag. Real-time files as a glider sends them often
    /// stop after the last complete cycle without it; like dbdreader, such a file is read
    /// (and `inspect` says so). A file that stops inside a cycle is an error.
    pub end_tag: bool,
    /// Per sensor (same order as `sensors`), the new values: (cycle, value).
    values: Vec<Vec<(usize, f64)>>,
    /// Per cycle, the time sensor's value (NaN where it was not updated).
    time_s: Vec<f64>,
}

impl DbdFile {
    /// A header tag's value.
    pub fn tag(&self, key: &str) -> Option<&str> {
        self.header.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    /// The sensor names in this file.
    pub fn sensor_names(&self) -> Vec<&str> {
        self.sensors.iter().map(|s| s.name.as_str()).collect()
    }

    /// A sensor's new values as (epoch seconds, value), as dbdreader's `get`; `None` if
    /// the file has no such sensor.
    pub fn series(&self, name: &str) -> Option<(Vec<f64>, Vec<f64>)> {
        let k = self.sensors.iter().position(|s| s.name == name)?;
        let nmea = name.ends_with("_lat") || name.ends_with("_lon");
        let (mut t, mut v) = (Vec::new(), Vec::new());
        for &(cycle, value) in &self.values[k] {
            // dbdreader skips the first cycle, and values with no time stamp.
            if cycle == 0 || !self.time_s[cycle].is_finite() {
                continue;
            }
            let value = if nmea { nmea_to_degrees(value) } else { value };
            if nmea && !(-180.0..=180.0).contains(&value) {
                continue;
            }
            t.push(self.time_s[cycle]);
            v.push(value);
        }
        Some((t, v))
    }
}

/// `ddmm.mmmm` to decimal degrees.
fn nmea_to_degrees(x: f64) -> f64 {
    let deg = (x / 100.).trunc();
    deg + (x - deg * 100.) / 60.
}

/// Reads a Slocum file from bytes. `cache(crc)` returns the text of `<crc>.cac` if the
/// caller has it (needed only when the file's sensor list is factored out).
pub fn read_dbd(file: &str, bytes: &[u8], cache: &dyn Fn(&str) -> Option<String>) -> Result<DbdFile, SlocumError> {
    let name = || file.to_string();
    let lower = file.to_ascii_lowercase();
    if [".scd", ".tcd", ".dcd", ".ecd", ".mcd", ".ncd"]
        .iter()
        .any(|e| lower.ends_with(e))
    {
        return Err(SlocumError::Compressed { file: name() });
    }
    let mut pos = 0;
    let line = |pos: &mut usize| -> Option<String> {
        let end = bytes[*pos..].iter().position(|&b| b == b'\n')? + *pos;
        let l = String::from_utf8_lossy(&bytes[*pos..end])
            .trim_end_matches('\r')
            .to_string();
        *pos = end + 1;
        Some(l)
    };
    let first = line(&mut pos).ok_or_else(|| SlocumError::NotDbd { file: name() })?;
    if !first.starts_with("dbd_label:") {
        return Err(SlocumError::NotDbd { file: name() });
    }
    let mut header = vec![split_tag(&first)];
    loop {
        let before = pos;
        let Some(l) = line(&mut pos) else { break };
        if !l.contains(':') || l.starts_with("s:") {
            pos = before;
            break;
        }
        header.push(split_tag(&l));
        let n_tags = header
            .iter()
            .find(|(k, _)| k == "num_ascii_tags")
            .and_then(|(_, v)| v.parse::<usize>().ok());
        if n_tags.is_some_and(|n| header.len() >= n) {
            break;
        }
    }
    let get = |tag: &'static str| -> Result<&str, SlocumError> {
        header
            .iter()
            .find(|(k, _)| k == tag)
            .map(|(_, v)| v.as_str())
            .ok_or_else(|| SlocumError::BadHeader { file: name(), tag })
    };
    let num = |tag: &'static str, max: usize| -> Result<usize, SlocumError> {
        get(tag)?
            .parse::<usize>()
            .ok()
            .filter(|v| *v <= max)
            .ok_or_else(|| SlocumError::BadHeader { file: name(), tag })
    };
    let total = num("total_num_sensors", 1 << 16)?;
    let per_cycle = num("sensors_per_cycle", total)?;
    let state_bytes = num("state_bytes_per_cycle", 1 << 14)?;
    if state_bytes != per_cycle.div_ceil(4) {
        return Err(SlocumError::BadHeader {
            file: name(),
            tag: "state_bytes_per_cycle",
        });
    }
    let factored = get("sensor_list_factored").unwrap_or("0") == "1";
    let crc = get("sensor_list_crc").unwrap_or("").to_ascii_lowercase();
    let bad_list = |why: String| SlocumError::BadSensorList { file: name(), why };
    let list = if factored {
        let text = cache(&crc).ok_or_else(|| SlocumError::MissingCache {
            file: name(),
            crc: crc.clone(),
        })?;
        parse_sensor_list(&text).map_err(bad_list)?
    } else {
        let mut text = String::new();
        for _ in 0..total {
            let l = line(&mut pos).ok_or_else(|| SlocumError::Truncated {
                file: name(),
                offset: pos,
                cycles: 0,
            })?;
            text.push_str(&l);
            text.push('\n');
        }
        parse_sensor_list(&text).map_err(bad_list)?
    };
    if list.len() != total {
        return Err(bad_list(format!("{} sensors listed, header says {total}", list.len())));
    }
    let mut sensors: Vec<Sensor> = list.into_iter().filter(|s| s.index_in_cycle.is_some()).collect();
    sensors.sort_by_key(|s| s.index_in_cycle);
    if sensors.len() != per_cycle || sensors.iter().enumerate().any(|(i, s)| s.index_in_cycle != Some(i)) {
        return Err(bad_list(format!(
            "{} sensors in the cycle with indices not 0..{per_cycle}, header says {per_cycle}",
            sensors.len()
        )));
    }
    let big_endian = known_bytes(bytes, pos).ok_or_else(|| SlocumError::BadKnownBytes {
        file: name(),
        offset: pos,
    })?;
    pos += 16;
    let time_name = if sensors.iter().any(|s| s.name == "m_present_time") {
        "m_present_time"
    } else {
        "sci_m_present_time"
    };
    let time_k = sensors.iter().position(|s| s.name == time_name);
    let mut values: Vec<Vec<(usize, f64)>> = vec![Vec::new(); per_cycle];
    let mut time_s = Vec::new();
    let mut cycles = 0;
    let mut end_tag = false;
    while let Some(&tag) = bytes.get(pos) {
        match tag {
            b'X' => {
                end_tag = true;
                break;
            }
            b'd' => {}
            other => {
                return Err(SlocumError::BadCycleTag {
                    file: name(),
                    tag: other,
                    offset: pos,
                });
            }
        }
        let truncated = || SlocumError::Truncated {
            file: name(),
            offset: pos,
            cycles,
        };
        let states = bytes.get(pos + 1..pos + 1 + state_bytes).ok_or_else(truncated)?;
        let mut at = pos + 1 + state_bytes;
        let mut t = f64::NAN;
        let mut new = Vec::new();
        for (k, s) in sensors.iter().enumerate() {
            let state = (states[k / 4] >> (6 - 2 * (k % 4))) & 3;
            if state == 2 {
                let raw = bytes.get(at..at + s.bytes).ok_or_else(truncated)?;
                let v = decode(raw, big_endian);
                at += s.bytes;
                if Some(k) == time_k {
                    t = v;
                }
                new.push((k, v));
            } else if state == 1 {
                // Updated with the same value as before: dbdreader reports it again.
                if let Some(&(_, last)) = values[k].last() {
                    new.push((k, last));
                }
            }
        }
        for (k, v) in new {
            values[k].push((cycles, v));
        }
        time_s.push(t);
        cycles += 1;
        pos = at;
    }
    Ok(DbdFile {
        header,
        sensors,
        cycles,
        end_tag,
        values,
        time_s,
    })
}

fn split_tag(line: &str) -> (String, String) {
    match line.split_once(':') {
        Some((k, v)) => (k.trim().to_string(), v.trim().to_string()),
        None => (line.trim().to_string(), String::new()),
    }
}

/// Checks the known-bytes cycle at `pos`; returns whether the data are big-endian.
fn known_bytes(b: &[u8], pos: usize) -> Option<bool> {
    let c = b.get(pos..pos + 16)?;
    if c[0] != b's' || c[1] != b'a' {
        return None;
    }
    let big = match [c[2], c[3]] {
        [0x12, 0x34] => true,
        [0x34, 0x12] => false,
        _ => return None,
    };
    let f32v = decode(&c[4..8], big);
    let f64v = decode(&c[8..16], big);
    ((f32v - 123.456).abs() < 1e-4 && (f64v - 123_456_789.123_45).abs() < 1e-6).then_some(big)
}

fn decode(raw: &[u8], big: bool) -> f64 {
    macro_rules! num {
        ($t:ty, $n:literal) => {{
            let mut a = [0u8; $n];
            a.copy_from_slice(raw);
            f64::from(if big {
                <$t>::from_be_bytes(a)
            } else {
                <$t>::from_le_bytes(a)
            })
        }};
    }
    match raw.len() {
        1 => f64::from(raw[0] as i8),
        2 => num!(i16, 2),
        4 => num!(f32, 4),
        _ => num!(f64, 8),
    }
}

/// Reads a Slocum file from disk, looking for its cache in `cache_dir` (or, without
/// one, in [`cache_dirs`] of the file's own folder: `cac` beside the file, then beside its
/// folder).
pub fn read_dbd_path(
    path: &std::path::Path,
    cache_dir: Option<&std::path::Path>,
) -> Result<DbdFile, crate::FormatError> {
    let bytes = std::fs::read(path).map_err(|e| crate::FormatError::Io(format!("{}: {e}", path.display())))?;
    let dirs = match cache_dir {
        Some(dir) => vec![dir.to_path_buf()],
        None => cache_dirs(path, path.parent().unwrap_or(std::path::Path::new(""))),
    };
    let cache = |crc: &str| {
        dirs.iter()
            .find_map(|d| std::fs::read_to_string(d.join(format!("{crc}.cac"))).ok())
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    Ok(read_dbd(&name, &bytes, &cache)?)
}

/// The folders, nearest first, where the sensor-list cache of `file`, found under the folder
/// `root`, may be: `cac/` in the file's folder and in each parent up to `root`, and beside
/// `root` (`maria997/cac` for `maria997/realtime_raw`), as a glider's own disk lays them out.
/// `inspect` (with `root` the file's folder) and `audit` (the path it was given) share it.
///
/// ```
/// use std::path::{Path, PathBuf};
/// let dirs = glider_formats::slocum::cache_dirs(Path::new("m/raw/d1/a.sbd"), Path::new("m/raw"));
/// let want: Vec<PathBuf> = ["m/raw/d1/cac", "m/raw/cac", "m/cac"].iter().map(PathBuf::from).collect();
/// assert_eq!(dirs, want);
/// ```
pub fn cache_dirs(file: &std::path::Path, root: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut dirs = Vec::new();
    let mut add = |c: std::path::PathBuf| {
        if !dirs.contains(&c) {
            dirs.push(c);
        }
    };
    let mut d = file.parent();
    while let Some(dir) = d {
        add(dir.join("cac"));
        if dir == root || !dir.starts_with(root) {
            break;
        }
        d = dir.parent();
    }
    if let Some(beside) = root.parent() {
        add(beside.join("cac"));
    }
    dirs
}

/// The `inspect` report of a decoded file: per sensor its new values (count, range, mean)
/// with dbdreader's conventions, and the header as notes.
pub fn report(name: &str, bytes: &[u8], f: &DbdFile) -> crate::inspect::Report {
    let kind = f.tag("filename_extension").unwrap_or("dbd").to_string();
    let variables = f
        .sensors
        .iter()
        .map(|s| {
            let (_, v) = f.series(&s.name).unwrap_or_default();
            let mut st = crate::inspect::Stats::default();
            st.add(&v);
            let dtype = match s.bytes {
                1 => "int8",
                2 => "int16",
                4 => "float32",
                _ => "float64",
            };
            let report = crate::inspect::VariableReport {
                units: Some(s.units.clone()),
                ..st.report(vec![v.len() as u64], dtype.to_owned())
            };
            (s.name.clone(), report)
        })
        .collect();
    let mut notes: Vec<String> = [
        "mission_name",
        "fileopen_time",
        "sensor_list_crc",
        "sensor_list_factored",
    ]
    .iter()
    .filter_map(|k| f.tag(k).map(|v| format!("{k}: {v}")))
    .collect();
    if !f.end_tag {
        notes.push(
            "the data stop after the last complete cycle without the end tag (as real-time files often do)".into(),
        );
    }
    notes.push(
        "values are new samples only, first cycle skipped, NMEA positions in decimal degrees (as dbdreader)".into(),
    );
    crate::inspect::Report {
        file: name.to_string(),
        bytes: bytes.len() as u64,
        sha256: glider_core::foundation::canonical::sha256_hex(bytes),
        format: format!("Slocum {kind} (DBD encoding {})", f.tag("encoding_ver").unwrap_or("?")),
        dimensions: vec![("cycles".into(), f.cycles as u64)],
        variables,
        raster: None,
        notes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(list_factored: bool, data: &[u8]) -> Vec<u8> {
        let mut b = format!(
            "dbd_label: DBD(dinkum_binary_data)file\nencoding_ver: 5\nnum_ascii_tags: 8\ntotal_num_sensors: 2\nsensors_per_cycle: 2\nstate_bytes_per_cycle: 1\nsensor_list_factored: {}\nsensor_list_crc: abcd\n",
            u8::from(list_factored)
        )
        .into_bytes();
        if !list_factored {
            b.extend_from_slice(LIST.as_bytes());
        }
        b.extend_from_slice(b"sa\x12\x34");
        b.extend_from_slice(&123.456f32.to_be_bytes());
        b.extend_from_slice(&123_456_789.123_45f64.to_be_bytes());
        b.extend_from_slice(data);
        b
    }

    const LIST: &str = "s: T 0 0 8 m_present_time timestamp\ns: T 1 1 4 m_depth m\n";

    fn cycle(t: f64, depth: Option<f32>) -> Vec<u8> {
        let mut c = vec![b'd', if depth.is_some() { 0b1010_0000 } else { 0b1001_0000 }];
        c.extend_from_slice(&t.to_be_bytes());
        if let Some(d) = depth {
            c.extend_from_slice(&d.to_be_bytes());
        }
        c
    }

    #[test]
    fn decodes_states_and_skips_the_first_cycle() {
        let mut data = cycle(100., Some(1.0));
        data.extend(cycle(101., Some(2.5)));
        data.extend(cycle(102., None));
        data.push(b'X');
        let f = read_dbd("t.sbd", &file(false, &data), &|_| None).unwrap();
        assert_eq!(f.cycles, 3);
        // Cycle 3 marks the depth updated to the same value: reported again.
        assert_eq!(f.series("m_depth").unwrap(), (vec![101., 102.], vec![2.5, 2.5]));
        assert_eq!(f.series("m_present_time").unwrap().0, vec![101., 102.]);
    }

    #[test]
    fn factored_list_needs_its_cache_by_name() {
        let mut data = cycle(100., Some(1.0));
        data.push(b'X');
        let bytes = file(true, &data);
        let e = read_dbd("t.sbd", &bytes, &|_| None).unwrap_err();
        assert!(
            matches!(&e, SlocumError::MissingCache { crc, .. } if crc == "abcd"),
            "{e}"
        );
        assert!(e.to_string().contains("abcd.cac"));
        let f = read_dbd("t.sbd", &bytes, &|crc| (crc == "abcd").then(|| LIST.to_string())).unwrap();
        assert_eq!(f.cycles, 1);
    }

    #[test]
    fn a_truncated_cycle_is_an_error_and_a_missing_end_tag_is_noted() {
        let mut data = cycle(100., Some(1.0));
        data.extend(cycle(101., Some(2.5)));
        let full = file(false, &data);
        let f = read_dbd("t.sbd", &full, &|_| None).unwrap();
        assert_eq!((f.cycles, f.end_tag), (2, false), "read as dbdreader reads it");
        let e = read_dbd("t.sbd", &full[..full.len() - 3], &|_| None).unwrap_err();
        assert!(matches!(e, SlocumError::Truncated { cycles: 1, .. }), "{e}");
        let e = read_dbd("t.sbd", b"hello", &|_| None).unwrap_err();
        assert!(matches!(e, SlocumError::NotDbd { .. }));
    }

    #[test]
    fn nmea_positions_become_degrees() {
        assert!((nmea_to_degrees(2729.7405) - 27.495675).abs() < 1e-9);
        assert!((nmea_to_degrees(-8344.23625) - (-83.7372708333)).abs() < 1e-9);
    }
}

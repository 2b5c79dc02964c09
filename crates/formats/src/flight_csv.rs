//! Flight-model records as CSV, in the layout of the gliderflight reference folder:
//! input `time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kgm3` (any column
//! order, extra columns ignored) and output `t,u,w,U,alpha,pitch,ww,depth`. Numbers are
//! written with the shortest text that reads back to the same f64.

use glider_core::vehicle::flight::{FlightRecord, FlightResult};

/// Errors reading a flight CSV.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlightCsvError {
    /// The file has no header line.
    #[error("flight CSV is empty: expected a header `{}`", FlightRecord::COLUMNS.join(","))]
    Empty,
    /// A required column is absent.
    #[error("flight CSV has no column `{0}`")]
    MissingColumn(&'static str),
    /// A line has the wrong number of fields.
    #[error("flight CSV line {line}: {found} fields where the header has {expected}")]
    Ragged {
        /// 1-based line number.
        line: usize,
        /// Fields found.
        found: usize,
        /// Fields in the header.
        expected: usize,
    },
    /// A field is not a number.
    #[error("flight CSV line {line}, column `{column}`: `{text}` is not a number")]
    NotANumber {
        /// 1-based line number.
        line: usize,
        /// Column name.
        column: String,
        /// The text.
        text: String,
    },
}

/// Reads a flight record from CSV text.
///
/// ```
/// let rec = glider_formats::flight_csv::read_record(
///     "time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kgm3\n0,1,-0.4,-200,1025\n4,1.1,-0.4,-200,1025\n").unwrap();
/// assert_eq!(rec.len(), 2);
/// assert_eq!(rec.pressure_bar[1], 1.1);
/// ```
pub fn read_record(text: &str) -> Result<FlightRecord, FlightCsvError> {
    let [time_s, pressure_bar, pitch_rad, buoyancy_change_cc, density_kgm3] =
        read_columns(text, FlightRecord::COLUMNS)?;
    Ok(FlightRecord {
        time_s,
        pressure_bar,
        pitch_rad,
        buoyancy_change_cc,
        density_kgm3,
    })
}

/// Reads a flight result (the output layout) from CSV text, for comparisons.
pub fn read_result(text: &str) -> Result<FlightResult, FlightCsvError> {
    let [
        t_s,
        u_mps,
        w_up_mps,
        speed_mps,
        alpha_rad,
        pitch_rad,
        water_w_up_mps,
        height_m,
    ] = read_columns(text, FlightResult::COLUMNS)?;
    Ok(FlightResult {
        t_s,
        u_mps,
        w_up_mps,
        speed_mps,
        alpha_rad,
        pitch_rad,
        water_w_up_mps,
        height_m,
    })
}

/// The named numeric columns of a CSV, found by header name.
fn read_columns<const K: usize>(text: &str, want: [&'static str; K]) -> Result<[Vec<f64>; K], FlightCsvError> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or(FlightCsvError::Empty)?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let mut index = [0usize; K];
    for (slot, want) in index.iter_mut().zip(want) {
        *slot = names
            .iter()
            .position(|n| *n == want)
            .ok_or(FlightCsvError::MissingColumn(want))?;
    }
    let mut cols: [Vec<f64>; K] = core::array::from_fn(|_| Vec::new());
    for (i, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != names.len() {
            return Err(FlightCsvError::Ragged {
                line: i + 1,
                found: fields.len(),
                expected: names.len(),
            });
        }
        for (col, &k) in cols.iter_mut().zip(&index) {
            col.push(fields[k].parse::<f64>().map_err(|_| FlightCsvError::NotANumber {
                line: i + 1,
                column: names[k].to_string(),
                text: fields[k].to_string(),
            })?);
        }
    }
    Ok(cols)
}

/// Writes a flight result as CSV (`t,u,w,U,alpha,pitch,ww,depth`).
///
/// ```
/// use glider_core::vehicle::flight::FlightResult;
/// let r = FlightResult { t_s: vec![0.], u_mps: vec![0.25], w_up_mps: vec![-0.1], speed_mps: vec![0.3],
///     alpha_rad: vec![0.01], pitch_rad: vec![-0.4], water_w_up_mps: vec![0.0], height_m: vec![-0.0] };
/// let csv = glider_formats::flight_csv::write_result(&r);
/// assert_eq!(csv, "t,u,w,U,alpha,pitch,ww,depth\n0.0,0.25,-0.1,0.3,0.01,-0.4,0.0,-0.0\n");
/// assert_eq!(glider_formats::flight_csv::read_result(&csv).unwrap(), r);
/// ```
pub fn write_result(r: &FlightResult) -> String {
    let mut out = FlightResult::COLUMNS.join(",");
    out.push('\n');
    let cols = r.columns();
    for i in 0..r.len() {
        for (k, col) in cols.iter().enumerate() {
            if k > 0 {
                out.push(',');
            }
            out.push_str(&format!("{:?}", col[i]));
        }
        out.push('\n');
    }
    out
}

/// Writes a flight record as CSV (the input layout).
pub fn write_record(r: &FlightRecord) -> String {
    let mut out = FlightRecord::COLUMNS.join(",");
    out.push('\n');
    for i in 0..r.len() {
        let row = [
            r.time_s[i],
            r.pressure_bar[i],
            r.pitch_rad[i],
            r.buoyancy_change_cc[i],
            r.density_kgm3[i],
        ];
        let fields: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missing_column_and_bad_number_are_named() {
        let e = read_record("time_s,pressure_bar\n0,1\n").unwrap_err();
        assert_eq!(e, FlightCsvError::MissingColumn("pitch_rad"));
        let e = read_record("time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kgm3\n0,1,x,2,3\n").unwrap_err();
        assert!(
            e.to_string().contains("pitch_rad") && e.to_string().contains("line 2"),
            "{e}"
        );
        let e = read_record("time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kgm3\n0,1\n").unwrap_err();
        assert!(matches!(
            e,
            FlightCsvError::Ragged {
                line: 2,
                found: 2,
                expected: 5
            }
        ));
    }
}

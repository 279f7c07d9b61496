//! Measurements: joint values with the measured tool position or pose, in code or from CSV.

use std::fmt::Write as _;

use nalgebra::{Isometry3, Point3, Quaternion, SVector, Translation3, UnitQuaternion};

use crate::CalibError;

/// One measurement: the joint values `q` and where the tool was measured, in the world frame (the
/// chain's base frame is placed in it by the chain's base), metres. With `orientation`, the tool's
/// measured rotation too (a pose measurement).
///
/// ```
/// use kin_calib::Measurement;
/// use nalgebra::{Point3, Vector2};
///
/// let m = Measurement::position(Vector2::new(0.1, 0.2), Point3::new(1.0, 0.0, 0.5));
/// assert!(m.orientation.is_none());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement<const N: usize> {
    /// The joint values (radians or metres).
    pub q: SVector<f64, N>,
    /// The measured tool position (metres).
    pub position: Point3<f64>,
    /// The measured tool rotation, for pose measurements.
    pub orientation: Option<UnitQuaternion<f64>>,
}

impl<const N: usize> Measurement<N> {
    /// A position measurement.
    pub fn position(q: SVector<f64, N>, position: Point3<f64>) -> Self {
        Measurement { q, position, orientation: None }
    }

    /// A pose measurement.
    pub fn pose(q: SVector<f64, N>, pose: &Isometry3<f64>) -> Self {
        Measurement { q, position: Point3::from(pose.translation.vector), orientation: Some(pose.rotation) }
    }

    /// The measured pose, if the measurement has an orientation.
    pub fn to_isometry(&self) -> Option<Isometry3<f64>> {
        self.orientation.map(|r| Isometry3::from_parts(Translation3::from(self.position.coords), r))
    }
}

/// Checks a measurement set: not empty is not required here, every value finite, every quaternion
/// non-zero, all positions or all poses. Returns whether they are poses.
pub(crate) fn check<const N: usize>(measurements: &[Measurement<N>]) -> Result<bool, CalibError> {
    let poses = measurements.first().is_some_and(|m| m.orientation.is_some());
    for (row, m) in measurements.iter().enumerate() {
        for (i, x) in m.q.iter().enumerate() {
            if !x.is_finite() {
                return Err(CalibError::NonFinite { row, line: None, column: format!("q{}", i + 1) });
            }
        }
        for (name, x) in ["x", "y", "z"].iter().zip(m.position.iter()) {
            if !x.is_finite() {
                return Err(CalibError::NonFinite { row, line: None, column: (*name).to_string() });
            }
        }
        if m.orientation.is_some() != poses {
            return Err(CalibError::MixedKinds { row, has_orientation: m.orientation.is_some() });
        }
        if let Some(r) = m.orientation {
            let c = r.coords;
            if !c.iter().all(|x| x.is_finite()) || c.norm_squared() == 0.0 {
                return Err(CalibError::BadQuaternion { row, line: None });
            }
        }
    }
    Ok(poses)
}

/// Measurements read from CSV for a chain whose number of joints is known at run time.
///
/// Made by [`read_csv`]; [`MeasurementTable::to_measurements`] gives the sized measurements for a
/// `Chain<f64, N>`.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasurementTable {
    dof: usize,
    poses: bool,
    /// Each row's values (`dof + 3` or `dof + 7`), with its line in the file.
    rows: Vec<(u64, Vec<f64>)>,
}

impl MeasurementTable {
    /// The number of joint columns.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Whether the rows are poses (`qx, qy, qz, qw` columns) rather than positions.
    pub fn is_poses(&self) -> bool {
        self.poses
    }

    /// The number of measurements.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether there are no measurements.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The measurements for a chain of `N` joints.
    ///
    /// # Errors
    /// [`CalibError::Dof`] if `N` is not the table's [`MeasurementTable::dof`].
    ///
    /// ```
    /// let table = kin_calib::read_csv("q1,q2,x,y,z\n0,0.5,1,0,0\n", 2)?;
    /// let m = table.to_measurements::<2>()?;
    /// assert_eq!(m[0].q[1], 0.5);
    /// assert!(table.to_measurements::<3>().is_err());
    /// # Ok::<(), kin_calib::CalibError>(())
    /// ```
    pub fn to_measurements<const N: usize>(&self) -> Result<Vec<Measurement<N>>, CalibError> {
        if N != self.dof {
            return Err(CalibError::Dof { expected: N, found: self.dof });
        }
        Ok(self
            .rows
            .iter()
            .map(|(_, v)| {
                let q = SVector::<f64, N>::from_fn(|i, _| v[i]);
                let position = Point3::new(v[N], v[N + 1], v[N + 2]);
                let orientation =
                    self.poses.then(|| normalised(Quaternion::new(v[N + 6], v[N + 3], v[N + 4], v[N + 5])));
                Measurement { q, position, orientation }
            })
            .collect())
    }
}

/// `q` of unit length, for any finite `q` that is not zero: components so large that the squared
/// norm overflows, or so small that it underflows, are first divided by the largest of them.
fn normalised(q: Quaternion<f64>) -> UnitQuaternion<f64> {
    let n2 = q.norm_squared();
    if n2.is_finite() && n2 >= f64::MIN_POSITIVE {
        UnitQuaternion::new_normalize(q)
    } else {
        UnitQuaternion::new_normalize(q / q.coords.amax())
    }
}

fn header(dof: usize, poses: bool) -> Vec<String> {
    let mut h: Vec<String> = (1..=dof).map(|i| format!("q{i}")).collect();
    h.extend(["x", "y", "z"].map(String::from));
    if poses {
        h.extend(["qx", "qy", "qz", "qw"].map(String::from));
    }
    h
}

/// Reads measurements from CSV text for a chain of `dof` joints.
///
/// The first line is the header `q1,..,qN,x,y,z` (positions) or `q1,..,qN,x,y,z,qx,qy,qz,qw` (poses,
/// the quaternion scalar-last); names are matched without regard to case or surrounding spaces. Every
/// further non-empty line is one measurement: metres and radians, the tool point's world position (and
/// the tool's rotation). A quaternion need not be of unit length: it is normalised. Values are
/// checked: a NaN or infinite value, a zero quaternion, a line of the wrong length or a value that
/// is not a number gives an error naming the line (1 is the header) and the column.
///
/// # Errors
/// [`CalibError::ColumnCount`] or [`CalibError::Header`] for a header that does not fit `dof`;
/// [`CalibError::RowLength`], [`CalibError::NotANumber`], [`CalibError::NonFinite`],
/// [`CalibError::BadQuaternion`] for a bad line; [`CalibError::Csv`] if the text cannot be read.
///
/// ```
/// use kin_calib::{read_csv, CalibError};
///
/// let t = read_csv("q1,q2,x,y,z\n0.0,0.5,1.0,0.0,0.2\n0.1,0.2,0.9,0.1,0.2\n", 2)?;
/// assert_eq!(t.len(), 2);
/// assert!(!t.is_poses());
/// let err = read_csv("q1,q2,x,y,z\n0.0,NaN,1.0,0.0,0.2\n", 2).unwrap_err();
/// assert_eq!(err, CalibError::NonFinite { row: 0, line: Some(2), column: "q2".into() });
/// assert!(matches!(read_csv("q1,x,y,z\n", 2), Err(CalibError::ColumnCount { dof: 2, found: 4 })));
/// # Ok::<(), CalibError>(())
/// ```
pub fn read_csv(text: &str, dof: usize) -> Result<MeasurementTable, CalibError> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let csv_error =
        |e: csv::Error| CalibError::Csv { line: e.position().map(|p| p.line()).unwrap_or(0), message: e.to_string() };
    let mut records = reader.records();
    let head = match records.next() {
        Some(r) => r.map_err(csv_error)?,
        None => return Err(CalibError::ColumnCount { dof, found: 0 }),
    };
    let poses = match head.len() {
        n if n == dof + 3 => false,
        n if n == dof + 7 => true,
        found => return Err(CalibError::ColumnCount { dof, found }),
    };
    let names = header(dof, poses);
    for (i, (found, expected)) in head.iter().zip(&names).enumerate() {
        if !found.eq_ignore_ascii_case(expected) {
            return Err(CalibError::Header { column: i + 1, found: found.to_string(), expected: expected.clone() });
        }
    }
    let mut rows = Vec::new();
    for record in records {
        let record = record.map_err(csv_error)?;
        let line = record.position().map(|p| p.line()).unwrap_or(0);
        if record.len() == 1 && record.get(0).is_some_and(str::is_empty) {
            continue;
        }
        if record.len() != names.len() {
            return Err(CalibError::RowLength { line, expected: names.len(), found: record.len() });
        }
        let row = rows.len();
        let mut values = Vec::with_capacity(names.len());
        for (text, column) in record.iter().zip(&names) {
            let x: f64 = text.parse().map_err(|_| CalibError::NotANumber {
                line,
                column: column.clone(),
                text: text.to_string(),
            })?;
            if !x.is_finite() {
                return Err(CalibError::NonFinite { row, line: Some(line), column: column.clone() });
            }
            values.push(x);
        }
        if poses && values[dof + 3..].iter().all(|&x| x == 0.0) {
            return Err(CalibError::BadQuaternion { row, line: Some(line) });
        }
        rows.push((line, values));
    }
    Ok(MeasurementTable { dof, poses, rows })
}

/// Writes measurements as CSV in the format [`read_csv`] reads: the header, then one line per
/// measurement in shortest round-trip precision. Poses if the first measurement has an orientation
/// (measurements without one then write zeros for the quaternion, which `read_csv` refuses).
///
/// ```
/// use kin_calib::{read_csv, to_csv, Measurement};
/// use nalgebra::{Point3, Vector1};
///
/// let m = vec![Measurement::position(Vector1::new(0.25), Point3::new(0.1, 0.2, 0.3))];
/// let text = to_csv(&m);
/// assert_eq!(text, "q1,x,y,z\n0.25,0.1,0.2,0.3\n");
/// assert_eq!(read_csv(&text, 1)?.to_measurements::<1>()?, m);
/// # Ok::<(), kin_calib::CalibError>(())
/// ```
pub fn to_csv<const N: usize>(measurements: &[Measurement<N>]) -> String {
    let poses = measurements.first().is_some_and(|m| m.orientation.is_some());
    let mut out = header(N, poses).join(",");
    out.push('\n');
    for m in measurements {
        let mut values: Vec<f64> = m.q.iter().copied().collect();
        values.extend(m.position.iter());
        if poses {
            let c = m.orientation.map(|r| r.coords).unwrap_or_default();
            values.extend([c.x, c.y, c.z, c.w]);
        }
        for (i, v) in values.iter().enumerate() {
            let _ = write!(out, "{}{v:?}", if i == 0 { "" } else { "," });
        }
        out.push('\n');
    }
    out
}

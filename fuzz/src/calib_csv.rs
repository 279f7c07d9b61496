//! `calib_csv`: arbitrary text read as a calibration measurement CSV (`kin_calib::read_csv`), for a
//! chain of 1 to 8 joints chosen by the first byte.
//!
//! Properties: reading gives a typed error or a table of the asked-for joint count; a table's
//! measurements are finite, its quaternions (for pose tables) of unit length, `to_measurements`
//! refuses every other joint count with `Dof`, and the measurements written back by `to_csv` read back
//! to the same measurements (joint values and positions bit for bit, rotations to rounding).

use kin_calib::{CalibError, Measurement, MeasurementTable, read_csv, to_csv};
use kin_core::with_dof;

fn check_table<const N: usize>(table: &MeasurementTable) {
    let measurements: Vec<Measurement<N>> = match table.to_measurements::<N>() {
        Ok(m) => m,
        Err(e) => panic!("to_measurements::<{N}> of a table read for {N} joints: {e:?}"),
    };
    assert_eq!(measurements.len(), table.len(), "one measurement per row");
    for m in &measurements {
        assert!(m.q.iter().chain(m.position.iter()).all(|x| x.is_finite()), "a non-finite value was read");
        assert_eq!(m.orientation.is_some(), table.is_poses(), "an orientation exactly for pose tables");
        if let Some(r) = m.orientation {
            assert!((r.coords.norm() - 1.0).abs() <= 1e-12, "a quaternion of norm {}", r.coords.norm());
        }
    }
    let other = if N == 1 { 2 } else { N - 1 };
    let refused = with_dof!(other, M => table.to_measurements::<M>().map(|_| ()), _ => unreachable!());
    assert_eq!(refused, Err(CalibError::Dof { expected: other, found: N }), "another joint count");
    if measurements.is_empty() {
        return;
    }
    let text = to_csv(&measurements);
    let again = match read_csv(&text, N).and_then(|t| t.to_measurements::<N>()) {
        Ok(m) => m,
        Err(e) => panic!("to_csv's output does not read back: {e:?}\n{text}"),
    };
    for (a, b) in measurements.iter().zip(&again) {
        assert_eq!((a.q, a.position), (b.q, b.position), "joint values or position changed in a round trip");
        match (a.orientation, b.orientation) {
            (Some(ra), Some(rb)) => assert!(ra.angle_to(&rb) <= 1e-15, "rotation changed in a round trip"),
            (None, None) => {}
            _ => panic!("a round trip changed whether the table has rotations"),
        }
    }
}

/// Runs the check on one input.
pub fn check(data: &[u8]) {
    let Some((&first, rest)) = data.split_first() else { return };
    let dof = usize::from(first % 8) + 1;
    let text = String::from_utf8_lossy(rest);
    match read_csv(&text, dof) {
        Ok(table) => {
            assert_eq!(table.dof(), dof, "a table read for {dof} joints");
            with_dof!(dof, N => check_table::<N>(&table), _ => unreachable!());
        }
        Err(
            CalibError::Csv { .. }
            | CalibError::ColumnCount { .. }
            | CalibError::Header { .. }
            | CalibError::RowLength { .. }
            | CalibError::NotANumber { .. }
            | CalibError::NonFinite { .. }
            | CalibError::BadQuaternion { .. },
        ) => {}
        Err(other) => panic!("read_csv failed with {other:?}, which it does not document"),
    }
}

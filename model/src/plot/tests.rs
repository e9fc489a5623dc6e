//! What the plots write and refuse.

use std::path::PathBuf;

use nalgebra::DMatrix;

use super::*;
use crate::{Error, modal};

fn file(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lumped-plot-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn line(name: &'static str, points: Vec<(f64, f64)>) -> Curve<'static> {
    Curve { name, points }
}

#[test]
fn nothing_drawable_is_no_data_and_writes_nothing() {
    let path = file("none.svg");
    let chart = Chart::new("empty", "x", "y");
    assert!(matches!(
        lines(&path, &chart, &[]),
        Err(PlotError::NoData { .. })
    ));
    // NaN only; and on a log axis, nothing positive
    let nan = [line("nan", vec![(f64::NAN, 1.0), (1.0, f64::INFINITY)])];
    assert!(matches!(
        lines(&path, &chart, &nan),
        Err(PlotError::NoData { .. })
    ));
    let negative = [line("neg", vec![(1.0, -1.0), (2.0, 0.0)])];
    let log = Chart::new("log", "x", "y").log_log();
    match lines(&path, &log, &negative) {
        Err(PlotError::NoData { path: p, reason }) => {
            assert_eq!(p, path);
            assert!(reason.contains("\"log\""), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    assert!(!path.exists());
}

#[test]
fn a_missing_directory_is_a_draw_error() {
    let path = file("missing").join("deeper").join("x.svg");
    let curve = [line("y", vec![(0.0, 0.0), (1.0, 1.0)])];
    match lines(&path, &Chart::new("t", "x", "y"), &curve) {
        Err(PlotError::Draw { path: p, .. }) => assert_eq!(p, path),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_chart_names_its_axes_curves_and_the_bands_in_its_range() -> Result<(), PlotError> {
    let path = file("aw.svg");
    let curve = [line("class C", vec![(5.0, 0.2), (20.0, 1.2)])];
    aw_speed(&path, "a_w against speed", &curve)?;
    let svg = std::fs::read_to_string(&path).map_err(|source| PlotError::Io {
        path: path.clone(),
        source,
    })?;
    for text in [
        "a_w against speed",
        "speed V (m/s)",
        "class C",
        "not uncomfortable",
        "a little uncomfortable",
        "uncomfortable",
    ] {
        assert!(svg.contains(text), "{text}");
    }
    // 2 m/s^2 and more lies above the data (1.2 m/s^2 and a 5 % margin)
    assert!(!svg.contains("extremely uncomfortable"));
    Ok(())
}

#[test]
fn mode_shapes_name_the_coordinates_and_refuse_a_mode_past_the_last() -> Result<(), PlotError> {
    let m = DMatrix::identity(2, 2);
    let k = DMatrix::from_row_slice(2, 2, &[2.0, -1.0, -1.0, 2.0]);
    let modes = modal::undamped(&m, &k)?;
    let path = file("modes.svg");
    mode_shapes(&path, "two masses", &modes, &[0, 1])?;
    let svg = std::fs::read_to_string(&path).unwrap_or_default();
    // unnamed coordinates are q1, q2; w = 1 and sqrt 3 rad/s
    for text in ["q1", "q2", "mode 1 (0.159 Hz)", "mode 2 (0.276 Hz)"] {
        assert!(svg.contains(text), "{text}");
    }
    match mode_shapes(&path, "", &modes, &[2]) {
        Err(PlotError::Model(Error::InvalidArgument { name, reason })) => {
            assert_eq!(
                (name, reason.as_str()),
                ("which", "mode 2 asked of 2 modes")
            );
        }
        other => panic!("{other:?}"),
    }
    Ok(())
}

#[test]
fn road_psd_shades_the_classes_asked_for() -> Result<(), PlotError> {
    let path = file("road.svg");
    road_psd(
        &path,
        "classes",
        &[],
        &[crate::road::Iso8608::C, crate::road::Iso8608::D],
    )?;
    let svg = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(svg.contains("class C") && svg.contains("class D") && !svg.contains("class E"));
    assert!(matches!(
        road_psd(&path, "", &[], &[]),
        Err(PlotError::NoData { .. })
    ));
    Ok(())
}

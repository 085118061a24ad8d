//! The 3D gap of a segment to a zone with a floor or a ceiling, worked by
//! hand (module docs of `vertical`).

use super::*;

/// The square [0, 10] x [0, 10] with `limits`.
fn square(limits: Limits) -> Zone {
    let ring = vec![
        [0.0, 0.0],
        [10.0, 0.0],
        [10.0, 10.0],
        [0.0, 10.0],
        [0.0, 0.0],
    ];
    Zone::Polygon {
        rings: vec![ring],
        name: None,
        limits,
    }
}

fn ceiling(level: Level) -> Limits {
    Limits {
        lower: None,
        upper: Some(level),
    }
}

#[test]
fn over_a_ceiling_the_gap_is_the_hypotenuse_of_the_horizontal_and_vertical_gaps() {
    // 3 m east of the square, level at z = 130, over a ceiling at z = 100:
    // g = sqrt(3^2 + 30^2) = sqrt(909).
    let z = square(ceiling(Level::Abs(100.0)));
    let (a, b) = ([13.0, 0.0, 130.0], [13.0, 10.0, 130.0]);
    assert_eq!(z.gap(a, b), 3.0);
    assert_eq!(z.gap_3d(a, b, &0.0), 909f64.sqrt());
    // Right over it: the vertical gap alone.
    assert_eq!(z.gap_3d([5.0, 5.0, 130.0], [6.0, 5.0, 130.0], &0.0), 30.0);
    // Climbing from 90 to 130 the segment meets the zone's heights: the
    // horizontal gap, to the bit.
    assert_eq!(z.gap_3d([13.0, 0.0, 90.0], [13.0, 10.0, 130.0], &0.0), 3.0);
    // Touching the ceiling is in it.
    assert_eq!(z.gap_3d([5.0, 5.0, 100.0], [6.0, 5.0, 140.0], &0.0), 0.0);
}

#[test]
fn an_agl_limit_is_measured_above_the_ground_under_the_segment() {
    // Flat ground at 20: z = 110 is 90 m AGL, 30 m over a 60 m AGL ceiling.
    let z = square(ceiling(Level::Agl(60.0)));
    let (a, b) = ([4.0, 13.0, 110.0], [6.0, 13.0, 110.0]);
    assert_eq!(z.gap_3d(a, b, &20.0), 909f64.sqrt());
    // At 50 m AGL (z = 70) it is under the ceiling: the horizontal gap.
    assert_eq!(z.gap_3d([4.0, 13.0, 70.0], [6.0, 13.0, 70.0], &20.0), 3.0);
    // A floor at 120 m AGL and the segment at 90 m AGL: 30 m under it.
    let floor = square(Limits {
        lower: Some(Level::Agl(120.0)),
        upper: None,
    });
    assert_eq!(floor.gap_3d(a, b, &20.0), 909f64.sqrt());
    // A floor in heights at 150 and a ceiling AGL at 200 (z 220): the
    // segment at z 110 is 40 under the floor.
    let mixed = square(Limits {
        lower: Some(Level::Abs(150.0)),
        upper: Some(Level::Agl(200.0)),
    });
    assert_eq!(
        mixed.gap_3d([5.0, 5.0, 110.0], [6.0, 5.0, 110.0], &20.0),
        40.0
    );
    assert_eq!(
        mixed.gap_3d([5.0, 5.0, 160.0], [6.0, 5.0, 160.0], &20.0),
        0.0
    );
}

#[test]
fn a_start_under_a_floor_or_over_a_ceiling_is_not_blocked() {
    let zones = [square(ceiling(Level::Agl(60.0)))];
    // Ground at 10: z 100 is 90 m AGL, over the ceiling by 30.
    assert_eq!(first_blocking(&zones, [5.0, 5.0, 100.0], 10.0, 5.0), None);
    // z 60 is 50 m AGL, inside.
    assert_eq!(
        first_blocking(&zones, [5.0, 5.0, 60.0], 10.0, 5.0),
        Some((0, 0.0))
    );
}

#[test]
fn limits_round_trip_through_the_front_file_form_and_a_zone_without_them_writes_none() {
    let z = square(Limits {
        lower: Some(Level::Agl(0.0)),
        upper: Some(Level::Abs(812.5)),
    });
    let text = serde_json::to_string(&z).unwrap();
    assert!(
        text.contains(r#""limits":{"lower":{"agl":0.0},"upper":{"abs":812.5}}"#),
        "{text}"
    );
    assert_eq!(serde_json::from_str::<Zone>(&text).unwrap(), z);
    let plain = serde_json::to_string(&square(Limits::NONE)).unwrap();
    assert!(!plain.contains("limits"), "{plain}");
}

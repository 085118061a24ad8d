use super::results::LINE_START;
use super::*;

#[test]
fn fnv1a64_matches_the_published_test_vectors() {
    // From the FNV reference (Fowler, Noll, Vo): test vectors for FNV-1a 64.
    assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
    assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
    assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
}

#[test]
fn ranges_include_both_ends_and_keep_integers() {
    let v = parse_values(
        "t",
        "particles",
        &serde_json::json!({"from": 50, "to": 200, "steps": 4}),
    )
    .unwrap();
    assert_eq!(
        v,
        vec![
            Value::from(50u64),
            100u64.into(),
            150u64.into(),
            200u64.into()
        ]
    );
    let v = parse_values(
        "t",
        "kappa",
        &serde_json::json!({"from": 1, "to": 2, "steps": 3}),
    )
    .unwrap();
    assert_eq!(
        v,
        vec![Value::from(1u64), Value::from(1.5), Value::from(2u64)]
    );
}

#[test]
fn result_lines_start_as_the_torn_line_check_expects() {
    let line = ResultLine {
        run_id: "0123456789abcdef".into(),
        algorithm: "nmopso".into(),
        scenario: "field".into(),
        params: Params::default(),
        seed: 1,
        error: None,
        metrics: BTreeMap::new(),
    };
    let text = serde_json::to_string(&line).unwrap();
    assert!(text.starts_with(LINE_START), "{text}");
}

#[test]
fn shards_parse_and_reject_nonsense() {
    assert_eq!("2/5".parse::<Shard>(), Ok(Shard { k: 2, n: 5 }));
    assert!("5/5".parse::<Shard>().is_err());
    assert!("0/0".parse::<Shard>().is_err());
    assert!("a/b".parse::<Shard>().is_err());
}

//! `marey demo` runs, exits 0, and prints what the lecture predicts.

use std::process::Command;

fn demo() -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_marey"))
        .arg("demo")
        .output()
        .expect("run marey");
    assert!(
        out.status.success(),
        "exit status {:?}: {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

#[test]
fn quiz_names_the_four_rotations() {
    let text = demo();
    assert!(
        text.contains("| [0, 0, 0, 1]          | (+0, +0, +1)       | +180°"),
        "{text}"
    );
    assert!(
        text.contains("| [√2/2, 0, √2/2, 0]    | (+0, +1, +0)       | +90°"),
        "{text}"
    );
    assert!(
        text.contains("| [√2/2, -√2/2, 0, 0]   | (+1, +0, +0)       | -90°"),
        "{text}"
    );
}

#[test]
fn slerp_rate_is_constant_and_nlerp_is_not() {
    let text = demo();
    let rows: Vec<Vec<String>> = text
        .lines()
        .filter(|l| l.starts_with("|  0.") || l.starts_with("|  1.0 | 1.0000"))
        .map(|l| l.split('|').map(|c| c.trim().to_string()).collect())
        .collect();
    assert_eq!(rows.len(), 11, "{text}");
    let nlerp: Vec<f64> = rows.iter().map(|r| r[5].parse().unwrap()).collect();
    let slerp: Vec<f64> = rows.iter().map(|r| r[6].parse().unwrap()).collect();
    assert!(slerp.iter().all(|&s| (s - 160.0).abs() < 1e-9));
    assert!(
        nlerp[5] - nlerp[0] > 50.0,
        "nlerp speeds up in the middle: {nlerp:?}"
    );
}

#[test]
fn hermite_velocity_is_continuous_at_the_key() {
    let text = demo();
    let row = text
        .lines()
        .find(|l| l.starts_with("| 1.00 |"))
        .expect("row at t = 1");
    assert!(row.contains("2.0000") && row.contains("1.0000"), "{row}");
}

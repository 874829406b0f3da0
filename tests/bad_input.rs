//! Bad input gets a clear error naming the file, the field and the reason.

use gundamq::scenario::{load_map, random_map, RandomMapConfig};
use std::path::Path;

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn load_err(text: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, "bad.map", text);
    let msg = load_map(&p).unwrap_err().to_string();
    assert!(
        msg.starts_with(&p.display().to_string()),
        "error does not name the file: {msg}"
    );
    msg
}

#[test]
fn missing_file_is_named() {
    let err = load_map(Path::new("/no/such/dir/x.map")).unwrap_err().to_string();
    assert!(
        err.contains("/no/such/dir/x.map") && err.contains("No such file"),
        "{err}"
    );
}

#[test]
fn movingai_header_errors() {
    let e = load_err("type octile\nheight 2\nwidht 3\nmap\n...\n...\n");
    assert!(e.contains(":3: width: expected a `width` line"), "{e}");
    let e = load_err("type tile\nheight 2\nwidth 3\nmap\n...\n...\n");
    assert!(e.contains(":1: type: only `type octile`"), "{e}");
    let e = load_err("type octile\nheight -2\nwidth 3\nmap\n");
    assert!(e.contains(":2: height: expected a positive integer"), "{e}");
    let e = load_err("type octile\nheight 2\n");
    assert!(e.contains("width: file ends before the header is complete"), "{e}");
    let e = load_err("type octile\nheight 99999999999\nwidth 99999999999\nmap\n...\n");
    assert!(e.contains("row 1 has 3 characters"), "{e}");
}

#[test]
fn movingai_body_errors() {
    let e = load_err("type octile\nheight 2\nwidth 3\nmap\n...\n..\n");
    assert!(
        e.contains(":6: map: row 2 has 2 characters, the header says width 3"),
        "{e}"
    );
    let e = load_err("type octile\nheight 2\nwidth 3\nmap\n...\n");
    assert!(e.contains("found 1 rows, the header says height 2"), "{e}");
    let e = load_err("type octile\nheight 1\nwidth 3\nmap\n...\n...\n");
    assert!(e.contains("more than the 1 rows"), "{e}");
    let e = load_err("type octile\nheight 1\nwidth 3\nmap\n.X.\n");
    assert!(e.contains("unknown terrain `X` at column 2"), "{e}");
}

#[test]
fn movingai_terrain_and_orientation() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        &dir,
        "ok.map",
        "type octile\nheight 2\nwidth 7\nmap\n.G@OTSW\n@......\n",
    );
    let m = load_map(&p).unwrap();
    let g = m.grid;
    // File row 0 is the top row (y = 1 here).
    let top: Vec<bool> = (0..7).map(|x| g.is_blocked(gundamq::grid::Cell::new(x, 1))).collect();
    assert_eq!(top, [false, false, true, true, true, true, true]);
    assert!(g.is_blocked(gundamq::grid::Cell::new(0, 0)) && g.is_free(gundamq::grid::Cell::new(1, 0)));
}

#[test]
fn ascii_errors() {
    let e = load_err("..S\n.#\n");
    assert!(e.contains(":2: map: row 2 has 2 characters"), "{e}");
    let e = load_err("S.S\n...\n");
    assert!(e.contains(":1: start: more than one `S`"), "{e}");
    let e = load_err("..?\n");
    assert!(e.contains("unknown character `?`"), "{e}");
    let e = load_err("\n\n");
    assert!(e.contains("no rows"), "{e}");
}

#[test]
fn density_outside_unit_interval() {
    for d in [1.0, -0.01, 2.0, f64::INFINITY] {
        let e = random_map(&RandomMapConfig {
            density: d,
            ..Default::default()
        })
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("density: must be in [0, 1)"), "{e}");
    }
}

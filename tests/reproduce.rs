//! `gundamq reproduce --quick` through the real binary: every table exists,
//! has every row, and parses; the figures and the README are written.

use std::process::Command;

fn csv(path: &std::path::Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

/// Every field of the columns `numeric` parses as a number (or is empty: no success).
fn numeric(rows: &[Vec<String>], columns: std::ops::Range<usize>, file: &str) {
    for row in &rows[1..] {
        for c in columns.clone() {
            let f = &row[c];
            assert!(
                f.is_empty() || f == "–" || f.parse::<f64>().is_ok(),
                "{file}: `{f}` in {row:?}"
            );
        }
    }
}

#[test]
fn quick_reproduction_writes_every_table_row_and_figure() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    let models = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let o = Command::new(env!("CARGO_BIN_EXE_gundamq"))
        .args(["reproduce", "--quick", "--train-steps", "80", "--commit", "test"])
        .arg("--out")
        .arg(&out)
        .arg("--models")
        .arg(&models)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let t1 = csv(&out.join("table1.csv"));
    let algos = [
        "gundamq",
        "astar",
        "dijkstra",
        "bfs",
        "rrt",
        "rrt-star",
        "greedy",
        "greedy-escape",
    ];
    for mode in ["grid", "continuous"] {
        for a in algos {
            assert!(t1.iter().any(|r| r[0] == a && r[1] == mode), "table1 lacks {a} {mode}");
        }
        for a in ["rrt", "rrt-star"] {
            assert!(
                t1.iter().any(|r| r[0] == format!("{a} (4 seeds)") && r[1] == mode),
                "table1 lacks {a} more seeds"
            );
        }
    }
    assert_eq!(t1.len(), 1 + 2 * 8 + 2 * 2);
    numeric(&t1, 2..11, "table1");

    let t2 = csv(&out.join("table2.csv"));
    for v in ["full", "a1", "a2", "a3", "dqn", "d3qn"] {
        for mode in ["grid", "continuous"] {
            assert!(t2.iter().any(|r| r[0] == v && r[1] == mode), "table2 lacks {v} {mode}");
        }
    }
    // With models/fine-grid/ beside them, the model shipped before the
    // decision grid keeps a row per mode.
    let reference = models.join("fine-grid/gundamq-fine-grid.bpk");
    let fine = 2 * usize::from(reference.exists());
    assert_eq!(t2.iter().filter(|r| r[0] == "full (fine grid)").count(), fine);
    assert_eq!(t2.len(), 1 + 12 + fine);
    numeric(&t2, 2..8, "table2");

    let t3 = csv(&out.join("table3.csv"));
    for a in [
        "gundamq",
        "astar",
        "rrt",
        "adaptive-astar",
        "dstar-lite",
        "greedy",
        "greedy-escape",
    ] {
        assert_eq!(t3.iter().filter(|r| r[0] == a).count(), 2, "table3 rows of {a}");
    }
    numeric(&t3, 2..9, "table3");

    let t4 = csv(&out.join("table4.csv"));
    assert_eq!(t4.len(), 1 + 4 * 2);
    for d in ["0.05", "0.15", "0.25", "0.35"] {
        assert_eq!(t4.iter().filter(|r| r[0] == d).count(), 2, "table4 density {d}");
    }
    assert_eq!(t4[0].len(), 2 + 5, "gundamq, astar, rrt and the two baselines");
    numeric(&t4, 2..7, "table4");
    for r in &t4[1..] {
        for f in &r[2..7] {
            assert!((0.0..=1.0).contains(&f.parse::<f64>().unwrap()));
        }
    }

    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    assert!(readme.contains("quick mode"), "the quick run must say so");
    for t in [
        "## Table I",
        "## Table II",
        "## Table III",
        "## Table IV",
        "claims against our measurements",
        "what the network adds over the greedy rule",
        "greedy (baseline)",
    ] {
        assert!(readme.contains(t), "README lacks {t}");
    }
    for f in [
        "success-rate.svg",
        "success-vs-density.svg",
        "trajectories-maze.svg",
        "trajectories-simple.svg",
        "trajectories-complex.svg",
        "trajectories-spiral.svg",
        "trajectories-dynamic-15.svg",
    ] {
        let svg = std::fs::read_to_string(out.join("figures").join(f)).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "{f}");
        // The PNG beside it: the signature, and an IHDR at least 200 px wide.
        let png = std::fs::read(out.join("figures").join(f).with_extension("png")).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{f}");
        let width = u32::from_be_bytes(png[16..20].try_into().unwrap());
        assert!(width >= 200, "{f}: {width} px");
    }
    let fig5 = std::fs::read_to_string(out.join("figures/trajectories-dynamic-15.svg")).unwrap();
    assert!(fig5.contains("#d62728"), "appeared obstacles in red");
}

//! `sweep --shard K/N` and `merge` (issue 27): a campaign split over machines joins into what
//! the whole campaign writes, byte for byte, and parts that are not one campaign's are refused.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

const FILE: &str = "scenarios/sweep-paper-circle.toml";
const SMALL: &str = "sweep.cases=31";

fn waylay(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_waylay")).args(args).current_dir(root()).output().unwrap()
}

fn ok(args: &[&str]) -> String {
    let o = waylay(args);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

fn refused(args: &[&str], needle: &str) {
    let o = waylay(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err}");
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Without its `wrote` lines, which name the folder.
fn printed(text: &str) -> String {
    text.lines().filter(|l| !l.starts_with("wrote ")).collect::<Vec<_>>().join("\n")
}

#[test]
fn the_parts_of_a_campaign_merge_into_the_whole_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole");
    let table = ok(&["--set", SMALL, "sweep", FILE, "--out", path(&whole), "--quiet"]);
    let parts: Vec<PathBuf> = (0..3).map(|k| dir.path().join(format!("part-{k}"))).collect();
    for (k, p) in parts.iter().enumerate() {
        let said =
            ok(&["--set", SMALL, "sweep", FILE, "--shard", &format!("{k}/3"), "--out", path(p), "--quiet"]);
        assert!(said.contains(&format!("part {k} of 3: cases")), "{said}");
    }
    let merged = dir.path().join("merged");
    // In any order on the command line.
    let args = [
        "--set",
        SMALL,
        "merge",
        FILE,
        path(&parts[2]),
        path(&parts[0]),
        path(&parts[1]),
        "--out",
        path(&merged),
    ];
    assert_eq!(printed(&ok(&args)), printed(&table));
    let mut names: Vec<_> = std::fs::read_dir(&whole).unwrap().map(|e| e.unwrap().file_name()).collect();
    names.sort();
    assert!(names.len() >= 5, "{names:?}");
    for name in names {
        let (a, b) = (std::fs::read(whole.join(&name)).unwrap(), std::fs::read(merged.join(&name)).unwrap());
        assert!(a == b, "{name:?} differs");
    }
}

#[test]
fn shards_that_are_not_one_campaigns_parts_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let part = |k: usize, n: usize, set: &str| {
        let p = dir.path().join(format!("{set}-{k}-{n}"));
        ok(&["--set", set, "sweep", FILE, "--shard", &format!("{k}/{n}"), "--out", path(&p), "--quiet"]);
        p
    };
    for bad in ["5/4", "0/0", "1", "3/-1", "a/b", "0/100001"] {
        refused(&["sweep", FILE, "--shard", bad, "--out", path(&dir.path().join("x"))], "expected K/N");
    }
    refused(&["sweep", FILE, "--shard", "0/2"], "--shard needs --out");
    let (a0, a1) = (part(0, 2, SMALL), part(1, 2, SMALL));
    refused(&["--set", SMALL, "merge", FILE, path(&a0)], "exactly once");
    refused(&["--set", SMALL, "merge", FILE, path(&a0), path(&a0), path(&a1)], "exactly once");
    let other = part(1, 2, "sweep.cases=32");
    refused(&["--set", SMALL, "merge", FILE, path(&a0), path(&other)], "another campaign");
    refused(&["merge", FILE, path(&a0), path(&a1)], "another campaign");
    // A run's number edited, a row dropped: the part is not what its campaign ran.
    let csv = a1.join("runs.csv");
    let text = std::fs::read_to_string(&csv).unwrap();
    let edited: Vec<&str> = text.lines().collect();
    std::fs::write(&csv, format!("{}\n", edited[..edited.len() - 1].join("\n"))).unwrap();
    refused(&["--set", SMALL, "merge", FILE, path(&a0), path(&a1)], "not the runs of part 1/2");
    let row = edited[1].split(',').collect::<Vec<_>>();
    let mut changed = row.clone();
    // The start's x (column 4) of the part's first case moved.
    changed[4] = if row[4] == "0.5" { "0.25" } else { "0.5" };
    let text2 = text.replacen(edited[1], &changed.join(","), 1);
    std::fs::write(&csv, text2).unwrap();
    refused(&["--set", SMALL, "merge", FILE, path(&a0), path(&a1)], "runs.csv:2: case");
    std::fs::remove_file(a1.join("shard.json")).unwrap();
    refused(&["--set", SMALL, "merge", FILE, path(&a0), path(&a1)], "shard.json");
}

//! `lightshow conform --random N --seed S` and `--case-from FILE` end to end, validation on.

mod bin_support;

use bin_support::{assert_fails_with, lightshow, scratch, stderr};

fn stdout(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

#[test]
fn a_random_run_agrees_and_writes_its_summary() {
    let dir = scratch("random-run");
    let report = dir.join("report");
    let output = lightshow(
        &[
            "conform",
            "--random",
            "28",
            "--seed",
            "9",
            "--report",
            report.to_str().unwrap(),
        ],
        &[],
    );
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(
        stdout(&output).contains("28 random cases (seed 9)"),
        "{}",
        stdout(&output)
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(report.join("random-summary.json")).unwrap()).unwrap();
    assert_eq!(summary["cases"], 28);
    assert_eq!(summary["seed"], 9);
    assert_eq!(summary["validation"], true);
    let areas = summary["per_area"].as_array().unwrap();
    // Seven areas, four cases each.
    assert_eq!(areas.len(), 7);
    for area in areas {
        assert_eq!(area["ran"], 4, "{area}");
        assert_eq!(area["disagreed"], 0, "{area}");
    }
    assert!(
        !report.join("random").exists(),
        "no reproducer without a disagreement"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn case_from_reruns_a_reproducer_and_refuses_what_is_not_one() {
    let dir = scratch("random-case-from");
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../lightshow-conform/tests/data/random/raster-centre-on-an-edge.toml"
    );
    let output = lightshow(
        &["conform", "--case-from", file, "--report", dir.to_str().unwrap()],
        &[],
    );
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(
        stdout(&output).contains("agrees with the oracle"),
        "{}",
        stdout(&output)
    );
    assert!(dir.join("images/case-from-raster-73/actual.png").is_file());

    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "seed = 1\n[case]\narea = \"blend\"\n").unwrap();
    let output = lightshow(
        &[
            "conform",
            "--case-from",
            bad.to_str().unwrap(),
            "--report",
            dir.to_str().unwrap(),
        ],
        &[],
    );
    assert_fails_with(&output, "random-case reproducer");
    assert_fails_with(&output, "bad.toml");

    let output = lightshow(&["conform", "--random", "3", "--random-areas", "shadows"], &[]);
    assert_fails_with(
        &output,
        "the areas are sampler, raster, fog, blend, lights, combiners",
    );

    // Registry selections mean nothing to a random run: refused, not ignored.
    let output = lightshow(&["conform", "--random", "3", "--filter", "fog"], &[]);
    assert_fails_with(&output, "cannot be used with");
    std::fs::remove_dir_all(dir).unwrap();
}

//! The conformance report as a person opens it: `report.html` in headless Chromium (Debian's
//! `chromium`, which `scripts/install-deps.sh` installs), screenshot and DOM. The page must
//! not be blank, its header must describe the run (version, commit, device, validation), the
//! summary table must be there, one case's images must load (the screenshot holds the clear
//! colour the case's image has), and no absolute path of this machine may appear.

mod bin_support;

use std::path::Path;
use std::process::Command;

use bin_support::{lightshow, scratch, stderr};

/// Runs Chromium headless on `page` with `args`; fails (never skips) when it is missing.
fn chromium(page: &Path, args: &[&str]) -> std::process::Output {
    let binary = std::env::var("LIGHTSHOW_CHROMIUM").unwrap_or_else(|_| "chromium".into());
    Command::new(&binary)
        // Root in CI: Chromium's sandbox needs user namespaces it may not have there.
        .args(["--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars"])
        .args(args)
        .arg(format!("file://{}", page.display()))
        .output()
        .unwrap_or_else(|e| {
            panic!("cannot run {binary} ({e}): install it with `sudo apt-get install chromium` (scripts/install-deps.sh does)")
        })
}

#[test]
fn report_opens_in_headless_chromium() {
    let dir = scratch("report-browser");
    let report = dir.join("report");
    let output = lightshow(
        &[
            "conform",
            "--filter",
            "clear_colour,texture_noperspective",
            "--report",
            report.to_str().unwrap(),
        ],
        &[],
    );
    assert!(output.status.success(), "conform failed: {}", stderr(&output));
    let page = report.canonicalize().unwrap().join("report.html");

    let dom = chromium(&page, &["--dump-dom"]);
    assert!(dom.status.success(), "chromium --dump-dom: {}", stderr(&dom));
    let dom = String::from_utf8_lossy(&dom.stdout);
    for needle in [
        "<th>lightshow</th>",
        "commit ",
        "<th>validation</th><td>on:",
        "<th>device</th>",
        "<h2>Summary</h2>",
        "class=\"Pass\"",
        "class=\"ExpectedFail\"",
        "known defect `lavapipe-noperspective-corner`",
        "images/clear_colour/actual.png",
    ] {
        assert!(dom.contains(needle), "the rendered page has no {needle:?}");
    }
    let root = report.canonicalize().unwrap();
    assert!(
        !dom.contains(&root.display().to_string()),
        "the page names this machine's path {}",
        root.display()
    );

    let shot = dir.join("shot.png");
    let run = chromium(
        &page,
        &[
            "--window-size=1200,1000",
            &format!("--screenshot={}", shot.display()),
        ],
    );
    assert!(run.status.success(), "chromium --screenshot: {}", stderr(&run));
    let shot = image::open(&shot).unwrap().to_rgb8();
    let ink = shot.pixels().filter(|p| p.0.iter().any(|&c| c < 200)).count();
    assert!(
        ink > (shot.width() * shot.height()) as usize / 20,
        "the screenshot is blank: {ink} dark pixels"
    );
    // The clear_colour case's images are one colour; three 256-px thumbnails of it show.
    let clear = image::open(report.join("images/clear_colour/actual.png"))
        .unwrap()
        .to_rgb8();
    let colour = clear.get_pixel(0, 0).0;
    let shown = shot
        .pixels()
        .filter(|p| (0..3).all(|c| p.0[c].abs_diff(colour[c]) <= 2))
        .count();
    assert!(
        shown > 2 * 200 * 150,
        "the case's images did not load: {shown} pixels of its colour {colour:?}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

//! Confinement, file types and budgets, on files made in a scratch folder.

use std::path::{Path, PathBuf};

use super::*;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lightshow-files-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("model")).unwrap();
    std::fs::write(dir.join("model/inside.bin"), b"inside").unwrap();
    std::fs::write(dir.join("secret.txt"), b"secret").unwrap();
    dir
}

fn scope(dir: &Path) -> ReadScope {
    ReadScope::new(&dir.join("model"), &LoadOptions::default()).unwrap()
}

#[test]
fn references_inside_the_folder_resolve() {
    let dir = scratch("inside");
    std::fs::create_dir_all(dir.join("model/sub dir")).unwrap();
    std::fs::write(dir.join("model/sub dir/ü é.png"), b"x").unwrap();
    let s = scope(&dir);
    assert!(s.resolve_uri("inside.bin").unwrap().ends_with("model/inside.bin"));
    assert!(
        s.resolve_uri("./sub%20dir/../inside.bin")
            .unwrap()
            .ends_with("model/inside.bin")
    );
    assert!(
        s.resolve_uri("sub dir/%C3%BC%20%C3%A9.png")
            .unwrap()
            .ends_with("ü é.png")
    );
    assert!(s.resolve_uri("sub%20dir/ü é.png").is_ok());
    assert!(s.resolve_path("sub dir/ü é.png").is_ok());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn escapes_are_refused_naming_the_reference_and_the_rule() {
    let dir = scratch("escape");
    let s = scope(&dir);
    let secret = dir.join("secret.txt");
    let cases = [
        ("../secret.txt".to_string(), "outside"),
        ("%2e%2e/secret.txt".to_string(), "outside"),
        ("..%2Fsecret.txt".to_string(), "outside"),
        (secret.display().to_string(), "absolute path"),
        (format!("file://{}", secret.display()), "`file:` URI"),
        (format!("file:{}", secret.display()), "`file:` URI"),
        ("http://example.com/a.bin".to_string(), "`http:` URI"),
        ("/dev/zero".to_string(), "absolute path"),
        ("%00inside.bin".to_string(), "NUL"),
        ("inside.bin%zz".to_string(), "percent-escape"),
        ("%ff%fe.bin".to_string(), "No such file"),
    ];
    for (uri, rule) in cases {
        let e = s.resolve_uri(&uri).unwrap_err().to_string();
        assert!(e.contains(rule), "{uri}: {e}");
        if rule != "No such file" {
            assert!(e.contains(&uri), "{uri}: the message does not name it: {e}");
        }
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[cfg(unix)]
#[test]
fn a_symlink_out_of_the_folder_is_refused_and_one_inside_followed() {
    let dir = scratch("symlink");
    std::os::unix::fs::symlink(dir.join("secret.txt"), dir.join("model/leak.bin")).unwrap();
    std::os::unix::fs::symlink("inside.bin", dir.join("model/alias.bin")).unwrap();
    let s = scope(&dir);
    let e = s.resolve_uri("leak.bin").unwrap_err().to_string();
    assert!(e.contains("outside") && e.contains("secret.txt"), "{e}");
    assert!(s.resolve_uri("alias.bin").unwrap().ends_with("inside.bin"));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn allowed_folders_widen_the_scope() {
    let dir = scratch("allow");
    std::fs::create_dir_all(dir.join("shared")).unwrap();
    std::fs::write(dir.join("shared/a.png"), b"x").unwrap();
    let narrow = scope(&dir);
    assert!(narrow.resolve_uri("../shared/a.png").is_err());
    let wide = ReadScope::new(
        &dir.join("model"),
        &LoadOptions::default().allow_path(dir.join("shared")),
    )
    .unwrap();
    assert!(wide.resolve_uri("../shared/a.png").is_ok());
    let absolute = dir.join("shared/a.png").display().to_string();
    assert!(wide.resolve_path(&absolute).is_ok());
    assert!(narrow.resolve_path(&absolute).is_err());
    // Still not the rest of the tree.
    assert!(wide.resolve_uri("../secret.txt").is_err());
    std::fs::remove_dir_all(dir).unwrap();
}

#[cfg(unix)]
#[test]
fn only_regular_files_are_read_and_never_past_the_limit() {
    let dir = scratch("regular");
    let fifo = dir.join("model/pipe.bin");
    let path = std::ffi::CString::new(fifo.display().to_string()).unwrap();
    // SAFETY: a path we own, made into a FIFO.
    assert_eq!(unsafe { libc::mkfifo(path.as_ptr(), 0o600) }, 0);
    let start = std::time::Instant::now();
    let e = read_regular(&fifo, 1 << 20, "test").unwrap_err().to_string();
    assert!(e.contains("a FIFO"), "{e}");
    assert!(start.elapsed().as_secs() < 5, "opening a FIFO blocked");
    let e = read_regular(Path::new("/dev/zero"), 1 << 20, "test")
        .unwrap_err()
        .to_string();
    assert!(e.contains("a character device"), "{e}");
    let e = read_regular(&dir.join("model"), 1 << 20, "test")
        .unwrap_err()
        .to_string();
    assert!(e.contains("a directory"), "{e}");
    let e = read_regular(&dir.join("model/inside.bin"), 3, "the limit")
        .unwrap_err()
        .to_string();
    assert!(e.contains("6 bytes") && e.contains("the limit"), "{e}");
    assert_eq!(
        read_regular_exact(&dir.join("model/inside.bin"), 3).unwrap(),
        b"ins"
    );
    let e = read_regular_exact(&dir.join("model/inside.bin"), 9)
        .unwrap_err()
        .to_string();
    assert!(e.contains("9 are declared"), "{e}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_budget_refuses_what_does_not_fit_and_says_how_much() {
    let budget = MemoryBudget::new(1000);
    budget.charge(600, || "first".into()).unwrap();
    let e = budget
        .charge(500, || "image 2 (11000x11000)".into())
        .unwrap_err()
        .to_string();
    assert!(e.contains("image 2 (11000x11000) needs 500 bytes more, with 600 bytes already used of the 1000 bytes allowed"), "{e}");
    assert_eq!(budget.used(), 600);
    // Exactly filling the budget is allowed; a byte more is not.
    budget.charge(400, || "the rest".into()).unwrap();
    assert_eq!(budget.remaining(), 0);
    assert!(budget.charge(1, || "one more".into()).is_err());
    assert!(default_memory_budget() >= 1 << 20);
}

#[test]
fn an_empty_allowed_folder_allows_nothing() {
    // `LIGHTSHOW_ALLOW_PATH=:` or `allow_path("")`: not the current folder.
    let dir = scratch("empty-allow");
    let scope = ReadScope::new(&dir.join("model"), &LoadOptions::default().allow_path("")).unwrap();
    assert!(scope.resolve_uri("../secret.txt").is_err());
    let cwd_file = std::env::current_dir().unwrap().join("Cargo.toml");
    assert!(scope.resolve_path(&cwd_file.display().to_string()).is_err());
    std::fs::remove_dir_all(dir).unwrap();
}

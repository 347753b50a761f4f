//! The interactive HTML pages, opened in a real browser: headless Chromium loads a page with
//! every network request sent to a dead proxy (so a page that needed the network would fail),
//! and the page's own record says whether every figure rendered and whether any script error
//! or `console.error` happened. The full report (every section but the time response) and the
//! simulate page (the time response) are loaded; the other commands' pages are the same
//! sections, checked for their figures without a browser. A screenshot of the report is kept
//! as `target/tmp/html/report.png`.
//!
//! Chromium comes from `ROTORCRACK_CHROMIUM` or `chromium` on the PATH; the README's test
//! command (`cargo xtask test`) installs Debian's package when it is missing.

use std::path::{Path, PathBuf};
use std::process::Command;

fn chromium() -> PathBuf {
    if let Some(p) = std::env::var_os("ROTORCRACK_CHROMIUM") {
        return PathBuf::from(p);
    }
    for dir in std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default()) {
        for name in ["chromium", "chromium-browser"] {
            let p = dir.join(name);
            if p.is_file() {
                return p;
            }
        }
    }
    panic!(
        "the browser test needs headless Chromium: install it (Debian: apt-get install chromium) \
         or run the README's test command `cargo xtask test`, which does"
    );
}

fn browser(args: &[&str], page: &Path) -> String {
    let url = format!(
        "file://{}",
        page.canonicalize().expect("page exists").display()
    );
    let out = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--hide-scrollbars",
            // any request that leaves the machine goes nowhere
            "--proxy-server=127.0.0.1:9",
            "--proxy-bypass-list=<-loopback>",
            "--virtual-time-budget=20000",
        ])
        .args(args)
        .arg(url)
        .output()
        .expect("chromium runs");
    assert!(
        out.status.success(),
        "chromium failed on {}: {}",
        page.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn attribute(dom: &str, name: &str) -> Option<usize> {
    let key = format!("{name}=\"");
    let start = dom.find(&key)? + key.len();
    let end = dom[start..].find('"')? + start;
    dom[start..end].parse().ok()
}

/// Load `page` (with the extra Chromium `args`), assert that all of its figures rendered without
/// a script error, and return the number of figures.
fn check_page(page: &Path, args: &[&str]) -> usize {
    let mut all = vec!["--dump-dom"];
    all.extend_from_slice(args);
    let dom = browser(&all, page);
    let expected = attribute(&dom, "data-plots-expected").expect("the page counts its figures");
    let rendered = attribute(&dom, "data-plots-rendered").unwrap_or(0);
    let errors = attribute(&dom, "data-errors").unwrap_or(usize::MAX);
    let shown = dom
        .find("id=\"report-errors\"")
        .map(|i| dom[i..].chars().take(600).collect::<String>())
        .unwrap_or_default();
    assert!(expected > 0, "{}: no figures", page.display());
    assert_eq!(
        (rendered, errors),
        (expected, 0),
        "{}: {rendered} of {expected} figures rendered, {errors} errors: {shown}",
        page.display()
    );
    // plotly draws each 2-D figure as SVG: one main-svg layer pair per figure at least
    let svgs = dom.matches("class=\"main-svg\"").count();
    assert!(
        svgs >= expected,
        "{}: {svgs} plot layers for {expected} figures",
        page.display()
    );
    expected
}

/// The figure documents of a page, parsed (without a browser).
fn figures_of(html: &str) -> Vec<serde_json::Value> {
    let open = "class=\"figure-data\"";
    html.match_indices(open)
        .map(|(i, _)| {
            let start = i + html[i..].find('>').expect("tag ends") + 1;
            let end = start + html[start..].find("</script>").expect("script ends");
            serde_json::from_str(&html[start..end]).expect("a figure is JSON")
        })
        .collect()
}

fn rotorcrack(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_rotorcrack"))
        .args(args)
        .output()
        .expect("binary runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn every_page_renders_offline_in_a_browser_without_errors() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("html");
    std::fs::create_dir_all(&dir).unwrap();
    let page = |name: &str| dir.join(name).display().to_string();
    let compressor = "examples/models/stepped_compressor.toml";
    let measured = "examples/measurements/stepped_compressor_crack.json";
    let pages: Vec<(String, Vec<String>, usize)> = vec![
        (
            "report.html".into(),
            vec![
                "report".into(),
                compressor.into(),
                "--measured".into(),
                measured.into(),
            ],
            // rotor, 6 mode shapes, Campbell + stability, Bode, 3 crack maps, misfit + frequencies
            1 + 6 + 2 + 1 + 3 + 2,
        ),
        (
            "campbell.html".into(),
            vec![
                "campbell".into(),
                "--speeds-rpm".into(),
                "0:20000:21".into(),
            ],
            3,
        ),
        (
            "modal.html".into(),
            vec!["modal".into(), "--modes".into(), "3".into()],
            4,
        ),
        (
            "unbalance.html".into(),
            vec![
                "unbalance".into(),
                "--speeds-rpm".into(),
                "500:8000:40".into(),
            ],
            2,
        ),
        (
            "simulate.html".into(),
            vec![
                "simulate".into(),
                "--crack".into(),
                "0.35:0.5:0".into(),
                "--speed-rpm".into(),
                "2470".into(),
                "--duration".into(),
                "0.5".into(),
                "--quiet".into(),
            ],
            4,
        ),
        (
            "sweep.html".into(),
            vec![
                "sweep".into(),
                "--crack-position".into(),
                "0.1:0.9:5".into(),
                "--depth-ratio".into(),
                "0.1:0.5:3".into(),
                "--modes".into(),
                "2".into(),
                "--quiet".into(),
            ],
            3,
        ),
        (
            "identify.html".into(),
            vec![
                "identify".into(),
                compressor.into(),
                "--measured".into(),
                measured.into(),
                "--quiet".into(),
            ],
            3,
        ),
    ];
    std::thread::scope(|scope| {
        let handles: Vec<_> = pages
            .iter()
            .map(|(name, args, figures)| {
                let path = page(name);
                let dir = &dir;
                scope.spawn(move || {
                    let mut all: Vec<&str> = args.iter().map(String::as_str).collect();
                    all.extend(["--html", &path]);
                    rotorcrack(&all);
                    let html = std::fs::read_to_string(&path).unwrap();
                    // nothing is loaded from elsewhere: no external script, style, image or
                    // frame (plotly.js mentions web addresses for map tiles the pages never use;
                    // the dead proxy of `browser` catches any request that is made)
                    for external in [
                        "<script src",
                        "<link",
                        "<img",
                        "<iframe",
                        "url(http",
                        "@import",
                    ] {
                        assert!(!html.contains(external), "{name} refers to {external}");
                    }
                    let documents = figures_of(&html);
                    assert_eq!(documents.len(), *figures, "{name}");
                    for d in &documents {
                        assert!(
                            !d["data"].as_array().expect("traces").is_empty(),
                            "{name}: empty figure"
                        );
                    }
                    match name.as_str() {
                        // with a screenshot of the whole report, for a person to look at
                        "report.html" => {
                            let shot = dir.join("report.png");
                            let dom = check_page(
                                Path::new(&path),
                                &[
                                    "--window-size=1300,9000",
                                    &format!("--screenshot={}", shot.display()),
                                ],
                            );
                            assert_eq!(dom, *figures);
                            let png = std::fs::read(&shot).expect("screenshot written");
                            assert!(
                                png.starts_with(b"\x89PNG") && png.len() > 100_000,
                                "{} bytes",
                                png.len()
                            );
                        }
                        "simulate.html" => assert_eq!(check_page(Path::new(&path), &[]), *figures),
                        _ => {}
                    }
                })
            })
            .collect();
        for h in handles {
            h.join().expect("page checked");
        }
    });
}

#[test]
fn an_unwritable_page_is_an_error_naming_the_file() {
    let out = Command::new(env!("CARGO_BIN_EXE_rotorcrack"))
        .args([
            "campbell",
            "--speeds-rpm",
            "0:1000:3",
            "--html",
            "/nonexistent-dir/page.html",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/nonexistent-dir/page.html"), "{err}");
}

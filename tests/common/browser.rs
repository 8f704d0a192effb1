//! Headless-Chromium check of a self-contained HTML page, for integration tests.
//!
//! Needs Debian's `chromium` (`apt-get install -y chromium`), `tempfile` and
//! `resvg` (dev-dependencies) and `libc` (a dependency).
//!
//! How it works (Chromium 156, Debian bookworm): Chromium's `--enable-logging=stderr`
//! prints every console message as `INFO:CONSOLE ... "text", source: URL (line)`
//! without its level, and prints nothing at all for a resource that failed to
//! load. So the page is checked through an instrumented copy in a temporary
//! folder: a `<base href>` pointing at the page's own folder (relative links still
//! resolve) and a first `<script>` that reports `console.error`, uncaught errors,
//! unhandled rejections, resources that failed to load and broken images as
//! console lines tagged `FQ-PAGE-ERROR`, then `FQ-PAGE-LOADED` on `load`. No
//! `FQ-PAGE-LOADED` line is itself an error, so a Chromium that stops logging
//! console lines fails the check instead of passing it. The screenshot is of the
//! instrumented copy, which draws the same as the page. Chromium runs in its own
//! process group with its own profile folder, and the whole group is killed after
//! the run or after 60 s.

use std::path::Path;

/// The script put first into the page's `<head>`.
const PROBE: &str = r#"<script>(function () {
  var tag = "FQ-PAGE-ERROR ";
  var log = console.log.bind(console);
  var orig = console.error;
  function str(a) { try { return String(a); } catch (e) { return "?"; } }
  console.error = function () {
    log(tag + "console.error: " + Array.prototype.map.call(arguments, str).join(" ").replace(/\s+/g, " "));
    return orig.apply(console, arguments);
  };
  window.addEventListener("error", function (e) {
    var t = e.target;
    if (t && t !== window && t.tagName) {
      var src = t.currentSrc || t.src || t.href || (t.getAttribute && (t.getAttribute("href") || t.getAttribute("xlink:href"))) || "";
      if (src && src.baseVal !== undefined) { src = src.baseVal; }
      log(tag + "failed to load <" + t.tagName.toLowerCase() + "> " + str(src));
    } else {
      log(tag + "uncaught: " + str(e.message || e.error || e).replace(/\s+/g, " "));
    }
  }, true);
  window.addEventListener("unhandledrejection", function (e) {
    log(tag + "unhandled rejection: " + str(e.reason).replace(/\s+/g, " "));
  });
  window.addEventListener("load", function () {
    var imgs = document.images;
    for (var i = 0; i < imgs.length; i++) {
      if (!imgs[i].complete || imgs[i].naturalWidth === 0) { log(tag + "broken image " + imgs[i].src); }
    }
    log("FQ-PAGE-LOADED");
  });
})();</script>"#;

/// How long Chromium may take before it is killed.
const TIMEOUT: std::time::Duration = std::time::Duration::from_secs(60);

/// Load `html` in headless Chromium (`chromium`, else `chromium-browser`), write a
/// 1400×2000 screenshot to `out_png`, and fail with every problem found: Chromium
/// missing, crashed or timed out (60 s); a console error, an uncaught exception or
/// rejection, a resource that failed to load or a broken image; a page that never
/// fired `load`; a screenshot that is missing, undecodable or blank (fewer than
/// 0.5 % non-white pixels or fewer than 8 distinct colours).
pub fn check_page_in_chromium(html: &Path, out_png: &Path) -> Result<(), String> {
    use std::os::unix::process::CommandExt;
    use std::process::{Command, Stdio};

    let html = html
        .canonicalize()
        .map_err(|e| format!("{}: {e}", html.display()))?;
    let text = std::fs::read_to_string(&html).map_err(|e| format!("{}: {e}", html.display()))?;
    let dir = html.parent().ok_or("the page has no folder")?;
    let work = tempfile::tempdir().map_err(|e| format!("temp dir: {e}"))?;
    let copy = work.path().join("page.html");
    let head = format!(
        "<base href=\"{}/\">{PROBE}",
        file_url(dir).replace('"', "%22")
    );
    std::fs::write(&copy, inject_into_head(&text, &head))
        .map_err(|e| format!("write copy: {e}"))?;
    if let Some(parent) = out_png.parent() {
        std::fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
    }
    let _ = std::fs::remove_file(out_png);
    let out_png_abs = std::env::current_dir()
        .map(|d| d.join(out_png))
        .unwrap_or_else(|_| out_png.to_path_buf());

    let bin = ["chromium", "chromium-browser"]
        .into_iter()
        .find(|b| {
            Command::new(b)
                .arg("--version")
                .stdin(Stdio::null())
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .status()
                .is_ok_and(|s| s.success())
        })
        .ok_or("no chromium or chromium-browser on PATH (apt-get install -y chromium)")?;

    let stderr_path = work.path().join("stderr.txt");
    let stdout_path = work.path().join("stdout.txt");
    let file = |p: &Path| std::fs::File::create(p).map_err(|e| format!("{}: {e}", p.display()));
    let mut child = Command::new(bin)
        .args([
            "--headless",
            "--disable-gpu",
            "--no-sandbox",
            "--no-first-run",
            "--no-default-browser-check",
            "--disable-extensions",
            "--disable-dev-shm-usage",
            "--hide-scrollbars",
            "--enable-logging=stderr",
            "--v=0",
            "--window-size=1400,2000",
        ])
        .arg(format!(
            "--user-data-dir={}",
            work.path().join("profile").display()
        ))
        .arg(format!("--screenshot={}", out_png_abs.display()))
        .arg(file_url(&copy))
        .stdin(Stdio::null())
        .stdout(file(&stdout_path)?)
        .stderr(file(&stderr_path)?)
        .process_group(0)
        .spawn()
        .map_err(|e| format!("{bin}: {e}"))?;
    let pgid = child.id() as i32;
    let kill_group = || {
        // SAFETY: kill(2) on the process group this function created; no memory involved.
        unsafe {
            libc::kill(-pgid, libc::SIGKILL);
        }
    };
    let start = std::time::Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(s)) => break Ok(s),
            Ok(None) if start.elapsed() > TIMEOUT => {
                kill_group();
                let _ = child.wait();
                break Err(format!("{bin} timed out after {} s", TIMEOUT.as_secs()));
            }
            Ok(None) => std::thread::sleep(std::time::Duration::from_millis(100)),
            Err(e) => {
                kill_group();
                let _ = child.wait();
                break Err(format!("{bin}: {e}"));
            }
        }
    };
    // Helpers (crashpad, zygote) may outlive the browser: end the whole group.
    kill_group();
    let log = std::fs::read_to_string(&stderr_path).unwrap_or_default()
        + &std::fs::read_to_string(&stdout_path).unwrap_or_default();
    let tail = || {
        let lines: Vec<&str> = log.lines().collect();
        lines[lines.len().saturating_sub(15)..].join("\n")
    };
    let status = status.map_err(|e| format!("{e}\n{}", tail()))?;

    let mut problems: Vec<String> = Vec::new();
    if !status.success() {
        problems.push(format!("{bin} exited with {status}\n{}", tail()));
    }
    for line in log.lines() {
        if let Some(i) = line.find("FQ-PAGE-ERROR ") {
            let msg = &line[i + "FQ-PAGE-ERROR ".len()..];
            problems.push(msg.split("\", source:").next().unwrap_or(msg).to_string());
        } else if line.contains(":CONSOLE") && line.contains("Uncaught") {
            problems.push(line.to_string());
        }
    }
    if !log.contains("FQ-PAGE-LOADED") {
        problems.push(format!(
            "the page never reported its load event (no console lines from {bin}?)\n{}",
            tail()
        ));
    }
    match resvg::tiny_skia::Pixmap::load_png(out_png) {
        Err(e) => problems.push(format!("screenshot {}: {e}", out_png.display())),
        Ok(pm) => {
            let total = pm.pixels().len().max(1);
            let mut colours = std::collections::HashSet::new();
            let mut drawn = 0usize;
            for p in pm.pixels() {
                let (r, g, b) = (p.red(), p.green(), p.blue());
                if r < 235 || g < 235 || b < 235 {
                    drawn += 1;
                }
                if colours.len() < 1000 {
                    colours.insert((r, g, b));
                }
            }
            if drawn * 200 < total || colours.len() < 8 {
                problems.push(format!(
                    "screenshot looks blank: {drawn} of {total} pixels drawn, {} colours",
                    colours.len()
                ));
            }
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.join("\n"))
    }
}

/// `file://` URL of an absolute path, percent-encoding all but unreserved bytes and '/'.
fn file_url(p: &Path) -> String {
    let mut url = String::from("file://");
    for b in p.to_string_lossy().bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            url.push(char::from(b));
        } else {
            url.push_str(&format!("%{b:02X}"));
        }
    }
    url
}

/// Put `extra` first into the `<head>` (after `<head ...>`, else after the
/// DOCTYPE and `<html ...>`, else at the very start).
fn inject_into_head(html: &str, extra: &str) -> String {
    let lower = html.to_ascii_lowercase();
    let after_tag = |name: &str| -> Option<usize> {
        let mut from = 0;
        while let Some(i) = lower[from..].find(name) {
            let at = from + i;
            let next = lower.as_bytes().get(at + name.len()).copied();
            if matches!(
                next,
                Some(b'>') | Some(b' ') | Some(b'\t') | Some(b'\n') | Some(b'\r')
            ) {
                return lower[at..].find('>').map(|j| at + j + 1);
            }
            from = at + name.len();
        }
        None
    };
    let at = after_tag("<head")
        .or_else(|| after_tag("<html"))
        .or_else(|| {
            lower
                .trim_start()
                .starts_with("<!doctype")
                .then(|| lower.find('>').map(|j| j + 1))
                .flatten()
        })
        .unwrap_or(0);
    format!("{}{extra}{}", &html[..at], &html[at..])
}

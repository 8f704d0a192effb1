//! `fq sweep` end to end on the box wing (data/boxwing.xml, seed 004's envelope in
//! miniature): the point at the cruise condition equals `fq assess` there; the outputs
//! do not depend on the thread count; sharded and merged runs equal the unsharded one
//! byte for byte; mode names follow the eigenvectors between every pair of neighbours;
//! bad ranges, an impossible envelope and a foreign output directory are refused with
//! exit code 2; a reused output directory holds exactly one run.
use std::path::{Path, PathBuf};
use std::process::Command;

fn fq(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fq"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("fq runs")
}

fn code(o: &std::process::Output) -> i32 {
    o.status.code().expect("exited with a code")
}

fn tmpdir() -> tempfile::TempDir {
    tempfile::tempdir().expect("temporary directory")
}

fn p(d: &Path, rel: &str) -> String {
    d.join(rel).display().to_string()
}

/// Every file of a directory (relative name → bytes), recursively.
fn tree(d: &Path) -> std::collections::BTreeMap<PathBuf, Vec<u8>> {
    let mut out = std::collections::BTreeMap::new();
    let mut stack = vec![d.to_path_buf()];
    while let Some(x) = stack.pop() {
        for e in std::fs::read_dir(&x).expect("readable dir") {
            let e = e.expect("entry");
            let path = e.path();
            if path.is_dir() {
                stack.push(path);
            } else {
                let rel = path.strip_prefix(d).expect("inside").to_path_buf();
                out.insert(rel, std::fs::read(&path).expect("readable file"));
            }
        }
    }
    out
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("file")).expect("json")
}

/// A small grid around the seed-004 cruise point (12 880 m, M 0.76), which is neither
/// the first row nor the first column, so its trim is warm-started.
const ALT: &str = "12480:13280:200m";
const SPEED: &str = "0.70:0.80:0.02M";

/// Trim tolerance: fq's trims converge to scaled residuals below 1e-10, and the warm and
/// the cold start land 3.9e-10 of ωn apart in the roots (2.8e-11 rad in α); 2e-9 and
/// 1e-10 rad fail a regression of five times that.
const SAME_TRIM_REL: f64 = 2e-9;
const SAME_TRIM_ALPHA_RAD: f64 = 1e-10;

#[test]
fn the_cruise_point_equals_fq_assess() {
    let d = tmpdir();
    let out = p(d.path(), "env");
    let o = fq(&[
        "sweep",
        "data/boxwing.xml",
        "--alt",
        ALT,
        "--speed",
        SPEED,
        "--out",
        &out,
    ]);
    assert!(
        [0, 1].contains(&code(&o)),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let s = json(&d.path().join("env/sweep.json"));
    assert_eq!(s["schema_version"], "fq-sweep/1");
    let pt = s["points"]
        .as_array()
        .expect("points")
        .iter()
        .find(|p| {
            (p["altitude_m"].as_f64().unwrap() - 12880.0).abs() < 1e-6
                && (p["mach"].as_f64().unwrap() - 0.76).abs() < 1e-9
        })
        .expect("the cruise point is on the grid")
        .clone();
    assert_eq!(pt["status"], "converged");
    assert_eq!(
        pt["trim"]["warm_start"], true,
        "the cruise point is warm-started"
    );
    let a = fq(&[
        "assess",
        "data/boxwing.xml",
        "--alt",
        "12880m",
        "--speed",
        "0.76M",
        "--json",
    ]);
    let a: serde_json::Value = serde_json::from_slice(&a.stdout).expect("assess JSON");
    // the same modes, by name, to the trim tolerance
    for m in a["modes"].as_array().unwrap() {
        let name = m["name"].as_str().unwrap();
        let q = pt["modes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["name"] == name)
            .unwrap_or_else(|| panic!("{name} missing in the sweep point"));
        for k in 0..2 {
            let (x, y) = (
                m["eigenvalue"][k].as_f64().unwrap(),
                q["eigenvalue"][k].as_f64().unwrap(),
            );
            let scale = m["wn_rad_s"].as_f64().unwrap();
            assert!(
                (x - y).abs() <= SAME_TRIM_REL * scale,
                "{name} eigenvalue[{k}]: assess {x}, sweep {y}"
            );
        }
    }
    let alpha_a = a["trim"]["evaluation_alpha_rad"]
        .as_f64()
        .or_else(|| {
            a["trim"]["variables"]
                .as_array()
                .and_then(|v| v.iter().find(|x| x["name"] == "alpha"))
                .and_then(|x| x["value"].as_f64())
        })
        .expect("assess alpha");
    let alpha_s = pt["trim"]["alpha_rad"].as_f64().unwrap();
    assert!(
        (alpha_a - alpha_s).abs() < SAME_TRIM_ALPHA_RAD,
        "alpha {alpha_a} vs {alpha_s}"
    );
    // the same Levels, requirement by requirement
    assert_eq!(a["overall_level"], pt["criteria"]["overall_level"]);
    for e in a["criteria"]["entries"].as_array().unwrap() {
        let q = pt["criteria"]["entries"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["id"] == e["id"])
            .expect("same requirement");
        assert_eq!(e["level"], q["level"], "{}", e["id"]);
    }
}

fn run_sweep(out: &str, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "sweep",
        "data/boxwing.xml",
        "--alt",
        "0:14000:2000m",
        "--speed",
        "100:240:20m/s",
        "--out",
        out,
    ];
    args.extend_from_slice(extra);
    let o = fq(&args);
    assert!(
        [0, 1].contains(&code(&o)),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

#[test]
fn one_and_two_threads_write_identical_outputs() {
    let d = tmpdir();
    let (a, b) = (p(d.path(), "t1"), p(d.path(), "t2"));
    run_sweep(&a, &["--threads", "1"]);
    run_sweep(&b, &["--threads", "2"]);
    let (ta, tb) = (tree(Path::new(&a)), tree(Path::new(&b)));
    assert_eq!(ta.keys().collect::<Vec<_>>(), tb.keys().collect::<Vec<_>>());
    for (k, v) in &ta {
        assert!(
            v == &tb[k],
            "{} differs between 1 and 2 threads",
            k.display()
        );
    }
}

#[test]
fn shards_merge_into_the_unsharded_run_byte_for_byte() {
    let d = tmpdir();
    let whole = p(d.path(), "whole");
    run_sweep(&whole, &[]);
    let mut shards = Vec::new();
    for i in 0..3 {
        let s = p(d.path(), &format!("shard{i}"));
        let o = run_sweep(&s, &["--shard", &format!("{i}/3")]);
        assert_eq!(code(&o), 0);
        assert!(Path::new(&s).join("shard.json").is_file());
        shards.push(s);
    }
    let merged = p(d.path(), "merged");
    // shards in any order
    let o = fq(&[
        "sweep", "merge", &shards[2], &shards[0], &shards[1], "--out", &merged,
    ]);
    assert!(
        [0, 1].contains(&code(&o)),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let (tw, tm) = (tree(Path::new(&whole)), tree(Path::new(&merged)));
    assert_eq!(tw.keys().collect::<Vec<_>>(), tm.keys().collect::<Vec<_>>());
    for (k, v) in &tw {
        assert!(v == &tm[k], "{} differs after merge", k.display());
    }
    // a missing or repeated shard is refused
    let o = fq(&["sweep", "merge", &shards[0], &shards[1], "--out", &merged]);
    assert_eq!(code(&o), 2);
    assert!(String::from_utf8_lossy(&o.stderr).contains("2/3"));
    let o = fq(&[
        "sweep", "merge", &shards[0], &shards[0], &shards[1], "--out", &merged,
    ]);
    assert_eq!(code(&o), 2);
}

/// MAC of two scaled complex eigenvectors from sweep.json-like arrays.
fn mac(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    fq::sweep::track::mac(a, b)
}

/// Across the whole box-wing envelope, a name at two neighbouring points always labels
/// eigenvectors that are the same mode (MAC above tracking's own threshold) — no swap.
#[test]
fn names_follow_the_eigenvectors_between_every_pair_of_neighbours() {
    let d = tmpdir();
    let out = p(d.path(), "shard");
    // the shard file carries the eigenvectors; tracking is applied by finish()
    run_sweep(&out, &["--shard", "0/1"]);
    let text = std::fs::read_to_string(Path::new(&out).join("shard.json")).unwrap();
    let raw: fq::sweep::RawSweep = serde_json::from_str(&text).unwrap();
    let criteria = fq::criteria::CriteriaSet::default_mil_f_8785c().unwrap();
    let s = fq::sweep::finish(raw, &criteria).unwrap();
    let g = &s.meta.grid;
    let (nr, nc) = (g.altitude.values.len(), g.speed.values.len());
    let mut pairs = 0;
    for i in 0..nr {
        for j in 0..nc {
            let k = g.index(i, j);
            for q in [
                (i + 1 < nr).then(|| g.index(i + 1, j)),
                (j + 1 < nc).then(|| g.index(i, j + 1)),
            ]
            .into_iter()
            .flatten()
            {
                let (Some(a), Some(b)) = (&s.points[k].raw.modes, &s.points[q].raw.modes) else {
                    continue;
                };
                for (ma, va) in a.modes.iter().zip(&s.points[k].raw.vectors) {
                    if ma.name == "unassigned" {
                        continue;
                    }
                    let Some(pos) = b.modes.iter().position(|m| m.name == ma.name) else {
                        continue;
                    };
                    let vb = &s.points[q].raw.vectors[pos];
                    let m = mac(va, vb);
                    assert!(
                        m >= fq::sweep::track::MAC_MIN,
                        "{} at points {k} and {q}: MAC {m}",
                        ma.name
                    );
                    pairs += 1;
                }
            }
        }
    }
    assert!(pairs > 300, "only {pairs} neighbour pairs compared");
}

#[test]
fn outputs_have_the_documented_columns_and_maps() {
    let d = tmpdir();
    let out = p(d.path(), "env");
    run_sweep(&out, &[]);
    let dir = Path::new(&out);
    for f in [
        "points.csv",
        "sweep.json",
        "index.html",
        "level_overall.svg",
        "level_short_period.svg",
        "level_phugoid.svg",
        "level_dutch_roll.svg",
        "level_roll.svg",
        "level_spiral.svg",
        "level_cap.svg",
        "contour_wn_sp.svg",
        "contour_zeta_sp.svg",
        "contour_cap.svg",
        "contour_zeta_ph.svg",
        "contour_zeta_d.svg",
        "contour_zeta_wn_d.svg",
        "contour_t_r.svg",
        "contour_t2_s.svg",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let csv = std::fs::read_to_string(dir.join("points.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    for c in [
        "alt_m",
        "mach",
        "tas_m_s",
        "cas_m_s",
        "status",
        "overall_level",
        "short_period_re",
        "short_period_im",
        "short_period_wn_rad_s",
        "short_period_zeta",
        "short_period_confidence",
        "dutch_roll_zeta",
        "alpha_rad",
        "theta_rad",
        "elevator_cmd",
        "throttle_cmd",
    ] {
        assert!(head.contains(&c), "column {c} missing");
    }
    assert!(head.iter().any(|h| h.ends_with("_margin")));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 8 * 8);
    let st = head.iter().position(|h| *h == "status").unwrap();
    let lv = head.iter().position(|h| *h == "overall_level").unwrap();
    for r in &rows {
        // an untrimmed point never has a Level; a trimmed one always has
        assert_eq!(r[st] == "converged", !r[lv].is_empty(), "{r:?}");
    }
}

#[test]
fn bad_ranges_and_impossible_envelopes_exit_2() {
    let d = tmpdir();
    let out = p(d.path(), "x");
    for (alt, speed, what) in [
        ("14000:0:140m", "100:240:10m/s", "below START"),
        ("0:14000:0m", "100:240:10m/s", "step"),
        ("0:14000:140m", "100:240:10parsec", "unknown unit"),
        ("0:14000:1m", "100:240:0.01m/s", "--force"),
    ] {
        let o = fq(&[
            "sweep",
            "data/boxwing.xml",
            "--alt",
            alt,
            "--speed",
            speed,
            "--out",
            &out,
        ]);
        assert_eq!(code(&o), 2, "{alt} {speed}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(what), "{alt} {speed}: {e}");
    }
    assert!(!Path::new(&out).exists(), "nothing written on bad input");
    // no point trims: 450..470 m/s at sea level is beyond the box wing's thrust
    // (tests/trim_types.rs), so the whole grid fails and the run exits 2 ...
    let o = fq(&[
        "sweep",
        "data/boxwing.xml",
        "--alt",
        "0:1000:1000m",
        "--speed",
        "450:470:10m/s",
        "--out",
        &out,
    ]);
    assert_eq!(code(&o), 2, "{}", String::from_utf8_lossy(&o.stderr));
    // ... but still writes the table saying why
    let csv = std::fs::read_to_string(Path::new(&out).join("points.csv")).unwrap();
    assert!(
        csv.contains("thrust limit") || csv.contains("saturated"),
        "{csv}"
    );
}

#[test]
fn the_output_directory_is_replaced_whole_and_foreign_ones_are_refused() {
    let d = tmpdir();
    let out = d.path().join("env");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let o = fq(&[
        "sweep",
        "data/boxwing.xml",
        "--alt",
        "0:2000:2000m",
        "--speed",
        "150:170:20m/s",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 2);
    assert!(String::from_utf8_lossy(&o.stderr).contains("not an fq output"));
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    std::fs::remove_file(out.join("notes.txt")).unwrap();
    // an fq output is replaced: a stale file from an earlier run disappears
    run_sweep(out.to_str().unwrap(), &[]);
    std::fs::write(out.join("stale.svg"), "<svg/>").unwrap();
    run_sweep(out.to_str().unwrap(), &[]);
    assert!(!out.join("stale.svg").exists());
    // and nothing temporary is left beside it
    let leftovers: Vec<_> = std::fs::read_dir(d.path())
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().contains(".fq-"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

/// `sweep.json` has exactly the fields that src/report/SCHEMA-sweep.md documents, at the
/// top level, in `request`, in `summary` and in every point.
#[test]
fn sweep_json_has_exactly_the_documented_fields() {
    let d = tmpdir();
    let out = p(d.path(), "env");
    run_sweep(&out, &[]);
    let s = json(&Path::new(&out).join("sweep.json"));
    let keys = |v: &serde_json::Value| -> Vec<String> {
        let mut k: Vec<String> = v.as_object().expect("object").keys().cloned().collect();
        k.sort();
        k
    };
    let sorted = |v: &[&str]| -> Vec<String> {
        let mut k: Vec<String> = v.iter().map(|s| s.to_string()).collect();
        k.sort();
        k
    };
    assert_eq!(
        keys(&s),
        sorted(&[
            "schema_version",
            "fq_version",
            "request",
            "conventions",
            "requirements",
            "cooper_harper",
            "summary",
            "points"
        ])
    );
    assert_eq!(
        keys(&s["request"]),
        sorted(&[
            "command",
            "model_path",
            "model_name",
            "mass_kg",
            "cg_m",
            "grid",
            "classification",
            "criteria_file",
            "trim_type",
            "require",
            "matrices"
        ])
    );
    assert_eq!(
        keys(&s["summary"]),
        sorted(&[
            "n_points",
            "n_trimmed",
            "status_counts",
            "overall_level_counts",
            "worst_level",
            "tracking"
        ])
    );
    let point_keys = sorted(&[
        "index",
        "i_alt",
        "i_speed",
        "altitude_m",
        "tas_m_s",
        "cas_m_s",
        "eas_m_s",
        "mach",
        "qbar_pa",
        "status",
        "reason",
        "detail",
        "trim",
        "modes",
        "mode_summary",
        "approximations",
        "mode_values",
        "criteria",
        "statics",
        "linearisation_error",
        "linear_models",
    ]);
    let mut untrimmed = 0;
    for pt in s["points"].as_array().unwrap() {
        assert_eq!(keys(pt), point_keys);
        if pt["status"] != "converged" {
            untrimmed += 1;
            for k in ["trim", "modes", "criteria", "mode_values"] {
                assert!(pt[k].is_null(), "{k} present at an untrimmed point");
            }
        } else {
            assert_eq!(
                keys(&pt["criteria"]),
                sorted(&[
                    "entries",
                    "worst_level_per_mode",
                    "overall_level",
                    "overall_driving"
                ])
            );
        }
    }
    assert!(
        untrimmed > 0,
        "the grid reaches the stall boundary (seed-004 envelope)"
    );
}

/// `--mass` with a comma list: one map set per loading, and a heavier box wing trims at a
/// higher angle of attack at the same point (lift = weight).
#[test]
fn each_loading_gets_its_own_map_set() {
    let d = tmpdir();
    let out = p(d.path(), "env");
    let o = fq(&[
        "sweep",
        "data/boxwing.xml",
        "--alt",
        "5000m",
        "--speed",
        "150:170:20m/s",
        "--mass",
        "60t,73.5t",
        "--out",
        &out,
    ]);
    assert!(
        [0, 1].contains(&code(&o)),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let light = json(&Path::new(&out).join("mass_60t_cg-x_model/sweep.json"));
    let heavy = json(&Path::new(&out).join("mass_73.5t_cg-x_model/sweep.json"));
    assert!(Path::new(&out).join("index.html").is_file());
    assert!((light["request"]["mass_kg"].as_f64().unwrap() - 60_000.0).abs() < 1e-6);
    let a = |s: &serde_json::Value| s["points"][0]["trim"]["alpha_rad"].as_f64().unwrap();
    assert!(
        a(&heavy) > a(&light),
        "alpha {} vs {}",
        a(&heavy),
        a(&light)
    );
}

/// `--uncertainty` on a sweep adds the P(Level 1) map and a row per point in
/// uncertainty.csv (empty where the point does not trim); probabilities lie in [0, 1]
/// inside their Wilson intervals.
#[test]
fn a_sweep_with_uncertainty_maps_the_probability_of_level_1() {
    let d = tmpdir();
    let out = p(d.path(), "env");
    let o = fq(&[
        "sweep",
        "data/boxwing.xml",
        "--alt",
        "10000:14000:2000m",
        "--speed",
        "100:200:50m/s",
        "--uncertainty",
        "data/boxwing/uncertainty.toml",
        "--samples",
        "40",
        "--out",
        &out,
    ]);
    assert!(
        [0, 1].contains(&code(&o)),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let dir = Path::new(&out);
    assert!(dir.join("p_level1_overall.svg").is_file());
    let csv = std::fs::read_to_string(dir.join("uncertainty.csv")).unwrap();
    let pts = std::fs::read_to_string(dir.join("points.csv")).unwrap();
    let status: Vec<String> = pts
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(6).unwrap().to_string())
        .collect();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 9);
    assert!(
        status.iter().any(|s| s != "converged"),
        "the stall corner is in the grid"
    );
    for (r, st) in rows.iter().zip(&status) {
        if st == "converged" {
            assert_eq!(r[4], "40");
            let (p, lo, hi): (f64, f64, f64) = (
                r[6].parse().unwrap(),
                r[7].parse().unwrap(),
                r[8].parse().unwrap(),
            );
            assert!((0.0..=1.0).contains(&p) && lo <= p && p <= hi, "{r:?}");
        } else {
            assert!(r[4].is_empty() && r[6].is_empty(), "{r:?}");
        }
    }
}

/// `--matrices` keeps every trimmed point's linear models in sweep.json (A of the full
/// model is 10 × 10: u v w p q r φ θ ψ h, as in `fq linearise`); without it they are null.
#[test]
fn matrices_are_kept_only_when_asked() {
    let d = tmpdir();
    let (a, b) = (p(d.path(), "with"), p(d.path(), "without"));
    for (out, extra) in [(&a, vec!["--matrices"]), (&b, vec![])] {
        let mut args = vec![
            "sweep",
            "data/boxwing.xml",
            "--alt",
            "5000m",
            "--speed",
            "150:170:20m/s",
            "--out",
            out.as_str(),
        ];
        args.extend(extra);
        let o = fq(&args);
        assert!(
            [0, 1].contains(&code(&o)),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let w = json(&Path::new(&a).join("sweep.json"));
    let wo = json(&Path::new(&b).join("sweep.json"));
    assert_eq!(w["request"]["matrices"], true);
    let lm = &w["points"][0]["linear_models"];
    let rows = lm["full"]["a"].as_array().expect("A");
    assert_eq!(rows.len(), 10);
    assert!(wo["points"][0]["linear_models"].is_null());
}

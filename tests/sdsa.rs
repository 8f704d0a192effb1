//! `fq export sdsa` and the SDSA importer (issue 14): round trips model → SDSA set → fq for
//! the box wing, a jet (737) and a propeller aircraft (c172x), TEXT and XML; the XML
//! element tree against CEASIOMpy's `SDSAEmpty.xml` (tests/fixtures/sdsa/README.md); the
//! row-count formula; located errors for bad sets; a property test over mutated sets.
mod common;

use fq::eom::Context;
use fq::export::sdsa_read;
use fq::model::Aircraft;
use fq::modes::ModeSet;
use fq::trim::{TrimPoint, TrimSpec, trim};
use fq::units::SpeedSpec;
use std::path::{Path, PathBuf};

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fq-sdsa-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn fq(args: &[&str]) -> i32 {
    let mut v: Vec<std::ffi::OsString> = vec!["fq".into()];
    v.extend(args.iter().map(|a| a.into()));
    fq::cli::main_with_args(v)
}

/// Export `model` with `args` into a fresh directory; returns it.
fn export(model: &Path, name: &str, layout: &str, args: &[&str]) -> PathBuf {
    let out = tmp(name);
    let m = model.to_str().unwrap();
    let o = out.to_str().unwrap();
    let mut a = vec!["export", "sdsa", m, "--out", o, "--layout", layout];
    a.extend_from_slice(args);
    assert_eq!(fq(&a), 0, "fq {}", a.join(" "));
    out
}

/// The set's model path: the TEXT directory, or the XML file inside the directory.
fn set_path(dir: &Path, layout: &str, stem: &str) -> PathBuf {
    if layout == "text" {
        dir.to_path_buf()
    } else {
        dir.join(format!("{stem}.xml"))
    }
}

fn analyse(ac: &Aircraft, spec: &TrimSpec) -> (TrimPoint, ModeSet) {
    let ctx = Context::new(ac).unwrap();
    let t = trim(&ctx, spec.clone())
        .unwrap()
        .require_converged()
        .unwrap();
    let lin = fq::linearise::linearise(&ctx, &t, &fq::linearise::Options::default()).unwrap();
    let m = fq::modes::analyse(&lin, &t, ac.metrics.wingspan, ac.metrics.chord).unwrap();
    (t, m)
}

const MODES: [&str; 5] = ["short_period", "phugoid", "dutch_roll", "roll", "spiral"];

/// Relative eigenvalue error per mode, and the trim differences (α deg, elevator, throttle).
fn round_trip(original: &Aircraft, imported: &Aircraft, spec: &TrimSpec) -> ([f64; 5], [f64; 3]) {
    let (t0, m0) = analyse(original, spec);
    let (t1, m1) = analyse(imported, spec);
    let errs = MODES.map(|n| {
        let a = m0
            .get_named(n)
            .unwrap_or_else(|| panic!("original has no {n}"))
            .eigenvalue;
        let b = m1
            .get_named(n)
            .unwrap_or_else(|| panic!("imported set has no {n}"))
            .eigenvalue;
        ((a[0] - b[0]).hypot(a[1] - b[1])) / a[0].hypot(a[1])
    });
    let trim = [
        (t0.evaluation.alpha - t1.evaluation.alpha)
            .abs()
            .to_degrees(),
        (t0.controls.elevator - t1.controls.elevator).abs(),
        (t0.controls.throttle[0] - t1.controls.throttle[0]).abs(),
    ];
    (errs, trim)
}

struct Case<'a> {
    name: &'a str,
    model: PathBuf,
    spec: TrimSpec,
    args: Vec<&'a str>,
    /// Largest relative eigenvalue error allowed per mode (MODES order).
    tol_mode: [f64; 5],
    /// Largest trim differences allowed: α deg, elevator, throttle.
    tol_trim: [f64; 3],
}

fn run_case(c: &Case) {
    let original = Aircraft::load(&c.model).unwrap();
    let stem = c.model.file_stem().unwrap().to_str().unwrap();
    for layout in ["text", "xml"] {
        let dir = export(&c.model, &format!("{}-{layout}", c.name), layout, &c.args);
        let report = std::fs::read_to_string(dir.join("fq-export.txt")).unwrap();
        let imported = sdsa_read::load(&set_path(&dir, layout, stem)).unwrap();
        let (e, t) = round_trip(&original, &imported, &c.spec);
        println!("{} {layout}: interpolation report:\n{report}", c.name);
        for (k, n) in MODES.iter().enumerate() {
            println!(
                "{} {layout}: {n:<13} relative eigenvalue error {:.2e} (tolerance {:.0e})",
                c.name, e[k], c.tol_mode[k]
            );
        }
        println!(
            "{} {layout}: trim alpha {:.2e} deg, elevator {:.2e}, throttle {:.2e}",
            c.name, t[0], t[1], t[2]
        );
        for k in 0..5 {
            assert!(
                e[k] <= c.tol_mode[k],
                "{} {layout} {}: error {:.3e} > {:.1e}",
                c.name,
                MODES[k],
                e[k],
                c.tol_mode[k]
            );
        }
        for (k, (got, tol)) in t.iter().zip(c.tol_trim).enumerate() {
            let what = ["alpha (deg)", "elevator", "throttle"][k];
            assert!(
                *got <= tol,
                "{} {layout} trim {what}: {got:.3e} > {tol:.1e}",
                c.name
            );
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// Box wing at its seed-004 cruise point on the export's default grid. Its aerodynamics are
/// linear in every variable except the drag polar, so the tables are exact up to the CD
/// interpolation in α and Mach (4.7e-5 and 1.1e-5 near the trim point, fq-export.txt) and
/// the thrust interpolation over throttle (18 N). Measured: every mode within 2.5e-4
/// relative (measured 1.9e-5 phugoid, 3.5e-6 spiral, about 1e-6 the others), α within
/// 4.7e-5°, elevator 2.4e-6, throttle 2.1e-4; the tolerances are about 4 times those.
#[test]
fn round_trip_boxwing_text_and_xml() {
    run_case(&Case {
        name: "boxwing",
        model: common::repo("data/boxwing.xml"),
        spec: TrimSpec::level(12_880.0, SpeedSpec::Mach(0.76)),
        args: vec![],
        tol_mode: [5e-6, 8e-5, 5e-6, 4e-6, 1.5e-5],
        tol_trim: [2e-4, 1e-5, 1e-3],
    });
}

/// Boeing 737 (JSBSim 1.3.3's model) at 30 000 ft, M 0.78 (the point of
/// tests/fixtures/jsbsim/linear/737.json), α every 0.25° and Mach breakpoints around the
/// condition. What remains is the secant slope of the drag polar over one α interval
/// (fq-export.txt) and the thrust's over throttle. Measured: short period 4.4e-4 relative,
/// phugoid 1.4e-4, Dutch roll 7e-8, roll 3e-10, spiral 1.1e-6; α 5e-6°, elevator 4.8e-6,
/// throttle 3.6e-4. Tolerances about 4 times those.
#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the JSBSim venv: scripts/setup_venv.sh or FQ_JSBSIM_ROOT"
)]
fn round_trip_737_text_and_xml() {
    let Some(root) = common::jsbsim_root_or_skip("round_trip_737_text_and_xml") else {
        return;
    };
    run_case(&Case {
        name: "737",
        model: root.join("aircraft/737/737.xml"),
        spec: TrimSpec::level(30_000.0 * fq::units::FT, SpeedSpec::Mach(0.78)),
        args: vec![
            "--alt",
            "30000ft",
            "--speed",
            "0.78M",
            "--alpha",
            "-5:20:0.25",
            "--mach",
            "0.3,0.5,0.7,0.76,0.77,0.78,0.79,0.8,0.82",
        ],
        tol_mode: [2e-3, 6e-4, 3e-7, 1e-9, 5e-6],
        tol_trim: [2e-5, 2e-5, 1.5e-3],
    });
}

/// Cessna 172 (c172x) at 5 000 ft, 185 ft/s (tests/fixtures/jsbsim/linear/c172x.json).
/// The set carries the propeller's thrust and free moment over Mach and throttle at the
/// trim α with zero rates only: the P-factor's change with α and β and the gyroscopic
/// couple with the body rates are lost, which moves the spiral (the slowest and most
/// sensitive root) by about a quarter (measured 0.257; a finer β grid leaves it unchanged,
/// so it is not the tables' interpolation, and `--power-effects` brings it to 5.5e-4:
/// round_trip_c172x_with_power_effects; the c172x's propeller has `<p_factor>10`).
/// Measured otherwise: short period 5.2e-4, phugoid 7.1e-3, Dutch roll 1.7e-3, roll
/// 6e-4; α 2.4e-4°, elevator 8.2e-5, throttle 1.7e-4. Tolerances about 4 times those
/// (the spiral's 2 times).
#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the JSBSim venv: scripts/setup_venv.sh or FQ_JSBSIM_ROOT"
)]
fn round_trip_c172x_text_and_xml() {
    let Some(root) = common::jsbsim_root_or_skip("round_trip_c172x_text_and_xml") else {
        return;
    };
    run_case(&Case {
        name: "c172x",
        model: root.join("aircraft/c172x/c172x.xml"),
        spec: TrimSpec::level(
            5_000.0 * fq::units::FT,
            SpeedSpec::Tas(185.0 * fq::units::FT),
        ),
        args: vec![
            "--alt",
            "5000ft",
            "--speed",
            "185ft/s",
            "--alpha",
            "-5:20:0.5",
            "--mach",
            "0.1,0.14,0.16,0.17,0.18,0.2,0.25",
        ],
        tol_mode: [2e-3, 3e-2, 7e-3, 2.5e-3, 0.5],
        tol_trim: [1e-3, 4e-4, 7e-4],
    });
}

/// A small set exported from the box wing (for the format and error tests).
fn small_set(name: &str, layout: &str) -> PathBuf {
    export(
        &common::repo("data/boxwing.xml"),
        name,
        layout,
        &[
            "--alpha",
            "0:4:2",
            "--mach",
            "0.7,0.8",
            "--beta=-5,5",
            "--rates",
            "0.01",
            "--elevator",
            "0.5",
            "--rudder=-0.5,0.5",
            "--aileron",
            "1",
        ],
    )
}

fn data_lines(text: &str) -> Vec<usize> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| {
            let t = l.trim();
            !t.is_empty() && !t.starts_with('#')
        })
        .map(|(i, _)| i)
        .collect()
}

/// Row counts: NAlpha·NMach·(1 + Nβ + Nq + Np + Nr) for the aero table and
/// NAlpha·NMach·(NElevator + NRudder + NAileron) for the control table
/// (CEASIOMpy's SDSA writer: cfsengineering/CEASIOMpy at ad296b7,
/// src/ceasiompy/dynamicstability/func/steadyderivatives.py, its row-count formulas).
#[test]
fn table_row_counts_follow_the_formula() {
    let dir = small_set("counts", "text");
    let rows = |f: &str| data_lines(&std::fs::read_to_string(dir.join(f)).unwrap()).len();
    // 3 alpha x 2 Mach x (1 + 2 beta + 1 q + 1 p + 1 r)
    assert_eq!(rows("aero/aero.txt"), 3 * 2 * (1 + 2 + 1 + 1 + 1));
    // 3 alpha x 2 Mach x (1 elevator + 2 rudder + 1 aileron)
    assert_eq!(rows("aero/ctrl.txt"), 3 * 2 * (1 + 2 + 1));
    let cfg = std::fs::read_to_string(dir.join("aero.cfg")).unwrap();
    for (k, v) in [
        ("NAlpha", 3),
        ("NMach", 2),
        ("Nbeta", 2),
        ("Nq", 1),
        ("Np", 1),
        ("Nr", 1),
        ("NRudder", 2),
    ] {
        assert!(
            cfg.contains(&format!("\n{k} = {v} ")),
            "{k} = {v} in aero.cfg"
        );
    }
    let xdir = small_set("counts-xml", "xml");
    let xml = std::fs::read_to_string(xdir.join("boxwing.xml")).unwrap();
    let t = tree(&xml);
    let size = |p: &str| t.iter().find(|e| e.0 == p).map(|e| e.2.clone()).unwrap();
    assert_eq!(size("root/Aero/Tables/AeroTable/Table"), "36 12");
    assert_eq!(size("root/Aero/Tables/CtrlTable/Table"), "24 11");
    // every file states its units and conventions in a header comment
    for f in [
        "aero.cfg",
        "gmas.cfg",
        "power.cfg",
        "thrust.cfg",
        "controls.cfg",
        "landing_gear.cfg",
        "aero/aero.txt",
        "aero/ctrl.txt",
        "aero/alfamax.txt",
        "aero/Czda_prim_ma.txt",
        "aero/Cmda_prim_ma.txt",
    ] {
        let text = std::fs::read_to_string(dir.join(f)).unwrap();
        assert!(
            text.starts_with("# ") && text.contains("Units SI") && text.contains("reference point"),
            "{f} header"
        );
    }
    assert!(xml.contains("<!--") && xml.contains("Units SI"));
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&xdir);
}

/// (path, type, size, text) of every element.
fn tree(xml: &str) -> Vec<(String, String, String, String)> {
    use quick_xml::events::Event;
    let mut r = quick_xml::Reader::from_str(xml);
    let mut stack: Vec<String> = Vec::new();
    let mut out: Vec<(String, String, String, String)> = Vec::new();
    let mut open: Vec<usize> = Vec::new();
    loop {
        match r.read_event().expect("well-formed XML") {
            Event::Start(s) => {
                stack.push(s.name().as_ref().to_string());
                let attr = |k: &str| {
                    s.attributes()
                        .flatten()
                        .find(|a| a.key.as_ref() == k)
                        .map(|a| a.value.to_string())
                        .unwrap_or_default()
                };
                out.push((stack.join("/"), attr("type"), attr("size"), String::new()));
                open.push(out.len() - 1);
            }
            Event::Text(t) => {
                if let Some(&i) = open.last() {
                    out[i].3.push_str(t.as_ref());
                }
            }
            Event::End(_) => {
                stack.pop();
                open.pop();
            }
            Event::Eof => break,
            _ => {}
        }
    }
    out
}

/// The XML export has the element tree of CEASIOMpy's SDSAEmpty.xml
/// (tests/fixtures/sdsa/SDSAEmpty.xml): every path, the same `type`; fixed-shape elements
/// the template's `size`; data elements (X, Values, Table, EngProp, Val1, Val2) a `size`
/// whose product is the count of numbers they hold; char elements `1 N` with N characters.
#[test]
fn xml_export_has_the_template_tree() {
    let template =
        tree(&std::fs::read_to_string(common::repo("tests/fixtures/sdsa/SDSAEmpty.xml")).unwrap());
    let dir = export(&common::repo("data/boxwing.xml"), "tree", "xml", &[]);
    let xml = std::fs::read_to_string(dir.join("boxwing.xml")).unwrap();
    let got = tree(&xml);
    assert!(
        template.len() > 150,
        "the template has {} elements",
        template.len()
    );
    let data = ["X", "Values", "Table", "EngProp", "Val1", "Val2"];
    for (p, ty, size, _) in &template {
        let e = got
            .iter()
            .find(|e| &e.0 == p)
            .unwrap_or_else(|| panic!("no {p} in the export"));
        assert_eq!(&e.1, ty, "{p}: type");
        let leaf = p.rsplit('/').next().unwrap();
        let dims: Vec<usize> = e.2.split_whitespace().map(|v| v.parse().unwrap()).collect();
        assert_eq!(dims.len(), 2, "{p}: size '{}'", e.2);
        match ty.as_str() {
            "double" => {
                let n = e.3.split_whitespace().count();
                assert_eq!(dims[0] * dims[1], n, "{p}: size {} holds {n} numbers", e.2);
                if !data.contains(&leaf) {
                    assert_eq!(&e.2, size, "{p}: size");
                }
            }
            "char" => assert_eq!(dims, [1, e.3.chars().count()], "{p}"),
            _ => assert_eq!(&e.2, "1 1", "{p}: struct size"),
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// CEASIOMpy's own template (no aerodynamic data, no reference geometry) is read and
/// refused with a located error in that file listing what is missing.
#[test]
fn sdsa_empty_template_fails_with_a_located_list_of_what_is_missing() {
    let p = common::repo("tests/fixtures/sdsa/SDSAEmpty.xml");
    assert!(sdsa_read::is_sdsa(&p), "detected as SDSA by its <root>");
    let e = match sdsa_read::load(&p) {
        Err(fq::Error::Model(e)) => e,
        other => panic!("expected a located error, got {other:?}"),
    };
    println!("{e}");
    assert_eq!(e.location.file, p);
    assert!(e.location.line > 1);
    for what in [
        "Aero/Ref/S",
        "Aero/Ref/MAC",
        "Aero/Tables/AeroTable/Table",
        "Aero/Tables/CtrlTable/Table",
        "Aero/CZAlphaPrim/X",
    ] {
        assert!(
            e.message.contains(what),
            "the message names {what}: {}",
            e.message
        );
    }
    assert_eq!(fq(&["check", p.to_str().unwrap()]), 2);
}

fn expect_located(dir: &Path, file: &str, line: Option<usize>, needle: &str) {
    let e = match sdsa_read::load(dir) {
        Err(fq::Error::Model(e)) => e,
        other => panic!("{file}: expected a located error, got {other:?}"),
    };
    println!("{e}");
    assert!(e.location.file.ends_with(file), "{e}");
    if let Some(l) = line {
        assert_eq!(e.location.line, l, "{e}");
    }
    assert!(e.message.contains(needle), "'{needle}' in: {e}");
    assert_eq!(
        fq(&[
            "trim",
            dir.to_str().unwrap(),
            "--alt",
            "12880m",
            "--speed",
            "0.76M"
        ]),
        2
    );
}

fn edit_line(path: &Path, line0: usize, f: impl Fn(&str) -> String) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    lines[line0] = f(&lines[line0]);
    std::fs::write(path, lines.join("\n") + "\n").unwrap();
}

/// Bad sets: each error names the SDSA file and the line, and the CLI exits with 2.
#[test]
fn bad_sets_get_located_errors() {
    let good = small_set("bad", "text");
    assert!(
        sdsa_read::load(&good).is_ok(),
        "the untouched small set loads"
    );
    let fresh = |n: &str| {
        let d = tmp(&format!("bad-{n}"));
        copy_dir(&good, &d);
        d
    };
    let aero = "aero/aero.txt";
    let rows = data_lines(&std::fs::read_to_string(good.join(aero)).unwrap());
    // missing file
    let d = fresh("missing");
    std::fs::remove_file(d.join("aero/ctrl.txt")).unwrap();
    expect_located(&d, "aero/ctrl.txt", Some(1), "missing file");
    // ragged row: the third data row loses its last cell
    let d = fresh("ragged");
    edit_line(&d.join(aero), rows[2], |l| {
        l.rsplit_once(' ').unwrap().0.to_string()
    });
    expect_located(&d, aero, Some(rows[2] + 1), "11 cells, expected 12");
    // non-numeric cell
    let d = fresh("word");
    edit_line(&d.join(aero), rows[4], |l| {
        let mut t: Vec<&str> = l.split(' ').collect();
        t[2] = "abc";
        t.join(" ")
    });
    expect_located(&d, aero, Some(rows[4] + 1), "not a number");
    // NaN
    let d = fresh("nan");
    edit_line(&d.join(aero), rows[5], |l| {
        let mut t: Vec<&str> = l.split(' ').collect();
        t[7] = "NaN";
        t.join(" ")
    });
    expect_located(&d, aero, Some(rows[5] + 1), "not a finite number");
    // not rectangular: the first base row (alpha 0, Ma 0.7) removed; located at the next
    // row of that alpha and Mach (its beta series row), which becomes the first data row
    let d = fresh("hole");
    edit_line(&d.join(aero), rows[0], |_| "# removed".into());
    expect_located(&d, aero, Some(rows[1] + 1), "not rectangular");
    // a series row removed
    let d = fresh("hole2");
    edit_line(&d.join(aero), rows[1], |_| "# removed".into());
    expect_located(&d, aero, None, "not rectangular");
    // a count that disagrees
    let d = fresh("count");
    let cfg = std::fs::read_to_string(d.join("aero.cfg")).unwrap();
    let n = cfg.lines().position(|l| l.starts_with("Nbeta")).unwrap();
    edit_line(&d.join("aero.cfg"), n, |_| "Nbeta = 5".into());
    expect_located(&d, "aero.cfg", Some(n + 1), "Nbeta = 5");
    // a zero moment of inertia, and products no rigid body has (|Ixz| above sqrt(Ixx Izz)):
    // refused at the gmas.cfg line, not by the generated model's loader (CI found the
    // first through importer_survives_mutated_sets)
    let gmas = std::fs::read_to_string(good.join("gmas.cfg")).unwrap();
    let key_line = |k: &str| gmas.lines().position(|l| l.starts_with(k)).unwrap();
    for (name, key, line, needle) in [
        (
            "ixx",
            "Ixx",
            "Ixx = 0",
            "a moment of inertia must be positive",
        ),
        ("ixz", "Ixz", "Ixz = 2e7", "not positive definite"),
    ] {
        let d = fresh(name);
        edit_line(&d.join("gmas.cfg"), key_line(key), |_| line.into());
        expect_located(&d, "gmas.cfg", Some(key_line(key) + 1), needle);
    }
    for n in [
        "missing", "ragged", "word", "nan", "hole", "hole2", "count", "ixx", "ixz",
    ] {
        let _ = std::fs::remove_dir_all(tmp(&format!("bad-{n}")));
    }
    let _ = std::fs::remove_dir_all(&good);
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            copy_dir(&p, &to.join(e.file_name()));
        } else {
            std::fs::copy(&p, to.join(e.file_name())).unwrap();
        }
    }
}

/// An existing directory is replaced only with --force, and only if fq wrote it.
#[test]
fn export_refuses_to_overwrite_without_force() {
    let dir = small_set("force", "text");
    let m = common::repo("data/boxwing.xml");
    let args = |force: bool| {
        let mut a = vec![
            "export",
            "sdsa",
            m.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
            "--alpha",
            "0:4:2",
        ];
        if force {
            a.push("--force");
        }
        a.into_iter().map(String::from).collect::<Vec<_>>()
    };
    let run = |a: Vec<String>| fq(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(run(args(false)), 2);
    assert_eq!(run(args(true)), 0);
    let cfg = std::fs::read_to_string(dir.join("aero.cfg")).unwrap();
    assert!(
        cfg.contains("NMach = 6 "),
        "the forced export replaced the set"
    );
    std::fs::remove_file(dir.join("fq-export.txt")).unwrap();
    assert_eq!(
        run(args(true)),
        2,
        "not an fq export: refused even with --force"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

mod mutated {
    use super::*;
    use proptest::prelude::*;

    fn base() -> &'static PathBuf {
        static B: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
        B.get_or_init(|| small_set("prop-base", "text"))
    }

    /// The directory of a small XML set, made once.
    pub fn base_xml_dir() -> &'static PathBuf {
        static B: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
        B.get_or_init(|| small_set("prop-base-xml", "xml"))
    }

    const FILES: [&str; 6] = [
        "aero/aero.txt",
        "aero/ctrl.txt",
        "aero.cfg",
        "gmas.cfg",
        "thrust.cfg",
        "aero/Cmda_prim_ma.txt",
    ];
    const TOKENS: [&str; 8] = ["NaN", "inf", "-", "1e999", "0", "x", "", "3 4"];

    proptest! {
        #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]
        /// Any mutation of one line of a good set loads or fails with an error located
        /// in the set, and never panics.
        #[test]
        fn importer_survives_mutated_sets(file in 0usize..6, line in 0usize..60, op in 0usize..4, tok in 0usize..8, n in 0u32..1_000_000) {
            let d = tmp(&format!("prop-{n}"));
            copy_dir(base(), &d);
            let p = d.join(FILES[file]);
            let text = std::fs::read_to_string(&p).unwrap();
            let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
            let i = line % lines.len();
            match op {
                0 => { lines.remove(i); }
                1 => { let l = lines[i].clone(); lines.insert(i, l); }
                2 => {
                    let mut t: Vec<String> = lines[i].split(' ').map(str::to_string).collect();
                    let k = (n as usize) % t.len();
                    t[k] = TOKENS[tok].to_string();
                    lines[i] = t.join(" ");
                }
                _ => { let l = lines[i].len() / 2; lines[i].truncate(l); }
            }
            std::fs::write(&p, lines.join("\n")).unwrap();
            match sdsa_read::load(&d) {
                Ok(ac) => prop_assert!(ac.metrics.wing_area > 0.0),
                Err(fq::Error::Model(e)) => {
                    prop_assert!(e.location.file.starts_with(&d), "{}", e);
                    prop_assert!(e.location.line >= 1);
                }
                Err(e) => prop_assert!(false, "unlocated error: {e}"),
            }
            let _ = std::fs::remove_dir_all(&d);
        }
    }
}

/// The c172x again, with `--power-effects`: the propeller's change of force and moment with
/// α, β and the rates at the export throttle is folded into the coefficients, and the
/// spiral that the plain set misses by a quarter (round_trip_c172x_text_and_xml) comes back
/// within the interpolation error. Measured: short period 8.6e-5 relative, phugoid 4.5e-3
/// (thrust over Mach and throttle), Dutch roll 3.1e-5, roll 4.8e-8, spiral 5.5e-4; α 1.9e-4°,
/// elevator 1.2e-5, throttle 1.7e-4. Tolerances about 4 times those.
#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the JSBSim venv: scripts/setup_venv.sh or FQ_JSBSIM_ROOT"
)]
fn round_trip_c172x_with_power_effects() {
    let Some(root) = common::jsbsim_root_or_skip("round_trip_c172x_with_power_effects") else {
        return;
    };
    run_case(&Case {
        name: "c172x-power",
        model: root.join("aircraft/c172x/c172x.xml"),
        spec: TrimSpec::level(
            5_000.0 * fq::units::FT,
            SpeedSpec::Tas(185.0 * fq::units::FT),
        ),
        args: vec![
            "--alt",
            "5000ft",
            "--speed",
            "185ft/s",
            "--alpha",
            "-5:20:0.5",
            "--mach",
            "0.1,0.14,0.16,0.17,0.18,0.2,0.25",
            "--power-effects",
        ],
        tol_mode: [3.5e-4, 2e-2, 1.2e-4, 2e-7, 2.2e-3],
        tol_trim: [8e-4, 5e-5, 7e-4],
    });
}

mod mutated_xml {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 32, .. ProptestConfig::default() })]
        /// The same for the XML file: a line removed, doubled, cut in half or a number
        /// replaced; loads or fails located in the file, never panics.
        #[test]
        fn importer_survives_mutated_xml(line in 0usize..400, op in 0usize..4, n in 0u32..1_000_000) {
            let d = tmp(&format!("propx-{n}"));
            copy_dir(mutated::base_xml_dir(), &d);
            let p = d.join("boxwing.xml");
            let text = std::fs::read_to_string(&p).unwrap();
            let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
            let i = line % lines.len();
            match op {
                0 => { lines.remove(i); }
                1 => { let l = lines[i].clone(); lines.insert(i, l); }
                2 => { lines[i] = lines[i].replacen(['1', '2', '5'], "x", 1); }
                _ => { let l = lines[i].len() / 2; lines[i].truncate(l); }
            }
            std::fs::write(&p, lines.join("\n")).unwrap();
            match sdsa_read::load(&p) {
                Ok(ac) => prop_assert!(ac.metrics.wing_area > 0.0),
                Err(fq::Error::Model(e)) => {
                    prop_assert!(e.location.file == p, "{}", e);
                    prop_assert!(e.location.line >= 1);
                }
                Err(e) => prop_assert!(false, "unlocated error: {e}"),
            }
            let _ = std::fs::remove_dir_all(&d);
        }
    }
}

/// A coarse grid gets a warning naming the model's table: the c172x tabulates a lift term
/// over 13 sideslip breakpoints in ±10° (c172x.xml line 675), the default β list has 7
/// points (with 0) there; with 13 values the warning goes.
#[test]
#[cfg_attr(
    fq_no_jsbsim,
    ignore = "needs the JSBSim venv: scripts/setup_venv.sh or FQ_JSBSIM_ROOT"
)]
fn coarse_grid_warning_names_the_table() {
    let Some(root) = common::jsbsim_root_or_skip("coarse_grid_warning_names_the_table") else {
        return;
    };
    let m = root.join("aircraft/c172x/c172x.xml");
    let g = fq::export::sdsa::ExportGrid::default();
    let w = fq::export::sdsa::coarse_grid_warnings(&m, &g);
    println!("{w:#?}");
    assert!(
        w.iter().any(|l| l.contains("beta grid")
            && l.contains("CLalpha")
            && l.contains("c172x.xml:675")),
        "{w:#?}"
    );
    let fine = fq::export::sdsa::ExportGrid {
        beta_deg: vec![
            -10.0, -8.0, -6.0, -4.0, -2.0, -1.0, 1.0, 2.0, 4.0, 6.0, 8.0, 10.0,
        ],
        ..g
    };
    let w = fq::export::sdsa::coarse_grid_warnings(&m, &fine);
    assert!(!w.iter().any(|l| l.contains("beta grid")), "{w:#?}");
}

/// Every command takes a set: detected (a directory with aero.cfg, an XML file with SDSA's
/// root) or with --format sdsa; a JSBSim file with --format sdsa is an error (exit 2).
#[test]
fn commands_read_sets_by_detection_or_format() {
    let text = small_set("cli-text", "text");
    let xdir = small_set("cli-xml", "xml");
    let xml = xdir.join("boxwing.xml");
    let cond = ["--alt", "12880m", "--speed", "0.76M"];
    for p in [text.to_str().unwrap(), xml.to_str().unwrap()] {
        assert_eq!(fq(&["check", p]), 0, "check {p}");
        assert_eq!(fq(&["check", p, "--format", "sdsa"]), 0);
        let mut a = vec!["trim", p];
        a.extend(cond);
        assert_eq!(fq(&a), 0, "trim {p}");
        let mut a = vec!["linearise", p, "--format", "sdsa"];
        a.extend(cond);
        assert_eq!(fq(&a), 0, "linearise {p}");
        // the set's own reset00.xml is the default condition; assess exits 0 or 1 (assessed)
        let code = fq(&["assess", p]);
        assert!(code == 0 || code == 1, "assess {p}: {code}");
    }
    let bw = common::repo("data/boxwing.xml");
    assert_eq!(fq(&["check", bw.to_str().unwrap(), "--format", "sdsa"]), 2);
    let _ = std::fs::remove_dir_all(&text);
    let _ = std::fs::remove_dir_all(&xdir);
}

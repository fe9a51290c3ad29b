//! Hostile input against the `dualtrack` program: sizes beyond the limits, deep XML, broken
//! output streams, impossible or colliding output names, arbitrary text. Every case ends in
//! a one-line error and exit code 2 (input) or 1 (computation, writing), never a panic or an
//! abort, and leaves earlier outputs as they were.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use dualtrack_sim::scenario::BUILTIN_PAPER;
use proptest::prelude::*;

const REF: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/reference/puma560_vectors.json"
);

fn exe() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_dualtrack"));
    // The limits under test come from the environment: start from the defaults.
    for v in [
        "DUALTRACK_MAX_KNOTS",
        "DUALTRACK_MAX_RUNS",
        "DUALTRACK_MAX_JOINTS",
        "DUALTRACK_MAX_SECOND_ORDER_JOINTS",
        "DUALTRACK_MAX_OUTPUT_VALUES",
        "DUALTRACK_MAX_FILE_BYTES",
        "DUALTRACK_MAX_XML_DEPTH",
    ] {
        c.env_remove(v);
    }
    c
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dualtrack-hostile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit code `code`, one line of error on stderr containing every one of `needles`, no panic.
fn fails_with(o: &Output, code: i32, needles: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(code), "{e}");
    assert!(!e.contains("panicked"), "{e}");
    let errors: Vec<&str> = e.lines().filter(|l| l.contains("error")).collect();
    assert_eq!(errors.len(), 1, "one error line: {e}");
    assert_eq!(e.trim_end().lines().count(), 1, "one line: {e}");
    for n in needles {
        assert!(e.contains(n), "{n:?} not in {e}");
    }
}

/// The paper's robot and trajectory at 100 Hz, one plant, one disturbance and the two
/// controllers without a sweep: a `run` of a fraction of a second.
fn small_scenario() -> String {
    let head = &BUILTIN_PAPER[..BUILTIN_PAPER.find("[[plants]]").unwrap()];
    head.replace("rate_hz = 1000.0", "rate_hz = 100.0")
        .replace("magnitudes = [0.05, 0.1, 0.2, 0.4]", "magnitudes = [0.1]")
        .replace("plot_magnitude = 0.4", "plot_magnitude = 0.1")
        + r#"
[[plants]]
name = "nominal"

[[controllers]]
kind = "feedforward"
name = "feedforward"

[[controllers]]
kind = "pd"
name = "pd"
kp = [100.0, 200.0, 100.0, 10.0, 10.0, 10.0]
kd = [20.0, 40.0, 20.0, 2.0, 2.0, 2.0]
"#
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn gains(scenario: &Path, out: &Path) -> Output {
    exe()
        .arg("gains")
        .arg(scenario)
        .arg("--output")
        .arg(out)
        .output()
        .unwrap()
}

/// A chain of `n` revolute joints.
fn chain_urdf(n: usize) -> String {
    let mut s = String::from(r#"<robot name="chain"><link name="l0"/>"#);
    for i in 1..=n {
        s += &format!(
            r#"<link name="l{i}"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link><joint name="j{i}" type="revolute"><parent link="l{}"/><child link="l{i}"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="100" velocity="10"/></joint>"#,
            i - 1
        );
    }
    s + "</robot>"
}

fn zero_points(n: usize) -> String {
    let z = vec!["0"; n].join(",");
    format!(r#"{{"points": [{{"q": [{z}], "qd": [{z}], "qdd": [{z}]}}]}}"#)
}

/// The traces a `run` keeps for its outputs are bounded before any run starts: the built-in
/// study's 40 runs of 2001 ticks on 6 joints (1.4 million numbers) fail under a limit of one
/// million, named by key and variable, and nothing is written.
#[test]
fn run_traces_beyond_the_limit_are_refused_before_any_run() {
    let dir = tmp("traces");
    let p = write(&dir, "s.toml", BUILTIN_PAPER);
    let out = dir.join("R");
    let o = exe()
        .env("DUALTRACK_MAX_TRACE_VALUES", "1000000")
        .arg("run")
        .arg(&p)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    fails_with(
        &o,
        2,
        &[
            "controllers",
            "DUALTRACK_MAX_TRACE_VALUES",
            "limit of 1000000",
        ],
    );
    assert!(!out.join("metrics.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn knot_counts_beyond_the_limit_are_refused_before_allocation() {
    let dir = tmp("knots");
    let out = dir.join("g.json");
    for (from, to) in [
        ("rate_hz = 1000.0", "rate_hz = 1e20"),
        ("rate_hz = 1000.0", "rate_hz = 1e9"),
        ("tf = 2.0", "tf = 1e300"),
    ] {
        let p = write(&dir, "s.toml", &BUILTIN_PAPER.replace(from, to));
        let o = gains(&p, &out);
        fails_with(&o, 2, &["timing.rate_hz", "DUALTRACK_MAX_KNOTS", "1000000"]);
        assert!(!out.exists());
    }
    // The limit moves with its variable: 2000 ticks fail under a limit of 1000.
    let p = write(&dir, "s.toml", BUILTIN_PAPER);
    let o = exe()
        .env("DUALTRACK_MAX_KNOTS", "1000")
        .arg("gains")
        .arg(&p)
        .arg("--output")
        .arg(&out)
        .output()
        .unwrap();
    fails_with(&o, 2, &["2000", "limit of 1000"]);
    let o = exe()
        .env("DUALTRACK_MAX_KNOTS", "lots")
        .arg("gains")
        .arg(&p)
        .arg("--output")
        .arg(&out)
        .output()
        .unwrap();
    fails_with(&o, 2, &["DUALTRACK_MAX_KNOTS", "whole number"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn study_samples_beyond_the_limit_are_refused() {
    let dir = tmp("samples");
    let out = dir.join("study");
    let o = exe()
        .args(["study", "--samples", "1000000000", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    fails_with(&o, 2, &["--samples", "DUALTRACK_MAX_RUNS"]);
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn joint_counts_and_file_sizes_beyond_the_limits_are_refused() {
    let dir = tmp("joints");
    let urdf = write(&dir, "chain.urdf", &chain_urdf(4));
    let points = write(&dir, "points.json", &zero_points(4));
    let eval = |env: (&str, &str), second_order: bool| {
        let mut c = exe();
        c.env(env.0, env.1)
            .arg("eval")
            .arg("--robot")
            .arg(&urdf)
            .arg("--input")
            .arg(&points);
        if second_order {
            c.arg("--second-order");
        }
        c.output().unwrap()
    };
    let o = eval(("DUALTRACK_MAX_JOINTS", "3"), false);
    fails_with(&o, 2, &["--robot", "4 joints", "DUALTRACK_MAX_JOINTS"]);
    let o = eval(("DUALTRACK_MAX_SECOND_ORDER_JOINTS", "3"), true);
    fails_with(
        &o,
        2,
        &["--second-order", "DUALTRACK_MAX_SECOND_ORDER_JOINTS"],
    );
    // Within the limits the same files evaluate.
    let o = eval(("DUALTRACK_MAX_SECOND_ORDER_JOINTS", "4"), true);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = eval(("DUALTRACK_MAX_FILE_BYTES", "100"), false);
    fails_with(
        &o,
        2,
        &[
            "chain.urdf",
            "limit of 100 bytes",
            "DUALTRACK_MAX_FILE_BYTES",
        ],
    );
    let o = exe()
        .env("DUALTRACK_MAX_FILE_BYTES", "100")
        .args(["eval", "--robot", "puma560", "--input", REF])
        .output()
        .unwrap();
    fails_with(&o, 2, &["--input", "DUALTRACK_MAX_FILE_BYTES"]);
    // 20 points of 6 joints are 20 * (6 * 36 + 18) = 4680 numbers.
    let o = exe()
        .env("DUALTRACK_MAX_OUTPUT_VALUES", "4679")
        .args(["eval", "--robot", "puma560", "--input", REF])
        .output()
        .unwrap();
    fails_with(&o, 2, &["--input", "4680", "DUALTRACK_MAX_OUTPUT_VALUES"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn deep_xml_is_refused_before_the_parser_sees_it() {
    let dir = tmp("deep");
    let deep = format!(
        r#"<robot name="x">{}{}</robot>"#,
        "<a>".repeat(200_000),
        "</a>".repeat(200_000)
    );
    let urdf = write(&dir, "deep.urdf", &deep);
    let o = exe()
        .arg("eval")
        .arg("--robot")
        .arg(&urdf)
        .args(["--input", REF])
        .output()
        .unwrap();
    fails_with(
        &o,
        2,
        &["--robot", "deeper than 64", "DUALTRACK_MAX_XML_DEPTH"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn urdf_errors_name_links_and_joints_for_what_they_are() {
    let dir = tmp("urdf");
    let points = write(&dir, "p.json", &zero_points(1));
    let run = |text: &str| {
        let urdf = write(&dir, "r.urdf", text);
        exe()
            .arg("eval")
            .arg("--robot")
            .arg(&urdf)
            .arg("--input")
            .arg(&points)
            .output()
            .unwrap()
    };
    fails_with(&run(r#"<robot name="empty"/>"#), 2, &["has no links"]);
    let one = chain_urdf(1);
    fails_with(
        &run(&one.replace(r#"<child link="l1"/>"#, r#"<child link="ghost"/>"#)),
        2,
        &["joint `j1`: child link `ghost` is not defined"],
    );
    let two_parents = chain_urdf(2).replace(r#"<parent link="l1"/>"#, r#"<parent link="l0"/>"#);
    let two_parents = two_parents.replace(r#"<child link="l2"/>"#, r#"<child link="l1"/>"#);
    fails_with(
        &run(&two_parents),
        2,
        &["link `l1` is the child of two joints, `j1` and `j2`"],
    );
    fails_with(
        &run(&one.replace(r#"<origin xyz="0 0 0.1"/>"#, r#"<origin xyz="0 0 inf"/>"#)),
        2,
        &["joint `j1`: non-finite value in `origin`"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn scenario_messages_are_one_line_and_name_the_key() {
    let dir = tmp("messages");
    let out = dir.join("g.json");
    for (from, to, key, reason) in [
        (
            "rate_hz = 1000.0",
            "rate_hz = nan",
            "timing.rate_hz",
            "must be finite",
        ),
        ("tf = 2.0", "tf = inf", "trajectory.tf", "must be finite"),
        ("tf = 2.0", "tf = -2.0", "trajectory.tf", "must be > 0"),
        (
            "magnitudes = [0.05, 0.1, 0.2, 0.4]",
            "magnitudes = [0.05, 0.4, 0.2, 0.4]",
            "disturbances.magnitudes[3]",
            "repeats disturbances.magnitudes[1]",
        ),
        (
            "[timing]",
            "[timing]\nrate_hz = 5",
            "line 20, column 1, at `rate_hz`",
            "duplicate key",
        ),
    ] {
        let text = BUILTIN_PAPER.replace(from, to);
        assert_ne!(text, BUILTIN_PAPER);
        let p = write(&dir, "s.toml", &text);
        fails_with(&gains(&p, &out), 2, &[key, reason]);
    }
    // A scenario file that does not exist is an input problem, like a missing --input.
    fails_with(&gains(&dir.join("none.toml"), &out), 2, &["none.toml"]);
    let o = exe()
        .args(["eval", "--robot", "puma560", "--input"])
        .arg(dir.join("none.json"))
        .output()
        .unwrap();
    fails_with(&o, 2, &["--input", "none.json"]);
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn broken_and_full_standard_output_is_an_error_not_a_panic() {
    // A reader that goes away at once: the output (MBs with --second-order) hits a broken pipe.
    let mut child = exe()
        .args([
            "eval",
            "--robot",
            "puma560",
            "--second-order",
            "--input",
            REF,
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    fails_with(&o, 1, &["standard output"]);
    let full = std::fs::File::create("/dev/full").unwrap();
    let o = exe()
        .args(["eval", "--robot", "puma560", "--input", REF])
        .stdout(full)
        .output()
        .unwrap();
    fails_with(&o, 1, &["standard output", "No space left"]);
}

#[test]
fn an_unwritable_output_names_the_path_given() {
    let o = exe()
        .args(["eval", "--robot", "puma560", "--input", REF])
        .args(["--output", "/proc/dualtrack-no/out.json"])
        .output()
        .unwrap();
    fails_with(&o, 1, &["/proc/dualtrack-no/out.json"]);
    assert!(!stderr(&o).contains(".tmp"), "{}", stderr(&o));
}

fn run(scenario: &Path, out: &Path) -> Output {
    exe()
        .arg("run")
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

/// Every file under `dir` with its bytes, sorted.
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut all = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                all.push((p.clone(), std::fs::read(&p).unwrap()));
            }
        }
    }
    all.sort();
    all
}

#[test]
fn run_outputs_are_all_or_nothing_and_never_share_a_file() {
    let dir = tmp("outset");
    let scenario = write(&dir, "s.toml", &small_scenario());
    let out = dir.join("R");
    let o = run(&scenario, &out);
    assert!(o.status.success(), "{}", stderr(&o));
    let csvs = std::fs::read_dir(out.join("timeseries")).unwrap().count();
    assert_eq!(csvs, 2);
    // Without an optimal controller there is no precompute time: the key is absent, not null.
    let info = std::fs::read_to_string(out.join("run_info.json")).unwrap();
    assert!(!info.contains("null"), "{info}");
    // Files of the folder outside the set survive a run; the set is replaced whole.
    std::fs::create_dir_all(out.join("study")).unwrap();
    std::fs::write(out.join("study/keep.txt"), "mine").unwrap();
    std::fs::write(out.join("timeseries/stale.csv"), "old").unwrap();
    let o = run(&scenario, &out);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read(out.join("study/keep.txt")).unwrap(), b"mine");
    assert!(!out.join("timeseries/stale.csv").exists());
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.starts_with('.')), "{names:?}");
    let before = snapshot(&out);

    // Each of these fails before any computation and leaves every earlier file as it was.
    let cases: [(&str, String, &[&str]); 3] = [
        (
            "collide",
            small_scenario()
                .replace(r#"name = "pd""#, r#"name = "feed forward""#)
                .replace(r#"name = "feedforward""#, r#"name = "feed_forward""#),
            &["controllers[1].name", "feed_forward", "collide"],
        ),
        (
            "case",
            small_scenario().replace(r#"name = "pd""#, r#"name = "FEEDFORWARD""#),
            &["controllers[1].name", "FEEDFORWARD"],
        ),
        (
            "long",
            small_scenario().replace(r#"name = "pd""#, &format!("name = \"{}\"", "p".repeat(300))),
            &["controllers[1].name", "bytes long"],
        ),
    ];
    for (tag, text, needles) in cases {
        let p = write(&dir, &format!("{tag}.toml"), &text);
        fails_with(&run(&p, &out), 2, needles);
        assert_eq!(snapshot(&out), before, "{tag}");
    }
    // A run whose computation fails (an initial state beyond the loop's bounds: no run can
    // start, unlike a controller that diverges on the way, which is recorded as a result)
    // names the controller and leaves the earlier results as they were.
    let wild = small_scenario()
        .replace("magnitudes = [0.1]", "magnitudes = [1e9]")
        .replace("plot_magnitude = 0.1", "plot_magnitude = 1e9");
    let p = write(&dir, "wild.toml", &wild);
    fails_with(
        &run(&p, &out),
        1,
        &["diverged", "controller `", "plant `nominal`"],
    );
    assert_eq!(snapshot(&out), before);
    // An entry of the set that exists with the wrong kind is refused, up front.
    let plots_as_file = dir.join("P");
    std::fs::create_dir_all(&plots_as_file).unwrap();
    std::fs::write(plots_as_file.join("metrics.json"), "earlier").unwrap();
    std::fs::write(plots_as_file.join("timeseries"), "a file").unwrap();
    let o = run(&scenario, &plots_as_file);
    fails_with(&o, 2, &["--out", "timeseries", "not a directory"]);
    assert_eq!(
        std::fs::read(plots_as_file.join("metrics.json")).unwrap(),
        b"earlier"
    );
    let o = exe()
        .args(["study", "--out"])
        .arg(plots_as_file.join("metrics.json"))
        .output()
        .unwrap();
    fails_with(&o, 2, &["--out", "not a directory"]);
    std::fs::write(plots_as_file.join("plots"), "a file").unwrap();
    let o = exe()
        .args(["study", "--out"])
        .arg(&plots_as_file)
        .output()
        .unwrap();
    fails_with(&o, 2, &["--out", "plots", "not a directory"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Valid TOML lines cut, repeated, or with a value replaced: whatever comes of it, the program
/// ends with success or one error line, and exit code 2 unless the input was valid.
fn mutate(text: &str, line: usize, how: u8, value: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let i = line % lines.len();
    match how % 4 {
        0 => {
            lines.remove(i);
        }
        1 => {
            let l = lines[i].clone();
            lines.insert(i, l);
        }
        2 => {
            if let Some(eq) = lines[i].find('=') {
                lines[i] = format!("{}= {value}", &lines[i][..eq]);
            }
        }
        _ => {
            let cut = lines[i].len() / 2;
            lines[i] = lines[i].chars().take(cut).collect();
        }
    }
    lines.join("\n")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn mutated_scenarios_fail_cleanly(
        line in 0usize..200,
        how in 0u8..4,
        value in prop::sample::select(vec![
            "nan", "-inf", "1e308", "-1", "0", "\"x\"", "[]", "[1e300, 0]", "{}", "true",
            "18446744073709551616", "[[[[]]]]",
        ]),
    ) {
        let dir = tmp(&format!("prop-{line}-{how}"));
        let text = mutate(&small_scenario(), line, how, value);
        let p = write(&dir, "s.toml", &text);
        // A small knot limit keeps a valid mutant's work small.
        let o = exe()
            .env("DUALTRACK_MAX_KNOTS", "400")
            .arg("gains")
            .arg(&p)
            .args(["--method", "discrete", "--output"])
            .arg(dir.join("g.json"))
            .output()
            .unwrap();
        let e = stderr(&o);
        prop_assert!(!e.contains("panicked"), "{}", e);
        match o.status.code() {
            Some(0) => prop_assert!(dir.join("g.json").exists()),
            Some(2) | Some(1) => {
                prop_assert_eq!(e.lines().filter(|l| l.contains("error")).count(), 1, "{}", e);
                prop_assert!(!dir.join("g.json").exists());
            }
            c => prop_assert!(false, "exit {:?}: {}", c, e),
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// `text` with the byte range at `at` (modulo the length) replaced by `with`.
fn splice(text: &str, at: usize, len: usize, with: &str) -> String {
    let mut b = text.as_bytes().to_vec();
    let i = at % (b.len() + 1);
    let j = (i + len).min(b.len());
    b.splice(i..j, with.bytes());
    String::from_utf8_lossy(&b).into_owned()
}

fn pieces() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec![
        "",
        "<",
        ">",
        "/>",
        "</joint>",
        "<link name=\"l1\"/>",
        "\"",
        "'",
        "<!--",
        "NaN",
        "-1e400",
        "<joint name=\"j9\" type=\"floating\">",
        "<robot>",
        "&amp;",
        "<![CDATA[",
        "\n",
        "0 0",
        "type=\"prismatic\"",
        "<mimic joint=\"j1\"/>",
        "<parent link=\"l9\"/>",
    ])
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Mutated URDF text builds a model or returns an error; a model it builds evaluates or
    /// returns an error.
    #[test]
    fn mutated_urdf_never_panics(at in 0usize..4000, len in 0usize..40, with in pieces()) {
        let text = splice(&chain_urdf(3), at, len, with);
        if let Ok(m) = dynamics::from_urdf_str(&text) {
            let n = m.dof();
            let mut ws = dynamics::Workspace::new(&m);
            let z = vec![0.1; n];
            let _ = ws.linearize(&m, &z, &z, &z);
        }
    }

    /// Mutated scenario text parses and validates or returns an input error.
    #[test]
    fn mutated_scenario_text_never_panics(at in 0usize..3000, len in 0usize..20, with in prop::sample::select(vec![
        "", "nan", "inf", "-inf", "1e308", "-1", "[", "]", "=", "\"", "\n[timing]\n", "[[plants]]\nname = \"x\"\n",
        "0.0, 0.0", "{", "9999999999999999999999",
    ])) {
        let text = splice(&small_scenario(), at, len, with);
        if let Ok(s) = dualtrack_sim::scenario::Scenario::from_toml(&text)
            && let Err(e) = s.validate(6, &[(-10.0, 10.0); 6])
        {
            prop_assert_eq!(e.exit_code(), 2);
            prop_assert!(!e.to_string().contains('\n'), "{}", e);
        }
    }

    /// Mutated eval points parse or return an error naming a key; parsed points evaluate or
    /// return an error.
    #[test]
    fn mutated_eval_points_never_panic(at in 0usize..200, len in 0usize..10, with in prop::sample::select(vec![
        "", "null", "1e400", "-0", "[", "]", "{", "}", ",", "\"q\"", "[1,2,3,4,5,6]", "1e308",
    ])) {
        let z = "[0.1,0.2,0.3,0.4,0.5,0.6]";
        let text = splice(&format!(r#"{{"points": [{{"q": {z}, "qd": {z}, "qdd": {z}}}]}}"#), at, len, with);
        match dualtrack_cli::eval::parse_points(&text, 6) {
            Ok(points) => {
                let _ = dualtrack_cli::eval::evaluate(&puma560::model(), &points, false);
            }
            Err(e) => prop_assert_eq!(e.exit_code(), 2),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    /// The program on mutated URDF text: an evaluation, or one error line with exit code 2
    /// (the file is input) and no output file.
    #[test]
    fn mutated_urdf_files_fail_cleanly(at in 0usize..4000, len in 0usize..40, with in pieces()) {
        let dir = tmp(&format!("prop-urdf-{at}-{len}"));
        let urdf = write(&dir, "r.urdf", &splice(&chain_urdf(3), at, len, with));
        let points = write(&dir, "p.json", &zero_points(3));
        let out = dir.join("out.json");
        let o = exe()
            .arg("eval")
            .arg("--robot")
            .arg(&urdf)
            .arg("--input")
            .arg(&points)
            .arg("--output")
            .arg(&out)
            .output()
            .unwrap();
        let e = stderr(&o);
        prop_assert!(!e.contains("panicked"), "{}", e);
        match o.status.code() {
            Some(0) => prop_assert!(out.exists()),
            Some(2) => {
                prop_assert_eq!(e.lines().filter(|l| l.contains("error")).count(), 1, "{}", e);
                prop_assert!(!out.exists());
            }
            c => prop_assert!(false, "exit {:?}: {}", c, e),
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

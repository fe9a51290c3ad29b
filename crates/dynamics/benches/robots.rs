//! The five entry points on the robots of `../shared/robots/` (UR5, Panda), the PUMA-560 URDF,
//! and generated arms of the same kinds, for the side-by-side table with Pinocchio
//! (`../shared/peers/pinocchio_bench/`, which times `rnea`, `crba`, `aba`,
//! `computeRNEADerivatives` and `ComputeRNEASecondOrderDerivatives` on the same URDFs):
//! `inverse_dynamics`, `mass_matrix`, `forward_dynamics`, `linearize`, `second_order`, at 256
//! random states (q in [-1, 1], qd and qdd in [-1, 1], as the Pinocchio kit draws them), the
//! time per call.
//!
//! Generated models (their URDFs are written to `target/robots/` so that the Pinocchio kit's
//! `export_model.py` reads the same files):
//! - `xyz7`: a 7-joint arm whose joint axes cycle through x, y, z;
//! - `tree19`: a torso joint carrying two such 7-joint arms, each with a prismatic gripper
//!   finger, and a 2-joint head (19 joints);
//! - `chain6` .. `chain48` (group `growth`): serial arms of 6, 12, 24, 48 joints with axes
//!   cycling through x, y, z, for the growth exponents of `linearize` and `second_order`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use dynamics::{Model, Workspace};
use std::fmt::Write;
use std::hint::black_box;

const POINTS: usize = 256;

/// splitmix64 uniform in [-1, 1).
fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

/// One link and its joint, in URDF.
struct Link<'a> {
    name: String,
    parent: &'a str,
    prismatic: bool,
    axis: usize,
    xyz: [f64; 3],
    mass: f64,
}

fn urdf(robot: &str, links: &[Link<'_>]) -> String {
    let mut s = format!("<robot name=\"{robot}\">\n<link name=\"base\"/>\n");
    for (i, l) in links.iter().enumerate() {
        let axis = ["1 0 0", "0 1 0", "0 0 1"][l.axis];
        let kind = if l.prismatic { "prismatic" } else { "revolute" };
        let m = l.mass;
        let (ix, iy, iz, ixy, iyz) = (0.02 * m, 0.025 * m, 0.015 * m, 0.001 * m, 0.0005 * m);
        let [x, y, z] = l.xyz;
        let _ = write!(
            s,
            "<link name=\"{n}\"><inertial><origin xyz=\"0.01 0.02 0.05\" rpy=\"0 0 0\"/>\
             <mass value=\"{m}\"/><inertia ixx=\"{ix}\" ixy=\"{ixy}\" ixz=\"0\" iyy=\"{iy}\" \
             iyz=\"{iyz}\" izz=\"{iz}\"/></inertial></link>\n\
             <joint name=\"j{i}_{n}\" type=\"{kind}\"><parent link=\"{p}\"/><child link=\"{n}\"/>\
             <origin xyz=\"{x} {y} {z}\" rpy=\"0 0 0\"/><axis xyz=\"{axis}\"/>\
             <limit effort=\"100\" velocity=\"3\" lower=\"-3\" upper=\"3\"/></joint>\n",
            n = l.name,
            p = l.parent,
        );
    }
    s + "</robot>\n"
}

/// A serial arm of `n` joints with axes cycling x, y, z, hanging from `parent`.
fn arm<'a>(prefix: &str, parent: &'a str, n: usize, names: &'a [String]) -> Vec<Link<'a>> {
    (0..n)
        .map(|i| Link {
            name: format!("{prefix}{i}"),
            parent: if i == 0 { parent } else { &names[i - 1] },
            prismatic: false,
            axis: i % 3,
            xyz: [0.02, 0.01 * (i % 2) as f64, 0.12],
            mass: 2.0 - 0.15 * (i % 8) as f64,
        })
        .collect()
}

fn names(prefix: &str, n: usize) -> Vec<String> {
    (0..n).map(|i| format!("{prefix}{i}")).collect()
}

/// The URDFs of the generated models.
fn generated() -> Vec<(String, String)> {
    let mut out = Vec::new();
    let a = names("a", 48);
    for n in [7, 6, 12, 24, 48] {
        let name = if n == 7 {
            "xyz7".into()
        } else {
            format!("chain{n}")
        };
        out.push((name.clone(), urdf(&name, &arm("a", "base", n, &a))));
    }
    let (l, r) = (names("l", 7), names("r", 7));
    let mut links = vec![Link {
        name: "torso".into(),
        parent: "base",
        prismatic: false,
        axis: 2,
        xyz: [0.0, 0.0, 0.5],
        mass: 10.0,
    }];
    for (side, arm_names, y) in [("l", &l, 0.2), ("r", &r, -0.2)] {
        let mut a = arm(side, "torso", 7, arm_names);
        a[0].xyz = [0.0, y, 0.3];
        links.extend(a);
        links.push(Link {
            name: format!("{side}_finger"),
            parent: &arm_names[6],
            prismatic: true,
            axis: 1,
            xyz: [0.0, 0.0, 0.05],
            mass: 0.05,
        });
    }
    let head = names("h", 2);
    links.extend((0..2).map(|i| Link {
        name: head[i].clone(),
        parent: if i == 0 { "torso" } else { &head[0] },
        prismatic: false,
        axis: 2 - i,
        xyz: [0.0, 0.0, 0.1 + 0.3 * (1 - i) as f64],
        mass: 1.0,
    }));
    out.push(("tree19".into(), urdf("tree19", &links)));
    out
}

/// The models by name: the URDF files read as a user would, the generated ones written to
/// `target/robots/` first.
fn models() -> Vec<(String, Model)> {
    let dir = env!("CARGO_MANIFEST_DIR");
    let mut out = vec![(
        "puma560".to_string(),
        dynamics::from_urdf_file(format!("{dir}/../puma560/urdf/puma560.urdf")).unwrap(),
    )];
    for robot in ["ur5", "panda"] {
        let path = format!("{dir}/../../../shared/robots/{robot}.urdf");
        out.push((robot.into(), dynamics::from_urdf_file(path).unwrap()));
    }
    let target = format!("{dir}/../../target/robots");
    std::fs::create_dir_all(&target).unwrap();
    for (name, text) in generated() {
        let path = format!("{target}/{name}.urdf");
        std::fs::write(&path, &text).unwrap();
        out.push((name, dynamics::from_urdf_file(&path).unwrap()));
    }
    out
}

fn states(n: usize) -> Vec<[Vec<f64>; 3]> {
    let mut s = 0x0B07_5EED_u64;
    (0..POINTS)
        .map(|_| std::array::from_fn(|_| (0..n).map(|_| uniform(&mut s)).collect()))
        .collect()
}

/// Times `f` cycling through the states.
fn run(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: BenchmarkId,
    m: &Model,
    f: Entry,
) {
    let pts = states(m.dof());
    let mut ws = Workspace::new(m);
    let mut k = 0;
    g.bench_function(id, |b| {
        b.iter(|| {
            let [q, qd, x] = &pts[k % POINTS];
            k += 1;
            f(&mut ws, m, black_box(q), black_box(qd), black_box(x));
        })
    });
}

/// One entry point, timed on a workspace at a state `(q, qd, qdd or tau)`.
type Entry = fn(&mut Workspace, &Model, &[f64], &[f64], &[f64]);

const ENTRIES: [(&str, Entry); 5] = [
    ("inverse_dynamics", |ws, m, q, qd, a| {
        black_box(ws.inverse_dynamics(m, q, qd, a).unwrap());
    }),
    ("mass_matrix", |ws, m, q, _, _| {
        black_box(ws.mass_matrix(m, q).unwrap());
    }),
    ("forward_dynamics", |ws, m, q, qd, tau| {
        black_box(ws.forward_dynamics(m, q, qd, tau).unwrap());
    }),
    ("linearize", |ws, m, q, qd, a| {
        black_box(ws.linearize(m, q, qd, a).unwrap());
    }),
    ("second_order", |ws, m, q, qd, a| {
        black_box(ws.second_order(m, q, qd, a).unwrap());
    }),
];

fn bench(c: &mut Criterion) {
    let all = models();
    // Group `robots`: every entry point on each robot; `growth`: the derivatives on the chains.
    for (group, chains, entries) in [
        ("robots", false, &ENTRIES[..]),
        ("growth", true, &ENTRIES[3..]),
    ] {
        let mut g = c.benchmark_group(group);
        for (name, m) in all.iter().filter(|(n, _)| n.starts_with("chain") == chains) {
            for &(entry, f) in entries {
                run(&mut g, BenchmarkId::new(entry, name), m, f);
            }
        }
        g.finish();
    }
    // Group `rows`: `inverse_dynamics_rows` over all the states at once (the time of one call
    // of `POINTS` rows; divide by `POINTS` for a row), against `inverse_dynamics` per row.
    let mut g = c.benchmark_group("rows");
    g.throughput(criterion::Throughput::Elements(POINTS as u64));
    for (name, m) in all.iter().filter(|(n, _)| !n.starts_with("chain")) {
        let n = m.dof();
        let table =
            |k: usize| -> Vec<f64> { states(n).iter().flat_map(|s| s[k].clone()).collect() };
        let (q, qd, qdd) = (table(0), table(1), table(2));
        let mut tau = vec![0.0; POINTS * n];
        let mut ws = Workspace::new(m);
        g.bench_function(BenchmarkId::new("inverse_dynamics_rows", name), |b| {
            b.iter(|| {
                ws.inverse_dynamics_rows(m, black_box(&q), &qd, &qdd, &mut tau)
                    .unwrap();
                black_box(&tau);
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

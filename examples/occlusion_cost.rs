//! The cost of `point_to_polygon_occluded` in units of one
//! `point_to_polygon` call on a quad, measured in the same run.
//!
//! ```text
//! cargo run --release --example occlusion_cost            wall-clock ratios (noisy)
//! cargo run --release --example occlusion_cost count C N  N calls of case C, for callgrind:
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/occlusion_cost count C N
//! ```
//!
//! The source: a unit square 2 above the receivers, emitting downwards;
//! 64 receivers on a grid of 0.4 × 0.4 under its centre. Cases:
//! `quad` (the unit: `point_to_polygon`), `none` (no occluders),
//! `one` (a 0.2 × 0.2 plate at height 1 over the centre, in view),
//! `baffle` (a 0.3-deep baffle hanging from one edge of the source),
//! `far1000` (1 000 plates scattered in a 10 × 10 × 3 room, none in the
//! box of the view), `near1000` (1 000 plates inside the view's box but
//! outside its pyramid: beside the receivers, low down), `tree100k`
//! (100 000 plates in the room through an `OccluderTree`, none in view).

use std::hint::black_box;
use std::time::Instant;

use formfactor::{
    Error, OccluderTree, TreeNode, Vec3, point_to_polygon, point_to_polygon_occluded,
    point_to_polygon_occluded_by,
};

const fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

/// A horizontal square plate of side `s` centred at `(x, y, z)`.
fn plate(x: f32, y: f32, z: f32, s: f32) -> [Vec3; 4] {
    let h = 0.5 * s;
    [
        v(x - h, y - h, z),
        v(x + h, y - h, z),
        v(x + h, y + h, z),
        v(x - h, y + h, z),
    ]
}

struct Rng(u64);
impl Rng {
    fn unit(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((self.0 >> 40) as f32) / (1u64 << 24) as f32
    }
}

struct Scene {
    source: [Vec3; 4],
    receivers: Vec<Vec3>,
    one: Vec<[Vec3; 4]>,
    baffle: Vec<[Vec3; 4]>,
    far: Vec<[Vec3; 4]>,
    near: Vec<[Vec3; 4]>,
    room: Vec<[Vec3; 4]>,
}

fn scene() -> Scene {
    let source = [
        v(-0.5, -0.5, 2.0),
        v(-0.5, 0.5, 2.0),
        v(0.5, 0.5, 2.0),
        v(0.5, -0.5, 2.0),
    ];
    let mut receivers = Vec::new();
    for i in 0..8 {
        for j in 0..8 {
            receivers.push(v(
                -0.2 + 0.4 * i as f32 / 7.0,
                -0.2 + 0.4 * j as f32 / 7.0,
                0.0,
            ));
        }
    }
    let mut rng = Rng(7);
    let scatter = |count: usize, rng: &mut Rng| {
        let mut out = Vec::new();
        while out.len() < count {
            let (x, y, z) = (
                10.0 * rng.unit() - 5.0,
                10.0 * rng.unit() - 5.0,
                3.0 * rng.unit(),
            );
            let p = plate(x, y, z, 0.1 + 0.2 * rng.unit());
            // None in the box of the view (receivers and source).
            let inside = p.iter().any(|q| q.x.abs() <= 0.55 && q.y.abs() <= 0.55)
                || (x.abs() < 0.7 && y.abs() < 0.7);
            if !inside {
                out.push(p);
            }
        }
        out
    };
    let far = scatter(1000, &mut rng);
    let room = scatter(100_000, &mut rng);
    // Inside the box [-0.5, 0.5]² × [0, 2] but outside every receiver's
    // pyramid over the source: the pyramid's side at height z is at
    // 0.2 + 0.3 z / 2 from the axis, so plates at height z below 0.4 with
    // their inner edge beyond 0.3.
    let mut near = Vec::new();
    while near.len() < 1000 {
        let z = 0.02 + 0.3 * rng.unit();
        let s = 0.05 + 0.1 * rng.unit();
        let a = 0.3 + 0.5 * s + (0.45 - 0.3 - s).max(0.0) * rng.unit();
        let b = 0.9 * rng.unit() - 0.45;
        let (x, y) = match near.len() % 4 {
            0 => (a, b),
            1 => (-a, b),
            2 => (b, a),
            _ => (b, -a),
        };
        near.push(plate(x, y, z, s));
    }
    let one = vec![plate(0.0, 0.0, 1.0, 0.2)];
    let baffle = vec![[
        v(-0.5, 0.5, 2.0),
        v(0.5, 0.5, 2.0),
        v(0.5, 0.4, 1.7),
        v(-0.5, 0.4, 1.7),
    ]];
    Scene {
        source,
        receivers,
        one,
        baffle,
        far,
        near,
        room,
    }
}

fn run(case: &str, s: &Scene, tree: &OccluderTree<'_, [Vec3; 4]>) -> Result<f32, Error> {
    // One loop per case: the dispatch stays outside the measured calls.
    fn each(
        s: &Scene,
        mut f: impl FnMut(Vec3, &[Vec3]) -> Result<f32, Error>,
    ) -> Result<f32, Error> {
        let mut acc = 0.0;
        for &p in &s.receivers {
            acc += f(black_box(p), black_box(&s.source[..]))?;
        }
        Ok(acc)
    }
    match case {
        "quad" => each(s, |p, src| point_to_polygon(p, Vec3::Z, src)),
        "none" => each(s, |p, src| {
            point_to_polygon_occluded::<&[Vec3]>(p, Vec3::Z, src, &[]).map_err(Error::from)
        }),
        "one" => each(s, |p, src| {
            point_to_polygon_occluded(p, Vec3::Z, src, &s.one).map_err(Error::from)
        }),
        "baffle" => each(s, |p, src| {
            point_to_polygon_occluded(p, Vec3::Z, src, &s.baffle).map_err(Error::from)
        }),
        "far1000" => each(s, |p, src| {
            point_to_polygon_occluded(p, Vec3::Z, src, &s.far).map_err(Error::from)
        }),
        "near1000" => each(s, |p, src| {
            point_to_polygon_occluded(p, Vec3::Z, src, &s.near).map_err(Error::from)
        }),
        "tree100k" => each(s, |p, src| {
            point_to_polygon_occluded_by(p, Vec3::Z, src, tree).map_err(Error::from)
        }),
        _ => Ok(0.0),
    }
}

const CASES: [&str; 7] = [
    "quad", "none", "one", "baffle", "far1000", "near1000", "tree100k",
];

fn main() -> Result<(), Error> {
    let s = scene();
    let mut nodes = vec![TreeNode::EMPTY; OccluderTree::<[Vec3; 4]>::nodes_for(s.room.len())];
    let tree = OccluderTree::build(&s.room, &mut nodes)?;
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("count") {
        let case = args.get(2).map(String::as_str).unwrap_or("quad");
        let n: usize = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(1);
        let mut acc = 0.0;
        for _ in 0..n {
            acc += run(case, &s, &tree)?;
        }
        println!("{case} x {n}: {acc}");
        return Ok(());
    }
    // Every case is what it claims: nothing in view changes nothing.
    let open = run("quad", &s, &tree)?;
    for case in ["none", "far1000", "near1000", "tree100k"] {
        assert_eq!(run(case, &s, &tree)?.to_bits(), open.to_bits(), "{case}");
    }
    assert!(run("one", &s, &tree)? < open);
    assert!(run("baffle", &s, &tree)? < open);
    let time = |case: &str| -> Result<f64, Error> {
        let mut best = f64::MAX;
        for _ in 0..7 {
            let reps = if case.ends_with("1000") || case == "tree100k" {
                20
            } else {
                2000
            };
            let t = Instant::now();
            for _ in 0..reps {
                black_box(run(case, &s, &tree)?);
            }
            best = best.min(t.elapsed().as_secs_f64() / (reps * s.receivers.len()) as f64);
        }
        Ok(best)
    };
    let unit = time("quad")?;
    println!(
        "point_to_polygon on a quad: {:.1} ns (best of 7)",
        unit * 1e9
    );
    for case in CASES {
        let t = time(case)?;
        println!(
            "{case:>9}: {:8.1} ns  {:6.2} x point_to_polygon",
            t * 1e9,
            t / unit
        );
    }
    Ok(())
}

//! The envelope of the separated-pair rule's error (`src/pair_rule.rs`,
//! `ENVELOPE`): the `n`-point product Gauss–Legendre rule (`n` = 1..6) on
//! pairs of random convex polygons (3 to 6 vertices, aspect down to 1 : 20,
//! sizes up to 10 : 1 apart, tilted up to grazing, each wholly in front of
//! the other) and on patches of split boxes (squares and 1 : 2 : 3
//! rectangles, parallel and perpendicular), cut into the same pieces as the
//! crate's rule, in `f64`, against the 16-point rule (kept where it is
//! within `1e-12` of the 15-point one).
//!
//! The variable is the pair's *clearance*: the gap between the bounding
//! spheres over the longest side of the two patches' pieces,
//!
//! ```text
//! q = (|c_b − c_a| − r_a − r_b) / max(ℓ_a, ℓ_b)
//! ```
//!
//! (each parameter line of a piece is a straight segment no longer than
//! `ℓ`, and the kernel's poles in that parameter lie at least the gap over
//! `ℓ` off the segment, which sets the rule's geometric rate). Prints, for
//! each clearance edge, the largest relative error seen at that clearance
//! or more on the calibration pairs (seed 1), rounded up to two digits;
//! then the largest ratio of a fresh pair's error (seed 2) to the envelope
//! at its clearance, per order; then the same for Radon's 7-point rule of
//! degree 5 (for comparison: the crate does not use it); then the factor
//! the order comparison needs on `|Q(n) − Q(n − 2)|`.
//!
//! ```text
//! cargo run --release --example pair_rule_envelope [pairs] [boxes]
//! ```
//!
//! (20 000 pairs by default; `boxes`: the split boxes' patch pairs alone,
//! for comparison, not the calibration.)
//!
//! ```text
//! ```

/// Gauss–Legendre on `[0, 1]`: `(node, weight)` by Newton on `P_n`.
fn gauss(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for i in 1..=n {
        let mut x = (std::f64::consts::PI * (i as f64 - 0.25) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let k = k as f64;
                (p0, p1) = (p1, ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k);
            }
            if n == 1 {
                p1 = x;
                dp = 1.0;
            } else {
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            }
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        let (mut p0, mut p1) = (1.0, x);
        for k in 2..=n {
            let k = k as f64;
            (p0, p1) = (p1, ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k);
        }
        if n > 1 {
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
        }
        out.push(((1.0 - x) / 2.0, 1.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

type V = [f64; 3];
fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn add(a: V, b: V) -> V {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn sc(a: V, s: f64) -> V {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V, b: V) -> V {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn unit(a: V) -> V {
    sc(a, 1.0 / dot(a, a).sqrt())
}
fn len(a: V) -> f64 {
    dot(a, a).sqrt()
}

/// The crate's pieces: `(v0 v1 v2 v3)`, `(v0 v3 v4 v5)`, a triangle with
/// its last vertex repeated.
fn pieces(v: &[V]) -> Vec<[V; 4]> {
    let k = v.len();
    let at = |i: usize| v[i.min(k - 1)];
    let mut p = vec![[at(0), at(1), at(2), at(3)]];
    if k > 4 {
        p.push([at(0), at(3), at(4), at(5)]);
    }
    p
}

/// A rule on the unit square: `(s, t, weight)`, weights summing to 1.
type Nodes = Vec<(f64, f64, f64)>;

/// The `n × n` Gauss–Legendre product rule.
fn product(n: usize) -> Nodes {
    let g = gauss(n);
    let mut out = Vec::new();
    for &(s, ws) in &g {
        for &(t, wt) in &g {
            out.push((s, t, ws * wt));
        }
    }
    out
}

/// Radon's 7-point rule of degree 5 on the square (Stroud, C2 5-1):
/// the centre, `(0, ±√(14/15))` and `(±√(3/5), ±√(1/3))` on `[−1, 1]²`
/// with weights 2/7, 5/63 and 5/36 of the area.
fn radon() -> Nodes {
    let (a, b, c) = (
        (14.0f64 / 15.0).sqrt(),
        (0.6f64).sqrt(),
        (1.0f64 / 3.0).sqrt(),
    );
    let m = |x: f64| 0.5 * (1.0 + x);
    let mut out = vec![
        (0.5, 0.5, 2.0 / 7.0),
        (0.5, m(-a), 5.0 / 63.0),
        (0.5, m(a), 5.0 / 63.0),
    ];
    for x in [-b, b] {
        for y in [-c, c] {
            out.push((m(x), m(y), 5.0 / 36.0));
        }
    }
    out
}

/// The rule's points and weights on a polygon.
fn points(v: &[V], n: V, rule: &Nodes) -> Vec<(V, f64)> {
    let mut out = Vec::new();
    for [p0, p1, p2, p3] in pieces(v) {
        let (e1, e2) = (sub(p1, p0), sub(p3, p0));
        let g = sub(sub(p2, p3), e1);
        for &(s, t, w) in rule {
            let p = add(add(p0, sc(e1, s)), add(sc(e2, t), sc(g, s * t)));
            let ds = add(e1, sc(g, t));
            let dt = add(e2, sc(g, s));
            out.push((p, w * dot(n, cross(ds, dt))));
        }
    }
    out
}

struct Pair {
    a: Vec<V>,
    na: V,
    b: Vec<V>,
    nb: V,
}

fn q(p: &Pair, rule: &Nodes) -> f64 {
    let pa = points(&p.a, p.na, rule);
    let pb = points(&p.b, p.nb, rule);
    let area: f64 = pa.iter().map(|x| x.1).sum();
    let mut tot = 0.0;
    for &(x, wx) in &pa {
        for &(y, wy) in &pb {
            let d = sub(y, x);
            let r2 = dot(d, d);
            tot += wx * wy * dot(p.na, d) * (-dot(p.nb, d)) / (r2 * r2);
        }
    }
    tot / (std::f64::consts::PI * area)
}

fn centre(p: &[V]) -> V {
    sc(
        p.iter().fold([0.0; 3], |s, &v| add(s, v)),
        1.0 / p.len() as f64,
    )
}
fn radius(p: &[V]) -> f64 {
    let c = centre(p);
    p.iter().map(|&v| len(sub(v, c))).fold(0.0, f64::max)
}
/// The longest side of the polygon's pieces.
fn longest(p: &[V]) -> f64 {
    let mut m = 0.0_f64;
    for [p0, p1, p2, p3] in pieces(p) {
        for (a, b) in [(p0, p1), (p1, p2), (p2, p3), (p3, p0)] {
            m = m.max(len(sub(b, a)));
        }
    }
    m
}
/// `(separation, clearance)` of a pair.
fn measures(p: &Pair) -> (f64, f64) {
    let (ca, cb) = (centre(&p.a), centre(&p.b));
    let dist = len(sub(cb, ca));
    let (ra, rb) = (radius(&p.a), radius(&p.b));
    (
        dist / (ra + rb),
        (dist - ra - rb) / longest(&p.a).max(longest(&p.b)),
    )
}

/// splitmix64.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
    fn gauss(&mut self) -> f64 {
        let (u, v) = (self.next().max(1e-300), self.next());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
    fn dir(&mut self) -> V {
        unit([self.gauss(), self.gauss(), self.gauss()])
    }
    fn pick(&mut self, k: usize) -> usize {
        ((self.next() * k as f64) as usize).min(k - 1)
    }
}

fn frame(n: V) -> (V, V) {
    let t = if n[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let u = unit(cross(n, t));
    (u, cross(n, u))
}

/// A random convex polygon about the origin (counter-clockwise about `n`).
fn polygon(r: &mut Rng, n: V, size: f64, k: usize, aspect: f64) -> Vec<V> {
    let (u, v) = frame(n);
    let ph = r.uniform(0.0, 6.3);
    (0..k)
        .map(|i| {
            let a = ph + std::f64::consts::TAU * (i as f64 + r.uniform(-0.2, 0.2)) / k as f64;
            add(sc(u, size * a.cos()), sc(v, size * aspect * a.sin()))
        })
        .collect()
}

/// A random pair of polygons at a random separation, or `None` where one
/// reaches behind the other's plane.
fn random_pair(r: &mut Rng) -> Option<Pair> {
    let dirn = r.dir();
    let tilt = |t: V, r: &mut Rng| {
        let a = if r.next() < 0.5 {
            r.uniform(0.0, 1.2)
        } else {
            r.uniform(1.0, 6.0)
        };
        unit(add(t, sc(r.dir(), a)))
    };
    let na = tilt(dirn, r);
    let nb = tilt(sc(dirn, -1.0), r);
    let sa = r.uniform(0.2, 1.0);
    let sb = sa * r.uniform(-2.3, 2.3).exp();
    let aspect = |r: &mut Rng| {
        if r.next() < 0.5 {
            1.0
        } else {
            r.uniform(0.05, 1.0)
        }
    };
    let ka = 3 + r.pick(4);
    let asp = aspect(r);
    let a = polygon(r, na, sa, ka, asp);
    let kb = 3 + r.pick(4);
    let asp = aspect(r);
    let b0 = polygon(r, nb, sb, kb, asp);
    let (ca, cb) = (centre(&a), centre(&b0));
    let (ra, rb) = (radius(&a), radius(&b0));
    let sep = match r.pick(4) {
        0 => r.uniform(1.0, 2.0),
        1 => r.uniform(1.0, 4.0),
        2 => r.uniform(0.0, 40f64.ln()).exp(),
        _ => r.uniform(1.0, 1.3),
    };
    let b: Vec<V> = b0
        .iter()
        .map(|&p| add(sub(p, cb), add(ca, sc(dirn, sep * (ra + rb)))))
        .collect();
    front(Pair { a, na, b, nb })
}

/// The pair where each polygon is wholly on or in front of the other's plane.
fn front(p: Pair) -> Option<Pair> {
    let ok = p.b.iter().all(|&v| dot(p.na, sub(v, p.a[0])) >= 0.0)
        && p.a.iter().all(|&v| dot(p.nb, sub(v, p.b[0])) >= 0.0);
    ok.then_some(p)
}

/// Two patches of a split box: a `w × h` rectangle on the floor and one on
/// a wall (perpendicular) or on the ceiling (parallel), at random cells.
fn box_pair(r: &mut Rng) -> Option<Pair> {
    let k = 1 + r.pick(12);
    let dims = match r.pick(3) {
        0 => [1.0, 1.0, 1.0],
        1 => [1.0, 2.0, 3.0],
        _ => [3.0, 1.0, 2.0],
    };
    let (w, h) = (dims[0] / k as f64, dims[1] / k as f64);
    let (i, j) = (r.pick(k) as f64, r.pick(k) as f64);
    let a = vec![
        [i * w, j * h, 0.0],
        [(i + 1.0) * w, j * h, 0.0],
        [(i + 1.0) * w, (j + 1.0) * h, 0.0],
        [i * w, (j + 1.0) * h, 0.0],
    ];
    let (i2, j2) = (r.pick(k) as f64, r.pick(k) as f64);
    let (b, nb) = if r.next() < 0.5 {
        let z = dims[2];
        (
            vec![
                [i2 * w, j2 * h, z],
                [i2 * w, (j2 + 1.0) * h, z],
                [(i2 + 1.0) * w, (j2 + 1.0) * h, z],
                [(i2 + 1.0) * w, j2 * h, z],
            ],
            [0.0, 0.0, -1.0],
        )
    } else {
        // The wall x = 0, facing +x, cells of the floor's h by dims[2] / k.
        let d = dims[2] / k as f64;
        (
            vec![
                [0.0, i2 * h, j2 * d],
                [0.0, (i2 + 1.0) * h, j2 * d],
                [0.0, (i2 + 1.0) * h, (j2 + 1.0) * d],
                [0.0, i2 * h, (j2 + 1.0) * d],
            ],
            [1.0, 0.0, 0.0],
        )
    };
    front(Pair {
        a,
        na: [0.0, 0.0, 1.0],
        b,
        nb,
    })
}

const ORDERS: usize = 6;
/// The orders of the comparison (`MAX_ORDER`).
const COMPARED: usize = 8;

const EDGES: [f64; 14] = [
    0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0,
];

/// `(separation, clearance, relative errors of orders 1..=6)` of `count`
/// pairs from seed `seed`.
fn sample(
    seed: u64,
    count: usize,
    rules: &[Nodes],
    boxes_only: bool,
) -> Vec<(f64, f64, [f64; COMPARED + 1])> {
    let mut r = Rng(seed);
    let mut rows = Vec::new();
    while rows.len() < count {
        let p = if !boxes_only && r.next() < 0.8 {
            random_pair(&mut r)
        } else {
            box_pair(&mut r)
        };
        let Some(p) = p else { continue };
        let (sep, clear) = measures(&p);
        if sep < 1.0 {
            continue;
        }
        let reference = q(&p, &rules[16]);
        let check = q(&p, &rules[15]);
        if reference.is_nan() || reference <= 0.0 || (reference - check).abs() > 1e-12 * reference {
            continue;
        }
        let mut e = [0.0; COMPARED + 1];
        for (n, e) in e.iter_mut().take(COMPARED).enumerate() {
            *e = (q(&p, &rules[n + 1]) - reference) / reference;
        }
        e[COMPARED] = (q(&p, &rules[17]) - reference) / reference;
        rows.push((sep, clear, e));
    }
    rows
}

/// Rounded up to two digits.
fn up(x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let p = 10f64.powf((x.log10() - 1.0).floor());
    (x / p - 1e-9).ceil() * p
}

fn main() {
    let count: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20000);
    // Products of 0 to 16 points per parameter, then Radon's 7 points.
    let mut rules: Vec<Nodes> = (0..=16)
        .map(|n| if n == 0 { vec![] } else { product(n) })
        .collect();
    rules.push(radon());
    {
        let boxes_only = std::env::args().nth(2).as_deref() == Some("boxes");
        let cal = sample(1, count, &rules, boxes_only);
        let fresh = sample(2, count, &rules, boxes_only);
        let envelope: Vec<[f64; ORDERS]> = EDGES
            .iter()
            .map(|&e| {
                let mut m = [0.0_f64; ORDERS];
                for (_, _, errs) in cal.iter().filter(|r| r.1 >= e) {
                    for (m, &x) in m.iter_mut().zip(errs) {
                        *m = m.max(x.abs());
                    }
                }
                m.map(up)
            })
            .collect();
        println!(
            "{count} calibration pairs (seed 1), separation >= 1; clearance from, pairs, largest |Q(n) - F| / F for n = 1..{ORDERS}:"
        );
        for (e, m) in EDGES.iter().zip(&envelope) {
            let k = cal.iter().filter(|r| r.1 >= *e).count();
            let row: Vec<String> = m.iter().map(|x| format!("{x:.1e}")).collect();
            println!("    {e:5.2} {k:6} [{}],", row.join(", "));
        }
        // Fresh pairs against the envelope at their clearance (entries of
        // at least 1e-9, where the f64 reference is clean).
        let mut worst = [[0.0_f64; ORDERS]; EDGES.len()];
        for (_, c, errs) in &fresh {
            let Some(k) = EDGES.iter().rposition(|&e| *c >= e) else {
                continue;
            };
            for ((w, &x), &env) in worst[k].iter_mut().zip(errs).zip(&envelope[k]) {
                if env >= 1e-9 {
                    *w = w.max(x.abs() / env);
                }
            }
        }
        println!(
            "{count} fresh pairs (seed 2): largest error / envelope, by the row of their clearance:"
        );
        for (e, w) in EDGES.iter().zip(&worst) {
            let row: Vec<String> = w.iter().map(|x| format!("{x:.2}")).collect();
            println!("    {e:5.2} [{}]", row.join(", "));
        }
        // Radon's 7 points (index COMPARED): its envelope by clearance,
        // and the fresh pairs' largest ratio to it.
        let radon: Vec<f64> = EDGES
            .iter()
            .map(|&e| {
                up(cal
                    .iter()
                    .filter(|r| r.1 >= e)
                    .fold(0.0_f64, |m, r| m.max(r.2[COMPARED].abs())))
            })
            .collect();
        let mut ratio = vec![0.0_f64; EDGES.len()];
        for (_, c, errs) in &fresh {
            if let Some(k) = EDGES.iter().rposition(|&e| *c >= e)
                && radon[k] >= 1e-9
            {
                ratio[k] = ratio[k].max(errs[COMPARED].abs() / radon[k]);
            }
        }
        println!(
            "Radon's 7 points: envelope by clearance (calibration), largest fresh error / envelope:"
        );
        for ((e, r), w) in EDGES.iter().zip(&radon).zip(&ratio) {
            println!("    {e:5.2} {r:.1e} {w:.2}");
        }
        // The comparison of three orders: where `S |Q(n) − Q(n − 1)|`
        // (`S` 2 from separation 2, else 8) falls short of the error of
        // `Q(n)`, the factor on `|Q(n) − Q(n − 2)|` that covers it, at
        // clearances from 1/4.
        let mut need = [0.0_f64; COMPARED];
        for (sep, clear, e) in cal.iter().chain(&fresh) {
            // The crate compares orders only from clearance 1/4 (nearer,
            // the orders' errors stall and jump: factors up to 2.6 were
            // needed there).
            if *clear < 0.25 {
                continue;
            }
            let safety = if *sep >= 2.0 { 2.0 } else { 8.0 };
            for n in 2..COMPARED {
                let err = e[n].abs();
                let one = safety * (e[n] - e[n - 1]).abs();
                let two = (e[n] - e[n - 2]).abs();
                if err > 1e-10 && err > one {
                    need[n] = need[n].max(err / two);
                }
            }
        }
        let row: Vec<String> = need.iter().skip(2).map(|x| format!("{x:.3}")).collect();
        println!(
            "{} pairs: the factor on |Q(n) - Q(n - 2)| needed where S |Q(n) - Q(n - 1)| is short (clearance >= 1/4), n = 3..{COMPARED}: [{}]",
            cal.len() + fresh.len(),
            row.join(", ")
        );
    }
}

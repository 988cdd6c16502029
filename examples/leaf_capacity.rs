//! What the leaf capacity of `polygon_to_polygon_in` changes: 300 seeded
//! pairs (general position, sharing an edge, close parallel plates, near,
//! far and small) at random tolerances from `1e-2` to `1e-6` and budgets of
//! 200 000, 5 000 and 300 evaluations, at capacities 0 to 48 (the
//! default). Prints, per capacity, the evaluations spent, how many
//! converged and the sum of the error estimates, and a digest of every
//! result's bits (value, error, evaluations, converged): equal digests
//! mean bit-identical results, so copying this file into another checkout
//! compares two versions of the crate.
//!
//! `cargo run --release --example leaf_capacity`

use formfactor::{Estimate, LocatedError, Tolerance, Vec3, polygon_to_polygon_in};

/// xorshift64, uniform in `[0, 1)`.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        ((self.0 >> 40) as f32) / ((1_u64 << 24) as f32)
    }

    fn point(&mut self, size: f32) -> Vec3 {
        Vec3::new(
            (self.next() - 0.5) * size,
            (self.next() - 0.5) * size,
            (self.next() - 0.5) * size,
        )
    }

    /// A rectangle of side about `size` at `corner`, in a random plane.
    fn rectangle(&mut self, corner: Vec3, size: f32) -> [Vec3; 4] {
        let a = self.point(1.0);
        let b = self.point(1.0);
        let e1 = a * size;
        let e2 = (b - a * (a.dot(b) / a.dot(a))) * size;
        [corner, corner + e1, corner + e1 + e2, corner + e2]
    }
}

const CAPACITIES: [usize; 6] = [0, 3, 8, 16, 24, 48];

fn run(r: &[Vec3], s: &[Vec3], t: &Tolerance) -> [Result<Estimate, LocatedError>; 6] {
    [
        polygon_to_polygon_in::<0>(r, s, t),
        polygon_to_polygon_in::<3>(r, s, t),
        polygon_to_polygon_in::<8>(r, s, t),
        polygon_to_polygon_in::<16>(r, s, t),
        polygon_to_polygon_in::<24>(r, s, t),
        polygon_to_polygon_in::<48>(r, s, t),
    ]
}

fn main() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut digest: u64 = 0xcbf2_9ce4_8422_2325;
    let mut evaluations = [0_u64; 6];
    let mut converged = [0_u32; 6];
    let mut estimates = [0.0_f64; 6];
    for i in 0..300 {
        let (receiver, source) = match i % 5 {
            0 => {
                let (c, d) = (rng.point(2.0), rng.point(2.0));
                (rng.rectangle(c, 1.0), rng.rectangle(d, 1.0))
            }
            1 => {
                let a = rng.rectangle(Vec3::ZERO, 1.0);
                let w = rng.point(1.0);
                (a, [a[1], a[0], a[0] + w, a[1] + w])
            }
            2 => {
                let g = 10_f32.powf(-1.0 - 3.0 * rng.next());
                let o = rng.next() * 0.5;
                let floor = [
                    Vec3::new(0.0, 0.0, 0.0),
                    Vec3::new(1.0, 0.0, 0.0),
                    Vec3::new(1.0, 1.0, 0.0),
                    Vec3::new(0.0, 1.0, 0.0),
                ];
                let ceiling = [
                    Vec3::new(o, 0.0, g),
                    Vec3::new(o, 1.0, g),
                    Vec3::new(1.0 + o, 1.0, g),
                    Vec3::new(1.0 + o, 0.0, g),
                ];
                (floor, ceiling)
            }
            3 => {
                let a = rng.rectangle(Vec3::ZERO, 1.0);
                let d = rng.point(0.5);
                (a, rng.rectangle(d, 1.0))
            }
            _ => {
                let a = rng.rectangle(Vec3::ZERO, 1.0);
                let d = rng.point(40.0);
                (a, rng.rectangle(d, 0.3))
            }
        };
        let budget = [200_000, 5_000, 300][i % 3];
        let t = Tolerance::new(10_f32.powf(-2.0 - 4.0 * rng.next()), budget);
        for (k, e) in run(&receiver, &source, &t).iter().enumerate() {
            let bits = match e {
                Ok(e) => {
                    evaluations[k] += u64::from(e.evaluations);
                    converged[k] += u32::from(e.converged);
                    estimates[k] += f64::from(e.error);
                    [
                        e.value.to_bits(),
                        e.error.to_bits(),
                        e.evaluations,
                        u32::from(e.converged),
                    ]
                }
                Err(_) => [u32::MAX; 4],
            };
            for b in bits.iter().flat_map(|b| b.to_le_bytes()) {
                digest = (digest ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    println!("capacity  evaluations  converged (of 300)  sum of error estimates");
    for (k, n) in CAPACITIES.iter().enumerate() {
        println!(
            "{n:8}  {:11}  {:17}  {:.4}",
            evaluations[k], converged[k], estimates[k]
        );
    }
    println!("digest of every result: {digest:016x}");
}

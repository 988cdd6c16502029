use formfactor::{Tolerance, Vec3, view_factor_rows};
fn main() {
    let k = 8;
    let h = 1.0 / k as f32;
    let mut p: Vec<[Vec3; 4]> = Vec::new();
    for i in 0..k {
        for j in 0..k {
            let (x, y) = (i as f32 * h, j as f32 * h);
            p.push([
                Vec3::new(x, y, 0.0),
                Vec3::new(x + h, y, 0.0),
                Vec3::new(x + h, y + h, 0.0),
                Vec3::new(x, y + h, 0.0),
            ]);
            p.push([
                Vec3::new(x, y, 1.0),
                Vec3::new(x, y + h, 1.0),
                Vec3::new(x + h, y + h, 1.0),
                Vec3::new(x + h, y, 1.0),
            ]);
        }
    }
    let n = p.len();
    let mut m = vec![0.0f32; n * n];
    for rel in [0.9f32, 1e-2] {
        let mut best = f64::INFINITY;
        for _ in 0..20 {
            let t = std::time::Instant::now();
            view_factor_rows(
                &p,
                0..n,
                &mut m,
                &Tolerance {
                    relative: rel,
                    ..Tolerance::DEFAULT
                },
                |_, _| 1.0,
            )
            .unwrap();
            best = best.min(t.elapsed().as_secs_f64());
        }
        println!(
            "rel {rel}: {:.0} ns per separated pair",
            best * 1e9 / 4096.0
        );
    }
}

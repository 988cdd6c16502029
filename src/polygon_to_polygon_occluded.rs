//! The form factor between two polygons with occluders in the way: the
//! exact occluded point factor integrated over the receiver by adaptive
//! triangle quadrature, refined where the shadows' edges cross it.

use crate::distance::triangle_boundary_squared;
use crate::error::{Argument, Error, LocatedError};
use crate::math::Libm;
use crate::occluded::point_to_polygon_occluded;
use crate::occluded::{Occluders, point_to_polygon_occluded_by};
use crate::plane::polygon_normal;
use crate::point_to_polygon::point_to_polygon;
use crate::polygon_to_polygon::{Estimate, Tolerance};
use crate::region::{Poly, clip, convex_parts, is_convex};
use crate::triangle_rule::{NODES, POINTS};
use crate::vec3::Vec3;

/// The most leaves kept (64 bytes each, 32 KiB); beyond it the leaves with the
/// smallest estimates are retired: refined locally (depth first) to their
/// share of the tolerance, then summed.
const LEAVES: usize = 512;

/// The most root triangles (the receiver's ear triangles, cut along the
/// feet of the occluders that stand on it and along the lines where a
/// shadow's edge passes a source vertex or a source edge a shadow's
/// vertex).
const ROOTS: usize = 128;

/// The most occluders standing on the receiver (cutting it).
const FEET: usize = 16;

/// Leaves are not split deeper than this (sides `2⁻¹⁶` of the root's).
const MAX_DEPTH: u8 = 16;

/// Every root is split at least this deep before its estimate is
/// believed: a shadow's kink can make a triangle's rule and its children's
/// agree by chance (measured: a wall's foot next to a kink, estimate 17
/// times below the error without it).
const MIN_DEPTH: u8 = 1;

/// The largest factor a split puts on its children's estimates.
const MAX_TRUST: f32 = 1024.0;

/// The factor on the estimate of a leaf not yet checked by a split: the
/// difference between a triangle's rule and its children's can miss a
/// shadow edge that the nodes straddle alike.
const UNVERIFIED: f32 = 4.0;

/// A triangle whose longest side exceeds this times its distance to the
/// boundary of the source or of an occluder in view is unresolved (see
/// [`Features::unresolved`]).
const UNRESOLVED_RATIO: f32 = 16.0;

/// `2⁻²¹`: a triangle nearer a boundary than this times the largest
/// coordinate of the two touches it (their corners are rounded by a few
/// ulp).
const TOUCHING: f32 = 1.0 / 2_097_152.0;

/// How many times its radius a root's centroid must be from the lines and
/// planes where the point factor's formula is singular for the product
/// rules ([`Features::separated`]).
const SEPARATION: f32 = 1.5;

/// The factor on the difference of two product rules' orders taken as
/// the estimate of the higher ([`smooth`]).
const SMOOTH_TRUST: f32 = 4.0;

/// Gauss–Legendre rules on `[0, 1]`, `(node, weight)`, of 3 to 6 points:
/// the pair rule's table ([`crate::pair_rule`]), one copy in the crate.
const GAUSS: [&[(f32, f32)]; 4] = [
    crate::pair_rule::GAUSS[2],
    crate::pair_rule::GAUSS[3],
    crate::pair_rule::GAUSS[4],
    crate::pair_rule::GAUSS[5],
];

/// The collapsed product rule `∫_T f ≈ 2|T| Σᵢ Σⱼ wᵢ wⱼ uᵢ f(a + uᵢ (b − a)
/// + uᵢ vⱼ (c − b))` (Duffy's square, Gauss–Legendre both ways).
fn product(
    t: &[Vec3; 3],
    gauss: &[(f32, f32)],
    f: &mut impl FnMut(Vec3) -> Result<f32, Error>,
    evaluations: &mut u32,
) -> Result<f32, Error> {
    let [a, b, c] = *t;
    let (e1, e2) = (b - a, c - b);
    let mut s = 0.0_f32;
    for &(u, wu) in gauss {
        let mut inner = 0.0_f32;
        for &(v, wv) in gauss {
            inner += wv * f(a + e1 * u + e2 * (u * v))?;
        }
        s += wu * u * inner;
    }
    *evaluations = evaluations.saturating_add(gauss.len().saturating_mul(gauss.len()) as u32);
    Ok(2.0 * tri_area(t) * s)
}

/// The integral over one root by product rules of rising order (3 to 6
/// points a side), successive orders compared: accepted when
/// `4 |Q_{n+1} − Q_n| ≤ relative · Q_{n+1}`, the higher order's value
/// returned with that estimate. Only for a root that is
/// [`separated`](Features::separated): the point factor is then analytic
/// on a neighbourhood of it (the roots are cut along every event), the
/// rules converge geometrically, and the difference of two orders bounds
/// the lower's error, which bounds the higher's. `None` (the root goes to
/// the adaptive loop, the evaluations counted) when the orders do not
/// agree or the budget would end.
fn smooth(
    t: &[Vec3; 3],
    f: &mut impl FnMut(Vec3) -> Result<f32, Error>,
    tolerance: &Tolerance,
    evaluations: &mut u32,
) -> Result<Option<(f32, f32)>, Error> {
    let Some((first, rest)) = GAUSS.split_first() else {
        return Ok(None);
    };
    let mut low = product(t, first, f, evaluations)?;
    for gauss in rest {
        let cost = (gauss.len() * gauss.len()) as u32;
        if evaluations.saturating_add(cost) > tolerance.max_evaluations {
            return Ok(None);
        }
        let high = product(t, gauss, f, evaluations)?;
        let error = SMOOTH_TRUST * (high - low).abs();
        if error <= tolerance.relative * high {
            return Ok(Some((high, error)));
        }
        low = high;
    }
    Ok(None)
}

/// The rounding allowance relative to the value (as in
/// [`polygon_to_polygon_with`](crate::polygon_to_polygon_with)'s estimate,
/// `2⁻¹⁹`, plus the point factor's own, measured within `2⁻²⁰` by
/// `tests/point_to_polygon_occluded.rs`).
const ROUNDING: f32 = 1.0 / 262_144.0;

/// A triangle of the receiver and what its quadrature knows.
#[derive(Clone, Copy)]
struct Leaf {
    t: [Vec3; 3],
    /// The rule on each of the four children.
    children: [f32; 4],
    /// The sum of `children`: the leaf's value.
    value: f32,
    /// Its error estimate.
    error: f32,
    /// The floor under `error` of an unresolved triangle
    /// ([`Features::unresolved`]), else 0.
    floor: f32,
    depth: u8,
}

/// What the point factor's features are near: the boundaries of the
/// source and of the occluders in view, as polygons in the receiver's
/// frame of reference (`nr` its unit normal).
pub(crate) trait Features {
    /// Whether the triangle `t` is unresolved: its longest side `h`
    /// exceeds 16 times its distance `d` to a feature's boundary, or it
    /// touches a boundary at a point.
    ///
    /// The point factor is analytic away from the source's edges and the
    /// shadows' edges and varies on the scale `d` near them (a gap `g`
    /// far below the triangle puts a step of width `g` under an edge),
    /// which the nodes of a larger triangle can miss altogether. About a
    /// point where the triangle touches a boundary (a source corner on the
    /// receiver, a lateral source edge leaving a shared corner, an
    /// occluder's corner resting on the receiver, an edge piercing the
    /// receiver's plane) the point factor is homogeneous of degree 0: it
    /// takes its whole range of values over every triangle at the point,
    /// however small, and a rule and its children can agree by chance.
    /// A contact along a line (a shared edge, an occluder's foot cut along
    /// by the roots) is self-similar along the line, which the comparison
    /// follows as the triangles shrink; its ends are points.
    fn unresolved(&mut self, t: &[Vec3; 3]) -> Result<bool, Error>;

    /// Whether the point factor is analytic on a neighbourhood of the
    /// root triangle `t` that the product rules' convergence can count on
    /// (see [`smooth`]).
    fn separated(&mut self, t: &[Vec3; 3]) -> Result<bool, Error>;
}

/// A triangle's longest side, squared.
fn longest_squared(t: &[Vec3; 3]) -> f32 {
    let [a, b, c] = *t;
    (b - a)
        .length_squared()
        .max((c - b).length_squared())
        .max((a - c).length_squared())
}

/// Whether the triangle `t` (unit normal `nt`) is unresolved against the
/// boundary of polygon `p` ([`Features::unresolved`]).
fn unresolved_against(t: &[Vec3; 3], nt: Vec3, p: &[Vec3]) -> bool {
    let h2 = longest_squared(t);
    // The contact is judged within the rounding of both: a long edge's
    // distances are rounded on its own scale.
    let touch = t.iter().chain(p).fold(0.0_f32, |m, v| m.max(v.max_abs())) * TOUCHING;
    if !(h2.is_finite() && touch.is_finite()) {
        return false;
    }
    let touch2 = touch * touch;
    let (all, rest, _) = triangle_boundary_squared(t, nt, p, touch);
    if all > touch2 {
        return h2 > UNRESOLVED_RATIO * UNRESOLVED_RATIO * all;
    }
    if h2 > UNRESOLVED_RATIO * UNRESOLVED_RATIO * rest {
        return true;
    }
    // Touching: at a point when a vertex of `p` lies on the triangle, or
    // an edge crosses its plane on it.
    let [t0, _, _] = *t;
    let on = |x: Vec3| triangle_boundary_squared(t, nt, &[x], touch).0 <= touch2;
    let pn = p.iter().skip(1).chain(p.iter().take(1));
    p.iter().zip(pn).any(|(&c, &d)| {
        let (hc, hd) = (nt.dot(c - t0), nt.dot(d - t0));
        let crosses = (hc > touch && hd < -touch) || (hc < -touch && hd > touch);
        on(c) || (crosses && on(c + (d - c) * (hc / (hc - hd))))
    })
}

/// The rule `|T| Σ wₖ f(xₖ)` on a triangle.
fn rule(
    t: &[Vec3; 3],
    f: &mut impl FnMut(Vec3) -> Result<f32, Error>,
    evaluations: &mut u32,
) -> Result<f32, Error> {
    let [a, b, c] = *t;
    let (e1, e2) = (b - a, c - a);
    let area = 0.5 * crate::scale::length::<Libm>(e1.cross(e2));
    let mut s = 0.0_f32;
    for &(beta, gamma, w) in NODES.iter() {
        s += w * f(a + e1 * beta + e2 * gamma)?;
    }
    *evaluations = evaluations.saturating_add(POINTS);
    Ok(area * s)
}

/// The four midpoint children of a triangle.
fn split(t: &[Vec3; 3]) -> [[Vec3; 3]; 4] {
    let [a, b, c] = *t;
    let (ab, bc, ca) = ((a + b) * 0.5, (b + c) * 0.5, (c + a) * 0.5);
    [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]
}

/// A leaf for triangle `t` whose own rule gave `q`.
///
/// An unresolved triangle ([`Features::unresolved`]) of area `a` and mean
/// point factor `m = value / a` carries at least `a · max(m, 1 − m)`: the
/// point factor lies in `[0, 1]`, so the triangle's true integral lies in
/// `[0, a]`.
fn leaf<U: Features + ?Sized>(
    t: [Vec3; 3],
    q: f32,
    trust: f32,
    depth: u8,
    f: &mut impl FnMut(Vec3) -> Result<f32, Error>,
    features: &mut U,
    evaluations: &mut u32,
) -> Result<Leaf, Error> {
    let mut children = [0.0_f32; 4];
    for (slot, c) in children.iter_mut().zip(split(&t).iter()) {
        *slot = rule(c, f, evaluations)?;
    }
    let value = children.iter().sum::<f32>();
    let floor = if features.unresolved(&t)? {
        let a = tri_area(&t);
        let m = if a > 0.0 {
            (value / a).clamp(0.0, 1.0)
        } else {
            0.0
        };
        a * m.max(1.0 - m)
    } else {
        0.0
    };
    Ok(Leaf {
        t,
        children,
        value,
        error: (trust * (q - value).abs()).max(floor),
        floor,
        depth,
    })
}

/// Refines a retired leaf depth first until its estimate meets `target`
/// (split among its children), the depth limit or the budget: its value
/// and estimate.
fn refine_local<U: Features + ?Sized>(
    l: Leaf,
    target: f32,
    budget: u32,
    f: &mut impl FnMut(Vec3) -> Result<f32, Error>,
    features: &mut U,
    evaluations: &mut u32,
) -> Result<(f32, f32), Error> {
    if (l.error <= target && l.depth >= MIN_DEPTH)
        || l.depth >= MAX_DEPTH
        || evaluations.saturating_add(16 * POINTS) > budget
    {
        return Ok((l.value, l.error));
    }
    let children = split(&l.t);
    let mut kids: [Option<Leaf>; 4] = [None; 4];
    let mut moved = 0.0_f32;
    for ((slot, c), &q) in kids.iter_mut().zip(children.iter()).zip(l.children.iter()) {
        let k = leaf(*c, q, 1.0, l.depth + 1, f, features, evaluations)?;
        moved += k.value;
        *slot = Some(k);
    }
    let (trust, extra) = verified(&l, moved);
    let (mut value, mut error) = (0.0_f32, 0.0_f32);
    for k in kids.into_iter().flatten() {
        let k = Leaf {
            error: (k.error * trust + extra).max(k.floor),
            ..k
        };
        let (v, e) = refine_local(k, 0.25 * target, budget, f, features, evaluations)?;
        value += v;
        error += e;
    }
    Ok((value, error))
}

/// The factor on a split's children's estimates and the share of the
/// move added to each: how far the children moved the value against what
/// the parent's estimate predicted.
fn verified(parent: &Leaf, moved: f32) -> (f32, f32) {
    let actual = (moved - parent.value).abs();
    let trust = if parent.error > 0.0 {
        (actual / parent.error * UNVERIFIED).clamp(1.0, MAX_TRUST)
    } else if actual > 0.0 {
        MAX_TRUST
    } else {
        1.0
    };
    (trust, 0.25 * actual)
}

/// Cuts the triangles of `roots` along the plane through `v` and the
/// edge `a → b` where it crosses them, if the result fits (else leaves
/// them as they are: the cut only helps the quadrature). Whether the
/// roots are now cut along it (or it crosses none of them).
fn cut_event(roots: &mut heapless::Vec<[Vec3; 3], ROOTS>, v: Vec3, a: Vec3, b: Vec3) -> bool {
    // `v` on the line `a b` (or `a = b`): no plane, and no event: the
    // line's projection from any point passes through `v` (on the
    // source's plane) and the segment's stays on one side of it.
    let Some(k) = crate::scale::unit::<Libm>((a - v).cross(b - v)) else {
        return true;
    };
    let h = |x: Vec3| k.dot(x - v);
    let straddling = roots
        .iter()
        .filter(|t| {
            let hs = t.map(h);
            hs.iter().any(|&g| g > 0.0) && hs.iter().any(|&g| g < 0.0)
        })
        .count();
    // Each straddling triangle becomes at most three.
    straddling == 0 || (roots.len() + 2 * straddling <= ROOTS && cut_roots(roots, k, v).is_ok())
}

/// Cuts the triangles of `roots` by the plane `k · (x − o) = 0`.
fn cut_roots(roots: &mut heapless::Vec<[Vec3; 3], ROOTS>, k: Vec3, o: Vec3) -> Result<(), Error> {
    let h = |x: Vec3| k.dot(x - o);
    let count = roots.len();
    for i in (0..count).rev() {
        let Some(&t) = roots.get(i) else { break };
        let hs = t.map(h);
        if !(hs.iter().any(|&g| g > 0.0) && hs.iter().any(|&g| g < 0.0)) {
            continue;
        }
        roots.swap_remove(i);
        let p: Poly<4> = Poly::from_slice(&t)?;
        for side in [1.0_f32, -1.0] {
            let part = clip(&p, k * side, -side * k.dot(o))?;
            if let Some((&first, rest)) = part.as_slice().split_first() {
                for w in rest.windows(2) {
                    if let [b, c] = *w {
                        roots
                            .push([first, b, c])
                            .map_err(|_| Error::ShadowCapacity)?;
                    }
                }
            }
        }
    }
    Ok(())
}

/// The adaptive quadrature of a point factor `f` over a receiver
/// (validated, unit normal `nr`), cut first along the planes `cuts`
/// (unit normal, point) where `f` jumps: `(1/A) ∫ f dA` with its estimate.
pub(crate) fn integrate<U: Features + ?Sized>(
    receiver: &[Vec3],
    nr: Vec3,
    cuts: &[(Vec3, Vec3)],
    tolerance: &Tolerance,
    mut events: impl FnMut(&mut heapless::Vec<[Vec3; 3], ROOTS>) -> Result<bool, Error>,
    features: &mut U,
    mut f: impl FnMut(Vec3) -> Result<f32, Error>,
) -> Result<Estimate, Error> {
    let mut roots: heapless::Vec<[Vec3; 3], ROOTS> = heapless::Vec::new();
    convex_parts(receiver, nr, 3, |t| match *t {
        [a, b, c] => roots.push([a, b, c]).map_err(|_| Error::ShadowCapacity),
        _ => Ok(()),
    })?;
    for &(k, o) in cuts {
        cut_roots(&mut roots, k, o)?;
    }
    let complete = events(&mut roots)?;
    let mut evaluations = 0_u32;
    let mut leaves: heapless::Vec<Leaf, LEAVES> = heapless::Vec::new();
    let mut area = 0.0_f32;
    let (mut retired_value, mut retired_error) = (0.0_f32, 0.0_f32);
    for t in &roots {
        area += tri_area(t);
        // A root where the point factor is analytic by product rules,
        // retired with its estimate; the others to the adaptive loop.
        if complete
            && features.separated(t)?
            && let Some((v, e)) = smooth(t, &mut f, tolerance, &mut evaluations)?
        {
            retired_value += v;
            retired_error += e;
            continue;
        }
        let q = rule(t, &mut f, &mut evaluations)?;
        let l = leaf(*t, q, UNVERIFIED, 0, &mut f, features, &mut evaluations)?;
        leaves.push(l).map_err(|_| Error::ShadowCapacity)?;
    }
    if !(area > 0.0) {
        return Err(Error::ZeroArea);
    }
    let budget = tolerance.max_evaluations;
    let converged = loop {
        let total: f32 = retired_value + leaves.iter().map(|l| l.value).sum::<f32>();
        let error: f32 = retired_error + leaves.iter().map(|l| l.error).sum::<f32>();
        let shallow = leaves.iter().any(|l| l.depth < MIN_DEPTH);
        if error <= tolerance.relative * total && !shallow {
            break true;
        }
        // What was retired can no longer be refined.
        if retired_error > tolerance.relative * total
            || evaluations.saturating_add(16 * POINTS) > budget
        {
            break false;
        }
        // The leaf with the largest estimate that can still be split.
        let Some((k, _)) = leaves
            .iter()
            .enumerate()
            .filter(|(_, l)| l.depth < MAX_DEPTH)
            .max_by(|(_, a), (_, b)| {
                (a.depth < MIN_DEPTH, a.error)
                    .partial_cmp(&(b.depth < MIN_DEPTH, b.error))
                    .unwrap_or(core::cmp::Ordering::Equal)
            })
        else {
            break false;
        };
        let parent = leaves.swap_remove(k);
        let children = split(&parent.t);
        let mut new: [Option<Leaf>; 4] = [None; 4];
        let mut moved = 0.0_f32;
        for ((slot, c), &q) in new
            .iter_mut()
            .zip(children.iter())
            .zip(parent.children.iter())
        {
            let l = leaf(
                *c,
                q,
                1.0,
                parent.depth + 1,
                &mut f,
                features,
                &mut evaluations,
            )?;
            moved += l.value;
            *slot = Some(l);
        }
        let (trust, extra) = verified(&parent, moved);
        for l in new.into_iter().flatten() {
            let l = Leaf {
                error: (l.error * trust + extra).max(l.floor),
                ..l
            };
            if leaves.is_full()
                && let Some((j, _)) = leaves
                    .iter()
                    .enumerate()
                    .min_by(|(_, a), (_, b)| a.error.total_cmp(&b.error))
            {
                // Retire the leaf with the smallest estimate, refined to
                // its share of the tolerance.
                let r = leaves.swap_remove(j);
                let target = 0.25 * tolerance.relative * total * tri_area(&r.t) / area;
                let (v, e) = refine_local(r, target, budget, &mut f, features, &mut evaluations)?;
                retired_value += v;
                retired_error += e;
            }
            leaves.push(l).map_err(|_| Error::ShadowCapacity)?;
        }
    };
    let total: f32 = retired_value + leaves.iter().map(|l| l.value).sum::<f32>();
    let error: f32 = retired_error + leaves.iter().map(|l| l.error).sum::<f32>();
    let value = crate::point_to_polygon::unit_interval(total / area);
    Ok(Estimate {
        value,
        error: error / area + ROUNDING * value,
        evaluations,
        converged,
    })
}

/// Whether one convex occluder hides the whole source from the whole
/// receiver: then `F = 0` exactly. For a convex occluder `O` the points
/// that see the source wholly covered by `O` form a convex set (for two
/// such points `p₁`, `p₂` and a source point `s`, the segment between
/// the points where `p₁ → s` and `p₂ → s` meet `O` lies in `O` and
/// separates any point of `p₁ p₂` from `s` in the triangle `p₁ p₂ s`),
/// so the receiver, in its vertices' convex hull, lies in it when every
/// vertex does: each vertex sees part of the source unoccluded
/// (`point_to_polygon > 0`) and nothing of it past `O` alone
/// (`point_to_polygon_occluded = 0`, exact for a covered source). The
/// number of point factors taken when it holds, `None` when not.
fn umbra<O: Occluders + ?Sized>(
    receiver: &[Vec3],
    nr: Vec3,
    source: &[Vec3],
    occluders: &O,
) -> Result<Option<u32>, LocatedError> {
    let (lo, hi) = bounds(receiver, source);
    let mut found = None;
    let mut evaluations = 0_u32;
    let mut located = None;
    let visited = occluders.visit_near(lo, hi, |o| {
        let Ok(normal) = polygon_normal::<Libm>(o) else {
            return Ok(false);
        };
        if !is_convex(o, normal) {
            return Ok(false);
        }
        for &x in receiver {
            evaluations = evaluations.saturating_add(2);
            let open = point_to_polygon(x, nr, source)
                .map_err(|e| LocatedError::whole(e, Argument::Source));
            let hidden = || {
                point_to_polygon_occluded(x, nr, source, &[o]).map_err(|e| match e.argument {
                    Argument::Occluders => {
                        LocatedError::maybe_at(e.error, Argument::Occluders, occluders.index_of(o))
                    }
                    _ => LocatedError::whole(e.error, Argument::Source),
                })
            };
            let covered = match open {
                Ok(f) if f > 0.0 => hidden().map(|h| h == 0.0),
                Ok(_) => Ok(false),
                Err(e) => Err(e),
            };
            match covered {
                Ok(true) => {}
                Ok(false) => return Ok(false),
                Err(e) => {
                    located = Some(e);
                    return Err(e.error);
                }
            }
        }
        found = Some(evaluations);
        Ok(true)
    });
    visited.map_err(|e| located.unwrap_or(LocatedError::whole(e, Argument::Occluders)))?;
    Ok(found)
}

/// The box around two polygons.
fn bounds(a: &[Vec3], b: &[Vec3]) -> (Vec3, Vec3) {
    let first = a.first().or(b.first()).copied().unwrap_or(Vec3::ZERO);
    a.iter().chain(b).fold((first, first), |(lo, hi), &v| {
        (
            Vec3::new(lo.x.min(v.x), lo.y.min(v.y), lo.z.min(v.z)),
            Vec3::new(hi.x.max(v.x), hi.y.max(v.y), hi.z.max(v.z)),
        )
    })
}

/// A triangle's area.
fn tri_area(t: &[Vec3; 3]) -> f32 {
    let [a, b, c] = *t;
    0.5 * crate::scale::length::<Libm>((b - a).cross(c - a))
}

/// The planes of the occluders that stand on the receiver (touch or
/// cross its plane over its box), where the point factor jumps.
fn feet<O: Occluders + ?Sized>(
    receiver: &[Vec3],
    nr: Vec3,
    occluders: &O,
) -> Result<heapless::Vec<(Vec3, Vec3), FEET>, LocatedError> {
    let mut out: heapless::Vec<(Vec3, Vec3), FEET> = heapless::Vec::new();
    let Some(&r0) = receiver.first() else {
        return Ok(out);
    };
    let (mut lo, mut hi) = (r0, r0);
    let mut scale = 0.0_f32;
    for &v in receiver {
        lo = Vec3::new(lo.x.min(v.x), lo.y.min(v.y), lo.z.min(v.z));
        hi = Vec3::new(hi.x.max(v.x), hi.y.max(v.y), hi.z.max(v.z));
        scale = scale.max((v - r0).max_abs());
    }
    let tol = scale * (1.0 / 1_048_576.0);
    let mut culprit = None;
    let visited = occluders.visit_near(lo, hi, |o| {
        let (mut below, mut above) = (f32::INFINITY, f32::NEG_INFINITY);
        for &v in o {
            let h = nr.dot(v - r0);
            below = below.min(h);
            above = above.max(h);
        }
        if below <= tol && above >= -tol && above - below > tol {
            let foot = polygon_normal::<Libm>(o).and_then(|k| match o.first() {
                Some(&o0) if k.cross(nr).max_abs() > 1.0 / 1024.0 => {
                    out.push((k, o0)).map_err(|_| Error::ShadowCapacity)
                }
                _ => Ok(()),
            });
            if let Err(e) = foot {
                culprit = Some(occluders.index_of(o));
                return Err(e);
            }
        }
        Ok(false)
    });
    visited.map_err(|e| LocatedError::maybe_at(e, Argument::Occluders, culprit.flatten()))?;
    Ok(out)
}

/// The form factor from one polygon to another with occluders in the
/// way, at [`Tolerance::DEFAULT`]:
/// [`polygon_to_polygon_occluded_with`], its value only.
///
/// ```text
/// F(r → s) = (1 / A_r) ∫_{A_r} point_to_polygon_occluded(x, n_r, s, occluders) dA(x)
/// ```
///
/// # Errors
///
/// Those of [`polygon_to_polygon_occluded_with`].
///
/// # Example
///
/// ```
/// use formfactor::{polygon_to_polygon, polygon_to_polygon_occluded, Vec3};
/// let v = Vec3::new;
/// let floor = [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(1.0, 1.0, 0.0), v(0.0, 1.0, 0.0)];
/// let ceiling = [v(0.0, 0.0, 1.0), v(0.0, 1.0, 1.0), v(1.0, 1.0, 1.0), v(1.0, 0.0, 1.0)];
/// let table = [v(0.3, 0.3, 0.5), v(0.7, 0.3, 0.5), v(0.7, 0.7, 0.5), v(0.3, 0.7, 0.5)];
/// let open = polygon_to_polygon(&floor, &ceiling)?;
/// let f = polygon_to_polygon_occluded(&floor, &ceiling, &[&table[..]])?;
/// assert!(f < open);
/// # Ok::<(), formfactor::Error>(())
/// ```
pub fn polygon_to_polygon_occluded<P: AsRef<[Vec3]>>(
    receiver: &[Vec3],
    source: &[Vec3],
    occluders: &[P],
) -> Result<f32, LocatedError> {
    polygon_to_polygon_occluded_with(receiver, source, occluders, &Tolerance::DEFAULT)
        .map(|e| e.value)
}

/// The form factor from one polygon to another with occluders in the
/// way, with its error estimate.
///
/// ```text
/// F(r → s) = (1 / A_r) ∫_{A_r} point_to_polygon_occluded(x, n_r, s, occluders) dA(x)
/// ```
///
/// The receiver is cut into ear triangles (any simple polygon, at most 32
/// vertices), each integrated by the 7-point degree-5 rule and compared
/// with the rule on its four midpoint children; the leaf with the largest
/// estimate is split until the estimates' sum meets `tolerance`
/// (`relative · F`) or the budget ends. The shadows' edges are kinks of
/// the point factor and an occluder's foot on the receiver a jump, where
/// the rule's asymptotics do not hold: each root's estimate is taken 4
/// times, and a split that moves the value further than its parent's
/// estimate predicted scales its children's estimates up by the excess
/// (times 4, at most 1024) and adds a quarter of the move to each. A
/// triangle whose longest side exceeds 16 times its distance to the
/// boundary of the source or of an occluder in view, or that touches one
/// of them at a point (a source corner on the receiver's edge, a lateral
/// source edge leaving a shared corner, an occluder's corner on the
/// receiver), is unresolved: its estimate is at least `a · max(m, 1 − m)`
/// (`a` its area, `m` its mean point factor), as the point factor there
/// can take its whole range between the nodes. Leaves are kept in a fixed
/// array of 512 (smallest estimates retired beyond it) and split at most
/// 16 levels deep. The estimate adds `2⁻¹⁸ F` for rounding.
///
/// Where the point factor is analytic on a root (one occluder in view,
/// wholly between the two planes; the receiver and the source unclipped
/// by each other's plane and each on one side of the occluder's; no
/// occluder standing on the receiver; every event cut; the root's centre
/// at least 1.5 of its radii from the lines through the source's and the
/// occluder's edges and from the planes parallel to the source through
/// the occluder's vertices whose shadows fall on the source), the root
/// takes collapsed Gauss–Legendre product rules of 3 to 6 points a side
/// instead, accepted when `4 |Q_{n+1} − Q_n| ≤ relative · Q_{n+1}` (that
/// bound its estimate); a root whose orders do not agree goes to the
/// adaptive loop. The cube of `examples/occluded_cube.rs` (4 × 4 patches
/// a face, a floating plate) needs 368 507 point factors with them,
/// 1 004 878 without (`cargo run --release --example occluded_cube`).
///
/// Cost: [`Estimate::evaluations`] occluded point factors (each as
/// [`point_to_polygon_occluded`](crate::point_to_polygon_occluded)
/// costs), at most `max_evaluations` past the first pass over the roots
/// (at most 128: the receiver's ear triangles cut along the events), plus
/// the events' cuts, `O(n_s · n_o)` planes per occluder in view.
///
/// A receiver whose vertices all see part of the source unoccluded and
/// none of it past one convex occluder alone lies in that occluder's
/// umbra (a convex set): the result is then `0.0` exactly, error 0, from
/// two point factors a vertex.
///
/// # Conventions
///
/// Those of [`polygon_to_polygon`](crate::polygon_to_polygon) for the two
/// polygons, and of [`point_to_polygon_occluded`](crate::point_to_polygon_occluded)
/// for the occluders (opaque, two-sided). The result is `0.0` exactly when
/// the pair is culled ([`pair_is_culled`](crate::pair_is_culled)).
///
/// # Errors
///
/// A [`LocatedError`] naming the argument. For the receiver
/// ([`Argument::Receiver`]), then the source ([`Argument::Source`]):
/// [`Error::TooFewVertices`], [`Error::NonFinite`], [`Error::ZeroArea`],
/// [`Error::NonPlanar`]; [`Error::InvalidTolerance`]
/// ([`Argument::Tolerance`]); then, for the occluders, the errors of
/// [`point_to_polygon_occluded`](crate::point_to_polygon_occluded) at a
/// receiver point, with the place it gives (the occluder `occluders[k]`,
/// [`Argument::Occluders`] with the index from
/// [`Occluders::index_of`], or the source); an occluder standing on the
/// receiver that fails the checks of a polygon (those of
/// [`point_to_polygon`](crate::point_to_polygon) for a source), or the
/// 17th such (more than 16: [`Error::ShadowCapacity`]), names that
/// occluder. The receiver's own triangulation names the receiver:
/// [`Error::SelfIntersecting`] for a non-convex receiver without an ear,
/// [`Error::ShadowCapacity`] for a receiver of more than 32 vertices or
/// more root triangles than 128 (after the cuts along the occluders'
/// feet and shadow lines).
///
/// # Accuracy
///
/// `cargo test --release --test polygon_to_polygon_occluded -- --nocapture`
/// prints the figures (against an `f64` reference with the shadows'
/// breakpoints resolved exactly); see `docs/obstruction.md`.
pub fn polygon_to_polygon_occluded_with<O: Occluders + ?Sized>(
    receiver: &[Vec3],
    source: &[Vec3],
    occluders: &O,
    tolerance: &Tolerance,
) -> Result<Estimate, LocatedError> {
    let nr =
        polygon_normal::<Libm>(receiver).map_err(|e| LocatedError::whole(e, Argument::Receiver))?;
    let ns =
        polygon_normal::<Libm>(source).map_err(|e| LocatedError::whole(e, Argument::Source))?;
    if !(tolerance.relative > 0.0
        && tolerance.relative.is_finite()
        && tolerance.max_evaluations > 0)
    {
        return Err(LocatedError::whole(
            Error::InvalidTolerance,
            Argument::Tolerance,
        ));
    }
    if crate::cull::pair_is_culled(receiver, source)? {
        return Ok(Estimate {
            value: 0.0,
            error: 0.0,
            evaluations: 0,
            converged: true,
        });
    }
    if let Some(evaluations) = umbra(receiver, nr, source, occluders)? {
        return Ok(Estimate {
            value: 0.0,
            error: 0.0,
            evaluations,
            converged: true,
        });
    }
    let cuts = feet(receiver, nr, occluders)?;
    // The lines on the receiver where a shadow's edge passes a source
    // vertex, or a source edge a shadow's vertex: kinks of the point
    // factor, cut along while the roots have room.
    let events = |roots: &mut heapless::Vec<[Vec3; 3], ROOTS>| {
        let (lo, hi) = bounds(receiver, source);
        let mut complete = true;
        occluders.visit_near(lo, hi, |o| {
            for (i, &v) in source.iter().enumerate() {
                let w = source.get(i + 1).or(source.first()).copied().unwrap_or(v);
                for (j, &a) in o.iter().enumerate() {
                    let b = o.get(j + 1).or(o.first()).copied().unwrap_or(a);
                    complete &= cut_event(roots, v, a, b);
                    complete &= cut_event(roots, a, v, w);
                }
            }
            Ok(false)
        })?;
        Ok(complete)
    };
    let (lo, hi) = bounds(receiver, source);
    let smooth = cuts.is_empty()
        && smooth_pair(receiver, nr, source, ns, occluders, lo, hi)
            .map_err(|e| LocatedError::whole(e, Argument::Occluders))?;
    let mut features = Boundaries {
        nr,
        ns,
        source,
        occluders,
        lo,
        hi,
        smooth,
    };
    // A point factor's error is located among the source and the
    // occluders; the quadrature's own (the receiver's triangles) is the
    // receiver's.
    let mut located = None;
    integrate(receiver, nr, &cuts, tolerance, events, &mut features, |x| {
        point_to_polygon_occluded_by(x, nr, source, occluders).map_err(|e| {
            located = Some(e);
            e.error
        })
    })
    .map_err(|e| located.unwrap_or(LocatedError::whole(e, Argument::Receiver)))
}

/// The features of an occluded pair: the source's boundary and those of
/// the occluders near the pair's box that reach between the receiver's
/// plane and the source's (one wholly behind either plane never blocks).
struct Boundaries<'a, O: ?Sized> {
    nr: Vec3,
    ns: Vec3,
    /// Whether the pair admits the product rules ([`smooth_pair`]).
    smooth: bool,
    source: &'a [Vec3],
    occluders: &'a O,
    lo: Vec3,
    hi: Vec3,
}

impl<O: Occluders + ?Sized> Features for Boundaries<'_, O> {
    fn unresolved(&mut self, t: &[Vec3; 3]) -> Result<bool, Error> {
        if unresolved_against(t, self.nr, self.source) {
            return Ok(true);
        }
        let (nr, ns) = (self.nr, self.ns);
        let (Some(&r0), Some(&s0)) = (t.first(), self.source.first()) else {
            return Ok(false);
        };
        let mut found = false;
        self.occluders.visit_near(self.lo, self.hi, |o| {
            let behind = |n: Vec3, p: Vec3| o.iter().all(|&v| n.dot(v - p) <= 0.0);
            if behind(nr, r0) || behind(ns, s0) {
                return Ok(false);
            }
            found = unresolved_against(t, nr, o);
            Ok(found)
        })?;
        Ok(found)
    }

    /// With the pair smooth ([`smooth_pair`]): the root's centroid `c` is
    /// at least [`SEPARATION`] times its radius `ρ` (the largest distance
    /// from `c` to a corner) from every line through an edge of the source
    /// or of the occluder, and, in the receiver's plane, from every plane
    /// parallel to the source through a vertex of the occluder whose
    /// shadow falls on the source. Those are where the formula of
    /// the visible region (fixed in the root: it is cut along every
    /// event) is singular: an edge seen end-on, a shadow's vertex thrown
    /// to infinity.
    fn separated(&mut self, t: &[Vec3; 3]) -> Result<bool, Error> {
        if !self.smooth {
            return Ok(false);
        }
        let [a, b, c] = *t;
        let centre = (a + b + c) * (1.0 / 3.0);
        let radius = t
            .iter()
            .fold(0.0_f32, |m, &v| m.max((v - centre).length_squared()));
        let reach = SEPARATION * SEPARATION * radius;
        let clear = |p: &[Vec3]| {
            let pn = p.iter().skip(1).chain(p.iter().take(1));
            p.iter().zip(pn).all(|(&u, &w)| {
                let e = w - u;
                let l2 = e.length_squared();
                l2 > 0.0 && (centre - u).cross(e).length_squared() >= reach * l2
            })
        };
        if !clear(self.source) {
            return Ok(false);
        }
        let (ns, source) = (self.ns, self.source);
        let Some(&s0) = source.first() else {
            return Ok(false);
        };
        // The planes parallel to the source meet the receiver's plane
        // along lines, at a distance `|h| / |tangent|` from the centre in
        // it (none when the two planes are parallel).
        let tangent = (ns - self.nr * self.nr.dot(ns)).length_squared();
        let depth = ns.dot(centre - s0);
        let convex = is_convex(source, ns);
        // Whether the shadow of occluder vertex `v` seen from the centre
        // falls on the source (is a vertex of the visible region there,
        // and so throughout the root: the roots are cut along the events
        // where it crosses a source edge). One that falls outside, or
        // behind the centre's parallel plane (cut off by the slab), is
        // no vertex of the region in the root and its plane is no
        // singularity there.
        let on_source = |v: Vec3| {
            let dv = ns.dot(v - s0);
            if !(depth - dv > 0.0) || !convex {
                return !convex;
            }
            let p = centre + (v - centre) * (depth / (depth - dv));
            let sn = source.iter().skip(1).chain(source.iter().take(1));
            source
                .iter()
                .zip(sn)
                .all(|(&u, &w)| ns.dot((w - u).cross(p - u)) >= 0.0)
        };
        let mut ok = true;
        self.occluders.visit_near(self.lo, self.hi, |o| {
            ok = clear(o)
                && o.iter().all(|&v| {
                    let h = ns.dot(centre - v);
                    h * h >= reach * tangent || !on_source(v)
                });
            Ok(!ok)
        })?;
        Ok(ok)
    }
}

/// Whether the pair's point factor is piecewise analytic with its pieces
/// cut out by the events alone: no occluder stands on the receiver
/// (checked by the caller), the receiver lies wholly in front of the
/// source and the source wholly in front of the receiver (no clip by
/// either plane), and exactly one occluder is in view, wholly between the
/// two planes (not cut by the slab; with two, their shadows' crossings
/// would be events too), with the receiver and the source each on one
/// side of its plane (touching it at most).
fn smooth_pair<O: Occluders + ?Sized>(
    receiver: &[Vec3],
    nr: Vec3,
    source: &[Vec3],
    ns: Vec3,
    occluders: &O,
    lo: Vec3,
    hi: Vec3,
) -> Result<bool, Error> {
    let (Some(&r0), Some(&s0)) = (receiver.first(), source.first()) else {
        return Ok(false);
    };
    let scale = (hi - lo).max_abs();
    let margin = scale * (1.0 / 65_536.0);
    let front = |p: &[Vec3], n: Vec3, o: Vec3| p.iter().all(|&v| n.dot(v - o) > margin);
    if !(front(receiver, ns, s0) && front(source, nr, r0)) {
        return Ok(false);
    }
    let mut count = 0_u32;
    let mut between = true;
    occluders.visit_near(lo, hi, |o| {
        let behind = |n: Vec3, p: Vec3| o.iter().all(|&v| n.dot(v - p) <= 0.0);
        if behind(nr, r0) || behind(ns, s0) {
            return Ok(false);
        }
        count += 1;
        between &= front(o, nr, r0) && front(o, ns, s0);
        // The receiver and the source each on one side of the occluder's
        // plane, touching it at most (crossing it, the shadow thins to
        // nothing and comes back: a kink).
        if let (Ok(no), Some(&o0)) = (polygon_normal::<Libm>(o), o.first()) {
            let side = |p: &[Vec3]| {
                p.iter().all(|&v| no.dot(v - o0) >= -margin)
                    || p.iter().all(|&v| no.dot(v - o0) <= margin)
            };
            between &= side(receiver) && side(source);
        } else {
            between = false;
        }
        Ok(count > 1 || !between)
    })?;
    Ok(count == 1 && between)
}

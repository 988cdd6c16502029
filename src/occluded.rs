//! The exact form factor from a differential receiver to a polygon seen
//! past opaque occluders: the source minus the occluders' shadows, by
//! polygon booleans in fixed capacity, and Lambert's contour sum over
//! what remains.

use crate::error::{Argument, Error, LocatedError};
use crate::math::Backend;
use crate::math::Libm;
use crate::plane::polygon_normal;
use crate::point_to_polygon::{point_to_polygon, unit_interval};
use crate::region::{
    PIECE_VERTICES, POLYGON_VERTICES, Poly, Region, clip, convex_parts, is_convex, piece_factor,
};
use crate::scale::{exponent_of, normal_pow2};
use crate::vec3::Vec3;

/// A set of occluders that can be asked for the ones near a box.
///
/// Implemented by slices of polygons (`[P]` with `P: AsRef<[Vec3]>`: every
/// occluder is offered) and by [`OccluderTree`](crate::OccluderTree)
/// (only those whose bounding boxes overlap the box).
pub trait Occluders {
    /// Calls `visit` with every occluder whose bounding box may overlap
    /// the axis-aligned box `[lo, hi]`; offering more is allowed (each is
    /// tested again). `visit` returns `Ok(true)` to stop early.
    ///
    /// # Errors
    ///
    /// The first error of `visit`, which ends the visit.
    fn visit_near<F: FnMut(&[Vec3]) -> Result<bool, Error>>(
        &self,
        lo: Vec3,
        hi: Vec3,
        visit: F,
    ) -> Result<(), Error>;

    /// The index of `occluder` in the set, for the place of an error
    /// ([`LocatedError::index`]): the first occluder whose vertices are
    /// that very slice (the same memory: address and length compared, not
    /// the coordinates). Called only on an error, so a linear search is
    /// fine. `None` (the default) where the set has no indices.
    fn index_of(&self, occluder: &[Vec3]) -> Option<usize> {
        let _ = occluder;
        None
    }
}

impl<P: AsRef<[Vec3]>> Occluders for [P] {
    #[inline]
    fn visit_near<F: FnMut(&[Vec3]) -> Result<bool, Error>>(
        &self,
        _lo: Vec3,
        _hi: Vec3,
        mut visit: F,
    ) -> Result<(), Error> {
        for o in self {
            if visit(o.as_ref())? {
                break;
            }
        }
        Ok(())
    }

    fn index_of(&self, occluder: &[Vec3]) -> Option<usize> {
        self.iter()
            .position(|o| core::ptr::eq(o.as_ref(), occluder))
    }
}

impl<P: AsRef<[Vec3]>, const N: usize> Occluders for [P; N] {
    #[inline]
    fn visit_near<F: FnMut(&[Vec3]) -> Result<bool, Error>>(
        &self,
        lo: Vec3,
        hi: Vec3,
        visit: F,
    ) -> Result<(), Error> {
        self.as_slice().visit_near(lo, hi, visit)
    }

    fn index_of(&self, occluder: &[Vec3]) -> Option<usize> {
        self.as_slice().index_of(occluder)
    }
}

/// The form factor from a differential area at `receiver` to a planar
/// polygon, with every occluder in `occluders` blocking the view, exact
/// up to `f32` rounding.
///
/// ```text
/// F = Σ over the convex pieces V of the visible region of point_to_polygon(p, n, V)
///   = point_to_polygon(p, n, S) − Σ over the covered pieces C of point_to_polygon(p, n, C)
/// visible region = S − ⋃ₖ shadow(Oₖ),
/// shadow(O) = {y ∈ plane(S) : the segment p → y meets O strictly between p's parallel plane and S's plane}
/// ```
///
/// Each occluder is cut to the part strictly between the plane through
/// `p` parallel to the source and the source's plane (and in front of
/// `p`'s tangent plane: what is behind it shadows only what is clipped
/// away); its shadow is the cone from `p` through that part. The region is
/// kept as disjoint convex pieces (a convex piece minus a convex shadow is
/// at most one piece per shadow edge; non-convex polygons are cut into ear
/// triangles first), in fixed capacity on the stack (64 visible pieces of
/// at most 12 vertices, about 10 KiB; the covered pieces' factors are
/// summed as they are found).
///
/// # Conventions
///
/// - The receiver and the source follow [`point_to_polygon`]: the source
///   emits from its front (counter-clockwise seen from the front), the
///   result is `0.0` exactly where that gives `0.0`.
/// - Occluders are opaque and two-sided, any planar simple polygon, any
///   number, any winding. An occluder touching the receiver's plane, standing
///   on the source or sharing an edge with it is ordinary input; an occluder
///   in the source's own plane, or one whose plane contains the receiver
///   (seen edge-on), blocks nothing.
/// - **Out of view changes nothing.** An occluder whose bounding box misses
///   the box around the receiver and the source, or that lies wholly
///   outside one face of the pyramid from the receiver over the source's
///   bounding rectangle (in its plane), behind the tangent plane, beyond the
///   receiver's parallel plane or behind the source, is skipped before any
///   boolean; when every occluder is skipped, or none cuts the source, the
///   result is bit-identical to [`point_to_polygon`]. A source wholly
///   covered gives exactly `0.0`.
/// - The order of the occluders changes the result by rounding only (the
///   pieces differ), and may decide whether the capacity suffices.
///
/// # Errors
///
/// A [`LocatedError`] naming the argument. Those of [`point_to_polygon`]
/// for the receiver and the source: [`Error::TooFewVertices`],
/// [`Error::ZeroArea`] and [`Error::NonPlanar`] name
/// [`Argument::Source`], [`Error::ZeroNormal`]
/// [`Argument::ReceiverNormal`], and [`Error::NonFinite`] the first of
/// `source`, `receiver` ([`Argument::Receiver`]) and `receiver_normal`
/// that is not finite. Then, for the first invalid occluder, named
/// [`Argument::Occluders`] with its index ([`Occluders::index_of`]: the
/// slice's index, or `None` for a set without indices):
/// [`Error::TooFewVertices`] (checked for every occluder), and for an
/// occluder that reaches the box around the receiver and the source
/// [`Error::NonFinite`], and for one that is not skipped as out of view
/// [`Error::ZeroArea`] and [`Error::NonPlanar`]. (An occluder that the
/// box test skips is compared on one coordinate only, so a NaN elsewhere
/// in it goes unnoticed: validate occluders once, for instance with
/// [`OccluderTree::build`](crate::OccluderTree::build), which checks every
/// coordinate.) [`Error::ShadowCapacity`] when the visible region needs
/// more pieces or vertices than the fixed capacity (naming the occluder
/// being taken when it ran out of room), or an occluder has more than 32
/// vertices (naming it), or a non-convex source with an occluder in view
/// has more than 32 vertices (naming the source);
/// [`Error::SelfIntersecting`] when a non-convex occluder that must be cut
/// into triangles has no ear (it is not simple; naming it), or the same
/// for the source (naming the source). Errors of the last step, after
/// every occluder was taken (putting the source and a lone occluder's
/// shadow into pieces, the contour sums of the visible pieces), name the
/// source.
///
/// # Accuracy
///
/// Against an `f64` reference of the same booleans and closed forms for
/// coaxial plates (`cargo test --release --test point_to_polygon_occluded
/// -- --nocapture` prints the figures): see `docs/obstruction.md`.
///
/// # Cost
///
/// Per occluder out of view: a bounding-box test, and for those inside the
/// box a plane test of each vertex; per occluder in view: its clips and one
/// plane cut per shadow edge and piece; then one contour sum per visible
/// piece (or per covered piece, plus the source's, when fewer). The first
/// convex occluder in the box, wholly between the two planes, casts its
/// shadow without the pieces: its central projection onto the source's
/// plane, clipped to the source's edges where it crosses them, and that
/// polygon's contour sum (one plate in view: 3.8 `point_to_polygon`
/// calls, `bash examples/occlusion_cost.sh`).
/// `cargo run --release --example occlusion_cost` measures it against
/// [`point_to_polygon`].
///
/// # Example
///
/// ```
/// use formfactor::{point_to_polygon, point_to_polygon_occluded, Vec3};
/// let v = Vec3::new;
/// // A unit square 2 above the receiver, emitting downwards.
/// let panel = [v(-0.5, -0.5, 2.0), v(-0.5, 0.5, 2.0), v(0.5, 0.5, 2.0), v(0.5, -0.5, 2.0)];
/// // A plate 0.2 × 0.2 at height 1: its shadow on the panel's plane is 0.4 × 0.4.
/// let plate = [v(-0.1, -0.1, 1.0), v(0.1, -0.1, 1.0), v(0.1, 0.1, 1.0), v(-0.1, 0.1, 1.0)];
/// let open = point_to_polygon(Vec3::ZERO, Vec3::Z, &panel)?;
/// let f = point_to_polygon_occluded(Vec3::ZERO, Vec3::Z, &panel, &[&plate[..]])?;
/// let shadow = [v(-0.2, -0.2, 2.0), v(-0.2, 0.2, 2.0), v(0.2, 0.2, 2.0), v(0.2, -0.2, 2.0)];
/// let hidden = point_to_polygon(Vec3::ZERO, Vec3::Z, &shadow)?;
/// assert!((f - (open - hidden)).abs() < 1e-6);
/// # Ok::<(), formfactor::Error>(())
/// ```
pub fn point_to_polygon_occluded<P: AsRef<[Vec3]>>(
    receiver: Vec3,
    receiver_normal: Vec3,
    source: &[Vec3],
    occluders: &[P],
) -> Result<f32, LocatedError> {
    if occluders.is_empty() {
        return point_to_polygon(receiver, receiver_normal, source)
            .map_err(|e| point_fault(e, receiver, source));
    }
    point_to_polygon_occluded_by(receiver, receiver_normal, source, occluders)
}

/// The argument of an error of [`point_to_polygon`] for the receiving
/// point `receiver` with its normal and the polygon `source`.
pub(crate) fn point_fault(error: Error, receiver: Vec3, source: &[Vec3]) -> LocatedError {
    let argument = match error {
        Error::NonFinite if source.iter().all(|v| v.is_finite()) => {
            if receiver.is_finite() {
                Argument::ReceiverNormal
            } else {
                Argument::Receiver
            }
        }
        Error::ZeroNormal => Argument::ReceiverNormal,
        _ => Argument::Source,
    };
    LocatedError::whole(error, argument)
}

/// [`point_to_polygon_occluded`] for any [`Occluders`]: a slice, or an
/// [`OccluderTree`](crate::OccluderTree) over many occluders, which offers
/// only those near the view.
///
/// # Errors
///
/// Those of [`point_to_polygon_occluded`]; an occluder is named by
/// `occluders.index_of` (its index in a slice or in the slice of an
/// [`OccluderTree`](crate::OccluderTree)).
pub fn point_to_polygon_occluded_by<O: Occluders + ?Sized>(
    receiver: Vec3,
    receiver_normal: Vec3,
    source: &[Vec3],
    occluders: &O,
) -> Result<f32, LocatedError> {
    let f0 = point_to_polygon(receiver, receiver_normal, source)
        .map_err(|e| point_fault(e, receiver, source))?;
    let mut view = View::new(receiver, receiver_normal, source, f0);
    let mut region = Region::new(Vec3::Z);
    let (lo, hi) = (view.lo, view.hi);
    let mut culprit = None;
    let visited = occluders.visit_near(lo, hi, |o| {
        view.add(&mut region, o)
            .map(|()| false)
            .inspect_err(|_| culprit = Some(occluders.index_of(o)))
    });
    if let Err(e) = visited {
        return Err(if view.source_failed {
            LocatedError::whole(e, Argument::Source)
        } else {
            LocatedError::maybe_at(e, Argument::Occluders, culprit.flatten())
        });
    }
    view.finish(&mut region)
        .map_err(|e| LocatedError::whole(e, Argument::Source))
}

/// Vertex heights within this fraction of the vertex's largest coordinate
/// count as on a face of the view (the reject test never skips an
/// occluder that rounding has moved just outside).
const MARGIN: f32 = 1.0 / 1_048_576.0;

/// The most vertices of a convex part of an occluder after its three
/// clips (larger convex occluders are fanned into parts of at most 13).
const PART_VERTICES: usize = 16;

/// Edges shorter than this fraction of their distance from the receiver
/// give no shadow plane.
const SHORT: f32 = 1.0 / 1_048_576.0;

/// The view of one receiver onto one source, and its region so far.
pub(crate) struct View<'a> {
    source: &'a [Vec3],
    /// The unoccluded factor.
    f0: f32,
    /// Nothing to occlude: the result is `f0` whatever the occluders
    /// (dark, or the receiver in the source's plane, where nothing lies
    /// strictly between the two).
    open: bool,
    /// Whether `geom` is computed.
    ready: bool,
    receiver: Vec3,
    receiver_normal: Vec3,
    /// The box around the receiver and the source (unscaled).
    pub(crate) lo: Vec3,
    pub(crate) hi: Vec3,
    geom: Geometry,
    /// The first occluder in view, while it is the only one and its shadow
    /// was found without the region (see [`lone_shadow`]).
    lone: Option<Lone>,
    /// Whether the first occluder in the box was offered to
    /// [`lone_shadow`].
    tried: bool,
    /// Whether the last error came from the source (put into the region's
    /// pieces), not from the occluder being taken.
    source_failed: bool,
}

/// The shadow of a lone convex occluder, kept out of the region until a
/// second occluder needs the region.
struct Lone {
    /// The occluder's part in the slab (receiver-relative, scaled).
    part: Poly<PART_VERTICES>,
    /// Its plane's unit normal.
    normal: Vec3,
    /// The factor of the source's covered part.
    covered: f32,
    /// Whether the shadow meets the source.
    cuts: bool,
}

/// The receiver-relative frame, scaled by `2^e` so that the source's
/// farthest vertex has its largest coordinate near 1, and the faces of the
/// view in it.
struct Geometry {
    p: Vec3,
    e: i32,
    factor: Option<f32>,
    /// The receiver's unit normal.
    n: Vec3,
    /// The source's unit normal (towards the receiver).
    m: Vec3,
    /// The receiver's height over the source's plane, scaled.
    depth: f32,
    /// The faces of the pyramid over the source's bounding rectangle,
    /// unit normals pointing in (computed by [`Geometry::faces`] when
    /// first needed: a lone occluder needs none).
    faces: [Vec3; 4],
    faced: bool,
    /// The source's longest edge and its centroid.
    longest: Vec3,
    centre: Vec3,
}

impl Geometry {
    #[inline]
    fn rel(&self, x: Vec3) -> Vec3 {
        match self.factor {
            Some(f) => x * f - self.p,
            None => x.scaled_by_pow2(self.e) - self.p,
        }
    }

    /// Whether the vertices' convex hull misses the view: all of them
    /// outside one face.
    fn outside(&self, o: &[Vec3]) -> bool {
        let mut code = 0x7f_u32;
        for &x in o {
            let r = self.rel(x);
            let tol = MARGIN * r.max_abs();
            let mut c = 0_u32;
            if self.n.dot(r) < -tol {
                c |= 1;
            }
            let h = self.m.dot(r);
            if h > tol {
                c |= 2;
            }
            if h + self.depth < -tol {
                c |= 4;
            }
            for (k, f) in self.faces.iter().enumerate() {
                if f.dot(r) < -tol {
                    c |= 8 << k;
                }
            }
            code &= c;
            if code == 0 {
                return false;
            }
        }
        true
    }
}

impl<'a> View<'a> {
    /// The view of a validated receiver and source with factor `f0` (its
    /// faces are computed when the first occluder reaches the box).
    fn new(receiver: Vec3, receiver_normal: Vec3, source: &'a [Vec3], f0: f32) -> View<'a> {
        let (mut lo, mut hi) = (receiver, receiver);
        for &v in source {
            lo = min3(lo, v);
            hi = max3(hi, v);
        }
        View {
            source,
            f0,
            open: !(f0 > 0.0),
            ready: false,
            receiver,
            receiver_normal,
            lo,
            hi,
            geom: Geometry {
                p: Vec3::ZERO,
                e: 0,
                factor: None,
                n: Vec3::Z,
                m: Vec3::Z,
                depth: 0.0,
                faces: [Vec3::ZERO; 4],
                faced: false,
                longest: Vec3::ZERO,
                centre: Vec3::ZERO,
            },
            lone: None,
            tried: false,
            source_failed: false,
        }
    }

    /// Takes one occluder into account: the box test inline, the rest out
    /// of line.
    #[inline(always)]
    pub(crate) fn add(&mut self, region: &mut Region, o: &[Vec3]) -> Result<(), Error> {
        if o.len() < 3 {
            return Err(Error::TooFewVertices);
        }
        if self.open || self.misses_box(o) {
            return Ok(());
        }
        self.add_near(region, o)
    }

    /// [`add`](Self::add) for an occluder that reaches the view's box.
    #[inline(never)]
    fn add_near(&mut self, region: &mut Region, o: &[Vec3]) -> Result<(), Error> {
        if !o.iter().all(|v| v.is_finite()) {
            return Err(Error::NonFinite);
        }
        if !self.ready {
            self.ready = true;
            match geometry(self.receiver, self.receiver_normal, self.source) {
                Some(g) => self.geom = g,
                None => {
                    // The receiver in the source's plane: nothing between.
                    self.open = true;
                    return Ok(());
                }
            }
        }
        if self.tried {
            if !self.geom.faced {
                self.geom.faces(self.source);
            }
            if self.geom.outside(o) {
                return Ok(());
            }
        }
        self.cast(region, o)
    }

    /// Whether the occluder's vertices lie beyond one face of the view's
    /// box: the first vertex picks the face, the others are compared on
    /// that axis alone. A NaN there makes it `false` (the occluder then
    /// goes on to the checks); the other coordinates of an occluder
    /// skipped here are not looked at.
    #[inline]
    fn misses_box(&self, o: &[Vec3]) -> bool {
        let Some(&v) = o.first() else {
            return false;
        };
        let (lo, hi) = (self.lo, self.hi);
        if v.x < lo.x {
            all_beyond(o, |w| w.x < lo.x)
        } else if v.x > hi.x {
            all_beyond(o, |w| w.x > hi.x)
        } else if v.y < lo.y {
            all_beyond(o, |w| w.y < lo.y)
        } else if v.y > hi.y {
            all_beyond(o, |w| w.y > hi.y)
        } else if v.z < lo.z {
            all_beyond(o, |w| w.z < lo.z)
        } else if v.z > hi.z {
            all_beyond(o, |w| w.z > hi.z)
        } else {
            false
        }
    }

    /// The shadow of an occluder that may be in view.
    #[inline(never)]
    fn cast(&mut self, region: &mut Region, o: &[Vec3]) -> Result<(), Error> {
        let normal = polygon_normal::<Libm>(o);
        let mut rel: Poly<POLYGON_VERTICES> = Poly::new();
        if !self.tried {
            // The first occluder in the box: its shadow without the
            // region where that applies, else (and for an invalid
            // occluder, whose error only counts in view) the usual test
            // first.
            self.tried = true;
            if o.len() <= PART_VERTICES - 3
                && self.source.len() <= PIECE_VERTICES
                && let Ok(normal) = normal
            {
                let mut src: Poly<POLYGON_VERTICES> = Poly::new();
                for &x in self.source {
                    src.push(self.geom.rel(x))?;
                }
                for &x in o {
                    rel.push(self.geom.rel(x))?;
                }
                self.lone = lone_shadow(&self.geom, src.as_slice(), rel.as_slice(), normal)?;
                if self.lone.is_some() {
                    return Ok(());
                }
            }
            if !self.geom.faced {
                self.geom.faces(self.source);
            }
            if self.geom.outside(o) {
                return Ok(());
            }
        }
        let normal = normal?;
        if rel.as_slice().is_empty() {
            for &x in o {
                rel.push(self.geom.rel(x))?;
            }
        }
        if !region.started {
            let src = self.source_poly()?;
            self.start(region, src.as_slice())?;
        }
        let g = &self.geom;
        convex_parts(rel.as_slice(), normal, PART_VERTICES - 3, |part| {
            shadow(g, region, part, normal)
        })
    }

    /// The source in the receiver-relative frame (an error, more than
    /// [`POLYGON_VERTICES`] of them, is the source's).
    fn source_poly(&mut self) -> Result<Poly<POLYGON_VERTICES>, Error> {
        let mut src: Poly<POLYGON_VERTICES> = Poly::new();
        for &x in self.source {
            if let Err(e) = src.push(self.geom.rel(x)) {
                self.source_failed = true;
                return Err(e);
            }
        }
        Ok(src)
    }

    /// Puts the source into the region, and the lone occluder's shadow
    /// if there is one.
    fn start(&mut self, region: &mut Region, src: &[Vec3]) -> Result<(), Error> {
        let g = &self.geom;
        region.n = g.n;
        if let Err(e) = region.start(src, g.m) {
            self.source_failed = true;
            return Err(e);
        }
        if let Some(lone) = self.lone.take()
            && lone.cuts
        {
            shadow(g, region, lone.part.as_slice(), lone.normal)?;
        }
        Ok(())
    }

    /// The form factor of what is left visible.
    pub(crate) fn finish(&mut self, region: &mut Region) -> Result<f32, Error> {
        if let Some(lone) = &self.lone {
            if !lone.cuts {
                return Ok(self.f0);
            }
            // Up to half the source covered the difference is accurate;
            // beyond, the region gives the visible pieces.
            if lone.covered <= 0.5 * self.f0 {
                return Ok(unit_interval(self.f0 - lone.covered));
            }
            let src = self.source_poly()?;
            self.start(region, src.as_slice())?;
        }
        if !region.changed {
            return Ok(self.f0);
        }
        let visible = region.visible().len();
        if visible == 0 {
            return Ok(0.0);
        }
        // The covered pieces' sum is already paid for; the visible
        // pieces' is taken where the difference would cancel (more than
        // half the source covered) and they are few.
        if visible <= 4 && region.covered_sum > 0.5 * self.f0 {
            Ok(unit_interval(region.visible_sum()?))
        } else {
            Ok(unit_interval(self.f0 - region.covered_sum))
        }
    }
}

/// The part of an occluder part in the slab between the receiver's
/// parallel plane and the source's, in front of the tangent plane: the
/// three clips, skipped when the part is wholly inside them (the common
/// case: an occluder between the receiver and the source).
fn slab(g: &Geometry, part: &[Vec3]) -> Result<Poly<PART_VERTICES>, Error> {
    let c: Poly<PART_VERTICES> = Poly::from_slice(part)?;
    let inside = part
        .iter()
        .all(|&x| g.n.dot(x) >= 0.0 && g.m.dot(x) <= 0.0 && g.m.dot(x) + g.depth >= 0.0);
    if inside {
        return Ok(c);
    }
    let c = clip(&c, g.n, 0.0)?;
    let c = clip(&c, -g.m, 0.0)?;
    clip(&c, g.m, g.depth)
}

/// The shadow of the first occluder in view without the region, for a
/// convex source and a convex occluder of few vertices wholly deeper than
/// an eighth of the way from the receiver to the source (after the
/// slab's clips): the shadow is the occluder's central projection onto
/// the source's plane, convex; its part on the source is that projection
/// clipped to the source's edges, and its factor is the covered factor.
/// `None` where it does not apply (the region then does the work).
fn lone_shadow(
    g: &Geometry,
    src: &[Vec3],
    rel: &[Vec3],
    normal: Vec3,
) -> Result<Option<Lone>, Error> {
    // Only an occluder wholly in the slab (no clips: `shadow` takes the
    // others).
    let inside = rel
        .iter()
        .all(|&x| g.n.dot(x) >= 0.0 && g.m.dot(x) <= 0.0 && g.m.dot(x) + g.depth >= 0.0);
    // The projection gains at most one vertex per source edge: room in
    // a part's capacity (one copy of the clip for both paths).
    if !inside
        || rel.len() + src.len() > PART_VERTICES
        || !is_convex(rel, normal)
        || !is_convex(src, g.m)
    {
        return Ok(None);
    }
    let mut lone = Lone {
        part: Poly::from_slice(rel)?,
        normal,
        covered: 0.0,
        cuts: false,
    };
    let Some(&first) = rel.first() else {
        return Ok(Some(lone));
    };
    // No shadow (as in `shadow`): seen edge-on.
    let w = normal.dot(first);
    if w == 0.0 {
        return Ok(Some(lone));
    }
    // The projection `x · (−depth / m · x)`; near the receiver's level
    // it grows without bound: left to the region.
    let near = -0.125 * g.depth;
    if rel.iter().any(|&x| !(g.m.dot(x) <= near)) {
        return Ok(None);
    }
    // Counter-clockwise about `m` (the source's winding) when the
    // receiver is on the back of the occluder's plane (`w < 0`).
    let mut shadow: Poly<PART_VERTICES> = Poly::new();
    let mut project = |x: Vec3| shadow.push(x * (-g.depth / g.m.dot(x)));
    if w < 0.0 {
        rel.iter().try_for_each(|&x| project(x))?;
    } else {
        rel.iter().rev().try_for_each(|&x| project(x))?;
    }
    // Clipped to the left of each source edge, `(m × e) · (x − a) ≥ 0`,
    // where a vertex is to its right (a shadow wholly inside the source
    // needs no clip).
    let mut a = src.last().copied().unwrap_or(Vec3::ZERO);
    for &b in src {
        let k = g.m.cross(b - a);
        let o = k.dot(a);
        if !shadow.as_slice().iter().all(|&x| k.dot(x) >= o) {
            let Some(k) = unit(k) else {
                return Ok(None);
            };
            shadow = clip(&shadow, k, -k.dot(a))?;
            if shadow.as_slice().len() < 3 {
                return Ok(Some(lone));
            }
        }
        a = b;
    }
    // Most of the source covered (by area in its plane, a proxy for the
    // factor): the region gives the visible remainder at once.
    if LONE_AREA * plane_area(g.m, src) < plane_area(g.m, shadow.as_slice()) {
        return Ok(None);
    }
    lone.covered = piece_factor(g.n, shadow.as_slice())?;
    lone.cuts = true;
    Ok(Some(lone))
}

/// Removes from the region the shadow of one convex part of an occluder
/// (receiver-relative, scaled), whose plane has unit normal `normal`.
fn shadow(g: &Geometry, region: &mut Region, part: &[Vec3], normal: Vec3) -> Result<(), Error> {
    let clipped = slab(g, part)?;
    let v = clipped.as_slice();
    let Some(&first) = v.first() else {
        return Ok(());
    };
    if v.len() < 3 {
        return Ok(());
    }
    // The side of the occluder's plane the receiver is on. Where rounding
    // gives the wrong sign (the receiver within rounding of the plane),
    // the planes below bound the opposite cone, whose rays leave the slab
    // upwards and meet no piece: no shadow, as for an occluder seen
    // edge-on (its true shadow is a sliver of that width).
    let w = normal.dot(first);
    if w == 0.0 {
        return Ok(());
    }
    let s = if w > 0.0 { 1.0 } else { -1.0 };
    let mut planes: Poly<PART_VERTICES> = Poly::new();
    let mut a = v.last().copied().unwrap_or(first);
    for &b in v {
        // An edge that rounding made (a cut next to a vertex) has no
        // direction: its plane is left out (the cone then grows by a
        // sliver of that edge's size).
        let e = b - a;
        if e.max_abs() > SHORT * a.max_abs().max(b.max_abs())
            && let Some(k) = unit(a.cross(e) * s)
        {
            planes.push(k)?;
        }
        a = b;
    }
    region.subtract(planes.as_slice())
}

/// The frame and the faces of the view, for a source with `f0 > 0`.
fn geometry(receiver: Vec3, receiver_normal: Vec3, source: &[Vec3]) -> Option<Geometry> {
    let n = unit(receiver_normal)?;
    // Scale: the farthest source vertex near 1 (the quarter first, so that
    // no difference overflows).
    let (p4, mut reach) = (receiver * 0.25, 0.0_f32);
    for &v in source {
        reach = reach.max((v * 0.25 - p4).max_abs());
    }
    let e = exponent_of(reach).saturating_add(2).saturating_neg();
    let factor = normal_pow2(e);
    let p = receiver.scaled_by_pow2(e);
    let mut g = Geometry {
        p,
        e,
        factor,
        n,
        m: Vec3::Z,
        depth: 0.0,
        faces: [Vec3::ZERO; 4],
        faced: false,
        longest: Vec3::ZERO,
        centre: Vec3::ZERO,
    };
    // The source's Newell normal, its longest edge, its centroid.
    let (mut area, mut longest, mut best, mut centre) =
        (Vec3::ZERO, Vec3::ZERO, 0.0_f32, Vec3::ZERO);
    let mut a = g.rel(*source.last()?);
    for &v in source {
        let b = g.rel(v);
        area += a.cross(b);
        let e = b - a;
        let l = e.length_squared();
        if l > best {
            best = l;
            longest = e;
        }
        centre += b;
        a = b;
    }
    let m = unit(area)?;
    let centre = centre / source.len() as f32;
    // The receiver's height over the source's plane (at least that of the
    // centroid): at zero nothing lies strictly between the two planes.
    let depth = -m.dot(centre);
    if !(depth > 0.0) {
        return None;
    }
    g.m = m;
    g.depth = depth;
    g.longest = longest;
    g.centre = centre;
    Some(g)
}

impl Geometry {
    /// The faces of the pyramid over the source's bounding rectangle
    /// (left at zero, which skips nothing, where they have no direction).
    #[cold]
    #[inline(never)]
    fn faces(&mut self, source: &[Vec3]) {
        self.faced = true;
        let (m, depth, centre) = (self.m, self.depth, self.centre);
        let Some(u) = unit(m.cross(self.longest)) else {
            return;
        };
        let w = m.cross(u);
        let (mut umin, mut umax, mut wmin, mut wmax) = (f32::MAX, f32::MIN, f32::MAX, f32::MIN);
        for &v in source {
            let r = self.rel(v);
            let (x, y) = (u.dot(r), w.dot(r));
            umin = umin.min(x);
            umax = umax.max(x);
            wmin = wmin.min(y);
            wmax = wmax.max(y);
        }
        // Widened a little: the faces must not cut into the source by rounding.
        let pad = MARGIN * ((umax - umin) + (wmax - wmin) + depth);
        let (umin, umax, wmin, wmax) = (umin - pad, umax + pad, wmin - pad, wmax + pad);
        let corner = |x: f32, y: f32| u * x + w * y - m * depth;
        let corners = [
            corner(umin, wmin),
            corner(umax, wmin),
            corner(umax, wmax),
            corner(umin, wmax),
        ];
        let mut faces = [Vec3::ZERO; 4];
        let [.., mut prev] = corners;
        for (face, &c) in faces.iter_mut().zip(corners.iter()) {
            let Some(k) = unit(prev.cross(c)) else {
                return;
            };
            *face = if k.dot(centre) < 0.0 { -k } else { k };
            prev = c;
        }
        self.faces = faces;
    }
}

/// The largest fraction of the source's area the lone path's shadow may
/// cover: beyond it the covered factor would likely exceed half the
/// source's (the difference then cancels) and the region's visible
/// pieces are taken instead.
const LONE_AREA: f32 = 0.75;

/// Twice the area of a polygon in a plane with unit normal `m`
/// (positive counter-clockwise about `m`).
fn plane_area(m: Vec3, p: &[Vec3]) -> f32 {
    let mut a = p.last().copied().unwrap_or(Vec3::ZERO);
    let mut sum = Vec3::ZERO;
    for &b in p {
        sum += a.cross(b);
        a = b;
    }
    m.dot(sum)
}

/// Whether every vertex passes `beyond`.
#[inline(always)]
fn all_beyond(o: &[Vec3], beyond: impl Fn(Vec3) -> bool) -> bool {
    o.iter().all(|&w| beyond(w))
}

/// The unit vector along `v`: the plain quotient where `v · v` is safely
/// normal (the scaled frame's vectors), the exactly scaled one elsewhere.
#[inline]
fn unit(v: Vec3) -> Option<Vec3> {
    let l2 = v.length_squared();
    if l2 > 1.0e-30 && l2 < 1.0e30 {
        Some(v / Libm::sqrt(l2))
    } else {
        crate::scale::unit::<Libm>(v)
    }
}

#[inline]
fn min3(a: Vec3, b: Vec3) -> Vec3 {
    Vec3::new(
        if b.x < a.x { b.x } else { a.x },
        if b.y < a.y { b.y } else { a.y },
        if b.z < a.z { b.z } else { a.z },
    )
}

#[inline]
fn max3(a: Vec3, b: Vec3) -> Vec3 {
    Vec3::new(
        if b.x > a.x { b.x } else { a.x },
        if b.y > a.y { b.y } else { a.y },
        if b.z > a.z { b.z } else { a.z },
    )
}

//! The visible region of a source seen past occluders, as a fixed-capacity
//! set of disjoint convex pieces (the polygon booleans of
//! [`point_to_polygon_occluded`](crate::point_to_polygon_occluded)).
//!
//! Everything is in receiver-relative coordinates (the receiver at the
//! origin), so that an occluder's shadow is a convex cone through the
//! origin: the intersection of the half-spaces `c · x ≥ 0` of its edges
//! (`c = rₐ × (r_b − rₐ)`, oriented into the occluder). A convex piece
//! minus such a cone is at most one convex piece per edge:
//!
//! ```text
//! P − ⋂ Hᵢ = ⋃ᵢ (P ∩ H₁ ∩ … ∩ Hᵢ₋₁ ∩ ¬Hᵢ)      (disjoint)
//! ```
//!
//! and the part inside every `Hᵢ` is covered. The covered pieces are kept
//! too: with the visible ones they partition the source, so the form
//! factor is either the sum over the visible pieces or the source's own
//! factor minus the sum over the covered ones, whichever takes fewer
//! contour sums. The cone's planes are never intersected with the source
//! plane, so a shadow reaching to infinity (an occluder level with the
//! receiver) needs no special case.

use crate::error::Error;
use crate::math::Libm;
use crate::point_to_polygon::form_factor;
use crate::vec3::Vec3;

/// The most vertices of one convex piece.
pub(crate) const PIECE_VERTICES: usize = 12;

/// The most visible pieces.
pub(crate) const PIECES: usize = 64;

/// The most vertices of a polygon to be cut into convex parts, and of a
/// convex occluder after its three clips.
pub(crate) const POLYGON_VERTICES: usize = 32;

/// A small fixed-capacity polygon (no initialisation cost: the unused
/// slots stay uninitialised inside `heapless::Vec`).
#[derive(Clone)]
pub(crate) struct Poly<const N: usize> {
    v: heapless::Vec<Vec3, N>,
}

impl<const N: usize> Poly<N> {
    #[inline]
    pub(crate) const fn new() -> Poly<N> {
        Poly {
            v: heapless::Vec::new(),
        }
    }

    #[inline]
    pub(crate) fn as_slice(&self) -> &[Vec3] {
        self.v.as_slice()
    }

    #[inline]
    pub(crate) fn push(&mut self, x: Vec3) -> Result<(), Error> {
        self.v.push(x).map_err(|_| Error::ShadowCapacity)
    }

    #[inline]
    pub(crate) fn from_slice(s: &[Vec3]) -> Result<Poly<N>, Error> {
        let mut p = Poly::new();
        for &x in s {
            p.push(x)?;
        }
        Ok(p)
    }
}

/// One convex piece of the region.
pub(crate) type Piece = Poly<PIECE_VERTICES>;

/// Heights within this fraction of a vertex's magnitude of a cut plane
/// (unit normal) count as on it: a shadow edge through a source edge (a
/// baffle on the source's rim) then cuts no sliver off.
const SNAP: f32 = 1.0 / 4_194_304.0;

/// The height of `x` over the plane through the origin with unit normal
/// `c`, snapped to 0 within rounding.
#[inline]
fn height(c: Vec3, x: Vec3) -> f32 {
    let g = c.dot(x);
    if g.abs() <= SNAP * x.max_abs() {
        0.0
    } else {
        g
    }
}

/// The visible pieces, and the sum of the covered ones' factors.
pub(crate) struct Region {
    pieces: heapless::Vec<Piece, PIECES>,
    /// The receiver's unit normal (the receiver at the origin).
    pub(crate) n: Vec3,
    /// How many pieces were covered, and their factors' sum.
    pub(crate) covered: usize,
    pub(crate) covered_sum: f32,
    /// Whether any occluder cut or covered a piece.
    pub(crate) changed: bool,
    /// Whether the source's pieces are in.
    pub(crate) started: bool,
}

impl Region {
    /// An empty region, for a receiver with unit normal `n` at the
    /// origin (filled by [`start`](Self::start)).
    pub(crate) const fn new(n: Vec3) -> Region {
        Region {
            pieces: heapless::Vec::new(),
            n,
            covered: 0,
            covered_sum: 0.0,
            changed: false,
            started: false,
        }
    }

    /// Puts in the whole source (receiver-relative vertices) with unit
    /// normal `m`: one piece when it is convex and small, else its convex
    /// parts.
    pub(crate) fn start(&mut self, source: &[Vec3], m: Vec3) -> Result<(), Error> {
        self.started = true;
        // Room for cuts: a piece of more than PIECE_VERTICES − 4 vertices
        // is fanned into smaller ones.
        convex_parts(source, m, PIECE_VERTICES - 4, |part| self.add_visible(part))
    }

    fn add_visible(&mut self, part: &[Vec3]) -> Result<(), Error> {
        let piece = Piece::from_slice(part)?;
        self.push_visible(piece)
    }

    fn push_visible(&mut self, piece: Piece) -> Result<(), Error> {
        self.pieces.push(piece).map_err(|_| Error::ShadowCapacity)
    }

    fn push_covered(&mut self, piece: Piece) -> Result<(), Error> {
        self.covered_sum += piece_factor(self.n, piece.as_slice())?;
        self.covered += 1;
        Ok(())
    }

    /// The visible pieces.
    pub(crate) fn visible(&self) -> &[Piece] {
        self.pieces.as_slice()
    }

    /// The sum of the visible pieces' factors.
    pub(crate) fn visible_sum(&self) -> Result<f32, Error> {
        let mut s = 0.0_f32;
        for p in self.visible() {
            s += piece_factor(self.n, p.as_slice())?;
        }
        Ok(s)
    }

    /// Removes the cone `⋂ {c · x ≥ 0}` (unit normals `planes`) from every
    /// visible piece.
    pub(crate) fn subtract(&mut self, planes: &[Vec3]) -> Result<(), Error> {
        let count = self.pieces.len();
        for i in (0..count).rev() {
            let Some(piece) = self.pieces.get(i) else {
                break;
            };
            let mut cur = piece.clone();
            // Whether slot i holds a piece again (the original one, or the
            // first fragment).
            let mut placed = false;
            let mut covered = true;
            let mut split = false;
            for &c in planes {
                // The heights once per plane, for the test and the cut.
                let mut h = [0.0_f32; PIECE_VERTICES];
                let (mut any_in, mut any_out) = (false, false);
                for (g, &x) in h.iter_mut().zip(cur.as_slice()) {
                    *g = height(c, x);
                    any_in |= *g > 0.0;
                    any_out |= *g < 0.0;
                }
                if !any_out {
                    continue;
                }
                if !any_in {
                    // Wholly outside this half-space: the rest of the
                    // cone misses it.
                    if split {
                        self.place(i, &mut placed, cur.clone())?;
                    } else {
                        placed = true;
                    }
                    covered = false;
                    break;
                }
                let (inside, outside) = cut(&cur, &h)?;
                self.place(i, &mut placed, outside)?;
                split = true;
                cur = inside;
            }
            if covered {
                self.push_covered(cur)?;
            }
            if covered || split {
                self.changed = true;
            }
            if !placed && i < self.pieces.len() {
                // Slot i is free: the last visible piece moves into it
                // (already processed, or a new fragment).
                self.pieces.swap_remove(i);
            }
        }
        Ok(())
    }

    /// Puts a visible fragment into slot `i` if it is free, else after the
    /// visible pieces.
    fn place(&mut self, i: usize, placed: &mut bool, piece: Piece) -> Result<(), Error> {
        if *placed {
            self.push_visible(piece)
        } else {
            let slot = self.pieces.get_mut(i).ok_or(Error::ShadowCapacity)?;
            *slot = piece;
            *placed = true;
            Ok(())
        }
    }
}

/// A piece's contour sum (the receiver at the origin); a piece that
/// rounding has left without area, or so thin that its plane is lost to
/// rounding (a sliver whose factor is below the rounding of the others),
/// contributes nothing.
pub(crate) fn piece_factor(n: Vec3, piece: &[Vec3]) -> Result<f32, Error> {
    match form_factor::<Libm>(Vec3::ZERO, n, piece) {
        Ok(f) => Ok(f),
        Err(Error::ZeroArea | Error::TooFewVertices | Error::NonPlanar) => Ok(0.0),
        Err(e) => Err(e),
    }
}

/// A convex piece cut by a plane through the origin, given the vertices'
/// heights `h` over it: the parts with `h ≥ 0` and `≤ 0`, sharing the cut
/// points (the same vertices on both sides).
fn cut(p: &Piece, h: &[f32; PIECE_VERTICES]) -> Result<(Piece, Piece), Error> {
    let (mut inside, mut outside) = (Piece::new(), Piece::new());
    let v = p.as_slice();
    let n = v.len();
    let (Some(&last), Some(&hl)) = (v.last(), h.get(n.wrapping_sub(1))) else {
        return Ok((inside, outside));
    };
    let (mut a, mut ga) = (last, hl);
    for (&b, &gb) in v.iter().zip(h.iter()) {
        if ga >= 0.0 {
            inside.push(a)?;
        }
        if ga <= 0.0 {
            outside.push(a)?;
        }
        if (ga > 0.0 && gb < 0.0) || (ga < 0.0 && gb > 0.0) {
            let x = a + (b - a) * (ga / (ga - gb));
            inside.push(x)?;
            outside.push(x)?;
        }
        (a, ga) = (b, gb);
    }
    // The order starts at the input's last vertex: the winding is kept.
    Ok((inside, outside))
}

/// A convex polygon clipped to `k · x + offset ≥ 0` (Sutherland–Hodgman),
/// into a fixed buffer; heights within rounding of zero (as in
/// [`height`]) count as on the plane. Not generic over the plane: one copy
/// serves every caller (flash on the firmware targets).
#[inline(never)]
pub(crate) fn clip<const N: usize>(p: &Poly<N>, k: Vec3, offset: f32) -> Result<Poly<N>, Error> {
    let h = |x: Vec3| {
        let g = k.dot(x) + offset;
        if g.abs() <= SNAP * x.max_abs() {
            0.0
        } else {
            g
        }
    };
    let mut out = Poly::new();
    let v = p.as_slice();
    let Some(&last) = v.last() else {
        return Ok(out);
    };
    let (mut a, mut ha) = (last, h(last));
    for &b in v {
        let hb = h(b);
        if ha >= 0.0 {
            out.push(a)?;
        }
        if (ha > 0.0 && hb < 0.0) || (ha < 0.0 && hb > 0.0) {
            let x = a + (b - a) * (ha / (ha - hb));
            out.push(x)?;
        }
        (a, ha) = (b, hb);
    }
    Ok(out)
}

/// `((b − a) × (c − b)) · m`: positive for a left turn about `m`.
#[inline]
fn turn(a: Vec3, b: Vec3, c: Vec3, m: Vec3) -> f32 {
    (b - a).cross(c - b).dot(m)
}

/// Whether a polygon turns left (or goes straight) at every vertex about
/// `m`: convex, for a simple polygon.
pub(crate) fn is_convex(v: &[Vec3], m: Vec3) -> bool {
    let n = v.len();
    let (Some(&a), Some(&b)) = (v.get(n.wrapping_sub(2)), v.get(n.wrapping_sub(1))) else {
        return true;
    };
    let (mut a, mut b) = (a, b);
    for &c in v {
        if !(turn(a, b, c, m) >= 0.0) {
            return false;
        }
        (a, b) = (b, c);
    }
    true
}

/// Calls `emit` with convex parts of a simple polygon (normal `m`), each
/// of at most `max` vertices (`max ≥ 3`) and with the polygon's winding:
/// the polygon itself when it is convex and small enough, a fan of it when
/// convex and larger, its ear triangles otherwise (zero-area ears
/// dropped).
///
/// # Errors
///
/// [`Error::ShadowCapacity`] for a non-convex polygon of more than
/// [`POLYGON_VERTICES`] vertices, [`Error::SelfIntersecting`] when no ear
/// is found (the polygon is not simple), and `emit`'s own.
pub(crate) fn convex_parts(
    v: &[Vec3],
    m: Vec3,
    max: usize,
    mut emit: impl FnMut(&[Vec3]) -> Result<(), Error>,
) -> Result<(), Error> {
    if is_convex(v, m) {
        if v.len() <= max {
            return emit(v);
        }
        let Some((&first, rest)) = v.split_first() else {
            return Ok(());
        };
        // Fan of convex chunks from the first vertex.
        let step = max.saturating_sub(2).max(1);
        let mut k = 0;
        while k + 1 < rest.len() {
            let end = (k + step + 1).min(rest.len());
            let mut part: Poly<POLYGON_VERTICES> = Poly::new();
            part.push(first)?;
            for &x in rest.get(k..end).unwrap_or(&[]) {
                part.push(x)?;
            }
            emit(part.as_slice())?;
            k = end - 1;
        }
        return Ok(());
    }
    if v.len() > POLYGON_VERTICES {
        return Err(Error::ShadowCapacity);
    }
    let mut ring = [0_u8; POLYGON_VERTICES];
    for (i, slot) in ring.iter_mut().enumerate().take(v.len()) {
        *slot = i as u8;
    }
    let mut n = v.len();
    let at = |ring: &[u8; POLYGON_VERTICES], k: usize| -> Vec3 {
        ring.get(k)
            .and_then(|&i| v.get(usize::from(i)))
            .copied()
            .unwrap_or(Vec3::ZERO)
    };
    while n > 3 {
        // The first ear (or collinear vertex) of the ring.
        let ear = (0..n).find_map(|j| {
            let (ia, ic) = ((j + n - 1) % n, (j + 1) % n);
            let (a, b, c) = (at(&ring, ia), at(&ring, j), at(&ring, ic));
            let t = turn(a, b, c, m);
            if t < 0.0 {
                return None;
            }
            let blocked = t > 0.0
                && (0..n).any(|k| {
                    if k == ia || k == j || k == ic {
                        return false;
                    }
                    let q = at(&ring, k);
                    (b - a).cross(q - a).dot(m) >= 0.0
                        && (c - b).cross(q - b).dot(m) >= 0.0
                        && (a - c).cross(q - c).dot(m) >= 0.0
                });
            (!blocked).then_some((j, t > 0.0, [a, b, c]))
        });
        let Some((j, proper, tri)) = ear else {
            return Err(Error::SelfIntersecting);
        };
        if proper {
            emit(&tri)?;
        }
        // Remove ring[j].
        for k in j..n - 1 {
            let next = ring.get(k + 1).copied().unwrap_or(0);
            if let Some(s) = ring.get_mut(k) {
                *s = next;
            }
        }
        n -= 1;
    }
    let (a, b, c) = (at(&ring, 0), at(&ring, 1), at(&ring, 2));
    if turn(a, b, c, m) > 0.0 {
        emit(&[a, b, c])?;
    }
    Ok(())
}

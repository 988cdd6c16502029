//! The simplicity test in caller memory: a plane sweep over the edges
//! (Shamos and Hoey's), `O(n log n)` in the worst case.
//!
//! The edges' endpoints are sorted in `(x, y)` order (heapsort in place,
//! `O(n log n)` in the worst case, no allocation) and swept; the
//! edges crossing the sweep line are kept in a balanced (AVL) tree by
//! their order along it. Each edge is compared with the edges it becomes
//! adjacent to, on insertion and when an edge between is removed, by the
//! same `segments_meet` as the pairwise test: two edges (not neighbours)
//! that meet are adjacent along the sweep line before it passes their
//! first common point in `(x, y)` order, or two others that meet are, so
//! a polygon whose edges meet is found at or before that point.

use crate::polygon_normal::{Outline, folds_back, orientation, segments_meet};

/// `u32` words of scratch per vertex: two events, and each edge's tree
/// node (its two children and its height).
pub(crate) const WORDS_PER_VERTEX: usize = 5;

/// No node.
const NIL: u32 = u32::MAX;

/// What the sweep found.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Sweep {
    /// No two edges meet but neighbours at their shared vertex.
    Simple,
    /// Two edges meet (or a neighbour folds back): not simple.
    Meets,
    /// An order along the sweep line was within rounding (two edges that
    /// are not neighbours within the rounding of the orientation tests of
    /// each other without meeting), so the tree's order may not be
    /// consistent: the caller decides by the pairwise test.
    Undecided,
}

/// Where one edge lies against another along the sweep line.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    Below,
    Above,
    Meets,
}

type Point = (f32, f32);

/// `p` before `q` in the sweep's order: by `x`, then by `y`.
fn before(p: Point, q: Point) -> bool {
    p.0 < q.0 || (p.0 == q.0 && p.1 < q.1)
}

struct Sweeper<'a, 's> {
    outline: &'a Outline<'a>,
    left: &'s mut [u32],
    right: &'s mut [u32],
    height: &'s mut [u32],
    root: u32,
    /// An order was decided within rounding.
    uncertain: bool,
}

/// Whether the polygon's edges meet, by the sweep, in `scratch` (at least
/// [`WORDS_PER_VERTEX`] words per vertex; fewer vertices than `2³¹`).
pub(crate) fn sweep(outline: &Outline<'_>, n: usize, scratch: &mut [u32]) -> Sweep {
    // Neighbours that fold back, as in the pairwise test; and an edge of
    // zero length, whose two neighbours (not neighbours of each other
    // from four vertices on) meet at its point, as the pairwise test
    // finds. Without such edges the edges through one point pair up as
    // neighbours at most once each, so that two of them that are not
    // neighbours are adjacent along the sweep line.
    let (mut a, mut b) = (outline.point(0), outline.point(1));
    for i in 0..n {
        let c = outline.point(i + 2);
        if (orientation(a, b, c) == 0 && folds_back(a, b, c)) || (a == b && n >= 4) {
            return Sweep::Meets;
        }
        (a, b) = (b, c);
    }
    let Some(events) = n.checked_mul(2) else {
        return Sweep::Undecided;
    };
    if events >= NIL as usize {
        return Sweep::Undecided;
    }
    let (events, rest) = scratch.split_at_mut(events.min(scratch.len()));
    let (left, rest) = rest.split_at_mut(n.min(rest.len()));
    let (right, rest) = rest.split_at_mut(n.min(rest.len()));
    let height = rest.get_mut(..n).unwrap_or(&mut []);
    if events.len() < 2 * n || left.len() < n || right.len() < n || height.len() < n {
        return Sweep::Undecided;
    }
    let mut s = Sweeper {
        outline,
        left,
        right,
        height,
        root: NIL,
        uncertain: false,
    };
    // Event 2i inserts edge i at its first endpoint, 2i + 1 removes it at
    // its last; at one point insertions come first, so that edges meeting
    // only there are in the tree together.
    for (k, e) in events.iter_mut().enumerate() {
        *e = k as u32;
    }
    heap_sort(events, |x, y| s.event_before(x, y));
    for &e in events.iter() {
        let edge = e >> 1;
        let step = if e & 1 == 0 {
            s.insert(edge)
        } else {
            s.remove(edge)
        };
        if let Err(found) = step {
            return found;
        }
    }
    if s.uncertain {
        Sweep::Undecided
    } else {
        Sweep::Simple
    }
}

/// Sorts `v` by `less` in place: heapsort, `O(n log n)` comparisons in
/// the worst case, no allocation and no panic path (core's sorts may
/// panic on an inconsistent order; this one cannot).
fn heap_sort(v: &mut [u32], mut less: impl FnMut(u32, u32) -> bool) {
    let n = v.len();
    // Moves the element at `root` down the heap of the first `end`.
    let mut sift = |v: &mut [u32], mut root: usize, end: usize| {
        loop {
            let mut child = 2 * root + 1;
            if child >= end {
                break;
            }
            let (Some(&c), Some(&r)) = (v.get(child), v.get(root)) else {
                break;
            };
            let mut c = c;
            if let Some(&d) = v.get(child + 1)
                && child + 1 < end
                && less(c, d)
            {
                child += 1;
                c = d;
            }
            if !less(r, c) {
                break;
            }
            swap(v, root, child);
            root = child;
        }
    };
    for start in (0..n / 2).rev() {
        sift(v, start, n);
    }
    for end in (1..n).rev() {
        swap(v, 0, end);
        sift(v, 0, end);
    }
}

/// Whether the orientation `o` of `(a, b, c)` is 0 within rounding rather
/// than exactly: not on a line parallel to an axis through equal
/// coordinates (where the differences, products and determinant are
/// exact).
fn uncertain(a: Point, b: Point, c: Point, o: i8) -> bool {
    o == 0 && !((a.0 == b.0 && a.0 == c.0) || (a.1 == b.1 && a.1 == c.1))
}

/// Swaps `v[i]` and `v[j]` where both are in bounds (no panic path).
fn swap(v: &mut [u32], i: usize, j: usize) {
    if let (Some(&a), Some(&b)) = (v.get(i), v.get(j)) {
        if let Some(x) = v.get_mut(i) {
            *x = b;
        }
        if let Some(x) = v.get_mut(j) {
            *x = a;
        }
    }
}

impl Sweeper<'_, '_> {
    /// Whether event `x` comes before event `y`: by point, then
    /// insertions first, then by index.
    fn event_before(&self, x: u32, y: u32) -> bool {
        let (p, q) = (self.event_point(x), self.event_point(y));
        if p.0 != q.0 {
            return p.0 < q.0;
        }
        if p.1 != q.1 {
            return p.1 < q.1;
        }
        if (x & 1) != (y & 1) {
            return x & 1 == 0;
        }
        x < y
    }

    /// Edge `i`'s endpoints, first and last in the sweep's order.
    fn ends(&self, i: u32) -> (Point, Point) {
        let (p, q) = (
            self.outline.point(i as usize),
            self.outline.point(i as usize + 1),
        );
        if before(q, p) { (q, p) } else { (p, q) }
    }

    fn event_point(&self, e: u32) -> Point {
        let (first, last) = self.ends(e >> 1);
        if e & 1 == 0 { first } else { last }
    }

    fn neighbours(&self, i: u32, j: u32) -> bool {
        self.outline.neighbours(i as usize, j as usize)
    }

    /// Whether edges `i` and `j`, not neighbours, meet: the pairwise
    /// test's very call (the lower-numbered edge first, each from its
    /// vertex to the next), whose rounding depends on the order.
    fn meet(&self, i: u32, j: u32) -> bool {
        if i == NIL || j == NIL || i == j || self.neighbours(i, j) {
            return false;
        }
        let (lo, hi) = if i < j { (i, j) } else { (j, i) };
        let edge = |k: u32| {
            (
                self.outline.point(k as usize),
                self.outline.point(k as usize + 1),
            )
        };
        let ((a, b), (c, d)) = (edge(lo), edge(hi));
        segments_meet(a, b, c, d)
    }

    /// [`meet`](Self::meet), noting where "not meeting" may be wrong: the
    /// exact answer differs from the `f32` test only for a proper crossing
    /// (an exact touch puts a determinant at exactly 0, which the test's
    /// rounding bound always counts as 0, and then decides by exact box
    /// comparisons), and a proper crossing needs each edge's endpoints on
    /// opposite sides of the other's line; so where no pair of signs is
    /// clearly alike and one sign was 0 within rounding (not exactly, on
    /// an axis-parallel line), the sweep cannot trust its order.
    fn meet_noted(&mut self, i: u32, j: u32) -> bool {
        if self.meet(i, j) {
            return true;
        }
        if i == NIL || j == NIL || i == j || self.neighbours(i, j) {
            return false;
        }
        let (lo, hi) = if i < j { (i, j) } else { (j, i) };
        let edge = |k: u32| {
            (
                self.outline.point(k as usize),
                self.outline.point(k as usize + 1),
            )
        };
        let ((a, b), (c, d)) = (edge(lo), edge(hi));
        let (o1, o2) = (orientation(a, b, c), orientation(a, b, d));
        let (o3, o4) = (orientation(c, d, a), orientation(c, d, b));
        let possible = o1 * o2 <= 0 && o3 * o4 <= 0;
        let rounded = uncertain(a, b, c, o1)
            || uncertain(a, b, d, o2)
            || uncertain(c, d, a, o3)
            || uncertain(c, d, b, o4);
        if possible && rounded {
            self.uncertain = true;
        }
        false
    }

    /// Where edge `s` lies against edge `t` along the sweep line, both
    /// crossing it: from the side of the later-starting edge's first
    /// endpoint (then its last, where the first is on the other's line)
    /// against the other edge; `Meets` where that endpoint is on the
    /// other edge's line within rounding and the two meet.
    fn side(&mut self, s: u32, t: u32) -> Side {
        let (s0, _) = self.ends(s);
        let (t0, _) = self.ends(t);
        if before(s0, t0) {
            match self.later_above(t, s) {
                Side::Below => Side::Above,
                Side::Above => Side::Below,
                Side::Meets => Side::Meets,
            }
        } else {
            self.later_above(s, t)
        }
    }

    /// The side of edge `s` (starting no earlier than `t`) against `t`.
    fn later_above(&mut self, s: u32, t: u32) -> Side {
        let ((s0, s1), (t0, t1)) = (self.ends(s), self.ends(t));
        let o = orientation(t0, t1, s0);
        if o != 0 {
            return if o > 0 { Side::Above } else { Side::Below };
        }
        // On `t`'s line within rounding: touching, or not.
        if self.meet(s, t) {
            return Side::Meets;
        }
        if before(t1, s0) {
            // Beyond `t`'s last endpoint on the same vertical.
            return Side::Above;
        }
        // On `t`'s line within rounding without meeting it: neighbours at
        // their shared vertex, or a near-contact.
        let o = orientation(t0, t1, s1);
        if o != 0 && self.neighbours(s, t) {
            return if o > 0 { Side::Above } else { Side::Below };
        }
        // A fixed order. It is harmless for neighbours of which one ends
        // where the other starts (they are in the tree together at that
        // point only), and for neighbours exactly on one axis-parallel
        // line; anywhere else (two neighbours leaving their vertex within
        // rounding of one direction, a near-contact) the order may be
        // wrong for the rest of their extent.
        let harmless = self.neighbours(s, t) && (t1 == s0 || !uncertain(t0, t1, s1, o));
        if !harmless {
            self.uncertain = true;
        }
        if s < t { Side::Below } else { Side::Above }
    }

    fn child(&self, x: u32, right: bool) -> u32 {
        let side: &[u32] = if right { self.right } else { self.left };
        side.get(x as usize).copied().unwrap_or(NIL)
    }

    fn set_child(&mut self, x: u32, right: bool, c: u32) {
        let side: &mut [u32] = if right { self.right } else { self.left };
        if let Some(slot) = side.get_mut(x as usize) {
            *slot = c;
        }
    }

    fn height_of(&self, x: u32) -> u32 {
        if x == NIL {
            0
        } else {
            self.height.get(x as usize).copied().unwrap_or(0)
        }
    }

    fn update(&mut self, x: u32) {
        let h = 1 + self
            .height_of(self.child(x, false))
            .max(self.height_of(self.child(x, true)));
        if let Some(slot) = self.height.get_mut(x as usize) {
            *slot = h;
        }
    }

    /// Rotates `x`'s child on side `!right` up into `x`'s place.
    fn rotate(&mut self, x: u32, right: bool) -> u32 {
        let y = self.child(x, !right);
        if y == NIL {
            return x;
        }
        let inner = self.child(y, right);
        self.set_child(x, !right, inner);
        self.set_child(y, right, x);
        self.update(x);
        self.update(y);
        y
    }

    /// `x` with its heights updated and its balance restored.
    fn balance(&mut self, x: u32) -> u32 {
        self.update(x);
        let (l, r) = (self.child(x, false), self.child(x, true));
        let (hl, hr) = (self.height_of(l), self.height_of(r));
        if hl > hr + 1 {
            if self.height_of(self.child(l, false)) < self.height_of(self.child(l, true)) {
                let l = self.rotate(l, false);
                self.set_child(x, false, l);
            }
            return self.rotate(x, true);
        }
        if hr > hl + 1 {
            if self.height_of(self.child(r, true)) < self.height_of(self.child(r, false)) {
                let r = self.rotate(r, true);
                self.set_child(x, true, r);
            }
            return self.rotate(x, false);
        }
        x
    }

    /// Inserts `s` under `node`: the subtree's new root.
    fn insert_under(&mut self, node: u32, s: u32) -> Result<u32, Sweep> {
        if node == NIL {
            self.set_child(s, false, NIL);
            self.set_child(s, true, NIL);
            self.update(s);
            return Ok(s);
        }
        let right = match self.side(s, node) {
            Side::Meets => return Err(Sweep::Meets),
            Side::Below => false,
            Side::Above => true,
        };
        let c = self.insert_under(self.child(node, right), s)?;
        self.set_child(node, right, c);
        Ok(self.balance(node))
    }

    /// The subtree under `node` without its first node: (that node, the
    /// new root).
    fn remove_first(&mut self, node: u32) -> (u32, u32) {
        let l = self.child(node, false);
        if l == NIL {
            return (node, self.child(node, true));
        }
        let (first, l) = self.remove_first(l);
        self.set_child(node, false, l);
        (first, self.balance(node))
    }

    /// Removes `s` from under `node`: the subtree's new root.
    fn remove_under(&mut self, node: u32, s: u32) -> Result<u32, Sweep> {
        if node == NIL {
            return Err(Sweep::Undecided);
        }
        if node == s {
            let (l, r) = (self.child(s, false), self.child(s, true));
            if l == NIL {
                return Ok(r);
            }
            if r == NIL {
                return Ok(l);
            }
            let (next, r) = self.remove_first(r);
            self.set_child(next, false, l);
            self.set_child(next, true, r);
            return Ok(self.balance(next));
        }
        let right = match self.side(s, node) {
            Side::Meets => return Err(Sweep::Meets),
            Side::Below => false,
            Side::Above => true,
        };
        let c = self.remove_under(self.child(node, right), s)?;
        self.set_child(node, right, c);
        Ok(self.balance(node))
    }

    /// The edges just below and just above `s` in the tree.
    fn around(&mut self, s: u32) -> Result<(u32, u32), Sweep> {
        let (mut below, mut above) = (NIL, NIL);
        let mut node = self.root;
        while node != s {
            if node == NIL {
                return Err(Sweep::Undecided);
            }
            match self.side(s, node) {
                Side::Meets => return Err(Sweep::Meets),
                Side::Below => {
                    above = node;
                    node = self.child(node, false);
                }
                Side::Above => {
                    below = node;
                    node = self.child(node, true);
                }
            }
        }
        for (right, slot) in [(false, &mut below), (true, &mut above)] {
            let mut x = self.child(s, right);
            if x != NIL {
                while self.child(x, !right) != NIL {
                    x = self.child(x, !right);
                }
                *slot = x;
            }
        }
        Ok((below, above))
    }

    fn insert(&mut self, s: u32) -> Result<(), Sweep> {
        self.root = self.insert_under(self.root, s)?;
        let (below, above) = self.around(s)?;
        if self.meet_noted(s, below) || self.meet_noted(s, above) {
            return Err(Sweep::Meets);
        }
        Ok(())
    }

    fn remove(&mut self, s: u32) -> Result<(), Sweep> {
        let (below, above) = self.around(s)?;
        self.root = self.remove_under(self.root, s)?;
        if self.meet_noted(below, above) {
            return Err(Sweep::Meets);
        }
        Ok(())
    }
}

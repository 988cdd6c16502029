//! A bounding-volume hierarchy over occluders, built once into a buffer
//! of the caller's, so that a query costs in proportion to the occluders
//! near its box rather than to how many there are.

use crate::error::{Argument, Error, LocatedError};
use crate::occluded::Occluders;
use crate::vec3::Vec3;

/// One node of an [`OccluderTree`]: a bounding box and either two
/// children or one occluder. Opaque; `TreeNode::EMPTY` fills a buffer.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct TreeNode {
    lo: Vec3,
    hi: Vec3,
    /// A leaf's occluder index, or an inner node's first child.
    a: u32,
    /// `LEAF` for a leaf, else an inner node's second child.
    b: u32,
}

const LEAF: u32 = u32::MAX;

/// The deepest a query's stack goes: splits within the middle third give
/// depth below `1.71 log₂ N + 2`, below 64 for any `N ≤ 2³¹`.
const STACK: usize = 64;

impl TreeNode {
    /// A blank node, to fill the buffer before [`OccluderTree::build`].
    pub const EMPTY: TreeNode = TreeNode {
        lo: Vec3::ZERO,
        hi: Vec3::ZERO,
        a: 0,
        b: LEAF,
    };

    #[inline]
    fn centre(&self, axis: usize) -> f32 {
        match axis {
            0 => self.lo.x + self.hi.x,
            1 => self.lo.y + self.hi.y,
            _ => self.lo.z + self.hi.z,
        }
    }

    #[inline]
    fn misses(&self, lo: Vec3, hi: Vec3) -> bool {
        self.hi.x < lo.x
            || self.hi.y < lo.y
            || self.hi.z < lo.z
            || self.lo.x > hi.x
            || self.lo.y > hi.y
            || self.lo.z > hi.z
    }
}

/// A bounding-volume hierarchy over a slice of occluders (any
/// `P: AsRef<[Vec3]>`), in a node buffer of the caller's: no allocation.
///
/// ```text
/// nodes needed = 2 N − 1  (N ≥ 1 occluders),   32 bytes each
/// build: O(N log N) (the best of 9 splits per node by surface-area cost)
/// query: the nodes whose boxes overlap the query box, O(log N + k)
/// ```
///
/// Pass it wherever an [`Occluders`] is taken:
/// [`point_to_polygon_occluded_by`](crate::point_to_polygon_occluded_by),
/// [`Obstruction`](crate::Obstruction).
///
/// # Example
///
/// ```
/// use formfactor::{OccluderTree, TreeNode, Vec3, point_to_polygon, point_to_polygon_occluded_by};
/// let v = Vec3::new;
/// let panel = [v(-0.5, -0.5, 2.0), v(-0.5, 0.5, 2.0), v(0.5, 0.5, 2.0), v(0.5, -0.5, 2.0)];
/// // Plates far from the view, and one over the receiver.
/// let mut plates: Vec<[Vec3; 3]> = (0..100)
///     .map(|i| { let x = 5.0 + i as f32; [v(x, 0.0, 1.0), v(x + 0.5, 0.0, 1.0), v(x, 0.5, 1.0)] })
///     .collect();
/// plates.push([v(-0.1, -0.1, 1.0), v(0.1, -0.1, 1.0), v(0.0, 0.1, 1.0)]);
/// let mut nodes = vec![TreeNode::EMPTY; OccluderTree::<[Vec3; 3]>::nodes_for(plates.len())];
/// let tree = OccluderTree::build(&plates, &mut nodes)?;
/// let open = point_to_polygon(Vec3::ZERO, Vec3::Z, &panel)?;
/// let f = point_to_polygon_occluded_by(Vec3::ZERO, Vec3::Z, &panel, &tree)?;
/// assert!(f < open);
/// # Ok::<(), formfactor::Error>(())
/// ```
#[derive(Clone, Copy, Debug)]
pub struct OccluderTree<'a, P> {
    occluders: &'a [P],
    nodes: &'a [TreeNode],
}

impl<'a, P: AsRef<[Vec3]>> OccluderTree<'a, P> {
    /// The node count [`build`](Self::build) needs for `count` occluders:
    /// `2 count − 1` (0 for none).
    #[must_use]
    pub const fn nodes_for(count: usize) -> usize {
        count.saturating_mul(2).saturating_sub(1)
    }

    /// Builds the hierarchy over `occluders` into `nodes`.
    ///
    /// # Errors
    ///
    /// A [`LocatedError`]: [`Error::LengthMismatch`] ([`Argument::Nodes`])
    /// when `nodes` has fewer than
    /// [`nodes_for`](Self::nodes_for)`(occluders.len())` entries;
    /// [`Error::ShadowCapacity`] ([`Argument::Occluders`], no index) for
    /// more than `2³¹` occluders; [`Error::TooFewVertices`] and
    /// [`Error::NonFinite`] for the first invalid occluder, with its index
    /// (the others' checks wait for a query in view).
    pub fn build(occluders: &'a [P], nodes: &'a mut [TreeNode]) -> Result<Self, LocatedError> {
        let count = occluders.len();
        let needed = Self::nodes_for(count);
        if nodes.len() < needed {
            return Err(LocatedError::whole(Error::LengthMismatch, Argument::Nodes));
        }
        if count > (1 << 31) {
            return Err(LocatedError::whole(
                Error::ShadowCapacity,
                Argument::Occluders,
            ));
        }
        let nodes = nodes.get_mut(..needed).unwrap_or(&mut []);
        let inner = count.saturating_sub(1);
        // Leaves after the inner nodes, one per occluder.
        for (i, (o, leaf)) in occluders
            .iter()
            .zip(nodes.iter_mut().skip(inner))
            .enumerate()
        {
            let o = o.as_ref();
            let bad = |e| LocatedError::at(e, Argument::Occluders, i);
            let Some(&first) = o.first() else {
                return Err(bad(Error::TooFewVertices));
            };
            if o.len() < 3 {
                return Err(bad(Error::TooFewVertices));
            }
            let (mut lo, mut hi) = (first, first);
            for &v in o {
                if !v.is_finite() {
                    return Err(bad(Error::NonFinite));
                }
                lo = Vec3::new(lo.x.min(v.x), lo.y.min(v.y), lo.z.min(v.z));
                hi = Vec3::new(hi.x.max(v.x), hi.y.max(v.y), hi.z.max(v.z));
            }
            *leaf = TreeNode {
                lo,
                hi,
                a: i as u32,
                b: LEAF,
            };
        }
        if count > 1 {
            let (inners, leaves) = nodes.split_at_mut(inner);
            let mut next = 0_usize;
            build_range(inners, leaves, inner, 0, count, &mut next);
        }
        Ok(OccluderTree { occluders, nodes })
    }

    /// The occluders.
    #[must_use]
    pub fn occluders(&self) -> &'a [P] {
        self.occluders
    }
}

/// Builds the subtree over `leaves[a..b]` (`b − a ≥ 1`), returning its
/// node index (leaves are numbered after the `inner` inner nodes).
fn build_range(
    inners: &mut [TreeNode],
    leaves: &mut [TreeNode],
    inner: usize,
    a: usize,
    b: usize,
    next: &mut usize,
) -> u32 {
    if b <= a + 1 {
        return (inner + a) as u32;
    }
    let here = *next;
    *next += 1;
    let part = leaves.get_mut(a..b).unwrap_or(&mut []);
    // The split (the median or a third either side of it, on each axis)
    // of the smallest surface-area cost `Σ area(half box) · count`:
    // tighter nodes, fewer overlaps with a query. Splits stay within the
    // middle third, so the depth stays below `1.71 log₂ N` (< 64).
    let len = part.len();
    let mut best = (f32::INFINITY, 0_usize, len / 2);
    for axis in 0..3 {
        for at in [len / 2, len / 3, len - len / 3] {
            if at == 0 || at >= len {
                continue;
            }
            part.select_nth_unstable_by(at, |p, q| p.centre(axis).total_cmp(&q.centre(axis)));
            let (l, r) = part.split_at(at);
            let cost = surface(l) * at as f32 + surface(r) * (len - at) as f32;
            if cost < best.0 {
                best = (cost, axis, at);
            }
        }
    }
    let (_, axis, mid) = best;
    if mid > 0 && mid < len {
        part.select_nth_unstable_by(mid, |p, q| p.centre(axis).total_cmp(&q.centre(axis)));
    }
    let left = build_range(inners, leaves, inner, a, a + mid, next);
    let right = build_range(inners, leaves, inner, a + mid, b, next);
    let bounds = |k: u32| -> (Vec3, Vec3) {
        let k = k as usize;
        let n = if k < inner {
            inners.get(k)
        } else {
            leaves.get(k - inner)
        };
        n.map_or((Vec3::ZERO, Vec3::ZERO), |n| (n.lo, n.hi))
    };
    let ((l0, l1), (r0, r1)) = (bounds(left), bounds(right));
    if let Some(node) = inners.get_mut(here) {
        *node = TreeNode {
            lo: Vec3::new(l0.x.min(r0.x), l0.y.min(r0.y), l0.z.min(r0.z)),
            hi: Vec3::new(l1.x.max(r1.x), l1.y.max(r1.y), l1.z.max(r1.z)),
            a: left,
            b: right,
        };
    }
    here as u32
}

/// The surface area of the box around some nodes.
fn surface(nodes: &[TreeNode]) -> f32 {
    let Some(first) = nodes.first() else {
        return 0.0;
    };
    let (mut lo, mut hi) = (first.lo, first.hi);
    for n in nodes {
        lo = Vec3::new(lo.x.min(n.lo.x), lo.y.min(n.lo.y), lo.z.min(n.lo.z));
        hi = Vec3::new(hi.x.max(n.hi.x), hi.y.max(n.hi.y), hi.z.max(n.hi.z));
    }
    let d = hi - lo;
    d.x * d.y + d.y * d.z + d.z * d.x
}

impl<P: AsRef<[Vec3]>> Occluders for OccluderTree<'_, P> {
    fn visit_near<F: FnMut(&[Vec3]) -> Result<bool, Error>>(
        &self,
        lo: Vec3,
        hi: Vec3,
        mut visit: F,
    ) -> Result<(), Error> {
        if self.nodes.is_empty() {
            return Ok(());
        }
        // Children are tested before they are pushed: only nodes whose
        // boxes overlap the query are ever on the stack.
        let mut stack = [0_u32; STACK];
        let mut depth = match self.nodes.first() {
            Some(root) if !root.misses(lo, hi) => 1_usize,
            _ => 0,
        };
        while let Some(k) = depth.checked_sub(1) {
            depth = k;
            let Some(&i) = stack.get(k) else { break };
            let Some(node) = self.nodes.get(i as usize) else {
                continue;
            };
            if node.b == LEAF {
                if let Some(o) = self.occluders.get(node.a as usize)
                    && visit(o.as_ref())?
                {
                    return Ok(());
                }
                continue;
            }
            for child in [node.b, node.a] {
                let near = self
                    .nodes
                    .get(child as usize)
                    .is_some_and(|c| !c.misses(lo, hi));
                if near && let Some(slot) = stack.get_mut(depth) {
                    *slot = child;
                    depth += 1;
                }
            }
        }
        Ok(())
    }

    fn index_of(&self, occluder: &[Vec3]) -> Option<usize> {
        self.occluders.index_of(occluder)
    }
}

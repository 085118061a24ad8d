//! A bounding-box tree over the edges of a polygon, so that the validity
//! checks look only at edges whose boxes overlap instead of at every pair
//! (or every pair that overlaps along x, which long edges stacked in y
//! make quadratic: 10 rings of 10,000 vertices took 37 s).
//!
//! The tree is built by splitting the boxes' centres at the median of
//! their wider spread, so it follows the data however unevenly it is
//! spread; a query for a box reports every stored box that overlaps it
//! (closed intervals, the same test the checks used before), each once.

use super::Bbox;

/// Boxes per leaf.
const LEAF: usize = 8;

/// One node: the box around its items, and either its children or (a
/// leaf) the range `items[start..end]`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Node {
    bbox: Bbox,
    start: usize,
    end: usize,
    children: Option<(usize, usize)>,
}

/// A static tree over a list of boxes.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct BoxTree {
    boxes: Vec<Bbox>,
    items: Vec<usize>,
    nodes: Vec<Node>,
}

/// True if the closed boxes share a point.
#[inline]
pub(super) fn overlap(a: &Bbox, b: &Bbox) -> bool {
    a.x[0] <= b.x[1] && b.x[0] <= a.x[1] && a.y[0] <= b.y[1] && b.y[0] <= a.y[1]
}

/// The box of the segment `a`-`b`.
#[inline]
pub(super) fn segment_box(a: [f64; 2], b: [f64; 2]) -> Bbox {
    Bbox {
        x: [a[0].min(b[0]), a[0].max(b[0])],
        y: [a[1].min(b[1]), a[1].max(b[1])],
    }
}

impl BoxTree {
    /// The tree over `boxes` (finite coordinates), each reported by its
    /// index in `boxes`.
    pub(super) fn new(boxes: Vec<Bbox>) -> BoxTree {
        let mut tree = BoxTree {
            items: (0..boxes.len()).collect(),
            boxes,
            nodes: Vec::new(),
        };
        if !tree.items.is_empty() {
            tree.build(0, tree.items.len());
        }
        tree
    }

    /// Build the node over `items[start..end]`, children first; its index.
    fn build(&mut self, start: usize, end: usize) -> usize {
        let mut bbox = self.boxes[self.items[start]];
        let (mut cx, mut cy) = (
            [f64::INFINITY, f64::NEG_INFINITY],
            [f64::INFINITY, f64::NEG_INFINITY],
        );
        for &i in &self.items[start..end] {
            let b = &self.boxes[i];
            bbox.x = [bbox.x[0].min(b.x[0]), bbox.x[1].max(b.x[1])];
            bbox.y = [bbox.y[0].min(b.y[0]), bbox.y[1].max(b.y[1])];
            let c = centre(b);
            cx = [cx[0].min(c[0]), cx[1].max(c[0])];
            cy = [cy[0].min(c[1]), cy[1].max(c[1])];
        }
        let children = if end - start <= LEAF {
            None
        } else {
            let axis = usize::from(cy[1] - cy[0] > cx[1] - cx[0]);
            let mid = start + (end - start) / 2;
            let boxes = &self.boxes;
            self.items[start..end].select_nth_unstable_by(mid - start, |&i, &j| {
                centre(&boxes[i])[axis]
                    .total_cmp(&centre(&boxes[j])[axis])
                    .then(i.cmp(&j))
            });
            Some((self.build(start, mid), self.build(mid, end)))
        };
        self.nodes.push(Node {
            bbox,
            start,
            end,
            children,
        });
        self.nodes.len() - 1
    }

    /// Call `visit` with the index of every box that overlaps `q`; returns
    /// how many boxes (of nodes and of items) were tested, the work done.
    pub(super) fn query(&self, q: &Bbox, mut visit: impl FnMut(usize)) -> usize {
        let Some(root) = self.nodes.len().checked_sub(1) else {
            return 0;
        };
        let mut tested = 0;
        let mut stack = vec![root];
        while let Some(n) = stack.pop() {
            let node = &self.nodes[n];
            tested += 1;
            if !overlap(&node.bbox, q) {
                continue;
            }
            match node.children {
                Some((l, r)) => stack.extend([r, l]),
                None => {
                    for &i in &self.items[node.start..node.end] {
                        tested += 1;
                        if overlap(&self.boxes[i], q) {
                            visit(i);
                        }
                    }
                }
            }
        }
        tested
    }
}

#[inline]
fn centre(b: &Bbox) -> [f64; 2] {
    [0.5 * b.x[0] + 0.5 * b.x[1], 0.5 * b.y[0] + 0.5 * b.y[1]]
}

/// Squared distance from `p` to the box (0 inside it).
#[inline]
fn point_box_squared(p: [f64; 2], b: &Bbox) -> f64 {
    let dx = (b.x[0] - p[0]).max(p[0] - b.x[1]).max(0.0);
    let dy = (b.y[0] - p[1]).max(p[1] - b.y[1]).max(0.0);
    dx * dx + dy * dy
}

/// True if the segment `p`-`q` meets the box (Liang-Barsky clipping).
fn segment_meets_box(p: [f64; 2], q: [f64; 2], b: &Bbox) -> bool {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (axis, [lo, hi]) in [(0, b.x), (1, b.y)] {
        let d = q[axis] - p[axis];
        if d == 0.0 {
            if p[axis] < lo || p[axis] > hi {
                return false;
            }
        } else {
            let (ta, tb) = ((lo - p[axis]) / d, (hi - p[axis]) / d);
            t0 = t0.max(ta.min(tb));
            t1 = t1.min(ta.max(tb));
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// A lower bound of the distance from the segment `p`-`q` to anything in
/// the box `b`, never above it by more than rounding: 0 if the segment
/// meets the box grown by `slack`, else the least distance from an end of
/// the segment to the box or from a corner of the box to the segment
/// (two disjoint convex sets are nearest at a vertex of one).
fn segment_box_distance(p: [f64; 2], q: [f64; 2], b: &Bbox, slack: f64) -> f64 {
    let grown = Bbox {
        x: [b.x[0] - slack, b.x[1] + slack],
        y: [b.y[0] - slack, b.y[1] + slack],
    };
    if segment_meets_box(p, q, &grown) {
        return 0.0;
    }
    let corners = [
        [b.x[0], b.y[0]],
        [b.x[1], b.y[0]],
        [b.x[0], b.y[1]],
        [b.x[1], b.y[1]],
    ];
    corners
        .iter()
        .map(|&c| super::distance_to_segment_squared(c, p, q))
        .fold(
            point_box_squared(p, b).min(point_box_squared(q, b)),
            f64::min,
        )
        .sqrt()
}

/// The edges of one polygon (all its rings) in a [`BoxTree`], so that its
/// gap to a segment and its test of a point need not ask every edge. Both
/// give what the brute-force [`super::Zone::gap`] and
/// [`super::Zone::contains`] give, to the bit: the same terms, computed
/// the same way, of every edge that could matter.
#[derive(Debug, Clone, PartialEq)]
pub struct PolygonIndex {
    tree: BoxTree,
    /// Each edge: its ring and its ends, in the ring's order.
    edges: Vec<(usize, [f64; 2], [f64; 2])>,
    rings: usize,
    /// The largest coordinate, which sets the rounding a pruned edge must
    /// clear.
    scale: f64,
}

impl PolygonIndex {
    pub fn new(rings: &[Vec<[f64; 2]>]) -> PolygonIndex {
        let edges: Vec<(usize, [f64; 2], [f64; 2])> = rings
            .iter()
            .enumerate()
            .flat_map(|(r, ring)| ring.windows(2).map(move |w| (r, w[0], w[1])))
            .collect();
        let scale = edges
            .iter()
            .flat_map(|e| [e.1[0].abs(), e.1[1].abs()])
            .fold(0.0, f64::max);
        PolygonIndex {
            tree: BoxTree::new(edges.iter().map(|e| segment_box(e.1, e.2)).collect()),
            edges,
            rings: rings.len(),
            scale,
        }
    }

    /// The least squared distance from the segment `p`-`q` to an edge, as
    /// [`super::segment_distance_squared`] gives it, or 0 at the first
    /// edge at 0. A node is skipped only when its box is farther than the
    /// best so far by a margin a million times the rounding of either
    /// distance, so no edge it holds could have come out nearer.
    fn nearest_squared(&self, p: [f64; 2], q: [f64; 2]) -> f64 {
        let Some(root) = self.tree.nodes.len().checked_sub(1) else {
            return f64::INFINITY;
        };
        let scale = self
            .scale
            .max(p[0].abs())
            .max(p[1].abs())
            .max(q[0].abs())
            .max(q[1].abs());
        let slack = 1e-9 * (1.0 + scale);
        let lower = |n: usize| segment_box_distance(p, q, &self.tree.nodes[n].bbox, slack);
        let mut best = f64::INFINITY;
        let mut stack = vec![(root, lower(root))];
        while let Some((n, bound)) = stack.pop() {
            if bound > best.sqrt() + slack {
                continue;
            }
            let node = self.tree.nodes[n];
            match node.children {
                Some((l, r)) => {
                    let (dl, dr) = (lower(l), lower(r));
                    // The nearer child on top, looked at first.
                    if dl <= dr {
                        stack.extend([(r, dr), (l, dl)]);
                    } else {
                        stack.extend([(l, dl), (r, dr)]);
                    }
                }
                None => {
                    for &i in &self.tree.items[node.start..node.end] {
                        let (_, a, b) = self.edges[i];
                        let d2 = super::segment_distance_squared(p, q, a, b);
                        if d2 == 0.0 {
                            return 0.0;
                        }
                        best = best.min(d2);
                    }
                }
            }
        }
        best
    }

    /// [`super::Zone::contains`]: the even-odd count of each ring over the
    /// edges that straddle `y`, which are among those whose boxes meet the
    /// line at `y`; inside the outer ring and in no hole.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        let mut inside = vec![false; self.rings];
        let line = Bbox {
            x: [f64::NEG_INFINITY, f64::INFINITY],
            y: [y, y],
        };
        self.tree.query(&line, |i| {
            let (r, a, b) = self.edges[i];
            if (a[1] > y) != (b[1] > y) {
                let xi = a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
                if x < xi {
                    inside[r] = !inside[r];
                }
            }
        });
        match inside.split_first() {
            Some((&outer, holes)) => outer && !holes.iter().any(|&h| h),
            None => false,
        }
    }

    /// [`super::Zone::gap`] of the polygon to the segment `a`-`b`.
    pub fn gap(&self, a: [f64; 3], b: [f64; 3]) -> f64 {
        let (p, q) = ([a[0], a[1]], [b[0], b[1]]);
        let best = self.nearest_squared(p, q);
        if best == 0.0 || self.contains(p[0], p[1]) {
            0.0
        } else {
            best.sqrt()
        }
    }
}

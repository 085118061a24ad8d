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
#[derive(Debug, Clone, Copy)]
struct Node {
    bbox: Bbox,
    start: usize,
    end: usize,
    children: Option<(usize, usize)>,
}

/// A static tree over a list of boxes.
#[derive(Debug, Clone)]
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
        let (mut cx, mut cy) = ([f64::INFINITY, f64::NEG_INFINITY], [f64::INFINITY, f64::NEG_INFINITY]);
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

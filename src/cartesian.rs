//! The Cartesian waypoint encoding of the paper's eq. (pathX), used by the
//! baselines: a decision vector is the `n` interior nodes themselves, laid
//! out as `[x_1, y_1, h_1, x_2, ...]`, each within the map and the altitude
//! band. Decoding is a copy; every vector inside the bounds is a valid set of
//! nodes, so what makes a path infeasible is only F1..F4.
//!
//! Initial positions ([`Encoding::arrange`]) are drawn uniformly in the box
//! and their nodes then put in order of their projection on the start-goal
//! line. Unordered uniform nodes zigzag across the map: on the Christmas
//! Island scenarios only about 1 in 10,000 such paths misses every threat,
//! against about 1 in 200 once ordered, so without it most baselines never
//! see a feasible path to start from.

use crate::path::{Bounds, Encoding, Point};

/// Nodes `(x, y, h)` directly as decision variables.
#[derive(Debug, Clone)]
pub struct CartesianEncoding {
    start: Point,
    /// Horizontal direction from start to goal (not normalised).
    direction: [f64; 2],
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl CartesianEncoding {
    /// `n` nodes between `start` and `goal`, each in `bounds` (map x, map y,
    /// altitude band).
    pub fn new(start: Point, goal: Point, n: usize, bounds: Bounds) -> Self {
        let lower = (0..n)
            .flat_map(|_| [bounds.x[0], bounds.y[0], bounds.h[0]])
            .collect();
        let upper = (0..n)
            .flat_map(|_| [bounds.x[1], bounds.y[1], bounds.h[1]])
            .collect();
        CartesianEncoding {
            start,
            direction: [goal[0] - start[0], goal[1] - start[1]],
            lower,
            upper,
        }
    }

    /// Where along the start-goal line a node `(x, y, ..)` projects.
    fn along(&self, node: &[f64]) -> f64 {
        (node[0] - self.start[0]) * self.direction[0]
            + (node[1] - self.start[1]) * self.direction[1]
    }
}

impl Encoding for CartesianEncoding {
    fn name(&self) -> &'static str {
        "cartesian"
    }
    fn lower(&self) -> &[f64] {
        &self.lower
    }
    fn upper(&self) -> &[f64] {
        &self.upper
    }
    fn nodes(&self) -> usize {
        self.lower.len() / 3
    }
    fn decode(&self, x: &[f64], out: &mut [Point]) {
        for (node, c) in out.iter_mut().zip(x.chunks_exact(3)) {
            *node = [c[0], c[1], c[2]];
        }
    }

    /// Order the nodes along the start-goal line.
    fn arrange(&self, x: &mut [f64]) {
        let mut nodes: Vec<[f64; 3]> = x.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        nodes.sort_by(|a, b| self.along(a).total_cmp(&self.along(b)));
        for (c, n) in x.chunks_exact_mut(3).zip(nodes) {
            c.copy_from_slice(&n);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_to_the_variables_and_bounds_are_the_box() {
        let b = Bounds {
            x: [1.0, 10.0],
            y: [2.0, 20.0],
            h: [100.0, 200.0],
        };
        let e = CartesianEncoding::new([1.0, 2.0, 150.0], [10.0, 20.0, 150.0], 2, b);
        assert_eq!(e.lower(), &[1.0, 2.0, 100.0, 1.0, 2.0, 100.0]);
        assert_eq!(e.upper(), &[10.0, 20.0, 200.0, 10.0, 20.0, 200.0]);
        assert_eq!(e.nodes(), 2);
        let mut out = [[0.0; 3]; 2];
        e.decode(&[3.0, 4.0, 150.0, 5.0, 6.0, 160.0], &mut out);
        assert_eq!(out, [[3.0, 4.0, 150.0], [5.0, 6.0, 160.0]]);
    }

    #[test]
    fn arrange_orders_nodes_along_the_start_goal_line() {
        let b = Bounds {
            x: [0.0, 10.0],
            y: [0.0, 10.0],
            h: [0.0, 10.0],
        };
        // Start (0, 0) to goal (10, 0): order by x; y and h travel with their node.
        let e = CartesianEncoding::new([0.0, 0.0, 5.0], [10.0, 0.0, 5.0], 3, b);
        let mut x = [7.0, 1.0, 2.0, 3.0, 9.0, 4.0, 5.0, 5.0, 6.0];
        e.arrange(&mut x);
        assert_eq!(x, [3.0, 9.0, 4.0, 5.0, 5.0, 6.0, 7.0, 1.0, 2.0]);
    }
}

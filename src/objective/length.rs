//! F1, path length (eq. F1): how much longer the path is than the straight
//! line from start to goal; inf if a segment is shorter than `r_min`.

use super::{Inputs, Objective, norm, sub};

/// F1, the path-length objective.
pub struct Length;

impl Objective for Length {
    fn key(&self) -> &'static str {
        "F1"
    }

    fn name(&self) -> &'static str {
        "length"
    }

    fn evaluate(&self, x: &Inputs) -> f64 {
        path_length_cost(x.abs, x.r_min)
    }
}

/// F1, eq. (F1): `1 - |P_{n+1} - P_0| / sum |P_{j+1} - P_j|`, inf if any
/// segment is shorter than `r_min`.
pub fn path_length_cost(abs: &[[f64; 3]], r_min: f64) -> f64 {
    let mut total = 0.0;
    for w in abs.windows(2) {
        let len = norm(sub(w[1], w[0]));
        if len < r_min {
            return f64::INFINITY;
        }
        total += len;
    }
    match (abs.first(), abs.last()) {
        (Some(&a), Some(&b)) if total > 0.0 => 1.0 - norm(sub(b, a)) / total,
        _ => 0.0,
    }
}

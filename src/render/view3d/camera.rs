//! The scene's geometry: frame coordinates to metres (`World`), the
//! orthographic camera, and the primitives (faces and line pieces) the
//! painter's algorithm sorts farthest first.

use super::{CAMERA_BEARING_DEG, CAMERA_ELEVATION_DEG};
use crate::render::Scene;
use plotters::prelude::*;

/// Frame coordinates to the scene's metres: east and north from the map's
/// south-west corner, height above the floor times the exaggeration.
pub(super) struct World {
    pub(super) x: [f64; 2],
    pub(super) y: [f64; 2],
    pub(super) scale: [f64; 2],
    pub(super) grid: bool,
    pub(super) floor: f64,
    pub(super) exaggeration: f64,
}

impl World {
    pub(super) fn point(&self, x: f64, y: f64, z: f64) -> [f64; 3] {
        let e = (x - self.x[0]) * self.scale[0];
        // Grid rows grow southwards.
        let n = if self.grid {
            (self.y[1] - y) * self.scale[1]
        } else {
            (y - self.y[0]) * self.scale[1]
        };
        [e, n, (z - self.floor) * self.exaggeration]
    }

    /// Map extent east and north, metres (never zero).
    pub(super) fn extent(&self) -> [f64; 2] {
        [
            ((self.x[1] - self.x[0]) * self.scale[0]).max(1e-9),
            ((self.y[1] - self.y[0]) * self.scale[1]).max(1e-9),
        ]
    }
}

/// The orthographic camera and the fit of the scene into the picture.
pub(super) struct Camera {
    pub(super) right: [f64; 3],
    pub(super) up: [f64; 3],
    /// Unit vector from the scene towards the camera: larger dot = nearer.
    pub(super) toward: [f64; 3],
    pub(super) k: f64,
    origin: (f64, f64),
}

pub(super) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl Camera {
    pub(super) fn new() -> Camera {
        let (b, e) = (
            CAMERA_BEARING_DEG.to_radians(),
            CAMERA_ELEVATION_DEG.to_radians(),
        );
        let toward = [b.sin() * e.cos(), b.cos() * e.cos(), e.sin()];
        let right = [-b.cos(), b.sin(), 0.0];
        // up = toward x right
        let up = [
            toward[1] * right[2] - toward[2] * right[1],
            toward[2] * right[0] - toward[0] * right[2],
            toward[0] * right[1] - toward[1] * right[0],
        ];
        Camera {
            right,
            up,
            toward,
            k: 1.0,
            origin: (0.0, 0.0),
        }
    }

    /// Screen position before the fit (y up).
    pub(super) fn raw(&self, p: [f64; 3]) -> (f64, f64) {
        (dot(p, self.right), dot(p, self.up))
    }

    /// Scale and place the scene so that `points` fill `area` (left, top,
    /// right, bottom, pixels), centred; returns their extent before the fit.
    pub(super) fn fit(&mut self, points: &[[f64; 3]], area: (f64, f64, f64, f64)) -> (f64, f64) {
        let (mut lo, mut hi) = (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for &p in points {
            let (u, v) = self.raw(p);
            lo = (lo.0.min(u), lo.1.min(v));
            hi = (hi.0.max(u), hi.1.max(v));
        }
        let span = ((hi.0 - lo.0).max(1e-12), (hi.1 - lo.1).max(1e-12));
        let (l, t, r, b) = area;
        self.k = ((r - l) / span.0).min((b - t) / span.1);
        let centre = ((lo.0 + hi.0) / 2.0, (lo.1 + hi.1) / 2.0);
        self.origin = (
            (l + r) / 2.0 - self.k * centre.0,
            (t + b) / 2.0 + self.k * centre.1,
        );
        span
    }

    pub(super) fn px(&self, p: [f64; 3]) -> (f64, f64) {
        let (u, v) = self.raw(p);
        (self.origin.0 + self.k * u, self.origin.1 - self.k * v)
    }

    pub(super) fn pixel(&self, p: [f64; 3]) -> (i32, i32) {
        let (x, y) = self.px(p);
        (round_px(x), round_px(y))
    }

    pub(super) fn depth(&self, p: [f64; 3]) -> f64 {
        dot(p, self.toward)
    }
}

pub(super) fn round_px(v: f64) -> i32 {
    v.round().clamp(-1e6, 1e6) as i32
}

/// What the painter draws.
pub(super) enum Shape {
    Polygon(Vec<(i32, i32)>, RGBAColor),
    Line(Vec<(i32, i32)>, RGBAColor, u32),
    Dot((i32, i32), i32, RGBAColor),
}

pub(super) struct Prim {
    pub(super) depth: f64,
    pub(super) shape: Shape,
}

/// The terrain mesh: `(nx + 1) x (ny + 1)` node heights (absolute metres).
pub(super) struct Mesh {
    pub(super) nx: usize,
    pub(super) ny: usize,
    pub(super) x: [f64; 2],
    pub(super) y: [f64; 2],
    pub(super) heights: Vec<f64>,
}

impl Mesh {
    /// Each node the mean of 3 x 3 ground samples a third of a quad apart,
    /// so the mesh does not alias the DEM.
    pub(super) fn new(s: &Scene, extent: [f64; 2], quads: usize) -> Mesh {
        let [x, y] = s.front.problem.map;
        let long = extent[0].max(extent[1]);
        let count = |e: f64| ((quads as f64 * e / long).round() as usize).clamp(1, quads);
        let (nx, ny) = (count(extent[0]), count(extent[1]));
        let (dx, dy) = ((x[1] - x[0]) / nx as f64, (y[1] - y[0]) / ny as f64);
        let mut heights = Vec::with_capacity((nx + 1) * (ny + 1));
        for j in 0..=ny {
            for i in 0..=nx {
                let (cx, cy) = (x[0] + i as f64 * dx, y[0] + j as f64 * dy);
                let mut sum = 0.0;
                for a in [-1.0, 0.0, 1.0] {
                    for b in [-1.0, 0.0, 1.0] {
                        let px = (cx + a * dx / 3.0).clamp(x[0], x[1]);
                        let py = (cy + b * dy / 3.0).clamp(y[0], y[1]);
                        sum += s.terrain.height_at(px, py);
                    }
                }
                heights.push(sum / 9.0);
            }
        }
        Mesh {
            nx,
            ny,
            x,
            y,
            heights,
        }
    }

    pub(super) fn node(&self, i: usize, j: usize) -> f64 {
        self.heights[j * (self.nx + 1) + i]
    }

    pub(super) fn node_xy(&self, i: usize, j: usize) -> (f64, f64) {
        (
            self.x[0] + (self.x[1] - self.x[0]) * i as f64 / self.nx as f64,
            self.y[0] + (self.y[1] - self.y[0]) * j as f64 / self.ny as f64,
        )
    }

    /// The mesh's surface at frame `(x, y)`, bilinear (clamped to the map).
    pub(super) fn height(&self, x: f64, y: f64) -> f64 {
        let fx = (x - self.x[0]) / (self.x[1] - self.x[0]) * self.nx as f64;
        let fy = (y - self.y[0]) / (self.y[1] - self.y[0]) * self.ny as f64;
        let fx = if fx.is_finite() {
            fx.clamp(0.0, self.nx as f64)
        } else {
            0.0
        };
        let fy = if fy.is_finite() {
            fy.clamp(0.0, self.ny as f64)
        } else {
            0.0
        };
        let (i, j) = (
            (fx as usize).min(self.nx - 1),
            (fy as usize).min(self.ny - 1),
        );
        let (a, b) = (fx - i as f64, fy - j as f64);
        (1.0 - b) * ((1.0 - a) * self.node(i, j) + a * self.node(i + 1, j))
            + b * ((1.0 - a) * self.node(i, j + 1) + a * self.node(i + 1, j + 1))
    }

    pub(super) fn range(&self) -> (f64, f64) {
        self.heights
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &h| {
                (lo.min(h), hi.max(h))
            })
    }
}

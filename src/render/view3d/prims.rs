//! The scene's primitives: the terrain mesh lit and coloured by height,
//! threat cylinders and no-fly zone walls as prisms, and the paths cut into
//! pieces that sort correctly among the faces.

use super::camera::{Prim, Shape, dot, round_px};
use super::{Layout, OTHERS, PATH_PIECE_BUDGET, PICKED, SEA, THREAT, ZONE, grown, light_factor};
use crate::problem::Terrain;
use crate::render::{FLAT_SHADE, Scene, rgb, terrain_rgb};
use crate::zones::Zone;
use plotters::prelude::*;

/// The colour of ground at `h` (absolute) lit by `factor`.
fn ground_colour(s: &Scene, h: f64, (lo, hi): (f64, f64), factor: f64) -> RGBColor {
    match s.terrain {
        Terrain::Flat(_) => rgb(terrain_rgb(FLAT_SHADE), factor),
        Terrain::Dem(_) | Terrain::Raster(_) if h <= 0.0 => SEA,
        Terrain::Dem(_) | Terrain::Raster(_) => rgb(terrain_rgb((h - lo) / (hi - lo)), factor),
    }
}

/// The scene point of mesh node `(i, j)`.
fn mesh_point(l: &Layout, i: usize, j: usize) -> [f64; 3] {
    let m = &l.mesh;
    let (x, y) = m.node_xy(i, j);
    l.world.point(x, y, m.node(i, j))
}

/// The centre of the quad `q`, the mean of its corners.
fn quad_centre(q: &[[f64; 3]; 4]) -> [f64; 3] {
    std::array::from_fn(|k| q.iter().map(|p| p[k]).sum::<f64>() / 4.0)
}

/// Terrain faces and the two walls of the block that face the camera.
pub(super) fn terrain_prims(s: &Scene, l: &Layout, out: &mut Vec<Prim>) {
    terrain_faces(s, l, out);
    // The block's sides on the camera's side: the map's edges where the
    // outward normal points towards the camera.
    let m = &l.mesh;
    // Which frame row is south: grid rows grow southwards.
    let (south, north) = if l.world.grid { (m.ny, 0) } else { (0, m.ny) };
    block_side(l, [(0, south), (m.nx, south)], [0.0, -1.0, 0.0], out);
    block_side(l, [(0, north), (m.nx, north)], [0.0, 1.0, 0.0], out);
    block_side(l, [(0, 0), (0, m.ny)], [-1.0, 0.0, 0.0], out);
    block_side(l, [(m.nx, 0), (m.nx, m.ny)], [1.0, 0.0, 0.0], out);
}

/// One lit quad per mesh cell, coloured by its mean height.
fn terrain_faces(s: &Scene, l: &Layout, out: &mut Vec<Prim>) {
    let m = &l.mesh;
    let node = |i: usize, j: usize| mesh_point(l, i, j);
    for j in 0..m.ny {
        for i in 0..m.nx {
            let q = [
                node(i, j),
                node(i + 1, j),
                node(i + 1, j + 1),
                node(i, j + 1),
            ];
            let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
            let (d1, d2) = (sub(q[2], q[0]), sub(q[3], q[1]));
            let n = [
                d1[1] * d2[2] - d1[2] * d2[1],
                d1[2] * d2[0] - d1[0] * d2[2],
                d1[0] * d2[1] - d1[1] * d2[0],
            ];
            let h =
                (m.node(i, j) + m.node(i + 1, j) + m.node(i + 1, j + 1) + m.node(i, j + 1)) / 4.0;
            let colour = ground_colour(s, h, l.colour_range, light_factor(n));
            let pts: Vec<(f64, f64)> = q.iter().map(|&p| l.cam.px(p)).collect();
            out.push(Prim {
                depth: l.cam.depth(quad_centre(&q)),
                shape: Shape::Polygon(grown(&pts, 0.6), colour.to_rgba()),
            });
        }
    }
}

/// The block's wall under the mesh edge from node `ends[0]` to `ends[1]`
/// (a row or a column), one quad per cell, if its `outward` normal faces
/// the camera; shaded by how squarely it does.
fn block_side(l: &Layout, ends: [(usize, usize); 2], outward: [f64; 3], out: &mut Vec<Prim>) {
    let wall = RGBColor(150, 130, 105);
    let facing = dot(outward, l.cam.toward);
    if facing <= 0.0 {
        return;
    }
    let [(i0, j0), (i1, j1)] = ends;
    let steps = (i1.abs_diff(i0)).max(j1.abs_diff(j0));
    for k in 0..steps {
        let at = |k: usize| {
            let f = |a: usize, b: usize| {
                if b >= a { a + k } else { a - k }
            };
            (
                if i0 == i1 { i0 } else { f(i0, i1) },
                if j0 == j1 { j0 } else { f(j0, j1) },
            )
        };
        let (a, b) = (at(k), at(k + 1));
        let (pa, pb) = (mesh_point(l, a.0, a.1), mesh_point(l, b.0, b.1));
        let q = [pa, pb, [pb[0], pb[1], 0.0], [pa[0], pa[1], 0.0]];
        let pts: Vec<(f64, f64)> = q.iter().map(|&p| l.cam.px(p)).collect();
        out.push(Prim {
            depth: l.cam.depth(quad_centre(&q)),
            shape: Shape::Polygon(
                grown(&pts, 0.6),
                rgb(
                    [
                        f64::from(wall.0) / 255.0,
                        f64::from(wall.1) / 255.0,
                        f64::from(wall.2) / 255.0,
                    ],
                    0.55 + 0.45 * facing,
                )
                .to_rgba(),
            ),
        });
    }
}

/// How many sides a cylinder is drawn with: fewer when there are many.
fn cylinder_sides(count: usize) -> usize {
    match count {
        0..=50 => 72,
        51..=500 => 24,
        _ => 12,
    }
}

/// A vertical prism standing on the mesh up to the box's top, around the
/// ring `ring` of frame points (closed: last = first), in translucent
/// `colour`, its top and foot outlined. The walls are cut into runs of
/// edges that face the camera or away from it, each run one polygon
/// (no seams): a far run sorts at its farthest foot, so the terrain inside
/// is drawn over it, and a near run at its nearest foot, so it tints what
/// is inside and the terrain in front hides it.
fn prism(l: &Layout, ring: &[(f64, f64)], colour: RGBColor, out: &mut Vec<Prim>) {
    if ring.len() < 3 {
        return;
    }
    let p = Prism {
        foot: ring
            .iter()
            .map(|&(x, y)| l.world.point(x, y, l.mesh.height(x, y)))
            .collect(),
        head: ring
            .iter()
            .map(|&(x, y)| l.world.point(x, y, l.top))
            .collect(),
        colour,
    };
    let facing = p.facing(l);
    let edges = facing.len();
    // Start the runs where the facing changes, so none wraps around.
    let first = (0..edges)
        .find(|&k| facing[k] != facing[(k + edges - 1) % edges])
        .unwrap_or(0);
    let mut k = 0;
    while k < edges {
        let start = (first + k) % edges;
        let near = facing[start];
        let mut len = 0;
        while k + len < edges && facing[(first + k + len) % edges] == near {
            len += 1;
        }
        let idx: Vec<usize> = (0..=len).map(|m| (start + m) % edges).collect();
        p.run(l, &idx, near, out);
        k += len;
    }
    p.foot_line(l, out);
}

/// A prism's ring in the scene: on the terrain (`foot`) and at the box's
/// top (`head`), in its `colour`.
struct Prism {
    foot: Vec<[f64; 3]>,
    head: Vec<[f64; 3]>,
    colour: RGBColor,
}

impl Prism {
    /// Whether each wall (edge of the ring) faces the camera.
    fn facing(&self, l: &Layout) -> Vec<bool> {
        let foot = &self.foot;
        // Orientation in the scene's east-north plane (grid rows flip it).
        let area: f64 = foot
            .windows(2)
            .map(|w| w[0][0] * w[1][1] - w[1][0] * w[0][1])
            .sum();
        let sign = if area >= 0.0 { 1.0 } else { -1.0 };
        foot.windows(2)
            .map(|w| {
                let (dx, dy) = (w[1][0] - w[0][0], w[1][1] - w[0][1]);
                // Outward normal of a counter-clockwise ring: (dy, -dx).
                let n = [sign * dy, -sign * dx, 0.0];
                dot(n, l.cam.toward) > 0.0
            })
            .collect()
    }

    /// The run of walls through the ring points `idx`, all `near` (facing
    /// the camera) or all far: one polygon, its top edge and its two
    /// silhouette edges.
    fn run(&self, l: &Layout, idx: &[usize], near: bool, out: &mut Vec<Prim>) {
        let (foot, head, colour) = (&self.foot, &self.head, self.colour);
        let mut pts: Vec<(f64, f64)> = idx.iter().map(|&i| l.cam.px(head[i])).collect();
        pts.extend(idx.iter().rev().map(|&i| l.cam.px(foot[i])));
        let depths = idx.iter().map(|&i| l.cam.depth(foot[i]));
        let depth = if near {
            depths.fold(f64::NEG_INFINITY, f64::max)
        } else {
            depths.fold(f64::INFINITY, f64::min)
        };
        out.push(Prim {
            depth,
            shape: Shape::Polygon(
                pts.into_iter()
                    .map(|(x, y)| (round_px(x), round_px(y)))
                    .collect(),
                colour.mix(if near { 0.22 } else { 0.14 }),
            ),
        });
        out.push(Prim {
            depth,
            shape: Shape::Line(
                idx.iter().map(|&i| l.cam.pixel(head[i])).collect(),
                colour.mix(0.75),
                1,
            ),
        });
        // The silhouette edges where the facing turns.
        for i in [idx[0], idx[idx.len() - 1]] {
            out.push(Prim {
                depth,
                shape: Shape::Line(
                    vec![l.cam.pixel(foot[i]), l.cam.pixel(head[i])],
                    colour.mix(0.5),
                    1,
                ),
            });
        }
    }

    /// The foot, so the prism shows where it meets the terrain.
    fn foot_line(&self, l: &Layout, out: &mut Vec<Prim>) {
        for w in self.foot.windows(2) {
            out.push(Prim {
                depth: l.cam.depth(w[0]).max(l.cam.depth(w[1])) + ground_bias(l),
                shape: Shape::Line(
                    vec![l.cam.pixel(w[0]), l.cam.pixel(w[1])],
                    self.colour.mix(0.9),
                    2,
                ),
            });
        }
    }
}

/// The depth bias that puts a line lying on the terrain in front of the
/// quads it lies on (about one quad).
fn ground_bias(l: &Layout) -> f64 {
    let [e, n] = l.world.extent();
    (e / l.mesh.nx as f64).hypot(n / l.mesh.ny as f64)
}

/// A circle of frame radius `r` (scaled per axis) around frame `(x, y)`.
fn ring_of_circle(x: f64, y: f64, r: f64, sides: usize) -> Vec<(f64, f64)> {
    (0..=sides)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / sides as f64;
            (x + r * a.cos(), y + r * a.sin())
        })
        .collect()
}

/// Most pixels the translucent walls of all threats (and, apart, of all
/// zones) may fill: about 20 layers over the whole picture.
pub const WALL_FILL_BUDGET: f64 = 2e7;

/// Move `prims` into `out`; past [`WALL_FILL_BUDGET`] pixels of fill in
/// all, their walls are left unfilled (their outlines stay), so a crowd of
/// large cylinders costs its outlines, not its area many times over.
fn bounded_fill(mut prims: Vec<Prim>, out: &mut Vec<Prim>) {
    let area: f64 = prims
        .iter()
        .map(|p| match &p.shape {
            Shape::Polygon(pts, _) => {
                let twice: i64 = pts
                    .iter()
                    .zip(pts.iter().cycle().skip(1))
                    .map(|(a, b)| i64::from(a.0) * i64::from(b.1) - i64::from(b.0) * i64::from(a.1))
                    .sum();
                twice.unsigned_abs() as f64 / 2.0
            }
            _ => 0.0,
        })
        .sum();
    if area > WALL_FILL_BUDGET {
        prims.retain(|p| !matches!(p.shape, Shape::Polygon(..)));
    }
    out.append(&mut prims);
}

pub(super) fn threat_prims(s: &Scene, l: &Layout, out: &mut Vec<Prim>) {
    let p = &s.front.problem;
    let sides = cylinder_sides(p.threats.len());
    let mut walls = Vec::new();
    for t in &p.threats {
        prism(
            l,
            &ring_of_circle(t.x, t.y, t.radius, sides),
            THREAT,
            &mut walls,
        );
    }
    bounded_fill(walls, out);
}

/// Most zone wall edges in all; rings with more vertices are thinned.
const ZONE_EDGE_BUDGET: usize = 20_000;

pub(super) fn zone_prims(s: &Scene, l: &Layout, out: &mut Vec<Prim>) {
    let zones = &s.front.problem.zones;
    let sides = cylinder_sides(zones.len());
    let vertices: usize = zones.iter().map(|z| z.vertices()).sum();
    let stride = vertices.div_ceil(ZONE_EDGE_BUDGET).max(1);
    let mut walls = Vec::new();
    let out_all = out;
    let out = &mut walls;
    for zone in zones {
        match zone {
            Zone::Circle { x, y, radius, .. } => {
                prism(l, &ring_of_circle(*x, *y, *radius, sides), ZONE, out);
            }
            Zone::Polygon { rings, .. } => {
                for ring in rings {
                    let mut pts: Vec<(f64, f64)> =
                        ring.iter().step_by(stride).map(|v| (v[0], v[1])).collect();
                    if let (Some(first), Some(last)) = (ring.first(), pts.last())
                        && *last != (first[0], first[1])
                    {
                        pts.push((first[0], first[1]));
                    }
                    prism(l, &pts, ZONE, out);
                }
            }
        }
    }
    bounded_fill(walls, out_all);
}

/// The point a fraction `t` of the way from `a` to `b`.
fn lerp(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    std::array::from_fn(|k| a[k] + t * (b[k] - a[k]))
}

/// The scene length on the floor of the frame segment `a`-`b`.
fn flat_len(l: &Layout, a: [f64; 3], b: [f64; 3]) -> f64 {
    let [sx, sy] = l.world.scale;
    ((b[0] - a[0]) * sx).hypot((b[1] - a[1]) * sy)
}

/// The scene point of the frame point `w`.
fn scene_point(l: &Layout, w: [f64; 3]) -> [f64; 3] {
    l.world.point(w[0], w[1], w[2])
}

/// Each path as line pieces (about a quad long) for the depth sort; the
/// picked one bold, with its ground track and lines down to the ground
/// from its waypoints.
pub(super) fn path_prims(s: &Scene, l: &Layout, out: &mut Vec<Prim>) {
    let sols = &s.front.solutions;
    let piece = piece_length(s, l);
    for (i, sol) in sols.iter().enumerate() {
        path_pieces(l, &sol.waypoints, piece, i == s.picked, out);
    }
    if let Some(sol) = sols.get(s.picked) {
        drop_lines(l, &sol.waypoints, out);
    }
}

/// The length of a path piece: about a quad, longer if the pieces of all
/// the paths would pass [`PATH_PIECE_BUDGET`].
fn piece_length(s: &Scene, l: &Layout) -> f64 {
    let sols = &s.front.solutions;
    let segments: usize = sols
        .iter()
        .map(|x| x.waypoints.len().saturating_sub(1))
        .sum();
    let total: f64 = sols
        .iter()
        .flat_map(|x| x.waypoints.windows(2).map(|w| flat_len(l, w[0], w[1])))
        .sum();
    let budget = PATH_PIECE_BUDGET.saturating_sub(segments).max(1) as f64;
    (ground_bias(l) / 1.5).max(total / budget).max(1e-12)
}

/// The path through `waypoints` in pieces of about `piece`; the `picked`
/// one bold and with its ground track under each piece.
fn path_pieces(l: &Layout, waypoints: &[[f64; 3]], piece: f64, picked: bool, out: &mut Vec<Prim>) {
    let pieces_of = |len: f64| -> usize {
        let n = (len / piece).ceil();
        if n.is_finite() {
            (n as usize).clamp(1, 10_000)
        } else {
            1
        }
    };
    let (colour, width) = if picked {
        (PICKED.to_rgba(), 4)
    } else {
        (OTHERS.mix(0.55), 1)
    };
    for w in waypoints.windows(2) {
        let n = pieces_of(flat_len(l, w[0], w[1]));
        for k in 0..n {
            let a = lerp(w[0], w[1], k as f64 / n as f64);
            let b = lerp(w[0], w[1], (k + 1) as f64 / n as f64);
            let (pa, pb) = (scene_point(l, a), scene_point(l, b));
            let mid = lerp(pa, pb, 0.5);
            out.push(Prim {
                depth: l.cam.depth(mid),
                shape: Shape::Line(vec![l.cam.pixel(pa), l.cam.pixel(pb)], colour, width),
            });
            if picked {
                let ga = l.world.point(a[0], a[1], l.mesh.height(a[0], a[1]));
                let gb = l.world.point(b[0], b[1], l.mesh.height(b[0], b[1]));
                let gm = lerp(ga, gb, 0.5);
                out.push(Prim {
                    depth: l.cam.depth(gm) + ground_bias(l),
                    shape: Shape::Line(
                        vec![l.cam.pixel(ga), l.cam.pixel(gb)],
                        RGBColor(10, 10, 40).mix(0.55),
                        2,
                    ),
                });
            }
        }
    }
}

/// Drop lines to the ground (in four bands, for the depth sort) and dots
/// at the `waypoints` of the picked path.
fn drop_lines(l: &Layout, waypoints: &[[f64; 3]], out: &mut Vec<Prim>) {
    for &w in waypoints {
        let g = l.mesh.height(w[0], w[1]);
        let bands = 4;
        for k in 0..bands {
            let za = g + (w[2] - g) * k as f64 / bands as f64;
            let zb = g + (w[2] - g) * (k + 1) as f64 / bands as f64;
            let (pa, pb) = (
                scene_point(l, [w[0], w[1], za]),
                scene_point(l, [w[0], w[1], zb]),
            );
            let bias = if k == 0 { ground_bias(l) } else { 0.0 };
            out.push(Prim {
                depth: l.cam.depth(lerp(pa, pb, 0.5)) + bias,
                shape: Shape::Line(vec![l.cam.pixel(pa), l.cam.pixel(pb)], PICKED.mix(0.6), 1),
            });
        }
        let p = scene_point(l, w);
        out.push(Prim {
            depth: l.cam.depth(p) + 1e-6,
            shape: Shape::Dot(l.cam.pixel(p), 3, WHITE.to_rgba()),
        });
    }
}

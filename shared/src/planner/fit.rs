//! How far pieces are from their fit (`pieces-within`): each pair that touches in the fitted
//! arrangement is a contact, and its distance is the geodesic of the mover's origin to the
//! anchor's, in the anchor's frame, around the anchor's body: the set of origins where the
//! mover (turned as it fits) would overlap the anchor, the Minkowski difference of their
//! parts, grown by a margin, is an obstacle, except the straight ways into the fit (the
//! directions the mover can slide in along without overlapping). Everything is derived
//! from the pieces' shapes and set-up angles: the pieces fit at the relative angles they
//! are set up at, the origins of the pairs of one connected set at one point.

use crate::game::{Scene, Shape};
use crate::sim::Simulation;
use crate::swarm_stats::convex_hull;
use crate::Vec2;

use super::grid::{dijkstra, len};

/// Directions tried for a way into the fit (every 5°).
const DIRECTIONS: usize = 72;
/// Cells across the larger piece's reach: the local grid's resolution.
const CELLS_PER_REACH: f32 = 20.0;
/// How far, in cells, the obstacle is grown: the way keeps clear of the anchor's body.
const MARGIN_CELLS: f32 = 1.5;
/// How much the mover may overlap the anchor along a way in, in units of their reaches'
/// sum (the pieces' tabs fit their notches with a little play, or none).
const TOLERANCE: f32 = 0.01;
/// What a robot in the way costs, in units of distance, once the mover is within `NEAR`
/// times the reaches' sum of its fit (the hand-tuned planner's 0.2, robots within 3 of 4.6).
const WAY_WEIGHT: f32 = 0.2;
const NEAR: f32 = 0.65;

/// One contact of the fitted arrangement.
#[derive(Clone, Debug)]
pub struct Contact {
    pub mover: usize,
    pub anchor: usize,
    field: LocalField,
    /// The mover's parts where it fits, in the anchor's frame, and the anchor's where it
    /// fits, in the mover's: where robots are in the way.
    mover_at_fit: Vec<Vec<Vec2>>,
    anchor_at_fit: Vec<Vec<Vec2>>,
    /// Within this distance of the fit, robots in the way count.
    near: f32,
}

/// The contacts of a scene's `pieces-within` pairs.
#[derive(Clone, Debug)]
pub struct Fit {
    pub contacts: Vec<Contact>,
    robot_radius: f32,
}

/// Where one contact is: the mover's way still to go, the robots in the way, and the way's
/// direction at the mover (a unit vector, world).
pub struct State {
    pub gap: f32,
    pub in_the_way: usize,
    pub downhill: Vec2,
}

fn rot(v: Vec2, c: f32, s: f32) -> Vec2 {
    Vec2::new(v.x * c - v.y * s, v.x * s + v.y * c)
}

fn rot_by(v: Vec2, angle: f32) -> Vec2 {
    rot(v, libm::cosf(angle), libm::sinf(angle))
}

/// A shape's convex parts, counter-clockwise, in its own frame.
fn parts(shape: &Shape) -> Vec<Vec<Vec2>> {
    match shape {
        Shape::Circle { radius } => parts(&Shape::regular_polygon(16, *radius)),
        Shape::Rect { half } => vec![vec![
            Vec2::new(-half.x, -half.y),
            Vec2::new(half.x, -half.y),
            Vec2::new(half.x, half.y),
            Vec2::new(-half.x, half.y),
        ]],
        Shape::Polygon { vertices } => vec![convex_hull(vertices)],
        Shape::Compound { parts } => parts.iter().map(|p| convex_hull(p)).collect(),
    }
}

/// How far `p` is outside a counter-clockwise convex polygon (negative inside: the depth).
fn outside(poly: &[Vec2], p: Vec2) -> f32 {
    let mut most = f32::NEG_INFINITY;
    for (i, &a) in poly.iter().enumerate() {
        let b = poly[(i + 1) % poly.len()];
        let l = len(b - a);
        if l > 0.0 {
            most = most.max(-(b - a).perp_dot(p - a) / l);
        }
    }
    most
}

/// The origins of `mover` (its parts turned by `angle`) at which it overlaps `anchor`'s
/// parts: one convex polygon per pair of parts, `anchor − mover`.
fn minkowski(anchor: &[Vec<Vec2>], mover: &[Vec<Vec2>], angle: f32) -> Vec<Vec<Vec2>> {
    let (c, s) = (libm::cosf(angle), libm::sinf(angle));
    let mut out = Vec::new();
    for p in anchor {
        for q in mover {
            let q: Vec<Vec2> = q.iter().map(|v| rot(*v, c, s)).collect();
            let sums: Vec<Vec2> = p.iter().flat_map(|a| q.iter().map(move |b| *a - *b)).collect();
            out.push(convex_hull(&sums));
        }
    }
    out
}

/// Distances to the origin on a square grid centred on it, in the anchor's frame.
#[derive(Clone, Debug)]
struct LocalField {
    cell: f32,
    side: usize,
    half: f32,
    dist: Vec<f32>,
}

impl LocalField {
    fn centre(&self, x: usize, y: usize) -> Vec2 {
        Vec2::new(
            -self.half + (x as f32 + 0.5) * self.cell,
            -self.half + (y as f32 + 0.5) * self.cell,
        )
    }

    fn cell_of(&self, p: Vec2) -> (usize, usize) {
        let q = |v: f32| (((v + self.half) / self.cell).floor().max(0.0) as usize).min(self.side - 1);
        (q(p.x), q(p.y))
    }

    /// The grid of `side` × `side` cells of `cell` centred on the origin, its distances not
    /// yet computed (see [`LocalField::through`]).
    fn grid(cell: f32, side: usize) -> Self {
        Self {
            cell,
            side,
            half: cell * side as f32 / 2.0,
            dist: Vec::new(),
        }
    }

    /// This grid's distances through the `free` cells from the origin's cell.
    fn through(mut self, free: &[bool]) -> Self {
        let (sx, sy) = self.cell_of(Vec2::ZERO);
        self.dist = dijkstra(self.side, sy * self.side + sx, free);
        for d in &mut self.dist {
            *d *= self.cell;
        }
        self
    }

    /// The way from `p` to the origin; beyond the grid, straight to its edge first.
    fn at(&self, p: Vec2) -> f32 {
        let edge = self.half - 0.5 * self.cell;
        let q = Vec2::new(p.x.clamp(-edge, edge), p.y.clamp(-edge, edge));
        let beyond = len(p - q);
        let (x, y) = self.cell_of(q);
        let mut best = f32::INFINITY;
        for r in 0..=6i32 {
            for dy in -r..=r {
                for dx in -r..=r {
                    if dx.abs().max(dy.abs()) != r {
                        continue;
                    }
                    let (nx, ny) = (x as i32 + dx, y as i32 + dy);
                    if nx < 0 || ny < 0 || nx >= self.side as i32 || ny >= self.side as i32 {
                        continue;
                    }
                    let d = self.dist[ny as usize * self.side + nx as usize];
                    if d.is_finite() {
                        best = best.min(d + len(q - self.centre(nx as usize, ny as usize)));
                    }
                }
            }
            if best.is_finite() {
                return beyond + best;
            }
        }
        3.0 * len(p)
    }
}

impl Contact {
    fn new(scene: &Scene, mover: usize, anchor: usize) -> Self {
        let (m, n) = (&scene.workpieces[mover], &scene.workpieces[anchor]);
        let angle = m.angle - n.angle;
        let (mp, np) = (parts(&m.shape), parts(&n.shape));
        let reach = m.shape.reach() + n.shape.reach();
        let cell = m.shape.reach().max(n.shape.reach()) / CELLS_PER_REACH;
        let margin = MARGIN_CELLS * cell;
        let tolerance = TOLERANCE * reach;
        let obstacle = minkowski(&np, &mp, angle);
        // Odd: the fit is a cell's centre.
        let side = 2 * ((reach + margin) / cell).ceil() as usize + 9;
        let field = {
            let grid = LocalField::grid(cell, side);
            let mut free: Vec<bool> = (0..side * side)
                .map(|i| {
                    let p = grid.centre(i % side, i / side);
                    obstacle.iter().all(|h| outside(h, p) >= margin)
                })
                .collect();
            // The straight ways in: directions along which the mover slides from the fit
            // to clear of the anchor without overlapping it by more than the tolerance.
            let step = 0.5 * cell;
            let mut ways = 0;
            for k in 0..DIRECTIONS {
                let u = rot_by(
                    Vec2::new(1.0, 0.0),
                    2.0 * std::f32::consts::PI * k as f32 / DIRECTIONS as f32,
                );
                let mut t = step;
                let mut open = true;
                while t < reach + margin + cell {
                    if obstacle.iter().any(|h| outside(h, u * t) < -tolerance) {
                        open = false;
                        break;
                    }
                    t += step;
                }
                if !open {
                    continue;
                }
                ways += 1;
                // Carve the cells the way passes through, out to where the grown obstacle
                // ends.
                let mut t = 0.0;
                while t < reach + margin + cell {
                    let p = u * t;
                    let (x, y) = grid.cell_of(p);
                    free[y * side + x] = true;
                    if obstacle.iter().all(|h| outside(h, p) >= margin) {
                        break;
                    }
                    t += step;
                }
            }
            // No straight way in (a fit that needs a turn): the straight distance.
            if ways == 0 {
                free = vec![true; side * side];
            }
            grid.through(&free)
        };
        let mover_at_fit = mp
            .iter()
            .map(|q| q.iter().map(|v| rot_by(*v, angle)).collect())
            .collect();
        let anchor_at_fit = np
            .iter()
            .map(|q| q.iter().map(|v| rot_by(*v, -angle)).collect())
            .collect();
        Self {
            mover,
            anchor,
            field,
            mover_at_fit,
            anchor_at_fit,
            near: NEAR * reach,
        }
    }
}

/// Whether two pieces' bodies touch where they fit.
fn touching(scene: &Scene, mover: usize, anchor: usize) -> bool {
    let (m, n) = (&scene.workpieces[mover], &scene.workpieces[anchor]);
    let reach = m.shape.reach() + n.shape.reach();
    minkowski(&parts(&n.shape), &parts(&m.shape), m.angle - n.angle)
        .iter()
        .any(|h| outside(h, Vec2::ZERO) <= TOLERANCE * reach)
}

impl Fit {
    /// The contacts of `pairs` (mover, anchor).
    pub fn new(scene: &Scene, pairs: &[(usize, usize)]) -> Self {
        let n = scene.workpieces.len();
        let pairs: Vec<(usize, usize)> = pairs
            .iter()
            .copied()
            .filter(|&(a, b)| a < n && b < n && a != b)
            .collect();
        let mut contacts: Vec<Contact> = pairs.iter().map(|&(a, b)| Contact::new(scene, a, b)).collect();
        // The pieces of one connected set of pairs meet at one point: every other pair of
        // them whose bodies touch there is a contact too (the puzzle: piece 3's tab goes
        // into piece 2, which the win's pairs do not say).
        let root = |set: &[usize], mut i: usize| {
            while set[i] != i {
                i = set[i];
            }
            i
        };
        let mut set: Vec<usize> = (0..n).collect();
        for &(a, b) in &pairs {
            let (ra, rb) = (root(&set, a), root(&set, b));
            set[ra.max(rb)] = ra.min(rb);
        }
        for a in 0..n {
            for b in a + 1..n {
                let given = pairs.iter().any(|&(x, y)| (x, y) == (a, b) || (x, y) == (b, a));
                if !given && root(&set, a) == root(&set, b) && touching(scene, b, a) {
                    contacts.push(Contact::new(scene, b, a));
                }
            }
        }
        Self {
            contacts,
            robot_radius: scene.robots.first().map_or(0.1, |r| r.radius),
        }
    }

    pub fn state(&self, c: &Contact, sim: &Simulation) -> State {
        let ((pm, am), (pn, an)) = (sim.workpiece_pose(c.mover), sim.workpiece_pose(c.anchor));
        // The mover's origin in the anchor's frame.
        let d = rot_by(pm - pn, -an);
        let gap = c.field.at(d);
        let h = 0.5 * c.field.cell;
        let g = Vec2::new(
            c.field.at(d + Vec2::new(h, 0.0)) - c.field.at(d - Vec2::new(h, 0.0)),
            c.field.at(d + Vec2::new(0.0, h)) - c.field.at(d - Vec2::new(0.0, h)),
        );
        let l = len(g);
        let downhill = if l > 0.0 { rot_by(-g / l, an) } else { Vec2::ZERO };
        let in_the_way = if gap < c.near {
            sim.robot_positions()
                .into_iter()
                .filter(|&r| {
                    let a = rot_by(r - pn, -an);
                    let b = rot_by(r - pm, -am);
                    c.mover_at_fit.iter().any(|q| outside(q, a) < self.robot_radius)
                        || c.anchor_at_fit.iter().any(|q| outside(q, b) < self.robot_radius)
                })
                .count()
        } else {
            0
        };
        State {
            gap,
            in_the_way,
            downhill,
        }
    }

    /// What a contact's robots in the way cost.
    pub fn in_the_way(&self, s: &State) -> f32 {
        WAY_WEIGHT * s.in_the_way as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::ParameterValue;

    /// Assembly: piece 1 is set up turned half a turn, so in its frame piece 0 slides in
    /// from below (its tab up into the notch); from above, the way goes round piece 1's body.
    #[test]
    fn the_way_into_the_assembly_goes_round_the_anchor() {
        let game = crate::experiment::load(include_str!("../../../experiments/assembly.json")).unwrap();
        let scene = game.scene(&ParameterValue::Integer(0), None, 1).unwrap();
        let fit = Fit::new(&scene, &[(0, 1)]);
        let field = &fit.contacts[0].field;
        assert!(field.at(Vec2::ZERO) < 0.1);
        let below = field.at(Vec2::new(0.0, -3.0));
        assert!((below - 3.0).abs() < 0.2, "{below}");
        let above = field.at(Vec2::new(0.0, 3.0));
        assert!(above > 2.0 * 3.0, "{above}");
        // Far off, beyond the grid: about the way from its edge.
        assert!(field.at(Vec2::new(0.0, -20.0)) < 20.2);
    }
}

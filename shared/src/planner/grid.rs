//! Geodesic distance around the walls: a Dijkstra over a grid of the 20 × 20 field (eight
//! neighbours), from one point, through the cells no wall or obstacle covers. The
//! planner's measure of "how far is this from there" wherever the way is not straight.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::game::Scene;
use crate::Vec2;

/// Cells per world unit.
const PER_UNIT: f32 = 4.0;
/// Cells per side (the field is 20 units wide).
const SIDE: usize = 80;

/// Which cells a body of some radius can be in.
#[derive(Clone, Debug)]
pub struct Free {
    free: Vec<bool>,
}

impl Free {
    /// Cells whose centre is at least `margin` from every wall box and outside every obstacle.
    pub fn of(scene: &Scene, margin: f32) -> Self {
        let mut free = vec![true; SIDE * SIDE];
        for (i, cell) in free.iter_mut().enumerate() {
            let p = centre(i);
            let in_wall = scene
                .walls
                .iter()
                .any(|w| (p.x - w.center.x).abs() < w.half.x + margin && (p.y - w.center.y).abs() < w.half.y + margin);
            let in_obstacle = scene.obstacles.iter().any(|poly| inside_convex(poly, p));
            *cell = !(in_wall || in_obstacle);
        }
        Self { free }
    }
}

impl Free {
    /// These cells less those within `radius` of `at`: a body the way must go round.
    pub fn without_disc(&self, at: Vec2, radius: f32) -> Self {
        let mut free = self.free.clone();
        for (i, cell) in free.iter_mut().enumerate() {
            if len(centre(i) - at) < radius {
                *cell = false;
            }
        }
        Self { free }
    }
}

fn inside_convex(poly: &[Vec2], p: Vec2) -> bool {
    if poly.len() < 3 {
        return false;
    }
    let mut sign = 0.0f32;
    for (i, a) in poly.iter().enumerate() {
        let b = poly[(i + 1) % poly.len()];
        let cross = (b - *a).perp_dot(p - *a);
        if cross != 0.0 {
            if sign != 0.0 && cross.signum() != sign {
                return false;
            }
            sign = cross.signum();
        }
    }
    true
}

fn centre(i: usize) -> Vec2 {
    Vec2::new(
        ((i % SIDE) as f32 + 0.5) / PER_UNIT,
        ((i / SIDE) as f32 + 0.5) / PER_UNIT,
    )
}

fn cell_of(p: Vec2) -> usize {
    let q = |v: f32| ((v * PER_UNIT).floor().max(0.0) as usize).min(SIDE - 1);
    q(p.y) * SIDE + q(p.x)
}

/// The distance of every cell to one point, around what is not free.
#[derive(Clone, Debug)]
pub struct DistanceField {
    target: Vec2,
    dist: Vec<f32>,
}

const STEPS: [(i32, i32, f32); 8] = [
    (1, 0, 1.0),
    (-1, 0, 1.0),
    (0, 1, 1.0),
    (0, -1, 1.0),
    (1, 1, std::f32::consts::SQRT_2),
    (1, -1, std::f32::consts::SQRT_2),
    (-1, 1, std::f32::consts::SQRT_2),
    (-1, -1, std::f32::consts::SQRT_2),
];

impl DistanceField {
    /// Distances to `target` through `free` cells (the target's own cell always counts as
    /// free, so a goal drawn against a wall is still reachable).
    pub fn to(target: Vec2, free: &Free) -> Self {
        let dist = dijkstra(SIDE, cell_of(target), &free.free);
        Self { target, dist }
    }

    /// The way's length from `p` to the target, in world units: the grid's distance of its
    /// cell (or of the nearest reachable neighbour, for a point in a wall's margin), plus
    /// the rest within the cell. Unreachable: the straight distance, tripled.
    pub fn at(&self, p: Vec2) -> f32 {
        let i = cell_of(p);
        let (d, c) = self.nearest_reached(i);
        if d.is_finite() {
            d / PER_UNIT + len(p - centre(c))
        } else {
            3.0 * len(p - self.target)
        }
    }

    /// The unit direction from `p` downhill toward the target (the straight one where the
    /// grid has none).
    pub fn downhill(&self, p: Vec2) -> Vec2 {
        let i = cell_of(p);
        let (d, c) = self.nearest_reached(i);
        let (x, y) = ((c % SIDE) as i32, (c / SIDE) as i32);
        let mut best = (d, c);
        // Two cells out: a smoother direction than the eight neighbours give.
        for dy in -2..=2 {
            for dx in -2..=2 {
                let (nx, ny) = (x + dx, y + dy);
                if nx < 0 || ny < 0 || nx >= SIDE as i32 || ny >= SIDE as i32 {
                    continue;
                }
                let j = ny as usize * SIDE + nx as usize;
                let r = len(Vec2::new(dx as f32, dy as f32));
                let drop = if r > 0.0 { (d - self.dist[j]) / r } else { 0.0 };
                let best_drop = {
                    let (bd, bc) = best;
                    let bx = (bc % SIDE) as i32 - x;
                    let by = (bc / SIDE) as i32 - y;
                    let br = len(Vec2::new(bx as f32, by as f32));
                    if br > 0.0 {
                        (d - bd) / br
                    } else {
                        0.0
                    }
                };
                if self.dist[j].is_finite() && drop > best_drop {
                    best = (self.dist[j], j);
                }
            }
        }
        let v = if best.1 == c {
            self.target - p
        } else {
            centre(best.1) - centre(c)
        };
        let l = len(v);
        if l > 0.0 {
            v / l
        } else {
            Vec2::ZERO
        }
    }

    fn nearest_reached(&self, i: usize) -> (f32, usize) {
        if self.dist[i].is_finite() {
            return (self.dist[i], i);
        }
        let (x, y) = ((i % SIDE) as i32, (i / SIDE) as i32);
        let mut best = (f32::INFINITY, i);
        for r in 1..=4 {
            for dy in -r..=r {
                for dx in -r..=r {
                    let (nx, ny) = (x + dx, y + dy);
                    if nx < 0 || ny < 0 || nx >= SIDE as i32 || ny >= SIDE as i32 {
                        continue;
                    }
                    let j = ny as usize * SIDE + nx as usize;
                    let d = self.dist[j] + len(Vec2::new(dx as f32, dy as f32));
                    if d < best.0 {
                        best = (d, j);
                    }
                }
            }
            if best.0.is_finite() {
                return best;
            }
        }
        best
    }
}

/// Each cell's distance, in cells, from `start` on a `side` × `side` grid through the
/// `free` cells (eight neighbours, no diagonal step past a blocked corner; `start` counts as
/// free). Distances are summed in thousandths of a cell as integers, so the order is total
/// and the same on every target. Shared by the field's grid and the pieces' fit grids.
pub(super) fn dijkstra(side: usize, start: usize, free: &[bool]) -> Vec<f32> {
    let mut dist = vec![f32::INFINITY; side * side];
    dist[start] = 0.0;
    let mut heap = BinaryHeap::new();
    heap.push(Reverse((0u64, start)));
    while let Some(Reverse((d, i))) = heap.pop() {
        if d as f32 / 1000.0 > dist[i] {
            continue;
        }
        let (x, y) = ((i % side) as i32, (i / side) as i32);
        for (dx, dy, cost) in STEPS {
            let (nx, ny) = (x + dx, y + dy);
            if nx < 0 || ny < 0 || nx >= side as i32 || ny >= side as i32 {
                continue;
            }
            let j = ny as usize * side + nx as usize;
            let corner_free = free[y as usize * side + nx as usize] && free[ny as usize * side + x as usize];
            if !free[j] || (dx != 0 && dy != 0 && !corner_free) {
                continue;
            }
            let key = d + (cost * 1000.0) as u64;
            let nd = key as f32 / 1000.0;
            if nd < dist[j] {
                dist[j] = nd;
                heap.push(Reverse((key, j)));
            }
        }
    }
    dist
}

/// A vector's length with libm's square root: the same on every target.
pub fn len(v: Vec2) -> f32 {
    libm::sqrtf(v.length_squared())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::ParameterValue;
    use crate::games::varying_number;

    #[test]
    fn the_way_goes_around_the_maze_walls() {
        let scene = varying_number::GAME
            .scene(&ParameterValue::Integer(30), None, 1)
            .unwrap();
        let goal = scene.goals[0].position;
        let field = DistanceField::to(goal, &Free::of(&scene, 0.3));
        let start = scene.workpieces[0].position;
        assert!(field.at(goal) < 0.5);
        // Around the S: much longer than the straight line.
        assert!(
            field.at(start) > 1.8 * len(start - goal),
            "{} vs {}",
            field.at(start),
            len(start - goal)
        );
    }
}

//! The rapier2d simulation of a [`Scene`]: zero gravity, one fixed 1/60 s step per control
//! tick, the original's materials and (calibrated) damping, the control vector applied to
//! every robot at its centre, optional Brownian noise, and the scene's win test.

use rapier2d::prelude::{
    CoefficientCombineRule, ColliderBuilder, ColliderHandle, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle,
    SharedShape,
};

use rapier2d::parry::math::Pose;

use crate::contact_margins;
use crate::dynamics::rapier_damping;
use crate::game::{Carriers, GameDefinition, GameError, InputModel, Material, ParameterValue, Scene, Shape, WinTest};
use crate::hash::StateHasher;
use crate::input::{ControlInput, KeyboardModel};
use crate::rng::{SimRng, Stream};
use crate::swarm_stats::Moments;
use crate::time::DT;
use crate::Vec2;

mod predation;

use predation::PreyState;

/// A collider of `material`: with Box2D mixing (√(f1·f2), max(e1, e2)) the friction is
/// stored as √f and combined by product, which gives the geometric mean exactly.
fn with_material(collider: ColliderBuilder, material: Material, box2d_mixing: bool) -> ColliderBuilder {
    if box2d_mixing {
        collider
            .friction(libm::sqrtf(material.friction))
            .friction_combine_rule(CoefficientCombineRule::Multiply)
            .restitution(material.restitution)
            .restitution_combine_rule(CoefficientCombineRule::Max)
    } else {
        collider.friction(material.friction).restitution(material.restitution)
    }
}

/// Axis-aligned box, for the win tests.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: Vec2,
    pub max: Vec2,
}

impl Bounds {
    pub fn contains(&self, other: &Bounds) -> bool {
        self.min.x <= other.min.x && self.min.y <= other.min.y && other.max.x <= self.max.x && other.max.y <= self.max.y
    }
}

/// Bounds of a shape placed at `position` with rotation `angle` (cos, sin given).
fn shape_bounds(shape: &Shape, position: Vec2, cos: f32, sin: f32) -> Bounds {
    let rotate = |v: Vec2| Vec2::new(cos * v.x - sin * v.y, sin * v.x + cos * v.y) + position;
    match shape {
        Shape::Circle { radius } => Bounds {
            min: position - Vec2::splat(*radius),
            max: position + Vec2::splat(*radius),
        },
        Shape::Rect { half } => {
            let corners = [
                Vec2::new(-half.x, -half.y),
                Vec2::new(half.x, -half.y),
                Vec2::new(half.x, half.y),
                Vec2::new(-half.x, half.y),
            ];
            points_bounds(corners.into_iter().map(rotate))
        }
        Shape::Polygon { vertices } => points_bounds(vertices.iter().copied().map(rotate)),
        Shape::Compound { parts } => points_bounds(parts.iter().flatten().copied().map(rotate)),
    }
}

fn points_bounds(points: impl Iterator<Item = Vec2>) -> Bounds {
    let mut b = Bounds {
        min: Vec2::splat(f32::INFINITY),
        max: Vec2::splat(f32::NEG_INFINITY),
    };
    for p in points {
        b.min = b.min.min(p);
        b.max = b.max.max(p);
    }
    b
}

/// The collision shape of a game's shape: what the simulation builds its bodies of, and
/// what an experiment file's start overlaps are checked with.
pub fn collision_shape(shape: &Shape) -> SharedShape {
    let convex =
        |points: &[Vec2]| SharedShape::convex_hull(points).expect("a game's polygon is convex and not degenerate");
    match shape {
        Shape::Circle { radius } => SharedShape::ball(*radius),
        Shape::Rect { half } => SharedShape::cuboid(half.x, half.y),
        Shape::Polygon { vertices } => convex(vertices),
        Shape::Compound { parts } => SharedShape::compound(parts.iter().map(|p| (Pose::IDENTITY, convex(p))).collect()),
    }
}

fn collider_for(shape: &Shape) -> ColliderBuilder {
    ColliderBuilder::new(collision_shape(shape))
}

/// Tag in a workpiece collider's `user_data` (the low bits hold its index), so a robot's
/// contact list tells food from walls and other robots.
const WORKPIECE_TAG: u128 = 1 << 64;

/// Which robots sit on a goal and which goals are taken (robot positioning).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Occupancy {
    pub robots: Vec<bool>,
    pub goals: Vec<bool>,
}

/// One running trial. Cloning gives an independent copy that continues bit-identically
/// (for look-ahead search and controllers that try inputs before committing to one).
pub struct Simulation {
    world: PhysicsWorld,
    scene: Scene,
    robots: Vec<RigidBodyHandle>,
    robot_colliders: Vec<ColliderHandle>,
    workpieces: Vec<RigidBodyHandle>,
    keyboard: KeyboardModel,
    noise: SimRng,
    tick: u32,
    won: bool,
    control: Vec2,
    /// Where the pointer was held during the last tick (mouse games).
    pointer: Option<Vec2>,
    forage: ForageState,
    prey: PreyState,
}

/// The state of the foraging mechanics (empty vectors in games without them).
#[derive(Clone, Debug, Default)]
struct ForageState {
    carrying: Vec<bool>,
    /// Food still in the field (taken food is disabled, not removed, so indices stay put).
    present: Vec<bool>,
    collected: u32,
}

impl Clone for Simulation {
    fn clone(&self) -> Self {
        let w = &self.world;
        // The pipelines are scratch buffers ("can be dropped and replaced by a fresh copy at
        // any time"); all state that affects the next step lives in the cloned sets.
        let world = PhysicsWorld {
            gravity: w.gravity,
            integration_parameters: w.integration_parameters,
            physics_pipeline: Default::default(),
            collision_pipeline: Default::default(),
            islands: w.islands.clone(),
            broad_phase: w.broad_phase.clone(),
            narrow_phase: w.narrow_phase.clone(),
            bodies: w.bodies.clone(),
            colliders: w.colliders.clone(),
            impulse_joints: w.impulse_joints.clone(),
            multibody_joints: w.multibody_joints.clone(),
            soft_bodies: w.soft_bodies.clone(),
            ccd_solver: w.ccd_solver.clone(),
        };
        Self {
            world,
            scene: self.scene.clone(),
            robots: self.robots.clone(),
            robot_colliders: self.robot_colliders.clone(),
            workpieces: self.workpieces.clone(),
            keyboard: self.keyboard.clone(),
            noise: self.noise.clone(),
            tick: self.tick,
            won: self.won,
            control: self.control,
            pointer: self.pointer,
            forage: self.forage.clone(),
            prey: self.prey.clone(),
        }
    }
}

impl Simulation {
    /// Builds the simulation of a scene; `seed` drives the noise stream.
    pub fn new(scene: Scene, seed: u64) -> Self {
        let mut world = PhysicsWorld::new();
        world.gravity = Vec2::ZERO;
        world.integration_parameters.dt = DT;
        let smallest_radius = scene.robots.iter().map(|r| r.radius).fold(f32::INFINITY, f32::min);
        world.integration_parameters.length_unit = contact_margins::length_unit(smallest_radius);

        let m = scene.materials;
        let walls = world.insert_body(RigidBodyBuilder::fixed());
        for wall in &scene.walls {
            let collider = ColliderBuilder::cuboid(wall.half.x, wall.half.y).translation(wall.center);
            world.insert_collider(with_material(collider, m.wall, m.box2d_mixing), Some(walls));
        }
        for polygon in &scene.obstacles {
            let collider =
                ColliderBuilder::convex_hull(polygon).expect("a game's obstacle is convex and not degenerate");
            world.insert_collider(with_material(collider, m.wall, m.box2d_mixing), Some(walls));
        }

        let robot_damping = rapier_damping(m.robot_damping_box2d);
        let (robots, robot_colliders) = scene
            .robots
            .iter()
            .map(|robot| {
                let body = RigidBodyBuilder::dynamic()
                    .translation(robot.position)
                    .linear_damping(robot_damping)
                    .angular_damping(robot_damping)
                    // No sleeping: a resting swarm must answer the next input on the same tick
                    // on every target, and the benchmark scenes must not idle.
                    .can_sleep(false);
                let collider = ColliderBuilder::ball(robot.radius).density(m.robot_density);
                let collider = with_material(collider, m.robot, m.box2d_mixing);
                world.insert(body, collider)
            })
            .unzip();

        let workpieces = scene
            .workpieces
            .iter()
            .enumerate()
            .map(|(i, piece)| {
                let damping = rapier_damping(piece.damping_box2d);
                let body = RigidBodyBuilder::dynamic()
                    .translation(piece.position)
                    .rotation(piece.angle)
                    .linear_damping(damping)
                    .angular_damping(damping)
                    .can_sleep(false);
                let collider = collider_for(&piece.shape)
                    .density(piece.density)
                    .user_data(WORKPIECE_TAG | i as u128);
                let collider = with_material(collider, m.workpiece, m.box2d_mixing);
                world.insert(body, collider).0
            })
            .collect();

        let keyboard = match scene.input {
            InputModel::Keyboard { ramp_ticks } => KeyboardModel::new(ramp_ticks),
            InputModel::Mouse { .. } => KeyboardModel::new(0),
        };
        let forage = match scene.carriers {
            Some(_) => ForageState {
                carrying: vec![false; scene.robots.len()],
                present: vec![true; scene.workpieces.len()],
                collected: 0,
            },
            None => ForageState::default(),
        };
        let prey = PreyState::new(scene.predation.is_some(), scene.robots.len());
        Self {
            world,
            scene,
            robots,
            robot_colliders,
            workpieces,
            keyboard,
            noise: SimRng::new(seed, Stream::Noise),
            tick: 0,
            won: false,
            control: Vec2::ZERO,
            pointer: None,
            forage,
            prey,
        }
    }

    /// The simulation of one trial of `game`.
    pub fn for_trial(
        game: &GameDefinition,
        parameter: &ParameterValue,
        variant: Option<&str>,
        seed: u64,
    ) -> Result<Self, GameError> {
        Ok(Self::new(game.scene(parameter, variant, seed)?, seed))
    }

    /// Runs one control tick: turns the input into the control vector, applies it (and the
    /// noise) to every robot, steps the physics once and evaluates the win test. Returns
    /// whether the trial is won after this tick.
    pub fn step(&mut self, input: ControlInput) -> bool {
        let (mut u, mut mouse) = match self.scene.input {
            InputModel::Keyboard { .. } => (self.keyboard.control(input.keys), None),
            InputModel::Mouse { controller } => (Vec2::ZERO, Some(controller)),
        };
        // A control vector given directly (the automatic controller) replaces what the keys
        // or the pointer give, in every game: each robot gets u times its full force.
        if let Some(force) = input.force {
            u = force.vector();
            mouse = None;
        }
        self.control = u;
        self.pointer = input.pointer.map(|p| p.world());
        let noise_max = self.scene.noise_max_force;
        for (i, (handle, robot)) in self.robots.iter().zip(&self.scene.robots).enumerate() {
            if !self.prey.present(i) {
                continue;
            }
            let mut force = match (mouse, self.pointer) {
                (None, _) => u * robot.max_force,
                (Some(controller), Some(pointer)) => {
                    controller.force(pointer, self.world.bodies[*handle].translation())
                }
                (Some(_), None) => Vec2::ZERO,
            };
            if noise_max > 0.0 {
                let magnitude = self.noise.range_f32(0.0, noise_max);
                let angle = self.noise.range_f32(0.0, 2.0 * std::f32::consts::PI);
                let (s, c) = libm::sincosf(angle);
                force += Vec2::new(c, s) * magnitude;
            }
            let body = &mut self.world.bodies[*handle];
            body.reset_forces(false);
            body.add_force(force, false);
        }
        if let Some(predation) = self.scene.predation {
            self.chase(predation);
        }
        self.world.step();
        if let Some(predation) = self.scene.predation {
            self.catch_and_save(predation);
        }
        if let Some(carriers) = self.scene.carriers {
            self.pick_up_food(carriers);
            self.drop_food_at_home(carriers);
        }
        self.tick += 1;
        self.won = self.won || self.win_test();
        self.won
    }

    /// Every robot that is not carrying and touched food in this step takes the food of
    /// lowest index it touches (robots in index order, so two robots touching one item
    /// resolve the same way everywhere): the food leaves the field, the robot grows and
    /// moves to the midpoint between the two.
    fn pick_up_food(&mut self, carriers: Carriers) {
        for i in 0..self.robots.len() {
            if self.forage.carrying[i] {
                continue;
            }
            let touched = self
                .workpieces_touching(i)
                .filter(|&food| self.forage.present[food])
                .min();
            let Some(food) = touched else { continue };
            self.forage.present[food] = false;
            self.forage.carrying[i] = true;
            let food_position = self.world.bodies[self.workpieces[food]].translation();
            self.world.bodies[self.workpieces[food]].set_enabled(false);
            let robot_position = self.robot_position(i);
            self.world.bodies[self.robots[i]].set_translation((robot_position + food_position) * 0.5, true);
            self.set_robot_radius(i, self.scene.robots[i].radius * carriers.growth);
        }
    }

    /// The workpieces robot `i` touched in the last step (active contacts).
    fn workpieces_touching(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        let robot_collider = self.robot_colliders[i];
        self.world
            .contact_pairs_with(robot_collider)
            .filter(|pair| pair.has_any_active_contact())
            .filter_map(move |pair| {
                let other = if pair.collider1 == robot_collider {
                    pair.collider2
                } else {
                    pair.collider1
                };
                let data = self.world.colliders[other].user_data;
                (data & WORKPIECE_TAG != 0).then_some((data & !WORKPIECE_TAG) as usize)
            })
    }

    /// Carriers whose centre is inside the home circle drop their food: collected + 1.
    fn drop_food_at_home(&mut self, carriers: Carriers) {
        let r2 = carriers.home_radius * carriers.home_radius;
        for i in 0..self.robots.len() {
            if self.forage.carrying[i] && (self.robot_position(i) - carriers.home_center).length_squared() < r2 {
                self.forage.carrying[i] = false;
                self.forage.collected += 1;
                self.set_robot_radius(i, self.scene.robots[i].radius);
            }
        }
    }

    /// Resizes a robot's collider keeping its mass: carrying food makes a robot bigger,
    /// not slower (the force laws do not depend on size, so neither does its speed).
    fn set_robot_radius(&mut self, i: usize, radius: f32) {
        let base = self.scene.robots[i].radius;
        let collider = &mut self.world.colliders[self.robot_colliders[i]];
        collider.set_shape(SharedShape::ball(radius));
        collider.set_density(self.scene.materials.robot_density * (base * base) / (radius * radius));
    }

    fn win_test(&self) -> bool {
        self.passes(&self.scene.win)
    }

    /// Whether `test` is met now: the scene's win test, or one part of an `all-of` (the
    /// planner's measure scores those one at a time).
    pub fn passes(&self, test: &WinTest) -> bool {
        let origin = |i: usize| self.world.bodies[self.workpieces[i]].translation();
        match *test {
            WinTest::Never => false,
            WinTest::ObjectInGoal { object, goal } => {
                let goal = &self.scene.goals[goal];
                let goal_bounds = shape_bounds(&goal.shape, goal.position, 1.0, 0.0);
                goal_bounds.contains(&self.workpiece_bounds(object))
            }
            WinTest::ObjectCentreInGoal { object, goal } => {
                let goal = &self.scene.goals[goal];
                let b = shape_bounds(&goal.shape, goal.position, 1.0, 0.0);
                let (c, _) = self.workpiece_pose(object);
                b.min.x < c.x && c.x < b.max.x && b.min.y < c.y && c.y < b.max.y
            }
            WinTest::RobotsOnGoals { capture_radius } => self.robots_on_goals(capture_radius) == self.scene.goals.len(),
            WinTest::BlocksCoverGoals => self.block_cover().goals.iter().all(|g| *g),
            WinTest::FoodHome { needed } => self.forage.collected >= needed,
            WinTest::PiecesWithin { ref pairs, distance } => {
                pairs.iter().all(|&(a, b)| (origin(a) - origin(b)).length() < distance)
            }
            WinTest::PieceNear { piece, point, distance } => (origin(piece) - point).length() < distance,
            WinTest::AllOf(ref tests) => tests.iter().all(|t| self.passes(t)),
            WinTest::EveryRobotSavedOrCaught => self.prey.resolved() == self.robots.len(),
        }
    }

    /// Which goals are covered by a block and which blocks cover a goal: a maximum matching
    /// of goals to blocks whose bounding box contains the goal's (a block turned 45° can
    /// span two goals but counts for one).
    pub fn block_cover(&self) -> Occupancy {
        let goals: Vec<Bounds> = self
            .scene
            .goals
            .iter()
            .map(|g| shape_bounds(&g.shape, g.position, 1.0, 0.0))
            .collect();
        let blocks: Vec<Bounds> = (0..self.workpieces.len()).map(|i| self.workpiece_bounds(i)).collect();
        let covers = |g: usize, b: usize| blocks[b].contains(&goals[g]);
        let matched = crate::matching::maximum_matching(goals.len(), blocks.len(), covers);
        let mut block_used = vec![false; blocks.len()];
        for b in matched.iter().flatten() {
            block_used[*b] = true;
        }
        Occupancy {
            robots: block_used,
            goals: matched.iter().map(Option::is_some).collect(),
        }
    }

    /// Food brought home so far (foraging).
    pub fn food_collected(&self) -> u32 {
        self.forage.collected
    }

    /// Whether robot `i` is carrying food (foraging).
    pub fn is_carrying(&self, i: usize) -> bool {
        self.forage.carrying.get(i).copied().unwrap_or(false)
    }

    /// Whether workpiece `i` is still in the field (food disappears when picked up).
    pub fn workpiece_present(&self, i: usize) -> bool {
        self.forage.present.get(i).copied().unwrap_or(true)
    }

    /// Radius robot `i` has now (carriers are bigger).
    pub fn robot_radius(&self, i: usize) -> f32 {
        let r = self.scene.robots[i].radius;
        match self.scene.carriers {
            Some(c) if self.is_carrying(i) => r * c.growth,
            _ => r,
        }
    }

    /// Where the pointer was held during the last tick, if it was (mouse games).
    pub fn pointer(&self) -> Option<Vec2> {
        self.pointer
    }

    /// How many goals have a robot on them (see [`Self::goal_occupancy`]).
    pub fn robots_on_goals(&self, capture_radius: f32) -> usize {
        self.goal_occupancy(capture_radius).goals.iter().filter(|g| **g).count()
    }

    /// Which goals have a robot on them (centre closer than `capture_radius`) and which
    /// robots are on a goal, each robot counted for one goal at most. Goals of one game are
    /// at least 2·capture_radius apart, so a robot can be on one goal only and a greedy
    /// match is exact.
    pub fn goal_occupancy(&self, capture_radius: f32) -> Occupancy {
        let r2 = capture_radius * capture_radius;
        let mut robots = vec![false; self.robots.len()];
        let goals = self
            .scene
            .goals
            .iter()
            .map(|goal| {
                let hit = (0..self.robots.len())
                    .find(|&i| !robots[i] && (self.robot_position(i) - goal.position).length_squared() < r2);
                hit.map(|i| robots[i] = true).is_some()
            })
            .collect();
        Occupancy { robots, goals }
    }

    /// Current bounding box of workpiece `i`.
    pub fn workpiece_bounds(&self, i: usize) -> Bounds {
        let (position, rotation) = self.workpiece_pose_raw(i);
        shape_bounds(&self.scene.workpieces[i].shape, position, rotation.0, rotation.1)
    }

    fn workpiece_pose_raw(&self, i: usize) -> (Vec2, (f32, f32)) {
        let body = &self.world.bodies[self.workpieces[i]];
        let rot = body.rotation();
        (body.translation(), (rot.cos(), rot.sin()))
    }

    /// Position and angle (radians, +y down so positive is clockwise on screen) of workpiece `i`.
    pub fn workpiece_pose(&self, i: usize) -> (Vec2, f32) {
        let body = &self.world.bodies[self.workpieces[i]];
        (body.translation(), body.rotation().angle())
    }

    /// Centre of robot `i`.
    pub fn robot_position(&self, i: usize) -> Vec2 {
        self.world.bodies[self.robots[i]].translation()
    }

    /// Velocity of robot `i`.
    pub fn robot_velocity(&self, i: usize) -> Vec2 {
        self.world.bodies[self.robots[i]].linvel()
    }

    /// Velocity of workpiece `i`.
    pub fn workpiece_velocity(&self, i: usize) -> Vec2 {
        self.world.bodies[self.workpieces[i]].linvel()
    }

    /// Mass of robot `i` as the physics engine computed it.
    pub fn robot_mass(&self, i: usize) -> f32 {
        self.world.bodies[self.robots[i]].mass()
    }

    /// Mass of workpiece `i` as the physics engine computed it.
    pub fn workpiece_mass(&self, i: usize) -> f32 {
        self.world.bodies[self.workpieces[i]].mass()
    }

    /// Every robot's centre.
    pub fn robot_positions(&self) -> Vec<Vec2> {
        (0..self.robots.len()).map(|i| self.robot_position(i)).collect()
    }

    /// Mean and covariance of the centres of the robots in the field (`None` without any).
    pub fn swarm_moments(&self) -> Option<Moments> {
        let present: Vec<Vec2> = (0..self.robots.len())
            .filter(|&i| self.prey.present(i))
            .map(|i| self.robot_position(i))
            .collect();
        Moments::of(&present)
    }

    pub fn robot_count(&self) -> usize {
        self.robots.len()
    }

    /// Writes all robot centres as `x0, y0, x1, y1, …` into `out` (cleared first), so a
    /// renderer can take the whole swarm in one call without allocating per tick.
    pub fn robot_positions_into(&self, out: &mut Vec<f32>) {
        out.clear();
        for h in &self.robots {
            let p = self.world.bodies[*h].translation();
            out.push(p.x);
            out.push(p.y);
        }
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Ticks simulated so far.
    pub fn tick(&self) -> u32 {
        self.tick
    }

    pub fn is_won(&self) -> bool {
        self.won
    }

    /// The control vector of the last tick (|u| ≤ 1).
    pub fn control(&self) -> Vec2 {
        self.control
    }

    /// Fingerprint of the full dynamic state (every body's position, rotation and velocity,
    /// bit for bit, and the tick): equal hashes mean the same simulation on any target.
    pub fn state_hash(&self) -> u64 {
        let mut h = StateHasher::default();
        h.u32(self.tick);
        self.prey.hash_into(&mut h);
        if self.scene.carriers.is_some() {
            h.u32(self.forage.collected);
            for carrying in &self.forage.carrying {
                h.u32(u32::from(*carrying));
            }
        }
        for handle in self.robots.iter().chain(&self.workpieces) {
            let body = &self.world.bodies[*handle];
            let p = body.translation();
            let r = body.rotation();
            let v = body.linvel();
            for x in [p.x, p.y, r.cos(), r.sin(), v.x, v.y, body.angvel()] {
                h.f32(x);
            }
        }
        h.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{box2d_terminal_speed, OBJECT_DAMPING_BOX2D, ROBOT_DAMPING_BOX2D};
    use crate::game::{Materials, Robot, Workpiece};
    use crate::games::varying_number::{self, CONSTANT_TOTAL_FORCE, DIAMETER_FORCE};
    use crate::input::Keys;

    fn right() -> ControlInput {
        ControlInput::keys(Keys::RIGHT)
    }

    /// An empty field with one robot (or one workpiece pushed by nothing): a free body.
    fn free_scene(robots: Vec<Robot>, workpieces: Vec<Workpiece>) -> Scene {
        Scene {
            obstacles: vec![],
            walls: vec![],
            robots,
            workpieces,
            goals: vec![],
            input: InputModel::Keyboard { ramp_ticks: 0 },
            noise_max_force: 0.0,
            carriers: None,
            predation: None,
            win: WinTest::Never,
            visualization: Default::default(),
            materials: Materials::SWARMCONTROL,
        }
    }

    /// Terminal speed of a lone robot of radius r under force f, after 3 s of full input.
    fn measured_terminal_speed(r: f32, f: f32) -> (f32, f32) {
        let robot = Robot {
            position: Vec2::new(0.0, 0.0),
            radius: r,
            max_force: f,
        };
        let mut sim = Simulation::new(free_scene(vec![robot], vec![]), 1);
        for _ in 0..180 {
            sim.step(right());
        }
        (sim.robot_velocity(0).x, sim.robot_mass(0))
    }

    #[test]
    fn robot_terminal_speed_within_5_percent_of_box2dweb_for_every_game_force() {
        // (radius, per-robot force): varying number at N = 1, 100, 500 in both force
        // scalings, and the spec's r = 0.5, F = 50 example.
        // Plus varying visualization's r = 0.2, F = 6.4, and the global mouse controller's 40
        // on varying control's r = 0.5 and foraging's r = 0.3.
        let mut cases = vec![(0.5, 50.0), (0.2, 6.4), (0.5, 40.0), (0.3, 40.0)];
        for n in [1, 100, 500] {
            let r = varying_number::radius(n);
            cases.push((r, varying_number::robot_force(r, CONSTANT_TOTAL_FORCE)));
            cases.push((r, varying_number::robot_force(r, DIAMETER_FORCE)));
        }
        for (r, f) in cases {
            let (v, m) = measured_terminal_speed(r, f);
            assert!(
                (m - std::f32::consts::PI * r * r).abs() / m < 1e-3,
                "mass of r = {r}: {m}"
            );
            let expected = box2d_terminal_speed(f, m, ROBOT_DAMPING_BOX2D);
            assert!(
                (v - expected).abs() / expected < 0.05,
                "r = {r}, F = {f}: {v} vs {expected}"
            );
        }
    }

    #[test]
    fn varying_number_terminal_speeds_match_the_spec_figures() {
        // Constant total force: v* = 80/(12π) ≈ 2.12 for every N; diameter: ≈ 0.53·√N.
        for n in [1u32, 100, 500] {
            let r = varying_number::radius(n);
            let (v, _) = measured_terminal_speed(r, varying_number::robot_force(r, CONSTANT_TOTAL_FORCE));
            assert!((v - 2.122).abs() / 2.122 < 0.05, "n = {n}: {v}");
            let (v, _) = measured_terminal_speed(r, varying_number::robot_force(r, DIAMETER_FORCE));
            let expected = 0.5305 * (n as f32).sqrt();
            assert!((v - expected).abs() / expected < 0.05, "n = {n}: {v} vs {expected}");
        }
    }

    #[test]
    fn object_damping_gives_the_box2d_terminal_speed_too() {
        // A hexagon coasting from a known speed decays as the original's would: check the
        // steady state under a constant force applied through a robot-free scene.
        let hex = crate::games::maze::hexagon();
        let mut sim = Simulation::new(free_scene(vec![], vec![hex]), 1);
        let force = Vec2::new(30.0, 0.0);
        for _ in 0..240 {
            let body = &mut sim.world.bodies[sim.workpieces[0]];
            body.reset_forces(false);
            body.add_force(force, false);
            sim.world.step();
        }
        let m = sim.workpiece_mass(0);
        let expected = box2d_terminal_speed(force.x, m, OBJECT_DAMPING_BOX2D);
        let v = sim.workpiece_velocity(0).x;
        assert!((v - expected).abs() / expected < 0.05, "{v} vs {expected}");
    }

    #[test]
    fn bounds_containment() {
        let outer = Bounds {
            min: Vec2::new(0.0, 0.0),
            max: Vec2::new(6.0, 6.0),
        };
        assert!(outer.contains(&Bounds {
            min: Vec2::new(1.0, 1.0),
            max: Vec2::new(5.0, 5.0)
        }));
        assert!(!outer.contains(&Bounds {
            min: Vec2::new(-0.1, 1.0),
            max: Vec2::new(5.0, 5.0)
        }));
    }

    #[test]
    fn hexagon_bounds_follow_rotation() {
        let hex = Shape::regular_polygon(6, 2.0);
        let b = shape_bounds(&hex, Vec2::new(10.0, 10.0), 1.0, 0.0);
        assert!((b.max.x - 12.0).abs() < 1e-5 && (b.max.y - (10.0 + 3f32.sqrt())).abs() < 1e-5);
        // Rotated by 30°: now pointy up and down.
        let (s, c) = libm::sincosf(std::f32::consts::PI / 6.0);
        let b = shape_bounds(&hex, Vec2::new(10.0, 10.0), c, s);
        assert!((b.max.y - 12.0).abs() < 1e-5 && (b.max.x - (10.0 + 3f32.sqrt())).abs() < 1e-5);
    }

    #[test]
    fn a_clone_continues_bit_identically() {
        let game = &varying_number::GAME;
        let mut a = Simulation::for_trial(game, &ParameterValue::Integer(150), None, 5).unwrap();
        let input = |i: u32| ControlInput::keys(if i % 100 < 60 { Keys::RIGHT } else { Keys::UP });
        for i in 0..200 {
            a.step(input(i));
        }
        let mut b = a.clone();
        for i in 200..500 {
            a.step(input(i));
            b.step(input(i));
        }
        assert_eq!(a.state_hash(), b.state_hash());
    }

    #[test]
    fn the_same_seed_and_input_give_the_same_state() {
        let game = &varying_number::GAME;
        let run = || {
            let mut sim = Simulation::for_trial(game, &ParameterValue::Integer(137), None, 42).unwrap();
            for i in 0..300 {
                let k = if i % 90 < 45 {
                    Keys::RIGHT
                } else {
                    Keys::UP | Keys::RIGHT
                };
                sim.step(ControlInput::keys(k));
            }
            sim.state_hash()
        };
        assert_eq!(run(), run());
    }
}

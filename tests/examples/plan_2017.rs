//! Searches for won trials of the 2017 games shipped as experiment files (`experiments/`)
//! by beam search, as `plan_maze.rs` does for the S-maze: every few ticks each of the BEAM
//! best candidates (clones of the simulation) tries every key combination, and the best
//! children by the game's score, one per bucket of (score, swarm cell, pieces), go on. The
//! log is one a person could have typed: its first tick holds a key and no stretch without
//! keys is long enough for the page to pause. Prints the won record as JSON on stdout,
//! progress on stderr; exits with 1 if the time limit comes first. `GAME LEVEL SEED`:
//!
//! * `-- peg-in-hole 40 1` (tests/fixtures/won-peg-in-hole-n40.json, about 30 s on two
//!   cores). The block's origin follows the S-maze path of `plan_maze.rs`, which ends at the
//!   goal (18, 3.5); the block must be turned a quarter turn (angle −π/2, the tab to the
//!   right) to fit the notch, which the score asks for more strongly in the top corridor.
//! * `-- assembly 0 1` (won-assembly-noise-0.json, about a minute). Piece 0 (top left, its
//!   tab up) must come up into piece 1 (bottom right, its tab down) from below: the score is
//!   piece 0's distance from piece 1 around piece 1's body, their turn away from the start
//!   angles and, once they are near, the robots caught where the other piece goes.
//! * `-- assembly-and-delivery 1000 1` (won-assembly-and-delivery-density-1000.json, density
//!   1 as in assembly, about 6.5 minutes). The same, plus piece 0's distance from the goal;
//!   once assembled, the swarm is asked to be behind the pair to push it there.
//! * `-- puzzle 200 1` (won-puzzle-size-200.json, size 200 %, about 75 s). The sum of
//!   four contacts' distances around the anchors' bodies (each tab goes in along its own
//!   axis), with a penalty for the one dead end: pieces 0 and 2 together before piece 1
//!   meets either.
//!
//! `cargo run --release -p swarm-tests --example plan_2017 -- peg-in-hole 40 1`

use std::collections::HashSet;
use std::f32::consts::{FRAC_PI_2, PI};

use swarm_core::game::{GameDefinition, ParameterValue};
use swarm_core::games;
use swarm_core::input::{ControlInput, InputLog};
use swarm_core::sim::Simulation;
use swarm_core::trial_run::IDLE_TICKS_BEFORE_PAUSE;
use swarm_core::Vec2;
use swarm_tests::keyboard_search::playable_on_the_page;
use swarm_tests::maze_driver::swarm_mean;
use swarm_tests::planning::{along, geodesic_around, print_won_record};

const BEAM: usize = 64;
const KEYS: [u8; 9] = [0, 1, 2, 4, 8, 5, 6, 9, 10];

/// The angle `a` brought into (−π, π].
fn wrap(a: f32) -> f32 {
    let a = (a + PI).rem_euclid(2.0 * PI) - PI;
    if a <= -PI {
        a + 2.0 * PI
    } else {
        a
    }
}

/// What the search needs of a game: how good a state is, which states count as alike,
/// and how many ticks the next key combination is held.
trait Plan: Sync {
    fn score(&self, sim: &Simulation) -> f32;
    fn bucket(&self, sim: &Simulation) -> [i32; 4];
    fn decide_ticks(&self, sim: &Simulation) -> u32;
    fn describe(&self, sim: &Simulation) -> String;
}

// ---------------------------------------------------------------------------------------
// peg-in-hole

/// The block's way through the S-maze (plan_maze's), ending at the goal.
const MAZE_PATH: [Vec2; 6] = [
    Vec2::new(10.0, 16.5),
    Vec2::new(17.3, 16.3),
    Vec2::new(17.3, 9.6),
    Vec2::new(2.7, 9.6),
    Vec2::new(2.7, 3.5),
    Vec2::new(18.0, 3.5),
];
/// Where the top corridor's segment of MAZE_PATH begins (arc length).
fn top_corridor_start() -> f32 {
    MAZE_PATH.windows(2).take(4).map(|w| (w[1] - w[0]).length()).sum()
}

/// The point of `path` at arc length `s`.
fn point_at(path: &[Vec2], mut s: f32) -> Vec2 {
    for w in path.windows(2) {
        let len = (w[1] - w[0]).length();
        if s <= len {
            return w[0] + (w[1] - w[0]) * (s.max(0.0) / len);
        }
        s -= len;
    }
    path[path.len() - 1]
}

struct PegInHole {
    goal: Vec2,
    top: f32,
}

impl PegInHole {
    fn new() -> Self {
        Self {
            goal: MAZE_PATH[MAZE_PATH.len() - 1],
            top: top_corridor_start(),
        }
    }

    /// The block's progress along the maze, minus its distance from the path.
    fn progress(&self, sim: &Simulation) -> f32 {
        let (s, d) = along(&MAZE_PATH, sim.workpiece_pose(0).0);
        s - d
    }

    /// How far the block is turned from the pose that fits the notch (−π/2).
    fn turn_error(&self, sim: &Simulation) -> f32 {
        wrap(sim.workpiece_pose(0).1 + FRAC_PI_2).abs()
    }
}

/// How much a radian of the block's turn costs against a unit of progress: a little on the
/// way, more in the top corridor, where it must arrive turned.
const PEG_TURN_WEIGHT: f32 = 0.5;
const PEG_TURN_WEIGHT_TOP: f32 = 3.0;
const PEG_SWARM_WEIGHT: f32 = 0.15;
const PEG_BEHIND: f32 = 2.5;

impl Plan for PegInHole {
    fn score(&self, sim: &Simulation) -> f32 {
        if sim.is_won() {
            return f32::INFINITY;
        }
        let progress = self.progress(sim);
        let turn = if progress > self.top - 1.0 {
            PEG_TURN_WEIGHT_TOP
        } else {
            PEG_TURN_WEIGHT
        };
        let behind = point_at(&MAZE_PATH, progress - PEG_BEHIND);
        progress - turn * self.turn_error(sim) - PEG_SWARM_WEIGHT * (swarm_mean(sim) - behind).length()
    }

    fn bucket(&self, sim: &Simulation) -> [i32; 4] {
        let mean = swarm_mean(sim);
        [
            (self.progress(sim) * 2.0) as i32,
            mean.x as i32,
            mean.y as i32,
            (self.turn_error(sim) * 4.0) as i32,
        ]
    }

    fn decide_ticks(&self, sim: &Simulation) -> u32 {
        if (sim.workpiece_pose(0).0 - self.goal).length() < 2.0 {
            20
        } else {
            60
        }
    }

    fn describe(&self, sim: &Simulation) -> String {
        let (p, a) = sim.workpiece_pose(0);
        format!(
            "block ({:.2},{:.2}) angle {:.2} progress {:.2}, {:.2} from the goal",
            p.x,
            p.y,
            a,
            self.progress(sim),
            (p - self.goal).length()
        )
    }
}

// ---------------------------------------------------------------------------------------
// assembly

/// Assembly, and with `delivery` assembly-and-delivery: the assembled pair must end with
/// piece 0's origin near that point.
struct Assembly {
    delivery: Option<Vec2>,
}

/// Half the width and the height of the band above piece 1's origin that piece 0's origin
/// cannot cross (their hexagon halves), in piece 1's frame at its start angle.
const BODY_HALF_WIDTH: f32 = 4.0;
const BODY_HEIGHT: f32 = 3.5;

impl Assembly {
    /// How far piece 0's origin has to go to meet piece 1's coming up from below: straight
    /// when it is below, else around piece 1's body (the shortest way past a corner of the
    /// band it cannot cross).
    fn distance(&self, sim: &Simulation) -> f32 {
        let d = sim.workpiece_pose(0).0 - sim.workpiece_pose(1).0;
        if d.y >= 0.0 {
            return d.length();
        }
        let (w, h) = (BODY_HALF_WIDTH, BODY_HEIGHT);
        let side = w.copysign(if d.x == 0.0 { 1.0 } else { d.x });
        let low = Vec2::new(side, 0.0);
        if d.x.abs() >= w || d.y <= -h {
            // Past the side of the band, or above it: to the band's lower corner on d's
            // side, round its upper corner first if the straight way crosses the band.
            let high = Vec2::new(side, -h);
            if d.x.abs() >= w {
                (d - low).length() + w
            } else {
                (d - high).length() + h + w
            }
        } else {
            // Inside the band: out of it sideways, then in from below.
            (d - low).length() + w
        }
    }

    fn turn_error(&self, sim: &Simulation) -> f32 {
        wrap(sim.workpiece_pose(0).1).abs() + wrap(sim.workpiece_pose(1).1 - PI).abs()
    }

    /// Robots in the way of the assembly: in the half hexagon below piece 1's origin, where
    /// piece 0 goes (or in piece 1's notch), or in the half above piece 0's, where piece 1
    /// goes. Robots caught there jam the pieces short of meeting.
    fn in_the_way(&self, sim: &Simulation) -> usize {
        let (o0, o1) = (sim.workpiece_pose(0).0, sim.workpiece_pose(1).0);
        sim.robot_positions()
            .into_iter()
            .filter(|&p| {
                ((p - o1).length() < IN_THE_WAY_RADIUS && p.y > o1.y - 1.0)
                    || ((p - o0).length() < IN_THE_WAY_RADIUS && p.y < o0.y + 1.0)
            })
            .count()
    }
}

const IN_THE_WAY_RADIUS: f32 = 2.0;
const IN_THE_WAY_WEIGHT: f32 = 0.2;
const IN_THE_WAY_FROM: f32 = 3.0;

const ASSEMBLY_TURN_WEIGHT: f32 = 2.0;
/// How much a unit of piece 0's distance from the delivery point costs, against a unit of
/// the pieces' distance from each other.
const DELIVERY_WEIGHT: f32 = 0.3;
/// The pieces' distance below which the pair counts as assembled and is pushed as one.
const ASSEMBLED: f32 = 0.5;
const ASSEMBLED_BONUS: f32 = 3.0;
/// How much a unit of the swarm's distance from the place behind the assembled pair costs,
/// and how far behind piece 0's origin that place is.
const DELIVERY_SWARM_WEIGHT: f32 = 0.1;
const DELIVERY_BEHIND: f32 = 3.5;

impl Plan for Assembly {
    fn score(&self, sim: &Simulation) -> f32 {
        if sim.is_won() {
            return f32::INFINITY;
        }
        let distance = self.distance(sim);
        // Robots in the way count once the pieces are near each other, not while the
        // swarm pushes them there.
        let in_the_way = if distance < IN_THE_WAY_FROM {
            self.in_the_way(sim) as f32
        } else {
            0.0
        };
        let score = -distance - ASSEMBLY_TURN_WEIGHT * self.turn_error(sim) - IN_THE_WAY_WEIGHT * in_the_way;
        match self.delivery {
            Some(goal) => {
                let o0 = sim.workpiece_pose(0).0;
                let to_goal = goal - o0;
                let score = score - DELIVERY_WEIGHT * to_goal.length();
                if distance < ASSEMBLED {
                    // Assembled: the swarm is best placed behind the pair, away from the
                    // goal, to push it there (a bonus keeps this above not assembled).
                    let behind = o0 - to_goal.normalize_or_zero() * DELIVERY_BEHIND;
                    score + ASSEMBLED_BONUS - DELIVERY_SWARM_WEIGHT * (swarm_mean(sim) - behind).length()
                } else {
                    score
                }
            }
            None => score,
        }
    }

    fn bucket(&self, sim: &Simulation) -> [i32; 4] {
        let mean = swarm_mean(sim);
        let p1 = sim.workpiece_pose(1).0;
        [
            (self.distance(sim) * 2.0) as i32,
            mean.x as i32 / 2,
            mean.y as i32 / 2,
            (p1.x as i32 / 2) * 10 + p1.y as i32 / 2,
        ]
    }

    fn decide_ticks(&self, sim: &Simulation) -> u32 {
        if self.distance(sim) < 1.5 {
            20
        } else {
            60
        }
    }

    fn describe(&self, sim: &Simulation) -> String {
        let ((p0, a0), (p1, a1)) = (sim.workpiece_pose(0), sim.workpiece_pose(1));
        format!(
            "piece 0 ({:.2},{:.2}) {:.2}, piece 1 ({:.2},{:.2}) {:.2}, distance {:.2}, {} robots in the way",
            p0.x,
            p0.y,
            a0,
            p1.x,
            p1.y,
            a1,
            self.distance(sim),
            self.in_the_way(sim)
        )
    }
}

// ---------------------------------------------------------------------------------------
// puzzle

/// One contact of the assembled puzzle: piece `mover`'s origin meets piece `anchor`'s from
/// the side `blocked` leaves open. `blocked` is where, relative to the anchor's origin and in
/// units of the shapes' size, the mover's origin cannot go for their bodies (at the start
/// angle, π); the meeting point (0, 0) is on its open side.
struct Contact {
    mover: usize,
    anchor: usize,
    blocked: (Vec2, Vec2),
}

/// The assembled hexagon, at angle π: piece 3 top left, piece 0 top right, piece 1 right
/// and below, piece 2 bottom left. Tabs: 0's goes down into 1, 2's right into 1, 3's down
/// into 2; 3 and 0 meet along a straight edge.
const PUZZLE_CONTACTS: [Contact; 4] = [
    Contact {
        mover: 2,
        anchor: 1,
        blocked: (Vec2::new(0.0, -1.3), Vec2::new(2.0, 0.87)),
    },
    Contact {
        mover: 0,
        anchor: 1,
        blocked: (Vec2::new(-0.75, 0.0), Vec2::new(1.0, 1.74)),
    },
    Contact {
        mover: 3,
        anchor: 2,
        blocked: (Vec2::new(-1.29, 0.0), Vec2::new(1.0, 1.74)),
    },
    Contact {
        mover: 3,
        anchor: 0,
        blocked: (Vec2::new(0.0, -1.2), Vec2::new(1.75, 0.69)),
    },
];

struct Puzzle {
    /// The shapes' size (the level / 100).
    size: f32,
}

const PUZZLE_TURN_WEIGHT: f32 = 1.0;
const PUZZLE_IN_THE_WAY_WEIGHT: f32 = 0.1;
/// What a dead end (see `Puzzle::dead_end`) costs, and how near a contact counts as made
/// (in units of the shapes' size).
const PUZZLE_DEAD_END: f32 = 10.0;
const PUZZLE_MADE: f32 = 0.15;

impl Puzzle {
    /// How far each contact's mover has to go to its anchor, around the anchor's body.
    fn distances(&self, sim: &Simulation) -> [f32; 4] {
        PUZZLE_CONTACTS.map(|c| {
            let d = sim.workpiece_pose(c.mover).0 - sim.workpiece_pose(c.anchor).0;
            let (min, max) = c.blocked;
            geodesic_around(&[(min * self.size, max * self.size)], d, Vec2::ZERO)
        })
    }

    /// Whether piece 1 can no longer come in: pieces 0 and 2 are together (directly or
    /// through 3) and 1 meets neither. Its notches take 0's tab from below and 2's from
    /// the right, and no way in is both (each tab's sides are 27° off its axis).
    fn dead_end(&self, sim: &Simulation, distances: &[f32; 4]) -> bool {
        let together = (sim.workpiece_pose(0).0 - sim.workpiece_pose(2).0).length() < self.size;
        together && distances[0].min(distances[1]) > PUZZLE_MADE * self.size
    }

    fn turn_error(&self, sim: &Simulation) -> f32 {
        (0..4).map(|i| wrap(sim.workpiece_pose(i).1 - PI).abs()).sum()
    }

    /// Robots in the hexagons around the origins of contacts that are nearly made.
    fn in_the_way(&self, sim: &Simulation, distances: &[f32; 4]) -> usize {
        let near: Vec<Vec2> = PUZZLE_CONTACTS
            .iter()
            .zip(distances)
            .filter(|(_, &d)| d < 1.5 * self.size)
            .flat_map(|(c, _)| [sim.workpiece_pose(c.mover).0, sim.workpiece_pose(c.anchor).0])
            .collect();
        sim.robot_positions()
            .into_iter()
            .filter(|&p| near.iter().any(|&o| (p - o).length() < 0.9 * self.size))
            .count()
    }
}

impl Plan for Puzzle {
    fn score(&self, sim: &Simulation) -> f32 {
        if sim.is_won() {
            return f32::INFINITY;
        }
        let d = self.distances(sim);
        -d.iter().sum::<f32>()
            - PUZZLE_TURN_WEIGHT * self.turn_error(sim)
            - PUZZLE_IN_THE_WAY_WEIGHT * self.in_the_way(sim, &d) as f32
            - if self.dead_end(sim, &d) { PUZZLE_DEAD_END } else { 0.0 }
    }

    fn bucket(&self, sim: &Simulation) -> [i32; 4] {
        let mean = swarm_mean(sim);
        let d = self.distances(sim);
        [
            (d.iter().sum::<f32>() * 2.0) as i32,
            mean.x as i32 / 2,
            mean.y as i32 / 2,
            d.iter().fold(0, |acc, x| acc * 8 + (x / self.size).min(7.0) as i32),
        ]
    }

    fn decide_ticks(&self, sim: &Simulation) -> u32 {
        if self.distances(sim).iter().sum::<f32>() < 1.5 {
            20
        } else {
            60
        }
    }

    fn describe(&self, sim: &Simulation) -> String {
        let d = self.distances(sim);
        let pieces: Vec<String> = (0..4)
            .map(|i| {
                let (p, a) = sim.workpiece_pose(i);
                format!("({:.2},{:.2}) {:.2}", p.x, p.y, a)
            })
            .collect();
        format!(
            "pieces {}, contacts {:.2} {:.2} {:.2} {:.2}",
            pieces.join(" "),
            d[0],
            d[1],
            d[2],
            d[3]
        )
    }
}

// ---------------------------------------------------------------------------------------
// the search

/// One candidate of the beam: a simulation, the key runs that led to it and how many ticks
/// at its end held no key.
#[derive(Clone)]
struct Candidate {
    sim: Simulation,
    runs: Vec<(u8, u32)>,
    idle: u32,
}

/// The child of `c` that holds `keys` for `ticks` (less if it wins first).
fn child(c: &Candidate, keys: u8, ticks: u32) -> Candidate {
    let mut next = c.clone();
    let mut held = 0;
    for _ in 0..ticks {
        held += 1;
        if next.sim.step(ControlInput::keys(keys)) {
            break;
        }
    }
    next.runs.push((keys, held));
    next.idle = if keys == 0 { c.idle + held } else { 0 };
    next
}

/// Every child of the beam, in a fixed order, computed on every core.
fn children(beam: &[Candidate], plan: &dyn Plan) -> Vec<Candidate> {
    let tries: Vec<(usize, u8, u32)> = beam
        .iter()
        .enumerate()
        .flat_map(|(i, c)| {
            let ticks = plan.decide_ticks(&c.sim);
            KEYS.iter()
                // The page starts a trial with the first key and pauses after a stretch
                // without one.
                .filter(move |&&k| k != 0 || (c.sim.tick() > 0 && c.idle + ticks < IDLE_TICKS_BEFORE_PAUSE))
                .map(move |&k| (i, k, ticks))
        })
        .collect();
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(tries.len().max(1));
    let chunk = tries.len().div_ceil(threads);
    std::thread::scope(|s| {
        let handles: Vec<_> = tries
            .chunks(chunk.max(1))
            .map(|part| s.spawn(move || part.iter().map(|&(i, k, t)| child(&beam[i], k, t)).collect::<Vec<_>>()))
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("a search thread"))
            .collect()
    })
}

/// The first won candidate (`true`), or the best one at the time limit.
fn search(game: &GameDefinition, start: Simulation, plan: &dyn Plan) -> (bool, Candidate) {
    let mut beam = vec![Candidate {
        sim: start,
        runs: vec![],
        idle: 0,
    }];
    let mut last_report = 0;
    while beam[0].sim.tick() < game.max_ticks {
        let next = children(&beam, plan);
        if let Some(won) = next.iter().filter(|c| c.sim.is_won()).min_by_key(|c| c.sim.tick()) {
            return (true, won.clone());
        }
        let mut scored: Vec<(f32, [i32; 4], Candidate)> = next
            .into_iter()
            .map(|c| (plan.score(&c.sim), plan.bucket(&c.sim), c))
            .collect();
        scored.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut seen = HashSet::new();
        beam = scored
            .into_iter()
            .filter(|(_, bucket, _)| seen.insert(*bucket))
            .take(BEAM)
            .map(|(_, _, c)| c)
            .collect();
        let best = &beam[0].sim;
        if best.tick() >= last_report + 600 {
            last_report = best.tick();
            eprintln!(
                "tick {:6} score {:7.2} {}",
                best.tick(),
                plan.score(best),
                plan.describe(best)
            );
        }
    }
    (false, beam.swap_remove(0))
}

fn main() {
    // Arguments: GAME LEVEL SEED.
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("peg-in-hole", String::as_str);
    let level: u32 = args.get(2).map_or(40, |s| s.parse().expect("LEVEL is an integer"));
    let seed: u64 = args.get(3).map_or(1, |s| s.parse().expect("SEED is an integer"));
    swarm_tests::register_2017_experiments();
    let game = games::find(name).unwrap_or_else(|| panic!("no game {name:?}"));
    let plan: Box<dyn Plan> = match name {
        "peg-in-hole" => Box::new(PegInHole::new()),
        "assembly" => Box::new(Assembly { delivery: None }),
        "assembly-and-delivery" => Box::new(Assembly {
            delivery: Some(Vec2::new(17.0, 3.35)),
        }),
        "puzzle" => Box::new(Puzzle {
            size: level as f32 / 100.0,
        }),
        _ => panic!("plan_2017 plays peg-in-hole and assembly, not {name:?}"),
    };
    let parameter = ParameterValue::Integer(level);
    let start = Simulation::for_trial(game, &parameter, None, seed).expect("the game lays out its scene");
    let clock = std::time::Instant::now();
    let found = search(game, start, plan.as_ref());
    eprintln!("searched for {:.0} s", clock.elapsed().as_secs_f64());
    let (won, c) = found;
    if !won {
        eprintln!("not won by tick {}: {}", c.sim.tick(), plan.describe(&c.sim));
        std::process::exit(1);
    }
    let mut log = InputLog::new();
    let mut sim = Simulation::for_trial(game, &parameter, None, seed).unwrap();
    'replay: for (k, n) in c.runs {
        for _ in 0..n {
            log.push(ControlInput::keys(k));
            if sim.step(ControlInput::keys(k)) {
                break 'replay;
            }
        }
    }
    playable_on_the_page(&log).expect("a log a person could have typed");
    print_won_record(game, None, parameter, seed, &sim, log);
}

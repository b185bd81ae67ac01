//! Two more of the 2017 games as experiment files
//! (`experiments/assembly-and-delivery.json`, `puzzle.json`;
//! docs/notes/redux-2017-geometry.md §3, §4). Assembly-and-delivery is won assembled within
//! 0.7 of the goal, and not at 0.8 nor with its pieces apart; its pieces weigh 6.509 × the
//! level's density. The puzzle's four pieces, scaled by the level, form one hexagon without
//! overlap when their origins meet, and it is won then and not with one pair 0.15 apart;
//! they weigh Box2D's fixture sums × s², start inside the walls and apart at every size,
//! and the robots spawn clear of the puzzle's keep-out discs.

mod common;

use serde_json::{json, Value};
use swarm_core::experiment::{self, format::Experiment};
use swarm_core::game::{GameDefinition, ParameterValue, Scene, Shape, WinTest};
use swarm_core::sim::Simulation;
use swarm_core::Vec2;

const DELIVERY: &str = include_str!("../../experiments/assembly-and-delivery.json");
const PUZZLE: &str = include_str!("../../experiments/puzzle.json");
const ASSEMBLY: &str = include_str!("../../experiments/assembly.json");
const PEG_IN_HOLE: &str = include_str!("../../experiments/peg-in-hole.json");
const BLOCK_PUSHING: &str = include_str!("../../experiments/block-pushing-by-number.json");

const PI: f32 = std::f32::consts::PI;
const SQRT_3: f32 = 1.732_050_8;

/// Box2D's mass of each puzzle piece at size 1 and density 1: the sum of its fixtures'
/// areas (the notes' §4 table; P2's dropped collinear vertex changes nothing).
const PUZZLE_AREAS: [f32; 4] = [0.4381, 1.3233, 0.7934, 0.9212];
/// The puzzle's levels: the size in % of the smallest.
const PUZZLE_LEVELS: [u32; 9] = [100, 150, 200, 250, 300, 350, 400, 450, 500];

fn scene(game: &GameDefinition, level: u32, seed: u64) -> Scene {
    game.scene(&ParameterValue::Integer(level), None, seed).unwrap()
}

/// One tick of `scene` with its pieces placed at (position, angle).
fn won_with(scene: Scene, poses: &[(Vec2, f32)]) -> bool {
    common::won_with(scene, poses, Vec2::new(2.0, 18.0))
}

/// A piece's convex parts in world coordinates at (position, angle).
fn world_parts(shape: &Shape, position: Vec2, angle: f32) -> Vec<Vec<Vec2>> {
    let (sin, cos) = angle.sin_cos();
    let place = |v: &Vec2| position + Vec2::new(v.x * cos - v.y * sin, v.x * sin + v.y * cos);
    match shape {
        Shape::Compound { parts } => parts.iter().map(|p| p.iter().map(place).collect()).collect(),
        Shape::Polygon { vertices } => vec![vertices.iter().map(place).collect()],
        other => panic!("the 2017 pieces are polygons, not {other:?}"),
    }
}

fn signed_area(p: &[Vec2]) -> f32 {
    let n = p.len();
    (0..n).map(|i| p[i].perp_dot(p[(i + 1) % n])).sum::<f32>() / 2.0
}

/// The polygon counter-clockwise in the y-up sense (positive shoelace area).
fn positive(p: &[Vec2]) -> Vec<Vec2> {
    let mut p = p.to_vec();
    if signed_area(&p) < 0.0 {
        p.reverse();
    }
    p
}

/// The intersection of two convex polygons (Sutherland-Hodgman).
fn clip(subject: &[Vec2], clipper: &[Vec2]) -> Vec<Vec2> {
    let clipper = positive(clipper);
    let mut out = positive(subject);
    for i in 0..clipper.len() {
        let (a, b) = (clipper[i], clipper[(i + 1) % clipper.len()]);
        let side = |p: Vec2| (b - a).perp_dot(p - a);
        let input = std::mem::take(&mut out);
        for j in 0..input.len() {
            let (p, q) = (input[j], input[(j + 1) % input.len()]);
            let (sp, sq) = (side(p), side(q));
            if sq >= 0.0 {
                if sp < 0.0 {
                    out.push(p + (q - p) * (sp / (sp - sq)));
                }
                out.push(q);
            } else if sp >= 0.0 {
                out.push(p + (q - p) * (sp / (sp - sq)));
            }
        }
        if out.is_empty() {
            break;
        }
    }
    out
}

fn overlap_area(a: &[Vec<Vec2>], b: &[Vec<Vec2>]) -> f32 {
    let mut total = 0.0;
    for pa in a {
        for pb in b {
            let c = clip(pa, pb);
            if c.len() >= 3 {
                total += signed_area(&c).abs();
            }
        }
    }
    total
}

/// Strictly inside a convex polygon (either orientation), by more than `margin`.
fn inside(p: Vec2, polygon: &[Vec2], margin: f32) -> bool {
    let polygon = positive(polygon);
    (0..polygon.len()).all(|i| {
        let (a, b) = (polygon[i], polygon[(i + 1) % polygon.len()]);
        (b - a).perp_dot(p - a) / (b - a).length() > margin
    })
}

/// Distance from a point to a convex polygon (0 inside).
fn distance_to(p: Vec2, polygon: &[Vec2]) -> f32 {
    if inside(p, polygon, 0.0) {
        return 0.0;
    }
    (0..polygon.len())
        .map(|i| {
            let (a, b) = (polygon[i], polygon[(i + 1) % polygon.len()]);
            let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
            (p - (a + (b - a) * t)).length()
        })
        .fold(f32::INFINITY, f32::min)
}

#[test]
fn assembly_and_delivery_is_won_assembled_at_the_goal_and_not_beside_it() {
    let game = experiment::load(DELIVERY).unwrap();
    let s = scene(&game, 1000, 1);
    let goal = Vec2::new(17.0, 3.35);
    assert_eq!(s.goals.len(), 1);
    assert_eq!(s.goals[0].position, goal);
    assert_eq!(s.goals[0].shape, Shape::Circle { radius: 2.5 });
    let tick = Vec2::new(0.03, 0.0);
    let assembled_at = |at: Vec2| [(at, 0.0), (at + tick, PI)];
    assert!(won_with(s.clone(), &assembled_at(goal)), "assembled on the goal");
    assert!(
        won_with(s.clone(), &assembled_at(goal + Vec2::new(-0.65, 0.0))),
        "assembled 0.65 from the goal's centre"
    );
    assert!(
        !won_with(s.clone(), &assembled_at(goal + Vec2::new(-0.8, 0.0))),
        "assembled, but 0.8 from the goal's centre"
    );
    assert!(
        !won_with(s.clone(), &[(goal, 0.0), (goal + Vec2::new(0.15, 0.0), PI)]),
        "on the goal, but 0.15 apart"
    );
    // Piece 0 (the one starting at (3, 3)) is the one the goal test reads, as in the original.
    assert!(matches!(&s.win, WinTest::AllOf(tests) if matches!(tests[1], WinTest::PieceNear { piece: 0, .. })));
}

#[test]
fn assembly_and_delivery_pieces_weigh_six_and_a_half_times_the_level_s_density() {
    let game = experiment::load(DELIVERY).unwrap();
    for level in [100, 1000, 2500, 5000] {
        let s = scene(&game, level, 1);
        let density = level as f32 / 1000.0;
        assert_eq!(s.workpieces[0].density, density);
        // The four fixtures overlap; Box2D counted the overlaps twice (6.509 against 5.115).
        let sim = Simulation::new(s, 1);
        for i in 0..2 {
            let m = sim.workpiece_mass(i);
            assert!((m / density - 6.509).abs() < 0.01, "level {level}, piece {i}: {m}");
        }
    }
    // The swarm of assembly with the original's fixed noise and impulse 50.
    let s = scene(&game, 100, 1);
    assert_eq!((s.robots.len(), s.robots[0].radius), (100, 0.2));
    assert!((s.robots[0].max_force - 8.0).abs() < 1e-5, "{}", s.robots[0].max_force);
    assert_eq!(s.noise_max_force, 5.0);
}

#[test]
fn assembly_and_delivery_at_density_one_lays_out_as_assembly() {
    let delivery = experiment::load(DELIVERY).unwrap();
    let assembly = experiment::load(ASSEMBLY).unwrap();
    for seed in [1, 2, 3] {
        let d = scene(&delivery, 1000, seed);
        let a = scene(&assembly, 0, seed);
        assert_eq!(d.workpieces, a.workpieces, "seed {seed}");
        assert_eq!(d.robots, a.robots, "seed {seed}");
        assert_eq!(d.walls, a.walls);
    }
}

#[test]
fn the_puzzle_is_won_when_its_three_pairs_meet_and_not_with_one_pair_apart() {
    let game = experiment::load(PUZZLE).unwrap();
    for level in [100, 300, 500] {
        let s = scene(&game, level, 1);
        assert_eq!(s.workpieces.len(), 4);
        let at = Vec2::new(10.0, 10.0);
        let mut poses = [(at, PI); 4];
        assert!(won_with(s.clone(), &poses), "level {level}: assembled");
        // Piece 3 (P4) pulled 0.15 straight out of its place (at 180° it lies up-left of the
        // origin): the pair (0, 3) is 0.15 apart.
        poses[3].0 = at + Vec2::new(-1.0, -1.0).normalize() * 0.15;
        assert!(!won_with(s.clone(), &poses), "level {level}: piece 3 0.15 out");
        // Piece 2 (P3, down-left of the origin at 180°) 0.15 out: the pair (2, 1).
        let mut poses = [(at, PI); 4];
        poses[2].0 = at + Vec2::new(-1.0, 1.0).normalize() * 0.15;
        assert!(!won_with(s.clone(), &poses), "level {level}: piece 2 0.15 out");
    }
}

#[test]
fn the_puzzle_pieces_weigh_their_fixture_areas_times_the_size_squared() {
    let game = experiment::load(PUZZLE).unwrap();
    for level in PUZZLE_LEVELS {
        let size = level as f32 / 100.0;
        let sim = Simulation::new(scene(&game, level, 1), 1);
        for (i, area) in PUZZLE_AREAS.iter().enumerate() {
            let m = sim.workpiece_mass(i);
            let expected = area * size * size;
            assert!(
                (m - expected).abs() < 1e-4 * size * size,
                "level {level}, piece {i}: {m}, not {expected}"
            );
        }
    }
}

#[test]
fn the_puzzle_pieces_start_inside_the_walls_and_apart_at_every_size() {
    let game = experiment::load(PUZZLE).unwrap();
    for level in PUZZLE_LEVELS {
        let s = scene(&game, level, 1);
        let boxes: Vec<(Vec2, Vec2)> = s
            .workpieces
            .iter()
            .map(|p| {
                let vertices: Vec<Vec2> = world_parts(&p.shape, p.position, p.angle)
                    .into_iter()
                    .flatten()
                    .collect();
                let lo = vertices.iter().copied().reduce(Vec2::min).unwrap();
                let hi = vertices.iter().copied().reduce(Vec2::max).unwrap();
                (lo, hi)
            })
            .collect();
        for (i, (lo, hi)) in boxes.iter().enumerate() {
            // The walls' inner faces are at 0.4 and 19.6.
            assert!(
                lo.x > 0.4 && lo.y > 0.4 && hi.x < 19.6 && hi.y < 19.6,
                "level {level}, piece {i}: {lo} to {hi}"
            );
            for (j, (lo2, hi2)) in boxes.iter().enumerate().take(i) {
                let apart = hi.x < lo2.x || hi2.x < lo.x || hi.y < lo2.y || hi2.y < lo.y;
                assert!(apart, "level {level}: the boxes of pieces {j} and {i} meet");
            }
        }
        if level == 500 {
            // The notes' world boxes at s = 5.
            let expected = [
                ((3.0, 10.67), (6.75, 14.08)),
                ((3.0, 0.83), (8.0, 7.33)),
                ((10.0, 3.0), (16.44, 7.33)),
                ((10.0, 10.67), (15.0, 16.67)),
            ];
            for (i, ((x0, y0), (x1, y1))) in expected.into_iter().enumerate() {
                let (lo, hi) = boxes[i];
                let near = |a: f32, b: f32| (a - b).abs() < 0.01;
                assert!(
                    near(lo.x, x0) && near(lo.y, y0) && near(hi.x, x1) && near(hi.y, y1),
                    "piece {i}: {lo} to {hi}"
                );
            }
        }
    }
}

#[test]
fn the_assembled_puzzle_is_one_hexagon_with_no_overlap_between_pieces() {
    let game = experiment::load(PUZZLE).unwrap();
    for level in [100, 500] {
        let s = scene(&game, level, 1);
        let size = level as f32 / 100.0;
        let at = Vec2::new(10.0, 10.0);
        let pieces: Vec<Vec<Vec<Vec2>>> = s
            .workpieces
            .iter()
            .map(|p| world_parts(&p.shape, at, p.angle))
            .collect();
        for i in 0..4 {
            for j in 0..i {
                let o = overlap_area(&pieces[i], &pieces[j]);
                assert!(
                    o < 1e-5 * size * size,
                    "level {level}: pieces {j} and {i} overlap by {o}"
                );
            }
        }
        // The hexagon of circumradius s, pointy left and right, around the common origin.
        let hexagon: Vec<Vec2> = (0..6)
            .map(|k| {
                let a = k as f32 * PI / 3.0;
                at + Vec2::new(a.cos(), a.sin()) * size
            })
            .collect();
        // On a grid over its box: no point outside the hexagon is covered, no point is
        // covered by two pieces (but for the shared edges), and all of the hexagon but the
        // tabs' clearances is (2.564 of 2.598 · s², the notes).
        let (steps, mut in_hexagon, mut covered, mut twice) = (300, 0, 0, 0);
        for gx in 0..steps {
            for gy in 0..steps {
                let p = at
                    + Vec2::new(
                        (gx as f32 + 0.5) / steps as f32 * 2.0 - 1.0,
                        ((gy as f32 + 0.5) / steps as f32 * 2.0 - 1.0) * SQRT_3 / 2.0,
                    ) * size;
                let by = pieces
                    .iter()
                    .filter(|parts| parts.iter().any(|part| inside(p, part, 1e-4 * size)))
                    .count();
                let in_hex = inside(p, &hexagon, 0.0);
                assert!(by == 0 || in_hex, "level {level}: {p} covered outside the hexagon");
                in_hexagon += usize::from(in_hex);
                covered += usize::from(by > 0);
                twice += usize::from(by > 1);
            }
        }
        let share = covered as f32 / in_hexagon as f32;
        assert_eq!(twice, 0, "level {level}");
        assert!(
            (share - 2.564 / 2.598).abs() < 0.005,
            "level {level}: {share} of the hexagon covered"
        );
    }
}

#[test]
fn puzzle_robots_spawn_clear_of_the_discs_which_cover_the_pieces() {
    let game = experiment::load(PUZZLE).unwrap();
    for level in PUZZLE_LEVELS {
        let s_ = level as f32 / 100.0;
        let r = 0.2;
        // The original's discs (notes §4, "Robots"), written out here apart from the file.
        let discs = [
            (Vec2::new(3.0 + s_ / 3.0, 15.0 - s_ * SQRT_3 / 3.0), s_ / 2.0 + r),
            (Vec2::new(3.0 + s_ * SQRT_3 / 4.0, 3.0 + s_ / 4.0), 7.0 * s_ / 8.0 + r),
            (Vec2::new(15.0 - s_ / 4.0, 3.0 + s_ * SQRT_3 / 4.0), s_ + r),
            (
                Vec2::new(15.0 - s_ * 2f32.sqrt() / 4.0, 15.0 - s_ * 2f32.sqrt() / 4.0),
                7.0 * s_ / 8.0 + r,
            ),
        ];
        for seed in [1, 2, 3] {
            let s = scene(&game, level, seed);
            assert_eq!((s.robots.len(), s.robots[0].radius), (100, r));
            let pieces: Vec<Vec<Vec<Vec2>>> = s
                .workpieces
                .iter()
                .map(|p| world_parts(&p.shape, p.position, p.angle))
                .collect();
            for (k, ((center, radius), parts)) in discs.iter().zip(&pieces).enumerate() {
                // The disc less a robot's radius holds its piece.
                for v in parts.iter().flatten() {
                    assert!((*v - *center).length() < radius - r, "level {level}: disc {k}, {v}");
                }
            }
            for robot in &s.robots {
                let p = robot.position;
                assert!((0.7..=19.3).contains(&p.x) && (0.7..=19.3).contains(&p.y), "{p}");
                for (k, (center, radius)) in discs.iter().enumerate() {
                    assert!(
                        (p - *center).length() >= radius - 1e-4,
                        "level {level}, seed {seed}: a robot at {p} in disc {k}"
                    );
                }
                for (k, parts) in pieces.iter().enumerate() {
                    let d = parts
                        .iter()
                        .map(|part| distance_to(p, part))
                        .fold(f32::INFINITY, f32::min);
                    assert!(d > r, "level {level}, seed {seed}: a robot at {p} on piece {k}");
                }
            }
        }
    }
}

#[test]
fn the_puzzle_keeps_its_settings_of_the_original() {
    let game = experiment::load(PUZZLE).unwrap();
    let s = scene(&game, 100, 1);
    assert!((s.robots[0].max_force - 8.0).abs() < 1e-5);
    assert_eq!(s.noise_max_force, 5.0);
    for p in &s.workpieces {
        assert_eq!((p.angle, p.density, p.damping_box2d), (PI, 1.0, 5.0));
    }
    let starts: Vec<Vec2> = s.workpieces.iter().map(|p| p.position).collect();
    assert_eq!(
        starts,
        [(3.0, 15.0), (3.0, 3.0), (15.0, 3.0), (15.0, 15.0)].map(|(x, y)| Vec2::new(x, y))
    );
    // No part has a vertex in the middle of a straight edge (P2-F5's was dropped).
    for (i, p) in s.workpieces.iter().enumerate() {
        let Shape::Compound { parts } = &p.shape else {
            panic!("piece {i}")
        };
        for part in parts {
            assert_eq!(experiment::validate::non_convex_vertex(part), None, "piece {i}");
        }
    }
    assert_eq!(
        s.win,
        WinTest::PiecesWithin {
            pairs: vec![(0, 1), (2, 1), (0, 3)],
            distance: 0.1
        }
    );
}

#[test]
fn the_repository_s_files_round_trip_through_the_format_unchanged() {
    for text in [DELIVERY, PUZZLE, ASSEMBLY, PEG_IN_HOLE, BLOCK_PUSHING] {
        let parsed: Experiment = serde_json::from_str(text).unwrap();
        let written: Value = serde_json::from_str(text).unwrap();
        assert_eq!(serde_json::to_value(&parsed).unwrap(), written, "{}", parsed.name);
    }
}

#[test]
fn a_bad_scale_or_disc_is_named() {
    let mut doc: Value = serde_json::from_str(PUZZLE).unwrap();
    doc["setup"]["pieces"][1]["scale"] = json!("level / 100 - 3");
    let e = experiment::load(&doc.to_string())
        .map(|g| g.name)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("setup.pieces[1].scale (variant original, level 100, seed 1): must be above 0"),
        "{e}"
    );
    let mut doc: Value = serde_json::from_str(PUZZLE).unwrap();
    doc["setup"]["robots"]["spawn"]["uniform"]["clear_of"][2]["disc"]["radius"] = json!("s + r");
    let e = experiment::load(&doc.to_string())
        .map(|g| g.name)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("setup.robots.spawn.uniform.clear_of[2].disc.radius") && e.contains("\"s\""),
        "{e}"
    );
    // Scaled pieces are checked for overlaps at the sampled levels as laid out: P1 moved to
    // (3, 9) clears P2 at sizes 1 to 3 and reaches into it from size 4.
    let mut doc: Value = serde_json::from_str(PUZZLE).unwrap();
    doc["setup"]["pieces"][0]["at"]["point"] = json!([3, 9]);
    let e = experiment::load(&doc.to_string())
        .map(|g| g.name)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("setup.pieces[1] (variant original, level 400, seed 1): starts overlapping piece 0"),
        "{e}"
    );
}

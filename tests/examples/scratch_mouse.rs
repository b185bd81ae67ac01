use swarm_core::game::ParameterValue;
use swarm_core::games;
use swarm_core::input::ControlInput;
use swarm_core::sim::Simulation;
use swarm_core::Vec2;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let ctl = args.get(1).cloned().unwrap_or("attractive".into());
    let mut base = Simulation::for_trial(&games::varying_control::GAME, &ParameterValue::Choice(ctl.clone()), None, 1).unwrap();
    // gather the swarm at staging point left of block 2 (8.5,15): go around via (3,8) then (3,15)?
    let route = [Vec2::new(3.0, 6.0), Vec2::new(2.5, 12.0), Vec2::new(6.5, 12.5), Vec2::new(6.3, 15.0)];
    for p in route {
        for _ in 0..120 {
            base.step(ControlInput::pointer(p));
        }
        let m = base.swarm_moments().unwrap();
        eprintln!("after {:?}: mean {:?}", p, m.mean);
    }
    for i in 0..6 {
        eprintln!("block {i} {:?}", base.workpiece_pose(i));
    }
    for a in [-1.5f32, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5, 2.0, 3.0] {
        let mut s = base.clone();
        let b0 = s.workpiece_pose(2).0;
        for t in 0..120 {
            let b = s.workpiece_pose(2).0;
            s.step(ControlInput::pointer(b + Vec2::new(a, 0.0)));
            if t == 29 || t == 119 {
                let b = s.workpiece_pose(2);
                let m = s.swarm_moments().unwrap().mean;
                eprintln!("a {a:5.1} t {t:3}: block moved {:?} angle {:.2} swarm rel {:?}", b.0 - b0, b.1, m - b.0);
            }
        }
    }
}

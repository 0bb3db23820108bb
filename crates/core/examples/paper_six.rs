//! The paper's six configurations with its published gains (Tables 3 and 6), on the dynamic
//! plant and on the ideal kinematic plant: `cargo run --release -p waylay-core --example paper_six`.

use waylay_core::closed_loop::LoopConfig;
use waylay_core::sim::{PlantKind, Scenario, Simulation};
use waylay_core::{Controller, ControllerKind, HeadingKind, HeadingStrategy};

fn main() {
    let strategies = [
        ("theta_r", HeadingStrategy::Reference),
        ("theta_TR", HeadingStrategy::line_of_sight()),
        ("theta_TVR", HeadingStrategy::intercept()),
    ];
    for plant in [PlantKind::Dynamic, PlantKind::Kinematic] {
        println!("{plant:?}");
        println!(
            "{:<14} {:<10} {:>10} {:>10} {:>8} {:>8} {:>10} {:>6}",
            "controller", "heading", "J_ctrl", "J_track", "conv_c", "conv_t", "peak_v", "guard"
        );
        for (heading, (name, strategy)) in HeadingKind::PAPER.into_iter().zip(strategies.iter()) {
            for kind in [ControllerKind::SlidingMode, ControllerKind::Backstepping] {
                let (ctrl, c) = (kind.name(), Controller::paper_tuned(kind, heading));
                let s = Scenario {
                    closed_loop: LoopConfig {
                        strategy: *strategy,
                        controller: c,
                        plant_kind: plant,
                        ..LoopConfig::paper()
                    },
                    ..Scenario::<f64>::paper()
                };
                match Simulation::new(s).unwrap().run(&mut ()) {
                    Ok(r) => {
                        let m = r.metrics;
                        println!(
                            "{ctrl:<14} {name:<10} {:>10.4} {:>10.4} {:>8} {:>8} {:>10.2} {:>6}",
                            m.control.itse,
                            m.tracking.itse,
                            m.control.convergence_time.map_or("-".into(), |t| format!("{t:.3}")),
                            m.tracking.convergence_time.map_or("-".into(), |t| format!("{t:.3}")),
                            m.peak_v,
                            m.guard_ticks
                        );
                    }
                    Err(e) => println!("{ctrl:<14} {name:<10} failed: {e}"),
                }
            }
        }
    }
}

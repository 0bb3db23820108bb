//! The paper's six configurations with its published gains (Tables 3 and 6), on the dynamic
//! plant and on the ideal kinematic plant: `cargo run --release -p waylay-core --example paper_six`.

use waylay_core::sim::{PlantKind, Scenario, Simulation};
use waylay_core::{Backstepping, Controller, HeadingStrategy, KinematicController, SlidingMode};

fn main() {
    let strategies = [
        ("theta_r", HeadingStrategy::Reference),
        ("theta_TR", HeadingStrategy::line_of_sight()),
        ("theta_TVR", HeadingStrategy::intercept()),
    ];
    let smc = [(32.5166, 44.9584), (0.9444, 82.9444), (13.1741, 32.7398)];
    let bs = [(37.2667, 100.0), (94.2135, 18.2315), (55.1726, 100.0)];
    for plant in [PlantKind::Dynamic, PlantKind::Kinematic] {
        println!("{plant:?}");
        println!(
            "{:<14} {:<10} {:>10} {:>10} {:>8} {:>8} {:>10} {:>6}",
            "controller", "heading", "J_ctrl", "J_track", "conv_c", "conv_t", "peak_v", "guard"
        );
        for (i, (name, strategy)) in strategies.iter().enumerate() {
            for ctrl in ["sliding_mode", "backstepping"] {
                let mut c = if ctrl == "sliding_mode" {
                    Controller::SlidingMode(SlidingMode::default())
                } else {
                    Controller::Backstepping(Backstepping::default())
                };
                if ctrl == "sliding_mode" {
                    c.set_param("g1", smc[i].0).unwrap();
                    c.set_param("g2", smc[i].1).unwrap();
                } else {
                    c.set_param("a", bs[i].0).unwrap();
                    c.set_param("bd", bs[i].1).unwrap();
                }
                let s = Scenario {
                    strategy: *strategy,
                    controller: c,
                    plant_kind: plant,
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

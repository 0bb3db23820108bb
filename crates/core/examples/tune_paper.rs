//! Tunes FOSMC's g1, g2 on the paper's scenario (interception heading, cost on the control error)
//! with MATLAB's defaults (swarm of 20 for 2 gains) until the stall stop, and reports the time:
//! `cargo run --release -p waylay-core --example tune_paper`.
use std::time::Instant;
use waylay_core::tune::{GainObjective, Swarm, SwarmOptions};

fn main() {
    let objective = GainObjective::paper();
    let start = Instant::now();
    let r = Swarm::new(SwarmOptions::default(), objective.bounds(), 1, &objective)
        .unwrap()
        .run(&objective, &mut ());
    println!(
        "g = ({:.4}, {:.4}), J = {:.5}, {} iterations, {} evaluations, {:?}, {} failed runs, {:.2} s on {} threads",
        r.best_position[0],
        r.best_position[1],
        r.best_cost,
        r.iterations,
        r.evaluations,
        r.stop_reason,
        objective.failures(),
        start.elapsed().as_secs_f64(),
        rayon::current_num_threads()
    );
}

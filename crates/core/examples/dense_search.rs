//! A dense search of the paper's tuning problem, independent of the swarm: FOSMC's g1, g2 in
//! [0.1, 100] on the paper's scenario (interception heading, cost on the control error), first on
//! a 300 x 300 grid, then three rounds of 41 x 41 grids around the 12 best points, each round over
//! a box four grid cells wide (more rounds with an argument). Prints the best of each round:
//! `cargo run --release -p waylay-core --example dense_search`.
use std::time::Instant;
use waylay_core::tune::{landscape, Bounds, GainObjective};

/// The `k` best finite points of a grid, as `(x, y, cost)`.
fn best_points(l: &waylay_core::tune::Landscape, k: usize) -> Vec<(f64, f64, f64)> {
    let nx = l.xs.len();
    let mut all: Vec<(f64, f64, f64)> = l
        .costs
        .iter()
        .enumerate()
        .filter(|(_, c)| c.is_finite())
        .map(|(i, c)| (l.xs[i % nx], l.ys[i / nx], *c))
        .collect();
    all.sort_by(|a, b| a.2.total_cmp(&b.2));
    all.truncate(k);
    all
}

fn main() {
    let objective = GainObjective::paper();
    let start = Instant::now();
    let full = objective.bounds();
    let n = 300;
    let grid = landscape(&objective, &full, &[0.0, 0.0], n, n);
    let mut cell = (100.0 - 0.1) / (n - 1) as f64;
    let mut points = best_points(&grid, 12);
    let mut evaluations = n * n;
    println!("grid {n}x{n}: best {:?} ({:.1} s)", points[0], start.elapsed().as_secs_f64());
    let rounds: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(3);
    for round in 1..=rounds {
        let mut next = Vec::new();
        for &(x, y, _) in &points {
            let b = Bounds::new(vec![
                ((x - 2.0 * cell).max(0.1), (x + 2.0 * cell).min(100.0)),
                ((y - 2.0 * cell).max(0.1), (y + 2.0 * cell).min(100.0)),
            ])
            .unwrap();
            let l = landscape(&objective, &b, &[0.0, 0.0], 41, 41);
            evaluations += 41 * 41;
            next.extend(best_points(&l, 12));
        }
        next.sort_by(|a, b| a.2.total_cmp(&b.2));
        next.dedup_by(|a, b| a.0 == b.0 && a.1 == b.1);
        next.truncate(12);
        points = next;
        cell *= 4.0 / 40.0;
        println!(
            "round {round}: best g1 = {:.6}, g2 = {:.6}, J = {:.8} ({evaluations} evaluations, {:.1} s)",
            points[0].0,
            points[0].1,
            points[0].2,
            start.elapsed().as_secs_f64()
        );
    }
}

//! A simulation the page steps and draws.

use wasm_bindgen::prelude::*;
use waylay_core::sim::{trace_row, Observer, RunSummary, Simulation, StepRecord, TRACE_COLUMNS};
use waylay_core::trajectory::Trajectory;
use waylay_core::tune::Metric;
use waylay_scenario::load_str;

/// The most samples [`Playground::reference_path`] takes, whatever it is asked.
const MAX_PATH_SAMPLES: u32 = 20_000;

/// The quantities of a sample, in the order of the state and of each trace row: the columns of
/// the CLI's `trace.csv`.
pub const FIELDS: [&str; 27] = TRACE_COLUMNS;
const N: usize = FIELDS.len();

/// Keeps the latest sample and every `decimation`-th one.
struct Recorder {
    state: [f64; N],
    rows: Vec<f64>,
    decimation: usize,
    latest_kept: bool,
}

impl Observer<f64> for Recorder {
    fn observe(&mut self, r: &StepRecord<f64>) {
        self.state = trace_row(r);
        self.latest_kept = r.step.is_multiple_of(self.decimation);
        if self.latest_kept {
            self.rows.extend_from_slice(&self.state);
        }
    }
}

/// A run built from scenario TOML, stepped by the page.
#[wasm_bindgen]
pub struct Playground {
    /// The scenario's title (the summary's `scenario`).
    title: String,
    /// The run, which owns the scenario.
    sim: Simulation<f64>,
    recorder: Recorder,
    done: bool,
}

#[wasm_bindgen]
impl Playground {
    /// Builds the run from the text of the file named `file` (the name its messages give);
    /// throws the CLI's message for a bad scenario.
    #[wasm_bindgen(constructor)]
    pub fn new(toml: &str, file: &str) -> Result<Playground, JsError> {
        let loaded = load_str(file, toml).map_err(crate::js_error)?;
        let (title, decimation) = (loaded.title(), loaded.trace_decimation.max(1));
        let sim = Simulation::new(loaded.scenario).map_err(|e| JsError::new(&format!("error: {e}")))?;
        let capacity = (sim.total_steps() / decimation + 2) * N;
        Ok(Playground {
            title,
            sim,
            recorder: Recorder {
                state: [f64::NAN; N],
                rows: Vec::with_capacity(capacity),
                decimation,
                latest_kept: false,
            },
            done: false,
        })
    }

    /// Takes up to `n` samples; returns whether the run goes on. Throws if the run fails, and at
    /// its end if an integral overflowed, with the command line's message for the same file.
    pub fn step(&mut self, n: u32) -> Result<bool, JsError> {
        for _ in 0..n {
            if self.done {
                break;
            }
            let failed = match self.sim.step(&mut self.recorder) {
                Ok(true) => None,
                Ok(false) => {
                    self.done = true;
                    // The last sample always enters the trace.
                    if !self.recorder.latest_kept {
                        let s = self.recorder.state;
                        self.recorder.rows.extend_from_slice(&s);
                    }
                    self.sim.overflow()
                }
                Err(e) => {
                    self.done = true;
                    Some(e)
                }
            };
            if let Some(e) = failed {
                return Err(JsError::new(&format!("error: the run failed: {e}")));
            }
        }
        Ok(!self.done)
    }

    /// Whether the horizon is reached.
    pub fn finished(&self) -> bool {
        self.done
    }

    /// Address of the latest sample (`FIELDS.len()` f64 values) in wasm memory.
    pub fn state_ptr(&self) -> usize {
        self.recorder.state.as_ptr() as usize
    }

    /// Address of the trace (rows of `FIELDS.len()` f64 values) in wasm memory; it moves when the
    /// trace grows, so read it again after each `step`.
    pub fn trace_ptr(&self) -> usize {
        self.recorder.rows.as_ptr() as usize
    }

    /// Number of f64 values in the trace.
    pub fn trace_len(&self) -> usize {
        self.recorder.rows.len()
    }

    /// The field names of a sample.
    pub fn fields() -> Vec<String> {
        FIELDS.iter().map(|s| s.to_string()).collect()
    }

    /// The horizon (s).
    pub fn horizon(&self) -> f64 {
        self.sim.scenario().closed_loop.horizon
    }

    /// The summary so far, the JSON `waylay simulate --json` prints (equal to it at the horizon),
    /// on one line: the page indents it for a download, which keeps the pretty printer's code out
    /// of the module.
    pub fn summary_json(&self) -> String {
        let s = RunSummary::new(&self.title, self.sim.scenario(), &self.sim.metrics());
        serde_json::to_string(&s).unwrap_or_default()
    }

    /// The metrics so far, in the order of `Metric::ALL` (the specs' `measures`); NaN for a
    /// convergence that has not happened. No JSON: the page reads them every frame.
    pub fn metric_values(&self) -> Vec<f64> {
        let m = self.sim.metrics();
        Metric::ALL.iter().map(|k| k.measured(&m).unwrap_or(f64::NAN)).collect()
    }

    /// The reference's position at `samples` times spread evenly over `[0, horizon]` (at least
    /// 2, at most 20,000), as `x0, y0, x1, y1, ...` (m): the path drawn before the run.
    pub fn reference_path(&self, samples: u32) -> Vec<f64> {
        let n = samples.clamp(2, MAX_PATH_SAMPLES);
        let reference = &self.sim.scenario().reference;
        let horizon = self.sim.scenario().closed_loop.horizon;
        (0..n)
            .flat_map(|i| {
                let s = reference.sample(horizon * f64::from(i) / f64::from(n - 1));
                [s.pose.x, s.pose.y]
            })
            .collect()
    }

    /// The reference's pose at `t` (s) as `[x (m), y (m), theta (rad)]`.
    pub fn target_pose(&self, t: f64) -> Vec<f64> {
        let s = self.sim.scenario().reference.sample(t);
        vec![s.pose.x, s.pose.y, s.pose.theta]
    }

    /// Convergence time of the tracking error so far (s), if any.
    pub fn convergence_time(&self) -> Option<f64> {
        self.sim.metrics().tracking.convergence_time
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAPER: &str = include_str!("../../../scenarios/paper-circle.toml");

    #[test]
    fn a_whole_run_gives_the_cli_summary() {
        let mut p =
            Playground::new(PAPER, "scenario.toml").unwrap_or_else(|_| panic!("the paper's scenario loads"));
        while p.step(997).unwrap_or(false) {}
        assert!(p.finished());
        let loaded = load_str("scenario.toml", PAPER).unwrap();
        let r = Simulation::new(loaded.scenario.clone()).unwrap().run(&mut ()).unwrap();
        let cli = RunSummary::new(&loaded.title(), &loaded.scenario, &r.metrics);
        assert_eq!(p.summary_json(), serde_json::to_string(&cli).unwrap());
        // Every 10th of the 10,001 samples, with the last one, in rows of FIELDS.
        assert_eq!(p.trace_len(), 1001 * N);
        assert_eq!(p.recorder.rows[p.trace_len() - N], 10.0);
        assert_eq!(p.recorder.state[0], 10.0);
        // The metrics without JSON are the summary's numbers, in the order of Metric::ALL.
        let values = p.metric_values();
        for (m, v) in Metric::ALL.iter().zip(&values) {
            assert_eq!(m.measured(&r.metrics).unwrap_or(f64::NAN).to_bits(), v.to_bits(), "{}", m.name());
        }
        assert_eq!(values[0], cli.itse_tracking);
    }

    #[test]
    fn the_reference_path_spans_the_horizon_and_is_bounded() {
        let p = Playground::new(PAPER, "paper.toml").unwrap_or_else(|_| panic!("loads"));
        let path = p.reference_path(5);
        // Eq. 27's circle from (4, 0), at 1 rad/s: a quarter turn every pi/2 s.
        assert_eq!(path.len(), 10);
        assert_eq!((path[0], path[1]), (4.0, 0.0));
        assert_eq!(p.target_pose(0.0), vec![4.0, 0.0, core::f64::consts::FRAC_PI_2]);
        let end = p.target_pose(10.0);
        assert!((path[8] - end[0]).abs() < 1e-12 && (path[9] - end[1]).abs() < 1e-12);
        assert_eq!(p.reference_path(0).len(), 4);
        assert_eq!(p.reference_path(u32::MAX).len(), 2 * MAX_PATH_SAMPLES as usize);
    }
}

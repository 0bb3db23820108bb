//! `waylay-ros sim FILE`: the scenario's robot as a ROS 2 node, in real time. At each control
//! tick it takes the newest `cmd_vel`, runs the scenario's plant (its sensors, noise, latency
//! and limits included) over the tick with it, and publishes the robot's odometry as its
//! sensors give it and the target's true state. To the controller across the wire it is the
//! robot of `waylay simulate`, with one more tick of latency: a command answers the odometry of
//! one tick and acts from the next.

use crate::drive::TargetKind;
use crate::wire::{self, Place, COMMANDS};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};
use waylay_core::closed_loop::{Measurement, Observer, StepRecord};
use waylay_core::sim::{RunSummary, Scenario, Simulation};
use waylay_core::trajectory::Trajectory;
use waylay_core::{TargetState, Velocity};
use waylay_ros_msgs::convert::{odometry, pose, velocity};
use waylay_ros_msgs::msgs::{Odometry, PoseStamped, Time, Twist, TwistStamped};
use waylay_ros_msgs::{Frames, RunRecorder, Topics};

/// What the simulated robot is told besides the scenario.
#[derive(Clone, Debug)]
pub struct Options {
    /// Its place on the graph.
    pub place: Place,
    /// The topics it publishes and hears.
    pub topics: Topics,
    /// How it publishes the target.
    pub target_kind: TargetKind,
    /// Whether the commands it hears are stamped.
    pub stamped: bool,
    /// The frames.
    pub frames: Frames,
    /// Record the run here (MCAP, as `waylay simulate --mcap`).
    pub record: Option<std::path::PathBuf>,
}

/// What the run heard.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Report {
    /// Control ticks run.
    pub ticks: u64,
    /// Ticks with a command that arrived since the last tick.
    pub fresh_commands: u64,
    /// Ticks that held the last command (none arrived in time) or zero (none yet).
    pub held_commands: u64,
    /// Commands dropped: a field not finite.
    pub dropped_commands: u64,
    /// Commands whose bytes were not the message.
    pub malformed_commands: u64,
}

enum CmdSub {
    Stamped(ros2_client::Subscription<TwistStamped>),
    Plain(ros2_client::Subscription<Twist>),
}

impl CmdSub {
    /// The newest finite command waiting, if any.
    fn newest(&self, report: &mut Report) -> Option<Velocity<f64>> {
        let twists: Vec<Twist> = match self {
            Self::Stamped(s) => {
                wire::drain(s, &mut report.malformed_commands).into_iter().map(|m| m.twist).collect()
            }
            Self::Plain(s) => wire::drain(s, &mut report.malformed_commands),
        };
        let mut newest = None;
        for t in twists {
            let u = velocity(&t);
            if u.is_finite() {
                newest = Some(u);
            } else {
                report.dropped_commands += 1;
            }
        }
        newest
    }
}

enum TargetPub {
    Odometry(ros2_client::Publisher<Odometry>),
    Pose(ros2_client::Publisher<PoseStamped>),
}

/// The simulated robot's end of the wire.
struct Wire {
    odom: ros2_client::Publisher<Odometry>,
    target: TargetPub,
    cmd: CmdSub,
    frames: Frames,
    /// Kept as long as its endpoints: it is what the graph lists.
    _node: ros2_client::Node,
}

impl Wire {
    fn new(o: &Options) -> Result<Self, String> {
        let mut node = wire::node(&o.place)?;
        let (ns, t) = (o.place.namespace.as_str(), &o.topics);
        let target = match o.target_kind {
            TargetKind::Odometry => TargetPub::Odometry(wire::publish(&mut node, &t.target, ns, COMMANDS)?),
            TargetKind::Pose => TargetPub::Pose(wire::publish(&mut node, &t.target, ns, COMMANDS)?),
        };
        let cmd = if o.stamped {
            CmdSub::Stamped(wire::subscribe(&mut node, &t.cmd_vel, ns, COMMANDS)?)
        } else {
            CmdSub::Plain(wire::subscribe(&mut node, &t.cmd_vel, ns, COMMANDS)?)
        };
        let odom = wire::publish::<Odometry>(&mut node, &t.odom, ns, COMMANDS)?;
        Ok(Self { odom, target, cmd, frames: o.frames.clone(), _node: node })
    }

    /// Publishes what the robot's sensors gave (`seen`) and the target's true state, at `stamp`.
    fn publish(&self, seen: &Measurement<f64>, target: &TargetState<f64>, stamp: Time) {
        let f = &self.frames;
        let u = seen.velocity.unwrap_or_default();
        let _ = self.odom.publish(odometry(&seen.pose, u, stamp, &f.odom, &f.base));
        match &self.target {
            TargetPub::Odometry(p) => {
                let u = Velocity::new(target.v, target.w);
                let _ = p.publish(odometry(&target.pose, u, stamp, &f.odom, &f.target));
            }
            TargetPub::Pose(p) => {
                let header = waylay_ros_msgs::convert::header(stamp, &f.odom);
                let _ = p.publish(PoseStamped { header, pose: pose(&target.pose) });
            }
        }
    }

    /// Waits for the first command (a zero included), `None` when stopped first.
    fn first_command(&self, report: &mut Report, stop: &AtomicBool) -> Option<Velocity<f64>> {
        while !stop.load(Ordering::Relaxed) {
            if let Some(u) = self.cmd.newest(report) {
                return Some(u);
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        None
    }
}

/// Runs the robot to the scenario's horizon, or until `stop`; returns the run's summary.
pub fn run(
    s: &Scenario<f64>,
    title: &str,
    o: &Options,
    stop: &AtomicBool,
) -> Result<(RunSummary, Report), String> {
    let wire = Wire::new(o)?;
    let mut recorder = o.record.as_deref().map(|p| start_recording(s, p, o)).transpose()?;
    let mut sim = Simulation::new(s.clone()).map_err(|e| e.to_string())?;
    let mut report = Report::default();
    // The robot stands until it is first commanded: its clock starts with a controller on the
    // wire, as the simulator's starts with its own.
    eprintln!("waylay-ros sim: waiting for the first command on {}", o.topics.cmd_vel);
    if let Some(first) = wire.first_command(&mut report, stop) {
        let mut watch = |r: &StepRecord<f64>| {
            if let Some(rec) = recorder.as_mut() {
                rec.observe(r);
            }
        };
        drive_to_horizon(s, &mut sim, &wire, first, &mut report, stop, &mut watch)?;
    }
    if let (Some(r), Some(p)) = (recorder, &o.record) {
        crate::recording::persist(r.finish()?, p)?;
    }
    Ok((RunSummary::new(title, s, &sim.metrics()), report))
}

/// The real-time loop: each control tick takes the newest command, steps the tick (where the
/// sensors are read), publishes them, then steps to the next tick and waits for its time.
fn drive_to_horizon(
    s: &Scenario<f64>,
    sim: &mut Simulation<f64>,
    wire: &Wire,
    mut command: Velocity<f64>,
    report: &mut Report,
    stop: &AtomicBool,
    watch: &mut impl Observer<f64>,
) -> Result<(), String> {
    let failed = |e| format!("the run failed: {e}");
    let (epoch, start) = (crate::drive::now().as_secs(), Instant::now());
    let period = s.closed_loop.dt * f64::from(s.closed_loop.control_every.max(1));
    let mut fresh = true;
    while !stop.load(Ordering::Relaxed) && !sim.is_finished() {
        if fresh {
            report.fresh_commands += 1;
        } else {
            report.held_commands += 1;
        }
        let (t, stamp) = (sim.time_now(), Time::from_secs(epoch + sim.time_now()));
        sim.step_commanded(Some(command), watch).map_err(failed)?;
        if let Some(seen) = sim.seen() {
            wire.publish(&seen, &s.reference.sample(t), stamp);
        }
        for _ in 1..s.closed_loop.control_every.max(1) {
            if sim.is_finished() {
                break;
            }
            sim.step_commanded(None, watch).map_err(failed)?;
        }
        report.ticks += 1;
        let due = start + Duration::from_secs_f64(period * report.ticks as f64);
        std::thread::sleep(due.saturating_duration_since(Instant::now()));
        let newest = wire.cmd.newest(report);
        fresh = newest.is_some();
        command = newest.unwrap_or(command);
    }
    Ok(())
}

fn start_recording(
    s: &Scenario<f64>,
    path: &std::path::Path,
    o: &Options,
) -> Result<RunRecorder<tempfile::NamedTempFile>, String> {
    let tmp = crate::recording::temporary(path)?;
    RunRecorder::new(tmp, o.topics.clone(), o.frames.clone(), &waylay_ros_msgs::reference_path(s))
}

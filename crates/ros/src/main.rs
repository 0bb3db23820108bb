//! `waylay-ros`: waylay on a ROS 2 graph, over DDS, with no ROS installation. `drive` is the
//! controller a robot runs; `sim` is a scenario's robot for it to drive on the same wire.

mod drive;
mod follower;
mod guard;
mod recording;
mod sim;
mod wire;

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use waylay_ros_msgs::{Frames, Topics};

#[derive(Parser)]
#[command(
    name = "waylay-ros",
    version,
    about = "waylay's heading and controller as a ROS 2 node (DDS, no ROS install)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Drives a robot: hears its odometry and the target, publishes cmd_vel at the scenario's
    /// control rate within the robot's limits. Zero command when either is unheard for the
    /// timeout, and on Ctrl-C or SIGTERM.
    ///
    /// Example: waylay-ros drive tuned.toml --target-topic /target/odom
    Drive(DriveArgs),
    /// Simulates the scenario's robot as a node: hears cmd_vel, publishes its odometry (as its
    /// sensors give it) and the target's state, in real time, to the horizon.
    ///
    /// Example: waylay-ros sim scenarios/turtlebot3-burger.toml
    Sim(SimArgs),
}

/// `waylay-ros drive`'s arguments.
#[derive(Args)]
struct DriveArgs {
    /// The scenario file (TOML): its [heading], [controller], limits and stand-off.
    file: PathBuf,
    #[command(flatten)]
    wire: WireArgs,
    /// Zero command when the odometry or the target is older than this (s).
    #[arg(long, default_value_t = 0.5)]
    timeout: f64,
    /// Stop after this long (s).
    #[arg(long)]
    duration: Option<f64>,
    /// Record what the node heard and sent here (MCAP, ROS 2 CDR).
    #[arg(long, value_name = "FILE")]
    record: Option<PathBuf>,
    /// Print the run's counts as JSON at the end.
    #[arg(long)]
    json: bool,
}

/// `waylay-ros sim`'s arguments.
#[derive(Args)]
struct SimArgs {
    /// The scenario file (TOML).
    file: PathBuf,
    #[command(flatten)]
    wire: WireArgs,
    /// Record the run here, as `waylay simulate --mcap` does.
    #[arg(long, value_name = "FILE")]
    record: Option<PathBuf>,
}

/// Where the node sits on the graph and what it calls things (ROS 2's conventions).
#[derive(Args, Clone)]
struct WireArgs {
    /// The DDS domain id (ROS 2 accepts 0 to 232: above that the ports DDS derives from it overflow).
    #[arg(long, env = "ROS_DOMAIN_ID", default_value_t = 0, value_parser = clap::value_parser!(u16).range(0..=232))]
    domain_id: u16,
    /// The node's name.
    #[arg(long, default_value = "waylay")]
    node_name: String,
    /// The node's namespace.
    #[arg(long, default_value = "/")]
    namespace: String,
    /// The robot's odometry (nav_msgs/msg/Odometry).
    #[arg(long, default_value = "/odom")]
    odom_topic: String,
    /// The target's state.
    #[arg(long, default_value = "/target/odom")]
    target_topic: String,
    /// The target's message type.
    #[arg(long, value_enum, default_value = "odometry")]
    target_type: drive::TargetKind,
    /// The velocity command.
    #[arg(long, default_value = "/cmd_vel")]
    cmd_vel_topic: String,
    /// cmd_vel as geometry_msgs/msg/TwistStamped (Jazzy, Nav2's default); false: Twist (Humble).
    #[arg(long, default_value_t = true, action = clap::ArgAction::Set)]
    enable_stamped_cmd_vel: bool,
    /// The odometry frame.
    #[arg(long, default_value = "odom")]
    odom_frame: String,
    /// The robot's base frame (base_footprint on a TurtleBot3).
    #[arg(long, default_value = "base_link")]
    base_frame: String,
}

impl WireArgs {
    /// Every name checked before the node joins the graph: a bad one is the user's to fix.
    fn check(&self) -> Result<(), String> {
        ros2_client::NodeName::new(&self.namespace, &self.node_name).map_err(|e| {
            format!("--node-name {:?} in --namespace {:?}: {e:?}", self.node_name, self.namespace)
        })?;
        for (flag, topic) in [
            ("--odom-topic", &self.odom_topic),
            ("--target-topic", &self.target_topic),
            ("--cmd-vel-topic", &self.cmd_vel_topic),
        ] {
            wire::topic_name(topic, &self.namespace).map_err(|e| format!("{flag}: {e}"))?;
        }
        Ok(())
    }

    fn place(&self) -> wire::Place {
        wire::Place {
            domain: self.domain_id,
            name: self.node_name.clone(),
            namespace: self.namespace.clone(),
        }
    }
    fn frames(&self) -> Frames {
        Frames { odom: self.odom_frame.clone(), base: self.base_frame.clone(), ..Frames::default() }
    }
    fn topics(&self) -> Topics {
        Topics {
            odom: self.odom_topic.clone(),
            target: self.target_topic.clone(),
            cmd_vel: self.cmd_vel_topic.clone(),
            ..Topics::default()
        }
    }
}

/// A flag the first Ctrl-C or SIGTERM sets; the loops check it every millisecond.
fn stop_flag() -> Result<Arc<AtomicBool>, String> {
    let stop = Arc::new(AtomicBool::new(false));
    let s = stop.clone();
    ctrlc::set_handler(move || s.store(true, Ordering::Relaxed))
        .map_err(|e| format!("cannot catch signals: {e}"))?;
    Ok(stop)
}

fn checked_positive(name: &str, v: f64) -> Result<(), String> {
    // As a Duration, so that a huge value is refused here rather than overflowing one later.
    if v > 0.0 && std::time::Duration::try_from_secs_f64(v).is_ok() {
        Ok(())
    } else {
        let shown = if v.abs() >= 1e6 { format!("{v:e}") } else { v.to_string() };
        Err(format!("{name} {shown}: expected a finite number of seconds > 0 (at most about 1.8e19)"))
    }
}

/// An error: the exit code (2 for bad input) and the message.
type Failure = (u8, String);

fn input(e: String) -> Failure {
    (2, e)
}

fn run(cli: Cli) -> Result<(), Failure> {
    let stop = stop_flag().map_err(|e| (1, e))?;
    match cli.command {
        Command::Drive(args) => drive_command(args, &stop),
        Command::Sim(args) => sim_command(args, &stop),
    }
}

fn drive_command(a: DriveArgs, stop: &AtomicBool) -> Result<(), Failure> {
    let DriveArgs { file, wire, timeout, duration, record, json } = a;
    wire.check().map_err(input)?;
    checked_positive("--timeout", timeout).map_err(input)?;
    if let Some(d) = duration {
        checked_positive("--duration", d).map_err(input)?;
    }
    let f = waylay_scenario::load(&file).map_err(|e| input(e.to_string()))?;
    if let Some(why) = record.as_deref().and_then(recording::refusal) {
        return Err(input(why));
    }
    if let Some(why) = drive::refusal(&f.scenario, wire.target_type) {
        return Err(input(format!("{}: {why}", file.display())));
    }
    let topics = wire.topics();
    let o = drive::Options {
        place: wire.place(),
        odom: topics.odom,
        target: topics.target,
        target_kind: wire.target_type,
        cmd_vel: topics.cmd_vel,
        stamped: wire.enable_stamped_cmd_vel,
        frames: wire.frames(),
        timeout,
        duration,
        record,
    };
    let c = &f.scenario.closed_loop;
    eprintln!(
        "waylay-ros drive: {} ({} with {}), {:.0} Hz, hearing {} and {}, publishing {}",
        f.title(),
        c.controller.name(),
        c.strategy.name(),
        1.0 / c.control_period(),
        o.odom,
        o.target,
        o.cmd_vel
    );
    let report = drive::run(&f.scenario, &o, stop).map_err(|e| (1, e))?;
    let text = serde_json::to_string_pretty(&report).map_err(|e| (1, e.to_string()))?;
    if json {
        println!("{text}");
    } else {
        eprintln!("waylay-ros drive: stopped: {text}");
    }
    Ok(())
}

fn sim_command(a: SimArgs, stop: &AtomicBool) -> Result<(), Failure> {
    let SimArgs { file, wire, record } = a;
    wire.check().map_err(input)?;
    let f = waylay_scenario::load(&file).map_err(|e| input(e.to_string()))?;
    if let Some(why) = record.as_deref().and_then(recording::refusal) {
        return Err(input(why));
    }
    let o = sim::Options {
        place: wire.place(),
        topics: wire.topics(),
        target_kind: wire.target_type,
        stamped: wire.enable_stamped_cmd_vel,
        frames: wire.frames(),
        record,
    };
    let (summary, report) = sim::run(&f.scenario, &f.title(), &o, stop).map_err(|e| (1, e))?;
    let both = serde_json::json!({ "summary": summary, "wire": report });
    println!("{}", serde_json::to_string_pretty(&both).map_err(|e| (1, e.to_string()))?);
    Ok(())
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err((code, message)) => {
            eprintln!("waylay-ros: error: {message}");
            ExitCode::from(code)
        }
    }
}

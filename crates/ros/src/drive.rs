//! `waylay-ros drive FILE`: the scenario's heading and controller as a ROS 2 node. At the
//! scenario's control rate it reads the newest odometry of the robot and state of the target,
//! runs one tick of the control chain (`waylay_core::Tracker`, as the simulator's loop does) and
//! publishes the `cmd_vel` within the robot's limits. A robot or target unheard for longer than
//! the timeout gets a zero command until it is heard again; bad messages are dropped and
//! counted; a stop (Ctrl-C, SIGTERM, the end of `--duration`) sends a zero command last.

use crate::follower::Follower;
use crate::guard::{Counts, Guard};
use crate::recording::Recording;
use crate::wire::{self, Place, COMMANDS, SENSOR_DATA};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant, SystemTime};
use waylay_core::closed_loop::{LoopConfig, PlantKind};
use waylay_core::sim::Scenario;
use waylay_core::{Pose, TargetState, Tracker, Velocity};
use waylay_ros_msgs::convert::{header, planar, twist, velocity};
use waylay_ros_msgs::msgs::{Odometry, PoseStamped, Time, Twist, TwistStamped};
use waylay_ros_msgs::Frames;

/// The fastest control rate the node keeps (Hz): its loop wakes every millisecond, and DDS on a
/// small computer delivers within a few.
pub const MAX_RATE_HZ: f64 = 100.0;

/// How the target's state arrives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum TargetKind {
    /// `nav_msgs/msg/Odometry`: its pose and its velocity.
    Odometry,
    /// `geometry_msgs/msg/PoseStamped`: its pose; the velocity is estimated.
    Pose,
}

/// What the node is told besides the scenario.
#[derive(Clone, Debug)]
pub struct Options {
    /// Its place on the graph.
    pub place: Place,
    /// The robot's odometry topic.
    pub odom: String,
    /// The target's topic.
    pub target: String,
    /// The target's message type.
    pub target_kind: TargetKind,
    /// The command topic.
    pub cmd_vel: String,
    /// `TwistStamped` (Jazzy, Nav2's default) or `Twist` (Humble).
    pub stamped: bool,
    /// The frames.
    pub frames: Frames,
    /// How long without a message is too long (s).
    pub timeout: f64,
    /// Stop after this long (s); `None`: until stopped.
    pub duration: Option<f64>,
    /// Record what it heard and sent here (MCAP).
    pub record: Option<std::path::PathBuf>,
}

/// What a run of the node did.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Report {
    /// Control ticks run.
    pub ticks: u64,
    /// Ticks that sent the controller's command.
    pub commands: u64,
    /// Ticks that sent zero: nothing heard yet, or heard too long ago.
    pub zero_commands: u64,
    /// Ticks at which a wheel, speed or turn-rate limit held the command.
    pub limited: u64,
    /// Times the robot or the target was lost (unheard for the timeout).
    pub lost: u64,
    /// Publishes that failed (a full send window).
    pub publish_failures: u64,
    /// The robot's odometry: accepted and dropped.
    pub odometry: MessageCounts,
    /// The target's messages.
    pub target: MessageCounts,
}

/// Counts of one topic, as reported.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct MessageCounts {
    /// Accepted.
    pub accepted: u64,
    /// Dropped: not finite.
    pub not_finite: u64,
    /// Dropped: an orientation of zero length.
    pub not_a_rotation: u64,
    /// Dropped: a stamp at or before the last.
    pub backwards: u64,
    /// Dropped: covariance unknown (`-1`).
    pub unknown_covariance: u64,
    /// Dropped: bytes that are not the message.
    pub malformed: u64,
}

impl MessageCounts {
    fn of(c: Counts, malformed: u64) -> Self {
        Self {
            accepted: c.accepted,
            not_finite: c.not_finite,
            not_a_rotation: c.not_a_rotation,
            backwards: c.backwards,
            unknown_covariance: c.unknown_covariance,
            malformed,
        }
    }
}

/// The reasons a scenario cannot drive a robot through this node, `None` when it can.
pub fn refusal(s: &Scenario<f64>, target_kind: TargetKind) -> Option<String> {
    if s.estimator.is_some() {
        return Some(
            "[estimator] filters encoder and torque readings the node does not receive (it hears odometry): \
             remove [estimator] and let the robot's own odometry filter the pose"
                .into(),
        );
    }
    let period = s.closed_loop.dt * f64::from(s.closed_loop.control_every.max(1));
    if 1.0 / period > MAX_RATE_HZ * (1.0 + 1e-9) {
        return Some(format!(
            "the control rate is {:.0} Hz (simulation.dt = {} s times simulation.control_every = {}); this node keeps \
             at most {MAX_RATE_HZ:.0} Hz: raise simulation.control_every",
            1.0 / period,
            s.closed_loop.dt,
            s.closed_loop.control_every
        ));
    }
    if target_kind == TargetKind::Pose && s.target_sensing.is_none() {
        return Some(
            "a target heard as a pose has no velocity: set plant.target_velocity = \"estimated\" (and \
             plant.target_filter_time_constant) so that the node estimates it"
                .into(),
        );
    }
    None
}

/// The robot as last heard.
#[derive(Clone, Copy, Debug)]
struct Heard {
    pose: Pose<f64>,
    velocity: Velocity<f64>,
    at: Instant,
}

/// The control chain and what it needs between ticks.
struct Chain {
    config: LoopConfig<f64>,
    tracker: Tracker<f64>,
    period: f64,
}

impl Chain {
    fn new(s: &Scenario<f64>) -> Self {
        let config = s.closed_loop;
        Self {
            tracker: config.tracker(),
            period: s.closed_loop.dt * f64::from(s.closed_loop.control_every.max(1)),
            config,
        }
    }

    /// One tick: the command for the robot `r` and the target `t`, within the robot's limits,
    /// and whether a limit held it.
    fn command(&mut self, r: &Heard, t: &TargetState<f64>) -> (Velocity<f64>, bool) {
        let tick = self.tracker.tick(&r.pose, r.velocity, t, self.period);
        let (sent, flags) = self.config.cmd_vel(tick.control.command, &self.tracker.dynamic);
        if !sent.is_finite() {
            return (Velocity::default(), true);
        }
        (sent, flags != Default::default())
    }
}

/// The wall clock as a ROS time.
pub fn now() -> Time {
    let since = SystemTime::now().duration_since(SystemTime::UNIX_EPOCH).unwrap_or_default();
    Time::from_secs(since.as_secs_f64())
}

/// The command publisher, stamped or not.
enum CmdVel {
    Stamped(ros2_client::Publisher<TwistStamped>, String),
    Plain(ros2_client::Publisher<Twist>),
}

impl CmdVel {
    fn send(&self, u: Velocity<f64>) -> Result<TwistStamped, ()> {
        let frame = match self {
            Self::Stamped(_, frame) => frame.as_str(),
            Self::Plain(_) => "",
        };
        let msg = TwistStamped { header: header(now(), frame), twist: twist(u) };
        let sent = match self {
            Self::Stamped(p, _) => p.publish(msg.clone()).is_ok(),
            Self::Plain(p) => p.publish(msg.twist).is_ok(),
        };
        if sent {
            Ok(msg)
        } else {
            Err(())
        }
    }
}

/// A message that tells where the target is.
trait TargetFix: waylay_ros_msgs::RosMessage {
    /// Whether the guard admits it.
    fn admitted(&self, guard: &mut Guard) -> bool;
    /// Its stamp, pose and, where it has one, velocity.
    fn fix(&self) -> (Time, Pose<f64>, Option<Velocity<f64>>);
}

impl TargetFix for Odometry {
    fn admitted(&self, guard: &mut Guard) -> bool {
        guard.odometry(self).is_ok()
    }
    fn fix(&self) -> (Time, Pose<f64>, Option<Velocity<f64>>) {
        (self.header.stamp, planar(&self.pose.pose), Some(velocity(&self.twist.twist)))
    }
}

impl TargetFix for PoseStamped {
    fn admitted(&self, guard: &mut Guard) -> bool {
        guard.pose(self).is_ok()
    }
    fn fix(&self) -> (Time, Pose<f64>, Option<Velocity<f64>>) {
        (self.header.stamp, planar(&self.pose), None)
    }
}

/// The fixes waiting on `sub` that the guard admits, each recorded on `topic`.
fn take_fixes<M: TargetFix>(
    sub: &ros2_client::Subscription<M>,
    guard: &mut Guard,
    malformed: &mut u64,
    mut rec: Option<&mut Recording>,
    topic: &str,
) -> Vec<(Time, Pose<f64>, Option<Velocity<f64>>)> {
    let mut fixes = Vec::new();
    for m in wire::drain(sub, malformed) {
        if m.admitted(guard) {
            if let Some(r) = rec.as_deref_mut() {
                let _ = r.write(topic, m.fix().0, &m);
            }
            fixes.push(m.fix());
        }
    }
    fixes
}

/// The target's subscription, of either kind.
enum TargetSub {
    Odometry(ros2_client::Subscription<Odometry>),
    Pose(ros2_client::Subscription<PoseStamped>),
}

/// Runs the node until `stop` is set or the duration ends.
pub fn run(s: &Scenario<f64>, o: &Options, stop: &AtomicBool) -> Result<Report, String> {
    if let Some(why) = refusal(s, o.target_kind) {
        return Err(why);
    }
    if s.closed_loop.plant_kind == PlantKind::Dynamic {
        eprintln!(
            "note: the scenario's plant is dynamic; the robot is sent cmd_vel and runs its own wheel loop"
        );
    }
    let mut node = wire::node(&o.place)?;
    let ns = o.place.namespace.clone();
    let odom_sub = wire::subscribe::<Odometry>(&mut node, &o.odom, &ns, SENSOR_DATA)?;
    let target_sub = match o.target_kind {
        TargetKind::Odometry => TargetSub::Odometry(wire::subscribe(&mut node, &o.target, &ns, SENSOR_DATA)?),
        TargetKind::Pose => TargetSub::Pose(wire::subscribe(&mut node, &o.target, &ns, SENSOR_DATA)?),
    };
    let cmd = if o.stamped {
        CmdVel::Stamped(wire::publish(&mut node, &o.cmd_vel, &ns, COMMANDS)?, o.frames.base.clone())
    } else {
        CmdVel::Plain(wire::publish(&mut node, &o.cmd_vel, &ns, COMMANDS)?)
    };
    let mut recording = match &o.record {
        Some(p) => Some(crate::recording::start(p)?),
        None => None,
    };
    let mut lp = Loop::new(s, o);
    let result = lp.run(&odom_sub, &target_sub, &cmd, recording.as_mut(), stop);
    // The last word is a stop, whatever ended the loop; reliable delivery gets a moment.
    let _ = cmd.send(Velocity::default());
    std::thread::sleep(Duration::from_millis(200));
    if let (Some(r), Some(p)) = (recording, &o.record) {
        crate::recording::finish(r, p)?;
    }
    result.map(|()| lp.report())
}

/// The loop's state.
struct Loop {
    chain: Chain,
    follower: Follower,
    robot: Option<Heard>,
    target_at: Option<Instant>,
    odom_guard: Guard,
    target_guard: Guard,
    malformed: [u64; 2],
    report: Report,
    healthy: bool,
    timeout: Duration,
    duration: Option<Duration>,
    /// The odometry, target and command topics, as recorded.
    topics: (String, String, String),
}

impl Loop {
    fn new(s: &Scenario<f64>, o: &Options) -> Self {
        // The scenario says whether the target's velocity is known or estimated.
        let tau = s.target_sensing.map(|sensing| sensing.filter_time_constant);
        Self {
            chain: Chain::new(s),
            follower: Follower::new(s.standoff_delay(), s.standoff[1], tau),
            robot: None,
            target_at: None,
            odom_guard: Guard::default(),
            target_guard: Guard::default(),
            malformed: [0; 2],
            report: Report::default(),
            healthy: false,
            timeout: Duration::from_secs_f64(o.timeout),
            duration: o.duration.map(Duration::from_secs_f64),
            topics: (o.odom.clone(), o.target.clone(), o.cmd_vel.clone()),
        }
    }

    fn report(&self) -> Report {
        Report {
            odometry: MessageCounts::of(self.odom_guard.counts, self.malformed[0]),
            target: MessageCounts::of(self.target_guard.counts, self.malformed[1]),
            ..self.report.clone()
        }
    }

    /// Takes what arrived on both topics.
    fn hear(
        &mut self,
        odom: &ros2_client::Subscription<Odometry>,
        target: &TargetSub,
        mut rec: Option<&mut Recording>,
    ) -> bool {
        let mut fresh = false;
        let now = Instant::now();
        for m in wire::drain(odom, &mut self.malformed[0]) {
            if self.odom_guard.odometry(&m).is_ok() {
                let (pose, velocity) = (planar(&m.pose.pose), velocity(&m.twist.twist));
                self.robot = Some(Heard { pose, velocity, at: now });
                fresh = true;
                if let Some(r) = rec.as_deref_mut() {
                    let _ = r.write(&self.topics.0, m.header.stamp, &m);
                }
            }
        }
        let (guard, malformed) = (&mut self.target_guard, &mut self.malformed[1]);
        let fixes = match target {
            TargetSub::Odometry(sub) => take_fixes(sub, guard, malformed, rec, &self.topics.1),
            TargetSub::Pose(sub) => take_fixes(sub, guard, malformed, rec, &self.topics.1),
        };
        for (stamp, pose, velocity) in fixes {
            self.follower.sense(stamp.as_secs(), pose, velocity);
            self.target_at = Some(now);
        }
        fresh
    }

    fn run(
        &mut self,
        odom: &ros2_client::Subscription<Odometry>,
        target: &TargetSub,
        cmd: &CmdVel,
        mut rec: Option<&mut Recording>,
        stop: &AtomicBool,
    ) -> Result<(), String> {
        let start = Instant::now();
        let period = Duration::from_secs_f64(self.chain.period);
        let (mut next, mut aligned): (Option<Instant>, bool) = (None, false);
        while !stop.load(Ordering::Relaxed) && self.duration.is_none_or(|d| start.elapsed() < d) {
            let fresh = self.hear(odom, target, rec.as_deref_mut());
            // The timer starts half a period after the first odometry: each tick then finds the
            // newest odometry in, and its command is in place before the robot's next.
            let now = Instant::now();
            if fresh && !aligned {
                (next, aligned) = (Some(now + period / 2), true);
            } else if next.is_none() && start.elapsed() >= self.timeout {
                // Nothing heard within the timeout: the ticks start anyway, with zeros.
                next = Some(now);
            }
            if next.is_some_and(|t| now >= t) {
                let sent = self.tick(now);
                match cmd.send(sent) {
                    Ok(msg) => {
                        if let Some(r) = rec.as_deref_mut() {
                            let _ = r.write(&self.topics.2, msg.header.stamp, &msg);
                        }
                    }
                    Err(()) => self.report.publish_failures += 1,
                }
                // The next deadline is a period on, or a period from now after a late tick.
                next = next.map(|t| (t + period).max(now));
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        Ok(())
    }

    /// The command of one tick at `now`: the controller's, or zero when the robot or the target
    /// is unheard (logged once when lost and once when back).
    fn tick(&mut self, now: Instant) -> Velocity<f64> {
        self.report.ticks += 1;
        let recent = |at: Option<Instant>| at.is_some_and(|t| now.duration_since(t) <= self.timeout);
        let robot = self.robot.filter(|r| recent(Some(r.at)));
        let target = self.follower.target().filter(|_| recent(self.target_at));
        let (Some(robot), Some(target)) = (robot, target) else {
            if target.is_none() {
                // A target heard again starts afresh: no estimate across the gap.
                self.follower.clear();
            }
            if self.healthy {
                self.report.lost += 1;
                let what = if robot.is_none() { "odometry" } else { "the target" };
                eprintln!(
                    "waylay-ros: no {what} for {:.2} s: sending a zero command",
                    self.timeout.as_secs_f64()
                );
            }
            self.healthy = false;
            self.report.zero_commands += 1;
            return Velocity::default();
        };
        if !self.healthy {
            eprintln!("waylay-ros: odometry and target heard: driving");
            self.chain.tracker.reset();
            self.healthy = true;
        }
        let (u, limited) = self.chain.command(&robot, &target);
        self.report.commands += 1;
        self.report.limited += u64::from(limited);
        u
    }
}

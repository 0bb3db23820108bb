//! MCAP recordings with ROS 2 CDR messages (`ros2msg` schemas, `cdr` encoding): the profile
//! `ros2 bag` writes, which Foxglove, `ros2 bag` (MCAP storage) and any MCAP reader open.

use crate::convert::{odometry, path, transform, twist};
use crate::msgs::{PointStamped, Time, TwistStamped, Vector3};
use crate::schema::RosMessage;
use crate::{cdr, Frames, Topics};
use std::collections::BTreeMap;
use std::io::{Seek, Write};
use waylay_core::closed_loop::{Observer, StepRecord};
use waylay_core::Pose;

/// The library name waylay writes into an MCAP file's header (with its version after it).
const LIBRARY: &str = concat!("waylay ", env!("CARGO_PKG_VERSION"));

/// Whether the first bytes of a file are an MCAP recording waylay wrote: MCAP's magic, then a
/// header that names waylay as its library. Only such a file may be replaced by a new recording.
pub fn is_waylay_recording(head: &[u8]) -> bool {
    head.starts_with(b"\x89MCAP0\r\n") && head.windows(7).any(|w| w == b"waylay ")
}

/// How many poses a recording draws the reference's path with.
const PATH_POSES: usize = 400;

/// The reference's path over the scenario's horizon, as a recording draws it (401 poses).
pub fn reference_path(s: &waylay_core::sim::Scenario<f64>) -> Vec<Pose<f64>> {
    use waylay_core::trajectory::Trajectory;
    let step = s.closed_loop.horizon / PATH_POSES as f64;
    (0..=PATH_POSES).map(|k| s.reference.sample(k as f64 * step).pose).collect()
}

/// An MCAP file being written, one channel per topic, each created with its first message.
pub struct McapWriter<W: Write + Seek> {
    writer: mcap::Writer<W>,
    channels: BTreeMap<String, u16>,
    sequence: u32,
}

impl<W: Write + Seek> McapWriter<W> {
    /// A recording into `w`, with the `ros2` profile.
    pub fn new(w: W) -> Result<Self, String> {
        let writer = mcap::WriteOptions::new()
            .profile("ros2")
            .library(LIBRARY)
            .compression(None)
            .create(w)
            .map_err(|e| e.to_string())?;
        Ok(Self { writer, channels: BTreeMap::new(), sequence: 0 })
    }

    /// Writes `message` on `topic` at `time` (its log and publish time).
    pub fn write<M: RosMessage>(&mut self, topic: &str, time: Time, message: &M) -> Result<(), String> {
        let channel_id = match self.channels.get(topic) {
            Some(id) => *id,
            None => self.add_channel::<M>(topic)?,
        };
        let data = cdr::to_bytes(message)?;
        self.sequence = self.sequence.wrapping_add(1);
        let at = time.as_nanos();
        let header = mcap::records::MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time: at,
            publish_time: at,
        };
        self.writer.write_to_known_channel(&header, &data).map_err(|e| e.to_string())
    }

    fn add_channel<M: RosMessage>(&mut self, topic: &str) -> Result<u16, String> {
        let schema = self.writer.add_schema(&M::type_name(), "ros2msg", M::definition().as_bytes());
        let schema = schema.map_err(|e| e.to_string())?;
        let id =
            self.writer.add_channel(schema, topic, "cdr", &BTreeMap::new()).map_err(|e| e.to_string())?;
        self.channels.insert(topic.to_owned(), id);
        Ok(id)
    }

    /// Writes the summary and the footer and gives the output back.
    pub fn finish(mut self) -> Result<W, String> {
        self.writer.finish().map_err(|e| e.to_string())?;
        Ok(self.writer.into_inner())
    }
}

/// A simulated run as a robot's bag would hold it, at each control tick and at the horizon: the
/// robot's odometry (its true state), the `cmd_vel` it was sent, the point it tracks (the
/// target, or its stand-off) as odometry, `/tf` for both, the predicted interception point where
/// there is one; and the reference's path once at the start.
pub struct RunRecorder<W: Write + Seek> {
    out: McapWriter<W>,
    topics: Topics,
    frames: Frames,
    error: Option<String>,
    /// The latest sample, when it fell between ticks: the horizon's, written at the finish.
    pending: Option<StepRecord<f64>>,
}

impl<W: Write + Seek> RunRecorder<W> {
    /// A recorder into `w` on `topics`, in `frames`, with the reference's path through `path`.
    pub fn new(w: W, topics: Topics, frames: Frames, path_poses: &[Pose<f64>]) -> Result<Self, String> {
        let mut out = McapWriter::new(w)?;
        out.write(&topics.reference, Time::default(), &path(path_poses, Time::default(), &frames.odom))?;
        Ok(Self { out, topics, frames, error: None, pending: None })
    }

    fn record(&mut self, r: &StepRecord<f64>) -> Result<(), String> {
        let (t, f, topics) = (Time::from_secs(r.time), &self.frames, &self.topics);
        let robot = odometry(&r.pose, r.velocity, t, &f.odom, &f.base);
        let target = odometry(
            &r.target.pose,
            waylay_core::Velocity::new(r.target.v, r.target.w),
            t,
            &f.odom,
            &f.target,
        );
        let cmd = TwistStamped { header: crate::convert::header(t, &f.base), twist: twist(r.command) };
        let tf = crate::msgs::TfMessage {
            transforms: vec![
                transform(&r.pose, t, &f.odom, &f.base),
                transform(&r.target.pose, t, &f.odom, &f.target),
            ],
        };
        self.out.write(&topics.odom, t, &robot)?;
        self.out.write(&topics.cmd_vel, t, &cmd)?;
        self.out.write(&topics.target, t, &target)?;
        self.out.write("/tf", t, &tf)?;
        if let Some(i) = r.heading.intercept.interception() {
            let point = PointStamped {
                header: crate::convert::header(t, &f.odom),
                point: Vector3 { x: i.x, y: i.y, z: 0.0 },
            };
            self.out.write(&topics.interception, t, &point)?;
        }
        Ok(())
    }

    /// Finishes the file with the last sample (the horizon's); the first error any message
    /// met, if one did.
    pub fn finish(mut self) -> Result<W, String> {
        if let Some(last) = self.pending.take() {
            self.record(&last)?;
        }
        if let Some(e) = self.error {
            return Err(e);
        }
        self.out.finish()
    }
}

impl<W: Write + Seek> Observer<f64> for RunRecorder<W> {
    fn observe(&mut self, record: &StepRecord<f64>) {
        if !record.control_tick {
            self.pending = Some(*record);
        } else if self.error.is_none() {
            self.pending = None;
            self.error = self.record(record).err();
        }
    }
}

//! MCAP recordings of a run (`--mcap FILE`): ROS 2 messages in CDR, as `ros2 bag` records them,
//! for Foxglove and `ros2 bag play` (waylay-ros-msgs writes them).

use crate::error::{CliError, CliResult};
use crate::output::{check_replaceable, write_atomic};
use std::io::Cursor;
use std::path::Path;
use waylay_core::sim::Scenario;
use waylay_ros_msgs::{is_waylay_recording, reference_path, Frames, RunRecorder, Topics};

/// Checks before any work that the recording may be written to `path` (absent, or an MCAP file
/// waylay wrote, never the scenario `scenario`).
pub fn check(path: &Path, scenario: &Path) -> CliResult<()> {
    check_replaceable(path, "--mcap", scenario, 256, is_waylay_recording)
}

/// A recorder of `scenario`'s run in memory, with its reference's path over the horizon.
pub fn recorder(scenario: &Scenario<f64>) -> CliResult<RunRecorder<Cursor<Vec<u8>>>> {
    let poses = reference_path(scenario);
    RunRecorder::new(Cursor::new(Vec::new()), Topics::default(), Frames::default(), &poses)
        .map_err(|e| CliError::Run(format!("the recording could not start: {e}")))
}

/// Finishes the recording and writes it to `path` (a temporary file, then a rename).
pub fn write(path: &Path, recorder: RunRecorder<Cursor<Vec<u8>>>) -> CliResult<()> {
    let bytes = recorder.finish().map_err(|e| CliError::Run(format!("{}: {e}", path.display())))?;
    write_atomic(path, &bytes.into_inner())
}

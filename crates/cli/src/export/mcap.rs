//! MCAP recordings of a run (`--mcap FILE`): ROS 2 messages in CDR, as `ros2 bag` records them,
//! for Foxglove and `ros2 bag play` (waylay-ros-msgs writes them).

use crate::error::{CliError, CliResult};
use crate::output::{check_replaceable, persist, temporary};
use std::path::Path;
use waylay_core::sim::Scenario;
use waylay_ros_msgs::{is_waylay_recording, reference_path, Frames, RunRecorder, Topics};

/// Checks before any work that the recording may be written to `path` (absent, or an MCAP file
/// waylay wrote, never the scenario `scenario`).
pub fn check(path: &Path, scenario: &Path) -> CliResult<()> {
    check_replaceable(path, "--mcap", scenario, 256, is_waylay_recording)
}

/// A run's recording, streamed into a temporary file beside its destination: a long run's
/// messages never sit in memory.
pub type Recording = RunRecorder<tempfile::NamedTempFile>;

/// A recorder of `scenario`'s run for `path`, with its reference's path over the horizon.
pub fn recorder(scenario: &Scenario<f64>, path: &Path) -> CliResult<Recording> {
    let poses = reference_path(scenario);
    let tmp = temporary(path)?;
    // A signal during the run removes the temporary file, as it removes a folder being built.
    crate::interrupt::remove_on_interrupt(tmp.path());
    RunRecorder::new(tmp, Topics::default(), Frames::default(), &poses)
        .map_err(|e| CliError::Run(format!("{}: the recording could not start: {e}", path.display())))
}

/// Finishes the recording and puts it at `path` (a rename of the temporary file).
pub fn write(path: &Path, recorder: Recording) -> CliResult<()> {
    let tmp = recorder.finish().map_err(|e| CliError::Run(format!("{}: {e}", path.display())))?;
    let name = tmp.path().to_path_buf();
    persist(tmp, path)?;
    crate::interrupt::keep(&name);
    Ok(())
}

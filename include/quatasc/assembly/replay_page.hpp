#pragma once
/// \file
/// replay.html: a run (or two side by side) as one self-contained web page, the robot drawn
/// from the run's URDF with the case, the button, the gripper and the wrench, on a timeline
/// with the plots of the paper's Figs. 5–7 (docs/replay.md). The page is the viewer bundle's
/// template (src/viewer, built with QUATASC_WITH_VIEWER) with the runs' data inlined: it
/// opens from file:// with no request to any server.

#include <string>
#include <vector>

namespace quatasc::assembly {

class Assembly;

/// The viewer's page template (replay_template.html): in $QUATASC_VIEWER_DIR when that is
/// set (and nowhere else), else in PREFIX/share/quatasc/viewer of an installed program,
/// else in the build tree's viewer/. Empty when there is none (a build without
/// QUATASC_WITH_VIEWER).
std::string replay_template_file();

/// What the page needs of a run besides its log, as JSON (replay_scene.json beside the
/// log): the URDF text, base and tip links, joint names in log order, the robot base, the
/// true case with its hole, the button, the gripper parts, the sensor frame, the nominal
/// hole frame f1 (the frame of the logged force), the states and their force references.
/// All poses are in the scene's world frame W (z up) [m], quaternions [w, x, y, z].
std::string replay_scene_json(const Assembly& assembly);

/// One run of a replay page: its folder (holding log.csv and replay_scene.json) and the
/// label the page shows.
struct ReplayRun {
  std::string dir;
  std::string label;
};

/// Writes `out_html` from the viewer template and the runs (one, or two side by side).
/// Returns "" on success. A run whose log.csv is missing, truncated, holds a non-finite
/// value in a column the page draws, or does not match its robot is no replay: the page
/// then shows the returned message (naming file, line and column) and no robot, and the
/// caller reports it. Throws std::runtime_error when the template is missing or
/// `out_html` cannot be written.
std::string write_replay_page(const std::vector<ReplayRun>& runs, const std::string& out_html);

/// The replay.html of a run that just wrote `dir`/log.csv: writes `dir`/replay_scene.json
/// and `dir`/replay.html. Without a viewer template it writes neither and says so on stderr
/// once per process; a bad log is reported on stderr. Never throws for the page itself.
void write_run_replay(const Assembly& assembly, const std::string& dir);

}  // namespace quatasc::assembly

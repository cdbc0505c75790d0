#pragma once
/// @file
/// Pouring-spill analysis: how much liquid a pour moved where, when, and from which side of
/// the rim it left, from the particles of a real rollout; with the report's JSON, its plots
/// (plot/plot.h) and the runs across grasp candidates and across a parameter.
///
/// Volumes. The liquid's volume is what it fills of the source at rest: at the start of the
/// task (after settling and the grasp) the level is the 95th percentile of the particle
/// centres' heights in the object frame plus their radius, and the fill volume is the cavity's
/// volume below that level. Each particle stands for fill volume / N, and every volume in mL
/// is a particle count times that share. The physics gives a particle the mass of its sphere
/// of water, so N · sphere / fill volume is the settled packing fraction (about 0.55).
/// The *fill* of the sweeps and of --fill is the share of the spawn lattice used: the cavity
/// holds `capacity` particles below its rim as the rollout spawns them (CalcParticleCapacity,
/// fill.h), and a fill f is ChooseFill's max(1, round(f · capacity)).
///
/// Times. The pour starts when the liquid that has left the source reaches `start_share` of
/// what left it by the end, and ends when it reaches `end_share`; the outflow rate is the
/// drop of the source's count per second, averaged over `rate_window`.
///
/// Thread-safety: the functions share no state; a SpillRecorder belongs to one rollout.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/common/pose.h"
#include "sagat/common/trajectory.h"
#include "sagat/dmp/dmp_policy.h"
#include "sagat/physics/liquid.h"
#include "sagat/plot/plot.h"
#include "sagat/rendering/camera_view.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/object.h"
#include "sagat/scenarios/rollout.h"
#include "sagat/scenarios/scene_cache.h"
#include "sagat/scenarios/task.h"

namespace sagat::analysis {

/// The liquid's volume model (see the file comment).
struct LiquidVolume {
  double cavity_ml = 0;        ///< the source's cavity volume
  int capacity = 0;            ///< particles the cavity holds below its rim as spawned
  int particles = 0;           ///< the task's particle count
  double fill = 0;             ///< particles / capacity
  double level = 0;            ///< m, the settled liquid's surface in the object frame
  double fill_ml = 0;          ///< the cavity's volume below the level
  double ml_per_particle = 0;  ///< fill_ml / particles
  double particle_mass_g = 0;  ///< what one particle weighs in the physics
};

/// The cavity, capacity and particle count of `task.particles` in the object (no level yet:
/// SpillRecorder::Finish measures it).
/// @throws InputError if the object has no cavity or it holds no particle of the liquid's radius.
LiquidVolume CalcLiquidVolume(const scenarios::ObjectModel& object,
                              const scenarios::TaskSpec& task);

/// The volume of the cavity below height `z` of the object frame (mL), from a 1 mm grid scaled
/// to the cavity's own volume.
double CalcCavityVolumeBelow(const physics::Cavity& cavity, double z);

/// Where the rim was crossed, by the side of the object (object frame O: z up, the handle
/// along +x): kHandle |azimuth| < 45°, kOpposite |azimuth| > 135°, kPlusY and kMinusY between.
enum class RimSide { kHandle, kPlusY, kOpposite, kMinusY };
inline constexpr int kNumRimSides = 4;
const char* RimSideName(RimSide side);
RimSide RimSideOf(double azimuth);

/// Per-frame figures of the liquid.
struct SpillFrame {
  double t = 0;                 ///< s since the world was built
  physics::FateCounts fates{};  ///< particles per fate (sum = N)
  int left_source = 0;          ///< particles that had left the source by this frame
  double tilt = 0;              ///< rad, the object's z axis from the world's vertical
  Eigen::Vector3d p_WO = Eigen::Vector3d::Zero();  ///< the object's origin (m)
  double outflow_ml_s = 0;  ///< mL/s leaving the source (averaged, see the file comment)
};

/// The last time a particle left the source.
struct ParticleExit {
  int particle = 0;
  double t = 0;                                   ///< s, the first frame it was outside
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();  ///< there, in the object frame of that frame (m)
  double azimuth = 0;                             ///< rad, atan2(y_O, x_O)
  RimSide side = RimSide::kHandle;
  physics::ParticleFate final_fate = physics::ParticleFate::kInSource;
};

/// Settings of the analysis. Defaults inline.
struct SpillOptions {
  double start_share = 0.02;  ///< of the liquid that left the source, when the pour starts
  double end_share = 0.98;    ///< of the liquid that left the source, when the pour ends
  double rate_window = 0.1;   ///< s, moving average of the outflow rate
};

/// Everything the analysis found about one pour. Value type.
struct SpillReport {
  std::string object, grasp_id, label;  ///< label: the candidate or the sweep point
  uint64_t seed = 0;
  scenarios::RolloutStatus status =
      scenarios::RolloutStatus::kOk;  ///< the rollout's, or kInvalidInput
  std::string message;
  /// The task's ground truth on the rollout (scenarios/success.h), false if it did not run.
  bool success = false;
  std::vector<std::string> reasons;  ///< why not
  LiquidVolume volume;
  Pose X_WT = Pose::Identity();  ///< the target (for the maps)
  double target_radius = 0;      ///< its rim radius (m); 0 without a target
  double task_start = 0;         ///< s, when the trajectory began
  std::vector<SpillFrame> frames;
  std::vector<Eigen::Vector3d> final_p_W;  ///< every particle at the end (m)
  std::vector<physics::ParticleFate> final_fates;
  std::vector<ParticleExit> exits;  ///< particles outside the source at the end, each last exit
  // the figures
  std::array<double, physics::kNumParticleFates> final_fractions{};  ///< sum 1 (0 if no frame)
  double poured_ml = 0;                                              ///< in the target at the end
  double spilled_ml = 0;  ///< on the table or the floor at the end
  double spilled_table_ml = 0, spilled_floor_ml = 0;
  double in_flight_ml = 0;                ///< elsewhere at the end (on the gripper, a rim)
  double left_source_ml = 0;              ///< not in the source at the end
  double spilled_share = 0;               ///< spilled / left the source (0 if nothing left)
  double pour_start = -1, pour_end = -1;  ///< s since the world was built; −1: no pour
  double peak_outflow_ml_s = 0, peak_outflow_time = -1;
  double max_tilt = 0;                              ///< rad
  double rate_window = 0;                           ///< s, of the outflow rate's average
  std::array<int, kNumRimSides> spilled_by_side{};  ///< spilled particles by exit side
  std::array<int, kNumRimSides> left_by_side{};     ///< every exit by side
  bool ok() const { return status == scenarios::RolloutStatus::kOk; }
};

/// Collects the liquid's history through the rollout's observer
/// (scenarios::RolloutOptions::observer = recorder.observer()).
class SpillRecorder {
 public:
  void Observe(const scenarios::SceneState& state);
  /// A scenarios::FrameObserver calling Observe(); the recorder must outlive the rollout.
  scenarios::FrameObserver observer();
  /// The report of the finished rollout (its status, times and final state); measures the
  /// settled level in `object`'s cavity and completes the volume.
  SpillReport Finish(const scenarios::RolloutRecord& record, const scenarios::ObjectModel& object,
                     LiquidVolume volume, const SpillOptions& options = {}) const;

 private:
  struct Frame {
    double t = 0;
    physics::FateCounts fates{};
    double tilt = 0;
    Eigen::Vector3d p_WO = Eigen::Vector3d::Zero();
  };
  std::vector<Frame> frames_;
  std::vector<physics::ParticleFate> previous_;
  std::vector<int> last_exit_;  // index into exits_ per particle (−1: never left)
  std::vector<ParticleExit> exits_;
  std::vector<Eigen::Vector3d> final_p_W_;
  std::vector<physics::ParticleFate> final_fates_;
  std::vector<Eigen::Vector3d> settled_p_O_;  // before the task: in the object frame
};

/// How the hand moves: the task's DMP policy from the grasp, or a trajectory file's poses.
struct SpillMotion {
  const dmp::DmpPolicy* policy = nullptr;  ///< Nullable: then `trajectory`
  PoseTrajectory trajectory;
  scenarios::TrajectoryFrame frame = scenarios::TrajectoryFrame::kWorld;
};

/// What to draw while running one pour. Empty video path: no camera.
struct SpillMedia {
  rendering::CameraView* view = nullptr;  ///< the calling thread's view (needed for a video)
  std::string video_path;                 ///< MP4, the liquid coloured by fate
  int video_scale = 2;                    ///< the task camera's resolution times this
};

/// Runs one pour in the scene of `seed` and analyses it. Expected failures (a drop, an unstable
/// simulation, a failed integration, a grasp the gripper cannot take) are the report's status,
/// not exceptions; so is an InputError of its inputs (kInvalidInput). `scenes` (Nullable) shares
/// the settled scene with other pours of this object and task.
/// @throws std::runtime_error and std::logic_error as RunRollout.
SpillReport RunSpill(const scenarios::ObjectModel& object, const scenarios::TaskSpec& task,
                     const scenarios::GraspCandidate& grasp, const SpillMotion& motion,
                     uint64_t seed, const SpillOptions& options = {}, const SpillMedia& media = {},
                     scenarios::SceneCache* scenes = nullptr);

/// Pours from each candidate on `num_threads` threads (0: the CPUs this process may use), all from
/// the scene of `seed` (settled once); reports in the candidates' order, identical whatever the
/// thread count. `on_done` (nullable) is called after each. What RunSpill throws stops the pours
/// and is rethrown.
std::vector<SpillReport> RunSpillCandidates(
    const scenarios::ObjectModel& object, const scenarios::TaskSpec& task,
    const std::vector<scenarios::GraspCandidate>& candidates, const SpillMotion& motion,
    uint64_t seed, const SpillOptions& options, int num_threads,
    const std::function<void()>& on_done = nullptr);

/// A parameter swept over values: fill (fraction of the cavity), speed (the motion played
/// `speed` times faster), target_dx / target_dy (m, the target moved while the pour keeps
/// its aim), grip_force (N), friction.
struct SpillSweep {
  std::string parameter;
  std::vector<double> values;
};
/// Parses "NAME=FROM:TO:STEP" (TO included when a whole step lands on it) or "NAME=a,b,c".
/// @throws InputError naming "--sweep" for an unknown name, a malformed range or > 200 values.
SpillSweep ParseSpillSweep(const std::string& text);

/// The task (and motion) with the swept parameter set to `value`. Nullable: motion, except
/// for speed.
/// @throws InputError as CheckFillFraction and ChooseFill (fill.h), or for a non-positive speed.
void ApplySweepValue(const std::string& parameter, double value,
                     const scenarios::ObjectModel& object, scenarios::TaskSpec* task,
                     SpillMotion* motion);

/// Runs one grasp at every value of the sweep on `num_threads` threads; the same seed for all
/// (only the parameter changes). Reports in the values' order, labelled "NAME=VALUE".
std::vector<SpillReport> RunSpillSweep(const scenarios::ObjectModel& object,
                                       const scenarios::TaskSpec& task,
                                       const scenarios::GraspCandidate& grasp,
                                       const SpillMotion& motion, const SpillSweep& sweep,
                                       uint64_t seed, const SpillOptions& options, int num_threads,
                                       const std::function<void()>& on_done = nullptr);

/// The report as JSON (format "sagat.spill/1"); `with_series` adds the per-frame series, the
/// exits and the final positions.
std::string SpillReportToJson(const SpillReport& report, bool with_series = true);

/// One CSV row per report (label, status, volumes, shares, times, peak rate, tilt, sides).
std::string SpillTableCsv(const std::vector<SpillReport>& reports);

/// The colour of each fate in the plots and the video (index: physics::ParticleFate).
plot::PlotColor FateColor(physics::ParticleFate fate);

/// The plots of one pour: the fate fractions over time stacked, the outflow rate, the top view
/// of where the spilled liquid landed, the rim exits in the object frame, the tilt over time.
plot::Plot MakeFatePlot(const SpillReport& report);
plot::Plot MakeOutflowPlot(const SpillReport& report);
plot::Plot MakeLandingPlot(const SpillReport& report, const scenarios::TaskSpec& task);
plot::Plot MakeRimExitPlot(const SpillReport& report, const scenarios::ObjectModel& object);
plot::Plot MakeTiltPlot(const SpillReport& report);
/// Spilled and poured share per report (candidates, or sweep points as categories).
plot::Plot MakeSpillBarPlot(const std::vector<SpillReport>& reports, const std::string& title);
/// Spilled and poured (% of the fill) against the swept parameter.
plot::Plot MakeSweepPlot(const std::vector<SpillReport>& reports, const SpillSweep& sweep);

/// The PNG files WriteSpillPlots() writes into a folder, in order.
inline const std::vector<std::string>& SpillPlotFiles() {
  static const std::vector<std::string> files = {"fates.png", "outflow.png", "landing_map.png",
                                                 "rim_exits.png", "tilt.png"};
  return files;
}
/// Writes the five plots of one pour into `dir` (created if missing).
/// @throws InputError if a file cannot be written.
void WriteSpillPlots(const SpillReport& report, const scenarios::ObjectModel& object,
                     const scenarios::TaskSpec& task, const std::string& dir);

}  // namespace sagat::analysis

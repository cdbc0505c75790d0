#include "sagat/scenarios/policy_rollout.h"

#include <map>
#include <memory>
#include <mutex>

#include "sagat/common/error.h"
#include "sagat/dmp/fit.h"
#include "sagat/dmp/generate.h"
#include "sagat/kinematics/arm_file.h"
#include "sagat/kinematics/reach.h"
#include "sagat/scenarios/task_motion.h"

namespace sagat::scenarios {
namespace {

// An arm file is read once per process (the models are immutable and shared).
std::shared_ptr<const kinematics::ArmModel> LoadArmOnce(const std::string& file) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const kinematics::ArmModel>> arms;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = arms.find(file);
  if (it == arms.end()) {
    it = arms.emplace(file,
                      std::make_shared<const kinematics::ArmModel>(kinematics::LoadArmModel(file)))
             .first;
  }
  return it->second;
}

}  // namespace

dmp::DmpPolicy FitTaskPolicy(const TaskSpec& task) {
  if (task.policy.demo.empty()) {
    ThrowInputError(task.file, "policy.demo", "the task names no demonstration to fit");
  }
  if (task.policy.frame == PolicyFrame::kObject) return FitObjectCentricPolicy(task);
  dmp::FitOptions options;
  options.num_basis = task.policy.num_basis;
  return dmp::FitDmpFromCsv(task.policy.demo, task.policy.kind, options);
}

Pose CalcTaskStart(const TaskSpec& task, const GraspCandidate& grasp) {
  return task.X_WO * grasp.X_OG;
}

Pose CalcTaskGoal(const TaskSpec& task, const Pose& X_WE_start) {
  const TaskPolicySpec& p = task.policy;
  switch (p.goal_frame) {
    case GoalFrame::kWorld:
      return p.goal;
    case GoalFrame::kTarget:
      return task.X_WT * p.goal;
    case GoalFrame::kStart:
      return dmp::ApplyOffset(X_WE_start, p.goal);
  }
  return p.goal;
}

namespace {

// The task run from `scene` (null: settled with `seed` once the motion can run).
TaskRun RunTaskFrom(const SettledScene* scene, const ObjectModel& object, const TaskSpec& task,
                    const dmp::DmpPolicy& policy, const GraspCandidate& grasp, uint64_t seed,
                    const RolloutOptions& options) {
  TaskRun run;
  // the policy's motion at the physics rate (a step limit of 1 makes CVODE fail on purpose)
  const long max_num_steps = options.fault == InjectedFault::kIntegratorFailure ? 1 : 100000;
  TaskMotion motion = PlanTaskMotion(object, task, policy, grasp, max_num_steps);
  run.X_WE_start = task.X_WO * grasp.X_OG;
  run.X_WE_goal = motion.X_WE_goal;
  run.X_OA = motion.X_OA;
  run.hold_extension = motion.hold_extension;
  if (!motion.ok) {
    run.record.status = RolloutStatus::kIntegratorFailed;
    run.record.message = motion.message;
    run.record.task = task;
    run.record.grasp = grasp;
    run.record.seed = seed;
    run.success = EvaluateSuccess(run.record, task, object);
    return run;
  }
  run.trajectory = std::move(motion.hand);
  run.duration = run.trajectory.duration();
  // the arm must be able to follow the hand path, or nothing is simulated (an injected physics
  // fault runs the physics whatever the arm: it tests the batch's fault paths)
  const bool physics_fault = options.fault == InjectedFault::kUnstable ||
                             options.fault == InjectedFault::kTimeout ||
                             options.fault == InjectedFault::kException;
  if (!task.arm_file.empty() && !physics_fault) {
    const kinematics::ReachResult reach = kinematics::CheckPathReachable(
        *LoadArmOnce(task.arm_file), run.trajectory.times(), run.trajectory.poses());
    run.reachable = reach.reachable;
    if (!reach.reachable) {
      run.record.status = RolloutStatus::kUnreachable;
      run.record.message = reach.message;
      run.record.task = task;
      run.record.grasp = grasp;
      run.record.seed = seed;
      run.record.object_name = object.spec.name;
      run.record.object_file = object.spec.file;
      run.record.num_particles = task.particles;
      run.record.trajectory_duration = run.duration;
      run.success = EvaluateSuccess(run.record, task, object);
      return run;
    }
  }
  // the rollout and its ground truth
  run.record = scene ? RunRollout(*scene, object, task, grasp, run.trajectory,
                                  TrajectoryFrame::kWorld, options)
                     : RunRollout(object, task, grasp, run.trajectory, TrajectoryFrame::kWorld,
                                  seed, options);
  run.success = EvaluateSuccess(run.record, task, object);
  return run;
}

}  // namespace

TaskRun RunTask(const ObjectModel& object, const TaskSpec& task, const dmp::DmpPolicy& policy,
                const GraspCandidate& grasp, uint64_t seed, const RolloutOptions& options) {
  return RunTaskFrom(nullptr, object, task, policy, grasp, seed, options);
}

TaskRun RunTask(const SettledScene& scene, const ObjectModel& object, const TaskSpec& task,
                const dmp::DmpPolicy& policy, const GraspCandidate& grasp,
                const RolloutOptions& options) {
  return RunTaskFrom(&scene, object, task, policy, grasp, scene.seed, options);
}

}  // namespace sagat::scenarios

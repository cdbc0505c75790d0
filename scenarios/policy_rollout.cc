#include "scenarios/policy_rollout.h"

#include "common/error.h"
#include "dmp/fit.h"
#include "dmp/generate.h"

namespace sagat::scenarios {

dmp::DmpPolicy FitTaskPolicy(const TaskSpec& task) {
  if (task.policy.demo.empty()) {
    ThrowInputError(task.file, "policy.demo", "the task names no demonstration to fit");
  }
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

TaskRun RunTask(const ObjectModel& object, const TaskSpec& task, const dmp::DmpPolicy& policy,
                const GraspCandidate& grasp, uint64_t seed, const RolloutOptions& options) {
  TaskRun run;
  run.X_WE_start = CalcTaskStart(task, grasp);
  run.X_WE_goal = CalcTaskGoal(task, run.X_WE_start);
  // the policy's motion at the physics rate
  const double rate = 1.0 / task.physics.time_step;
  std::string error;
  if (options.fault == InjectedFault::kIntegratorFailure) {
    dmp::GenerateOptions generate;
    generate.duration = task.policy.duration;
    generate.rate = rate;
    generate.max_num_steps = 1;  // CVODE gives up on the first output interval
    dmp::DmpRollout rollout = dmp::GenerateRollout(policy, run.X_WE_start, run.X_WE_goal, generate);
    if (rollout.ok()) run.trajectory = std::move(rollout.trajectory);
    error = rollout.message;
  } else {
    run.trajectory = dmp::GeneratePoseTrajectory(policy, run.X_WE_start, run.X_WE_goal,
                                                 task.policy.duration, rate, &error);
  }
  if (run.trajectory.size() < 2) {
    run.policy_ok = false;
    run.policy_message = error.empty() ? "the policy produced no motion" : error;
    run.record.task = task;
    run.record.grasp = grasp;
    run.record.seed = seed;
    run.record.message = "policy: " + run.policy_message;
    run.success = EvaluateSuccess(run.record, task, object);
    return run;
  }
  run.duration = run.trajectory.duration();
  // the rollout and its ground truth
  run.record = RunRollout(object, task, grasp, run.trajectory, TrajectoryFrame::kWorld, seed, options);
  run.success = EvaluateSuccess(run.record, task, object);
  return run;
}

}  // namespace sagat::scenarios

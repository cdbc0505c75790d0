// Scores two grasp candidates of the travel mug for the pour with the shipped library, through
// an installed sagat only (<sagat/...> headers, the installed scenarios).
#include <cstdio>
#include <string>

#include <sagat/assessment/library.h>
#include <sagat/assessment/scoring.h>
#include <sagat/scenarios/candidates.h>
#include <sagat/scenarios/catalogue.h>
#include <sagat/scenarios/fill.h>

int main() {
  using namespace sagat;
  const std::string dir = SCENARIOS_DIR;
  const assessment::Library library = assessment::LoadLibrary(dir + "/libraries/blue_mug.json");
  const auto object = scenarios::LoadCatalogueObject(dir + "/objects/travel_mug.yaml");
  scenarios::TaskSpec task = scenarios::LoadCatalogueTask(dir + "/tasks/pour.yaml");
  task.particles = 40;
  task = scenarios::WithFill(*object, task);
  const assessment::TaskAffordance& entry = library.task(task.name);
  scenarios::CandidateOptions options;
  options.num_candidates = 2;
  const auto candidates = scenarios::SampleAntipodalCandidates(*object, task, options, 1, nullptr);
  const auto evaluations =
      assessment::ScoreCandidates(*object, task, *entry.policy, &entry, candidates, 1, 2);
  for (const auto& e : evaluations) {
    std::printf("%s C = %.4g %s, ground truth %s\n", e.grasp.id.c_str(), e.confidence.confidence,
                e.accepted ? "accepted" : "rejected",
                e.run.success.success ? "success" : "failure");
  }
  return evaluations.size() == 2 ? 0 : 1;
}

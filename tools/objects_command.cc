// `sagat objects`: the object catalogue with its parts, action regions and G* per task.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "sagat/common/error.h"
#include "sagat/scenarios/catalogue.h"
#include "sagat/scenarios/object.h"
#include "sagat/tools/catalogue_paths.h"
#include "sagat/tools/command.h"

namespace sagat::tools {
namespace {

struct ObjectsArgs {
  std::string dir;
  bool markdown = false;
  bool regions = true;
  bool propose = false;
};

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// What the mesh needed and how it was placed, one indented line each.
void PrintMeshFindings(const scenarios::ObjectModel& model) {
  const MeshDiagnosis& d = model.mesh_diagnosis;
  std::printf("      mesh      %s: %d vertices, %d triangles, %d shell%s%s\n",
              model.spec.mesh_path.c_str(), d.input_vertices, d.input_triangles, d.shells,
              d.shells == 1 ? "" : "s", d.closed() ? ", closed" : "");
  std::string findings = d.Describe();
  size_t start = 0;
  while (start < findings.size()) {
    const size_t end = findings.find('\n', start);
    std::printf("      repair    %s\n", findings.substr(start, end - start).c_str());
    start = end + 1;
  }
  const double w = model.geometry.solid.mesh_max_winding;
  if (w >= 1.5) {
    std::printf(
        "      repair    shells overlap (winding number up to %.1f): united, counted once\n", w);
  }
  if (model.spec.mesh_place == scenarios::ObjectSpec::MeshPlace::kRest) {
    const physics::RestPose& r = model.rest;
    std::printf(
        "      rest      on the face with mesh normal (%.2f, %.2f, %.2f): support %.0f cm^2, "
        "open volume %.0f ml, margin %.1f cm (%d stable faces)\n",
        r.down_M.x(), r.down_M.y(), r.down_M.z(), 1e4 * r.support_area, 1e6 * r.open_volume,
        100 * r.stability_margin, r.stable_faces);
  }
}

// The derived parts as the object file would give them, to paste into it.
void PrintPartsYaml(const scenarios::ObjectSpec& s) {
  std::printf("      parts to paste into %s:\n        parts:\n", s.file.c_str());
  for (const scenarios::ObjectPart& p : s.parts) {
    const Eigen::Vector3d c = p.X_OP.translation();
    std::printf("          - {name: %s, type: %s, center: [%.4f, %.4f, %.4f], ", p.name.c_str(),
                p.kind == scenarios::ObjectPart::Kind::kBox ? "box" : "cylinder", c.x(), c.y(),
                c.z());
    if (p.kind == scenarios::ObjectPart::Kind::kBox) {
      std::printf("half_size: [%.4f, %.4f, %.4f]}\n", p.half_size.x(), p.half_size.y(),
                  p.half_size.z());
    } else {
      std::printf("radius: %.4f, half_height: %.4f}\n", p.half_size.x(), p.half_size.z());
    }
  }
}

// One object file, loaded or refused.
struct Loaded {
  std::string file;
  std::shared_ptr<const scenarios::ObjectModel> model;  // null when refused
  std::string error;
};

void Run(const ObjectsArgs& a) {
  const std::string dir = a.dir.empty() ? ScenariosDir() + "/objects" : a.dir;
  const std::vector<std::string> files = scenarios::ListObjectFiles(dir);
  // every file is listed: a bad one with its reason, and the listing goes on
  std::vector<Loaded> objects;
  size_t name_width = 16, bad = 0;
  for (const std::string& file : files) {
    Loaded l{file, nullptr, ""};
    try {
      l.model = scenarios::LoadObject(file);
    } catch (const InputError& e) {
      l.error = e.what();
      ++bad;
    }
    const std::string name =
        l.model ? l.model->spec.name : std::filesystem::path(file).filename().string();
    name_width = std::max(name_width, name.size());
    objects.push_back(std::move(l));
  }
  const int w = static_cast<int>(name_width);
  if (a.markdown) {
    std::printf(
        "| object | shape | mass (g) | cavity (ml) | parts | action region (pour / shake / "
        "handover) |\n");
    std::printf("|---|---|---|---|---|---|\n");
  } else {
    std::printf("sagat objects: %zu in %s\n", files.size(), dir.c_str());
    std::printf("  %-*s %-32s %9s %12s  %s\n", w, "name", "shape", "mass (g)", "cavity (ml)",
                "parts");
  }
  for (const Loaded& l : objects) {
    if (!l.model) {
      const std::string name = std::filesystem::path(l.file).filename().string();
      if (a.markdown) {
        std::printf("| `%s` | refused: %s | | | | |\n", name.c_str(), l.error.c_str());
      } else {
        std::printf("  %-*s REFUSED  %s\n", w, name.c_str(), l.error.c_str());
      }
      continue;
    }
    const scenarios::ObjectModel& model = *l.model;
    const scenarios::CatalogueEntry e = scenarios::DescribeObject(model);
    const scenarios::ObjectSpec& s = model.spec;
    auto region = [&](const std::string& task) {
      const auto it = s.action_region.find(task);
      return it == s.action_region.end() ? std::string("-") : it->second;
    };
    if (a.markdown) {
      std::printf("| `%s` | %s | %.0f | %.0f | %s | %s / %s / %s |\n", e.name.c_str(),
                  e.shape.c_str(), 1e3 * e.mass, 1e6 * e.cavity_volume, Join(e.parts).c_str(),
                  region("pour").c_str(), region("shake").c_str(), region("handover").c_str());
      continue;
    }
    std::printf("  %-*s %-32s %9.0f %12.0f  %s%s\n", w, e.name.c_str(), e.shape.c_str(),
                1e3 * e.mass, 1e6 * e.cavity_volume, Join(e.parts).c_str(),
                s.parts_derived ? " (derived)" : "");
    if (s.shape == scenarios::ObjectSpec::Shape::kMesh) PrintMeshFindings(model);
    if (a.propose && s.parts_derived) PrintPartsYaml(s);
    if (!a.regions) continue;
    for (const std::string& task : scenarios::KnownTasks()) {
      const auto g = s.grasp_region.find(task);
      std::printf("      %-9s action region %-8s G* %s\n", task.c_str(), region(task).c_str(),
                  g == s.grasp_region.end() ? "-" : scenarios::FormatBox(g->second).c_str());
    }
  }
  if (!a.markdown && bad > 0) {
    std::printf("sagat objects: %zu of %zu files refused\n", bad, files.size());
  }
  if (bad > 0) SetExitCode(kExitFailure);
}

}  // namespace

void AddObjectsCommand(CLI::App* app) {
  auto args = std::make_shared<ObjectsArgs>();
  CLI::App* cmd = app->add_subcommand("objects",
                                      "List the object catalogue: shape, mass, cavity volume, "
                                      "parts, action region and G* per task, and for meshes "
                                      "what they needed and how they rest; every file is listed, "
                                      "a refused one with its reason (exit 1)");
  cmd->add_option("--dir", args->dir, "object folder (default: the shipped scenarios/objects)")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--markdown", args->markdown, "print one Markdown table (as in the README)");
  cmd->add_flag("!--no-regions", args->regions, "leave out the per-task lines");
  cmd->add_flag("--propose", args->propose,
                "print the parts sagat derived for objects whose file names none, as YAML to "
                "paste into the file");
  cmd->callback([args] { Run(*args); });
}

}  // namespace sagat::tools

// The Python module `sagat`: thin pybind11 bindings of the library. Every function calls the
// library as the matching `sagat` command does and returns plain Python data: the JSON the
// command writes, as dicts and lists (json.loads of the library's own writers), and images and
// poses as NumPy arrays. Rollouts run with the GIL released.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "sagat/analysis/spill.h"
#include "sagat/assessment/library.h"
#include "sagat/assessment/scoring.h"
#include "sagat/assessment/transfer_decision.h"
#include "sagat/common/error.h"
#include "sagat/common/pose.h"
#include "sagat/common/trajectory.h"
#include "sagat/rendering/camera_view.h"
#include "sagat/rendering/labels.h"
#include "sagat/rendering/renderer.h"
#include "sagat/scenarios/camera_file.h"
#include "sagat/scenarios/candidates.h"
#include "sagat/scenarios/catalogue.h"
#include "sagat/scenarios/fill.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/policy_rollout.h"
#include "sagat/scenarios/record_file.h"
#include "sagat/scenarios/render_scene_file.h"
#include "sagat/scenarios/rollout.h"
#include "sagat/scenarios/success.h"

namespace py = pybind11;

namespace sagat::python {
namespace {

using ObjectPtr = std::shared_ptr<const scenarios::ObjectModel>;
// pybind11 holds the (never changed) object through a non-const pointer
using ObjectHolder = std::shared_ptr<scenarios::ObjectModel>;

ObjectHolder LoadObject(const std::string& name_or_path) {
  return std::const_pointer_cast<scenarios::ObjectModel>(
      scenarios::LoadCatalogueObject(name_or_path));
}

// JSON text from the library's writers as Python data.
py::object FromJson(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

Eigen::Matrix4d ToMatrix(const Pose& X) { return X.matrix(); }

// A pose given as a 4 × 4 homogeneous matrix or as [x, y, z, qx, qy, qz, qw].
Pose ToPose(const py::handle& value, const std::string& what) {
  const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!array) ThrowInputError("", what, "expected a 4 x 4 matrix or 7 numbers");
  if (array.ndim() == 1 && array.shape(0) == 7) {
    Vector7d v;
    for (int k = 0; k < 7; ++k) v[k] = array.at(k);
    return PoseFromXyzQxyzw(v, what);
  }
  if (array.ndim() == 2 && array.shape(0) == 4 && array.shape(1) == 4) {
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) T(r, c) = array.at(r, c);
    const scenarios::CandidateSet one = scenarios::CandidatesFromPoses(
        scenarios::CandidateFormat::kSagat, {T}, {0.0}, {0.0}, {}, what);
    return one.candidates.front().X_OG;
  }
  ThrowInputError("", what, "expected a 4 x 4 matrix or 7 numbers");
}

py::dict CameraToDict(const rendering::Camera& c) {
  py::dict d;
  d["width"] = c.width;
  d["height"] = c.height;
  d["fx"] = c.fx;
  d["fy"] = c.fy;
  d["cx"] = c.cx;
  d["cy"] = c.cy;
  d["near"] = c.near;
  d["far"] = c.far;
  d["X_WC"] = ToMatrix(c.X_WC);
  return d;
}

// An argument of a bound type, or an InputError naming the argument and what it takes.
template <typename T>
T CastArgument(const py::handle& value, const std::string& what, const std::string& expected) {
  try {
    return value.cast<T>();
  } catch (const py::cast_error&) {
    ThrowInputError(
        "", what,
        "expected " + expected + ", got " + py::str(py::type::of(value)).cast<std::string>());
  }
}

// Arguments that take a loaded value or its catalogue name / file.
ObjectPtr ToObject(const py::handle& value) {
  if (py::isinstance<py::str>(value))
    return scenarios::LoadCatalogueObject(value.cast<std::string>());
  return CastArgument<ObjectHolder>(value, "object", "a sagat.Object or a name or file");
}

scenarios::TaskSpec ToTask(const py::handle& value) {
  if (py::isinstance<py::str>(value))
    return scenarios::LoadCatalogueTask(value.cast<std::string>());
  return CastArgument<scenarios::TaskSpec>(value, "task", "a sagat.Task or a name or file");
}

assessment::Library ToLibrary(const py::handle& value) {
  if (py::isinstance<py::str>(value))
    return assessment::LoadCatalogueLibrary(value.cast<std::string>());
  return CastArgument<assessment::Library>(value, "library", "a sagat.Library or a name or file");
}

// Candidates: a Candidates set, a candidates file (sagat JSON) or one Grasp.
std::vector<scenarios::GraspCandidate> ToCandidates(const py::handle& value) {
  if (py::isinstance<py::str>(value)) {
    return scenarios::ReadCandidates(value.cast<std::string>(), scenarios::CandidateFormat::kSagat)
        .candidates;
  }
  if (py::isinstance<scenarios::GraspCandidate>(value))
    return {value.cast<scenarios::GraspCandidate>()};
  return CastArgument<scenarios::CandidateSet>(value, "candidates",
                                               "sagat.Candidates, a sagat.Grasp or a file")
      .candidates;
}

// A grasp: a Grasp, a grasp file (YAML/JSON) or a pose X_OG.
scenarios::GraspCandidate ToGrasp(const py::handle& value) {
  if (py::isinstance<scenarios::GraspCandidate>(value))
    return value.cast<scenarios::GraspCandidate>();
  if (py::isinstance<py::str>(value)) return scenarios::LoadGraspFile(value.cast<std::string>());
  scenarios::GraspCandidate grasp;
  grasp.id = "grasp_pose";
  grasp.X_OG = ToPose(value, "grasp");
  return grasp;
}

// One value per pose from an optional 1-D array (the default when None).
std::vector<double> PerPose(const py::object& values, size_t count, double fallback) {
  if (values.is_none()) return std::vector<double>(count, fallback);
  return values.cast<std::vector<double>>();
}

// The detector's conventions as the keyword arguments give them (None: the format's default).
scenarios::DetectorImport ToDetectorImport(const py::object& detector_frame,
                                           const py::object& tool_offset,
                                           const std::string& closing_axis,
                                           const std::string& id_prefix) {
  scenarios::DetectorImport import;
  if (!detector_frame.is_none()) import.X_OD = ToPose(detector_frame, "detector_frame");
  if (!tool_offset.is_none()) import.tool_offset = tool_offset.cast<double>();
  if (closing_axis.size() != 1)
    ThrowInputError("", "closing_axis", "must be 'x' or 'y', got '" + closing_axis + "'");
  import.closing_axis = closing_axis[0];
  import.id_prefix = id_prefix;
  return import;
}

scenarios::CandidateSet CandidatesFromArrays(
    const py::array_t<double, py::array::c_style | py::array::forcecast>& poses,
    const py::object& widths, const py::object& scores, const std::string& convention,
    const py::object& detector_frame, const py::object& tool_offset,
    const std::string& closing_axis, const std::string& id_prefix) {
  if (poses.ndim() != 3 || poses.shape(1) != 4 || poses.shape(2) != 4) {
    ThrowInputError("", "poses", "expected an N x 4 x 4 array of poses");
  }
  const size_t count = static_cast<size_t>(poses.shape(0));
  std::vector<Eigen::Matrix4d> matrices(count);
  const auto view = poses.unchecked<3>();
  for (size_t i = 0; i < count; ++i) {
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) matrices[i](r, c) = view(i, r, c);
  }
  const scenarios::DetectorImport import =
      ToDetectorImport(detector_frame, tool_offset, closing_axis, id_prefix);
  return scenarios::CandidatesFromPoses(scenarios::ParseCandidateFormat(convention, "convention"),
                                        matrices, PerPose(widths, count, 0.0),
                                        PerPose(scores, count, 0.0), import);
}

// One number of every candidate, as an array.
py::array_t<double> Column(const scenarios::CandidateSet& set,
                           double scenarios::GraspCandidate::*member) {
  py::array_t<double> out(set.candidates.size());
  for (size_t i = 0; i < set.candidates.size(); ++i) out.mutable_at(i) = set.candidates[i].*member;
  return out;
}

py::array_t<double> PosesArray(const scenarios::CandidateSet& set) {
  py::array_t<double> out({set.candidates.size(), size_t{4}, size_t{4}});
  auto view = out.mutable_unchecked<3>();
  for (size_t i = 0; i < set.candidates.size(); ++i) {
    const Eigen::Matrix4d T = set.candidates[i].X_OG.matrix();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) view(i, r, c) = T(r, c);
  }
  return out;
}

py::dict Score(const py::object& object_arg, const py::object& task_arg,
               const py::object& library_arg, const py::object& candidates_arg, uint64_t seed,
               int threads, int particles) {
  const ObjectPtr object = ToObject(object_arg);
  const scenarios::TaskSpec task = scenarios::WithFill(*object, ToTask(task_arg), {particles, 0});
  const assessment::Library library = ToLibrary(library_arg);
  const assessment::TaskAffordance& entry = library.task(task.name);
  const auto candidates = ToCandidates(candidates_arg);
  std::vector<assessment::CandidateEvaluation> evaluations;
  {
    py::gil_scoped_release release;
    evaluations = assessment::ScoreCandidates(*object, task, *entry.policy, &entry, candidates,
                                              seed, threads);
  }
  py::list rows, ranking;
  for (const auto& e : evaluations) rows.append(FromJson(assessment::EvaluationToJson(e, true)));
  for (size_t i : assessment::RankByConfidence(evaluations))
    ranking.append(evaluations[i].grasp.id);
  py::dict result;
  result["object"] = object->spec.name;
  result["task"] = task.name;
  result["library"] = library.file;
  result["delta"] = entry.threshold.delta;
  result["particles"] = task.particles;
  result["evaluations"] = rows;
  result["ranking"] = ranking;
  return result;
}

py::object Transfer(const py::object& object_arg, const py::object& task_arg,
                    const py::object& library_arg, const py::object& candidates_arg, uint64_t seed,
                    int threads, const std::string& search, int particles) {
  const ObjectPtr object = ToObject(object_arg);
  const scenarios::TaskSpec task = scenarios::WithFill(*object, ToTask(task_arg), {particles, 0});
  const assessment::Library library = ToLibrary(library_arg);
  const assessment::TaskAffordance& entry = library.task(task.name);
  const auto candidates = ToCandidates(candidates_arg);
  const assessment::TransferSearch mode = assessment::ParseTransferSearch(search, "search");
  assessment::TransferDecision decision;
  {
    py::gil_scoped_release release;
    decision = assessment::DecideTransfer(*object, task, entry, candidates, seed, mode, threads);
  }
  return FromJson(assessment::TransferDecisionToJson(decision));
}

py::object Spill(const py::object& object_arg, const py::object& candidates_arg,
                 const py::object& grasp_arg, const py::object& task_arg, uint64_t seed,
                 int threads, int particles, double fill, bool series) {
  const ObjectPtr object = ToObject(object_arg);
  if (particles > 0 && fill > 0) ThrowInputError("", "fill", "give fill or particles, not both");
  const scenarios::TaskSpec task =
      scenarios::WithFill(*object, ToTask(task_arg), {particles > 0 ? particles : -1, fill});
  if (candidates_arg.is_none() == grasp_arg.is_none())
    ThrowInputError("", "candidates", "give candidates or grasp, not both nor neither");
  const dmp::DmpPolicy policy = scenarios::FitTaskPolicy(task);
  analysis::SpillMotion motion;
  motion.policy = &policy;
  if (!grasp_arg.is_none()) {
    const scenarios::GraspCandidate grasp = ToGrasp(grasp_arg);
    analysis::SpillReport report;
    {
      py::gil_scoped_release release;
      report = analysis::RunSpill(*object, task, grasp, motion, seed);
    }
    return FromJson(analysis::SpillReportToJson(report, series));
  }
  const auto candidates = ToCandidates(candidates_arg);
  std::vector<analysis::SpillReport> reports;
  {
    py::gil_scoped_release release;
    reports = analysis::RunSpillCandidates(*object, task, candidates, motion, seed, {}, threads);
  }
  py::list out;
  for (const auto& r : reports) out.append(FromJson(analysis::SpillReportToJson(r, series)));
  return out;
}

py::object Rollout(const py::object& object_arg, const py::object& grasp_arg,
                   const py::object& task_arg, const py::object& trajectory,
                   const std::string& trajectory_frame, uint64_t seed, int particles, bool camera,
                   bool record_particles, const std::string& out) {
  const ObjectPtr object = ToObject(object_arg);
  const scenarios::TaskSpec task = scenarios::WithFill(*object, ToTask(task_arg), {particles, 0});
  const scenarios::GraspCandidate grasp = ToGrasp(grasp_arg);
  scenarios::RolloutOptions options;
  options.record_particles = record_particles;
  if (camera) options.camera = task.camera;
  // with a trajectory, `sagat rollout`; without, `sagat task run` (the task's policy)
  const std::optional<PoseTrajectory> path =
      trajectory.is_none()
          ? std::nullopt
          : std::optional<PoseTrajectory>(ReadTrajectoryCsv(trajectory.cast<std::string>()));
  const scenarios::TrajectoryFrame frame = scenarios::ParseTrajectoryFrame(trajectory_frame);
  const std::optional<dmp::DmpPolicy> policy =
      path ? std::nullopt : std::optional<dmp::DmpPolicy>(scenarios::FitTaskPolicy(task));
  scenarios::RolloutRecord record;
  std::optional<scenarios::SuccessReport> success;
  {
    py::gil_scoped_release release;
    std::unique_ptr<rendering::CameraView> view;
    if (camera) {
      view = std::make_unique<rendering::CameraView>();
      options.camera_view = view.get();
    }
    if (path) {
      record = scenarios::RunRollout(*object, task, grasp, *path, frame, seed, options);
    } else {
      scenarios::TaskRun run = scenarios::RunTask(*object, task, *policy, grasp, seed, options);
      record = std::move(run.record);
      success = run.success;
    }
  }
  if (!out.empty()) scenarios::WriteRecord(out, record);
  py::object result = FromJson(scenarios::RecordToJson(record));
  if (success) result["success"] = FromJson(scenarios::SuccessToJson(*success));
  return result;
}

// The frame's images as NumPy arrays, with the camera and the names of the labels present.
py::dict FrameToDict(const rendering::RenderedFrame& frame, const rendering::Camera& camera,
                     const rendering::ActionRegionState* state) {
  const size_t h = static_cast<size_t>(frame.rgb.height), w = static_cast<size_t>(frame.rgb.width);
  py::array_t<std::uint8_t> rgb({h, w, size_t{3}});
  std::copy(frame.rgb.data.begin(), frame.rgb.data.end(), rgb.mutable_data());
  py::array_t<float> depth({h, w});
  std::copy(frame.depth.data.begin(), frame.depth.data.end(), depth.mutable_data());
  py::array_t<std::uint32_t> labels({h, w});
  std::copy(frame.labels.data.begin(), frame.labels.data.end(), labels.mutable_data());
  py::dict names;
  for (rendering::Label label :
       std::set<rendering::Label>(frame.labels.data.begin(), frame.labels.data.end()))
    names[py::int_(label)] = rendering::LabelName(label);
  py::dict d;
  d["rgb"] = rgb;
  d["depth"] = depth;
  d["labels"] = labels;
  d["label_names"] = names;
  d["camera"] = CameraToDict(camera);
  if (state != nullptr) {
    py::dict region;
    region["visible"] = state->visible;
    region["area_px"] = state->area_px;
    region["centroid_px"] = std::vector<double>{state->centroid_px.x(), state->centroid_px.y()};
    region["orientation_rad"] = state->orientation_rad;
    region["gripper_gap_px"] = state->gripper_gap_px;
    region["gripper_gap_m"] = state->gripper_gap_m;
    d["action_region"] = region;
  }
  return d;
}

py::dict Render(const std::string& record, double time, const std::string& scene,
                const py::object& object_arg, const py::object& task_arg,
                const std::string& camera_file) {
  if (!record.empty() + !scene.empty() + !object_arg.is_none() != 1)
    ThrowInputError("", "record", "give one of a rollout record, a render scene file or an object");
  std::optional<rendering::Camera> camera;
  if (!camera_file.empty()) camera = scenarios::ReadCameraFile(camera_file);
  std::optional<scenarios::RecordedFrame> instant;
  if (!record.empty()) {
    instant = scenarios::ReadRecordFrame(record, time);
  } else if (!object_arg.is_none()) {
    // the object at rest where the task puts it, before the gripper and the liquid come
    const scenarios::TaskSpec task = ToTask(task_arg);
    instant.emplace();
    instant->object_file = ToObject(object_arg)->spec.file;
    instant->task_file = task.file;
    instant->X_WO = task.X_WO;
  }
  py::gil_scoped_release release;  // the renderer lives and dies in this call, on this thread
  if (instant) {
    rendering::CameraView view;
    const rendering::Camera used = scenarios::DrawRecordedFrame(*instant, camera, &view);
    py::gil_scoped_acquire acquire;
    py::dict d = FrameToDict(view.frame(), used, &view.state());
    d["t"] = instant->t;
    return d;
  }
  const scenarios::RenderScene file = scenarios::ReadRenderSceneFile(scene);
  const rendering::Camera used = camera        ? *camera
                                 : file.camera ? *file.camera
                                               : rendering::Camera{};
  rendering::Renderer renderer;
  const rendering::SceneSnapshot snapshot = scenarios::UploadRenderScene(file, &renderer);
  rendering::RenderedFrame frame;
  renderer.Render(used, snapshot, &frame);
  py::gil_scoped_acquire acquire;
  return FrameToDict(frame, used, nullptr);
}

}  // namespace
}  // namespace sagat::python

PYBIND11_MODULE(sagat, m) {
  using namespace sagat;
  using namespace sagat::python;
  m.doc() =
      "sagat: grasp candidates scored by simulating the task from each and comparing what the "
      "camera sees with remembered successes (Self-Assessment of Grasp Affordance Transfer).";
  rendering::ApplyRenderProcessSettings();  // before any worker thread or OpenGL context

  // errors: bad input is sagat.InputError (a ValueError) naming the file, the field and the value
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    }
  });

  m.def("scenarios_dir", &scenarios::ScenariosDir,
        "Where the shipped objects, tasks and libraries live ($SAGAT_SCENARIOS_DIR or the "
        "source tree's scenarios/).");

  py::class_<scenarios::ObjectModel, ObjectHolder>(m, "Object", "An object, built from its file.")
      .def_property_readonly("name", [](const scenarios::ObjectModel& o) { return o.spec.name; })
      .def_property_readonly("file", [](const scenarios::ObjectModel& o) { return o.spec.file; })
      .def_property_readonly("description",
                             [](const scenarios::ObjectModel& o) { return o.spec.description; })
      .def("__repr__", [](const scenarios::ObjectModel& o) {
        return "<sagat.Object " + o.spec.name + " from " + o.spec.file + ">";
      });
  m.def("load_object", &LoadObject, py::arg("name_or_file"),
        "An object by catalogue name (e.g. 'blue_mug') or YAML file.");

  py::class_<scenarios::TaskSpec>(m, "Task", "A task set-up (scene, liquid, policy, camera).")
      .def_readonly("name", &scenarios::TaskSpec::name)
      .def_property_readonly(
          "X_WO", [](const scenarios::TaskSpec& t) { return ToMatrix(t.X_WO); },
          "Where the object stands (4 x 4, world frame).")
      .def_property_readonly(
          "X_WT", [](const scenarios::TaskSpec& t) { return ToMatrix(t.X_WT); },
          "The target's pose (4 x 4, world frame).")
      .def_property_readonly(
          "camera", [](const scenarios::TaskSpec& t) { return CameraToDict(t.camera); },
          "The head camera: intrinsics (px) and X_WC, the optical frame "
          "(z forward, y down) in the world.")
      .def_property_readonly("particles", [](const scenarios::TaskSpec& t) { return t.particles; })
      .def("__repr__", [](const scenarios::TaskSpec& t) { return "<sagat.Task " + t.name + ">"; });
  m.def("load_task", &scenarios::LoadCatalogueTask, py::arg("name_or_file"),
        "A task by name ('pour', 'shake', 'handover') or YAML file.");

  py::class_<assessment::Library>(m, "Library", "A task-affordance library (sagat learn).")
      .def_readonly("file", &assessment::Library::file)
      .def_property_readonly("tasks",
                             [](const assessment::Library& l) {
                               std::vector<std::string> names;
                               for (const auto& [name, entry] : l.tasks) names.push_back(name);
                               return names;
                             })
      .def(
          "delta",
          [](const assessment::Library& l, const std::string& task) {
            return l.task(task).threshold.delta;
          },
          py::arg("task"), "The threshold delta of a task's entry.");
  m.def("load_library", &assessment::LoadCatalogueLibrary, py::arg("name_or_file"),
        "A library by shipped name (e.g. 'blue_mug') or JSON file.");

  py::class_<scenarios::GraspCandidate>(m, "Grasp", "One grasp candidate (gripper frame in O).")
      .def_readwrite("id", &scenarios::GraspCandidate::id)
      .def_property_readonly(
          "pose", [](const scenarios::GraspCandidate& g) { return ToMatrix(g.X_OG); },
          "X_OG, 4 x 4: origin between the pads, z approach, y closing axis.")
      .def_readwrite("width", &scenarios::GraspCandidate::width)
      .def_readwrite("score", &scenarios::GraspCandidate::score)
      .def("__repr__",
           [](const scenarios::GraspCandidate& g) { return "<sagat.Grasp " + g.id + ">"; });

  py::class_<scenarios::CandidateSet>(m, "Candidates", "Grasp candidates with their source.")
      .def_static("from_arrays", &CandidatesFromArrays, py::arg("poses"),
                  py::arg("widths") = py::none(), py::arg("scores") = py::none(), py::kw_only(),
                  py::arg("convention") = "sagat", py::arg("detector_frame") = py::none(),
                  py::arg("tool_offset") = py::none(), py::arg("closing_axis") = "x",
                  py::arg("id_prefix") = "det",
                  "Candidates from N x 4 x 4 poses, as `sagat candidates --from` converts a "
                  "detector's file: convention 'sagat' (X_OG), 'contact_graspnet' (the hand "
                  "frame, closing_axis x or y, tool_offset default 0.1034 m) or 'gpd'; "
                  "detector_frame X_OD (4 x 4 or x y z qx qy qz qw) is the detector's frame "
                  "(e.g. its camera) in the object frame. Widths in m (0: fully open).")
      .def_readonly("object", &scenarios::CandidateSet::object)
      .def_readonly("task", &scenarios::CandidateSet::task)
      .def_readonly("source", &scenarios::CandidateSet::source)
      .def_property_readonly("poses", &PosesArray, "X_OG of every candidate, N x 4 x 4.")
      .def_property_readonly(
          "widths",
          [](const scenarios::CandidateSet& s) {
            return Column(s, &scenarios::GraspCandidate::width);
          },
          "Openings before closing (m; 0: fully open), N.")
      .def_property_readonly(
          "scores",
          [](const scenarios::CandidateSet& s) {
            return Column(s, &scenarios::GraspCandidate::score);
          },
          "Detector scores, N.")
      .def_property_readonly("ids",
                             [](const scenarios::CandidateSet& s) {
                               std::vector<std::string> v;
                               for (const auto& g : s.candidates) v.push_back(g.id);
                               return v;
                             })
      .def("__len__", [](const scenarios::CandidateSet& s) { return s.candidates.size(); })
      .def("__getitem__",
           [](const scenarios::CandidateSet& s, long i) {
             const long n = static_cast<long>(s.candidates.size());
             if (i < 0) i += n;
             if (i < 0 || i >= n) throw py::index_error("candidate index out of range");
             return s.candidates[static_cast<size_t>(i)];
           })
      .def(
          "save",
          [](const scenarios::CandidateSet& s, const std::string& path) {
            scenarios::WriteCandidates(path, s);
          },
          py::arg("path"), "Writes the set as a sagat.candidates/1 JSON file.");

  m.def(
      "read_candidates",
      [](const std::string& path, const std::string& format, const py::object& detector_frame,
         const py::object& tool_offset, const std::string& closing_axis) {
        return scenarios::ReadCandidates(
            path, scenarios::ParseCandidateFormat(format, "format"),
            ToDetectorImport(detector_frame, tool_offset, closing_axis, "det"));
      },
      py::arg("path"), py::kw_only(), py::arg("format") = "sagat",
      py::arg("detector_frame") = py::none(), py::arg("tool_offset") = py::none(),
      py::arg("closing_axis") = "x",
      "A candidate file of any format (as sagat candidates --from).");
  m.def(
      "sample_candidates",
      [](const py::object& object_arg, const py::object& task_arg, int count, uint64_t seed) {
        const ObjectPtr object = ToObject(object_arg);
        const scenarios::TaskSpec task = ToTask(task_arg);
        scenarios::CandidateOptions options;
        options.num_candidates = count;
        scenarios::CandidateSet set;
        set.object = object->spec.name;
        set.task = task.name;
        set.source = "sampler seed " + std::to_string(seed);
        py::gil_scoped_release release;
        set.candidates = scenarios::SampleAntipodalCandidates(*object, task, options, seed);
        return set;
      },
      py::arg("object"), py::arg("task") = "pour", py::arg("count") = 100, py::arg("seed") = 1,
      "Antipodal candidates on the object at rest in the task's scene (sagat candidates "
      "--sample).");

  m.def("score", &Score, py::arg("object"), py::arg("task"), py::arg("library"),
        py::arg("candidates"), py::kw_only(), py::arg("seed") = 1, py::arg("threads") = 0,
        py::arg("particles") = -1,
        "sagat score: every candidate rolled out and seen by the camera; 'evaluations' holds "
        "the lines sagat score writes (id, confidence, accepted, status, success, liquid...) in "
        "the candidates' order, 'ranking' the ids by confidence.");
  m.def("transfer", &Transfer, py::arg("object"), py::arg("task"), py::arg("library"),
        py::arg("candidates"), py::kw_only(), py::arg("seed") = 1, py::arg("threads") = 0,
        py::arg("search") = "one_shot", py::arg("particles") = -1,
        "sagat transfer (Algorithm 1): the decision sagat transfer --out writes, with the "
        "candidates tried; search 'one_shot', 'exhaustive' or 'one_shot_only'.");
  m.def("spill", &Spill, py::arg("object"), py::arg("candidates") = py::none(), py::kw_only(),
        py::arg("grasp") = py::none(), py::arg("task") = "pour", py::arg("seed") = 1,
        py::arg("threads") = 0, py::arg("particles") = -1, py::arg("fill") = 0.0,
        py::arg("series") = false,
        "sagat spill: the spill report of one grasp (a dict), or of each candidate (a list).");
  m.def("rollout", &Rollout, py::arg("object"), py::arg("grasp"), py::kw_only(),
        py::arg("task") = "pour", py::arg("trajectory") = py::none(),
        py::arg("trajectory_frame") = "world", py::arg("seed") = 1, py::arg("particles") = -1,
        py::arg("camera") = true, py::arg("record_particles") = false, py::arg("out") = "",
        "One rollout's record (sagat.rollout/1) as a dict: a trajectory CSV as sagat rollout, "
        "else the task's policy as sagat task run (then with 'success', the ground truth). "
        "`out` also writes the record file (for render).");
  m.def("render", &Render, py::arg("record") = "", py::kw_only(), py::arg("time") = 0.0,
        py::arg("scene") = "", py::arg("object") = py::none(), py::arg("task") = "pour",
        py::arg("camera") = "",
        "sagat render: a record's frame (nearest to `time`, s), a render scene file, or the "
        "object at rest in the task's scene (no gripper, no liquid), through the task's camera "
        "unless `camera` names a camera file; as "
        "'rgb' (H x W x 3 uint8), 'depth' (H x W float32, m along the optical axis, inf where "
        "nothing was drawn), 'labels' (H x W uint32, names in 'label_names') and 'camera' "
        "(fx, fy, cx, cy, width, height, X_WC).");
}

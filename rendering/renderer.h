#pragma once
/// @file
/// Offscreen rendering of a scene snapshot on the CPU (OSMesa, llvmpipe, OpenGL 4.5 core):
/// colour, an exact label image and depth.

#include <memory>
#include <string>
#include <thread>

#include <Eigen/Core>

#include "sagat/common/mesh.h"
#include "sagat/rendering/camera.h"
#include "sagat/rendering/image.h"
#include "sagat/rendering/scene.h"

namespace sagat::rendering {

/// How particles are drawn.
enum class ParticleMode {
  /// Point-sprite impostors: one point per particle; the fragment shader intersects each
  /// pixel's ray with the sphere, so coverage, depth and normal are those of the exact sphere.
  /// Fast (one vertex per particle); the default. A sprite is culled when its centre leaves
  /// the view, and its size is capped by the implementation (255 px on llvmpipe).
  kImpostor,
  /// Instanced geodesic spheres (80 triangles with the default subdivision). Reference mode.
  kSphere,
};

/// Renderer settings. Defaults inline.
struct RendererOptions {
  ParticleMode particle_mode = ParticleMode::kImpostor;
  /// Subdivisions of the icosahedron in ParticleMode::kSphere: 20 · 4^n triangles (1 → 80).
  int sphere_subdivisions = 1;
  /// Colour of pixels where nothing is drawn (linear RGB in [0, 1]).
  Eigen::Vector3f background_color{0.62f, 0.70f, 0.78f};
  /// Direction towards the light in the optical frame C (a headlight slightly above and left of
  /// the camera);
  /// normalised on use.
  Eigen::Vector3d light_direction_C{-0.25, -0.35, -0.9};
  /// Ambient share of the Lambert shading: colour = albedo · (ambient + (1 − ambient) · max(0,
  /// n · l)), in [0, 1].
  double ambient = 0.35;
  /// Throw when the camera's origin lies inside the mesh-frame bounding box of a mesh instance
  /// (see Renderer::Render()).
  bool check_camera_outside_meshes = true;

  /// True when usable; otherwise false with a message naming the field. Nullable: error.
  bool IsValid(std::string* error) const;
};

/// Process-wide settings the renderer depends on, as applied (see
/// ApplyRenderProcessSettings()). Results record what was requested and what is in effect.
struct RenderProcessSettings {
  /// mallopt(M_TRIM_THRESHOLD, 1 GiB) succeeded: glibc keeps freed memory instead of returning
  /// it to the kernel ~40 times a frame (33–43 ms per frame without, 2–6 ms with).
  bool malloc_trim_threshold_set = false;
  /// mallopt(M_MMAP_THRESHOLD, 32 MiB) succeeded. Needed as well: setting M_TRIM_THRESHOLD
  /// turns off glibc's dynamic mmap threshold, which would otherwise leave every block over
  /// 128 KiB (a 320 × 240 RGBA buffer is 300 KiB) to an mmap/munmap pair per frame.
  bool malloc_mmap_threshold_set = false;
  /// The value of LP_NUM_THREADS in effect (llvmpipe rasteriser threads; "0" = rasterise in
  /// the calling thread, right when candidates render in parallel).
  std::string lp_num_threads;
  /// True when LP_NUM_THREADS came from the user's environment and was left alone.
  bool lp_num_threads_from_user = false;
  /// OpenCV's thread count after the settings (1: the mask work runs in the calling thread).
  int opencv_threads = 0;
  /// True when the settings were applied before the process created its first OSMesa context
  /// (llvmpipe reads LP_NUM_THREADS once, when its screen is created).
  bool applied_before_first_context = false;
};

/// Applies the process-wide settings once (later calls return the first result): the two
/// mallopt() calls above, LP_NUM_THREADS=0 unless the user set it, cv::setNumThreads(1).
/// Renderer's constructor calls it; call it yourself from main() before starting worker
/// threads, because setenv() is not thread-safe against concurrent getenv().
/// Thread-safe (std::call_once).
const RenderProcessSettings& ApplyRenderProcessSettings();

/// The settings in effect, or a default-constructed value if never applied. Thread-safe.
RenderProcessSettings GetRenderProcessSettings();

/// One OSMesa context (OpenGL 4.5 core) with its framebuffer, shaders and uploaded meshes.
///
/// Per frame:
/// @code
///   renderer.Render(camera, snapshot, &frame);   // frame.rgb, frame.labels, frame.depth
/// @endcode
/// Meshes are uploaded once per scene with AddMesh() and dropped with ClearMeshes().
///
/// Drawing: mesh instances with in_color = true and then the particles are drawn into colour,
/// label and depth at once with a depth test (no blending, no anti-aliasing, so every label
/// pixel is exactly one scene label); then instances with in_color = false are drawn into the
/// label image only. Pixel (u, v) is covered when its centre is (see camera.h).
///
/// Thread-safety: a Renderer belongs to the thread that constructed it. Every method must be
/// called on that thread (enforced: a call from another thread aborts), and it cannot be moved
/// or copied. Create one per worker thread, once, and reuse it (creation costs 60–80 ms); any
/// number of Renderers may live in different threads and render concurrently, and give
/// bit-identical images for the same input. Several Renderers on one thread are allowed (each
/// call makes its own context current).
class Renderer {
 public:
  /// Creates the context. Applies ApplyRenderProcessSettings() first.
  /// @throws InputError if `options` is invalid; std::runtime_error if OSMesa cannot create an
  ///   OpenGL 4.5 core context or a shader does not compile (a broken installation).
  explicit Renderer(const RendererOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  Renderer(Renderer&&) = delete;
  Renderer& operator=(Renderer&&) = delete;

  /// Uploads a mesh (mesh-frame coordinates, metres) and returns its handle. Faces are shaded
  /// flat; both sides are lit.
  /// @throws InputError if the mesh is empty, has a non-finite vertex or an index out of range.
  MeshId AddMesh(const TriangleMesh& mesh);

  /// Drops every uploaded mesh (between rollouts or scenes); old MeshIds become invalid.
  void ClearMeshes();

  /// Number of meshes uploaded since the last ClearMeshes().
  int num_meshes() const;

  /// Mesh-frame bounding box of an uploaded mesh (m). @throws InputError for a bad id.
  const Eigen::AlignedBox3d& mesh_bounds(MeshId id) const;

  /// Renders one frame.
  /// @param[in] camera intrinsics and pose; the framebuffer follows its size.
  /// @param[in] snapshot instances of uploaded meshes and particles.
  /// @param[out] frame rgb (width × height × 3), labels and depth (metres along z_C, +infinity
  ///   where nothing was drawn); an image left out of `targets` is emptied. Its buffers are
  ///   reused: no allocation when the size is unchanged. Not null.
  /// @param[in] targets the images to fill besides the labels.
  /// @throws InputError if the camera is invalid (names the field and value), an instance
  ///   names an unknown MeshId, a particle radius is not positive, or — with
  ///   check_camera_outside_meshes — the camera's origin lies inside the bounding box of a mesh
  ///   instance (taken in the mesh's own frame, so it follows the instance's pose).
  void Render(const Camera& camera, const SceneSnapshot& snapshot, RenderedFrame* frame,
              const RenderTargets& targets = {});

  const RendererOptions& options() const { return options_; }

  /// A description of the OpenGL implementation, e.g. "4.5 (Core Profile) Mesa 22.3.6 /
  /// llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string gl_description() const;

 private:
  struct Impl;
  void CheckThread() const;
  /// The snapshot's particle count; throws InputError for a camera inside a mesh's bounds
  /// (when checked) or a particle radius that is not a positive number.
  size_t CheckSnapshot(const Camera& camera, const SceneSnapshot& snapshot) const;

  RendererOptions options_;
  std::thread::id owner_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sagat::rendering

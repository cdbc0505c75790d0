#include "sagat/rendering/renderer.h"

#include <malloc.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <opencv2/core.hpp>

#include "sagat/common/error.h"
#include "sagat/rendering/shapes.h"

namespace sagat::rendering {
namespace {

// --- process-wide settings -----------------------------------------------------------------

constexpr int kMallocTrimThreshold = 1 << 30;
// glibc refuses M_MMAP_THRESHOLD above HEAP_MAX_SIZE / 2 = 32 MiB on 64-bit systems.
constexpr int kMallocMmapThreshold = 32 << 20;

std::atomic<int> g_contexts_created{0};
std::once_flag g_settings_once;
std::mutex g_settings_mutex;
RenderProcessSettings g_settings;
bool g_settings_applied = false;

// --- shaders -------------------------------------------------------------------------------

// the one fragment shader of meshes and sphere particles: flat Lambert shading, both sides lit
// the one fragment shader of meshes and sphere particles: Lambert shading, both sides lit. Meshes
// are shaded flat with the face normal from the screen-space derivatives of the position (exact
// per triangle, so meshes can be drawn indexed without normals); spheres pass smooth normals.
constexpr const char* kShadedFragment = R"(#version 450 core
in vec3 v_position_C;
in vec3 v_normal_C;
uniform bool u_flat;
uniform vec3 u_color;
uniform uint u_label;
uniform vec3 u_light_C;
uniform float u_ambient;
layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_label;
layout(location = 2) out float o_depth;
void main() {
  vec3 n = u_flat ? cross(dFdx(v_position_C), dFdy(v_position_C)) : v_normal_C;
  n = normalize(n);
  if (dot(n, v_position_C) > 0.0) n = -n;
  float lambert = max(dot(n, u_light_C), 0.0);
  o_color = vec4(u_color * (u_ambient + (1.0 - u_ambient) * lambert), 1.0);
  o_label = u_label;
  o_depth = v_position_C.z;
}
)";

constexpr const char* kMeshVertex = R"(#version 450 core
layout(location = 0) in vec3 a_position_M;
uniform mat4 u_X_CM;
uniform mat4 u_projection;
out vec3 v_position_C;
out vec3 v_normal_C;
void main() {
  vec4 p_C = u_X_CM * vec4(a_position_M, 1.0);
  v_position_C = p_C.xyz;
  v_normal_C = vec3(0.0, 0.0, -1.0);
  gl_Position = u_projection * p_C;
}
)";

constexpr const char* kSphereVertex = R"(#version 450 core
layout(location = 0) in vec3 a_unit;
layout(location = 1) in vec3 a_center_W;
uniform mat4 u_X_CW;
uniform mat4 u_projection;
uniform float u_radius;
out vec3 v_position_C;
out vec3 v_normal_C;
void main() {
  vec4 p_C = u_X_CW * vec4(a_center_W + u_radius * a_unit, 1.0);
  v_position_C = p_C.xyz;
  v_normal_C = mat3(u_X_CW) * a_unit;
  gl_Position = u_projection * p_C;
}
)";

constexpr const char* kImpostorVertex = R"(#version 450 core
layout(location = 1) in vec3 a_center_W;
uniform mat4 u_X_CW;
uniform mat4 u_projection;
uniform float u_radius;
uniform vec4 u_intrinsics;  // fx, fy, cx, cy
uniform float u_max_point_size;
flat out vec3 v_center_C;
void main() {
  vec4 c_C = u_X_CW * vec4(a_center_W, 1.0);
  v_center_C = c_C.xyz;
  // a square that holds the sphere's projected ellipse: its half size grows off-axis by about
  // 1 + tan^2 of the angle to the axis
  float z = max(c_C.z - u_radius, 1e-4);
  float tan2 = dot(c_C.xy, c_C.xy) / max(c_C.z * c_C.z, 1e-8);
  float half_size = max(u_intrinsics.x, u_intrinsics.y) * u_radius / z * (1.0 + tan2) * 1.1 + 1.0;
  gl_PointSize = min(2.0 * half_size, u_max_point_size);
  gl_Position = u_projection * c_C;
}
)";

// the impostor intersects each pixel's ray with the sphere: exact coverage, depth and normal
constexpr const char* kImpostorFragment = R"(#version 450 core
flat in vec3 v_center_C;
uniform vec3 u_color;
uniform uint u_label;
uniform vec3 u_light_C;
uniform float u_ambient;
uniform float u_radius;
uniform vec4 u_intrinsics;  // fx, fy, cx, cy
uniform vec2 u_depth_ab;
layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_label;
layout(location = 2) out float o_depth;
void main() {
  // window (x, y) = (u + 0.5, v + 0.5): the projection is flipped so rows run top first
  vec2 uv = gl_FragCoord.xy - 0.5;
  vec3 ray = vec3((uv.x - u_intrinsics.z) / u_intrinsics.x, (uv.y - u_intrinsics.w) / u_intrinsics.y, 1.0);
  // p = t ray on the sphere |p - c| = r, solved about the ray's closest point to the centre
  float a = dot(ray, ray);
  float t0 = dot(ray, v_center_C) / a;
  vec3 q = v_center_C - t0 * ray;
  float h = u_radius * u_radius - dot(q, q);
  if (h < 0.0) discard;
  vec3 p_C = (t0 - sqrt(h / a)) * ray;
  vec3 n = (p_C - v_center_C) / u_radius;
  float lambert = max(dot(n, u_light_C), 0.0);
  o_color = vec4(u_color * (u_ambient + (1.0 - u_ambient) * lambert), 1.0);
  o_label = u_label;
  o_depth = p_C.z;
  gl_FragDepth = 0.5 * (u_depth_ab.x + u_depth_ab.y / p_C.z) + 0.5;
}
)";

std::string GlErrorString(GLenum error) {
  std::ostringstream out;
  out << "0x" << std::hex << error;
  return out.str();
}

GLuint CompileShader(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error(std::string("rendering: shader does not compile: ") + log);
  }
  return shader;
}

GLuint LinkProgram(const char* vertex, const char* fragment) {
  const GLuint vs = CompileShader(GL_VERTEX_SHADER, vertex);
  const GLuint fs = CompileShader(GL_FRAGMENT_SHADER, fragment);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetProgramInfoLog(program, sizeof(log), nullptr, log);
    glDeleteProgram(program);
    throw std::runtime_error(std::string("rendering: shader program does not link: ") + log);
  }
  return program;
}

// uniform locations of one program (-1 where the program lacks the uniform)
struct Program {
  GLuint id = 0;
  GLint X = -1;  // u_X_CM or u_X_CW
  GLint projection = -1;
  GLint color = -1;
  GLint label = -1;
  GLint light = -1;
  GLint ambient = -1;
  GLint radius = -1;
  GLint intrinsics = -1;
  GLint max_point_size = -1;
  GLint depth_ab = -1;
  GLint flat = -1;

  void Link(const char* vertex, const char* fragment, const char* pose_name) {
    id = LinkProgram(vertex, fragment);
    X = glGetUniformLocation(id, pose_name);
    projection = glGetUniformLocation(id, "u_projection");
    color = glGetUniformLocation(id, "u_color");
    label = glGetUniformLocation(id, "u_label");
    light = glGetUniformLocation(id, "u_light_C");
    ambient = glGetUniformLocation(id, "u_ambient");
    radius = glGetUniformLocation(id, "u_radius");
    intrinsics = glGetUniformLocation(id, "u_intrinsics");
    max_point_size = glGetUniformLocation(id, "u_max_point_size");
    depth_ab = glGetUniformLocation(id, "u_depth_ab");
    flat = glGetUniformLocation(id, "u_flat");
  }
};

struct GpuMesh {
  GLuint vao = 0;
  GLuint vbo = 0;
  GLuint ebo = 0;
  GLsizei index_count = 0;
  Eigen::AlignedBox3d bounds;
};

Eigen::Matrix4f ToFloat(const Eigen::Matrix4d& m) { return m.cast<float>(); }

// What every draw call of a frame shares.
struct DrawUniforms {
  Eigen::Matrix4f projection;  // from the optical frame C to clip space, rows flipped
  Pose X_CW;                   // the world in the camera (double: mesh poses compose in double)
  Eigen::Matrix4f X_CW_f;
  Eigen::Vector3f light_C;
  float ambient = 0;
  float depth_a = 0, depth_b = 0;  // the impostors' window depth: a + b / z
};

// The projection from the optical frame C, with rows flipped so that window row v is image
// row v (row 0 at the top): readback needs no flip. The flip mirrors the winding, which does
// not matter: nothing is culled.
DrawUniforms CalcDrawUniforms(const Camera& camera, const RendererOptions& options) {
  Eigen::Matrix4d X_GC = Eigen::Matrix4d::Identity();
  X_GC(1, 1) = -1;
  X_GC(2, 2) = -1;
  Eigen::Matrix4d flip = Eigen::Matrix4d::Identity();
  flip(1, 1) = -1;
  DrawUniforms u;
  u.projection = ToFloat(flip * CalcGlProjectionMatrix(camera) * X_GC);
  const double n = camera.near, f = camera.far;
  u.depth_a = static_cast<float>((f + n) / (f - n));
  u.depth_b = static_cast<float>(-2 * f * n / (f - n));
  u.light_C = options.light_direction_C.normalized().cast<float>();
  u.ambient = static_cast<float>(options.ambient);
  u.X_CW = camera.X_WC.inverse(Eigen::Isometry);
  u.X_CW_f = ToFloat(u.X_CW.matrix());
  return u;
}

}  // namespace

// --- process settings ----------------------------------------------------------------------

const RenderProcessSettings& ApplyRenderProcessSettings() {
  std::call_once(g_settings_once, [] {
    RenderProcessSettings settings;
    settings.applied_before_first_context = g_contexts_created.load() == 0;
    settings.malloc_trim_threshold_set = mallopt(M_TRIM_THRESHOLD, kMallocTrimThreshold) == 1;
    settings.malloc_mmap_threshold_set = mallopt(M_MMAP_THRESHOLD, kMallocMmapThreshold) == 1;
    const char* user = std::getenv("LP_NUM_THREADS");
    if (user != nullptr) {
      settings.lp_num_threads = user;
      settings.lp_num_threads_from_user = true;
    } else {
      setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
      settings.lp_num_threads = "0";
    }
    cv::setNumThreads(1);
    settings.opencv_threads = cv::getNumThreads();
    std::lock_guard<std::mutex> lock(g_settings_mutex);
    g_settings = settings;
    g_settings_applied = true;
  });
  return g_settings;
}

RenderProcessSettings GetRenderProcessSettings() {
  std::lock_guard<std::mutex> lock(g_settings_mutex);
  return g_settings_applied ? g_settings : RenderProcessSettings{};
}

bool RendererOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (sphere_subdivisions < 0 || sphere_subdivisions > 4) {
    return fail("field 'sphere_subdivisions': " + std::to_string(sphere_subdivisions) +
                " is outside [0, 4]");
  }
  if (!background_color.allFinite() || background_color.minCoeff() < 0 ||
      background_color.maxCoeff() > 1) {
    return fail("field 'background_color': components must lie in [0, 1]");
  }
  if (!light_direction_C.allFinite() || light_direction_C.norm() < 1e-9) {
    return fail("field 'light_direction_C': must be a finite non-zero vector");
  }
  if (!(ambient >= 0 && ambient <= 1)) {
    return fail("field 'ambient': " + std::to_string(ambient) + " is outside [0, 1]");
  }
  return true;
}

// --- the context ---------------------------------------------------------------------------

struct Renderer::Impl {
  OSMesaContext context = nullptr;
  // OSMesa's own framebuffer is never drawn into; it only has to exist for MakeCurrent
  std::vector<unsigned char> default_buffer = std::vector<unsigned char>(4 * 4 * 4);

  GLuint fbo = 0;
  GLuint color_rb = 0, label_rb = 0, depth_image_rb = 0, depth_rb = 0;
  int fb_width = 0, fb_height = 0;

  Program mesh_program, sphere_program, impostor_program;
  std::vector<GpuMesh> meshes;

  // particles: one stream buffer of centres (float xyz), refilled every frame
  GLuint particle_vbo = 0;
  size_t particle_capacity = 0;  // floats
  std::vector<float> particle_scratch;
  GLuint impostor_vao = 0;
  GLuint sphere_vao = 0, sphere_vbo = 0, sphere_ebo = 0;
  GLsizei sphere_index_count = 0;
  float max_point_size = 1;

  void MakeCurrent() {
    if (OSMesaGetCurrentContext() == context) return;
    if (!OSMesaMakeCurrent(context, default_buffer.data(), GL_UNSIGNED_BYTE, 4, 4)) {
      throw std::runtime_error("rendering: OSMesaMakeCurrent failed");
    }
  }

  void CheckGl(const char* what) {
    const GLenum error = glGetError();
    if (error != GL_NO_ERROR) {
      throw std::runtime_error(std::string("rendering: OpenGL error ") + GlErrorString(error) +
                               " in " + what);
    }
  }

  void ResizeFramebuffer(int width, int height) {
    if (width == fb_width && height == fb_height) return;
    if (fbo == 0) {
      glGenFramebuffers(1, &fbo);
      GLuint rbs[4];
      glGenRenderbuffers(4, rbs);
      color_rb = rbs[0];
      label_rb = rbs[1];
      depth_image_rb = rbs[2];
      depth_rb = rbs[3];
    }
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    const struct {
      GLuint rb;
      GLenum format;
      GLenum attachment;
    } attachments[] = {{color_rb, GL_RGBA8, GL_COLOR_ATTACHMENT0},
                       {label_rb, GL_R32UI, GL_COLOR_ATTACHMENT1},
                       {depth_image_rb, GL_R32F, GL_COLOR_ATTACHMENT2},
                       {depth_rb, GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT}};
    for (const auto& a : attachments) {
      glBindRenderbuffer(GL_RENDERBUFFER, a.rb);
      glRenderbufferStorage(GL_RENDERBUFFER, a.format, width, height);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, a.attachment, GL_RENDERBUFFER, a.rb);
    }
    const GLenum draw_buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1,
                                   GL_COLOR_ATTACHMENT2};
    glDrawBuffers(3, draw_buffers);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("rendering: framebuffer incomplete, status " +
                               GlErrorString(status));
    }
    fb_width = width;
    fb_height = height;
    CheckGl("framebuffer set-up");
  }

  void CreateParticleGeometry(int subdivisions) {
    glGenBuffers(1, &particle_vbo);
    // impostors: attribute 1 = centre, one vertex per particle
    glGenVertexArrays(1, &impostor_vao);
    // spheres: attribute 0 = unit-sphere vertex, attribute 1 = centre per instance
    const TriangleMesh sphere = MakeSphereMesh(1.0, subdivisions);
    std::vector<float> unit;
    for (const auto& v : sphere.vertices) {
      unit.insert(unit.end(), {float(v.x()), float(v.y()), float(v.z())});
    }
    std::vector<GLuint> indices;
    for (const auto& t : sphere.triangles) {
      indices.insert(indices.end(), {GLuint(t[0]), GLuint(t[1]), GLuint(t[2])});
    }
    sphere_index_count = static_cast<GLsizei>(indices.size());
    glGenVertexArrays(1, &sphere_vao);
    glBindVertexArray(sphere_vao);
    glGenBuffers(1, &sphere_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, sphere_vbo);
    glBufferData(GL_ARRAY_BUFFER, unit.size() * sizeof(float), unit.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glGenBuffers(1, &sphere_ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, sphere_ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(GLuint), indices.data(),
                 GL_STATIC_DRAW);
    glBindVertexArray(0);
  }

  // Binds and sizes the framebuffer, selects the images asked for and clears them:
  // background colour, label 0, depth +infinity.
  void BeginFrame(const Camera& camera, const RenderTargets& targets,
                  const Eigen::Vector3f& background_color) {
    MakeCurrent();
    ResizeFramebuffer(camera.width, camera.height);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glViewport(0, 0, camera.width, camera.height);
    // llvmpipe drops a shader's work for outputs whose buffer is NONE
    const GLenum draw_buffers[] = {targets.color ? GLenum(GL_COLOR_ATTACHMENT0) : GLenum(GL_NONE),
                                   GL_COLOR_ATTACHMENT1,
                                   targets.depth ? GLenum(GL_COLOR_ATTACHMENT2) : GLenum(GL_NONE)};
    glDrawBuffers(3, draw_buffers);
    glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glColorMaski(2, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    const GLfloat background[4] = {background_color.x(), background_color.y(), background_color.z(),
                                   1.0f};
    const GLuint background_label[4] = {ToLabel(PartLabel::kBackground), 0, 0, 0};
    const GLfloat infinite_depth[4] = {std::numeric_limits<float>::infinity(), 0, 0, 0};
    const GLfloat one = 1.0f;
    if (targets.color) glClearBufferfv(GL_COLOR, 0, background);
    glClearBufferuiv(GL_COLOR, 1, background_label);
    if (targets.depth) glClearBufferfv(GL_COLOR, 2, infinite_depth);
    glClearBufferfv(GL_DEPTH, 0, &one);
  }

  void UseProgram(const Program& p, const DrawUniforms& u) {
    glUseProgram(p.id);
    glUniformMatrix4fv(p.projection, 1, GL_FALSE, u.projection.data());
    glUniform3fv(p.light, 1, u.light_C.data());
    glUniform1f(p.ambient, u.ambient);
  }

  // The mesh instances whose in_color is `in_color`.
  void DrawMeshes(const DrawUniforms& u, const SceneSnapshot& snapshot, bool in_color) {
    UseProgram(mesh_program, u);
    glUniform1i(mesh_program.flat, 1);
    for (const MeshInstance& instance : snapshot.meshes) {
      if (instance.in_color != in_color) continue;
      const GpuMesh& mesh = meshes[instance.mesh.value];
      const Eigen::Matrix4f X_CM = ToFloat((u.X_CW * instance.X_WM).matrix());
      glUniformMatrix4fv(mesh_program.X, 1, GL_FALSE, X_CM.data());
      glUniform3fv(mesh_program.color, 1, instance.color.data());
      glUniform1ui(mesh_program.label, instance.label);
      glBindVertexArray(mesh.vao);
      glDrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr);
    }
  }

  // Uploads every particle centre once, then draws one call per set.
  void DrawParticles(const DrawUniforms& u, const Camera& camera, const SceneSnapshot& snapshot,
                     size_t num_particles, ParticleMode mode) {
    std::vector<float>& centres = particle_scratch;
    centres.resize(num_particles * 3);
    size_t k = 0;
    for (const auto& set : snapshot.particles) {
      for (const auto& p : set.positions_W) {
        centres[k++] = static_cast<float>(p.x());
        centres[k++] = static_cast<float>(p.y());
        centres[k++] = static_cast<float>(p.z());
      }
    }
    glBindBuffer(GL_ARRAY_BUFFER, particle_vbo);
    if (centres.size() > particle_capacity) {
      particle_capacity = std::max(centres.size(), 2 * particle_capacity);
      glBufferData(GL_ARRAY_BUFFER, particle_capacity * sizeof(float), nullptr, GL_STREAM_DRAW);
    }
    glBufferSubData(GL_ARRAY_BUFFER, 0, centres.size() * sizeof(float), centres.data());

    const bool impostors = mode == ParticleMode::kImpostor;
    const Program& p = impostors ? impostor_program : sphere_program;
    UseProgram(p, u);
    if (!impostors) glUniform1i(p.flat, 0);
    glUniformMatrix4fv(p.X, 1, GL_FALSE, u.X_CW_f.data());
    if (impostors) {
      glUniform4f(p.intrinsics, static_cast<float>(camera.fx), static_cast<float>(camera.fy),
                  static_cast<float>(camera.cx), static_cast<float>(camera.cy));
      glUniform1f(p.max_point_size, max_point_size);
      glUniform2f(p.depth_ab, u.depth_a, u.depth_b);
      glBindVertexArray(impostor_vao);
    } else {
      glBindVertexArray(sphere_vao);
    }
    size_t first = 0;
    for (const auto& set : snapshot.particles) {
      const GLsizei count = static_cast<GLsizei>(set.positions_W.size());
      if (count == 0) continue;
      glUniform1f(p.radius, static_cast<float>(set.radius));
      glUniform3fv(p.color, 1, set.color.data());
      glUniform1ui(p.label, set.label);
      // the centre attribute starts at this set's first particle
      glBindBuffer(GL_ARRAY_BUFFER, particle_vbo);
      glEnableVertexAttribArray(1);
      glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0,
                            reinterpret_cast<const void*>(first * 3 * sizeof(float)));
      if (impostors) {
        glDrawArrays(GL_POINTS, 0, count);
      } else {
        glVertexAttribDivisor(1, 1);
        glDrawElementsInstanced(GL_TRIANGLES, sphere_index_count, GL_UNSIGNED_INT, nullptr, count);
      }
      first += count;
    }
  }

  // Label-only instances, after everything else: colour and depth image masked, the depth
  // test still applies.
  void DrawLabelOnlyMeshes(const DrawUniforms& u, const SceneSnapshot& snapshot) {
    bool any_label_only = false;
    for (const auto& instance : snapshot.meshes) any_label_only |= !instance.in_color;
    if (any_label_only) {
      glColorMaski(0, GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
      glColorMaski(2, GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
      DrawMeshes(u, snapshot, /*in_color=*/false);
      glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      glColorMaski(2, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    }
    glBindVertexArray(0);
  }

  // Rows come out top row first thanks to the flipped projection. Every pixel is read over,
  // so an image is resized only when its size changes.
  void ReadBack(const Camera& camera, const RenderTargets& targets, RenderedFrame* frame) {
    const int w = camera.width, h = camera.height;
    auto fit = [](auto* image, bool wanted, int width, int height) {
      if (!wanted) width = height = 0;
      if (image->width != width || image->height != height) image->Resize(width, height);
    };
    fit(&frame->rgb, targets.color, w, h);
    fit(&frame->labels, true, w, h);
    fit(&frame->depth, targets.depth, w, h);
    if (targets.color) {
      glReadBuffer(GL_COLOR_ATTACHMENT0);
      glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, frame->rgb.data.data());
    }
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_INT, frame->labels.data.data());
    if (targets.depth) {
      glReadBuffer(GL_COLOR_ATTACHMENT2);
      glReadPixels(0, 0, w, h, GL_RED, GL_FLOAT, frame->depth.data.data());
    }
  }

  void DeleteMeshes() {
    for (auto& m : meshes) {
      glDeleteBuffers(1, &m.vbo);
      glDeleteBuffers(1, &m.ebo);
      glDeleteVertexArrays(1, &m.vao);
    }
    meshes.clear();
  }
};

Renderer::Renderer(const RendererOptions& options)
    : options_(options), owner_(std::this_thread::get_id()), impl_(std::make_unique<Impl>()) {
  std::string error;
  if (!options_.IsValid(&error)) throw InputError("renderer options: " + error);
  ApplyRenderProcessSettings();

  // an OpenGL 4.5 core context without a depth buffer of its own (we draw into an FBO)
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            4,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            5,
                            0};
  impl_->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (impl_->context == nullptr) {
    throw std::runtime_error(
        "rendering: OSMesaCreateContextAttribs could not create an OpenGL 4.5 core context");
  }
  ++g_contexts_created;
  try {
    impl_->MakeCurrent();
    glGetError();  // drop anything left from context creation

    // the programs
    impl_->mesh_program.Link(kMeshVertex, kShadedFragment, "u_X_CM");
    impl_->sphere_program.Link(kSphereVertex, kShadedFragment, "u_X_CW");
    impl_->impostor_program.Link(kImpostorVertex, kImpostorFragment, "u_X_CW");

    // fixed state: depth test, no blending, no dithering, no multisampling, point sprites
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_BLEND);
    glDisable(GL_DITHER);
    glDisable(GL_MULTISAMPLE);
    glDisable(GL_CULL_FACE);
    glEnable(GL_PROGRAM_POINT_SIZE);
    GLfloat range[2] = {1, 1};
    glGetFloatv(GL_ALIASED_POINT_SIZE_RANGE, range);
    impl_->max_point_size = range[1];
    glPixelStorei(GL_PACK_ALIGNMENT, 1);

    impl_->CreateParticleGeometry(options_.sphere_subdivisions);
    impl_->CheckGl("context set-up");
  } catch (...) {
    OSMesaDestroyContext(impl_->context);
    throw;
  }
}

Renderer::~Renderer() {
  if (impl_ == nullptr || impl_->context == nullptr) return;
  if (std::this_thread::get_id() == owner_) {
    // free the GL objects while the context is current
    try {
      impl_->MakeCurrent();
      impl_->DeleteMeshes();
    } catch (...) {
    }
  }
  OSMesaDestroyContext(impl_->context);
}

void Renderer::CheckThread() const {
  // a context belongs to the thread that created it; using it elsewhere is a programming error
  SAGAT_DEMAND(std::this_thread::get_id() == owner_);
}

std::string Renderer::gl_description() const {
  CheckThread();
  impl_->MakeCurrent();
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return std::string(version ? version : "?") + " / " + (renderer ? renderer : "?");
}

MeshId Renderer::AddMesh(const TriangleMesh& mesh) {
  CheckThread();
  if (mesh.empty()) ThrowInputError("", "mesh", "has no triangle");
  const int num_vertices = static_cast<int>(mesh.vertices.size());
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) ThrowInputError("", "mesh", "has a vertex that is not finite");
  }
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= num_vertices) {
        ThrowInputError("", "mesh",
                        "triangle index " + std::to_string(t[k]) + " is out of range [0, " +
                            std::to_string(num_vertices) + ")");
      }
    }
  }
  // indexed triangles, positions only: the fragment shader shades them flat
  std::vector<float> positions;
  positions.reserve(mesh.vertices.size() * 3);
  for (const auto& v : mesh.vertices) {
    positions.insert(positions.end(), {float(v.x()), float(v.y()), float(v.z())});
  }
  std::vector<GLuint> indices;
  indices.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles) {
    indices.insert(indices.end(), {GLuint(t[0]), GLuint(t[1]), GLuint(t[2])});
  }
  impl_->MakeCurrent();
  GpuMesh gpu;
  gpu.index_count = static_cast<GLsizei>(indices.size());
  gpu.bounds = mesh.CalcBounds();
  glGenVertexArrays(1, &gpu.vao);
  glBindVertexArray(gpu.vao);
  glGenBuffers(1, &gpu.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, gpu.vbo);
  glBufferData(GL_ARRAY_BUFFER, positions.size() * sizeof(float), positions.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glGenBuffers(1, &gpu.ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(GLuint), indices.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  impl_->CheckGl("AddMesh");
  impl_->meshes.push_back(gpu);
  return MeshId{static_cast<int>(impl_->meshes.size()) - 1};
}

void Renderer::ClearMeshes() {
  CheckThread();
  impl_->MakeCurrent();
  impl_->DeleteMeshes();
}

int Renderer::num_meshes() const { return static_cast<int>(impl_->meshes.size()); }

const Eigen::AlignedBox3d& Renderer::mesh_bounds(MeshId id) const {
  if (id.value < 0 || id.value >= num_meshes()) {
    ThrowInputError("", "mesh",
                    "MeshId " + std::to_string(id.value) + " is not one of the " +
                        std::to_string(num_meshes()) + " uploaded meshes");
  }
  return impl_->meshes[id.value].bounds;
}

void Renderer::Render(const Camera& camera, const SceneSnapshot& snapshot, RenderedFrame* frame,
                      const RenderTargets& targets) {
  CheckThread();
  SAGAT_DEMAND(frame != nullptr);
  camera.Validate("camera");
  const size_t num_particles = CheckSnapshot(camera, snapshot);  // before touching the context
  Impl& gl = *impl_;
  gl.BeginFrame(camera, targets, options_.background_color);
  const DrawUniforms uniforms = CalcDrawUniforms(camera, options_);
  gl.DrawMeshes(uniforms, snapshot, /*in_color=*/true);
  if (num_particles > 0)
    gl.DrawParticles(uniforms, camera, snapshot, num_particles, options_.particle_mode);
  gl.DrawLabelOnlyMeshes(uniforms, snapshot);
  gl.ReadBack(camera, targets, frame);
  gl.CheckGl("Render");
}

size_t Renderer::CheckSnapshot(const Camera& camera, const SceneSnapshot& snapshot) const {
  for (size_t i = 0; i < snapshot.meshes.size(); ++i) {
    const MeshInstance& instance = snapshot.meshes[i];
    const Eigen::AlignedBox3d& bounds = mesh_bounds(instance.mesh);
    if (options_.check_camera_outside_meshes) {
      const Eigen::Vector3d p_M =
          instance.X_WM.inverse(Eigen::Isometry) * camera.X_WC.translation();
      if (bounds.contains(p_M)) {
        std::ostringstream message;
        const Eigen::Vector3d& eye = camera.X_WC.translation();
        message << "origin (" << eye.x() << ", " << eye.y() << ", " << eye.z()
                << ") m lies inside the bounding box of mesh instance " << i << " (label "
                << LabelName(instance.label) << ")";
        ThrowInputError("camera", "pose", message.str());
      }
    }
  }
  size_t num_particles = 0;
  for (const auto& set : snapshot.particles) {
    if (!(set.radius > 0 && std::isfinite(set.radius))) {
      ThrowInputError("", "particles.radius",
                      std::to_string(set.radius) + " must be a positive number of metres");
    }
    num_particles += set.positions_W.size();
  }
  return num_particles;
}

}  // namespace sagat::rendering

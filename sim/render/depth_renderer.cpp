#include "sim/render/depth_renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <stdexcept>

namespace copilot::sim {
namespace {

struct Vertex {
  float pos[3];
  float normal[3];
  float material;  // worlds::Material + 1
};

struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;

  void add_quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& d,
                const Eigen::Vector3d& n, float material) {
    const auto base = static_cast<std::uint32_t>(vertices.size());
    for (const auto* p : {&a, &b, &c, &d}) {
      vertices.push_back({{static_cast<float>(p->x()), static_cast<float>(p->y()), static_cast<float>(p->z())},
                          {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())},
                          material});
    }
    for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) indices.push_back(base + i);
  }
};

// A box of full extents `size` centred at T's origin.
void add_box(Mesh& m, const Eigen::Isometry3d& T, const Eigen::Vector3d& size, float material) {
  const Eigen::Vector3d h = 0.5 * size;
  for (int axis = 0; axis < 3; ++axis) {
    for (double s : {-1.0, 1.0}) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = s;
      const int u = (axis + 1) % 3;
      const int v = (axis + 2) % 3;
      Eigen::Vector3d corner[4];
      const double su[4] = {-1, 1, 1, -1};
      const double sv[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        corner[k][axis] = s * h[axis];
        corner[k][u] = su[k] * h[u];
        corner[k][v] = sv[k] * h[v];
        corner[k] = T * corner[k];
      }
      m.add_quad(corner[0], corner[1], corner[2], corner[3], T.linear() * n, material);
    }
  }
}

// A cylinder along T's z axis, centred at T's origin.
void add_cylinder(Mesh& m, const Eigen::Isometry3d& T, double radius, double length, float material, int segments = 24) {
  const double hz = 0.5 * length;
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2.0 * std::numbers::pi * i / segments;
    const double a1 = 2.0 * std::numbers::pi * (i + 1) / segments;
    const Eigen::Vector3d r0(std::cos(a0), std::sin(a0), 0.0);
    const Eigen::Vector3d r1(std::cos(a1), std::sin(a1), 0.0);
    const Eigen::Vector3d mid = (0.5 * (r0 + r1)).normalized();
    m.add_quad(T * Eigen::Vector3d(radius * r0 + Eigen::Vector3d(0, 0, -hz)),
               T * Eigen::Vector3d(radius * r1 + Eigen::Vector3d(0, 0, -hz)),
               T * Eigen::Vector3d(radius * r1 + Eigen::Vector3d(0, 0, hz)),
               T * Eigen::Vector3d(radius * r0 + Eigen::Vector3d(0, 0, hz)), T.linear() * mid, material);
    for (double s : {-1.0, 1.0}) {  // caps as degenerate quads (triangles)
      const Eigen::Vector3d c = T * Eigen::Vector3d(0, 0, s * hz);
      m.add_quad(c, T * Eigen::Vector3d(radius * r0 + Eigen::Vector3d(0, 0, s * hz)),
                 T * Eigen::Vector3d(radius * r1 + Eigen::Vector3d(0, 0, s * hz)), c, T.linear() * Eigen::Vector3d(0, 0, s),
                 material);
    }
  }
}

void add_sphere(Mesh& m, const Eigen::Isometry3d& T, double radius, float material) {
  const int rings = 8;
  const int segments = 16;
  const auto point = [&](int r, int s) {
    const double th = std::numbers::pi * r / rings;
    const double ph = 2.0 * std::numbers::pi * s / segments;
    return Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const Eigen::Vector3d a = point(r, s), b = point(r + 1, s), c = point(r + 1, s + 1), d = point(r, s + 1);
      m.add_quad(T * Eigen::Vector3d(radius * a), T * Eigen::Vector3d(radius * b), T * Eigen::Vector3d(radius * c),
                 T * Eigen::Vector3d(radius * d), T.linear() * (a + b + c + d).normalized(), material);
    }
  }
}

float material_code(worlds::Material m) { return static_cast<float>(static_cast<int>(m) + 1); }

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_material;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view;
uniform mat4 u_proj;
uniform mat4 u_proj_view;
uniform vec3 u_cam_pos;
out vec3 v_to_camera;
out vec3 v_projector;
flat out vec3 v_normal;
flat out float v_material;
out float v_zview;
void main() {
  vec4 w = u_model * vec4(a_pos, 1.0);
  // Affine in the world position, so interpolated exactly: the fragment only divides.
  v_to_camera = u_cam_pos - w.xyz;
  v_projector = (u_proj_view * w).xyz;
  v_normal = normalize(u_normal_matrix * a_normal);
  v_material = a_material;
  vec4 e = u_view * w;
  v_zview = -e.z;
  gl_Position = u_proj * e;
}
)";

const char* kProjectorFragment = R"(#version 330 core
in float v_zview;
layout(location = 0) out float o_z;
void main() { o_z = v_zview; }
)";

const char* kCameraFragment = R"(#version 330 core
in vec3 v_to_camera;
in vec3 v_projector;
flat in vec3 v_normal;
flat in float v_material;
uniform vec4 u_proj_intr;
uniform ivec2 u_proj_size;
uniform sampler2D u_proj_depth;
uniform int u_use_projector;
layout(location = 0) out vec4 o_info;
void main() {
  float c = abs(dot(v_normal, normalize(v_to_camera)));
  float lit = 1.0;
  if (u_use_projector == 1) {
    float z = -v_projector.z;
    if (z <= 0.0) {
      lit = 0.0;
    } else {
      vec2 uv = vec2(u_proj_intr.x * v_projector.x, -u_proj_intr.y * v_projector.y) / z + u_proj_intr.zw;
      ivec2 t = ivec2(floor(uv + 0.5));
      if (t.x < 0 || t.y < 0 || t.x >= u_proj_size.x || t.y >= u_proj_size.y) {
        lit = 0.0;
      } else {
        lit = (z <= texelFetch(u_proj_depth, t, 0).r + 0.01 + 0.02 * z) ? 1.0 : 0.0;
      }
    }
  }
  o_info = vec4(v_material / 255.0, c, lit, 1.0);
}
)";

GLuint compile(GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("depth renderer: shader compile failed: ") + log);
  }
  return s;
}

GLuint program(const char* vs, const char* fs) {
  const GLuint p = glCreateProgram();
  const GLuint v = compile(GL_VERTEX_SHADER, vs);
  const GLuint f = compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("depth renderer: shader link failed: ") + log);
  }
  return p;
}

using Mat4f = Eigen::Matrix<float, 4, 4, Eigen::ColMajor>;

// OpenGL view matrix from T_world_optical: world -> optical (x right, y down,
// z forward) -> GL eye (x right, y up, -z forward).
Mat4f gl_view(const Eigen::Isometry3d& T_world_optical) {
  Eigen::Matrix4d flip = Eigen::Matrix4d::Identity();
  flip(1, 1) = -1.0;
  flip(2, 2) = -1.0;
  return (flip * T_world_optical.inverse().matrix()).cast<float>();
}

// Projection from pinhole intrinsics. The image's row v lands on framebuffer
// row v (NDC y grows with v), so glReadPixels returns rows in image order.
Mat4f gl_projection(const DepthIntrinsics& in, double n, double f) {
  const double w = in.width_px;
  const double h = in.height_px;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * in.fx_px / w;
  P(0, 2) = -(2.0 * (in.cx_px + 0.5) / w - 1.0);
  P(1, 1) = -2.0 * in.fy_px / h;
  P(1, 2) = -(2.0 * (in.cy_px + 0.5) / h - 1.0);
  P(2, 2) = -(f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = -1.0;
  return P.cast<float>();
}

struct Target {
  int width{0};
  int height{0};
  GLuint fbo{0};
  GLuint color{0};
  GLuint depth{0};
};

EglPlatform platform_from_env(EglPlatform fallback) {
  const char* env = std::getenv("COPILOT_EGL_PLATFORM");
  if (!env || !*env) return fallback;
  const std::string v = env;
  if (v == "auto") return EglPlatform::kAuto;
  if (v == "device") return EglPlatform::kDevice;
  if (v == "surfaceless") return EglPlatform::kSurfaceless;
  throw std::runtime_error("COPILOT_EGL_PLATFORM='" + v + "': expected auto, device or surfaceless");
}

}  // namespace

struct DepthRenderer::Impl {
  RendererOptions options;
  EGLDisplay display{EGL_NO_DISPLAY};
  EGLContext context{EGL_NO_CONTEXT};
  std::string description;

  GLuint camera_program{0};
  GLuint projector_program{0};
  GLuint vao{0};
  GLuint vbo{0};
  GLuint ibo{0};
  GLsizei opaque_count{0};
  GLsizei glass_count{0};
  // Dynamic meshes share the buffers: [first index, count].
  GLsizei cylinder_first{0};
  GLsizei cylinder_count{0};
  GLsizei chair_first{0};
  GLsizei chair_count{0};
  bool has_chair{false};
  std::vector<worlds::Pedestrian> pedestrians;
  std::vector<Eigen::Isometry3d> pedestrian_models;
  bool live_pedestrians{false};  // placed by set_pedestrian_positions, not by the schedule
  Eigen::Isometry3d T_world_vehicle{Eigen::Isometry3d::Identity()};

  Target camera;
  Target projector;
  std::vector<float> depth_buffer;
  std::vector<std::uint8_t> info_buffer;

  void make_current() const {
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
      throw std::runtime_error("depth renderer: eglMakeCurrent failed");
    }
  }

  void init_egl(EglPlatform requested) {
    const auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    const auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    const auto query_device_string =
        reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
    if (!get_display) throw std::runtime_error("depth renderer: EGL has no eglGetPlatformDisplayEXT");
    const auto try_init = [&](EGLDisplay d) {
      EGLint major = 0, minor = 0;
      return d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor) == EGL_TRUE;
    };
    // Devices: hardware first, software last.
    std::vector<std::pair<EGLDeviceEXT, bool>> devices;  // (device, is software)
    if (query_devices) {
      EGLDeviceEXT list[16];
      EGLint n = 0;
      if (query_devices(16, list, &n)) {
        for (EGLint i = 0; i < n; ++i) {
          const char* ext = query_device_string ? query_device_string(list[i], EGL_EXTENSIONS) : nullptr;
          devices.emplace_back(list[i], ext && std::strstr(ext, "EGL_MESA_device_software") != nullptr);
        }
      }
    }
    const auto try_device = [&](bool want_software) {
      for (const auto& [dev, software] : devices) {
        if (software != want_software) continue;
        EGLDisplay d = get_display(EGL_PLATFORM_DEVICE_EXT, dev, nullptr);
        if (try_init(d)) {
          display = d;
          description = software ? "EGL device (software)" : "EGL device (hardware)";
          return true;
        }
      }
      return false;
    };
    const auto try_surfaceless = [&] {
      EGLDisplay d = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (!try_init(d)) return false;
      display = d;
      description = "EGL surfaceless";
      return true;
    };
    bool ok = false;
    switch (requested) {
      case EglPlatform::kDevice: ok = try_device(false) || try_device(true); break;
      case EglPlatform::kSurfaceless: ok = try_surfaceless(); break;
      case EglPlatform::kAuto: ok = try_device(false) || try_surfaceless() || try_device(true); break;
    }
    if (!ok) {
      throw std::runtime_error(std::string("depth renderer: no EGL display for platform ") +
                               (requested == EglPlatform::kDevice        ? "device"
                                : requested == EglPlatform::kSurfaceless ? "surfaceless"
                                                                         : "auto") +
                               " (is libegl-mesa0 installed? set COPILOT_EGL_PLATFORM to choose)");
    }
    if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error("depth renderer: eglBindAPI(EGL_OPENGL_API) failed");
    EGLConfig config = nullptr;
    EGLint n_configs = 0;
    const EGLint with_pbuffer[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    const EGLint any[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    if (!eglChooseConfig(display, with_pbuffer, &config, 1, &n_configs) || n_configs == 0) {
      if (!eglChooseConfig(display, any, &config, 1, &n_configs) || n_configs == 0) {
        throw std::runtime_error("depth renderer: no EGL config renders OpenGL");
      }
    }
    const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                  EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, ctx_attribs);
    if (context == EGL_NO_CONTEXT) throw std::runtime_error("depth renderer: cannot create an OpenGL 3.3 core context");
    make_current();
    description += std::string(": ") + reinterpret_cast<const char*>(glGetString(GL_RENDERER)) + ", OpenGL " +
                   reinterpret_cast<const char*>(glGetString(GL_VERSION));
  }

  void upload(const worlds::Scenario& scenario, const worlds::WorldGeometry& g, const ChairModel* chair) {
    Mesh mesh;
    // Opaque parts, then glass, then the unit cylinder (pedestrians), then the chair.
    for (int pass = 0; pass < 2; ++pass) {
      for (const auto& p : g.parts) {
        const bool glass = p.material == worlds::Material::kGlass;
        if (glass != (pass == 1)) continue;
        if (p.shape == worlds::Part::Shape::kBox) {
          add_box(mesh, p.T_world_part, p.size_m, material_code(p.material));
        } else {
          add_cylinder(mesh, p.T_world_part, p.size_m.x(), p.size_m.z(), material_code(p.material));
        }
      }
      (pass == 0 ? opaque_count : glass_count) = static_cast<GLsizei>(mesh.indices.size()) - (pass == 1 ? opaque_count : 0);
    }
    cylinder_first = static_cast<GLsizei>(mesh.indices.size());
    add_cylinder(mesh, Eigen::Isometry3d::Identity(), 1.0, 1.0, material_code(worlds::Material::kMatte), 16);
    cylinder_count = static_cast<GLsizei>(mesh.indices.size()) - cylinder_first;
    chair_first = static_cast<GLsizei>(mesh.indices.size());
    if (chair) {
      for (const auto& l : chair->links) {
        if (l.name.find("depth") != std::string::npos) continue;  // the sensors do not see their own housings
        for (const auto& s : l.shapes) {
          const Eigen::Isometry3d T = l.T_vehicle_link * s.T_link_shape;
          const float m = material_code(worlds::Material::kDark);
          switch (s.kind) {
            case CollisionShape::Kind::kBox: add_box(mesh, T, s.size_m, m); break;
            case CollisionShape::Kind::kCylinder: add_cylinder(mesh, T, s.size_m.x(), s.size_m.z(), m); break;
            case CollisionShape::Kind::kSphere: add_sphere(mesh, T, s.size_m.x(), m); break;
          }
        }
      }
      has_chair = true;
    }
    chair_count = static_cast<GLsizei>(mesh.indices.size()) - chair_first;
    pedestrians = scenario.pedestrians;

    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(Vertex)), mesh.vertices.data(),
                 GL_STATIC_DRAW);
    glGenBuffers(1, &ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                 mesh.indices.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, pos)));
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, normal)));
    glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, material)));
    for (GLuint i = 0; i < 3; ++i) glEnableVertexAttribArray(i);
    set_time(0.0);
  }

  void set_time(double t_s) {
    if (live_pedestrians) return;
    pedestrian_models.clear();
    for (const auto& p : pedestrians) pedestrian_models.push_back(pedestrian_model(p, worlds::pedestrian_position(p, t_s)));
  }

  static Eigen::Isometry3d pedestrian_model(const worlds::Pedestrian& p, const Eigen::Vector2d& xy) {
    Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
    M.translate(Eigen::Vector3d(xy.x(), xy.y(), 0.5 * p.height_m));
    return M;
  }

  void ensure_target(Target& t, int w, int h, bool float_color) {
    if (t.fbo && t.width == w && t.height == h) return;
    if (t.fbo) {
      glDeleteFramebuffers(1, &t.fbo);
      glDeleteTextures(1, &t.color);
      glDeleteRenderbuffers(1, &t.depth);
    }
    t.width = w;
    t.height = h;
    glGenTextures(1, &t.color);
    glBindTexture(GL_TEXTURE_2D, t.color);
    if (float_color) {
      glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, w, h, 0, GL_RED, GL_FLOAT, nullptr);
    } else {
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    }
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glGenRenderbuffers(1, &t.depth);
    glBindRenderbuffer(GL_RENDERBUFFER, t.depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
    glGenFramebuffers(1, &t.fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.color, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("depth renderer: framebuffer incomplete");
    }
  }

  void draw_scene(GLuint prog, bool glass) {
    const GLint model = glGetUniformLocation(prog, "u_model");
    const GLint normal = glGetUniformLocation(prog, "u_normal_matrix");
    const auto set_model = [&](const Eigen::Matrix4d& M) {
      const Mat4f Mf = M.cast<float>();
      const Eigen::Matrix3f N = M.block<3, 3>(0, 0).inverse().transpose().cast<float>();
      glUniformMatrix4fv(model, 1, GL_FALSE, Mf.data());
      glUniformMatrix3fv(normal, 1, GL_FALSE, N.data());
    };
    set_model(Eigen::Matrix4d::Identity());
    glDrawElements(GL_TRIANGLES, opaque_count, GL_UNSIGNED_INT, nullptr);
    if (glass && glass_count > 0) {
      glDrawElements(GL_TRIANGLES, glass_count, GL_UNSIGNED_INT,
                     reinterpret_cast<void*>(static_cast<std::uintptr_t>(opaque_count) * sizeof(std::uint32_t)));
    }
    for (std::size_t i = 0; i < pedestrian_models.size(); ++i) {
      Eigen::Matrix4d M = pedestrian_models[i].matrix();
      M.block<3, 3>(0, 0) *= Eigen::DiagonalMatrix<double, 3>(pedestrians[i].radius_m, pedestrians[i].radius_m,
                                                               pedestrians[i].height_m);
      set_model(M);
      glDrawElements(GL_TRIANGLES, cylinder_count, GL_UNSIGNED_INT,
                     reinterpret_cast<void*>(static_cast<std::uintptr_t>(cylinder_first) * sizeof(std::uint32_t)));
    }
    if (has_chair && chair_count > 0) {
      set_model(T_world_vehicle.matrix());
      glDrawElements(GL_TRIANGLES, chair_count, GL_UNSIGNED_INT,
                     reinterpret_cast<void*>(static_cast<std::uintptr_t>(chair_first) * sizeof(std::uint32_t)));
    }
  }
};

DepthRenderer::DepthRenderer(const worlds::Scenario& scenario, const worlds::WorldGeometry& geometry,
                             const ChairModel* chair, const RendererOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->init_egl(platform_from_env(options.platform));
  impl_->camera_program = program(kVertexShader, kCameraFragment);
  impl_->projector_program = program(kVertexShader, kProjectorFragment);
  impl_->upload(scenario, geometry, chair);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
    throw std::runtime_error("depth renderer: OpenGL error " + std::to_string(e) + " while uploading the world");
  }
}

DepthRenderer::~DepthRenderer() {
  Impl& m = *impl_;
  if (m.context != EGL_NO_CONTEXT) {
    eglMakeCurrent(m.display, EGL_NO_SURFACE, EGL_NO_SURFACE, m.context);
    for (Target* t : {&m.camera, &m.projector}) {
      if (!t->fbo) continue;
      glDeleteFramebuffers(1, &t->fbo);
      glDeleteTextures(1, &t->color);
      glDeleteRenderbuffers(1, &t->depth);
    }
    glDeleteBuffers(1, &m.vbo);
    glDeleteBuffers(1, &m.ibo);
    glDeleteVertexArrays(1, &m.vao);
    glDeleteProgram(m.camera_program);
    glDeleteProgram(m.projector_program);
    eglMakeCurrent(m.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(m.display, m.context);
    // The display stays initialised: EGL displays are per process, other renderers may use it.
  }
}

const std::string& DepthRenderer::description() const { return impl_->description; }

void DepthRenderer::set_time(double t_s) { impl_->set_time(t_s); }

void DepthRenderer::set_pedestrian_positions(const std::vector<Eigen::Vector2d>& xy_m) {
  if (xy_m.size() != impl_->pedestrians.size()) {
    throw std::invalid_argument("depth renderer: " + std::to_string(xy_m.size()) + " pedestrian positions for " +
                                std::to_string(impl_->pedestrians.size()) + " pedestrians");
  }
  impl_->live_pedestrians = true;
  impl_->pedestrian_models.clear();
  for (std::size_t i = 0; i < xy_m.size(); ++i) {
    impl_->pedestrian_models.push_back(Impl::pedestrian_model(impl_->pedestrians[i], xy_m[i]));
  }
}

void DepthRenderer::set_chair_pose(const Transform3<frame::World, frame::Vehicle>& T) { impl_->T_world_vehicle = T.iso; }

void DepthRenderer::render(const Transform3<frame::World, frame::Sensor>& T_world_camera, const DepthIntrinsics& in,
                           const Eigen::Vector3d& projector_offset_m, bool projector, RenderedView& out) {
  Impl& m = *impl_;
  m.make_current();
  const double n = m.options.near_m;
  const double f = m.options.far_m;
  const int w = in.width_px;
  const int h = in.height_px;
  const Mat4f proj = gl_projection(in, n, f);
  glBindVertexArray(m.vao);

  // The projector's view: its depth (R32F) for the shadow test. Its field of
  // view is a little wider than the camera's, as on the real sensor.
  DepthIntrinsics pin = in;
  pin.fx_px *= 0.9;
  pin.fy_px *= 0.9;
  Eigen::Isometry3d T_world_projector = T_world_camera.iso;
  T_world_projector.translate(projector_offset_m);
  const Mat4f view_proj = gl_view(T_world_projector);
  if (projector) {
    m.ensure_target(m.projector, w, h, true);
    glBindFramebuffer(GL_FRAMEBUFFER, m.projector.fbo);
    glViewport(0, 0, w, h);
    const float far_value[] = {1e9f, 0, 0, 0};
    glClearBufferfv(GL_COLOR, 0, far_value);
    glClear(GL_DEPTH_BUFFER_BIT);
    glUseProgram(m.projector_program);
    const Mat4f pproj = gl_projection(pin, n, f);
    glUniformMatrix4fv(glGetUniformLocation(m.projector_program, "u_view"), 1, GL_FALSE, view_proj.data());
    glUniformMatrix4fv(glGetUniformLocation(m.projector_program, "u_proj"), 1, GL_FALSE, pproj.data());
    glUniformMatrix4fv(glGetUniformLocation(m.projector_program, "u_proj_view"), 1, GL_FALSE, view_proj.data());
    m.draw_scene(m.projector_program, m.options.glass_visible);
  }

  // The camera's view.
  m.ensure_target(m.camera, w, h, false);
  glBindFramebuffer(GL_FRAMEBUFFER, m.camera.fbo);
  glViewport(0, 0, w, h);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const GLuint p = m.camera_program;
  glUseProgram(p);
  const Mat4f view = gl_view(T_world_camera.iso);
  glUniformMatrix4fv(glGetUniformLocation(p, "u_view"), 1, GL_FALSE, view.data());
  glUniformMatrix4fv(glGetUniformLocation(p, "u_proj"), 1, GL_FALSE, proj.data());
  const Eigen::Vector3f cam = T_world_camera.iso.translation().cast<float>();
  glUniform3f(glGetUniformLocation(p, "u_cam_pos"), cam.x(), cam.y(), cam.z());
  glUniformMatrix4fv(glGetUniformLocation(p, "u_proj_view"), 1, GL_FALSE, view_proj.data());
  glUniform4f(glGetUniformLocation(p, "u_proj_intr"), static_cast<float>(pin.fx_px), static_cast<float>(pin.fy_px),
              static_cast<float>(pin.cx_px), static_cast<float>(pin.cy_px));
  glUniform2i(glGetUniformLocation(p, "u_proj_size"), w, h);
  glUniform1i(glGetUniformLocation(p, "u_use_projector"), projector ? 1 : 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, projector ? m.projector.color : 0);
  glUniform1i(glGetUniformLocation(p, "u_proj_depth"), 0);
  m.draw_scene(p, m.options.glass_visible);

  const auto pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  m.depth_buffer.resize(pixels);
  m.info_buffer.resize(4 * pixels);
  glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, m.depth_buffer.data());
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, m.info_buffer.data());
  if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
    throw std::runtime_error("depth renderer: OpenGL error " + std::to_string(e) + " while rendering");
  }

  out.width = w;
  out.height = h;
  out.z_m.resize(pixels);
  out.inv_z.resize(pixels);
  out.material.resize(pixels);
  out.cos_incidence.resize(pixels);
  out.lit.resize(pixels);
  const float fn2 = static_cast<float>(2.0 * f * n);
  const float fpn = static_cast<float>(f + n);
  const float fmn = static_cast<float>(f - n);
  const float inv_fn2 = 1.0f / fn2;
  for (std::size_t i = 0; i < pixels; ++i) {
    const float d = m.depth_buffer[i];
    const bool hit = d < 1.0f;
    const float denom = fpn - (2.0f * d - 1.0f) * fmn;
    out.z_m[i] = hit ? fn2 / denom : 0.0f;
    out.inv_z[i] = hit ? denom * inv_fn2 : 0.0f;
    out.material[i] = hit ? m.info_buffer[4 * i] : 0;
    out.cos_incidence[i] = m.info_buffer[4 * i + 1];
    out.lit[i] = m.info_buffer[4 * i + 2] > 127 ? 1 : 0;
  }
}

}  // namespace copilot::sim

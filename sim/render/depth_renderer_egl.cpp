// The EGL / OpenGL 3.3 core backend of DepthRenderer: a GPU's EGL device where one
// exists, else Mesa (llvmpipe) surfaceless or the software device.
#include "sim/render/render_backend.h"

#define GL_GLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace copilot::sim {
namespace {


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

class EglBackend final : public RenderBackend {
 public:
  EglBackend(const SceneMesh& mesh, EglPlatform platform);
  ~EglBackend() override;
  const std::string& description() const override { return description_; }
  void render(const std::vector<DrawItem>& items, const RenderRequest& request, RenderedView& out) override;

 private:
  EGLDisplay display{EGL_NO_DISPLAY};
  EGLContext context{EGL_NO_CONTEXT};
  std::string description_;

  GLuint camera_program{0};
  GLuint projector_program{0};
  GLuint vao{0};
  GLuint vbo{0};
  GLuint ibo{0};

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
          description_ = software ? "EGL device (software)" : "EGL device (hardware)";
          return true;
        }
      }
      return false;
    };
    const auto try_surfaceless = [&] {
      EGLDisplay d = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (!try_init(d)) return false;
      display = d;
      description_ = "EGL surfaceless";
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
    description_ += std::string(": ") + reinterpret_cast<const char*>(glGetString(GL_RENDERER)) + ", OpenGL " +
                   reinterpret_cast<const char*>(glGetString(GL_VERSION));
  }

  void upload(const SceneMesh& mesh) {
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(SceneVertex)), mesh.vertices.data(),
                 GL_STATIC_DRAW);
    glGenBuffers(1, &ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                 mesh.indices.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(SceneVertex), reinterpret_cast<void*>(offsetof(SceneVertex, pos)));
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(SceneVertex), reinterpret_cast<void*>(offsetof(SceneVertex, normal)));
    glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, sizeof(SceneVertex), reinterpret_cast<void*>(offsetof(SceneVertex, material)));
    for (GLuint i = 0; i < 3; ++i) glEnableVertexAttribArray(i);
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

  void draw(GLuint prog, const std::vector<DrawItem>& items) {
    const GLint model = glGetUniformLocation(prog, "u_model");
    const GLint normal = glGetUniformLocation(prog, "u_normal_matrix");
    for (const DrawItem& item : items) {
      if (item.count == 0) continue;
      const Mat4f Mf = item.model.cast<float>();
      const Eigen::Matrix3f N = item.model.block<3, 3>(0, 0).inverse().transpose().cast<float>();
      glUniformMatrix4fv(model, 1, GL_FALSE, Mf.data());
      glUniformMatrix3fv(normal, 1, GL_FALSE, N.data());
      glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(item.count), GL_UNSIGNED_INT,
                     reinterpret_cast<void*>(static_cast<std::uintptr_t>(item.first) * sizeof(std::uint32_t)));
    }
  }
};

EglBackend::EglBackend(const SceneMesh& mesh, EglPlatform platform) {
  init_egl(platform_from_env(platform));
  camera_program = program(kVertexShader, kCameraFragment);
  projector_program = program(kVertexShader, kProjectorFragment);
  upload(mesh);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
    throw std::runtime_error("depth renderer: OpenGL error " + std::to_string(e) + " while uploading the world");
  }
}

EglBackend::~EglBackend() {
  if (context == EGL_NO_CONTEXT) return;
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context);
  for (Target* t : {&camera, &projector}) {
    if (!t->fbo) continue;
    glDeleteFramebuffers(1, &t->fbo);
    glDeleteTextures(1, &t->color);
    glDeleteRenderbuffers(1, &t->depth);
  }
  glDeleteBuffers(1, &vbo);
  glDeleteBuffers(1, &ibo);
  glDeleteVertexArrays(1, &vao);
  glDeleteProgram(camera_program);
  glDeleteProgram(projector_program);
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display, context);
  // The display stays initialised: EGL displays are per process, other renderers may use it.
}

void EglBackend::render(const std::vector<DrawItem>& items, const RenderRequest& req, RenderedView& out) {
  make_current();
  const DepthIntrinsics& in = req.intrinsics;
  const double n = req.near_m;
  const double f = req.far_m;
  const int w = in.width_px;
  const int h = in.height_px;
  const Mat4f proj = gl_projection(in, n, f);
  glBindVertexArray(vao);

  const DepthIntrinsics pin = projector_intrinsics(in);
  Eigen::Isometry3d T_world_projector = req.T_world_camera;
  T_world_projector.translate(req.projector_offset_m);
  const Mat4f view_proj = gl_view(T_world_projector);
  if (req.projector) {
    ensure_target(projector, w, h, true);
    glBindFramebuffer(GL_FRAMEBUFFER, projector.fbo);
    glViewport(0, 0, w, h);
    const float far_value[] = {1e9f, 0, 0, 0};
    glClearBufferfv(GL_COLOR, 0, far_value);
    glClear(GL_DEPTH_BUFFER_BIT);
    glUseProgram(projector_program);
    const Mat4f pproj = gl_projection(pin, n, f);
    glUniformMatrix4fv(glGetUniformLocation(projector_program, "u_view"), 1, GL_FALSE, view_proj.data());
    glUniformMatrix4fv(glGetUniformLocation(projector_program, "u_proj"), 1, GL_FALSE, pproj.data());
    glUniformMatrix4fv(glGetUniformLocation(projector_program, "u_proj_view"), 1, GL_FALSE, view_proj.data());
    draw(projector_program, items);
  }

  // The camera's view.
  ensure_target(camera, w, h, false);
  glBindFramebuffer(GL_FRAMEBUFFER, camera.fbo);
  glViewport(0, 0, w, h);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const GLuint p = camera_program;
  glUseProgram(p);
  const Mat4f view = gl_view(req.T_world_camera);
  glUniformMatrix4fv(glGetUniformLocation(p, "u_view"), 1, GL_FALSE, view.data());
  glUniformMatrix4fv(glGetUniformLocation(p, "u_proj"), 1, GL_FALSE, proj.data());
  const Eigen::Vector3f cam = req.T_world_camera.translation().cast<float>();
  glUniform3f(glGetUniformLocation(p, "u_cam_pos"), cam.x(), cam.y(), cam.z());
  glUniformMatrix4fv(glGetUniformLocation(p, "u_proj_view"), 1, GL_FALSE, view_proj.data());
  glUniform4f(glGetUniformLocation(p, "u_proj_intr"), static_cast<float>(pin.fx_px), static_cast<float>(pin.fy_px),
              static_cast<float>(pin.cx_px), static_cast<float>(pin.cy_px));
  glUniform2i(glGetUniformLocation(p, "u_proj_size"), w, h);
  glUniform1i(glGetUniformLocation(p, "u_use_projector"), req.projector ? 1 : 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, req.projector ? projector.color : 0);
  glUniform1i(glGetUniformLocation(p, "u_proj_depth"), 0);
  draw(p, items);

  const auto pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  depth_buffer.resize(pixels);
  info_buffer.resize(4 * pixels);
  glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, depth_buffer.data());
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, info_buffer.data());
  if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
    throw std::runtime_error("depth renderer: OpenGL error " + std::to_string(e) + " while rendering");
  }

  out.resize(w, h);
  const float fn2 = static_cast<float>(2.0 * f * n);
  const float fpn = static_cast<float>(f + n);
  const float fmn = static_cast<float>(f - n);
  const float inv_fn2 = 1.0f / fn2;
  for (std::size_t i = 0; i < pixels; ++i) {
    const float d = depth_buffer[i];
    const bool hit = d < 1.0f;
    const float denom = fpn - (2.0f * d - 1.0f) * fmn;
    out.z_m[i] = hit ? fn2 / denom : 0.0f;
    out.inv_z[i] = hit ? denom * inv_fn2 : 0.0f;
    out.material[i] = hit ? info_buffer[4 * i] : 0;
    out.cos_incidence[i] = info_buffer[4 * i + 1];
    out.lit[i] = info_buffer[4 * i + 2] > 127 ? 1 : 0;
  }
}

}  // namespace

std::unique_ptr<RenderBackend> make_egl_backend(const SceneMesh& mesh, EglPlatform platform) {
  return std::make_unique<EglBackend>(mesh, platform);
}

bool egl_hardware_device_available() {
  const auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  const auto query_device_string =
      reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
  if (!query_devices) return false;
  EGLDeviceEXT list[16];
  EGLint n = 0;
  if (!query_devices(16, list, &n)) return false;
  for (EGLint i = 0; i < n; ++i) {
    const char* ext = query_device_string ? query_device_string(list[i], EGL_EXTENSIONS) : nullptr;
    if (!(ext && std::strstr(ext, "EGL_MESA_device_software"))) return true;
  }
  return false;
}

}  // namespace copilot::sim

// The GL renderer.
//
// Sections: helpers (shaders, maths, tint) | construction (geometry, textures, program) |
// atlas (framebuffer and readback buffers, recreated only when camera sizes change) |
// Render (one pass per camera tile, one glReadPixels per target and atlas page, split into
// frames).
#include "engine/renderer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

#include "base/error.h"
#include "engine/embedded_shaders.h"

namespace gos {
namespace {

// ---------------------------------------------------------------------------------------------
// Helpers

// One atlas page: tiles are packed into shelves up to this width, shelves up to this height.
// Cameras that do not fit one page go to the next, rendered and read back in turn, so that the
// framebuffer stays within GL_MAX_RENDERBUFFER_SIZE (16384 on llvmpipe: six 3000 px cameras
// stacked in one atlas need 18000) and its readback within 4096^2 pixels.
constexpr int kMaxAtlasWidth = 4096;
constexpr int kMaxAtlasHeight = 4096;

// Interleaved static vertex: 36 bytes.
struct Vertex {
  float position_part[3];
  float normal_part[3];
  uint8_t rgba[4];
  float uv[2];
};

std::string FirstLine(const std::string& text) {
  const size_t eol = text.find('\n');
  return eol == std::string::npos ? text : text.substr(0, eol);
}

// Compiles shaders/<name> with `defines` ("#define X\n" lines) inserted after its #version.
GLuint CompileShader(GLenum kind, const char* name, const std::string& defines) {
  const char* embedded = FindEmbeddedShader(name);
  if (embedded == nullptr) {
    throw RenderSystemError(std::string(name) + ": shader is not embedded in the binary");
  }
  std::string source = embedded;
  const size_t version_end = source.find('\n');
  source.insert(version_end == std::string::npos ? source.size() : version_end + 1, defines);
  const GLuint shader = glCreateShader(kind);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(std::max(length, 1), '\0');
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    glDeleteShader(shader);
    throw RenderSystemError(std::string(name) + ": compile error: " + FirstLine(log.c_str()));
  }
  return shader;
}

GLuint LinkProgram(const char* vertex_name, const char* fragment_name, const std::string& defines) {
  const GLuint vertex = CompileShader(GL_VERTEX_SHADER, vertex_name, defines);
  GLuint fragment = 0;
  try {
    fragment = CompileShader(GL_FRAGMENT_SHADER, fragment_name, defines);
  } catch (...) {
    glDeleteShader(vertex);
    throw;
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vertex);
  glAttachShader(program, fragment);
  glLinkProgram(program);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::string log(std::max(length, 1), '\0');
    glGetProgramInfoLog(program, length, nullptr, log.data());
    glDeleteProgram(program);
    throw RenderSystemError(std::string(vertex_name) + " + " + fragment_name +
                            ": link error: " + FirstLine(log.c_str()));
  }
  return program;
}

void ThrowOnGlError(const char* where) {
  const GLenum error = glGetError();
  if (error == GL_NO_ERROR) return;
  char code[16];
  std::snprintf(code, sizeof(code), "0x%04x", error);
  throw RenderSystemError(std::string("GL error ") + code + " in " + where);
}

// GL clip coordinates from OpenCV camera coordinates (x right, y down, z forward) for a tile
// of width x height pixels. Image row v maps to window row v from the tile's bottom, so the
// readback comes out with row 0 = the image's top row and needs no flip. Pixel (u, v) covers
// [u, u+1) x [v, v+1): u = 0 is NDC -1, u = width is NDC +1.
Eigen::Matrix4d ClipFromCamera(const Camera& camera) {
  const double w = camera.width, h = camera.height;
  const double n = camera.near_m, f = camera.far_m;
  Eigen::Matrix4d clip = Eigen::Matrix4d::Zero();
  clip(0, 0) = 2 * camera.fx / w;
  clip(0, 2) = 2 * camera.cx / w - 1;
  clip(1, 1) = 2 * camera.fy / h;
  clip(1, 2) = 2 * camera.cy / h - 1;
  clip(2, 2) = (f + n) / (f - n);
  clip(2, 3) = -2 * f * n / (f - n);
  clip(3, 2) = 1;
  return clip;
}

// A small deterministic tint from the part id: brightness within +-11% and a hue wobble within
// +-5% per channel, so that neighbouring parts of one material still read apart. Golden-ratio
// (R1/R2) sequences rather than a hash: consecutive ids, usually neighbours, always differ by at
// least ~38% of the brightness range.
Eigen::Vector3f TintFromPartId(uint32_t id) {
  const auto fraction = [id](double step) {
    const double x = id * step;
    return static_cast<float>(x - std::floor(x));
  };
  const float brightness = 0.89f + 0.22f * fraction(0.6180339887498949);
  const float hue[3] = {fraction(0.7548776662466927), fraction(0.5698402909980532),
                        fraction(0.4142135623730950)};
  Eigen::Vector3f tint;
  for (int c = 0; c < 3; ++c) tint[c] = brightness * (0.95f + 0.10f * hue[c]);
  return tint;
}

uint8_t ToByte(float value) {
  return static_cast<uint8_t>(std::lround(std::clamp(value, 0.0f, 1.0f) * 255.0f));
}

// How a mesh may be drawn with back faces culled: only when it is closed and consistently
// wound (every edge, after welding equal positions, used once in each direction). `inward`
// says its triangles wind clockwise from outside (negative volume) and must be flipped.
struct Closure {
  bool closed = false;
  bool inward = false;
};

Closure AnalyseClosure(const TriangleMesh& mesh) {
  std::map<std::array<float, 3>, uint32_t> weld;
  std::vector<uint32_t> welded(mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const Eigen::Vector3f& p = mesh.positions[v];
    welded[v] =
        weld.emplace(std::array<float, 3>{p.x(), p.y(), p.z()}, static_cast<uint32_t>(weld.size()))
            .first->second;
  }
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  double volume = 0;
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = welded[mesh.indices[t + k]], b = welded[mesh.indices[t + (k + 1) % 3]];
      if (++edges[{a, b}] > 1) return {};
    }
    const Eigen::Vector3d a = mesh.positions[mesh.indices[t]].cast<double>();
    const Eigen::Vector3d b = mesh.positions[mesh.indices[t + 1]].cast<double>();
    const Eigen::Vector3d c = mesh.positions[mesh.indices[t + 2]].cast<double>();
    volume += a.dot(b.cross(c));
  }
  for (const auto& [edge, count] : edges) {
    if (edges.find({edge.second, edge.first}) == edges.end()) return {};
  }
  return {!edges.empty(), volume < 0};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// State

struct Renderer::Impl {
  // Declared first, destroyed last: GL objects below are deleted while it is alive.
  std::shared_ptr<EglContext> context;
  std::shared_ptr<const RenderModel> model;
  std::string gl_renderer, gl_version;
  size_t num_triangles = 0;

  // Two variants of the scene shaders: untextured (colour only) and textured (+ uv).
  struct Program {
    GLuint id = 0;
    GLint clip_from_part = -1, world_from_part = -1, camera_position_world = -1;
    GLint tint = -1, part_id = -1;
  };
  Program untextured, textured;

  // All parts share one VAO/VBO/IBO; each part owns a contiguous index range, split only where
  // a texture changes: one draw per part and camera unless the part is textured.
  GLuint vao = 0, vbo = 0, ibo = 0;
  struct DrawRange {
    size_t first_index;
    GLsizei count;
    GLuint texture;  // 0: untextured
    bool cull;       // closed, outward-wound geometry: back faces can be skipped
  };
  struct PartDraw {
    size_t part_index;
    uint32_t id;
    Eigen::Vector3f tint;
    Eigen::Vector3d bound_centre_part;  // a sphere around all its vertices, part frame
    double bound_radius_m;
    std::vector<DrawRange> ranges;
  };
  std::vector<PartDraw> part_draws;
  std::vector<GLuint> textures;

  // The atlas: every camera its tile on one of the pages; one framebuffer holds the largest
  // page, pages are drawn one after the other.
  struct Tile {
    int page, x, y, width, height;
  };
  struct Page {
    int width, height;
  };
  int max_framebuffer_side = 0;  // the GL's renderbuffer and viewport limit
  GLuint framebuffer = 0;
  GLuint color_buffer = 0, depth_m_buffer = 0, part_id_buffer = 0, z_buffer = 0;
  int atlas_width = 0, atlas_height = 0;  // the framebuffer: the largest page
  std::vector<Tile> tiles;
  std::vector<Page> pages;
  std::vector<uint8_t> color_readback;  // [atlas_height * atlas_width * 4]
  std::vector<float> depth_readback;    // [atlas_height * atlas_width]
  std::vector<uint32_t> id_readback;    // [atlas_height * atlas_width]

  ~Impl();
  void UploadModel();
  void EnsureAtlas(const std::vector<Camera>& cameras);
  void DeleteAtlas();
  // Clears the framebuffer and draws the tiles of `page`; reads them back into their frames.
  void DrawPage(int page, const RenderPose& pose, const std::vector<Camera>& cameras);
  void ReadPage(int page, std::vector<RgbdFrame>* frames);
};

Renderer::Impl::~Impl() {
  if (!context) return;
  try {
    context->MakeCurrent();
  } catch (const RenderSystemError&) {
    return;  // nothing to free in a context we cannot reach
  }
  DeleteAtlas();
  if (!textures.empty()) glDeleteTextures(static_cast<GLsizei>(textures.size()), textures.data());
  if (ibo) glDeleteBuffers(1, &ibo);
  if (vbo) glDeleteBuffers(1, &vbo);
  if (vao) glDeleteVertexArrays(1, &vao);
  if (untextured.id) glDeleteProgram(untextured.id);
  if (textured.id) glDeleteProgram(textured.id);
}

// ---------------------------------------------------------------------------------------------
// Construction

void Renderer::Impl::UploadModel() {
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;
  std::map<const Texture*, GLuint> texture_ids;
  std::map<const TriangleMesh*, Closure> closures;  // meshes are often shared between parts

  for (size_t p = 0; p < model->parts.size(); ++p) {
    const RenderPart& part = model->parts[p];
    PartDraw draw{p, part.id, TintFromPartId(part.id), Eigen::Vector3d::Zero(), 0.0, {}};
    // Geometries grouped into ranges by (texture, cullable): untextured closed ones first,
    // so a typical part is one draw call.
    using Key = std::pair<const Texture*, bool>;
    std::vector<Key> order;
    std::vector<Key> keys;
    for (const RenderGeometry& geometry : part.geometries) {
      if (!geometry.mesh) {
        keys.push_back({nullptr, false});
        continue;
      }
      auto [it, inserted] = closures.emplace(geometry.mesh.get(), Closure());
      if (inserted) it->second = AnalyseClosure(*geometry.mesh);
      // A texture needs uvs; without them the geometry is drawn in its colour alone.
      const bool textured =
          geometry.texture && geometry.mesh->uvs.size() == geometry.mesh->positions.size();
      const Key key{textured ? geometry.texture.get() : nullptr, it->second.closed};
      keys.push_back(key);
      if (std::find(order.begin(), order.end(), key) == order.end()) order.push_back(key);
    }
    std::stable_sort(order.begin(), order.end(), [](const Key& a, const Key& b) {
      return std::make_pair(a.first != nullptr, !a.second) <
             std::make_pair(b.first != nullptr, !b.second);
    });
    Eigen::AlignedBox3d bounds;
    for (const Key& key : order) {
      const Texture* texture = key.first;
      const size_t first_index = indices.size();
      for (size_t g = 0; g < part.geometries.size(); ++g) {
        const RenderGeometry& geometry = part.geometries[g];
        if (!geometry.mesh || keys[g] != key) continue;
        const TriangleMesh& mesh = *geometry.mesh;
        // Mirroring scales and inward-wound meshes are flipped so front faces wind CCW.
        const bool flip = closures[geometry.mesh.get()].inward != (geometry.scale.prod() < 0);
        GOS_CHECK(mesh.normals.size() == mesh.positions.size());
        const bool has_uv = mesh.uvs.size() == mesh.positions.size();
        const Eigen::Matrix3f R_PartMesh = geometry.X_PartMesh.linear().cast<float>();
        const Eigen::Vector3f p_PartMesh = geometry.X_PartMesh.translation().cast<float>();
        const Eigen::Vector3f scale = geometry.scale.cast<float>();
        const Eigen::Vector3f normal_scale = geometry.scale.cwiseInverse().cast<float>();
        const uint32_t base = static_cast<uint32_t>(vertices.size());
        for (size_t v = 0; v < mesh.positions.size(); ++v) {
          Vertex vertex{};
          const Eigen::Vector3f position =
              R_PartMesh * mesh.positions[v].cwiseProduct(scale) + p_PartMesh;
          Eigen::Vector3f normal = R_PartMesh * mesh.normals[v].cwiseProduct(normal_scale);
          normal = normal.squaredNorm() > 0 ? normal.normalized() : Eigen::Vector3f(0, 0, 1);
          for (int k = 0; k < 3; ++k) {
            vertex.position_part[k] = position[k];
            vertex.normal_part[k] = normal[k];
          }
          for (int k = 0; k < 4; ++k) vertex.rgba[k] = ToByte(geometry.rgba[k]);
          if (has_uv) {
            vertex.uv[0] = mesh.uvs[v].x();
            vertex.uv[1] = mesh.uvs[v].y();
          }
          vertices.push_back(vertex);
          bounds.extend(position.cast<double>());
        }
        for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
          for (int k = 0; k < 3; ++k) {
            const uint32_t index = mesh.indices[t + (flip && k > 0 ? 3 - k : k)];
            GOS_CHECK(index < mesh.positions.size());
            indices.push_back(base + index);
          }
        }
      }
      const GLsizei count = static_cast<GLsizei>(indices.size() - first_index);
      if (count == 0) continue;
      GLuint texture_id = 0;
      if (texture != nullptr) {
        auto [it, inserted] = texture_ids.emplace(texture, 0);
        if (inserted) {
          GOS_CHECK(texture->rgba.size() == size_t(texture->width) * texture->height * 4);
          glGenTextures(1, &it->second);
          glBindTexture(GL_TEXTURE_2D, it->second);
          glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
          glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, texture->width, texture->height, 0, GL_RGBA,
                       GL_UNSIGNED_BYTE, texture->rgba.data());
          glGenerateMipmap(GL_TEXTURE_2D);
          glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
          glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
          glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
          glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
          textures.push_back(it->second);
        }
        texture_id = it->second;
      }
      draw.ranges.push_back({first_index, count, texture_id, key.second});
    }
    if (draw.ranges.empty()) continue;
    draw.bound_centre_part = bounds.center();
    draw.bound_radius_m = 0.5 * bounds.diagonal().norm();
    part_draws.push_back(std::move(draw));
  }
  num_triangles = indices.size() / 3;

  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
               vertices.empty() ? nullptr : vertices.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * 4),
               indices.empty() ? nullptr : indices.data(), GL_STATIC_DRAW);
  const auto attribute = [](GLuint location, GLint size, GLenum type, GLboolean normalized,
                            size_t offset) {
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, size, type, normalized, sizeof(Vertex),
                          reinterpret_cast<const void*>(offset));
  };
  attribute(0, 3, GL_FLOAT, GL_FALSE, offsetof(Vertex, position_part));
  attribute(1, 3, GL_FLOAT, GL_FALSE, offsetof(Vertex, normal_part));
  attribute(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, offsetof(Vertex, rgba));
  attribute(3, 2, GL_FLOAT, GL_FALSE, offsetof(Vertex, uv));
  glBindVertexArray(0);
}

std::unique_ptr<Renderer> Renderer::Create(std::shared_ptr<const RenderModel> model,
                                           std::shared_ptr<EglContext> context) {
  GOS_CHECK(model != nullptr);
  auto impl = std::make_unique<Impl>();
  impl->context = context ? std::move(context) : EglContext::Create();
  impl->context->MakeCurrent();
  impl->model = std::move(model);

  const auto gl_string = [](GLenum name) {
    const GLubyte* value = glGetString(name);
    return value ? std::string(reinterpret_cast<const char*>(value)) : std::string();
  };
  impl->gl_renderer = gl_string(GL_RENDERER);
  impl->gl_version = gl_string(GL_VERSION);
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 33) {
    throw RenderSystemError("GL: OpenGL 3.3 core is required, got '" + impl->gl_version + "'");
  }
  GLint max_renderbuffer = 0, max_viewport[2] = {0, 0};
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_renderbuffer);
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, max_viewport);
  impl->max_framebuffer_side = std::min({max_renderbuffer, max_viewport[0], max_viewport[1]});

  for (const bool textured : {false, true}) {
    Impl::Program& program = textured ? impl->textured : impl->untextured;
    program.id =
        LinkProgram("scene.vert.glsl", "scene.frag.glsl", textured ? "#define GOS_TEXTURED\n" : "");
    program.clip_from_part = glGetUniformLocation(program.id, "u_clip_from_part");
    program.world_from_part = glGetUniformLocation(program.id, "u_world_from_part");
    program.camera_position_world = glGetUniformLocation(program.id, "u_camera_position_world");
    program.tint = glGetUniformLocation(program.id, "u_tint");
    program.part_id = glGetUniformLocation(program.id, "u_part_id");
    glUseProgram(program.id);
    if (textured) glUniform1i(glGetUniformLocation(program.id, "u_texture"), 0);
  }

  impl->UploadModel();
  ThrowOnGlError("Renderer::Create");
  return std::unique_ptr<Renderer>(new Renderer(std::move(impl)));
}

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::~Renderer() = default;

const RenderModel& Renderer::model() const { return *impl_->model; }
const std::string& Renderer::gl_renderer() const { return impl_->gl_renderer; }
const std::string& Renderer::gl_version() const { return impl_->gl_version; }
size_t Renderer::num_triangles() const { return impl_->num_triangles; }

// ---------------------------------------------------------------------------------------------
// Atlas

void Renderer::Impl::DeleteAtlas() {
  if (framebuffer) glDeleteFramebuffers(1, &framebuffer);
  GLuint buffers[] = {color_buffer, depth_m_buffer, part_id_buffer, z_buffer};
  if (color_buffer) glDeleteRenderbuffers(4, buffers);
  framebuffer = color_buffer = depth_m_buffer = part_id_buffer = z_buffer = 0;
  atlas_width = atlas_height = 0;
  tiles.clear();
  pages.clear();
}

void Renderer::Impl::EnsureAtlas(const std::vector<Camera>& cameras) {
  bool same = framebuffer != 0 && tiles.size() == cameras.size();
  for (size_t i = 0; same && i < cameras.size(); ++i) {
    same = tiles[i].width == cameras[i].width && tiles[i].height == cameras[i].height;
  }
  if (same) return;
  DeleteAtlas();

  // Shelf packing: tiles left to right, a new shelf when the row is full, a new page when the
  // page is.
  const int page_width = std::min(kMaxAtlasWidth, max_framebuffer_side);
  const int page_height = std::min(kMaxAtlasHeight, max_framebuffer_side);
  int x = 0, y = 0, shelf_height = 0;
  pages.push_back({0, 0});
  for (const Camera& camera : cameras) {
    if (camera.width <= 0 || camera.height <= 0 || camera.width > page_width ||
        camera.height > page_height) {
      const std::string size = std::to_string(camera.width) + "x" + std::to_string(camera.height);
      DeleteAtlas();
      throw RenderSystemError("Renderer: camera '" + camera.name + "' is " + size +
                              " px; cameras of 1x1 to " + std::to_string(page_width) + "x" +
                              std::to_string(page_height) + " px are supported (GL limit " +
                              std::to_string(max_framebuffer_side) + " px)");
    }
    if (x + camera.width > page_width) {
      x = 0;
      y += shelf_height;
      shelf_height = 0;
    }
    if (y + camera.height > page_height) {
      pages.push_back({0, 0});
      x = y = shelf_height = 0;
    }
    Page& page = pages.back();
    tiles.push_back({static_cast<int>(pages.size()) - 1, x, y, camera.width, camera.height});
    x += camera.width;
    shelf_height = std::max(shelf_height, camera.height);
    page.width = std::max(page.width, x);
    page.height = std::max(page.height, y + shelf_height);
    atlas_width = std::max(atlas_width, page.width);
    atlas_height = std::max(atlas_height, page.height);
  }

  glGenFramebuffers(1, &framebuffer);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  const auto make = [&](GLuint* buffer, GLenum format, GLenum attachment) {
    glGenRenderbuffers(1, buffer);
    glBindRenderbuffer(GL_RENDERBUFFER, *buffer);
    glRenderbufferStorage(GL_RENDERBUFFER, format, atlas_width, atlas_height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, *buffer);
  };
  make(&color_buffer, GL_RGBA8, GL_COLOR_ATTACHMENT0);
  make(&depth_m_buffer, GL_R32F, GL_COLOR_ATTACHMENT1);
  make(&part_id_buffer, GL_R32UI, GL_COLOR_ATTACHMENT2);
  make(&z_buffer, GL_DEPTH_COMPONENT24, GL_DEPTH_ATTACHMENT);
  const GLenum draw_buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
  glDrawBuffers(3, draw_buffers);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    char code[16];
    std::snprintf(code, sizeof(code), "0x%04x", status);
    DeleteAtlas();
    throw RenderSystemError(std::string("GL: atlas framebuffer incomplete (status ") + code + ")");
  }
  const size_t pixels = static_cast<size_t>(atlas_width) * atlas_height;
  color_readback.assign(pixels * 4, 0);
  depth_readback.assign(pixels, 0.0f);
  id_readback.assign(pixels, 0);
  ThrowOnGlError("Renderer atlas creation");
}

// ---------------------------------------------------------------------------------------------
// Render

void Renderer::Render(const RenderPose& pose, const std::vector<Camera>& cameras,
                      std::vector<RgbdFrame>* frames) {
  Impl& impl = *impl_;
  GOS_CHECK(frames != nullptr);
  GOS_CHECK(pose.X_WorldPart.size() == impl.model->parts.size());
  frames->resize(cameras.size());
  if (cameras.empty()) return;
  impl.context->MakeCurrent();
  impl.EnsureAtlas(cameras);

  // Pass per page: its tiles into the atlas, then one readback per target.
  glBindFramebuffer(GL_FRAMEBUFFER, impl.framebuffer);
  glDisable(GL_BLEND);
  glDisable(GL_DITHER);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glBindVertexArray(impl.vao);
  glActiveTexture(GL_TEXTURE0);
  // The projection flips image y into GL's window y, so outward faces wind clockwise there.
  glFrontFace(GL_CW);
  glCullFace(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  for (size_t page = 0; page < impl.pages.size(); ++page) {
    impl.DrawPage(static_cast<int>(page), pose, cameras);
    impl.ReadPage(static_cast<int>(page), frames);
  }
}

void Renderer::Impl::DrawPage(int page, const RenderPose& pose,
                              const std::vector<Camera>& cameras) {
  glDisable(GL_SCISSOR_TEST);
  glViewport(0, 0, atlas_width, atlas_height);
  const GLfloat background[4] = {Renderer::kBackgroundGray / 255.0f,
                                 Renderer::kBackgroundGray / 255.0f,
                                 Renderer::kBackgroundGray / 255.0f, 1.0f};
  const GLfloat zero_float[4] = {0, 0, 0, 0};
  const GLuint zero_uint[4] = {0, 0, 0, 0};
  const GLfloat far_depth = 1.0f;
  glClearBufferfv(GL_COLOR, 0, background);
  glClearBufferfv(GL_COLOR, 1, zero_float);
  glClearBufferuiv(GL_COLOR, 2, zero_uint);
  glClearBufferfv(GL_DEPTH, 0, &far_depth);
  glEnable(GL_SCISSOR_TEST);  // keeps every tile's pixels inside its tile

  GLuint bound_texture = 0;
  glBindTexture(GL_TEXTURE_2D, 0);
  bool culling = false;
  glDisable(GL_CULL_FACE);  // per range below: only closed meshes are culled
  const Program* bound_program = nullptr;

  for (size_t c = 0; c < cameras.size(); ++c) {
    const Camera& camera = cameras[c];
    const Tile& tile = tiles[c];
    if (tile.page != page) continue;
    glViewport(tile.x, tile.y, tile.width, tile.height);
    glScissor(tile.x, tile.y, tile.width, tile.height);
    const Eigen::Isometry3d X_CameraWorld = camera.X_WorldCamera.inverse();
    const Eigen::Matrix4d clip_from_camera = ClipFromCamera(camera);
    const Eigen::Vector3f p_WorldCamera = camera.X_WorldCamera.translation().cast<float>();
    // Inward normals of the frustum's side planes (through the camera centre).
    const Eigen::Vector3d side_normals[4] = {
        Eigen::Vector3d(camera.fx, 0, camera.cx).normalized(),
        Eigen::Vector3d(-camera.fx, 0, camera.width - camera.cx).normalized(),
        Eigen::Vector3d(0, camera.fy, camera.cy).normalized(),
        Eigen::Vector3d(0, -camera.fy, camera.height - camera.cy).normalized()};
    for (const PartDraw& draw : part_draws) {
      const Eigen::Isometry3d& X_WorldPart = pose.X_WorldPart[draw.part_index];
      const Eigen::Isometry3d X_CameraPart = X_CameraWorld * X_WorldPart;
      // Frustum culling with the part's bounding sphere saves llvmpipe the vertex work.
      const Eigen::Vector3d centre_C = X_CameraPart * draw.bound_centre_part;
      const double radius = draw.bound_radius_m;
      bool outside = centre_C.z() + radius < camera.near_m || centre_C.z() - radius > camera.far_m;
      for (int k = 0; k < 4 && !outside; ++k) outside = side_normals[k].dot(centre_C) < -radius;
      if (outside) continue;
      const Eigen::Matrix4f clip_from_part =
          (clip_from_camera * X_CameraPart.matrix()).cast<float>();
      const Eigen::Matrix4f world_from_part = X_WorldPart.matrix().cast<float>();
      for (const DrawRange& range : draw.ranges) {
        const Program& program = range.texture ? textured : untextured;
        if (&program != bound_program) {
          glUseProgram(program.id);
          bound_program = &program;
        }
        // Eigen is column-major, as GL expects.
        glUniformMatrix4fv(program.clip_from_part, 1, GL_FALSE, clip_from_part.data());
        glUniformMatrix4fv(program.world_from_part, 1, GL_FALSE, world_from_part.data());
        glUniform3fv(program.camera_position_world, 1, p_WorldCamera.data());
        glUniform3fv(program.tint, 1, draw.tint.data());
        glUniform1ui(program.part_id, draw.id);
        if (range.cull != culling) {
          range.cull ? glEnable(GL_CULL_FACE) : glDisable(GL_CULL_FACE);
          culling = range.cull;
        }
        if (range.texture && range.texture != bound_texture) {
          glBindTexture(GL_TEXTURE_2D, range.texture);
          bound_texture = range.texture;
        }
        glDrawElements(GL_TRIANGLES, range.count, GL_UNSIGNED_INT,
                       reinterpret_cast<const void*>(range.first_index * sizeof(uint32_t)));
      }
    }
  }
  glDisable(GL_SCISSOR_TEST);
}

void Renderer::Impl::ReadPage(int page, std::vector<RgbdFrame>* frames) {
  const int width = pages[page].width, height = pages[page].height;
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, color_readback.data());
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, 0, width, height, GL_RED, GL_FLOAT, depth_readback.data());
  glReadBuffer(GL_COLOR_ATTACHMENT2);
  glReadPixels(0, 0, width, height, GL_RED_INTEGER, GL_UNSIGNED_INT, id_readback.data());
  ThrowOnGlError("Renderer::Render");

  // Split: page row (tile.y + v) holds image row v (the projection already flipped y).
  for (size_t c = 0; c < tiles.size(); ++c) {
    const Tile& tile = tiles[c];
    if (tile.page != page) continue;
    RgbdFrame& frame = (*frames)[c];
    const size_t pixels = static_cast<size_t>(tile.width) * tile.height;
    frame.width = tile.width;
    frame.height = tile.height;
    frame.rgb.resize(pixels * 3);  // no-ops in steady state
    frame.depth_m.resize(pixels);
    frame.part_id.resize(pixels);
    for (int v = 0; v < tile.height; ++v) {
      const size_t atlas_offset = static_cast<size_t>(tile.y + v) * width + tile.x;
      const size_t frame_offset = static_cast<size_t>(v) * tile.width;
      const uint8_t* rgba = color_readback.data() + atlas_offset * 4;
      uint8_t* rgb = frame.rgb.data() + frame_offset * 3;
      for (int u = 0; u < tile.width; ++u) {
        rgb[3 * u + 0] = rgba[4 * u + 0];
        rgb[3 * u + 1] = rgba[4 * u + 1];
        rgb[3 * u + 2] = rgba[4 * u + 2];
      }
      std::memcpy(frame.depth_m.data() + frame_offset, depth_readback.data() + atlas_offset,
                  tile.width * sizeof(float));
      std::memcpy(frame.part_id.data() + frame_offset, id_readback.data() + atlas_offset,
                  tile.width * sizeof(uint32_t));
    }
  }
}

}  // namespace gos

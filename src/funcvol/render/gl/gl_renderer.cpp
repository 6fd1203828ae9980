#include "funcvol/render/gl/gl_renderer.h"

#include <chrono>
#include <cmath>
#include <vector>

#include "funcvol/core/error.h"
#include "funcvol/render/gl/gl_context.h"
#include "funcvol/render/gl/gl_objects.h"
#include "funcvol/render/gl/shaders.h"
#include "funcvol/render/shading.h"
#include "funcvol/render/slice_polygon.h"

namespace funcvol::gl {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A buffer texture over `bytes` of data in `format` (functions, leaves, transfer tables).
struct BufferTexture {
  Buffer buffer;
  Texture texture;
  void upload(const void* data, std::size_t bytes, GLenum format) {
    buffer = create_buffer();
    // An empty list still gets one element, so every sampler has storage behind it.
    static const std::uint32_t zero[4] = {0, 0, 0, 0};
    glNamedBufferStorage(buffer.get(), GLsizeiptr(bytes ? bytes : sizeof zero), bytes ? data : zero,
                         0);
    texture = create_texture(GL_TEXTURE_BUFFER);
    glTextureBuffer(texture.get(), format, buffer.get());
  }
};

Texture texture_3d(GLenum internal, GLenum format, GLenum type, int nx, int ny, int nz,
                   const void* data) {
  Texture t = create_texture(GL_TEXTURE_3D);
  glTextureStorage3D(t.get(), 1, internal, nx, ny, nz);
  glTextureParameteri(t.get(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(t.get(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (data) glTextureSubImage3D(t.get(), 0, 0, 0, 0, nx, ny, nz, format, type, data);
  return t;
}

int n_of(const RenderField& field) { return field.index_size(); }

void set(GLuint program, const char* name, float v) {
  glProgramUniform1f(program, glGetUniformLocation(program, name), v);
}
void set(GLuint program, const char* name, int v) {
  glProgramUniform1i(program, glGetUniformLocation(program, name), v);
}
void set(GLuint program, const char* name, Vec3 v) {
  glProgramUniform3f(program, glGetUniformLocation(program, name), float(v.x), float(v.y),
                     float(v.z));
}
void set(GLuint program, const char* name, const std::array<float, 3>& v) {
  glProgramUniform3f(program, glGetUniformLocation(program, name), v[0], v[1], v[2]);
}

}  // namespace

struct GlRenderer::State {
  Program raycast, slice;
  VertexArray vao;
  VertexArray slice_vao;  // slicing's proxy polygons: (x, y, z, plane, depth) per vertex
  Buffer slice_vertices;
  std::size_t slice_capacity = 0;  // bytes allocated in slice_vertices
  // The field.
  bool uploaded = false;
  bool hierarchical = false, has_grid = false;
  int function_count = 0, index_n = 1;
  std::array<float, 3> index_lo{}, voxel{}, inv_voxel{};
  float offset = 0;
  std::array<float, 3> grid_origin{}, grid_inverse{}, grid_top{};
  std::array<int, 3> grid_last_cell{};
  Box3 box;
  Domain frame;
  BufferTexture functions, voxel_functions, tf_table, tf_opaque;
  Texture voxel_entry, empty_level, base_grid;
  std::vector<std::array<float, 2>> voxel_ranges;  // per voxel: every value inside lies in it
  // What empty_level was built for: it depends on the transfer function's transparent entries.
  std::vector<std::uint32_t> empty_key;
  // The part of the box outside the clear voxels (for that transfer function): slicing's proxy
  // polygons are cut from it when empty space is skipped (empty when everything is clear).
  Box3 occupied;
  std::vector<std::array<float, 4>> tf_uploaded;  // what tf_table holds
  std::vector<std::uint32_t> opaque_uploaded;     // what tf_opaque holds
  double upload_seconds = 0;
  // The framebuffer.
  Framebuffer fbo;
  Texture colour;
  int width = 0, height = 0;
};

GlRenderer::GlRenderer() : state_(std::make_unique<State>()) {
  state_->raycast = link_program("ray casting", vertex_shader(), raycast_shader());
  state_->slice = link_program("slicing", slice_vertex_shader(), slice_shader());
  state_->vao = create_vertex_array();
  state_->slice_vao = create_vertex_array();
  state_->slice_vertices = create_buffer();
  const GLuint vao = state_->slice_vao.get();
  glVertexArrayVertexBuffer(vao, 0, state_->slice_vertices.get(), 0, 5 * sizeof(float));
  glEnableVertexArrayAttrib(vao, 0);
  glVertexArrayAttribFormat(vao, 0, 3, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao, 0, 0);
  glEnableVertexArrayAttrib(vao, 1);
  glVertexArrayAttribFormat(vao, 1, 2, GL_FLOAT, GL_FALSE, 3 * sizeof(float));
  glVertexArrayAttribBinding(vao, 1, 0);
  check("creating the renderer");
}

GlRenderer::~GlRenderer() = default;

void GlRenderer::upload(const RenderField& field) {
  const auto t0 = Clock::now();
  State& s = *state_;
  s.frame = field.frame();
  s.box = field.domain();
  s.hierarchical = field.is_hierarchical();
  const auto packed = field.packed();
  s.function_count = int(packed.size());
  s.functions.upload(packed.data(), packed.size_bytes(), GL_RGBA32F);
  static_assert(sizeof(PackedGaussian) == 16 * sizeof(float));
  if (s.hierarchical) {
    s.index_n = field.index_size();
    s.index_lo = field.voxel_origin();
    s.voxel = field.voxel_size();
    s.inv_voxel = field.inverse_voxel_size();
    // Per voxel (first, count, lo, hi): its list in voxel_functions and the bounds of its sum.
    const auto entries = field.voxel_entries();
    static_assert(sizeof(RenderField::VoxelEntry) == 16);
    s.voxel_entry = texture_3d(GL_RGBA32UI, GL_RGBA_INTEGER, GL_UNSIGNED_INT, n_of(field),
                               n_of(field), n_of(field), entries.data());
    const auto ids = field.voxel_functions();
    s.voxel_functions.upload(ids.data(), ids.size_bytes(), GL_R32UI);
    s.voxel_ranges.assign(field.voxel_ranges().begin(), field.voxel_ranges().end());
  } else {
    s.index_n = 1;
    s.voxel_functions.upload(nullptr, 0, GL_R32UI);
    const std::uint32_t zeros[4] = {0, 0, 0, 0};
    s.voxel_entry = texture_3d(GL_RGBA32UI, GL_RGBA_INTEGER, GL_UNSIGNED_INT, 1, 1, 1, zeros);
    s.voxel_ranges.clear();
  }
  const FieldBase& base = field.base();
  s.has_grid = bool(base.grid);
  s.offset = float(base.offset);
  if (base.grid) {
    const ValueGrid& g = *base.grid;
    for (int a = 0; a < 3; ++a) {
      s.grid_origin[a] = float(g.origin[a]);
      s.grid_inverse[a] = float(1.0 / g.spacing[a]);
      s.grid_top[a] = float(g.dims[a] - 1);
      s.grid_last_cell[a] = g.dims[a] - 2;
    }
    s.base_grid =
        texture_3d(GL_R32F, GL_RED, GL_FLOAT, g.dims[0], g.dims[1], g.dims[2], g.values.data());
  } else {
    const float zero = 0;
    s.base_grid = texture_3d(GL_R32F, GL_RED, GL_FLOAT, 1, 1, 1, &zero);
  }
  s.empty_key.clear();  // the empty-space levels are made for the next draw's transfer function
  s.uploaded = true;
  check("uploading the field");
  glFinish();
  s.upload_seconds = since(t0);
}

void GlRenderer::draw(const Scene& scene, const RenderOptions& options, GlRenderStats* stats) {
  options.validate();
  scene.validate();
  State& s = *state_;
  if (!s.uploaded) throw Error("GL renderer: draw() before upload()");
  const bool slicing = options.method == RenderMethod::Slice;
  // The tables both renderers read (render/shading.h), uploaded as they are.
  const Shading shading(scene.transfer_function,
                        float(double(kReferenceSamples) / options.samples));
  const auto& table = slicing ? shading.extinction : shading.corrected;
  // Re-uploaded only when they change (a new transfer function, sample count or method), not on
  // every frame of a playback.
  if (table != s.tf_uploaded) {
    s.tf_table.upload(table.data(), table.size() * sizeof table[0], GL_RGBA32F);
    s.tf_uploaded = table;
  }
  if (shading.opaque_before != s.opaque_uploaded) {
    s.tf_opaque.upload(shading.opaque_before.data(),
                       shading.opaque_before.size() * sizeof(std::uint32_t), GL_R32UI);
    s.opaque_uploaded = shading.opaque_before;
  }
  const bool skip = options.skip_empty && s.hierarchical;
  if (skip && s.empty_key != shading.opaque_before) {
    const EmptySpace empty(s.voxel_ranges, s.index_n, shading, true);
    std::vector<std::uint8_t> level(s.voxel_ranges.size(), 0);
    for (std::size_t v = 0; v < level.size(); ++v)
      if (empty.clear(int(v))) level[v] = std::uint8_t(empty.block_level(int(v)) + 1);
    // Bounds of the voxels that are not clear; a voxel on the index grid's edge also stands for
    // the box beyond it (voxel_cell() clamps there).
    s.occupied = Box3{};
    const int n = s.index_n;
    for (std::size_t v = 0; v < level.size(); ++v) {
      if (level[v] != 0) continue;
      const int c[3] = {int(v % std::size_t(n)), int(v / std::size_t(n) % std::size_t(n)),
                        int(v / (std::size_t(n) * std::size_t(n)))};
      for (int a = 0; a < 3; ++a) {
        const double lo = c[a] == 0 ? s.box.lo[a] : s.index_lo[a] + double(c[a]) * s.voxel[a];
        const double hi =
            c[a] == n - 1 ? s.box.hi[a] : s.index_lo[a] + double(c[a] + 1) * s.voxel[a];
        s.occupied.lo[a] = std::min(s.occupied.lo[a], std::max(lo, s.box.lo[a]));
        s.occupied.hi[a] = std::max(s.occupied.hi[a], std::min(hi, s.box.hi[a]));
      }
    }
    s.empty_level = texture_3d(GL_R8UI, GL_RED_INTEGER, GL_UNSIGNED_BYTE, s.index_n, s.index_n,
                               s.index_n, level.data());
    s.empty_key = shading.opaque_before;
  } else if (!s.empty_level) {
    const std::uint8_t zero = 0;
    s.empty_level = texture_3d(GL_R8UI, GL_RED_INTEGER, GL_UNSIGNED_BYTE, 1, 1, 1, &zero);
  }
  if (!s.fbo || s.width != options.width || s.height != options.height) {
    s.colour = create_texture(GL_TEXTURE_2D);
    glTextureStorage2D(s.colour.get(), 1, GL_RGBA32F, options.width, options.height);
    s.fbo = create_framebuffer();
    glNamedFramebufferTexture(s.fbo.get(), GL_COLOR_ATTACHMENT0, s.colour.get(), 0);
    if (glCheckNamedFramebufferStatus(s.fbo.get(), GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw Error("OpenGL: a " + std::to_string(options.width) + "×" +
                  std::to_string(options.height) + " RGBA32F framebuffer is not supported");
    s.width = options.width, s.height = options.height;
  }

  const GLuint program = slicing ? s.slice.get() : s.raycast.get();
  const PixelRays rays(scene.camera, options.width, options.height);
  const Vec3 eye = s.frame.unit_from_view(rays.eye());
  const CameraBasis& basis = rays.basis();
  set(program, "eye", eye);
  set(program, "forward", basis.forward);
  set(program, "right_axis", basis.right);
  set(program, "up_axis", basis.up);
  glProgramUniform2f(program, glGetUniformLocation(program, "half_extent"), float(rays.half_x()),
                     float(rays.half_y()));
  glProgramUniform2f(program, glGetUniformLocation(program, "viewport"), float(options.width),
                     float(options.height));
  set(program, "box_lo", s.box.lo);
  set(program, "box_hi", s.box.hi);
  set(program, "hierarchical", int(s.hierarchical));
  set(program, "skip_empty", int(skip));
  set(program, "has_grid", int(s.has_grid));
  set(program, "function_count", s.function_count);
  set(program, "index_n", s.index_n);
  set(program, "index_lo", s.index_lo);
  set(program, "voxel_size", s.voxel);
  set(program, "inv_voxel", s.inv_voxel);
  set(program, "base_offset", s.offset);
  set(program, "grid_origin", s.grid_origin);
  set(program, "grid_inverse", s.grid_inverse);
  set(program, "grid_top", s.grid_top);
  glProgramUniform3i(program, glGetUniformLocation(program, "grid_last_cell"), s.grid_last_cell[0],
                     s.grid_last_cell[1], s.grid_last_cell[2]);
  set(program, "tf_lo", shading.lo);
  set(program, "tf_to_index", shading.to_index);
  set(program, "tf_last", shading.last);

  const GLuint textures[7] = {s.functions.texture.get(), s.voxel_functions.texture.get(),
                              s.voxel_entry.get(),       s.empty_level.get(),
                              s.base_grid.get(),         s.tf_table.texture.get(),
                              s.tf_opaque.texture.get()};
  glBindTextures(0, 7, textures);
  glBindFramebuffer(GL_FRAMEBUFFER, s.fbo.get());
  glViewport(0, 0, options.width, options.height);
  glUseProgram(program);
  glBindVertexArray(s.vao.get());
  const double diagonal = length(s.box.extent());
  const auto t0 = Clock::now();
  if (!slicing) {
    glDisable(GL_BLEND);
    set(program, "step_length", float(diagonal / options.samples));
    set(program, "jitter", options.jitter ? 1 : 0);
    set(program, "stop_opacity", float(options.termination_opacity));
    set(program, "background", Vec3{scene.background.r, scene.background.g, scene.background.b});
    glDrawArrays(GL_TRIANGLES, 0, 3);
  } else {
    // The planes span the box's depth along the view (slicing.cpp); front to back, blended
    // under what is already there: C += (1 − A)·α·c, A += (1 − A)·α.
    double d_min = 1e300, d_max = -1e300;
    for (int c = 0; c < 8; ++c) {
      const Vec3 p{c & 1 ? s.box.hi.x : s.box.lo.x, c & 2 ? s.box.hi.y : s.box.lo.y,
                   c & 4 ? s.box.hi.z : s.box.lo.z};
      d_min = std::min(d_min, dot(p - eye, basis.forward));
      d_max = std::max(d_max, dot(p - eye, basis.forward));
    }
    const double spacing = (d_max - d_min) / options.samples;
    set(program, "d_min", float(d_min));
    set(program, "plane_spacing", float(spacing));
    set(program, "reference_step", float(diagonal / kReferenceSamples));
    set(program, "planes", options.samples);
    set(program, "jitter", options.jitter ? 1 : 0);
    // Each plane is drawn as its cross-section of the box (a triangle fan), front to back in one
    // draw call: GL blends primitives in order. The box is grown by a hair so that rasterisation
    // covers every pixel whose ray meets the plane inside the box; the fragment shader still
    // decides per pixel, exactly as over the full viewport. With jitter a pixel samples its
    // plane up to half a spacing before or after the polygon's depth, ½·spacing / cos θ away
    // along its ray (θ at most the image corner's angle): grown by that, the polygon still
    // covers every such pixel.
    // With empty space skipped, only the occupied part of the box (every fragment outside it
    // would find a clear voxel and be discarded).
    Box3 grown = skip ? s.occupied : s.box;
    const double corner_cos =
        1 / std::sqrt(1 + rays.half_x() * rays.half_x() + rays.half_y() * rays.half_y());
    const double margin = 1e-3 * diagonal + (options.jitter ? 0.5 * spacing / corner_cos : 0.0);
    if (!grown.empty())
      for (int a = 0; a < 3; ++a) grown.lo[a] -= margin, grown.hi[a] += margin;
    std::vector<float> vertices;
    for (int k = 0; k < options.samples; ++k) {
      const float depth = float(d_min + (k + 0.5) * spacing);
      const std::vector<Vec3> polygon =
          slice_polygon(grown, eye, basis.forward, basis.right, basis.up, double(depth));
      for (std::size_t v = 1; v + 1 < polygon.size(); ++v)
        for (const Vec3& p : {polygon[0], polygon[v], polygon[v + 1]})
          vertices.insert(vertices.end(), {float(p.x), float(p.y), float(p.z), float(k), depth});
    }
    const std::size_t bytes = vertices.size() * sizeof(float);
    if (bytes > s.slice_capacity) {
      glNamedBufferData(s.slice_vertices.get(), GLsizeiptr(bytes), nullptr, GL_STREAM_DRAW);
      s.slice_capacity = bytes;
    }
    if (bytes) glNamedBufferSubData(s.slice_vertices.get(), 0, GLsizeiptr(bytes), vertices.data());
    const float clear[4] = {0, 0, 0, 0};
    glClearNamedFramebufferfv(s.fbo.get(), GL_COLOR, 0, clear);
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE_MINUS_DST_ALPHA, GL_ONE);
    glBindVertexArray(s.slice_vao.get());
    if (bytes) glDrawArrays(GL_TRIANGLES, 0, GLsizei(vertices.size() / 5));
    glBindVertexArray(s.vao.get());
    glDisable(GL_BLEND);
  }
  glFinish();
  if (stats) {
    stats->seconds = since(t0);
    stats->upload_seconds = s.upload_seconds;
  }
  check("drawing");
}

Image GlRenderer::render(const Scene& scene, const RenderOptions& options, RenderStats* stats) {
  GlRenderStats gl_stats;
  draw(scene, options, &gl_stats);
  if (stats) *stats = RenderStats{}, stats->seconds = gl_stats.seconds;
  State& s = *state_;
  std::vector<float> rgba(std::size_t(s.width) * s.height * 4);
  glGetTextureImage(s.colour.get(), 0, GL_RGBA, GL_FLOAT, GLsizei(rgba.size() * sizeof(float)),
                    rgba.data());
  check("reading the image back");
  Image image(s.width, s.height);
  const bool slicing = options.method == RenderMethod::Slice;
  const Rgb bg = scene.background;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const float* p =
          &rgba[(std::size_t(s.height - 1 - y) * s.width + x) * 4];  // GL: bottom row first
      // Slicing leaves premultiplied colour and opacity: composite over the background here.
      image.at(x, y) = slicing ? Rgb{p[0] + (1 - p[3]) * bg.r, p[1] + (1 - p[3]) * bg.g,
                                     p[2] + (1 - p[3]) * bg.b}
                               : Rgb{p[0], p[1], p[2]};
    }
  return image;
}

std::string GlRenderer::description() const {
  return "gl: " + current_renderer() + ", OpenGL " + current_version();
}

unsigned GlRenderer::colour_texture() const { return state_->colour.get(); }

}  // namespace funcvol::gl

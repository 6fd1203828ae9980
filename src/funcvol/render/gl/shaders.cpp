// GLSL of the GL renderer. Each function mirrors the CPU renderer's code named beside it
// (render/cpu/…), in the same float arithmetic, so the two draw the same picture.
#include "funcvol/render/gl/shaders.h"

namespace funcvol::gl {

namespace {

const char* kVertex = R"(#version 450 core
// One triangle that covers the viewport: a full-screen pass per image (ray casting) or per
// view-aligned plane (slicing; the fragment keeps only the plane's part inside the box).
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

const char* kSliceVertex = R"(#version 450 core
// Slicing's proxy polygons (render/slice_polygon.h): vertices in unit coordinates with their
// plane's index and depth, projected like the pixel rays of pixel_direction() (x along
// right_axis / half_extent.x, y along up_axis / half_extent.y, w the depth along forward).
layout(location = 0) in vec3 position;
layout(location = 1) in vec2 plane_in;  // (index, depth)
uniform vec3 eye, forward, right_axis, up_axis;
uniform vec2 half_extent;
flat out int plane;
flat out float plane_depth;
void main() {
  vec3 v = position - eye;
  gl_Position = vec4(dot(v, right_axis) / half_extent.x, dot(v, up_axis) / half_extent.y, 0.0,
                     dot(v, forward));
  plane = int(plane_in.x);
  plane_depth = plane_in.y;
}
)";

const char* kCommon = R"(#version 450 core
layout(binding = 0) uniform samplerBuffer functions;    // 4 texels per function (PackedGaussian)
layout(binding = 1) uniform usamplerBuffer voxel_functions;  // per-voxel lists of function indices
// The index grid (paper Fig. 6, per voxel of the BSP/octree's finest level): the voxel's list
// (first, count) in voxel_functions and the bounds of s·Σφ inside it (float bits).
layout(binding = 2) uniform usampler3D voxel_entry;
layout(binding = 3) uniform usampler3D empty_level;     // 0: not clear; else 1 + clear block level
layout(binding = 4) uniform sampler3D base_grid;        // cached f(t − 1) (paper §4.3)
layout(binding = 5) uniform samplerBuffer tf_table;     // r, g, b, α' (ray casting) or τ (slicing)
layout(binding = 6) uniform usamplerBuffer tf_opaque;   // entries with α > 0 among [0, i)

uniform vec3 eye, forward, right_axis, up_axis;  // unit frame
uniform vec2 half_extent, viewport;
uniform vec3 box_lo, box_hi;
uniform bool hierarchical, skip_empty, has_grid;
uniform int function_count;
uniform int index_n;
uniform vec3 index_lo, voxel_size, inv_voxel;
uniform float base_offset;
uniform vec3 grid_origin, grid_inverse, grid_top;
uniform ivec3 grid_last_cell;
uniform float tf_lo, tf_to_index, tf_last;

// Camera/PixelRays::operator(): row 0 at the top.
// render/ray.h ray_jitter(): the same hash of the pixel, so both backends sample alike;
// pixel (x, y) as the CPU counts it, rows from the top.
float ray_jitter(int x, int y) {
  uint h = (uint(x) * 0x8da6b343u) ^ (uint(y) * 0xd8163841u);
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return float(h >> 8) * (1.0 / 16777216.0);
}

uniform int jitter;  // 1: shift each pixel's samples by ray_jitter()
float pixel_jitter() {
  return jitter != 0 ? ray_jitter(int(gl_FragCoord.x), int(viewport.y) - 1 - int(gl_FragCoord.y))
                     : 0.0;
}

vec3 pixel_direction() {
  float x = floor(gl_FragCoord.x), y = viewport.y - 1.0 - floor(gl_FragCoord.y);
  float sx = (2.0 * (x + 0.5) / viewport.x - 1.0) * half_extent.x;
  float sy = (1.0 - 2.0 * (y + 0.5) / viewport.y) * half_extent.y;
  return normalize(forward + sx * right_axis + sy * up_axis);
}

// render/ray.h intersect(): [t0, t1], t0 ≥ 0, or false.
bool intersect_box(vec3 o, vec3 d, out float t0, out float t1) {
  t0 = 0.0;
  t1 = 1e30;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < box_lo[a] || o[a] > box_hi[a]) return false;
      continue;
    }
    float ta = (box_lo[a] - o[a]) / d[a], tb = (box_hi[a] - o[a]) / d[a];
    if (ta > tb) { float s = ta; ta = tb; tb = s; }
    t0 = max(t0, ta);
    t1 = min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// ValueGrid::Sampler: trilinear, clamp to edge.
float base_value(vec3 p) {
  if (!has_grid) return base_offset;
  vec3 u = (p - grid_origin) * grid_inverse;
  u = clamp(u, vec3(0.0), grid_top);
  ivec3 c = min(ivec3(u), grid_last_cell);
  vec3 f = u - vec3(c);
  float v000 = texelFetch(base_grid, c, 0).r, v100 = texelFetch(base_grid, c + ivec3(1, 0, 0), 0).r;
  float v010 = texelFetch(base_grid, c + ivec3(0, 1, 0), 0).r, v110 = texelFetch(base_grid, c + ivec3(1, 1, 0), 0).r;
  float v001 = texelFetch(base_grid, c + ivec3(0, 0, 1), 0).r, v101 = texelFetch(base_grid, c + ivec3(1, 0, 1), 0).r;
  float v011 = texelFetch(base_grid, c + ivec3(0, 1, 1), 0).r, v111 = texelFetch(base_grid, c + ivec3(1, 1, 1), 0).r;
  float x00 = v000 + f.x * (v100 - v000), x10 = v010 + f.x * (v110 - v010);
  float x01 = v001 + f.x * (v101 - v001), x11 = v011 + f.x * (v111 - v011);
  float y0 = x00 + f.y * (x10 - x00), y1 = x01 + f.y * (x11 - x01);
  return y0 + f.z * (y1 - y0);
}

// PackedGaussian::value(): s·λ·exp(−dᵀAd), d = x − μ, inside the support box, else 0 (A's
// diagonal in k.xyz, twice its off-diagonal entries in k.w, lo.w, hi.w: 0 when axis-aligned).
float phi(int i, vec3 p) {
  vec4 lo = texelFetch(functions, 4 * i + 2), hi = texelFetch(functions, 4 * i + 3);
  if (any(lessThan(p, lo.xyz)) || any(greaterThan(p, hi.xyz))) return 0.0;
  vec4 a = texelFetch(functions, 4 * i), k = texelFetch(functions, 4 * i + 1);
  vec3 d = p - a.xyz;
  return a.w * exp(-(k.x * d.x * d.x + k.y * d.y * d.y + k.z * d.z * d.z +
                     (k.w * d.x * d.y + lo.w * d.x * d.z + hi.w * d.y * d.z)));
}

float sum_range(int first, int count, vec3 p) {
  float s = 0.0;
  for (int i = 0; i < count; ++i) s += phi(first + i, p);
  return s;
}

// RenderField::Sampler::voxel_cell(): truncation, then clamp.
ivec3 voxel_cell(vec3 p) {
  return clamp(ivec3((p - index_lo) * inv_voxel), ivec3(0), ivec3(index_n - 1));
}

// RenderField::Sampler::voxel_sum(): the voxel's own list, in function order.
float voxel_sum(uvec4 e, vec3 p) {
  float s = 0.0;
  for (uint i = e.x; i < e.x + e.y; ++i) s += phi(int(texelFetch(voxel_functions, int(i)).r), p);
  return s;
}

// Shading::position() and clear_values().
float table_position(float v) {
  float t = (v - tf_lo) * tf_to_index;
  return t > 0.0 ? (t < tf_last ? t : tf_last) : 0.0;
}
bool clear_values(float v0, float v1) {
  float p0 = table_position(v0), p1 = table_position(v1);
  int i0 = int(p0), i1 = int(p1) + (p1 > float(int(p1)) ? 1 : 0);
  return texelFetch(tf_opaque, i1 + 1).r == texelFetch(tf_opaque, i0).r;
}
// Accumulator::entry(): the two table entries around v and the weight between them.
void table_entries(float v, out vec4 e0, out vec4 e1, out float w) {
  float t = table_position(v);
  int i = min(int(t), int(tf_last) - 1);
  w = t - float(i);
  e0 = texelFetch(tf_table, i);
  e1 = texelFetch(tf_table, i + 1);
}

// sample_value(): false when the sample adds nothing (a transparent voxel or a culled sample).
bool sample_value(vec3 p, ivec3 c, out float value) {
  if (!hierarchical) {
    value = base_value(p) + sum_range(0, function_count, p);
    return true;
  }
  if (skip_empty && texelFetch(empty_level, c, 0).r != 0u) return false;
  float b = base_value(p);
  uvec4 e = texelFetch(voxel_entry, c, 0);
  if (has_grid && skip_empty && clear_values(b + uintBitsToFloat(e.z), b + uintBitsToFloat(e.w)))
    return false;
  value = b + voxel_sum(e, p);
  return true;
}
)";

const char* kRayCast = R"(
uniform float step_length;    // box diagonal / S
uniform float stop_opacity;
uniform vec3 background;
out vec4 colour;

// raycast.cpp block_exit(): where the ray leaves the clear block of 2^m voxels around c.
float block_exit(ivec3 c, int m, vec3 o, vec3 d) {
  float t = 1e30;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) continue;
    int first = (c[a] >> m) << m;
    float face = index_lo[a] + float(d[a] > 0.0 ? first + (1 << m) : first) * voxel_size[a];
    t = min(t, (face - o[a]) / d[a]);
  }
  return t;
}

// raycast_rows(): samples at t = (k + j)·Δ, front to back, early termination.
void main() {
  vec3 d = pixel_direction();
  vec3 acc = vec3(0.0);
  float alpha = 0.0;
  float t0, t1;
  float j = pixel_jitter();
  if (intersect_box(eye, d, t0, t1)) {
    int k_end = int(floor(t1 / step_length - j));
    for (int k = int(ceil(t0 / step_length - j)); k <= k_end; ++k) {
      float t = (float(k) + j) * step_length;
      vec3 p = eye + t * d;
      ivec3 c = ivec3(0);
      if (hierarchical) {
        c = voxel_cell(p);
        uint level = skip_empty ? texelFetch(empty_level, c, 0).r : 0u;
        if (level != 0u) {
          float exit_t = block_exit(c, int(level) - 1, eye, d);
          k = max(k + 1, int(ceil(exit_t / step_length - j))) - 1;
          continue;
        }
      }
      float v;
      if (!sample_value(p, c, v)) continue;
      vec4 e0, e1;
      float w;
      table_entries(v, e0, e1, w);
      float a = e0.a + w * (e1.a - e0.a);
      if (a <= 0.0) continue;
      float weight = (1.0 - alpha) * a;
      acc += weight * (e0.rgb + w * (e1.rgb - e0.rgb));
      alpha += weight;
      if (alpha >= stop_opacity) break;
    }
  }
  colour = vec4(acc + (1.0 - alpha) * background, 1.0);
}
)";

const char* kSlice = R"(
flat in int plane;            // from the proxy polygon's vertices
flat in float plane_depth;    // d_min + (k + ½)·spacing along `forward`
uniform float d_min, plane_spacing, reference_step;
uniform int planes;
out vec4 colour;              // premultiplied; blended front to back (1 − A_dst, 1)

// slice_rows(): plane k on the ray at t = depth / cos θ, if k is on the ray's chord in the box;
// with jitter the pixel's planes sit at d_min + (k + j)·spacing instead of (k + ½).
void main() {
  vec3 d = pixel_direction();
  float cos_theta = dot(d, forward);
  float t0, t1;
  if (cos_theta <= 0.0 || !intersect_box(eye, d, t0, t1)) discard;
  float j = jitter != 0 ? pixel_jitter() : 0.5;
  int first = max(0, int(ceil((t0 * cos_theta - d_min) / plane_spacing - j)));
  int last = min(planes - 1, int(floor((t1 * cos_theta - d_min) / plane_spacing - j)));
  if (plane < first || plane > last) discard;
  float t = (plane_depth + (j - 0.5) * plane_spacing) / cos_theta;
  vec3 p = eye + t * d;
  ivec3 c = hierarchical ? voxel_cell(p) : ivec3(0);
  float v;
  if (!sample_value(p, c, v)) discard;
  vec4 e0, e1;
  float w;
  table_entries(v, e0, e1, w);
  float tau = e0.a + w * (e1.a - e0.a);
  if (tau <= 0.0) discard;
  float ratio = plane_spacing / cos_theta / reference_step;
  float a = 1.0 - exp(-tau * ratio);
  colour = vec4(a * (e0.rgb + w * (e1.rgb - e0.rgb)), a);
}
)";

}  // namespace

const char* vertex_shader() { return kVertex; }
const char* slice_vertex_shader() { return kSliceVertex; }
std::string raycast_shader() { return std::string(kCommon) + kRayCast; }
std::string slice_shader() { return std::string(kCommon) + kSlice; }

}  // namespace funcvol::gl

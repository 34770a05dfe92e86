#include "range/row_triangulation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace comap::range {
namespace {

constexpr float kMaxFloat = std::numeric_limits<float>::max();

// One row of the grid in structure-of-arrays form. Flags are floats (1 or 0) and combine by
// multiplication, so that the loops over a row have no branches and vectorize.
struct Row {
  std::vector<float> x, y, z, r;  // sensor frame position and range (all 0 when missing)
  std::vector<float> ok;          // 1 for a return, 0 when missing
  std::vector<float> along;       // 1 where the edge k -- k+1 along the row is kept
  std::vector<float> nx, ny, nz;  // sums of the face normals of the made triangles
  std::vector<std::int32_t> v;    // vertex, -1 when missing

  void resize(int K) {
    for (auto* a : {&x, &y, &z, &r, &ok, &along, &nx, &ny, &nz}) a->resize(K);
    v.resize(K);
  }
  void clear_normals() {
    std::fill(nx.begin(), nx.end(), 0.0f);
    std::fill(ny.begin(), ny.end(), 0.0f);
    std::fill(nz.begin(), nz.end(), 0.0f);
  }
};

inline float sq(float a) { return a * a; }

// The mean of the values at the pixels that are there (>= 0; at least one), rounded.
inline std::uint8_t mean_of(const std::uint8_t* values, const std::array<std::int32_t, 2>& pixels) {
  int sum = 0, count = 0;
  for (const std::int32_t p : pixels)
    if (p >= 0) {
      sum += values[p];
      ++count;
    }
  return static_cast<std::uint8_t>(count > 1 ? (sum + 1) / 2 : sum);
}

// The loops over a row touch distinct arrays: let the compiler vectorize them without
// run-time alias checks (GCC gives up on loops with more than 10 of those).
#if defined(__clang__)
#define COMAP_VECTOR_LOOP _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define COMAP_VECTOR_LOOP _Pragma("GCC ivdep")
#else
#define COMAP_VECTOR_LOOP
#endif

// The row kernels are also compiled for AVX2 and picked at load time (GCC function
// multiversioning, x86-64 Linux); the build's baseline is SSE2. Without FMA both versions
// round identically, so the mesh does not depend on the machine.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define COMAP_ROW_KERNEL __attribute__((target_clones("avx2", "default")))
#else
#define COMAP_ROW_KERNEL
#endif

// A named step of a row kernel, inlined into it (and so into both of its clones): the
// kernel's code stays as it was in one piece.
#if defined(__GNUC__)
#define COMAP_ROW_STEP __attribute__((always_inline)) inline
#else
#define COMAP_ROW_STEP inline
#endif

}  // namespace

struct RowTriangulator::Impl {
  TriangulationOptions options;

  // ---- Geometry of the prepared image (kept while the angles repeat).
  std::vector<float> beam_angles, row_angles;
  int rows = 0, cols = 0, K = 0, E = 0;                // grid columns, edges along a row
  int virtual_at = -1;                                 // grid index of the virtual axis column
  std::vector<float> cos_t, sin_t, abs_sin, not_axis;  // per grid column
  std::vector<char> axis;
  std::vector<int> axis_columns;
  std::vector<float> dtheta, k_dtheta, diag_sin, sign;  // per column pair (sign: dphi > 0)
  std::vector<float> cos_p, sin_p, dphi;                // per row, per row pair
  bool seam = false;
  float seam_dphi = 0.0f;

  // ---- Working memory.
  Row slot[2], first, mirror;
  std::vector<float> q1x, q1y, q1z, q2x, q2y, q2z, m1, m2, across, scratch;
  std::vector<std::int32_t> vertex_of_pixel, axis_vertices;
  struct Run {
    std::int32_t vertex;
    int last_row;
    float sum;
    int count;
  };
  std::vector<Run> runs;
  std::array<std::int32_t, 2> row_apex{-1, -1};  // straddling pixels of this row's virtual apex
  std::vector<VirtualApex> apices;

  // ---- Output of the current call.
  mesh::Mesh* mesh = nullptr;
  std::size_t n_vertices = 0;
  std::array<std::uint32_t, 3>* out = nullptr;
  bool grey = false;

  void prepare(const range::RangeImage& image);
  float virtual_range(const float* src, std::size_t first_pixel);
  std::size_t weld_axis(const range::RangeImage& image, int row, Row& g, std::size_t n);
  void make_row(const range::RangeImage& image, int row, Row& g);
  void join(Row& top, Row& bottom, float pair_dphi);
  void add_vertex_normals(Row& top, Row& bottom);
  void emit_triangles(const Row& top, const Row& bottom, float phi_sign);
  void finish(Row& g);
  void run(const range::RangeImage& image, mesh::Mesh& out_mesh);
};

void RowTriangulator::Impl::prepare(const range::RangeImage& image) {
  if (K > 0 && image.beam_angles == beam_angles && image.row_angles == row_angles) return;
  beam_angles = image.beam_angles;
  row_angles = image.row_angles;
  rows = image.rows;
  cols = image.cols;
  const BeamGrid grid(image);
  const std::vector<float>& theta = image.beam_angles;

  // Grid columns: the beams plus, where two beams straddle the axis, a virtual one.
  auto beam_step = [&](int c) {
    float step = INFINITY;
    if (c > 0) step = std::min(step, grid.beam_step[c - 1]);
    if (c + 1 < cols) step = std::min(step, grid.beam_step[c]);
    return std::isfinite(step) ? step : 0.0f;
  };
  auto on_axis = [&](int c) { return std::fabs(grid.sin_theta[c]) <= 0.25f * beam_step(c); };
  std::vector<float> grid_theta;
  axis.clear();
  virtual_at = -1;
  cos_t.clear();
  sin_t.clear();
  for (int c = 0; c < cols; ++c) {
    grid_theta.push_back(theta[c]);
    axis.push_back(on_axis(c));
    cos_t.push_back(grid.cos_theta[c]);
    sin_t.push_back(axis.back() ? 0.0f : grid.sin_theta[c]);
    if (c + 1 < cols && virtual_at < 0 && !on_axis(c) && !on_axis(c + 1) &&
        grid.sin_theta[c] * grid.sin_theta[c + 1] < 0.0f) {
      virtual_at = static_cast<int>(grid_theta.size());
      grid_theta.push_back(
          static_cast<float>(M_PI * std::round((theta[c] + theta[c + 1]) / (2 * M_PI))));
      axis.push_back(true);
      cos_t.push_back(std::cos(grid_theta.back()));
      sin_t.push_back(0.0f);
    }
  }
  K = static_cast<int>(grid_theta.size());
  E = K - 1;
  abs_sin.resize(K);
  not_axis.resize(K);
  axis_columns.clear();
  for (int k = 0; k < K; ++k) {
    abs_sin[k] = std::fabs(sin_t[k]);
    not_axis[k] = axis[k] ? 0.0f : 1.0f;
    if (axis[k]) axis_columns.push_back(k);
  }
  const float k_edge = options.edge_factor;
  dtheta.assign(E, 0.0f);
  k_dtheta.assign(E, 0.0f);
  diag_sin.assign(E, 0.0f);
  sign.assign(E, 1.0f);
  for (int k = 0; k < E; ++k) {
    const float d = grid_theta[k + 1] - grid_theta[k];
    dtheta[k] = std::fabs(d);
    k_dtheta[k] = k_edge * dtheta[k];
    diag_sin[k] = std::max(abs_sin[k], abs_sin[k + 1]);
    // The first triangle's normal points along sin(theta) dtheta dphi times the beam: away
    // from the sensor when positive, and then two corners are exchanged.
    sign[k] = std::sin(0.5f * (grid_theta[k] + grid_theta[k + 1])) * d > 0.0f ? -1.0f : 1.0f;
  }

  cos_p = grid.cos_phi;
  sin_p = grid.sin_phi;
  dphi = grid.row_step;
  // The half-turn seam: the row after the last is the first one mirrored.
  seam = options.close_half_turn && grid.seam;
  seam_dphi = grid.seam_step;

  for (Row* g : {&slot[0], &slot[1], &first, &mirror}) g->resize(K);
  for (auto* a : {&q1x, &q1y, &q1z, &q2x, &q2y, &q2z}) a->assign(K + 1, 0.0f);
  for (auto* a : {&m1, &m2}) a->assign(K, 0.0f);
  across.assign(K, 0.0f);
  scratch.assign(K, 0.0f);
  runs.resize(K);
}

// The virtual axis column's range in one row: the mean of the two straddling beams when
// both returned and agree within the edge threshold, the one that returned when only one
// did, else none. Notes the straddling pixels that returned for the apex's colour.
float RowTriangulator::Impl::virtual_range(const float* src, std::size_t first_pixel) {
  const int a = virtual_at;  // pixels a-1 and a straddle the axis
  const float ra = src[a - 1], rb = src[a];
  const bool va = ra > 0.0f && ra <= kMaxFloat, vb = rb > 0.0f && rb <= kMaxFloat;
  row_apex = {va ? static_cast<std::int32_t>(first_pixel + a - 1) : -1,
              vb ? static_cast<std::int32_t>(first_pixel + a) : -1};
  if (va && vb) {
    const float limit =
        edge_continuity(options).max_edge_length(std::max(ra, rb), dtheta[a - 1] + dtheta[a]);
    return std::fabs(ra - rb) <= limit ? 0.5f * (ra + rb) : 0.0f;
  }
  if (va || vb) return va ? ra : rb;
  return 0.0f;
}

// Returns on the axis: successive rows that agree within the noise share one vertex, grey
// from the intensity of the row that started it (for the virtual column, of the straddling
// beams that returned). Vertices from `n` on; returns the next free one.
std::size_t RowTriangulator::Impl::weld_axis(const range::RangeImage& image, int row, Row& g,
                                             std::size_t n) {
  const float margin = edge_continuity(options).noise;
  const float* r = g.r.data();
  std::int32_t* v = g.v.data();
  Eigen::Vector3f* P = mesh->vertices.data();
  Eigen::Vector3f* N = mesh->normals.data();
  const std::uint8_t* intensities = image.intensities.data();
  const std::size_t first_pixel = static_cast<std::size_t>(row) * cols;
  for (int k : axis_columns) {
    if (!(r[k] > 0.0f)) continue;
    Run& run = runs[k];
    if (run.last_row == row - 1 && std::fabs(r[k] - run.sum / run.count) <= margin) {
      run.sum += r[k];
      ++run.count;
      P[run.vertex] = Eigen::Vector3f(run.sum / run.count * cos_t[k], 0.0f, 0.0f);
    } else {
      run = Run{static_cast<std::int32_t>(n), row, r[k], 1};
      P[n] = Eigen::Vector3f(g.x[k], 0.0f, 0.0f);
      N[n] = Eigen::Vector3f::Zero();
      if (k == virtual_at) apices.push_back({static_cast<std::int32_t>(n), row_apex});
      if (grey) {
        const std::uint8_t i =
            k == virtual_at ? mean_of(intensities, row_apex)
                            : intensities[first_pixel + k - (virtual_at >= 0 && k > virtual_at)];
        mesh->colours[n] = {i, i, i};
      }
      axis_vertices.push_back(static_cast<std::int32_t>(n));
      ++n;
    }
    run.last_row = row;
    v[k] = run.vertex;
  }
  return n;
}

// Positions, vertices and the edges along one row.
COMAP_ROW_KERNEL
void RowTriangulator::Impl::make_row(const range::RangeImage& image, int row, Row& g) {
  const float margin = edge_continuity(options).noise;
  const std::size_t first_pixel = static_cast<std::size_t>(row) * cols;
  const float* src = image.ranges.data() + first_pixel;

  // Ranges in grid order.
  float* __restrict r = g.r.data();
  if (virtual_at < 0) {
    std::memcpy(r, src, sizeof(float) * cols);
  } else {
    const int a = virtual_at;  // pixels a-1 and a straddle the axis
    std::memcpy(r, src, sizeof(float) * a);
    std::memcpy(r + a + 1, src + a, sizeof(float) * (cols - a));
    r[a] = virtual_range(src, first_pixel);
  }

  // Sensor-frame positions (vectorized); a missing return (0, negative, NaN, inf) is 0.
  const float cp = cos_p[row], sp = sin_p[row];
  float* __restrict x = g.x.data();
  float* __restrict y = g.y.data();
  float* __restrict z = g.z.data();
  float* __restrict ok = g.ok.data();
  const float* __restrict ct = cos_t.data();
  const float* __restrict st = sin_t.data();
  COMAP_VECTOR_LOOP
  for (int k = 0; k < K; ++k) {
    const float d = r[k];
    const float good = (d > 0.0f ? 1.0f : 0.0f) * (d <= kMaxFloat ? 1.0f : 0.0f);
    const float range = good > 0.0f ? d : 0.0f;
    const float lateral = range * st[k];
    x[k] = range * ct[k];
    y[k] = lateral * cp;
    z[k] = lateral * sp;
    r[k] = range;
    ok[k] = good;
  }

  // Vertices of the returns off the axis: written unconditionally, kept when valid.
  Eigen::Vector3f* P = mesh->vertices.data();
  std::array<std::uint8_t, 3>* C = grey ? mesh->colours.data() : nullptr;
  const std::uint8_t* intensity = grey ? image.intensities.data() + first_pixel : nullptr;
  std::int32_t* v = g.v.data();
  std::size_t n = n_vertices;
  for (int k = 0; k < K; ++k) {
    const bool keep = (r[k] > 0.0f) & !axis[k];
    P[n] = Eigen::Vector3f(x[k], y[k], z[k]);
    v[k] = keep ? static_cast<std::int32_t>(n) : -1;
    n += keep;
  }
  if (grey) {
    for (int k = 0; k < K; ++k)
      if (v[k] >= 0) {
        const std::uint8_t i = intensity[k - (virtual_at >= 0 && k > virtual_at)];
        C[v[k]] = {i, i, i};
      }
  }

  n = weld_axis(image, row, g, n);
  n_vertices = n;

  // The pixel -> vertex map, without the virtual column.
  std::int32_t* pixel = vertex_of_pixel.data() + first_pixel;
  if (virtual_at < 0) {
    std::memcpy(pixel, v, sizeof(std::int32_t) * cols);
  } else {
    std::memcpy(pixel, v, sizeof(std::int32_t) * virtual_at);
    std::memcpy(pixel + virtual_at, v + virtual_at + 1, sizeof(std::int32_t) * (cols - virtual_at));
  }

  // Edges along the row (vectorized), edge_factor * dtheta per column pair precomputed.
  float* __restrict along = g.along.data();
  const float* __restrict kdt = k_dtheta.data();
  COMAP_VECTOR_LOOP
  for (int k = 0; k < E; ++k) {
    const float d2 = sq(x[k + 1] - x[k]) + sq(y[k + 1] - y[k]) + sq(z[k + 1] - z[k]);
    const float limit = kdt[k] * std::max(r[k], r[k + 1]) + margin;
    along[k] = (d2 <= limit * limit ? 1.0f : 0.0f) * ok[k] * ok[k + 1];
  }
  g.clear_normals();
}

// Vertex normal sums: top j is a corner of triangles 1 of quads j-1, j and 2 of j-1;
// bottom j of triangles 1 of j and 2 of quads j-1, j (q[0] and q[K] stay zero).
COMAP_ROW_STEP
void RowTriangulator::Impl::add_vertex_normals(Row& top, Row& bottom) {
  const float* __restrict p1x = q1x.data();
  const float* __restrict p1y = q1y.data();
  const float* __restrict p1z = q1z.data();
  const float* __restrict p2x = q2x.data();
  const float* __restrict p2y = q2y.data();
  const float* __restrict p2z = q2z.data();
  float* __restrict tnx = top.nx.data();
  float* __restrict tny = top.ny.data();
  float* __restrict tnz = top.nz.data();
  float* __restrict bnx = bottom.nx.data();
  float* __restrict bny = bottom.ny.data();
  float* __restrict bnz = bottom.nz.data();
  COMAP_VECTOR_LOOP
  for (int j = 0; j < K; ++j) {
    tnx[j] += p1x[j + 1] + p1x[j] + p2x[j];
    tny[j] += p1y[j + 1] + p1y[j] + p2y[j];
    tnz[j] += p1z[j + 1] + p1z[j] + p2z[j];
    bnx[j] += p1x[j + 1] + p2x[j + 1] + p2x[j];
    bny[j] += p1y[j + 1] + p2y[j + 1] + p2y[j];
    bnz[j] += p1z[j + 1] + p2z[j + 1] + p2z[j];
  }
}

// The kept triangles' indices, written unconditionally and kept by the masks m1, m2, in the
// order that faces the sensor.
COMAP_ROW_STEP
void RowTriangulator::Impl::emit_triangles(const Row& top, const Row& bottom, float phi_sign) {
  const float* sg = sign.data();
  const std::int32_t* tv = top.v.data();
  const std::int32_t* bv = bottom.v.data();
  std::array<std::uint32_t, 3>* o = out;
  for (int k = 0; k < E; ++k) {
    const std::uint32_t a = static_cast<std::uint32_t>(tv[k]),
                        b = static_cast<std::uint32_t>(tv[k + 1]);
    const std::uint32_t c = static_cast<std::uint32_t>(bv[k]),
                        d = static_cast<std::uint32_t>(bv[k + 1]);
    const bool flip = sg[k] * phi_sign < 0.0f;
    std::uint32_t* t = o->data();
    t[0] = a;
    t[1] = flip ? c : b;
    t[2] = flip ? b : c;
    o += m1[k] > 0.0f;
    t = o->data();
    t[0] = b;
    t[1] = flip ? c : d;
    t[2] = flip ? d : c;
    o += m2[k] > 0.0f;
  }
  out = o;
}

// The triangles between two rows: edge tests and face normals vectorized, then the vertex
// normal sums and the indices.
COMAP_ROW_KERNEL
void RowTriangulator::Impl::join(Row& top, Row& bottom, float pair_dphi) {
  // The continuity threshold (range/beam_grid.h) with edge_factor * alpha taken per column
  // pair (k_dtheta) or per row pair (k_dphi) before the range: one multiply less per edge.
  const float margin = edge_continuity(options).noise;
  const float abs_dphi = std::fabs(pair_dphi);
  const float k_dphi = options.edge_factor * abs_dphi;
  const float phi_sign = pair_dphi > 0.0f ? 1.0f : -1.0f;
  const float* __restrict tx = top.x.data();
  const float* __restrict ty = top.y.data();
  const float* __restrict tz = top.z.data();
  const float* __restrict tr = top.r.data();
  const float* __restrict bx = bottom.x.data();
  const float* __restrict by = bottom.y.data();
  const float* __restrict bz = bottom.z.data();
  const float* __restrict br = bottom.r.data();
  const float* __restrict tok = top.ok.data();
  const float* __restrict bok = bottom.ok.data();

  float* __restrict ac = across.data();
  COMAP_VECTOR_LOOP
  for (int k = 0; k < K; ++k) {
    const float d2 = sq(bx[k] - tx[k]) + sq(by[k] - ty[k]) + sq(bz[k] - tz[k]);
    const float limit = k_dphi * abs_sin[k] * std::max(tr[k], br[k]) + margin;
    ac[k] = (d2 <= limit * limit ? 1.0f : 0.0f) * tok[k] * bok[k];
  }

  const float* __restrict ta = top.along.data();
  const float* __restrict ba = bottom.along.data();
  const float* __restrict na = not_axis.data();
  const float* __restrict dt = dtheta.data();
  const float* __restrict ds = diag_sin.data();
  const float* __restrict sg = sign.data();
  float* __restrict o1 = m1.data();
  float* __restrict o2 = m2.data();
  float* __restrict a1x = q1x.data() + 1;
  float* __restrict a1y = q1y.data() + 1;
  float* __restrict a1z = q1z.data() + 1;
  float* __restrict a2x = q2x.data() + 1;
  float* __restrict a2y = q2y.data() + 1;
  float* __restrict a2z = q2z.data() + 1;
  const float k_edge = options.edge_factor;
  COMAP_VECTOR_LOOP
  for (int k = 0; k < E; ++k) {
    // The shared diagonal top k+1 -- bottom k.
    const float ex = bx[k] - tx[k + 1], ey = by[k] - ty[k + 1], ez = bz[k] - tz[k + 1];
    const float limit =
        k_edge * std::max(dt[k], ds[k] * abs_dphi) * std::max(tr[k + 1], br[k]) + margin;
    const float diagonal =
        (ex * ex + ey * ey + ez * ez <= limit * limit ? 1.0f : 0.0f) * tok[k + 1] * bok[k];
    const float keep1 = ta[k] * ac[k] * diagonal * na[k];
    const float keep2 = ba[k] * ac[k + 1] * diagonal * na[k + 1];
    o1[k] = keep1;
    o2[k] = keep2;
    const float s1 = sg[k] * phi_sign * keep1, s2 = sg[k] * phi_sign * keep2;
    // First triangle (top k, top k+1, bottom k): (t1 - t0) x (b0 - t0).
    const float ux = tx[k + 1] - tx[k], uy = ty[k + 1] - ty[k], uz = tz[k + 1] - tz[k];
    const float wx = bx[k] - tx[k], wy = by[k] - ty[k], wz = bz[k] - tz[k];
    a1x[k] = (uy * wz - uz * wy) * s1;
    a1y[k] = (uz * wx - ux * wz) * s1;
    a1z[k] = (ux * wy - uy * wx) * s1;
    // Second triangle (top k+1, bottom k+1, bottom k): (b1 - t1) x (b0 - t1).
    const float gx = bx[k + 1] - tx[k + 1], gy = by[k + 1] - ty[k + 1], gz = bz[k + 1] - tz[k + 1];
    a2x[k] = (gy * ez - gz * ey) * s2;
    a2y[k] = (gz * ex - gx * ez) * s2;
    a2z[k] = (gx * ey - gy * ex) * s2;
  }
  add_vertex_normals(top, bottom);
  emit_triangles(top, bottom, phi_sign);
}

// Unit normals of one row's vertices, facing the sensor (a vertex without triangles faces
// it too). Axis vertices collect sums from several rows and are finished last.
COMAP_ROW_KERNEL
void RowTriangulator::Impl::finish(Row& g) {
  float* __restrict nx = g.nx.data();
  float* __restrict ny = g.ny.data();
  float* __restrict nz = g.nz.data();
  const float* __restrict x = g.x.data();
  const float* __restrict y = g.y.data();
  const float* __restrict z = g.z.data();
  Eigen::Vector3f* N = mesh->normals.data();
  for (int k : axis_columns)
    if (g.v[k] >= 0) N[g.v[k]] += Eigen::Vector3f(nx[k], ny[k], nz[k]);
  // A vertex without triangles faces the sensor: the tiny -p term decides its direction and
  // is far below float precision for any real normal sum (areas >= 1e-12 m^2).
  float* __restrict scale = scratch.data();
  COMAP_VECTOR_LOOP
  for (int k = 0; k < K; ++k) {
    nx[k] -= 1e-15f * x[k];
    ny[k] -= 1e-15f * y[k];
    nz[k] -= 1e-15f * z[k];
    scale[k] = nx[k] * nx[k] + ny[k] * ny[k] + nz[k] * nz[k];
  }
  // Eigen's packet sqrt (std::sqrt keeps errno semantics, a branch that stops vectorizing).
  Eigen::Map<Eigen::ArrayXf> length(scale, K);
  length = length.max(1e-37f).sqrt();
  COMAP_VECTOR_LOOP
  for (int k = 0; k < K; ++k) {
    const float facing = nx[k] * x[k] + ny[k] * y[k] + nz[k] * z[k] > 0.0f ? -1.0f : 1.0f;
    const float f = facing / scale[k];
    nx[k] *= f;
    ny[k] *= f;
    nz[k] *= f;
  }
  for (int k = 0; k < K; ++k)
    if (g.v[k] >= 0 && !axis[k]) N[g.v[k]] = Eigen::Vector3f(nx[k], ny[k], nz[k]);
}

void RowTriangulator::Impl::run(const range::RangeImage& image, mesh::Mesh& out_mesh) {
  if (!image.is_consistent())
    throw std::invalid_argument("triangulate_rows: range image of " + std::to_string(image.rows) +
                                " x " + std::to_string(image.cols) + " is not consistent");
  prepare(image);
  mesh = &out_mesh;
  grey = !image.intensities.empty();
  const std::size_t cells = static_cast<std::size_t>(rows) * K;
  // Room for every vertex and candidate triangle plus one written past the last kept one;
  // cut to size at the end (growing again next time only initializes what was cut).
  mesh->vertices.resize(cells + 1);
  mesh->normals.resize(cells + 1);
  if (grey)
    mesh->colours.resize(cells + 1);
  else
    mesh->colours.clear();
  const std::size_t pairs = static_cast<std::size_t>(rows - 1) + (seam ? 1 : 0);
  mesh->triangles.resize(2 * pairs * static_cast<std::size_t>(std::max(E, 0)) + 2);
  out = mesh->triangles.data();
  n_vertices = 0;
  vertex_of_pixel.resize(static_cast<std::size_t>(rows) * cols);
  axis_vertices.clear();
  apices.clear();
  for (Run& run : runs) run = Run{-1, -2, 0.0f, 0};

  for (int row = 0; row < rows; ++row) {
    Row& current = slot[row & 1];
    make_row(image, row, current);
    if (row == 0) continue;
    Row& previous = slot[(row - 1) & 1];
    join(previous, current, dphi[row - 1]);
    if (row - 1 == 0 && seam)
      first = previous;  // row 0 meets the last row at the seam
    else
      finish(previous);
  }
  Row& last = slot[(rows - 1) & 1];
  if (seam) {
    // Row 0 read backwards: column k is column K-1-k, edge k is edge E-1-k.
    for (int k = 0; k < K; ++k) {
      const int m = K - 1 - k;
      mirror.x[k] = first.x[m];
      mirror.y[k] = first.y[m];
      mirror.z[k] = first.z[m];
      mirror.r[k] = first.r[m];
      mirror.ok[k] = first.ok[m];
      mirror.v[k] = first.v[m];
      if (k < E) mirror.along[k] = first.along[E - 1 - k];
    }
    mirror.clear_normals();
    join(last, mirror, seam_dphi);
    for (int k = 0; k < K; ++k) {
      first.nx[K - 1 - k] += mirror.nx[k];
      first.ny[K - 1 - k] += mirror.ny[k];
      first.nz[K - 1 - k] += mirror.nz[k];
    }
    finish(first);
  }
  finish(last);
  Eigen::Vector3f* N = mesh->normals.data();
  const Eigen::Vector3f* P = mesh->vertices.data();
  for (std::int32_t v : axis_vertices) {
    const float length = N[v].norm();
    N[v] = length > 0.0f ? Eigen::Vector3f(N[v] * ((N[v].dot(P[v]) > 0.0f ? -1.0f : 1.0f) / length))
                         : Eigen::Vector3f(-P[v].normalized());
  }

  mesh->vertices.resize(n_vertices);
  mesh->normals.resize(n_vertices);
  if (grey) mesh->colours.resize(n_vertices);
  mesh->triangles.resize(static_cast<std::size_t>(out - mesh->triangles.data()));
  mesh = nullptr;
}

RowTriangulator::RowTriangulator(const TriangulationOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
}
RowTriangulator::~RowTriangulator() = default;
RowTriangulator::RowTriangulator(RowTriangulator&&) noexcept = default;
RowTriangulator& RowTriangulator::operator=(RowTriangulator&&) noexcept = default;

void RowTriangulator::triangulate(const range::RangeImage& image, mesh::Mesh& mesh) {
  impl_->run(image, mesh);
}
const std::vector<std::int32_t>& RowTriangulator::vertex_of_pixel() const {
  return impl_->vertex_of_pixel;
}
const std::vector<VirtualApex>& RowTriangulator::virtual_apices() const { return impl_->apices; }
const TriangulationOptions& RowTriangulator::options() const { return impl_->options; }

mesh::Mesh triangulate_rows(const range::RangeImage& image, const TriangulationOptions& options) {
  mesh::Mesh mesh;
  RowTriangulator(options).triangulate(image, mesh);
  return mesh;
}

}  // namespace comap::range

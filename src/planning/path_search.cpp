#include "planning/path_search.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>
#include <unordered_map>
#include <vector>

namespace vigo {

AstarConfig AstarConfig::fromConfig(const ConfigNode& node) {
  AstarConfig c;
  if (!node.valid()) return c;
  node.expectKeys(
      {"max_nodes", "max_iterations", "search_margin_m", "min_height_m", "max_height_m"});
  c.max_nodes = node.getIntInRange("max_nodes", 16, 10000000, c.max_nodes);
  c.max_iterations = node.getIntInRange("max_iterations", 16, 10000000, c.max_iterations);
  c.search_margin_m = node.getNonNegative("search_margin_m", c.search_margin_m);
  c.min_height_m = node.getDouble("min_height_m", c.min_height_m);
  c.max_height_m = node.getDouble("max_height_m", c.max_height_m);
  if (c.max_height_m < c.min_height_m) node.fail("max_height_m must not be below min_height_m");
  return c;
}

namespace {

struct Cell {
  int x{0}, y{0}, z{0};
};

// 21 bits per axis, offset so that negative cell indices pack into a non-negative key.
std::int64_t packKey(const Cell& c) {
  constexpr std::int64_t kOff = 1 << 20;
  return ((c.x + kOff) << 42) | ((c.y + kOff) << 21) | (c.z + kOff);
}

double octile(int dx, int dy, int dz) {
  int a = std::abs(dx), b = std::abs(dy), c = std::abs(dz);
  if (a < b) std::swap(a, b);
  if (b < c) std::swap(b, c);
  if (a < b) std::swap(a, b);
  // a >= b >= c
  return (a - b) + std::sqrt(2.0) * (b - c) + std::sqrt(3.0) * c;
}

bool diagonalBlocked(const Vec3& a, const Vec3& b, const StaticMapView& map) {
  for (double f : {0.25, 0.5, 0.75})
    if (map.isInflatedOccupied(a + f * (b - a))) return true;
  return false;
}

struct Node {
  Cell cell;
  double g{0.0};
  int parent{-1};
  bool closed{false};
};

// The node of every cell a search has met. Over a search box of at most kMaxDenseCells cells
// a dense array, kept for the thread's lifetime and stamped with the search's generation so
// that it is never cleared; over a larger box a hash map. Both answer alike, so the search
// expands the same nodes in the same order either way.
class CellIndex {
 public:
  CellIndex(const Cell& lo, const Cell& hi) : lo_(lo) {
    nx_ = static_cast<std::int64_t>(hi.x - lo.x + 1);
    ny_ = static_cast<std::int64_t>(hi.y - lo.y + 1);
    const std::int64_t cells = nx_ * ny_ * static_cast<std::int64_t>(hi.z - lo.z + 1);
    dense_ = cells <= kMaxDenseCells;
    if (!dense_) return;
    Dense& d = dense();
    if (static_cast<std::int64_t>(d.stamp.size()) < cells) {
      d.stamp.resize(static_cast<std::size_t>(cells), 0);
      d.node.resize(static_cast<std::size_t>(cells), -1);
    }
    if (++d.generation == 0) {  // wrapped: no stamp may match an old search
      std::fill(d.stamp.begin(), d.stamp.end(), 0u);
      d.generation = 1;
    }
  }
  // The node index of `c` (inside the box), -1 if the search has not met it.
  int find(const Cell& c) const {
    if (!dense_) {
      const auto it = hashed_.find(packKey(c));
      return it == hashed_.end() ? -1 : it->second;
    }
    const Dense& d = dense();
    const std::size_t i = slot(c);
    return d.stamp[i] == d.generation ? d.node[i] : -1;
  }
  void insert(const Cell& c, int node) {
    if (!dense_) {
      hashed_.emplace(packKey(c), node);
      return;
    }
    Dense& d = dense();
    const std::size_t i = slot(c);
    d.stamp[i] = d.generation;
    d.node[i] = node;
  }

 private:
  static constexpr std::int64_t kMaxDenseCells = std::int64_t{1} << 22;  // 32 MiB of slots
  struct Dense {
    std::vector<std::uint32_t> stamp;
    std::vector<int> node;
    std::uint32_t generation{0};
  };
  static Dense& dense() {
    thread_local Dense d;
    return d;
  }
  std::size_t slot(const Cell& c) const {
    return static_cast<std::size_t>(
        (static_cast<std::int64_t>(c.z - lo_.z) * ny_ + (c.y - lo_.y)) * nx_ + (c.x - lo_.x));
  }
  Cell lo_;
  std::int64_t nx_{0}, ny_{0};
  bool dense_{false};
  std::unordered_map<std::int64_t, int> hashed_;
};

struct OpenEntry {
  double f;
  std::uint64_t order;  // insertion order: deterministic tie break
  int node;
  bool operator>(const OpenEntry& o) const { return f != o.f ? f > o.f : order > o.order; }
};

}  // namespace

AstarResult OccupancyAstar::search(const Vec3& start, const Vec3& goal,
                                   const StaticMapView& map) const {
  AstarResult result;
  const double res = map.resolution();
  if (!(res > 0.0)) {
    result.failure = "A*: map resolution is not positive";
    return result;
  }
  // Cells are counted from the start point, so the start is exactly a node.
  const Vec3 rel = (goal - start) / res;
  const Cell goal_cell{static_cast<int>(std::lround(rel.x())),
                       static_cast<int>(std::lround(rel.y())),
                       config_.planar ? 0 : static_cast<int>(std::lround(rel.z()))};
  const int margin = static_cast<int>(std::ceil(config_.search_margin_m / res));
  const int x_lo = std::min(0, goal_cell.x) - margin, x_hi = std::max(0, goal_cell.x) + margin;
  const int y_lo = std::min(0, goal_cell.y) - margin, y_hi = std::max(0, goal_cell.y) + margin;
  const int z_lo =
      config_.planar ? 0 : static_cast<int>(std::floor((config_.min_height_m - start.z()) / res));
  const int z_hi =
      config_.planar ? 0 : static_cast<int>(std::ceil((config_.max_height_m - start.z()) / res));
  constexpr int kMaxCells = (1 << 20) - 1;
  if (std::max({std::abs(x_lo), std::abs(x_hi), std::abs(y_lo), std::abs(y_hi), std::abs(z_lo),
                std::abs(z_hi)}) > kMaxCells) {
    result.failure = "A*: search box too large for the map resolution";
    return result;
  }
  auto cellPos = [&](const Cell& c) { return Vec3(start + res * Vec3(c.x, c.y, c.z)); };
  auto heuristic = [&](const Cell& c) {
    return res * (1.0 + 1e-4) * octile(goal_cell.x - c.x, goal_cell.y - c.y, goal_cell.z - c.z);
  };

  std::vector<Node> nodes;
  nodes.reserve(static_cast<std::size_t>(std::min(config_.max_nodes, 65536)));
  // The start (cell 0) is a node even where it lies outside the height band of the box.
  CellIndex index(Cell{std::min(x_lo, 0), std::min(y_lo, 0), std::min(z_lo, 0)},
                  Cell{std::max(x_hi, 0), std::max(y_hi, 0), std::max(z_hi, 0)});
  std::priority_queue<OpenEntry, std::vector<OpenEntry>, std::greater<OpenEntry>> open;
  std::uint64_t order = 0;

  nodes.push_back(Node{Cell{0, 0, 0}, 0.0, -1, false});
  index.insert(nodes[0].cell, 0);
  open.push(OpenEntry{heuristic(nodes[0].cell), order++, 0});

  int found = -1;
  while (!open.empty()) {
    if (result.iterations >= config_.max_iterations) {
      result.failure = "A*: iteration bound reached";
      break;
    }
    const OpenEntry top = open.top();
    open.pop();
    Node& cur_ref = nodes[static_cast<std::size_t>(top.node)];
    if (cur_ref.closed) continue;
    cur_ref.closed = true;
    ++result.iterations;
    const Cell cur = cur_ref.cell;
    const double cur_g = cur_ref.g;
    if (std::max({std::abs(cur.x - goal_cell.x), std::abs(cur.y - goal_cell.y),
                  std::abs(cur.z - goal_cell.z)}) <= 1) {
      found = top.node;
      break;
    }
    bool out_of_nodes = false;
    for (int dz = -1; dz <= 1 && !out_of_nodes; ++dz) {
      if (config_.planar && dz != 0) continue;
      for (int dy = -1; dy <= 1 && !out_of_nodes; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const Cell nb{cur.x + dx, cur.y + dy, cur.z + dz};
          if (nb.x < x_lo || nb.x > x_hi || nb.y < y_lo || nb.y > y_hi || nb.z < z_lo ||
              nb.z > z_hi)
            continue;
          const int axes = dx * dx + dy * dy + dz * dz;
          const double g = cur_g + res * std::sqrt(static_cast<double>(axes));
          const int known = index.find(nb);
          if (known >= 0 && (nodes[static_cast<std::size_t>(known)].closed ||
                             g >= nodes[static_cast<std::size_t>(known)].g))
            continue;
          // A diagonal move between two free nodes can still cut the corner of an occupied
          // voxel; sample its interior so that the detour is free everywhere, not only at
          // its nodes.
          if (axes > 1 && diagonalBlocked(cellPos(cur), cellPos(nb), map)) continue;
          if (known >= 0) {
            Node& n = nodes[static_cast<std::size_t>(known)];
            n.g = g;
            n.parent = top.node;
            open.push(OpenEntry{g + heuristic(nb), order++, known});
            continue;
          }
          if (map.isInflatedOccupied(cellPos(nb))) {
            // Remember blocked cells as closed so the map is asked once per cell.
            index.insert(nb, static_cast<int>(nodes.size()));
            nodes.push_back(Node{nb, 0.0, -1, true});
          } else {
            index.insert(nb, static_cast<int>(nodes.size()));
            nodes.push_back(Node{nb, g, top.node, false});
            open.push(OpenEntry{g + heuristic(nb), order++, static_cast<int>(nodes.size()) - 1});
          }
          if (static_cast<int>(nodes.size()) >= config_.max_nodes) {
            out_of_nodes = true;
            break;
          }
        }
      }
    }
    if (out_of_nodes) {
      result.failure = "A*: node bound reached";
      break;
    }
  }
  result.nodes = static_cast<int>(nodes.size());
  if (found < 0) {
    if (result.failure.empty()) result.failure = "A*: no path in the search box";
    return result;
  }
  // Walk back from the reached node; the parent chain has at most result.nodes links.
  std::vector<Vec3> rev;
  rev.push_back(goal);
  int steps = 0;
  for (int n = found; n > 0 && steps <= result.nodes;
       n = nodes[static_cast<std::size_t>(n)].parent, ++steps)
    rev.push_back(cellPos(nodes[static_cast<std::size_t>(n)].cell));
  rev.push_back(start);
  result.path.assign(rev.rbegin(), rev.rend());
  result.ok = true;
  result.failure.clear();
  return result;
}

namespace {
// Line of sight sampled at a quarter of the resolution: the map's own line test samples at
// the resolution and can cut the corner of an inflated voxel, which would put guide
// points inside the inflation.
bool lineBlocked(const Vec3& a, const Vec3& b, const StaticMapView& map) {
  const double step = 0.25 * map.resolution();
  const int n = std::clamp(static_cast<int>(std::ceil((b - a).norm() / step)), 1, 100000);
  for (int i = 0; i <= n; ++i)
    if (map.isInflatedOccupied(a + (b - a) * (static_cast<double>(i) / n))) return true;
  return false;
}
}  // namespace

std::vector<Vec3> shortcutPath(const std::vector<Vec3>& path, const StaticMapView& map) {
  if (path.size() <= 2) return path;
  std::vector<Vec3> out;
  out.push_back(path.front());
  std::size_t anchor = 0;
  std::size_t i = 1;
  // Each step either advances i or moves the anchor forward: at most 2 n line checks.
  while (i < path.size()) {
    if (i == anchor + 1 || !lineBlocked(path[anchor], path[i], map)) {
      ++i;
      continue;
    }
    anchor = i - 1;
    out.push_back(path[anchor]);
  }
  out.push_back(path.back());
  return out;
}

bool ClearanceMapView::isInflatedOccupied(const Vec3& p) const {
  if (base_.isInflatedOccupied(p)) return true;
  const double d = clearance_ * M_SQRT1_2;
  static constexpr int kDirs[8][2] = {{1, 0}, {-1, 0}, {0, 1},  {0, -1},
                                      {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
  for (const auto& k : kDirs) {
    const double s = (k[0] != 0 && k[1] != 0) ? d : clearance_;
    if (base_.isInflatedOccupied(p + Vec3(k[0] * s, k[1] * s, 0.0))) return true;
  }
  return false;
}

}  // namespace vigo

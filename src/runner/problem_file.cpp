#include "runner/problem_file.h"

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace vigo {

static_assert(std::endian::native == std::endian::little,
              "problem files are written little-endian");

namespace {

constexpr char kMagic[8] = {'V', 'I', 'G', 'O', 'P', 'R', 'O', 'B'};
constexpr std::uint32_t kVersion = 1;
// Bounds that no sane recording exceeds; beyond them the file is corrupt.
constexpr std::uint32_t kMaxProblems = 1u << 20;
constexpr std::uint32_t kMaxString = 1u << 16;
constexpr std::uint32_t kMaxObstacles = 1u << 12;
constexpr std::uint32_t kMaxControlPoints = 1u << 16;
// As OccupancyMap::kMaxVoxels: a snapshot copies one occupancy map.
constexpr std::int64_t kMaxVoxels = std::int64_t{1} << 25;
// The fewest bytes one problem takes (no obstacles, no control points, a map of one run), and
// one run of the map: counts read from a file are checked against the bytes left before
// anything is allocated for them.
constexpr std::size_t kMinProblemBytes = 190;
constexpr std::size_t kMapRunBytes = 5;

class Writer {
 public:
  template <typename T>
  void pod(const T& v) {
    const char* p = reinterpret_cast<const char*>(&v);
    buf_.insert(buf_.end(), p, p + sizeof(T));
  }
  void vec(const Vec3& v) { pod(v.x()), pod(v.y()), pod(v.z()); }
  void str(const std::string& s) {
    pod(static_cast<std::uint32_t>(s.size()));
    buf_.insert(buf_.end(), s.begin(), s.end());
  }
  const std::vector<char>& bytes() const { return buf_; }

 private:
  std::vector<char> buf_;
};

class Reader {
 public:
  // `finite_only`: a non-finite number is an error (files); between processes every value
  // passes as it is.
  Reader(std::string path, std::vector<char> bytes, bool finite_only = true)
      : path_(std::move(path)), buf_(std::move(bytes)), finite_only_(finite_only) {}
  template <typename T>
  T pod(const char* what) {
    if (pos_ + sizeof(T) > buf_.size()) fail(std::string("truncated while reading ") + what);
    T v;
    std::memcpy(&v, buf_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  double num(const char* what) {
    const double v = pod<double>(what);
    if (finite_only_ && !std::isfinite(v)) fail(std::string("non-finite ") + what);
    return v;
  }
  Vec3 vec(const char* what) {
    const double x = num(what), y = num(what), z = num(what);
    return Vec3(x, y, z);
  }
  std::string str(const char* what) {
    const auto n = pod<std::uint32_t>(what);
    if (n > kMaxString || pos_ + n > buf_.size()) fail(std::string("bad length of ") + what);
    std::string s(buf_.data() + pos_, n);
    pos_ += n;
    return s;
  }
  bool atEnd() const { return pos_ == buf_.size(); }
  std::size_t left() const { return buf_.size() - pos_; }
  [[noreturn]] void fail(const std::string& why) const {
    std::ostringstream m;
    m << path_ << ": not a valid problem file (" << why;
    if (problem_ >= 0) m << ", problem " << problem_;
    m << ", byte " << pos_ << ")";
    throw std::invalid_argument(m.str());
  }
  void setProblem(int k) { problem_ = k; }

 private:
  std::string path_;
  std::vector<char> buf_;
  std::size_t pos_{0};
  int problem_{-1};
  bool finite_only_{true};
};

void writeMap(Writer& w, const MapSnapshot& m) {
  w.vec(m.origin());
  w.pod(m.resolution());
  for (int k = 0; k < 3; ++k) w.pod(static_cast<std::int32_t>(m.dims()[k]));
  // Runs of equal flag bytes: (length, value) pairs; most of a map is long free or unknown runs.
  std::vector<std::pair<std::uint32_t, std::uint8_t>> runs;
  for (std::uint8_t f : m.flags()) {
    if (!runs.empty() && runs.back().second == f &&
        runs.back().first < std::numeric_limits<std::uint32_t>::max())
      ++runs.back().first;
    else
      runs.emplace_back(1, f);
  }
  w.pod(static_cast<std::uint64_t>(runs.size()));
  for (const auto& [len, f] : runs) w.pod(len), w.pod(f);
}

MapSnapshot readMap(Reader& r) {
  const Vec3 origin = r.vec("map origin");
  const double res = r.num("map resolution");
  if (!(res >= 0.01 && res <= 10.0)) r.fail("map resolution must be in [0.01, 10] m");
  Eigen::Vector3i dims;
  std::int64_t voxels = 1;
  for (int k = 0; k < 3; ++k) {
    dims[k] = r.pod<std::int32_t>("map size");
    if (dims[k] <= 0) r.fail("map size must be positive");
    voxels *= dims[k];
    if (voxels > kMaxVoxels) r.fail("map too large");
  }
  const auto n_runs = r.pod<std::uint64_t>("map run count");
  if (n_runs > static_cast<std::uint64_t>(voxels)) r.fail("more map runs than voxels");
  if (n_runs > r.left() / kMapRunBytes) r.fail("truncated: fewer bytes than map runs");
  std::vector<std::uint8_t> flags;
  flags.reserve(static_cast<std::size_t>(voxels));
  for (std::uint64_t i = 0; i < n_runs; ++i) {
    const auto len = r.pod<std::uint32_t>("map run");
    const auto f = r.pod<std::uint8_t>("map run");
    if (f > 7) r.fail("unknown voxel flags");
    if (len == 0 || flags.size() + len > static_cast<std::size_t>(voxels))
      r.fail("map runs exceed the grid");
    flags.insert(flags.end(), len, f);
  }
  if (flags.size() != static_cast<std::size_t>(voxels)) r.fail("map runs do not fill the grid");
  return MapSnapshot(origin, res, dims, std::move(flags));
}

void writeProblem(Writer& w, const RecordedProblem& p) {
  w.str(p.env);
  w.pod(static_cast<std::int32_t>(p.run));
  w.pod(static_cast<std::int32_t>(p.goal_index));
  w.pod(p.time_s);
  w.vec(p.start.position), w.vec(p.start.velocity), w.vec(p.start.acceleration);
  w.pod(p.start_yaw);
  w.vec(p.goal);
  w.pod(static_cast<std::uint32_t>(p.obstacles.size()));
  for (const DynamicObstacle& o : p.obstacles) {
    w.pod(static_cast<std::int32_t>(o.id));
    w.vec(o.position), w.vec(o.velocity), w.vec(o.size);
  }
  w.pod(static_cast<std::uint8_t>(p.recorded_success ? 1 : 0));
  w.pod(static_cast<std::uint32_t>(p.recorded_control_points.cols()));
  for (Eigen::Index i = 0; i < p.recorded_control_points.cols(); ++i)
    w.vec(p.recorded_control_points.col(i));
  writeMap(w, p.map);
}

RecordedProblem readProblem(Reader& r) {
  RecordedProblem p;
  p.env = r.str("environment name");
  p.run = r.pod<std::int32_t>("run");
  p.goal_index = r.pod<std::int32_t>("goal index");
  p.time_s = r.num("time");
  p.start.position = r.vec("start position");
  p.start.velocity = r.vec("start velocity");
  p.start.acceleration = r.vec("start acceleration");
  p.start_yaw = r.num("start yaw");
  p.goal = r.vec("goal");
  const auto n_obs = r.pod<std::uint32_t>("obstacle count");
  if (n_obs > kMaxObstacles) r.fail("implausible obstacle count");
  for (std::uint32_t i = 0; i < n_obs; ++i) {
    DynamicObstacle o;
    o.id = r.pod<std::int32_t>("obstacle id");
    o.position = r.vec("obstacle position");
    o.velocity = r.vec("obstacle velocity");
    o.size = r.vec("obstacle size");
    p.obstacles.push_back(o);
  }
  const auto ok = r.pod<std::uint8_t>("recorded success");
  if (ok > 1) r.fail("recorded success must be 0 or 1");
  p.recorded_success = ok == 1;
  const auto n_cp = r.pod<std::uint32_t>("control point count");
  if (n_cp > kMaxControlPoints) r.fail("implausible control point count");
  p.recorded_control_points.resize(3, n_cp);
  for (std::uint32_t i = 0; i < n_cp; ++i)
    p.recorded_control_points.col(i) = r.vec("control point");
  p.map = readMap(r);
  return p;
}

}  // namespace

void writeProblemSet(const std::string& path, const ProblemSet& set) {
  Writer w;
  for (char c : kMagic) w.pod(c);
  w.pod(kVersion);
  w.str(set.description);
  w.pod(static_cast<std::uint32_t>(set.problems.size()));
  for (const RecordedProblem& p : set.problems) writeProblem(w, p);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw std::invalid_argument(path + ": cannot write (is the directory there and writable?)");
    out.write(w.bytes().data(), static_cast<std::streamsize>(w.bytes().size()));
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::invalid_argument(path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::invalid_argument(path + ": cannot replace the file");
  }
}

std::string encodeProblems(const std::vector<RecordedProblem>& problems) {
  Writer w;
  w.pod(static_cast<std::uint64_t>(problems.size()));
  for (const RecordedProblem& p : problems) writeProblem(w, p);
  return std::string(w.bytes().data(), w.bytes().size());
}

std::vector<RecordedProblem> decodeProblems(const std::string& bytes) {
  Reader r("recorded problems from a worker process", std::vector<char>(bytes.begin(), bytes.end()),
           false);
  const auto count = r.pod<std::uint64_t>("problem count");
  if (count > r.left() / kMinProblemBytes) r.fail("truncated: fewer bytes than problems");
  std::vector<RecordedProblem> problems;
  problems.reserve(static_cast<std::size_t>(count));
  for (std::uint64_t k = 0; k < count; ++k) {
    r.setProblem(static_cast<int>(k));
    problems.push_back(readProblem(r));
  }
  r.setProblem(-1);
  if (!r.atEnd()) r.fail("trailing bytes after the last problem");
  return problems;
}

ProblemSet readProblemSet(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::invalid_argument(
        path + ": cannot open problem file (make one with `vigo record-problems`)");
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Reader r(path, std::move(bytes));
  for (char c : kMagic)
    if (r.pod<char>("magic") != c) r.fail("wrong magic; not written by `vigo record-problems`");
  const auto version = r.pod<std::uint32_t>("version");
  if (version != kVersion)
    r.fail("version " + std::to_string(version) + ", expected " + std::to_string(kVersion));
  ProblemSet set;
  set.description = r.str("description");
  const auto count = r.pod<std::uint32_t>("problem count");
  if (count > kMaxProblems) r.fail("implausible problem count");
  if (count > r.left() / kMinProblemBytes) r.fail("truncated: fewer bytes than problems");
  set.problems.reserve(count);
  for (std::uint32_t k = 0; k < count; ++k) {
    r.setProblem(static_cast<int>(k));
    RecordedProblem p = readProblem(r);
    set.problems.push_back(std::move(p));
  }
  r.setProblem(-1);
  if (!r.atEnd()) r.fail("trailing bytes after the last problem");
  return set;
}

}  // namespace vigo

// Pictures of an episode: the top-down map shows what was flown and is byte-for-byte
// deterministic; the video has one frame per depth frame at the requested size.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "planning/vigo_planner.h"
#include "runner/episode_runner.h"
#include "viz/episode_map.h"
#include "viz/episode_video.h"

namespace vigo {

namespace {
namespace fs = std::filesystem;
const std::string kData = std::string(VIGO_SOURCE_DIR) + "/tests/data/";
const std::string kConfigs = std::string(VIGO_SOURCE_DIR) + "/configs";

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::path(VIGO_BINARY_DIR) / "test_tmp" / ("pictures_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<unsigned char> readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct FlownEpisode {
  EpisodeResult result;
  EpisodeTrace trace;
  std::vector<MovingObstacle> movers;
};

// The movers as EpisodeRunner makes them, recomputed from the suite (no on_view needed).
FlownEpisode fly(const SuiteSpec& suite, const std::string& env, const std::string& method, int run,
                 int goal) {
  const EpisodeRunner runner(suite, kConfigs);
  FlownEpisode e;
  EpisodeOptions opt;
  opt.trace = &e.trace;
  e.result = runner.run(env, method, run, goal, opt);
  const EnvironmentSpec& spec = suite.environment(env);
  e.movers =
      instantiateMovingObstacles(spec, runSeed(suite.seed, env, run), spec.goals[goal - 1],
                                 suite.episode.start_clearance_m, suite.episode.time_limit_s);
  return e;
}

int colourDistance(const cv::Vec3b& a, const cv::Vec3b& b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}
}  // namespace

TEST(EpisodeMap, ShowsTheFlownTrajectoryInItsSpeedColour) {
  const SuiteSpec s = loadSuite(kData + "tiny_suite.yaml");
  const FlownEpisode e = fly(s, "course", "straight", 0, 2);
  ASSERT_EQ(e.result.outcome, Outcome::Success);
  ASSERT_GT(e.trace.samples.size(), 100u);
  MapStyle style;
  style.speed_max_mps = 2.0;
  const EnvironmentSpec& env = s.environment("course");
  const EpisodeMapRenderer renderer(env, style);
  const cv::Mat img = renderer.render(e.movers, e.trace, e.result);

  // Fixed scale: 40 px/m over the bounds (14 x 12 m) plus 0.5 m margins, caption and colour bar.
  EXPECT_EQ(img.cols, 15 * 40 + EpisodeMapRenderer::kColourBarWidthPx);
  EXPECT_EQ(img.rows, 13 * 40 + EpisodeMapRenderer::kCaptionHeightPx);
  EXPECT_EQ(img.size(), renderer.size());

  // Trace samples away from the start and goal markers carry the colour of their speed.
  const std::size_t n = e.trace.samples.size();
  int checked = 0;
  for (std::size_t i = n / 5; i < 4 * n / 5; i += n / 10) {
    const TraceSample& t = e.trace.samples[i];
    const cv::Point2d p = renderer.toPixel(t.position.x(), t.position.y());
    const cv::Vec3b got =
        img.at<cv::Vec3b>(static_cast<int>(std::lround(p.y)), static_cast<int>(std::lround(p.x)));
    const cv::Vec3b want = speedColour(t.velocity.norm(), style.speed_max_mps);
    EXPECT_LT(colourDistance(got, want), 60)
        << "sample " << i << " at " << p << ": " << got << " vs " << want;
    EXPECT_NE(got, cv::Vec3b(255, 255, 255));
    ++checked;
  }
  EXPECT_GE(checked, 5);

  // The wall in the middle of the course is a filled grey box; a corner of the bounds is white.
  const cv::Point2d wall = renderer.toPixel(4.0, 0.0);
  EXPECT_EQ(img.at<cv::Vec3b>(static_cast<int>(wall.y), static_cast<int>(wall.x)),
            cv::Vec3b(150, 150, 150));
  const cv::Point2d corner = renderer.toPixel(11.6, -5.6);
  EXPECT_EQ(img.at<cv::Vec3b>(static_cast<int>(corner.y), static_cast<int>(corner.x)),
            cv::Vec3b(255, 255, 255));
}

TEST(EpisodeMap, ACollisionIsMarkedWithARedCross) {
  const SuiteSpec s = loadSuite(kData + "tiny_suite.yaml");
  const FlownEpisode e = fly(s, "course", "straight", 0, 1);
  ASSERT_EQ(e.result.outcome, Outcome::Collision);
  const EpisodeMapRenderer renderer(s.environment("course"));
  const cv::Mat img = renderer.render(e.movers, e.trace, e.result);
  const Vec3 last = e.trace.samples.back().position;
  const cv::Point2d c = renderer.toPixel(last.x(), last.y());
  int red = 0;
  for (int dy = -9; dy <= 9; ++dy)
    for (int dx = -9; dx <= 9; ++dx) {
      const cv::Vec3b p = img.at<cv::Vec3b>(static_cast<int>(c.y) + dy, static_cast<int>(c.x) + dx);
      red += (p[2] > 180 && p[1] < 60 && p[0] < 60) ? 1 : 0;
    }
  EXPECT_GT(red, 20);
}

TEST(EpisodeMap, SameEpisodeSameBytes) {
  const SuiteSpec s = loadSuite(kData + "tiny_suite.yaml");
  const fs::path dir = tempDir("determinism");
  const FlownEpisode a = fly(s, "course", "straight", 1, 2);
  const FlownEpisode b = fly(s, "course", "straight", 1, 2);
  writeEpisodeMap(s.environment("course"), a.movers, a.trace, a.result, (dir / "a.png").string());
  writeEpisodeMap(s.environment("course"), b.movers, b.trace, b.result, (dir / "b.png").string());
  const auto bytes_a = readBytes(dir / "a.png");
  ASSERT_GT(bytes_a.size(), 1000u);
  EXPECT_EQ(bytes_a, readBytes(dir / "b.png"));
  const cv::Mat back = cv::imread((dir / "a.png").string());
  EXPECT_EQ(back.size(), EpisodeMapRenderer(s.environment("course")).size());
  EXPECT_THROW(writeEpisodeMap(s.environment("course"), a.movers, a.trace, a.result,
                               (dir / "no/such/dir.png").string()),
               PictureError);
}

TEST(EpisodeVideo, OneFramePerDepthFrameAtTheRequestedSize) {
  const SuiteSpec s = loadSuite(kData + "tiny_suite.yaml");
  const fs::path file = tempDir("video") / "episode.mp4";
  VideoStyle style;
  style.title = "course | straight | run 0 | goal 2";
  EpisodeVideoWriter video(style);
  video.open(file.string(), 1280, 480);
  int views = 0;
  EpisodeOptions opt;
  opt.on_view = [&](const DepthFrame& f, World& w, const Perception& p, const Planner& pl) {
    ++views;
    video.addFrame(f, w, p, pl);
  };
  const EpisodeResult r = EpisodeRunner(s, kConfigs).run("course", "straight", 0, 2, opt);
  video.close();
  EXPECT_EQ(video.framesWritten(), views);
  EXPECT_NEAR(views, r.timings.frames, 1);
  EXPECT_GT(views, 100);

  cv::VideoCapture cap(file.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_WIDTH), 1280);
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_HEIGHT), 480);
  EXPECT_NEAR(cap.get(cv::CAP_PROP_FPS), 30.0, 0.01);
  int read = 0;
  cv::Mat img, first;
  while (cap.read(img)) {
    if (read == 0) first = img.clone();
    ++read;
  }
  EXPECT_EQ(read, views);
  // The chase view shows the world (not a black screen) and so does the depth half.
  ASSERT_FALSE(first.empty());
  EXPECT_GT(cv::mean(first(cv::Rect(0, 0, 640, 480)))[1], 20.0);
  EXPECT_GT(cv::mean(first(cv::Rect(640, 0, 640, 480)))[0] +
                cv::mean(first(cv::Rect(640, 0, 640, 480)))[2],
            20.0);
}

TEST(EpisodeVideo, DrawsViGOsTrajectoryAndGuidePoints) {
  const SuiteSpec s = loadSuite(kData + "tiny_suite.yaml");
  const fs::path file = tempDir("video_vigo") / "vigo.mp4";
  VideoStyle style;
  style.max_frames = 40;
  EpisodeVideoWriter video(style);
  video.open(file.string(), 960, 360);
  struct Enough {};
  int views = 0;
  bool saw_guides = false, saw_trajectory = false;
  EpisodeOptions opt;
  opt.on_view = [&](const DepthFrame& f, World& w, const Perception& p, const Planner& pl) {
    video.addFrame(f, w, p, pl);
    saw_trajectory |= !pl.currentTrajectory().empty();
    saw_guides |= !pl.diagnostics().guides.empty();
    if (++views >= 60) throw Enough{};  // enough of this episode for the test
  };
  try {
    EpisodeRunner(s, kConfigs).run("course", "vigo", 0, 1, opt);
  } catch (const Enough&) {
  }
  video.close();
  EXPECT_EQ(video.framesWritten(), 40);
  EXPECT_TRUE(saw_trajectory);
  EXPECT_TRUE(saw_guides);
  cv::VideoCapture cap(file.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_WIDTH), 960);
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_HEIGHT), 360);
  int read = 0;
  cv::Mat img;
  while (cap.read(img)) ++read;
  EXPECT_EQ(read, 40);
}

TEST(EpisodeVideo, BadFilesAndSizesAreNamedErrors) {
  EpisodeVideoWriter video;
  try {
    video.open("/no/such/dir/episode.mp4");
    FAIL() << "expected a PictureError";
  } catch (const PictureError& e) {
    EXPECT_EQ(e.file(), "/no/such/dir/episode.mp4");
    EXPECT_NE(std::string(e.what()).find("/no/such/dir/episode.mp4"), std::string::npos);
  }
  EXPECT_THROW(video.open((tempDir("odd") / "odd.mp4").string(), 641, 480), PictureError);
  EXPECT_FALSE(video.isOpen());
}

}  // namespace vigo

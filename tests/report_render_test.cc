// diagctl evaluate --report and a plot, checked as a person would see them: rendered by
// headless Chromium to PNG screenshots that must not be blank, and the page's elements
// (confusion matrix, one image per figure, each image's file present). Chromium is required
// in CI (CI=true); elsewhere, without it, the rendering test is skipped, saying so.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <vector>

#include "tests/png_pixels.h"
#include "tests/test_build_server.h"

namespace bdx::testing {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The chromium binary, or "" when none is installed.
std::string FindChromium() {
  for (const char* candidate : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
    if (fs::exists(candidate)) return candidate;
  }
  return "";
}

class ReportRenderTest : public TestBuildServerTest {
 protected:
  // A manifest of four simulated recordings (one per class), evaluated with --report.
  static void SetUpTestSuite() {
    TestBuildServerTest::SetUpTestSuite();
    if (HasFatalFailure()) return;
    std::ofstream manifest(dir_->File("MANIFEST.tsv"));
    manifest << "file\tcwru_number\tlocation\touter_position\tdiameter_mm\tdepth_mm\tload_hp\trpm"
                "\tsample_rate_hz\tde_variable\tde_samples\tsha256\n";
    const struct {
      const char* file;
      const char* label;
      Location location;
      double width_mm;
    } rows[] = {{"healthy <b>&.csv", "normal", Location::kNone, 0},
                {"inner.csv", "inner", Location::kInnerRace, 0.3},
                {"outer.csv", "outer", Location::kOuterRace, 0.3},
                {"ball.csv", "ball", Location::kBall, 0.5}};
    uint64_t seed = 11;
    for (const auto& row : rows) {
      WriteCsv(row.file, row.location, row.width_mm, 1.0, seed++);
      manifest << row.file << "\t0\t" << row.label << "\t\t" << row.width_mm
               << "\t0\t0\t1797\t12000\tX\t12000\t" << std::string(64, '0') << "\n";
    }
    manifest.close();
    report_ = new std::string(dir_->File("report"));
    evaluate_ = new CommandResult(Diagctl(
        {"evaluate", dir_->File("MANIFEST.tsv"), "--window-s", "0.5", "--report", *report_}));
  }
  static void TearDownTestSuite() {
    delete report_;
    delete evaluate_;
    TestBuildServerTest::TearDownTestSuite();
  }

  struct Shot {
    std::string url, png;
    int width, height;
  };
  // Takes every screenshot at once, one Chromium (with a profile of its own) each: false with
  // the first failure's stderr.
  static bool Screenshots(const std::string& chromium, const std::vector<Shot>& shots,
                          std::string* why) {
    std::vector<pid_t> pids;
    for (size_t i = 0; i < shots.size(); ++i) {
      const Shot& s = shots[i];
      const std::string profile = dir_->File("chromium-" + std::to_string(i));
      pids.push_back(SpawnProcess(
          "/usr/bin/env",
          {"HOME=" + profile, "/usr/bin/timeout", "60", chromium, "--headless", "--no-sandbox",
           "--disable-gpu", "--hide-scrollbars", "--user-data-dir=" + profile,
           "--screenshot=" + s.png,
           "--window-size=" + std::to_string(s.width) + "," + std::to_string(s.height), s.url},
          profile + ".out", profile + ".err"));
    }
    bool ok = true;
    for (size_t i = 0; i < pids.size(); ++i) {
      int status = -1;
      const bool exited = pids[i] > 0 && waitpid(pids[i], &status, 0) == pids[i] &&
                          WIFEXITED(status) && WEXITSTATUS(status) == 0;
      if (ok && (!exited || !fs::exists(shots[i].png))) {
        *why = shots[i].url + ": " + ReadAll(dir_->File("chromium-" + std::to_string(i) + ".err"));
        ok = false;
      }
    }
    return ok;
  }

  static void ExpectVisible(const std::string& png, double min_fraction) {
    PngImage image;
    std::string error;
    ASSERT_TRUE(ReadPng(png, &image, &error)) << error;
    EXPECT_GE(image.width, 600) << png;
    const double fraction = NonBackgroundFraction(image);
    EXPECT_GT(fraction, min_fraction) << png << ": the page rendered (almost) blank";
  }

  static inline std::string* report_ = nullptr;
  static inline CommandResult* evaluate_ = nullptr;
};

// The check below can fail: a blank page scores 0, one line on it more.
TEST(PngCheck, BlankImageIsBlankAndALineIsNot) {
  PngImage image;
  image.width = 200;
  image.height = 100;
  image.rgb.assign(200 * 100 * 3, 255);
  TempDir dir;
  PngImage back;
  std::string error;
  ASSERT_TRUE(WritePng(dir.File("blank.png"), image));
  ASSERT_TRUE(ReadPng(dir.File("blank.png"), &back, &error)) << error;
  EXPECT_EQ(back.rgb, image.rgb);
  EXPECT_EQ(NonBackgroundFraction(back), 0.0);
  for (int x = 0; x < 200; ++x) image.rgb[3 * (50 * 200 + x)] = 0;  // a cyan line
  ASSERT_TRUE(WritePng(dir.File("line.png"), image));
  ASSERT_TRUE(ReadPng(dir.File("line.png"), &back, &error)) << error;
  EXPECT_DOUBLE_EQ(NonBackgroundFraction(back), 0.01);
  EXPECT_FALSE(ReadPng(dir.File("missing.png"), &back, &error));
}

TEST_F(ReportRenderTest, ReportHasTheConfusionMatrixAndAnImageForEveryFigure) {
  ASSERT_EQ(evaluate_->exit_code, 0) << evaluate_->err << evaluate_->out;
  const std::string html = ReadAll(*report_ + "/index.html");
  ASSERT_FALSE(html.empty());
  EXPECT_NE(html.find("<table id=\"confusion\">"), std::string::npos);
  EXPECT_NE(html.find("<table id=\"accuracy\">"), std::string::npos);
  EXPECT_NE(html.find("<table id=\"files\">"), std::string::npos);
  // The manifest's file name is escaped, never markup.
  EXPECT_NE(html.find("healthy &lt;b&gt;&amp;.csv"), std::string::npos);
  EXPECT_EQ(html.find("<b>"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos) << "the report must not need the network";
  std::set<std::string> images;
  const std::regex img("<img[^>]* src=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), img); it != std::sregex_iterator();
       ++it) {
    images.insert((*it)[1]);
  }
  // The width scatter and three figures for each of the four files.
  EXPECT_EQ(images.size(), 13u);
  EXPECT_TRUE(images.count("width_scatter.png"));
  EXPECT_TRUE(images.count("plots/outer-envelope.png"));
  for (const std::string& src : images) {
    EXPECT_FALSE(src.starts_with("/")) << src << ": links must be relative";
    EXPECT_TRUE(fs::exists(fs::path(*report_) / src)) << src;
  }
}

TEST_F(ReportRenderTest, ChromiumRendersTheReportAndAPlotVisibly) {
  const std::string chromium = FindChromium();
  if (chromium.empty()) {
    const char* ci = std::getenv("CI");
    ASSERT_FALSE(ci != nullptr && std::string(ci) == "true")
        << "CI=true but chromium is not installed (deploy/install-deps.sh installs it)";
    GTEST_SKIP() << "chromium is not installed: the rendering check is skipped (CI runs it)";
  }
  ASSERT_EQ(evaluate_->exit_code, 0) << evaluate_->err;
  // And one plot as its SVG (PLplot's svg device: 960 × 540 pt = 1280 × 720 px).
  const std::string csv = WriteCsv("render.csv", Location::kInnerRace, 0.3, 0.5, 21);
  const CommandResult plot =
      Diagctl({"diagnose", csv, "--fs", "12000", "--rpm", "1797", "--plot", dir_->File("svg")});
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  const std::string page = dir_->File("report.png"), figure = dir_->File("plot.png");
  std::string why;
  ASSERT_TRUE(Screenshots(chromium,
                          {{"file://" + *report_ + "/index.html", page, 1200, 1600},
                           {"file://" + dir_->File("svg/render-envelope.svg"), figure, 1300, 760}},
                          &why))
      << why;
  ExpectVisible(page, 0.03);
  ExpectVisible(figure, 0.01);
}

}  // namespace
}  // namespace bdx::testing

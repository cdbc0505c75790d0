#include "sagat/rendering/media.h"

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/rendering/renderer.h"
#include "sagat/rendering/segmentation.h"
#include "tests/rendering/test_scene.h"

namespace sagat::rendering {
namespace {

namespace fs = std::filesystem;

std::string TempDir() {
  const fs::path dir = fs::temp_directory_path() / ("sagat_media_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir.string();
}

TEST(Media, VideoHasTheExpectedFramesAndSize) {
  Renderer renderer;
  test::TestScene scene = test::MakeMugScene(&renderer, 100, /*with_mug=*/false);
  const std::string path = TempDir() + "/rollout.mp4";
  VideoWriter video(path, 320, 240, 30);
  RenderedFrame frame;
  MaskImage mask;
  LabelSegmenter segmenter;
  const int frames = 12;
  for (int k = 0; k < frames; ++k) {
    scene.snapshot.meshes[1].X_WM.translation().y() -= 0.005;
    renderer.Render(Camera{}, scene.snapshot, &frame);
    segmenter.Segment(frame, &mask);
    video.AddFrame(frame.rgb, &mask, k / 30.0);
  }
  EXPECT_EQ(video.frame_count(), frames);
  // nothing at the final path until Close()
  EXPECT_FALSE(fs::exists(path));
  video.Close();
  ASSERT_TRUE(fs::exists(path));
  const VideoInfo info = ReadVideoInfo(path);
  EXPECT_EQ(info.frame_count, frames);
  EXPECT_EQ(info.width, 320);
  EXPECT_EQ(info.height, 240);
  EXPECT_NEAR(info.fps, 30, 0.01);
  // H.264 when Debian's FFmpeg has it (libx264), which browsers and notebooks play; the file says
  // which codec it holds
  EXPECT_EQ(info.codec, video.codec());
  EXPECT_EQ(video.codec(), "avc1");
  // no temporary file is left behind
  int files = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(path).parent_path())) {
    files += entry.path().extension() == ".mp4";
  }
  EXPECT_EQ(files, 1);
  fs::remove(path);
}

TEST(Media, VideoRejectsBadInput) {
  const std::string dir = TempDir();
  EXPECT_THROW(VideoWriter(dir + "/x.avi", 32, 24), InputError);
  try {
    VideoWriter(dir + "/missing/x.mp4", 32, 24);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing or not writable"), std::string::npos);
  }
  EXPECT_THROW(VideoWriter(dir + "/x.mp4", 0, 24), InputError);
  {
    VideoWriter video(dir + "/abandoned.mp4", 32, 24);
    EXPECT_THROW(video.AddFrame(RgbImage(16, 16)), InputError);
    video.AddFrame(RgbImage(32, 24));
  }
  // abandoned without Close(): nothing is left
  EXPECT_FALSE(fs::exists(dir + "/abandoned.mp4"));
  for (const auto& entry : fs::directory_iterator(dir)) ADD_FAILURE() << entry.path();
}

TEST(Media, PngRoundTripAndColourMaps) {
  const std::string dir = TempDir();
  RgbImage rgb(8, 4);
  for (int v = 0; v < 4; ++v) {
    for (int u = 0; u < 8; ++u) {
      rgb.at(u, v, 0) = static_cast<std::uint8_t>(30 * u);
      rgb.at(u, v, 1) = static_cast<std::uint8_t>(60 * v);
      rgb.at(u, v, 2) = 7;
    }
  }
  WritePng(dir + "/rgb.png", rgb);
  EXPECT_EQ(ReadImage(dir + "/rgb.png"), rgb);

  LabelImage labels(3, 1);
  labels.data = {0, 3, 42};
  const RgbImage colored = ColorizeLabels(labels);
  EXPECT_EQ(colored.at(1, 0, 1), 220);  // the action region is green
  EXPECT_NE(colored.at(0, 0, 0), colored.at(2, 0, 0));
  WriteLabelPng(dir + "/labels.png", labels);
  EXPECT_EQ(ReadImage(dir + "/labels.png"), colored);

  DepthImage depth(3, 1);
  depth.data = {0.5f, 1.5f, std::numeric_limits<float>::infinity()};
  const RgbImage grey = ColorizeDepth(depth);
  EXPECT_EQ(grey.at(0, 0), 255);  // nearest: white
  EXPECT_EQ(grey.at(1, 0), 55);   // farthest: dark
  EXPECT_EQ(grey.at(2, 0), 0);    // no depth: black
  WriteDepthPng(dir + "/depth.png", depth);
  EXPECT_EQ(ReadImage(dir + "/depth.png"), grey);

  EXPECT_THROW(WritePng(dir + "/no/such/folder/x.png", rgb), InputError);
  EXPECT_THROW(ReadImage(dir + "/absent.png"), InputError);
  fs::remove_all(dir);
}

TEST(Media, ContactSheetAndPanels) {
  std::vector<RgbImage> frames(5, RgbImage(10, 6, 100));
  frames[4].at(0, 0, 0) = 1;
  const RgbImage sheet = MakeContactSheet(frames, 3, 2);
  EXPECT_EQ(sheet.width, 3 * 10 + 2 * 2);
  EXPECT_EQ(sheet.height, 2 * 6 + 2);
  EXPECT_EQ(sheet.at(12, 0), 100);   // second frame
  EXPECT_EQ(sheet.at(10, 0), 255);   // the gap
  EXPECT_EQ(sheet.at(12, 8, 0), 1);  // frame 4 is row 2, column 2
  EXPECT_EQ(sheet.at(30, 10), 255);  // the empty last cell
  frames[2] = RgbImage(4, 4);
  EXPECT_THROW(MakeContactSheet(frames, 3), InputError);
  EXPECT_THROW(MakeContactSheet({}, 3), InputError);

  // a caption strip above the sheet: white, with dark text in each line, the sheet unchanged below
  const RgbImage captioned = AddCaption(sheet, {"stand_alone: glass, pour", "C = 0.5"}, 18);
  EXPECT_EQ(captioned.width, sheet.width);
  EXPECT_EQ(captioned.height, sheet.height + 2 * 18);
  EXPECT_EQ(captioned.at(12, 36), 100);  // the second frame, moved down by the strip
  for (int line = 0; line < 2; ++line) {
    int dark = 0;
    for (int v = line * 18; v < (line + 1) * 18; ++v) {
      for (int u = 0; u < captioned.width; ++u) dark += captioned.at(u, v) < 128;
    }
    EXPECT_GT(dark, 0) << "line " << line;
  }
  EXPECT_EQ(AddCaption(sheet, {}).height, sheet.height);
  EXPECT_THROW(AddCaption(RgbImage(), {"x"}), InputError);
  EXPECT_THROW(AddCaption(sheet, {"x"}, 4), InputError);

  const RgbImage panels = ConcatenateHorizontally({RgbImage(10, 6), RgbImage(7, 6)}, 4);
  EXPECT_EQ(panels.width, 21);
  EXPECT_THROW(ConcatenateHorizontally({RgbImage(10, 6), RgbImage(7, 5)}), InputError);
}

// A legend in the top-right corner: a white box with each entry's swatch colour and dark text;
// the rest of the image unchanged.
TEST(Media, LegendDrawsEachSwatchInTheTopRightCorner) {
  const RgbImage image(200, 120, 40);
  EXPECT_EQ(DrawLegend(image, {}), image);
  const RgbImage drawn =
      DrawLegend(image, {{"in target", {0, 158, 115}}, {"spilled", {213, 94, 0}}});
  auto count = [&](int u0, int u1, const std::array<int, 3>& rgb) {
    int n = 0;
    for (int v = 0; v < drawn.height; ++v) {
      for (int u = u0; u < u1; ++u) {
        n += drawn.at(u, v, 0) == rgb[0] && drawn.at(u, v, 1) == rgb[1] &&
             drawn.at(u, v, 2) == rgb[2];
      }
    }
    return n;
  };
  EXPECT_GT(count(100, 200, {0, 158, 115}), 0);
  EXPECT_GT(count(100, 200, {213, 94, 0}), 0);
  EXPECT_GT(count(100, 200, {255, 255, 255}), 0);
  EXPECT_EQ(count(0, 100, {0, 158, 115}), 0);
  EXPECT_EQ(drawn.at(0, 119), 40);    // bottom left untouched
  EXPECT_EQ(drawn.at(199, 119), 40);  // below the box
  EXPECT_THROW(DrawLegend(RgbImage(), {{"x", {0, 0, 0}}}), InputError);
}

TEST(Media, OverlayDrawsTheOutlineOnTheRegionBoundary) {
  RgbImage rgb(40, 30, 0);
  MaskImage mask(40, 30);
  for (int v = 10; v < 20; ++v) {
    for (int u = 10; u < 30; ++u) mask.at(u, v) = 255;
  }
  const RgbImage out = DrawOverlay(rgb, &mask, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(out.at(10, 15, 0), 255);  // on the outline
  EXPECT_EQ(out.at(20, 15, 0), 0);    // inside
  EXPECT_EQ(out.at(2, 2, 0), 0);      // no time drawn
  const RgbImage timed = DrawOverlay(rgb, nullptr, 1.25);
  EXPECT_NE(timed, rgb);
  const MaskImage small(3, 3);
  EXPECT_THROW(DrawOverlay(rgb, &small, 0), InputError);
}

}  // namespace
}  // namespace sagat::rendering

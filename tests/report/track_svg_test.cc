// The picture of a tracked drive (report/track_svg.h), parsed back: one mark per frame with a
// pose, classed by its status, the truth's path, the first lock and the legend.
#include "report/track_svg.h"

#include <ranges>
#include <string>

#include <gtest/gtest.h>
#include <pugixml.hpp>

#include "support/datasets.h"

namespace echoloc {
namespace {

TEST(TrackSvg, EveryFrameWithAPoseIsMarkedByItsStatus) {
  const testing::Dataset d = testing::shipped_dataset("building1", "drive");
  RelocationConfig config = d.config;
  config.threads = 1;
  const SegmentRelocator relocator(d.map, config);
  const TrackResult r = track(relocator, d.log, 0, 79, TrackConfig{});
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(track_svg(d.map, d.log, r).c_str()));
  int marks = 0, locked = 0;
  for (const pugi::xml_node c :
       doc.select_nodes("//g[@class='poses']/circle") | std::views::transform([](auto x) { return x.node(); })) {
    ++marks;
    locked += std::string(c.attribute("class").value()) == "locked";
  }
  int with_pose = 0, locked_frames = 0;
  for (const TrackFrame& f : r.frames) {
    with_pose += f.pose.has_value();
    locked_frames += f.status == TrackStatus::Locked;
  }
  EXPECT_EQ(marks, with_pose);
  EXPECT_EQ(locked, locked_frames);
  EXPECT_TRUE(doc.select_node("//path[@class='truth']"));
  EXPECT_TRUE(doc.select_node("//circle[@class='first-lock']"));
  EXPECT_TRUE(doc.select_node("//text[@class='legend']"));
}

}  // namespace
}  // namespace echoloc

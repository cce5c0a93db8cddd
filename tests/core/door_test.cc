#include "core/door.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/json_io.h"

namespace doornav {
namespace {

Door ExampleDoor() {
  return json_io::DoorFromJson(nlohmann::json::parse(R"({"id": "d3", "hinge": [12.40, 1.00],
      "length": 0.90, "closed_heading": 0.0, "opening_range": [0.0, 1.75]})"),
                               "test");
}

TEST(DoorTest, ParsesDesignExample) {
  const Door d = ExampleDoor();
  EXPECT_EQ(d.id, "d3");
  EXPECT_DOUBLE_EQ(d.hinge.x(), 12.40);
  EXPECT_DOUBLE_EQ(d.length_m, 0.90);
  EXPECT_DOUBLE_EQ(d.opening_max_rad, 1.75);
  const nlohmann::json back = json_io::DoorToJson(d);
  EXPECT_EQ(back["opening_range"][1].get<double>(), 1.75);
  EXPECT_EQ(back["hinge"][0].get<double>(), 12.40);
}

TEST(DoorTest, LeafPointsAlongClosedHeadingPlusAngle) {
  const Door d = ExampleDoor();
  const Segment closed = d.Leaf(0.0);
  EXPECT_NEAR(closed.b.x(), 13.30, 1e-12);
  EXPECT_NEAR(closed.b.y(), 1.00, 1e-12);
  const Segment open = d.Leaf(M_PI / 2);
  EXPECT_NEAR(open.b.x(), 12.40, 1e-12);
  EXPECT_NEAR(open.b.y(), 1.90, 1e-12);
  EXPECT_NEAR(d.LeafHeading(M_PI / 2), M_PI / 2, 1e-12);
}

TEST(DoorTest, ClassifiesClosedPartialOpen) {
  const Door d = ExampleDoor();
  EXPECT_EQ(d.Classify(0.05), DoorState::kClosed);
  EXPECT_EQ(d.Classify(-0.09), DoorState::kClosed);
  EXPECT_EQ(d.Classify(0.1), DoorState::kPartial);
  EXPECT_EQ(d.Classify(1.0), DoorState::kPartial);
  EXPECT_EQ(d.Classify(1.4), DoorState::kOpen);
  EXPECT_EQ(d.Classify(1.75), DoorState::kOpen);
  // A clockwise door whose range ends at -1.0 rad is open from -0.8 rad.
  Door cw = d;
  cw.opening_min_rad = -1.0;
  cw.opening_max_rad = 0.0;
  EXPECT_EQ(cw.Classify(-0.5), DoorState::kPartial);
  EXPECT_EQ(cw.Classify(-0.85), DoorState::kOpen);
  EXPECT_STREQ(DoorStateName(DoorState::kPartial), "partial");
}

TEST(DoorTest, RefusesBadValuesNamingTheKey) {
  auto parse = [](const char* text) {
    return json_io::DoorFromJson(nlohmann::json::parse(text), "f.json: doors[0]");
  };
  try {
    parse(R"({"id": "a", "hinge": [0, 0], "length": -1, "closed_heading": 0, "opening_range": [0, 1]})");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "f.json: doors[0].length: must be > 0 (got -1.000000)");
  }
  try {
    parse(R"({"id": "a", "hinge": [0, 0], "length": 1, "closed_heading": 0, "opening_range": [1, 1]})");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "f.json: doors[0].opening_range: min must be < max");
  }
  try {
    parse(R"({"id": "a", "hinge": [0], "length": 1, "closed_heading": 0, "opening_range": [0, 1]})");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "f.json: doors[0].hinge: must be [x, y]");
  }
  try {
    parse(R"({"id": "a", "hinge": [0, 0], "length": 1, "opening_range": [0, 1]})");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "f.json: doors[0].closed_heading: missing");
  }
}

}  // namespace
}  // namespace doornav

#include <fednav/core/error.hpp>
#include <fednav/io/config_map.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace fednav::io {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigMap, ReadsDefaultsAndValues) {
  ConfigMap map = ConfigMap::parse("rate: 200\nname: office\nenabled: false\nlever: [0.1, 0.2, 0.3]\n", "t.yaml");
  double rate = 1;
  std::string name;
  bool enabled = true;
  Eigen::Vector3d lever = Eigen::Vector3d::Zero();
  int missing = 42;
  map.read("rate", rate);
  map.read("name", name);
  map.read("enabled", enabled);
  map.read("lever", lever);
  map.read("missing", missing);
  map.reject_unknown_keys();
  EXPECT_EQ(rate, 200);
  EXPECT_EQ(name, "office");
  EXPECT_FALSE(enabled);
  EXPECT_EQ(lever, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(missing, 42);
}

TEST(ConfigMap, NamesFileAndKeyOnErrors) {
  EXPECT_THAT(error_of([] {
                ConfigMap map = ConfigMap::parse("imu:\n  rate: fast\n", "s.yaml");
                double rate = 0;
                map.child("imu").read("rate", rate);
              }),
              HasSubstr("s.yaml: key 'imu.rate': expected a number, got 'fast'"));
  EXPECT_THAT(error_of([] {
                ConfigMap map = ConfigMap::parse("rate: 1\nrte: 2\n", "s.yaml");
                double rate = 0;
                map.read("rate", rate);
                map.reject_unknown_keys();
              }),
              HasSubstr("s.yaml: key 'rte': unknown key"));
  EXPECT_THAT(error_of([] {
                ConfigMap map = ConfigMap::parse("a: 1\n", "s.yaml");
                double b = 0;
                map.require("b", b);
              }),
              HasSubstr("key 'b': required but missing"));
  EXPECT_THAT(error_of([] { (void)ConfigMap::parse("a: [1, 2\n", "bad.yaml"); }),
              HasSubstr("bad.yaml: malformed YAML"));
  EXPECT_THAT(error_of([] { (void)ConfigMap::parse("- 1\n- 2\n", "list.yaml"); }), HasSubstr("not a mapping"));
  // Found by the fuzzer: a list used as a mapping key.
  EXPECT_THAT(error_of([] { (void)ConfigMap::parse("?  :: :[1a,\xba:[1a\x9e", "odd.yaml"); }), HasSubstr("odd.yaml"));
  EXPECT_THAT(error_of([] { (void)ConfigMap::parse("a:\n  ? [1, 2]\n  : 3\n", "k.yaml"); }),
              HasSubstr("k.yaml: key 'a': a key is not a plain name"));
  EXPECT_THAT(error_of([] { (void)ConfigMap::load_file("/nonexistent/x.yaml"); }),
              HasSubstr("/nonexistent/x.yaml: cannot open file"));
  EXPECT_THAT(error_of([] {
                ConfigMap map = ConfigMap::parse("lever: [1, 2]\n", "s.yaml");
                Eigen::Vector3d v;
                map.read("lever", v);
              }),
              HasSubstr("expected a list of 3 numbers"));
}

TEST(ConfigMap, ChildrenCarryTheirIndexInErrors) {
  ConfigMap map = ConfigMap::parse("boxes:\n  - {size: 1}\n  - {size: x}\n", "w.yaml");
  auto boxes = map.children("boxes");
  ASSERT_EQ(boxes.size(), 2u);
  double size = 0;
  boxes[0].read("size", size);
  EXPECT_EQ(size, 1);
  EXPECT_THAT(error_of([&] { boxes[1].read("size", size); }), HasSubstr("key 'boxes[1].size'"));
}

}  // namespace
}  // namespace fednav::io

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "mc/runtime/config.hpp"

namespace {

using mc::rt::Config;
using mc::rt::ConfigError;
using mc::rt::ConfigSchema;
using mc::rt::parse_config;

ConfigSchema schema() {
  ConfigSchema s;
  s.add("rate", 1.0, "publication rate [Hz]", 0.01, 100.0);
  s.add("count", int64_t{3}, "how many", 0.0);
  s.add("enabled", true, "on or off");
  s.add("urdf", std::string("robots/toro/toro.urdf"), "a path");
  s.add("physics.timestep", 0.001, "[s]", 1e-5, 0.1);
  s.add("physics.gravity", std::vector<double>{0, 0, -9.81}, "[m/s^2]");
  s.add("joints", std::vector<std::string>{}, "names");
  return s;
}

std::string error_of(const std::string& yaml) {
  try {
    parse_config(schema(), yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsWithoutAFile) {
  const Config c(schema());
  EXPECT_DOUBLE_EQ(c.get<double>("rate"), 1.0);
  EXPECT_EQ(c.get<int64_t>("count"), 3);
  EXPECT_EQ(c.get<std::vector<double>>("physics.gravity").size(), 3u);
}

TEST(Config, ReadsNestedKeysAndAllTypes) {
  const Config c = parse_config(schema(), R"(
rate: 30
count: 7
enabled: false
physics:
  timestep: 0.002
  gravity: [0, 0, -1.62]
joints: [a, b]
)",
                                "dir/test.yaml");
  EXPECT_DOUBLE_EQ(c.get<double>("rate"), 30.0);
  EXPECT_EQ(c.get<int64_t>("count"), 7);
  EXPECT_FALSE(c.get<bool>("enabled"));
  EXPECT_DOUBLE_EQ(c.get<double>("physics.timestep"), 0.002);
  EXPECT_DOUBLE_EQ(c.get<std::vector<double>>("physics.gravity")[2], -1.62);
  EXPECT_EQ(c.get<std::vector<std::string>>("joints")[1], "b");
}

TEST(Config, ErrorsNameTheKey) {
  EXPECT_EQ(error_of("raet: 3"), "test.yaml: unknown key 'raet' (did you mean 'rate'?)");
  EXPECT_EQ(error_of("physics: {timestep: 0.001, gravty: [0, 0, 1]}"),
            "test.yaml: unknown key 'physics.gravty' (did you mean 'physics.gravity'?)");
  EXPECT_EQ(error_of("rate: fast"), "test.yaml: key 'rate': expected a number, got 'fast'");
  EXPECT_EQ(error_of("count: 1.5"), "test.yaml: key 'count': expected an integer, got '1.5'");
  EXPECT_EQ(error_of("enabled: maybe"), "test.yaml: key 'enabled': expected a boolean, got 'maybe'");
  EXPECT_EQ(error_of("urdf: [a, b]"), "test.yaml: key 'urdf': expected a string, got a list");
  EXPECT_EQ(error_of("physics: {gravity: [0, x, 1]}"),
            "test.yaml: key 'physics.gravity': expected a list of numbers, got 'x'");
  EXPECT_EQ(error_of("rate: 1000"), "test.yaml: key 'rate': 1000 is above the maximum 100");
  EXPECT_EQ(error_of("rate: 0"), "test.yaml: key 'rate': 0 is below the minimum 0.01");
  EXPECT_EQ(error_of("rate: .nan"), "test.yaml: key 'rate': value is not finite");
  EXPECT_EQ(error_of("rate:"), "test.yaml: key 'rate' has no value");
  EXPECT_EQ(error_of("- a\n- b"), "test.yaml: the top level must be a map of keys");
  EXPECT_EQ(error_of("rate: [1, 2"), "test.yaml: invalid YAML at line 1: end of sequence flow not found");
}

TEST(Config, EmptyFileMeansDefaults) {
  EXPECT_EQ(error_of(""), "");
}

TEST(Config, MissingFileIsAnError) {
  try {
    mc::rt::load_config(schema(), "/nonexistent/x.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/x.yaml: cannot open the config file");
  }
}

TEST(Config, RelativePathsFollowTheFileThatSetThem) {
  const Config from_file = parse_config(schema(), "urdf: ../robots/r.urdf", "/etc/mc/services/x.yaml");
  EXPECT_EQ(from_file.path("urdf"), "/etc/mc/robots/r.urdf");
  const Config defaults(schema());
  EXPECT_EQ(defaults.path("urdf"), mc::rt::default_config_dir() + "/robots/toro/toro.urdf");
}

TEST(Config, ReadingAnUndeclaredKeyOrWrongTypeThrows) {
  const Config c(schema());
  EXPECT_THROW(c.get<double>("nope"), ConfigError);
  EXPECT_THROW(c.get<std::string>("rate"), ConfigError);
}

TEST(Config, DuplicateKeysAreErrors) {
  EXPECT_EQ(error_of("rate: 2\ncount: 1\nrate: 3\n"), "test.yaml: duplicate key 'rate' at line 3");
  EXPECT_EQ(error_of("physics:\n  timestep: 0.002\n  timestep: 0.003\n"),
            "test.yaml: duplicate key 'physics.timestep' at line 3");
}

TEST(Config, ADirectoryIsNotAConfigFile) {
  try {
    mc::rt::load_config(schema(), "/tmp");
    ADD_FAILURE() << "a directory was read as an empty config";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "/tmp: a directory, not a config file");
  }
}

}  // namespace

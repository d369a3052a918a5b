#include <strata/errors.h>
#include <strata/param_binding.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>

using namespace strata;

namespace {

enum class Policy { Lethal, Avoid, Free };

struct Limits {
  double maxSpeed = 1.5;  ///< m/s
  float gain = 0.1f;
};

struct Settings {
  bool verbose = false;
  std::size_t beams = 180;
  std::uint8_t levels = 4;
  int offset = -3;
  double maxRange = 80;    ///< m
  double turn = M_PI / 9;  ///< rad (20 deg)
  Policy unknown = Policy::Avoid;
  std::string label = "LASER";
  std::string file;
  std::vector<std::string> sensors{"LASER", "FLASER"};
  mrpt::poses::CPose2D start{1, 2, M_PI / 2};
  mrpt::poses::CPose3D mount{0, 0, 0.35, 0, 0, 0};
  Limits near{0.5, 0.2f};  ///< the same struct bound twice, with different keys and defaults
  Limits far;
};

ParamBinding<Limits> limitsBinding(const std::string& prefix) {
  return ParamBinding<Limits>()
      .real(prefix + "max_speed", &Limits::maxSpeed)
      .unitIs("m/s")
      .min(0)
      .real(prefix + "gain", &Limits::gain);
}

const ParamBinding<Settings>& binding() {
  static const auto b =
      ParamBinding<Settings>()
          .boolean("verbose", &Settings::verbose)
          .describe("talk more")
          .integer("beams", &Settings::beams)
          .range(1, 100000)
          .integer("levels", &Settings::levels)
          .integer("offset", &Settings::offset)
          .real("max_range", &Settings::maxRange)
          .unitIs("m")
          .range(0.1, 500)
          .describe("maximum range")
          .angle("turn", &Settings::turn)
          .unitIs("deg")
          .range(0, 360)
          .choice("unknown", &Settings::unknown,
                  {{"lethal", Policy::Lethal}, {"avoid", Policy::Avoid}, {"free", Policy::Free}})
          .string("label", &Settings::label)
          .path("file", &Settings::file)
          .labels("sensors", &Settings::sensors)
          .pose2d("start", &Settings::start)
          .pose3d("mount", &Settings::mount)
          .group(&Settings::near, limitsBinding("near_"))
          .group(&Settings::far, limitsBinding("far_"));
  return b;
}

ParamSchema schemaOf(const ParamBinding<Settings>& b) {
  ParamSchema s;
  b.declare(s);
  return s;
}

Settings readWith(const std::map<std::string, std::string>& given) {
  static const ParamSchema schema = schemaOf(binding());
  return binding().read(resolveParams(schema, given, "sec", "cfg.ini", "/data/configs"));
}

std::string defaultOf(const ParamSchema& s, const std::string& key) {
  const ParamSpec* spec = s.find(key);
  EXPECT_NE(spec, nullptr) << key;
  return spec && spec->defaultValue ? *spec->defaultValue : "<none>";
}

}  // namespace

TEST(ParamBinding, DefaultsComeFromTheStructInitializers) {
  const ParamSchema s = schemaOf(binding());
  EXPECT_EQ(defaultOf(s, "verbose"), "false");
  EXPECT_EQ(defaultOf(s, "beams"), "180");
  EXPECT_EQ(defaultOf(s, "levels"), "4");
  EXPECT_EQ(defaultOf(s, "offset"), "-3");
  EXPECT_EQ(defaultOf(s, "max_range"), "80");
  EXPECT_EQ(defaultOf(s, "turn"), "20");  // radians in the member, degrees in the INI
  EXPECT_EQ(defaultOf(s, "unknown"), "avoid");
  EXPECT_EQ(defaultOf(s, "label"), "LASER");
  EXPECT_EQ(defaultOf(s, "file"), "");
  EXPECT_EQ(defaultOf(s, "sensors"), "LASER, FLASER");
  EXPECT_EQ(defaultOf(s, "start"), "1 2 90");
  EXPECT_EQ(defaultOf(s, "mount"), "0 0 0.35 0 0 0");
  // A nested group takes its defaults from the enclosing struct's member.
  EXPECT_EQ(defaultOf(s, "near_max_speed"), "0.5");
  EXPECT_EQ(defaultOf(s, "near_gain"), "0.2");
  EXPECT_EQ(defaultOf(s, "far_max_speed"), "1.5");
  EXPECT_EQ(defaultOf(s, "far_gain"), "0.1");
}

TEST(ParamBinding, AttributesAndOrderAreKept) {
  const ParamSchema s = schemaOf(binding());
  ASSERT_EQ(s.specs().size(), 16u);
  EXPECT_EQ(s.specs()[0].name, "verbose");
  EXPECT_EQ(s.specs()[15].name, "far_gain");
  const ParamSpec& range = *s.find("max_range");
  EXPECT_EQ(range.type, ParamType::Real);
  EXPECT_EQ(range.unit, "m");
  EXPECT_DOUBLE_EQ(*range.minValue, 0.1);
  EXPECT_DOUBLE_EQ(*range.maxValue, 500);
  EXPECT_EQ(range.description, "maximum range");
  EXPECT_EQ(s.find("unknown")->type, ParamType::Choice);
  EXPECT_EQ(s.find("unknown")->choices, (std::vector<std::string>{"lethal", "avoid", "free"}));
  EXPECT_EQ(s.find("beams")->type, ParamType::Int);
  EXPECT_EQ(s.find("file")->type, ParamType::Path);
  EXPECT_EQ(s.find("near_max_speed")->unit, "m/s");
  EXPECT_EQ(binding().keys().size(), 16u);
}

TEST(ParamBinding, ReadingTheDefaultsGivesTheStructDefaults) {
  const Settings d;
  const Settings r = readWith({});
  EXPECT_EQ(r.verbose, d.verbose);
  EXPECT_EQ(r.beams, d.beams);
  EXPECT_EQ(r.levels, d.levels);
  EXPECT_EQ(r.offset, d.offset);
  EXPECT_EQ(r.maxRange, d.maxRange);
  EXPECT_NEAR(r.turn, d.turn, 1e-15);
  EXPECT_EQ(r.unknown, d.unknown);
  EXPECT_EQ(r.label, d.label);
  EXPECT_EQ(r.sensors, d.sensors);
  EXPECT_NEAR(r.start.phi(), d.start.phi(), 1e-15);
  EXPECT_NEAR(r.mount.z(), 0.35, 1e-15);
  EXPECT_EQ(r.near.maxSpeed, 0.5);
  EXPECT_EQ(r.near.gain, 0.2f);
  EXPECT_EQ(r.far.maxSpeed, 1.5);
}

TEST(ParamBinding, ReadsEveryKindIntoItsMember) {
  const Settings r = readWith({{"verbose", "true"},
                               {"beams", "361"},
                               {"levels", "255"},
                               {"offset", "-40000"},
                               {"max_range", "30.5"},
                               {"turn", "90"},
                               {"unknown", "lethal"},
                               {"label", "HOKUYO"},
                               {"file", "maps/a.gridmap.gz"},
                               {"sensors", "A B"},
                               {"start", "3 4 -90"},
                               {"mount", "0.1 0 1 90 0 0"},
                               {"far_gain", "0.75"}});
  EXPECT_TRUE(r.verbose);
  EXPECT_EQ(r.beams, 361u);
  EXPECT_EQ(r.levels, 255);
  EXPECT_EQ(r.offset, -40000);
  EXPECT_DOUBLE_EQ(r.maxRange, 30.5);
  EXPECT_NEAR(r.turn, M_PI / 2, 1e-15);
  EXPECT_EQ(r.unknown, Policy::Lethal);
  EXPECT_EQ(r.label, "HOKUYO");
  EXPECT_EQ(r.file, "/data/configs/maps/a.gridmap.gz");  // resolved against the config folder
  EXPECT_EQ(r.sensors, (std::vector<std::string>{"A", "B"}));
  EXPECT_NEAR(r.start.x(), 3, 1e-15);
  EXPECT_NEAR(r.start.phi(), -M_PI / 2, 1e-12);
  EXPECT_NEAR(r.mount.yaw(), M_PI / 2, 1e-12);
  EXPECT_EQ(r.far.gain, 0.75f);
  EXPECT_EQ(r.near.gain, 0.2f);  // the other group's key is not touched
}

TEST(ParamBinding, AnIntegerTheMemberCannotHoldIsAConfigErrorNamingTheKey) {
  try {
    readWith({{"levels", "256"}});
    FAIL() << "256 does not fit in a uint8_t";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.section(), "sec");
    EXPECT_EQ(e.key(), "levels");
    EXPECT_NE(std::string(e.what()).find("256 does not fit"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("0 .. 255"), std::string::npos) << e.what();
  }
  EXPECT_THROW(readWith({{"levels", "-1"}}), ConfigError);
  EXPECT_THROW(readWith({{"offset", "3000000000"}}), ConfigError);
  EXPECT_EQ(readWith({{"offset", "-2147483648"}}).offset, -2147483647 - 1);
}

TEST(ParamBinding, TheSchemaStillValidatesRangesAndChoices) {
  EXPECT_THROW(readWith({{"beams", "0"}}), ConfigError);
  EXPECT_THROW(readWith({{"turn", "400"}}), ConfigError);
  EXPECT_THROW(readWith({{"unknown", "maybe"}}), ConfigError);
  EXPECT_THROW(readWith({{"near_max_speed", "-1"}}), ConfigError);
}

namespace {
struct WithChoice {
  Policy policy = Policy::Free;
};
}  // namespace

TEST(ParamBinding, AChoiceTableIsCheckedWhenTheSchemaIsBuilt) {
  ParamSchema s;
  // The default (Free) has no name: an error now, not a silent fallback when reading.
  const auto missing = ParamBinding<WithChoice>().choice(
      "policy", &WithChoice::policy, {{"lethal", Policy::Lethal}, {"avoid", Policy::Avoid}});
  try {
    missing.declare(s);
    FAIL() << "a default without a name must not declare";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'policy'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no name in the table"), std::string::npos) << e.what();
  }
  const auto twice = ParamBinding<WithChoice>().choice(
      "policy", &WithChoice::policy, {{"free", Policy::Free}, {"free", Policy::Lethal}});
  EXPECT_THROW(twice.declare(s), Error);
  const auto empty = ParamBinding<WithChoice>().choice("policy", &WithChoice::policy, {});
  EXPECT_THROW(empty.declare(s), Error);
}

namespace {
struct Narrow {
  std::uint8_t small = 1;
  unsigned long long huge = ~0ull;
};
}  // namespace

TEST(ParamBinding, ARangeBeyondTheMemberTypeOrAnUnwritableDefaultIsAnError) {
  ParamSchema s;
  EXPECT_THROW(ParamBinding<Narrow>().integer("small", &Narrow::small).range(0, 1000).declare(s),
               Error);
  EXPECT_THROW(ParamBinding<Narrow>().integer("huge", &Narrow::huge).declare(s), Error);
  ParamSchema ok;
  ParamBinding<Narrow>().integer("small", &Narrow::small).range(0, 255).declare(ok);
  EXPECT_EQ(ok.specs().size(), 1u);
}

TEST(ParamBinding, AKeyBoundTwiceIsAnError) {
  ParamSchema s;
  const auto b = ParamBinding<Limits>().real("gain", &Limits::gain).real("gain", &Limits::maxSpeed);
  EXPECT_THROW(b.declare(s), Error);
}

TEST(ParamBinding, RequiredKeysHaveNoDefault) {
  ParamSchema s;
  ParamBinding<Settings>().pose2d("start", &Settings::start).required().declare(s);
  EXPECT_TRUE(s.find("start")->required);
  EXPECT_FALSE(s.find("start")->defaultValue.has_value());
  EXPECT_THROW(resolveParams(s, {}, "sec", "cfg.ini", ""), ConfigError);
}

TEST(ParamBinding, AppendComposesBindingsOfOneStructInOrder) {
  auto first = ParamBinding<Limits>().real("a", &Limits::maxSpeed);
  const auto second = ParamBinding<Limits>().real("b", &Limits::gain);
  first.append(second);
  EXPECT_EQ(first.keys(), (std::vector<std::string>{"a", "b"}));
}

namespace {
struct Layers {
  std::array<double, 4> sigma{4, 6, 6, 6};
};
}  // namespace

TEST(ParamBinding, AnAccessorPairFillsWhatAMemberPointerCannotName) {
  const auto b = ParamBinding<Layers>()
                     .real(
                         "sigma_layer0", [](const Layers& l) { return l.sigma[0]; },
                         [](Layers& l, double v) { l.sigma[0] = v; })
                     .real(
                         "sigma", [](const Layers& l) { return l.sigma[1]; },
                         [](Layers& l, double v) { l.sigma[1] = l.sigma[2] = l.sigma[3] = v; });
  ParamSchema s;
  b.declare(s);
  EXPECT_EQ(*s.find("sigma_layer0")->defaultValue, "4");
  EXPECT_EQ(*s.find("sigma")->defaultValue, "6");
  const Layers l = b.read(resolveParams(s, {{"sigma", "2.5"}}, "sec", "cfg.ini", ""));
  EXPECT_EQ(l.sigma, (std::array<double, 4>{4, 2.5, 2.5, 2.5}));
}

namespace {
struct Mount {
  std::optional<mrpt::poses::CPose3D> front, rear{mrpt::poses::CPose3D(0, 0, 0.5, 0, 0, 0)};
};
}  // namespace

TEST(ParamBinding, AnOptionalPoseIsUnsetWhenTheKeyIsEmpty) {
  const auto b =
      ParamBinding<Mount>().pose3d("front_pose", &Mount::front).pose3d("rear_pose", &Mount::rear);
  ParamSchema s;
  b.declare(s);
  EXPECT_EQ(*s.find("front_pose")->defaultValue, "");
  EXPECT_EQ(*s.find("rear_pose")->defaultValue, "0 0 0.5 0 0 0");
  const Mount m =
      b.read(resolveParams(s, {{"front_pose", "1 0 0 90 0 0"}, {"rear_pose", ""}}, "sec", "", ""));
  ASSERT_TRUE(m.front.has_value());
  EXPECT_NEAR(m.front->yaw(), M_PI / 2, 1e-12);
  EXPECT_FALSE(m.rear.has_value());
}

namespace {
struct Bands {
  std::array<double, 2> bounds{0.6, 0.85};
  double limits[2] = {1.2, 1.6};
};
}  // namespace

TEST(ParamBinding, RealAtBindsOneElementOfAnArray) {
  const auto b = ParamBinding<Bands>()
                     .realAt("low", &Bands::bounds, 0)
                     .realAt("high", &Bands::bounds, 1)
                     .realAt("top", &Bands::limits, 1);
  ParamSchema s;
  b.declare(s);
  EXPECT_EQ(*s.find("low")->defaultValue, "0.6");
  EXPECT_EQ(*s.find("top")->defaultValue, "1.6");
  const Bands r = b.read(resolveParams(s, {{"high", "0.9"}, {"top", "2"}}, "sec", "", ""));
  EXPECT_EQ(r.bounds[0], 0.6);
  EXPECT_EQ(r.bounds[1], 0.9);
  EXPECT_EQ(r.limits[0], 1.2);
  EXPECT_EQ(r.limits[1], 2.0);
}

namespace {
struct Format {
  std::optional<Policy> policy;  ///< nullopt: decided per file ("auto")
};
}  // namespace

TEST(ParamBinding, AChoiceOfAnOptionalNamesItsEmptyValueToo) {
  const auto b = ParamBinding<Format>().choice(
      "policy", &Format::policy,
      {{"auto", std::nullopt}, {"lethal", Policy::Lethal}, {"free", Policy::Free}});
  ParamSchema s;
  b.declare(s);
  EXPECT_EQ(*s.find("policy")->defaultValue, "auto");
  EXPECT_EQ(s.find("policy")->choices, (std::vector<std::string>{"auto", "lethal", "free"}));
  EXPECT_FALSE(b.read(resolveParams(s, {}, "sec", "cfg.ini", "")).policy.has_value());
  EXPECT_EQ(b.read(resolveParams(s, {{"policy", "free"}}, "sec", "cfg.ini", "")).policy,
            Policy::Free);
}

TEST(ParamBinding, AnIdentityPoseDefaultIsWrittenWithoutNegativeZeros) {
  struct Mount {
    mrpt::poses::CPose3D pose;  // MRPT derives a pitch of -0 from the identity rotation
  };
  ParamSchema s;
  ParamBinding<Mount>().pose3d("pose", &Mount::pose).declare(s);
  EXPECT_EQ(*s.find("pose")->defaultValue, "0 0 0 0 0 0");
}

TEST(ParamBinding, ADefaultTextIsShownWhenItReadsAsTheMembersValue) {
  struct Mount {
    mrpt::poses::CPose3D pose{0.20, 0, 0.35, 0, 0, 0};
    mrpt::poses::CPose2D start{1.10, 0, 0};
    double range = 1.5;
  };
  ParamSchema s;
  ParamBinding<Mount>()
      .pose3d("pose", &Mount::pose)
      .defaultText("0.20 0 0.35 0 0 0")
      .pose2d("start", &Mount::start)
      .defaultText("1.10 0 0")
      .real("range", &Mount::range)
      .defaultText("1.50")
      .declare(s);
  EXPECT_EQ(*s.find("pose")->defaultValue, "0.20 0 0.35 0 0 0");
  EXPECT_EQ(*s.find("start")->defaultValue, "1.10 0 0");
  EXPECT_EQ(*s.find("range")->defaultValue, "1.50");
}

TEST(ParamBinding, ADefaultTextThatDriftsFromTheMemberIsABindingError) {
  struct Mount {
    mrpt::poses::CPose3D pose{0.20, 0, 0.35, 0, 0, 0};
    std::string label = "LRF";
  };
  const auto declared = [](const ParamBinding<Mount>& b) {
    ParamSchema s;
    try {
      b.declare(s);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(
      declared(ParamBinding<Mount>().pose3d("pose", &Mount::pose).defaultText("0.2 0 0.3 0 0 0"))
          .find("does not read as the member's default '0.2 0 0.35 0 0 0'"),
      std::string::npos);
  EXPECT_NE(declared(ParamBinding<Mount>().pose3d("pose", &Mount::pose).defaultText("0.2 0 0.35"))
                .find("does not read"),
            std::string::npos);
  EXPECT_NE(declared(ParamBinding<Mount>().string("label", &Mount::label).defaultText("LRF"))
                .find("defaultText() is for real and pose keys"),
            std::string::npos);
}

TEST(ParamBinding, AGroupKeepsTheDefaultTextOfItsKeys) {
  struct Laser {
    mrpt::poses::CPose3D pose{0, 0, 1.10, 0, 0, 0};
  };
  struct Robot {
    Laser laser;
  };
  ParamSchema s;
  ParamBinding<Robot>()
      .group(&Robot::laser,
             ParamBinding<Laser>().pose3d("pose", &Laser::pose).defaultText("0 0 1.10 0 0 0"))
      .declare(s);
  EXPECT_EQ(*s.find("pose")->defaultValue, "0 0 1.10 0 0 0");
}

// Positions in each output format: the exact text of a small example, names
// escaped, the metres rule, the choice by extension, and the CSV round trip.
#include "bodyschema/positions_formats.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "bodyschema/io.hpp"

namespace bodyschema {
namespace {

PositionsDocument Example(int dim, bool metres) {
  PositionsDocument d;
  d.names = {"mic0", "a\"b<&>"};
  d.positions = Matrix(2, dim);
  for (int c = 0; c < dim; ++c) d.positions(0, c) = 0.125 * (c + 1), d.positions(1, c) = -0.5;
  d.units = metres ? PositionsUnits{"m", true} : PositionsUnits{"TDOA samples", false};
  return d;
}

std::string Write(PositionsFormat format, const PositionsDocument& d) {
  std::ostringstream out;
  WritePositions(out, format, d);
  return out.str();
}

TEST(PositionsFormats, Json) {
  EXPECT_EQ(Write(PositionsFormat::kJson, Example(2, false)),
            "{\n  \"units\": \"TDOA samples\",\n  \"metres\": false,\n  \"dimensions\": 2,\n"
            "  \"frame\": \"the schema's own: origin at the sensors' centroid, axes of the "
            "estimate, up to a rotation and a mirror image; 2D\",\n  \"sensors\": [\n"
            "    {\"name\": \"mic0\", \"position\": [0.125, 0.25]},\n"
            "    {\"name\": \"a\\\"b<&>\", \"position\": [-0.5, -0.5]}\n  ]\n}\n");
}

TEST(PositionsFormats, Yaml) {
  EXPECT_EQ(Write(PositionsFormat::kYaml, Example(3, true)),
            "units: \"m\"\nmetres: true\ndimensions: 3\nframe: \"the schema's own: origin at the "
            "sensors' centroid, axes of the estimate, up to a rotation and a mirror image; 3D\"\n"
            "sensors:\n  - name: \"mic0\"\n    position: [0.125, 0.25, 0.375]\n"
            "  - name: \"a\\\"b<&>\"\n    position: [-0.5, -0.5, -0.5]\n");
}

TEST(PositionsFormats, UrdfHangsEachSensorFromTheParentInMetres) {
  PositionsDocument d = Example(2, true);
  d.parent_frame = "head";
  const std::string urdf = Write(PositionsFormat::kUrdf, d);
  EXPECT_EQ(urdf.substr(0, 22), "<?xml version=\"1.0\"?>\n");
  EXPECT_NE(urdf.find("<robot name=\"bodyschema\">\n  <link name=\"head\"/>\n"), std::string::npos);
  EXPECT_NE(urdf.find("  <link name=\"mic0\"/>\n  <joint name=\"mic0_joint\" type=\"fixed\">\n"
                      "    <parent link=\"head\"/>\n    <child link=\"mic0\"/>\n"
                      "    <origin xyz=\"0.125 0.25 0\" rpy=\"0 0 0\"/>\n  </joint>\n"),
            std::string::npos)
      << urdf;
  EXPECT_NE(urdf.find("<link name=\"a&quot;b&lt;&amp;&gt;\"/>"), std::string::npos);
  EXPECT_EQ(urdf.substr(urdf.size() - 9), "</robot>\n");
}

TEST(PositionsFormats, OdasMicsBlock) {
  const std::string odas = Write(PositionsFormat::kOdas, Example(3, true));
  EXPECT_NE(odas.find("mics = (\n    # mic0\n    {\n        mu = ( 0.125, 0.25, 0.375 );\n"
                      "        sigma2 = ( 0.0, 0.0, 0.0 );\n        direction = ( 0.0, 0.0, 1.0 );\n"
                      "        angle = ( 80.0, 90.0 );\n    },\n"),
            std::string::npos)
      << odas;
  // the last entry has no comma: libconfig lists do not allow a trailing one
  const std::string end = "angle = ( 80.0, 90.0 );\n    }\n);\n";
  EXPECT_EQ(odas.substr(odas.size() - end.size()), end);
}

TEST(PositionsFormats, MetricFormatsRefusePositionsWithoutAScale) {
  for (PositionsFormat f : {PositionsFormat::kUrdf, PositionsFormat::kOdas}) {
    EXPECT_TRUE(FormatIsMetric(f));
    try {
      Write(f, Example(2, false));
      FAIL();
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("are in metres, but these are in TDOA samples"),
                std::string::npos);
    }
  }
  EXPECT_FALSE(FormatIsMetric(PositionsFormat::kJson));
  EXPECT_NO_THROW(Write(PositionsFormat::kYaml, Example(1, false)));
}

// A URDF whose parent is one of its sensors would make a link its own parent,
// and names that no output can hold are refused by every writer.
TEST(PositionsFormats, NamesThatWouldBreakTheOutputAreRefused) {
  PositionsDocument d = Example(3, true);
  d.names = {"base_link", "mic1"};
  EXPECT_EQ(PositionsNamesProblem(PositionsFormat::kUrdf, d.names, "base_link"),
            "the parent frame 'base_link' is also sensor 1's name, and a URDF link cannot be "
            "its own parent");
  EXPECT_THROW(Write(PositionsFormat::kUrdf, d), std::invalid_argument);
  EXPECT_NO_THROW(Write(PositionsFormat::kJson, d));  // no parent frame there
  d.parent_frame = "torso";
  EXPECT_NO_THROW(Write(PositionsFormat::kUrdf, d));
  EXPECT_EQ(PositionsNamesProblem(PositionsFormat::kUrdf, d.names, ""),
            "the parent frame '' is empty");
  EXPECT_EQ(PositionsNamesProblem(PositionsFormat::kUrdf, d.names, "a\nb"),
            "the parent frame 'a\\x0ab' holds a control character");
  for (PositionsFormat f : {PositionsFormat::kCsv, PositionsFormat::kJson, PositionsFormat::kYaml,
                            PositionsFormat::kUrdf, PositionsFormat::kOdas}) {
    d.names = {"mic0", "bad\nname"};
    EXPECT_THROW(Write(f, d), std::invalid_argument) << PositionsFormatName(f);
    d.names = {"mic0", "mic0"};
    EXPECT_THROW(Write(f, d), std::invalid_argument) << PositionsFormatName(f);
  }
}

TEST(PositionsFormats, ChosenByExtensionOrName) {
  EXPECT_EQ(PositionsFormatForPath("out/p.csv"), PositionsFormat::kCsv);
  EXPECT_EQ(PositionsFormatForPath("p.json"), PositionsFormat::kJson);
  EXPECT_EQ(PositionsFormatForPath("p.yaml"), PositionsFormat::kYaml);
  EXPECT_EQ(PositionsFormatForPath("p.yml"), PositionsFormat::kYaml);
  EXPECT_EQ(PositionsFormatForPath("robot.urdf"), PositionsFormat::kUrdf);
  EXPECT_EQ(PositionsFormatForPath("odas.cfg"), PositionsFormat::kOdas);
  EXPECT_EQ(PositionsFormatForPath("p.txt"), std::nullopt);
  EXPECT_EQ(PositionsFormatForPath("dir.v2/p.tsv"), std::nullopt);
  EXPECT_EQ(PositionsFormatForPath("/dev/null"), PositionsFormat::kCsv);  // no extension
  EXPECT_EQ(PositionsFormatForPath("dir.v2/positions"), PositionsFormat::kCsv);
  EXPECT_EQ(PositionsFormatForPath("-"), std::nullopt);
  for (const char* name : {"csv", "json", "yaml", "urdf", "odas"}) {
    PositionsFormat f;
    ASSERT_TRUE(ParsePositionsFormat(name, &f));
    EXPECT_EQ(PositionsFormatName(f), name);
  }
  PositionsFormat f;
  EXPECT_FALSE(ParsePositionsFormat("xml", &f));
}

TEST(PositionsFormats, CsvRoundTrips) {
  const PositionsDocument d = Example(3, false);
  std::istringstream in(Write(PositionsFormat::kCsv, d));
  const SensorPositions back = ReadPositionsCsv(in, "p.csv");
  EXPECT_EQ(back.names, d.names);
  EXPECT_EQ(back.positions, d.positions);
}

}  // namespace
}  // namespace bodyschema

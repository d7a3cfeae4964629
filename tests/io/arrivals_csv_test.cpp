// Arrival-time CSV: what is accepted, and where errors point.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "bodyschema/io.hpp"

namespace bodyschema {
namespace {

struct Parsed {
  std::vector<std::string> names, events;
  std::vector<std::vector<double>> rows;
  bool has_event = false;
};

Parsed ParseArrivals(const std::string& text) {
  std::istringstream in(text);
  ArrivalReader reader(in, "ev.csv");
  Parsed parsed{reader.sensor_names(), {}, {}, reader.has_event_column()};
  std::vector<double> times;
  std::string event;
  while (reader.Next(&times, &event)) {
    parsed.rows.push_back(times);
    parsed.events.push_back(event);
  }
  return parsed;
}

std::string ArrivalsErrorOf(const std::string& text) {
  try {
    ParseArrivals(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ArrivalCsv, ReadsEventsWithGapsAndAnEventColumn) {
  const Parsed p = ParseArrivals(
      "# touches\n"
      "event,a,b,c\n"
      "tap 1, 0.5,,1e-3\r\n"
      "\n"
      "tap 2,,,7\n");
  EXPECT_TRUE(p.has_event);
  EXPECT_EQ(p.names, (std::vector<std::string>{"a", "b", "c"}));
  ASSERT_EQ(p.rows.size(), 2u);
  EXPECT_EQ(p.events, (std::vector<std::string>{"tap 1", "tap 2"}));
  EXPECT_EQ(p.rows[0][0], 0.5);
  EXPECT_TRUE(std::isnan(p.rows[0][1]));
  EXPECT_EQ(p.rows[0][2], 1e-3);
  EXPECT_TRUE(std::isnan(p.rows[1][0]) && std::isnan(p.rows[1][1]));  // the reader does not judge
  EXPECT_EQ(p.rows[1][2], 7.0);
}

TEST(ArrivalCsv, WithoutAnEventColumnEveryColumnIsASensorAndRowsAreNumbered) {
  const Parsed p = ParseArrivals("left,right\n1,2\n3,\n");
  EXPECT_FALSE(p.has_event);
  EXPECT_EQ(p.names, (std::vector<std::string>{"left", "right"}));
  EXPECT_EQ(p.events, (std::vector<std::string>{"1", "2"}));
}

TEST(ArrivalCsv, ErrorsNameFileLineAndColumn) {
  const std::pair<const char*, const char*> cases[] = {
      {"", "ev.csv: empty file: expected a header row of sensor names"},
      {"event,a\n1,2\n", "ev.csv:1: the header names 1 sensor column(s); arrival times need at least two"},
      {"a,b\n", "ev.csv:1: header only: the file has no events"},
      {"a,b\n1,2,3\n", "ev.csv:2: too many cells: 3 where the header has 2"},
      {"a,b\n1\n", "ev.csv:2: too few cells: 1 where the header has 2"},
      {"event,a,b\ne1,1,x2\n", "ev.csv:2:3: 'x2' is not a number (sensor b)"},
      {"a,b\n1,nan\n",
       "ev.csv:2:2: 'nan' is NaN or infinite; leave the cell empty where a sensor did not see the "
       "event (sensor b)"},
      {"a,a\n1,2\n", "ev.csv:1:2: duplicate sensor name 'a' (also column 1)"},
      {"\"a\",b\n1,2\n", "ev.csv:1:1: quoted header cell \"a\": quoting is not supported"},
  };
  for (const auto& [text, message] : cases) EXPECT_EQ(ArrivalsErrorOf(text), message) << text;
}

TEST(ArrivalCsv, MissingFileIsAnInputError) {
  try {
    ArrivalReader reader("/nonexistent/ev.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/ev.csv: cannot open file");
  }
}

}  // namespace
}  // namespace bodyschema

#include "server/net/openapi.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "server/io/sample_fields.hpp"
#include "server/live/history_row.hpp"

namespace psplab::net {
namespace {

TEST(OpenApi, TheSampleSchemaIsTheSampleFieldTable) {
  const auto doc = nlohmann::ordered_json::parse(openapi_document());
  const auto& properties = doc.at("components").at("schemas").at("Sample").at("properties");
  ASSERT_EQ(properties.size(), kSampleFieldCount);
  std::size_t i = 0;
  for (const auto& [name, schema] : properties.items()) {
    const SampleField& f = kSampleFieldTable[i++];
    EXPECT_EQ(name, f.name) << "in the table's order";
    EXPECT_EQ(schema.at("type"), f.whole ? "integer" : "number") << f.name;
    EXPECT_EQ(schema.at("description"), std::string(f.meaning) + " [" + std::string(f.unit) + "]") << f.name;
  }
}

TEST(OpenApi, AHistoryWindowsFieldsAreTheOnesTheHistoryKeeps) {
  const auto doc = nlohmann::json::parse(openapi_document());
  const auto& fields = doc.at("components").at("schemas").at("HistoryWindow").at("properties").at("fields");
  const auto& names = fields.at("items").at("enum");
  ASSERT_EQ(names.size(), live::kHistoryFields.size());
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(names[i], live::kHistoryFields[i]);
  const auto& window = doc.at("paths").at("/history").at("get").at("parameters")[1];
  EXPECT_EQ(window.at("name"), "window");
  EXPECT_EQ(window.at("schema").at("maximum"), 600);
}

}  // namespace
}  // namespace psplab::net

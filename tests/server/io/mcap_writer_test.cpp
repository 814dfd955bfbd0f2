// The writer's bytes read back by the specification's layout (https://mcap.dev/spec): magic,
// header, the data section's records, the data end's CRC, the summary, its offsets, the footer.
#include "server/io/mcap_writer.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "tests/server/io/mcap_testing.hpp"

namespace psplab {
namespace {

using testing::mcap_records;
using testing::McapBytes;
using testing::McapRecord;

McapBytes two_channel_file() {
  std::ostringstream out;
  McapWriter w(out, "", "psplab-test");
  const auto schema = w.add_schema("s", "jsonschema", "{}");
  const auto a = w.add_channel(schema, "/a", "json", {{"decimation", "1"}});
  const auto b = w.add_channel(schema, "/b", "json");
  w.add_message(a, 1000, "{\"x\":1}");
  w.add_message(b, 2000, "{\"y\":2}");
  w.add_message(a, 3000, "{\"x\":3}");
  w.finish();
  return {out.str()};
}

TEST(McapCrc, IsZlibsCrc32) {
  EXPECT_EQ(mcap_crc32("123456789"), 0xCBF43926u);  // the CRC-32 check value
  EXPECT_EQ(mcap_crc32("56789", mcap_crc32("1234")), 0xCBF43926u);
}

TEST(McapWriter, DataSectionIsMagicHeaderSchemaChannelsChunkIndexesDataEnd) {
  const McapBytes f = two_channel_file();
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GT(f.data.size(), 16u);
  EXPECT_EQ(f.data.substr(0, 8), magic);
  EXPECT_EQ(f.data.substr(f.data.size() - 8), magic);
  const std::size_t footer = f.footer();
  ASSERT_EQ(f.data[footer], 0x02);
  const std::uint64_t summary_start = f.u(footer + 9, 8);
  const auto data = mcap_records(f, 8, summary_start);
  std::vector<int> ops;
  for (const McapRecord& r : data) ops.push_back(r.op);
  EXPECT_EQ(ops, (std::vector<int>{0x01, 0x03, 0x04, 0x04, 0x06, 0x07, 0x07, 0x0F}));
  EXPECT_EQ(f.str(data[0].at), "");  // profile
  EXPECT_EQ(f.str(data[0].at + 4), "psplab-test");
  EXPECT_EQ(f.u(data[1].at, 2), 1u);  // schema id
  EXPECT_EQ(f.str(data[1].at + 2), "s");
  EXPECT_EQ(f.u(data[2].at, 2), 0u);  // channel id, schema id, topic
  EXPECT_EQ(f.u(data[2].at + 2, 2), 1u);
  EXPECT_EQ(f.str(data[2].at + 4), "/a");

  // The chunk: start, end, size, CRC, compression "", then its records: three messages.
  const McapRecord& chunk = data[4];
  EXPECT_EQ(f.u(chunk.at, 8), 1000u);
  EXPECT_EQ(f.u(chunk.at + 8, 8), 3000u);
  const std::size_t size = f.u(chunk.at + 16, 8);
  EXPECT_EQ(f.u(chunk.at + 28, 4), 0u);  // compression: empty
  EXPECT_EQ(f.u(chunk.at + 32, 8), size);
  const std::string inner = f.data.substr(chunk.at + 40, size);
  EXPECT_EQ(f.u(chunk.at + 24, 4), mcap_crc32(inner));
  const McapBytes c{inner};
  const auto messages = mcap_records(c, 0, inner.size());
  ASSERT_EQ(messages.size(), 3u);
  EXPECT_EQ(c.u(messages[2].at, 2), 0u);      // channel
  EXPECT_EQ(c.u(messages[2].at + 2, 4), 1u);  // its second message
  EXPECT_EQ(c.u(messages[2].at + 6, 8), 3000u);
  EXPECT_EQ(inner.substr(messages[2].at + 22, messages[2].length - 22), "{\"x\":3}");

  // Message index of channel 0: (1000, offset 0), (3000, offset of the third message).
  const McapRecord& index = data[5];
  EXPECT_EQ(f.u(index.at, 2), 0u);
  EXPECT_EQ(f.u(index.at + 2, 4), 32u);
  EXPECT_EQ(f.u(index.at + 6, 8), 1000u);
  EXPECT_EQ(f.u(index.at + 14, 8), 0u);
  EXPECT_EQ(f.u(index.at + 22, 8), 3000u);
  EXPECT_EQ(f.u(index.at + 30, 8), messages[2].at - 9);

  // Data end: the CRC of everything before it.
  EXPECT_EQ(f.u(data.back().at, 4), mcap_crc32(std::string_view(f.data).substr(0, data.back().at - 9)));
}

TEST(McapWriter, SummaryHasSchemasChannelsStatisticsChunkIndexesAndItsOffsetsAndCrc) {
  const McapBytes f = two_channel_file();
  const std::size_t footer = f.footer();
  const std::uint64_t summary_start = f.u(footer + 9, 8), offsets_start = f.u(footer + 17, 8);
  const auto summary = mcap_records(f, summary_start, offsets_start);
  std::vector<int> ops;
  for (const McapRecord& r : summary) ops.push_back(r.op);
  EXPECT_EQ(ops, (std::vector<int>{0x03, 0x04, 0x04, 0x0B, 0x08}));
  const McapRecord& stats = summary[3];
  EXPECT_EQ(f.u(stats.at, 8), 3u);       // messages
  EXPECT_EQ(f.u(stats.at + 8, 2), 1u);   // schemas
  EXPECT_EQ(f.u(stats.at + 10, 4), 2u);  // channels
  EXPECT_EQ(f.u(stats.at + 22, 4), 1u);  // chunks
  EXPECT_EQ(f.u(stats.at + 26, 8), 1000u);
  EXPECT_EQ(f.u(stats.at + 34, 8), 3000u);
  EXPECT_EQ(f.u(stats.at + 42, 4), 20u);  // two (channel, count) pairs
  EXPECT_EQ(f.u(stats.at + 46 + 2, 8), 2u);

  // The chunk index points at the chunk record and its message indexes.
  const McapRecord& ci = summary[4];
  const auto data = mcap_records(f, 8, summary_start);
  EXPECT_EQ(f.u(ci.at + 16, 8), data[4].at - 9);      // chunk start offset
  EXPECT_EQ(f.u(ci.at + 24, 8), data[4].length + 9);  // chunk length
  EXPECT_EQ(f.u(ci.at + 32, 4), 20u);
  EXPECT_EQ(f.u(ci.at + 36 + 2, 8), data[5].at - 9);  // channel 0's message index
  EXPECT_EQ(f.u(ci.at + 56, 8), data[5].length + data[6].length + 18);

  // Summary offsets: one per group, each at its first record.
  const auto offsets = mcap_records(f, offsets_start, footer);
  ASSERT_EQ(offsets.size(), 4u);
  EXPECT_EQ(f.u(offsets[1].at, 1), 0x04u);
  EXPECT_EQ(f.u(offsets[1].at + 1, 8), summary[1].at - 9);
  EXPECT_EQ(f.u(offsets[1].at + 9, 8), summary[1].length + summary[2].length + 18);
  // The footer's CRC: the summary, its offsets and the footer up to the CRC.
  EXPECT_EQ(f.u(footer + 25, 4),
            mcap_crc32(std::string_view(f.data).substr(summary_start, footer + 25 - summary_start)));
}

TEST(McapWriter, RefusesAMessageOnNoChannel) {
  std::ostringstream out;
  McapWriter w(out, "", "t");
  EXPECT_THROW(w.add_message(0, 1, "{}"), std::logic_error);
}

}  // namespace
}  // namespace psplab

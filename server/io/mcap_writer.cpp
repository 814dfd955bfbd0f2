#include "server/io/mcap_writer.hpp"

#include <array>
#include <stdexcept>

namespace psplab {
namespace {

// Record opcodes (the specification's "Records").
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

// Little-endian fields, strings and byte arrays with a u32 length, as the specification's primitives.
void put8(std::string& b, std::uint8_t v) { b.push_back(static_cast<char>(v)); }
void put16(std::string& b, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) put8(b, static_cast<std::uint8_t>(v >> (8 * i)));
}
void put32(std::string& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) put8(b, static_cast<std::uint8_t>(v >> (8 * i)));
}
void put64(std::string& b, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) put8(b, static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_string(std::string& b, std::string_view s) {
  put32(b, static_cast<std::uint32_t>(s.size()));
  b.append(s);
}

/// <opcode><u64 content length><content>.
std::string record(Op op, std::string_view content) {
  std::string r;
  put8(r, op);
  put64(r, content.size());
  r.append(content);
  return r;
}

constexpr auto kCrcTable = [] {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}();

}  // namespace

std::uint32_t mcap_crc32(std::string_view bytes, std::uint32_t crc) {
  crc = ~crc;
  for (const char ch : bytes) crc = kCrcTable[(crc ^ static_cast<std::uint8_t>(ch)) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

McapWriter::McapWriter(std::ostream& out, std::string_view profile, std::string_view library) : out_(out) {
  write(kMagic);
  std::string header;
  put_string(header, profile);
  put_string(header, library);
  write(record(kHeader, header));
}

void McapWriter::write(std::string_view bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  position_ += bytes.size();
  data_crc_ = mcap_crc32(bytes, data_crc_);
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  std::string content;
  put16(content, ++schema_count_);
  put_string(content, name);
  put_string(content, encoding);
  put_string(content, data);
  const std::string r = record(kSchema, content);
  flush_chunk();  // outside any chunk, before the messages that use it
  write(r);
  schemas_ += r;
  return schema_count_;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema, std::string_view topic, std::string_view message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  const std::uint16_t id = channel_count_++;
  std::string content, map;
  put16(content, id);
  put16(content, schema);
  put_string(content, topic);
  put_string(content, message_encoding);
  for (const auto& [key, value] : metadata) put_string(map, key), put_string(map, value);
  put_string(content, map);  // a map: its byte length, then its entries
  const std::string r = record(kChannel, content);
  flush_chunk();
  write(r);
  channels_ += r;
  sequences_.push_back(0);
  channel_counts_[id] = 0;
  return id;
}

void McapWriter::add_message(std::uint16_t channel, std::uint64_t log_time, std::string_view data) {
  if (finished_ || channel >= channel_count_) throw std::logic_error("mcap: message on no open channel");
  std::string content;
  put16(content, channel);
  put32(content, sequences_[channel]++);
  put64(content, log_time);
  put64(content, log_time);
  content.append(data);
  chunk_index_[channel].emplace_back(log_time, chunk_.size());
  chunk_ += record(kMessage, content);
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  start_time_ = std::min(start_time_, log_time);
  end_time_ = std::max(end_time_, log_time);
  ++message_count_;
  ++channel_counts_[channel];
  if (chunk_.size() >= kMcapChunkBytes) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  std::string content;
  put64(content, chunk_start_);
  put64(content, chunk_end_);
  put64(content, chunk_.size());       // uncompressed size
  put32(content, mcap_crc32(chunk_));  // uncompressed CRC
  put_string(content, "");             // no compression
  put64(content, chunk_.size());
  content += chunk_;
  ChunkIndex index{chunk_start_, chunk_end_, position_, 0, 0, chunk_.size(), {}};
  const std::string r = record(kChunk, content);
  index.length = r.size();
  write(r);
  const std::uint64_t indexes_start = position_;
  for (const auto& [channel, entries] : chunk_index_) {
    std::string body, array;
    put16(body, channel);
    for (const auto& [time, offset] : entries) put64(array, time), put64(array, offset);
    put32(body, static_cast<std::uint32_t>(array.size()));
    body += array;
    index.index_offsets[channel] = position_;
    write(record(kMessageIndex, body));
  }
  index.index_length = position_ - indexes_start;
  chunks_.push_back(std::move(index));
  chunk_.clear();
  chunk_index_.clear();
  chunk_start_ = UINT64_MAX;
  chunk_end_ = 0;
}

void McapWriter::finish() {
  if (finished_) return;
  flush_chunk();
  finished_ = true;
  std::string data_end;
  put32(data_end, data_crc_);
  write(record(kDataEnd, data_end));

  // The summary: one group per record kind, each named by a summary offset.
  std::string stats;
  put64(stats, message_count_);
  put16(stats, schema_count_);
  put32(stats, channel_count_);
  put32(stats, 0);  // attachments
  put32(stats, 0);  // metadata
  put32(stats, static_cast<std::uint32_t>(chunks_.size()));
  put64(stats, message_count_ ? start_time_ : 0);
  put64(stats, message_count_ ? end_time_ : 0);
  std::string counts;
  for (const auto& [channel, n] : channel_counts_) put16(counts, channel), put64(counts, n);
  put_string(stats, counts);
  std::string chunk_indexes;
  for (const ChunkIndex& c : chunks_) {
    std::string body, offsets;
    put64(body, c.start_time);
    put64(body, c.end_time);
    put64(body, c.offset);
    put64(body, c.length);
    for (const auto& [channel, offset] : c.index_offsets) put16(offsets, channel), put64(offsets, offset);
    put_string(body, offsets);
    put64(body, c.index_length);
    put_string(body, "");
    put64(body, c.size);  // compressed size = uncompressed
    put64(body, c.size);
    chunk_indexes += record(kChunkIndex, body);
  }
  const std::uint64_t summary_start = position_;
  std::uint32_t summary_crc = 0;
  std::string offsets;
  const std::string statistics = record(kStatistics, stats);
  const std::array<std::pair<Op, std::string_view>, 4> groups{
      {{kSchema, schemas_}, {kChannel, channels_}, {kStatistics, statistics}, {kChunkIndex, chunk_indexes}}};
  for (const auto& [op, group] : groups) {
    if (group.empty()) continue;
    std::string o;
    put8(o, op);
    put64(o, position_);
    put64(o, group.size());
    offsets += record(kSummaryOffset, o);
    summary_crc = mcap_crc32(group, summary_crc);
    write(group);
  }
  const std::uint64_t offsets_start = position_;
  summary_crc = mcap_crc32(offsets, summary_crc);
  write(offsets);
  std::string footer;
  put64(footer, summary_start);
  put64(footer, offsets_start);
  std::string footer_record = record(kFooter, footer + std::string(4, '\0'));
  footer_record.resize(footer_record.size() - 4);  // the CRC covers the footer up to its own field
  summary_crc = mcap_crc32(footer_record, summary_crc);
  put32(footer_record, summary_crc);
  write(footer_record);
  write(kMagic);
}

}  // namespace psplab

#pragma once
// A small MCAP writer (the format of https://mcap.dev/spec, major version 0): magic, header, then
// the data section of uncompressed chunks, each followed by its message indexes, the data end with
// the data section's CRC, a summary section (schemas, channels, statistics, chunk indexes), its
// summary offsets and the footer with the summary's CRC. It writes to a stream as it goes: a chunk
// leaves when it reaches kMcapChunkBytes; only the summary is kept until finish().
#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace psplab {

/// [bytes] of records a chunk collects before it is written.
inline constexpr std::size_t kMcapChunkBytes = 1u << 20;

/// CRC-32 (ISO-HDLC, zlib's) of `bytes`, continuing from `crc` (0 to start).
std::uint32_t mcap_crc32(std::string_view bytes, std::uint32_t crc = 0);

class McapWriter {
 public:
  /// Writes the magic and the header (`profile`: "" for none; `library`: the writer's name).
  McapWriter(std::ostream& out, std::string_view profile, std::string_view library);

  /// A schema (encoding e.g. "jsonschema"); returns its id (1, 2, …).
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  /// A channel on `schema` (0: none) with `message_encoding` e.g. "json"; returns its id (0, 1, …).
  std::uint16_t add_channel(std::uint16_t schema, std::string_view topic, std::string_view message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  /// A message of `channel` at `log_time` [ns] (also its publish time), into the open chunk.
  void add_message(std::uint16_t channel, std::uint64_t log_time, std::string_view data);
  /// Writes the last chunk, the data end, the summary and the footer; the writer takes no more.
  void finish();

 private:
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length, index_length, size;
    std::map<std::uint16_t, std::uint64_t> index_offsets;  ///< channel → its message index's file offset
  };
  void write(std::string_view bytes);
  void flush_chunk();

  std::ostream& out_;
  std::uint64_t position_ = 0;      ///< [bytes] written so far
  std::uint32_t data_crc_ = 0;      ///< of every byte written, until the data end
  std::string schemas_, channels_;  ///< the records, repeated in the summary
  std::uint16_t schema_count_ = 0, channel_count_ = 0;
  std::vector<std::uint32_t> sequences_;  ///< per channel: the next message's sequence number
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0, start_time_ = UINT64_MAX, end_time_ = 0;
  // The open chunk: its records, times and per-channel (log time, offset in the chunk) pairs.
  std::string chunk_;
  std::uint64_t chunk_start_ = UINT64_MAX, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndex> chunks_;
  bool finished_ = false;
};

}  // namespace psplab

#include "ros/bag_state.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <bzlib.h>
#include <geometry_msgs/PoseArray.h>
#include <roslz4/lz4s.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/String.h>

namespace sfrscc::ros_io {

namespace {

constexpr const char* kPosesSuffix = "/fibres/poses";
constexpr const char* kScenarioSuffix = "/scenario";

// ---------------------------------------------------------------- the bag's structure
//
// rosbag allocates what a bag's record headers declare before it checks anything (a chunk's
// uncompressed size, a message's length, a pose count), so a damaged or hostile bag of a few
// bytes can ask for gigabytes. The records are checked here first, against the file's size
// (format 2.0, http://wiki.ros.org/Bags/Format/2.0): every record is
//   int32 header_len, header (fields: int32 len, "name=value"), int32 data_len, data.

constexpr uint64_t kMaxChunkBytes = uint64_t{1} << 30;  // a chunk holds ~768 kB (rosbag record's default)
constexpr const char kBagMagic[] = "#ROSBAG V2.0\n";

enum BagOp : uint8_t {
  kMessageData = 0x02, kBagHeader = 0x03, kIndexData = 0x04, kChunk = 0x05, kChunkInfo = 0x06, kConnection = 0x07
};

constexpr uint64_t kMaxHeaderBytes = uint64_t{1} << 20;  // record headers hold a few fields

// The fields of a header (a record's, or the connection header a connection record holds as
// its data): each an int32 length, then "name=value" of that length, all within the header, as
// ros::Header::parse reads them (it checks neither a length against the header's end nor a
// field cut short). "" when the header holds what it declares, else what is wrong.
std::string header_fields(const std::string& h, std::map<std::string, std::string>* fields) {
  for (uint64_t p = 0; p < h.size();) {
    if (h.size() - p < 4) return "field cut short";
    uint32_t field_len = 0;
    std::memcpy(&field_len, h.data() + p, 4);
    p += 4;
    if (field_len > h.size() - p) return "field of " + std::to_string(field_len) + " bytes past its header";
    const auto eq = h.find('=', p);
    if (eq == std::string::npos || eq >= p + field_len) return "field without '='";
    if (fields != nullptr) (*fields)[h.substr(p, eq - p)] = h.substr(eq + 1, p + field_len - eq - 1);
    p += field_len;
  }
  return "";
}

struct Record {
  std::map<std::string, std::string> fields;
  uint64_t data_at = 0, data_len = 0, end = 0;
};

// A record's header fields and where its data lies, wholly within [at, limit) of a byte source
// (the file, or a chunk's uncompressed data): Source::bytes(at, n) and Source::u32(at).
template <class Source>
Record read_record(Source& src, uint64_t at, uint64_t limit, const std::string& where) {
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(where + ": damaged bag: record at byte " + std::to_string(at) + " " + what);
  };
  if (limit < at || limit - at < 4) fail("is cut short");
  const uint64_t header_len = src.u32(at);
  if (header_len > limit - at - 4 || header_len > kMaxHeaderBytes)
    fail("declares a header of " + std::to_string(header_len) + " bytes past the end");
  Record r;
  const std::string problem = header_fields(src.bytes(at + 4, header_len), &r.fields);
  if (!problem.empty()) fail("has a header " + problem);
  const uint64_t header_end = at + 4 + header_len;
  if (limit - header_end < 4) fail("is cut short before its data");
  r.data_len = src.u32(header_end);
  r.data_at = header_end + 4;
  if (r.data_len > limit - r.data_at) fail("declares " + std::to_string(r.data_len) + " bytes of data past the end");
  r.end = r.data_at + r.data_len;
  const auto op = r.fields.find("op");
  if (op == r.fields.end() || op->second.size() != 1) fail("has no op");
  return r;
}

// Reads record headers from the bag file without loading its data (a bag may be gigabytes).
class BagScanner {
 public:
  explicit BagScanner(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw std::runtime_error(path + ": cannot open the bag");
    in_.seekg(0, std::ios::end);
    size_ = uint64_t(in_.tellg());
  }
  uint64_t size() const { return size_; }
  std::string bytes(uint64_t at, uint64_t n) {
    std::string b(n, '\0');
    in_.seekg(std::streamoff(at));
    in_.read(b.data(), std::streamsize(n));
    if (!in_) throw std::runtime_error(path_ + ": cannot read the bag at byte " + std::to_string(at));
    return b;
  }
  uint32_t u32(uint64_t at) {
    const std::string b = bytes(at, 4);
    uint32_t v = 0;
    std::memcpy(&v, b.data(), 4);  // little-endian, as the format and x86
    return v;
  }
  Record record(uint64_t at, uint64_t limit) { return read_record(*this, at, limit, path_); }

 private:
  const std::string& path_;
  std::ifstream in_;
  uint64_t size_ = 0;
};

// A chunk's uncompressed data in memory (offsets are relative to its start, as an index's are).
struct ChunkBytes {
  std::string data;
  std::string bytes(uint64_t at, uint64_t n) const { return data.substr(at, n); }  // callers stay in range
  uint32_t u32(uint64_t at) const {
    uint32_t v = 0;
    std::memcpy(&v, data.data() + at, 4);
    return v;
  }
};

uint64_t field_uint(const Record& r, const std::string& name, std::size_t bytes, const std::string& where) {
  const auto f = r.fields.find(name);
  if (f == r.fields.end() || f->second.size() != bytes) throw std::runtime_error(where + ": field '" + name + "' missing or malformed");
  uint64_t v = 0;
  std::memcpy(&v, f->second.data(), bytes);
  return v;
}

// A compressed chunk's data as rosbag would decompress it (bzip2 or rosbag's LZ4 stream), into
// exactly the size its header declares (already capped at kMaxChunkBytes). The memory follows
// what the data decompresses to, not what the header declares (a damaged header of a few bytes
// can declare a gigabyte): bzip2 is decompressed as a stream into a buffer that grows with its
// output; LZ4 encodes at most 255 bytes per byte (a match's length costs a byte per 255), so an
// LZ4 chunk declaring more than 255 times its bytes cannot hold what it declares.
constexpr uint64_t kLz4MostBytesPerByte = 255;

std::optional<std::string> bz2_stream(std::string& packed, uint64_t unpacked) {
  bz_stream stream{};
  if (BZ2_bzDecompressInit(&stream, 0, 0) != BZ_OK) return std::nullopt;
  stream.next_in = packed.data();
  stream.avail_in = static_cast<unsigned int>(packed.size());
  std::string out(std::min<uint64_t>(unpacked, uint64_t{1} << 20), '\0');
  uint64_t done = 0;
  bool ended = false;
  for (;;) {
    char probe = 0;  // room for one byte more once the declared size is reached
    const bool full = done == out.size();
    if (full && out.size() < unpacked) out.resize(std::min<uint64_t>(unpacked, 2 * out.size()));
    const bool at_end = done == unpacked;
    stream.next_out = at_end ? &probe : out.data() + done;
    stream.avail_out = at_end ? 1u : static_cast<unsigned int>(out.size() - done);
    const unsigned int room = stream.avail_out;
    const int rc = BZ2_bzDecompress(&stream);
    const unsigned int wrote = room - stream.avail_out;
    if (at_end && wrote > 0) break;  // more than declared
    done += wrote;
    if (rc == BZ_STREAM_END) {
      ended = true;
      break;
    }
    if (rc != BZ_OK || (wrote == 0 && stream.avail_in == 0)) break;  // damaged, or cut short
  }
  BZ2_bzDecompressEnd(&stream);
  if (!ended || done != unpacked) return std::nullopt;
  out.resize(done);
  return out;
}

std::string uncompressed_chunk(std::string packed, const std::string& compression, uint64_t unpacked,
                               const std::string& where) {
  auto fail = [&] {
    throw std::runtime_error(where + ": a " + compression + " chunk that does not decompress to the " + std::to_string(unpacked) +
                             " bytes it declares");
  };
  if (compression == "bz2") {
    std::optional<std::string> out = bz2_stream(packed, unpacked);
    if (!out) fail();
    return std::move(*out);
  }
  if (compression != "lz4") throw std::runtime_error(where + ": unknown chunk compression '" + compression + "'");
  if (unpacked / kLz4MostBytesPerByte > packed.size()) fail();
  std::string out(unpacked, '\0');
  unsigned int got = static_cast<unsigned int>(unpacked);
  const int rc = roslz4_buffToBuffDecompress(packed.data(), static_cast<unsigned int>(packed.size()), out.data(), &got);
  if (rc != 0 || got != unpacked) fail();
  return out;
}

// Walks every record of the file (and of its uncompressed chunks): each within its container,
// each count within the data that holds its entries, each chunk's uncompressed size bounded.
void check_bag_structure(const std::string& path) {
  BagScanner bag(path);
  bool chunk_seen = false;
  std::map<uint64_t, uint64_t> message_conn;  // the last chunk's message records: offset -> connection
  // rosbag reads its index from index_pos on, record after record, and each chunk at the
  // chunk_pos of its chunk info, without checking that a record starts there (an offset into
  // the middle of one reads a header length from anywhere, and allocates it): both are
  // checked against the records walked here.
  std::set<uint64_t> record_starts, chunk_starts, chunk_positions;
  uint64_t index_pos = 0;
  const uint64_t size = bag.size();
  const uint64_t magic = sizeof kBagMagic - 1;
  if (size < magic || bag.bytes(0, magic) != kBagMagic) throw std::runtime_error(path + ": not a rosbag of format 2.0");
  for (uint64_t at = magic; at < size;) {
    const Record r = bag.record(at, size);
    const std::string where = path + ": damaged bag: record at byte " + std::to_string(at);
    record_starts.insert(at);
    switch (uint8_t(r.fields.at("op")[0])) {
      case kBagHeader:
        index_pos = field_uint(r, "index_pos", 8, where);
        if (index_pos > size) throw std::runtime_error(where + ": index_pos past the end");
        if (field_uint(r, "conn_count", 4, where) > size || field_uint(r, "chunk_count", 4, where) > size)
          throw std::runtime_error(where + ": more connections or chunks than the file has bytes");
        break;
      case kChunk: {
        chunk_starts.insert(at);
        const auto compression = r.fields.find("compression");
        const uint64_t unpacked = field_uint(r, "size", 4, where);
        if (compression == r.fields.end()) throw std::runtime_error(where + ": chunk without compression");
        if (unpacked > kMaxChunkBytes)
          throw std::runtime_error(where + ": chunk of " + std::to_string(unpacked) + " bytes (at most " +
                                   std::to_string(kMaxChunkBytes) + ")");
        ChunkBytes chunk;
        chunk.data = bag.bytes(r.data_at, r.data_len);
        if (compression->second == "none") {
          if (unpacked != r.data_len) throw std::runtime_error(where + ": uncompressed chunk whose size differs from its data");
        } else {
          chunk.data = uncompressed_chunk(chunk.data, compression->second, unpacked, where);
        }
        // The messages' records: rosbag reads a message at the offset its index gives without
        // checking that a record starts there (an offset into the middle of one, or past the
        // chunk, reads a header length from anywhere), so the offsets are checked below.
        message_conn.clear();
        for (uint64_t c = 0; c < chunk.data.size();) {
          const Record m = read_record(chunk, c, chunk.data.size(), where + " (chunk)");
          if (uint8_t(m.fields.at("op")[0]) == kMessageData) message_conn[c] = field_uint(m, "conn", 4, where);
          c = m.end;
        }
        chunk_seen = true;
        break;
      }
      case kIndexData: {
        const uint64_t count = field_uint(r, "count", 4, where), conn = field_uint(r, "conn", 4, where);
        if (count * 12 > r.data_len) throw std::runtime_error(where + ": more index entries than its data holds");
        if (field_uint(r, "ver", 4, where) != 1) throw std::runtime_error(where + ": index of an unknown version");
        if (!chunk_seen) throw std::runtime_error(where + ": an index before any chunk");
        // Entries of 12 bytes (time: uint32 s, uint32 ns; uint32 offset into the chunk before it).
        const std::string entries = bag.bytes(r.data_at, count * 12);
        for (uint64_t e = 0; e < count; ++e) {
          uint32_t offset = 0;
          std::memcpy(&offset, entries.data() + e * 12 + 8, 4);
          const auto m = message_conn.find(offset);
          if (m == message_conn.end() || m->second != conn)
            throw std::runtime_error(where + ": index entry " + std::to_string(e) + " points at byte " + std::to_string(offset) +
                                     " of its chunk, where no message of its connection starts");
        }
        break;
      }
      case kConnection: {
        // Its data is the connection header (topic, type, md5sum, message_definition), which
        // rosbag parses as a header when it opens the bag (readConnectionRecord, from index_pos
        // on): a field length past it reads past rosbag's buffer. (The copies inside chunks
        // rosbag only skips: an index entry must point at a message record, above.)
        if (r.data_len > kMaxHeaderBytes)
          throw std::runtime_error(where + ": a connection header of " + std::to_string(r.data_len) + " bytes");
        const std::string problem = header_fields(bag.bytes(r.data_at, r.data_len), nullptr);
        if (!problem.empty()) throw std::runtime_error(where + ": a connection header " + problem);
        break;
      }
      case kChunkInfo:
        if (field_uint(r, "count", 4, where) * 8 > r.data_len)
          throw std::runtime_error(where + ": more connection counts than its data holds");
        if (field_uint(r, "chunk_pos", 8, where) >= size) throw std::runtime_error(where + ": chunk_pos past the end");
        chunk_positions.insert(field_uint(r, "chunk_pos", 8, where));
        break;
      default: break;
    }
    at = r.end;
  }
  // index_pos 0: an unindexed bag, which rosbag refuses itself.
  if (index_pos != 0 && record_starts.count(index_pos) == 0)
    throw std::runtime_error(path + ": damaged bag: index_pos " + std::to_string(index_pos) + " is not the start of a record");
  for (const uint64_t chunk_pos : chunk_positions)
    if (chunk_starts.count(chunk_pos) == 0)
      throw std::runtime_error(path + ": damaged bag: chunk_pos " + std::to_string(chunk_pos) + " is not the start of a chunk");
}

// A message's serialized bytes, after its length is checked against what a bag can hold.
std::vector<uint8_t> message_bytes(const rosbag::MessageInstance& m, uint64_t most, const std::string& where) {
  const uint64_t n = m.size();
  if (n > most) throw std::runtime_error(where + ": a message of " + std::to_string(n) + " bytes (at most " + std::to_string(most) + ")");
  std::vector<uint8_t> bytes(n);
  ros::serialization::OStream out(bytes.data(), uint32_t(bytes.size()));
  m.write(out);
  return bytes;
}

// A PoseArray from its bytes: the pose count it declares must match the bytes that follow
// (7 float64 = 56 bytes a pose) before the poses are allocated.
geometry_msgs::PoseArray pose_array(std::vector<uint8_t>& bytes, const std::string& where) {
  auto fail = [&] { throw std::runtime_error(where + ": a geometry_msgs/PoseArray message that does not hold what it declares"); };
  const uint64_t n = bytes.size();
  if (n < 16) fail();
  uint32_t frame_len = 0, count = 0;
  std::memcpy(&frame_len, bytes.data() + 12, 4);
  if (frame_len > n - 16 || n - 16 - frame_len < 4) fail();
  std::memcpy(&count, bytes.data() + 16 + frame_len, 4);
  if (uint64_t(count) * 56 != n - 20 - frame_len) fail();
  geometry_msgs::PoseArray msg;
  ros::serialization::IStream in(bytes.data(), uint32_t(n));
  ros::serialization::deserialize(in, msg);
  return msg;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The node's namespace: the one prefix of a PoseArray topic named .../fibres/poses.
std::string node_namespace(const rosbag::Bag& bag, const std::string& path) {
  rosbag::View all(bag);
  std::set<std::string> found;
  for (const rosbag::ConnectionInfo* c : all.getConnections())
    if (c->datatype == "geometry_msgs/PoseArray" && ends_with(c->topic, kPosesSuffix))
      found.insert(c->topic.substr(0, c->topic.size() - std::string(kPosesSuffix).size()));
  if (found.empty())
    throw std::runtime_error(path + ": no .../fibres/poses topic (geometry_msgs/PoseArray) of sfrscc_dem_node");
  if (found.size() > 1) {
    std::ostringstream m;
    m << path << ": fibre poses of more than one node:";
    for (const auto& ns : found) m << " " << ns;
    throw std::runtime_error(m.str());
  }
  return *found.begin();
}

}  // namespace

apps::FibreState read_bag_state(const std::string& path, double time_s) {
  check_bag_structure(path);
  std::error_code error;
  const uint64_t file_bytes = std::filesystem::file_size(path, error);
  // A message lies in one chunk: at most a chunk's size (compressed chunks) or the file's.
  const uint64_t most = std::max<uint64_t>(file_bytes, kMaxChunkBytes);
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  try {
    const std::string ns = node_namespace(bag, path);
    apps::FibreState st;
    // Latched and published once; the last copy wins should a bag hold several.
    rosbag::View scenario(bag, rosbag::TopicQuery(ns + kScenarioSuffix));
    for (const rosbag::MessageInstance& m : scenario) {
      if (m.getDataType() != "std_msgs/String") continue;
      std::vector<uint8_t> bytes = message_bytes(m, most, path);
      std_msgs::String text;
      ros::serialization::IStream in(bytes.data(), uint32_t(bytes.size()));
      ros::serialization::deserialize(in, text);
      st.scenario_yaml = text.data;
    }
    if (st.scenario_yaml.empty())
      throw std::runtime_error(path + ": no " + ns + kScenarioSuffix +
                               " message (the node's resolved scenario, latched): record it with the fibre topics");
    // The recorder stores messages in arrival order, and the node publishes frames in
    // simulated-time order, so the last one taken is the newest.
    std::optional<geometry_msgs::PoseArray> chosen;
    rosbag::View poses(bag, rosbag::TopicQuery(ns + kPosesSuffix));
    for (const rosbag::MessageInstance& m : poses) {
      if (m.getDataType() != "geometry_msgs/PoseArray") continue;
      std::vector<uint8_t> bytes = message_bytes(m, most, path);
      geometry_msgs::PoseArray p = pose_array(bytes, path + ":" + ns + kPosesSuffix);
      if (time_s < 0 || p.header.stamp.toSec() <= time_s) chosen = std::move(p);
    }
    if (!chosen) {
      std::ostringstream m;
      m << path << ": no " << ns << kPosesSuffix << " message";
      if (time_s >= 0) m << " stamped at or before t = " << time_s << " s";
      throw std::runtime_error(m.str());
    }
    std::ostringstream source;
    source << path << ":" << ns << kPosesSuffix;
    st.source = source.str();
    st.time_s = chosen->header.stamp.toSec();
    for (const auto& p : chosen->poses) {
      st.centroid_m.emplace_back(p.position.x, p.position.y, p.position.z);
      st.orientation.emplace_back(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
    }
    bag.close();
    return st;
  } catch (const std::exception& e) {
    // rosbag's and roscpp's exceptions (and bad_alloc) in one line naming the bag; ours
    // already start with it.
    const std::string what = e.what();
    throw std::runtime_error(what.rfind(path + ":", 0) == 0 ? what : path + ": " + what);
  }
}

}  // namespace sfrscc::ros_io

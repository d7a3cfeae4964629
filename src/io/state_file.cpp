// The state file: explicit little-endian encoding, so a file is the same
// bytes on every machine, and a hash that catches truncation and corruption.
#include "bodyschema/state_file.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "bodyschema/error.hpp"
#include "bodyschema/output_file.hpp"
#include "bodyschema/sensor_names.hpp"

namespace bodyschema {
namespace {

constexpr char kMagic[8] = {'B', 'S', 'S', 'T', 'A', 'T', 'E', '\n'};
constexpr size_t kHeaderBytes = sizeof kMagic + 4 + 8;
// a payload larger than this is no state of ours (2^26 samples x a few sensors)
constexpr uint64_t kMaxPayloadBytes = uint64_t{1} << 40;

uint64_t Fnv1a64(const std::string& bytes, size_t begin, size_t end) {
  uint64_t hash = 0xcbf29ce484222325ull;
  for (size_t k = begin; k < end; ++k) {
    hash ^= static_cast<unsigned char>(bytes[k]);
    hash *= 0x100000001b3ull;
  }
  return hash;
}

class Writer {
 public:
  void U32(uint32_t v) { Bytes(v, 4); }
  void U64(uint64_t v) { Bytes(v, 8); }
  void I32(int32_t v) { U32(static_cast<uint32_t>(v)); }
  void I64(int64_t v) { U64(static_cast<uint64_t>(v)); }
  void F64(double v) { U64(std::bit_cast<uint64_t>(v)); }
  void String(const std::string& s) {
    U32(static_cast<uint32_t>(s.size()));
    out_ += s;
  }
  std::string& bytes() { return out_; }

 private:
  void Bytes(uint64_t v, int count) {
    for (int k = 0; k < count; ++k) out_ += static_cast<char>((v >> (8 * k)) & 0xff);
  }
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& bytes, size_t begin, size_t end, const std::string& name)
      : bytes_(bytes), at_(begin), end_(end), name_(name) {}
  uint32_t U32() { return static_cast<uint32_t>(Bytes(4)); }
  uint64_t U64() { return Bytes(8); }
  int32_t I32() { return static_cast<int32_t>(U32()); }
  int64_t I64() { return static_cast<int64_t>(U64()); }
  double F64() { return std::bit_cast<double>(U64()); }
  std::string String() {
    const uint32_t size = U32();
    Need(size);
    std::string s = bytes_.substr(at_, size);
    at_ += size;
    return s;
  }
  // `count` values read by `read`, after checking that they fit the payload
  template <typename T, typename F>
  std::vector<T> Values(uint64_t count, size_t bytes_each, F read) {
    if (count > (end_ - at_) / bytes_each) Fail("sizes disagree with the file's length");
    std::vector<T> out(count);
    for (T& v : out) v = read();
    return out;
  }
  // passes over `count` values, after checking that they fit the payload
  void Skip(uint64_t count, size_t bytes_each) {
    if (count > (end_ - at_) / bytes_each) Fail("sizes disagree with the file's length");
    at_ += count * bytes_each;
  }
  bool done() const { return at_ == end_; }
  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(name_, 0, 0, "bad state file: " + what);
  }

 private:
  void Need(uint64_t count) const {
    if (count > end_ - at_) Fail("sizes disagree with the file's length");
  }
  uint64_t Bytes(int count) {
    Need(count);
    uint64_t v = 0;
    for (int k = 0; k < count; ++k) {
      v |= static_cast<uint64_t>(static_cast<unsigned char>(bytes_[at_ + k])) << (8 * k);
    }
    at_ += count;
    return v;
  }
  const std::string& bytes_;
  size_t at_, end_;
  const std::string& name_;
};

}  // namespace

std::string SerializeState(const SavedState& saved) {
  return SerializeState(saved.state, saved.sensor_names, saved.last_time);
}

std::string SerializeState(const EstimatorState& s, const std::vector<std::string>& sensor_names,
                           double last_time) {
  if (static_cast<int>(sensor_names.size()) != s.num_sensors) {
    throw std::invalid_argument("SerializeState: one name per sensor is needed");
  }
  // a state the CLI could not resume is never written
  if (auto problem = SensorNamesProblem(sensor_names)) {
    throw std::invalid_argument("SerializeState: " + *problem);
  }
  // the header first, its length patched in at the end, in one buffer of the
  // file's size: no copy of the payload, no doubling past it
  size_t values = 0;
  for (const StateGroup& group : StateGroups()) {
    for (const StateArray& array : group.arrays) values += ArrayLength(group, array, s);
  }
  size_t name_bytes = 0;
  for (const std::string& name : sensor_names) name_bytes += 4 + name.size();
  Writer payload;
  payload.bytes().reserve(kHeaderBytes + 8 * values + name_bytes + 256 + 8);
  payload.bytes().append(kMagic, sizeof kMagic);
  payload.U32(kStateFileVersion);
  payload.U64(0);  // the payload's length, patched below
  payload.I32(s.options.window);
  payload.I32(s.options.max_lag);
  payload.I32(s.options.stride);
  payload.F64(s.options.rate);
  payload.I32(s.options.dim);
  payload.String(LagSearchBackendName(s.options.backend));
  payload.String(MapperKindName(s.options.mapper));
  payload.String(EstimatorMethodName(s.options.method));
  payload.U32(s.options.ego_turn ? 1 : 0);
  payload.U32(s.options.follow_changes ? 1 : 0);
  payload.I32(s.options.smoothing);
  payload.I32(s.options.neighbours);
  payload.I32(s.options.nearest_pairs);
  payload.I32(s.options.activity_window);
  payload.I32(s.num_sensors);
  for (const std::string& name : sensor_names) payload.String(name);
  payload.I32(s.ring_head);
  payload.I64(s.samples_seen);
  payload.I64(s.updates);
  // each stage's group: its length, the arrays the state keeps, its scalars
  for (const StateGroup& group : StateGroups()) {
    payload.U64(group.length(s));
    for (const StateArray& array : group.arrays) {
      if (ArrayLength(group, array, s) == 0) continue;
      if (array.reals) {
        for (double v : s.*array.reals) payload.F64(v);
      } else {
        for (int64_t v : s.*array.counts) payload.I64(v);
      }
    }
    for (const StateScalar& scalar : group.scalars) {
      if (scalar.real) {
        payload.F64(s.*scalar.real);
      } else {
        payload.I64(s.*scalar.count);
      }
    }
  }
  payload.F64(last_time);

  std::string& bytes = payload.bytes();
  const uint64_t length = bytes.size() - kHeaderBytes;
  for (int k = 0; k < 8; ++k) {
    bytes[sizeof kMagic + 4 + k] = static_cast<char>((length >> (8 * k)) & 0xff);
  }
  payload.U64(Fnv1a64(bytes, kHeaderBytes, bytes.size()));
  return std::move(bytes);
}

namespace {

// The payload's length in the header that begins `bytes`; throws InputError
// for another file, another version, or a header cut short.
uint64_t PayloadLength(const std::string& bytes, const std::string& name,
                       uint32_t* file_version = nullptr) {
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw InputError(name, 0, 0, "not a bodyschema state file");
  }
  if (bytes.size() < kHeaderBytes) throw InputError(name, 0, 0, "truncated state file");
  Reader header(bytes, sizeof kMagic, kHeaderBytes, name);
  const uint32_t version = header.U32();
  if (version < kOldestStateFileVersion || version > kStateFileVersion) {
    throw InputError(name, 0, 0,
                     "state file version " + std::to_string(version) + "; this bodyschema reads "
                     "versions " + std::to_string(kOldestStateFileVersion) + " to " +
                     std::to_string(kStateFileVersion));
  }
  const uint64_t length = header.U64();
  if (length > kMaxPayloadBytes) throw InputError(name, 0, 0, "truncated state file");
  if (file_version) *file_version = version;
  return length;
}

// Each group of StateGroups() the file's version holds, into `s` (whose
// options are read): the others start from zero.
void ReadGroups(uint32_t version, Reader* reader, EstimatorState* state) {
  Reader& in = *reader;
  EstimatorState& s = *state;
  for (const StateGroup& group : StateGroups()) {
    if (group.version > version) {
      AllocateGroup(group, &s);  // a stage the file's version did not keep
      continue;
    }
    const uint64_t length = in.U64();
    for (const StateArray& array : group.arrays) {
      // since version 11 an array the state does not keep is not written;
      // before, it was (zeros, or the similarity method's lag statistics of
      // body parts, which no longer run): passed over, it stays empty
      if (array.kept && !array.kept(s)) {
        if (version < 11) in.Skip(length, 8);
        continue;
      }
      if (array.reals) {
        s.*array.reals = in.Values<double>(length, 8, [&] { return in.F64(); });
      } else {
        s.*array.counts = in.Values<int64_t>(length, 8, [&] { return in.I64(); });
      }
    }
    for (const StateScalar& scalar : group.scalars) {
      if (scalar.real) {
        s.*scalar.real = in.F64();
      } else {
        s.*scalar.count = in.I64();
      }
    }
  }
}

}  // namespace

SavedState ParseState(const std::string& bytes, const std::string& name) {
  uint32_t version = 0;
  const uint64_t length = PayloadLength(bytes, name, &version);
  if (bytes.size() < kHeaderBytes + length + 8) {
    throw InputError(name, 0, 0, "truncated state file");
  }
  if (bytes.size() > kHeaderBytes + length + 8) {
    throw InputError(name, 0, 0, "bad state file: bytes after the end");
  }
  Reader hash(bytes, kHeaderBytes + length, bytes.size(), name);
  if (hash.U64() != Fnv1a64(bytes, kHeaderBytes, kHeaderBytes + length)) {
    throw InputError(name, 0, 0, "corrupted state file (checksum mismatch)");
  }

  Reader in(bytes, kHeaderBytes, kHeaderBytes + length, name);
  SavedState saved;
  EstimatorState& s = saved.state;
  s.options.window = in.I32();
  s.options.max_lag = in.I32();
  s.options.stride = in.I32();
  s.options.rate = in.F64();
  s.options.dim = in.I32();
  const std::string backend = in.String(), mapper = in.String(), method = in.String();
  if (!ParseLagSearchBackend(backend, &s.options.backend)) in.Fail("unknown backend " + backend);
  if (!ParseMapperKind(mapper, &s.options.mapper)) in.Fail("unknown mapper " + mapper);
  if (!ParseEstimatorMethod(method, &s.options.method)) in.Fail("unknown method " + method);
  const uint32_t ego_turn = in.U32();
  if (ego_turn > 1) in.Fail("bad ego_turn flag");
  s.options.ego_turn = ego_turn == 1;
  const uint32_t follow_changes = in.U32();
  if (follow_changes > 1) in.Fail("bad follow_changes flag");
  s.options.follow_changes = follow_changes == 1;
  if (version >= 5) {
    s.options.smoothing = in.I32();
    s.options.neighbours = in.I32();
  }
  // older files searched every pair
  s.options.nearest_pairs = version >= 7 ? in.I32() : 0;
  // before version 8 the activity's window was the smoothing
  s.options.activity_window = version >= 8 ? in.I32() : s.options.smoothing;
  s.num_sensors = in.I32();
  if (s.num_sensors < 1) in.Fail("no sensors");
  saved.sensor_names = in.Values<std::string>(static_cast<uint64_t>(s.num_sensors), 4,
                                              [&] { return in.String(); });
  if (auto problem = SensorNamesProblem(saved.sensor_names)) in.Fail(*problem);
  s.ring_head = in.I32();
  s.samples_seen = in.I64();
  s.updates = in.I64();
  ReadGroups(version, &in, &s);
  saved.last_time = in.F64();
  if (!std::isfinite(saved.last_time)) in.Fail("last time is not finite");
  if (!in.done()) in.Fail("bytes after the state");
  return saved;
}

void WriteStateFile(const std::string& path, const SavedState& saved) {
  WriteFileAtomically(path, SerializeState(saved));
}

SavedState ReadStateFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, 0, "cannot open file");
  // the header first, then no more than it announces (and one byte to see
  // any after the end), in chunks: /dev/zero or a lying header never makes
  // it read or allocate without bound
  std::string bytes;
  auto read_up_to = [&](uint64_t total) {
    constexpr uint64_t kChunk = uint64_t{1} << 26;
    while (bytes.size() < total && in) {
      const size_t before = bytes.size();
      bytes.resize(before + static_cast<size_t>(std::min(kChunk, total - before)));
      in.read(bytes.data() + before, static_cast<std::streamsize>(bytes.size() - before));
      bytes.resize(before + static_cast<size_t>(in.gcount()));
    }
    if (in.bad()) throw InputError(path, 0, 0, "read error");
  };
  read_up_to(kHeaderBytes);
  const uint64_t length = PayloadLength(bytes, path);
  read_up_to(kHeaderBytes + length + 8 + 1);
  return ParseState(bytes, path);
}

}  // namespace bodyschema

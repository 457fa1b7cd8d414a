#include "floe/wire.hpp"

#include <cstring>

namespace floe::wire {

namespace {

constexpr std::size_t kMaxName = 4096;
constexpr std::size_t kMaxText = 64u << 20;   // 64 MiB of YAML is certainly corrupt
constexpr std::size_t kMaxBlocks = 1u << 16;

template <class T>
void put(std::string& out, T v) {
  char buf[sizeof(T)];
  std::memcpy(buf, &v, sizeof(T));
  out.append(buf, sizeof(T));
}

void putString(std::string& out, const std::string& s, std::size_t max, const char* what) {
  if (s.size() > max) throw WireError(std::string("wire: ") + what + " too long to encode");
  put<std::uint32_t>(out, static_cast<std::uint32_t>(s.size()));
  out.append(s);
}

class Reader {
 public:
  Reader(const void* data, std::size_t size) : p_(static_cast<const char*>(data)), size_(size) {}
  template <class T>
  T get(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, p_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string string(std::size_t max, const char* what) {
    auto n = get<std::uint32_t>(what);
    if (n > max) throw WireError(std::string("wire: corrupt header: ") + what + " length " + std::to_string(n));
    need(n, what);
    std::string s(p_ + pos_, n);
    pos_ += n;
    return s;
  }
  std::size_t remaining() const { return size_ - pos_; }

 private:
  void need(std::size_t n, const char* what) const {
    if (size_ - pos_ < n)
      throw WireError(std::string("wire: truncated header (reading ") + what + " at byte " +
                      std::to_string(pos_) + " of " + std::to_string(size_) + ")");
  }
  const char* p_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

bool knownType(std::uint16_t t) {
  std::uint16_t base = t & static_cast<std::uint16_t>(~kReplyBit);
  if (t == static_cast<std::uint16_t>(Type::Error)) return true;
  return base >= static_cast<std::uint16_t>(Type::Hello) && base <= static_cast<std::uint16_t>(Type::SetMesh);
}

}  // namespace

const char* dtypeName(Dtype d) {
  switch (d) {
    case Dtype::Float64: return "float64";
    case Dtype::Int64: return "int64";
  }
  return "unknown";
}

const char* typeName(std::uint16_t type) {
  switch (static_cast<Type>(type & static_cast<std::uint16_t>(~kReplyBit))) {
    case Type::Hello: return "HELLO";
    case Type::Describe: return "DESCRIBE";
    case Type::Configure: return "CONFIGURE";
    case Type::Setup: return "SETUP";
    case Type::GetMesh: return "GET_MESH";
    case Type::Initialize: return "INITIALIZE";
    case Type::Step: return "STEP";
    case Type::Output: return "OUTPUT";
    case Type::Finalize: return "FINALIZE";
    case Type::Checkpoint: return "CHECKPOINT";
    case Type::Restore: return "RESTORE";
    case Type::SetMesh: return "SET_MESH";
    case Type::Error: return "ERROR";
  }
  return "UNKNOWN";
}

void encodeHeader(const Header& h, std::string& out) {
  out.clear();
  out.append(kMagic, 4);
  put<std::uint16_t>(out, h.version);
  put<std::uint16_t>(out, h.type);
  put<std::uint64_t>(out, h.step);
  put<double>(out, h.time);
  put<double>(out, h.dt);
  put<std::uint64_t>(out, h.aux);
  putString(out, h.name, kMaxName, "name");
  putString(out, h.text, kMaxText, "text");
  if (h.blocks.size() > kMaxBlocks) throw WireError("wire: too many blocks");
  put<std::uint32_t>(out, static_cast<std::uint32_t>(h.blocks.size()));
  for (const Block& b : h.blocks) {
    putString(out, b.name, kMaxName, "block name");
    put<std::uint32_t>(out, b.components);
    put<std::uint64_t>(out, b.count);
    put<std::uint8_t>(out, static_cast<std::uint8_t>(b.dtype));
  }
}

Header decodeHeader(const void* data, std::size_t size) {
  Reader r(data, size);
  char magic[4];
  for (char& c : magic) c = r.get<char>("magic");
  if (std::memcmp(magic, kMagic, 4) != 0) throw WireError("wire: not a floe message (bad magic)");
  Header h;
  h.version = r.get<std::uint16_t>("version");
  if (h.version != kProtocolVersion)
    throw WireError("wire: protocol version " + std::to_string(h.version) + " received, this build speaks " +
                    std::to_string(kProtocolVersion) + " (the peer was built from " +
                    (h.version < kProtocolVersion ? "an older" : "a newer") +
                    " floe: rebuild it from the same sources as this one)");
  h.type = r.get<std::uint16_t>("type");
  if (!knownType(h.type)) throw WireError("wire: unknown message type " + std::to_string(h.type));
  h.step = r.get<std::uint64_t>("step");
  h.time = r.get<double>("time");
  h.dt = r.get<double>("dt");
  h.aux = r.get<std::uint64_t>("aux");
  h.name = r.string(kMaxName, "name");
  h.text = r.string(kMaxText, "text");
  auto n = r.get<std::uint32_t>("block count");
  if (n > kMaxBlocks) throw WireError("wire: corrupt header: block count " + std::to_string(n));
  h.blocks.resize(n);
  for (Block& b : h.blocks) {
    b.name = r.string(kMaxName, "block name");
    b.components = r.get<std::uint32_t>("block components");
    b.count = r.get<std::uint64_t>("block count");
    const auto dtype = r.get<std::uint8_t>("block element type");
    if (dtype > static_cast<std::uint8_t>(Dtype::Int64))
      throw WireError("wire: corrupt header: block '" + b.name + "' element type " + std::to_string(dtype));
    b.dtype = static_cast<Dtype>(dtype);
    if (b.components == 0 || b.components > 1024 || b.count > (std::uint64_t(1) << 40))
      throw WireError("wire: corrupt header: block '" + b.name + "' shape " + std::to_string(b.count) + " x " +
                      std::to_string(b.components));
  }
  if (r.remaining() != 0) throw WireError("wire: corrupt header: " + std::to_string(r.remaining()) + " trailing bytes");
  return h;
}

void checkFrames(const Header& h, std::span<const std::size_t> frame_sizes) {
  if (frame_sizes.size() != h.blocks.size())
    throw WireError(std::string("wire: ") + typeName(h.type) + " message declares " + std::to_string(h.blocks.size()) +
                    " data blocks but carries " + std::to_string(frame_sizes.size()) + " data frames");
  for (std::size_t i = 0; i < frame_sizes.size(); ++i) {
    std::size_t expect = h.blocks[i].bytes();
    if (frame_sizes[i] != expect)
      throw WireError("wire: data frame '" + h.blocks[i].name + "' has " + std::to_string(frame_sizes[i]) +
                      " bytes, header says " + std::to_string(expect));
  }
}

}  // namespace floe::wire

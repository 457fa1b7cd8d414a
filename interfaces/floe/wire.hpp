// The wire format between the orchestrator and the modules (see interfaces/SCHEMA.md).
//
// A message is a ZeroMQ multipart message: frame 0 is a small binary header (type, step,
// time, names and the shape and element type of every data block), then one frame of raw
// little-endian values per data block: doubles, or 64-bit integers (cell connectivity).
// decode() checks everything (magic, protocol version, type, element types, frame count and
// sizes) and throws floe::wire::WireError with a clear message, never crashes.
#pragma once

#include <bit>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace floe::wire {

static_assert(std::endian::native == std::endian::little, "floe's wire format is little-endian");

// 2: a data block carries its element type (Float64 or Int64); cells travel as Int64.
// 1: every data block was doubles.
constexpr std::uint16_t kProtocolVersion = 2;
constexpr char kMagic[4] = {'F', 'L', 'O', 'E'};
constexpr std::uint16_t kReplyBit = 0x80;

enum class Type : std::uint16_t {
  Hello = 1,        // module -> orchestrator first (text: kind), orchestrator answers Hello|reply
  Describe = 2,     // reply text: the Description as YAML
  Configure = 3,    // name: key prefix ("modules.pd"), text: the module's section as YAML
  Setup = 4,        // reply dt: the module's stable time step
  GetMesh = 5,      // name: mesh; reply blocks "points" (n x 3) and "cells" (m x k, Int64), text: cell type
  Initialize = 6,   // dt: the common time step; reply like Step (step-0 outputs)
  Step = 7,         // blocks: input fields "mesh.field" and "global" (names in text); aux bit 0
                    // (kStepScalarsUnrecorded): the reply's scalars are not recorded; reply:
                    // output fields and "scalars" (names in text, one per line)
  Output = 8,       // name: output dir, text: instance name, aux: output index (bit 63: last)
  Finalize = 9,     // reply block "results" (names in text)
  Checkpoint = 10,  // name: file path
  Restore = 11,     // name: file path
  SetMesh = 12,     // name: an adopted mesh, text: cell type; blocks "points", "cells" (Int64)
  Error = 127,      // text: message, name: key path of a configuration error (may be empty)
};

// STEP's aux bit 0: the orchestrator records nothing of this step's scalars (not in results.h5,
// traffic.h5 or a stop test), so a module may skip diagnostics that only feed them (PD's strain
// energy). The "sum:" scalars are read every step (global sums), whatever the bit. Clear:
// recorded, which is what an orchestrator that never sets the bit means.
constexpr std::uint64_t kStepScalarsUnrecorded = 1;

const char* typeName(std::uint16_t type);
inline std::uint16_t replyOf(Type t) { return static_cast<std::uint16_t>(t) | kReplyBit; }

// The element type of a data block; both are 8 bytes.
enum class Dtype : std::uint8_t { Float64 = 0, Int64 = 1 };
const char* dtypeName(Dtype d);

struct Block {
  std::string name;
  std::uint32_t components = 1;
  std::uint64_t count = 0;
  Dtype dtype = Dtype::Float64;
  std::size_t values() const { return static_cast<std::size_t>(components) * count; }
  std::size_t bytes() const { return values() * 8; }
};

struct Header {
  std::uint16_t version = kProtocolVersion;
  std::uint16_t type = 0;
  std::uint64_t step = 0;
  double time = 0;
  double dt = 0;
  std::uint64_t aux = 0;
  std::string name;
  std::string text;
  std::vector<Block> blocks;
};

class WireError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Serialises a header into `out` (reused: no allocation once it is large enough).
void encodeHeader(const Header& header, std::string& out);
// Parses and checks a header frame. Throws WireError on anything malformed, including a
// protocol version other than kProtocolVersion (both versions named in the message; the
// version sits at the same place in every version, so an old peer is recognised as such).
Header decodeHeader(const void* data, std::size_t size);
// Checks that data frames match the header's blocks (count and byte sizes).
void checkFrames(const Header& header, std::span<const std::size_t> frame_sizes);

}  // namespace floe::wire

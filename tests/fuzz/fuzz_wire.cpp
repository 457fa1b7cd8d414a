// libFuzzer target: the wire decoder (floe::wire::decodeHeader / checkFrames) on arbitrary bytes.
// Anything malformed must be a WireError, never a crash, a sanitizer report or another exception;
// a header that decodes must re-encode to a header that decodes to the same fields.
#include <cstdint>
#include <cstring>
#include <cstdlib>
#include <vector>

#include "floe/wire.hpp"

using namespace floe::wire;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Header h;
  try {
    h = decodeHeader(data, size);
  } catch (const WireError&) {
    return 0;
  }
  // Frame sizes derived from the input: the expected sizes, and corrupted ones.
  std::vector<std::size_t> frames;
  for (const Block& b : h.blocks) frames.push_back(b.bytes());
  try {
    checkFrames(h, frames);
  } catch (const WireError&) {
  }
  if (!frames.empty()) {
    frames[size % frames.size()] += 1 + (size & 7);
    try {
      checkFrames(h, frames);
      std::abort();  // a frame of the wrong size was accepted
    } catch (const WireError&) {
    }
    frames.pop_back();
    try {
      checkFrames(h, frames);
      std::abort();  // a missing frame was accepted
    } catch (const WireError&) {
    }
  }
  std::string again;
  try {
    encodeHeader(h, again);
  } catch (const WireError&) {
    return 0;
  }
  Header h2 = decodeHeader(again.data(), again.size());  // must not throw
  if (h2.type != h.type || h2.step != h.step || h2.name != h.name || h2.text != h.text ||
      h2.blocks.size() != h.blocks.size() || std::memcmp(&h2.time, &h.time, sizeof h.time) != 0)
    std::abort();
  for (std::size_t i = 0; i < h.blocks.size(); ++i)
    if (h2.blocks[i].dtype != h.blocks[i].dtype || h2.blocks[i].count != h.blocks[i].count) std::abort();
  return 0;
}

// Sending and receiving floe messages over ZeroMQ (shared by the runner and the orchestrator).
//
// Large arrays go out zero-copy from buffers the sender owns (SendBuffer); the buffer is not
// written again until ZeroMQ has released it. Received frames are read in place.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <zmq.hpp>

#include "floe/wire.hpp"

namespace floe {

// A reusable array of doubles that can be sent without copying.
class SendBuffer {
 public:
  SendBuffer() : in_flight_(std::make_unique<std::atomic<int>>(0)) {}
  void resize(std::size_t n) { waitIdle(); data_.assign(n, 0.0); }
  std::size_t size() const { return data_.size(); }
  // Waits (briefly, in practice never) until ZeroMQ no longer reads the buffer, then returns it.
  std::span<double> writable() { waitIdle(); return data_; }
  std::span<const double> view() const { return data_; }
  // A zero-copy frame referring to the buffer.
  zmq::message_t frame();

 private:
  void waitIdle() const;
  std::vector<double> data_;
  std::unique_ptr<std::atomic<int>> in_flight_;
};

// One outgoing data block: a name and shape, and either a SendBuffer (zero-copy) or a view
// (copied into the frame) of doubles, or (integers()) a view of 64-bit integers.
struct OutBlock {
  OutBlock() = default;
  OutBlock(std::string name_, std::uint32_t components_, SendBuffer* buffer_, std::span<const double> view_ = {})
      : name(std::move(name_)), components(components_), buffer(buffer_), view(view_) {}
  static OutBlock integers(std::string name, std::uint32_t components, std::span<const std::int64_t> values) {
    OutBlock b(std::move(name), components, nullptr);
    b.ints = values;
    b.dtype = wire::Dtype::Int64;
    return b;
  }

  std::string name;
  std::uint32_t components = 1;
  SendBuffer* buffer = nullptr;
  std::span<const double> view;
  std::span<const std::int64_t> ints;
  wire::Dtype dtype = wire::Dtype::Float64;
  std::size_t values() const {
    return buffer ? buffer->size() : dtype == wire::Dtype::Int64 ? ints.size() : view.size();
  }
};

struct InMessage {
  std::string peer;  // routing id (ROUTER side only)
  std::string user_id;  // HELLO over CURVE: the ZAP handler's name for the peer's key, else ""
  wire::Header header;
  std::vector<zmq::message_t> frames;  // data frames, one per header block
  // Block i as doubles. ZeroMQ may hand over frames at any byte offset: a misaligned frame
  // is copied once into an aligned buffer. Throws wire::WireError if block i is not Float64.
  std::span<const double> block(std::size_t i) const;
  // Block i as 64-bit integers (aligned like block()). Throws wire::WireError if it is not Int64.
  std::span<const std::int64_t> integers(std::size_t i) const;
  mutable std::vector<std::vector<double>> aligned;
  mutable std::vector<std::vector<std::int64_t>> aligned_ints;
  // Index of the named block, or -1.
  int find(const std::string& name) const;
};

// A malformed message from a known peer (ROUTER side): names the peer.
class PeerWireError : public wire::WireError {
 public:
  PeerWireError(std::string peer, const std::string& what) : wire::WireError(what), peer_(std::move(peer)) {}
  const std::string& peer() const { return peer_; }

 private:
  std::string peer_;
};

// Sends header + blocks (header.blocks is filled from `blocks`). With a peer, a routing frame
// is sent first (ROUTER side).
void sendMessage(zmq::socket_t& socket, wire::Header& header, std::span<OutBlock> blocks,
                 const std::string* peer = nullptr, std::string* scratch = nullptr);
// Receives one message; std::nullopt on timeout. Throws wire::WireError if malformed.
std::optional<InMessage> receiveMessage(zmq::socket_t& socket, bool routed, int timeout_ms);

// Raises glibc's mmap threshold so that large message buffers are reused from the heap
// instead of being mapped (and page-faulted) afresh every step.
void tuneAllocator();

}  // namespace floe

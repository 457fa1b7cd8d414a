#include "floe/channel.hpp"

#include <malloc.h>

#include <cerrno>
#include <cstring>
#include <thread>

namespace floe {

namespace {
void releaseBuffer(void*, void* hint) { static_cast<std::atomic<int>*>(hint)->fetch_sub(1); }
}  // namespace

zmq::message_t SendBuffer::frame() {
  if (data_.empty()) return zmq::message_t();
  in_flight_->fetch_add(1);
  return zmq::message_t(data_.data(), data_.size() * sizeof(double), &releaseBuffer, in_flight_.get());
}

void SendBuffer::waitIdle() const {
  while (in_flight_->load() != 0) std::this_thread::yield();
}

namespace {
void checkDtype(const wire::Header& h, std::size_t i, wire::Dtype want) {
  const wire::Block& b = h.blocks.at(i);
  if (b.dtype != want)
    throw wire::WireError(std::string("wire: ") + wire::typeName(h.type) + " block '" + b.name + "' holds " +
                          wire::dtypeName(b.dtype) + " values, expected " + wire::dtypeName(want));
}
}  // namespace

std::span<const std::int64_t> InMessage::integers(std::size_t i) const {
  checkDtype(header, i, wire::Dtype::Int64);
  const zmq::message_t& f = frames.at(i);
  std::size_t n = f.size() / sizeof(std::int64_t);
  if (reinterpret_cast<std::uintptr_t>(f.data()) % alignof(std::int64_t) == 0)
    return {static_cast<const std::int64_t*>(f.data()), n};
  if (aligned_ints.size() < frames.size()) aligned_ints.resize(frames.size());
  aligned_ints[i].resize(n);
  std::memcpy(aligned_ints[i].data(), f.data(), f.size());
  return aligned_ints[i];
}

std::span<const double> InMessage::block(std::size_t i) const {
  checkDtype(header, i, wire::Dtype::Float64);
  const zmq::message_t& f = frames.at(i);
  std::size_t n = f.size() / sizeof(double);
  if (reinterpret_cast<std::uintptr_t>(f.data()) % alignof(double) == 0)
    return {static_cast<const double*>(f.data()), n};
  if (aligned.size() < frames.size()) aligned.resize(frames.size());
  aligned[i].resize(n);
  std::memcpy(aligned[i].data(), f.data(), f.size());
  return aligned[i];
}

int InMessage::find(const std::string& name) const {
  for (std::size_t i = 0; i < header.blocks.size(); ++i)
    if (header.blocks[i].name == name) return static_cast<int>(i);
  return -1;
}

void sendMessage(zmq::socket_t& socket, wire::Header& header, std::span<OutBlock> blocks, const std::string* peer,
                 std::string* scratch) {
  header.blocks.resize(blocks.size());
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    header.blocks[i].name = blocks[i].name;
    header.blocks[i].components = blocks[i].components;
    header.blocks[i].count = blocks[i].values() / blocks[i].components;
    header.blocks[i].dtype = blocks[i].buffer ? wire::Dtype::Float64 : blocks[i].dtype;
  }
  std::string local;
  std::string& h = scratch ? *scratch : local;
  wire::encodeHeader(header, h);
  if (peer) socket.send(zmq::buffer(*peer), zmq::send_flags::sndmore);
  socket.send(zmq::buffer(h), blocks.empty() ? zmq::send_flags::none : zmq::send_flags::sndmore);
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    auto flags = i + 1 < blocks.size() ? zmq::send_flags::sndmore : zmq::send_flags::none;
    if (blocks[i].buffer) {
      socket.send(blocks[i].buffer->frame(), flags);
    } else if (blocks[i].dtype == wire::Dtype::Int64) {
      zmq::message_t m(blocks[i].ints.size() * sizeof(std::int64_t));
      if (!blocks[i].ints.empty()) std::memcpy(m.data(), blocks[i].ints.data(), m.size());
      socket.send(m, flags);
    } else {
      zmq::message_t m(blocks[i].view.size() * sizeof(double));
      if (!blocks[i].view.empty()) std::memcpy(m.data(), blocks[i].view.data(), m.size());
      socket.send(m, flags);
    }
  }
}

std::optional<InMessage> receiveMessage(zmq::socket_t& socket, bool routed, int timeout_ms) {
  zmq::pollitem_t item{static_cast<void*>(socket), 0, ZMQ_POLLIN, 0};
  try {
    if (zmq::poll(&item, 1, std::chrono::milliseconds(timeout_ms)) == 0) return std::nullopt;
  } catch (const zmq::error_t& e) {
    if (e.num() == EINTR) return std::nullopt;  // a signal: the caller checks its flags
    throw;
  }
  std::vector<zmq::message_t> parts;
  while (true) {
    zmq::message_t m;
    if (!socket.recv(m, zmq::recv_flags::none)) throw wire::WireError("wire: receive interrupted");
    bool more = m.more();
    parts.push_back(std::move(m));
    if (!more) break;
  }
  InMessage msg;
  std::size_t first = 0;
  if (routed) {
    if (parts.size() < 2) throw wire::WireError("wire: message without routing frame");
    msg.peer = parts[0].to_string();
    first = 1;
  }
  if (parts.size() <= first) throw wire::WireError("wire: empty message");
  try {
    msg.header = wire::decodeHeader(parts[first].data(), parts[first].size());
    std::vector<std::size_t> sizes;
    for (std::size_t i = first + 1; i < parts.size(); ++i) sizes.push_back(parts[i].size());
    wire::checkFrames(msg.header, sizes);
  } catch (const wire::WireError& e) {
    if (!routed) throw;
    throw PeerWireError(msg.peer, e.what());
  }
  if (msg.header.type == static_cast<std::uint16_t>(wire::Type::Hello)) {
    const char* user = zmq_msg_gets(parts[first].handle(), "User-Id");
    if (user) msg.user_id = user;
  }
  for (std::size_t i = first + 1; i < parts.size(); ++i) msg.frames.push_back(std::move(parts[i]));
  return msg;
}

void tuneAllocator() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

}  // namespace floe

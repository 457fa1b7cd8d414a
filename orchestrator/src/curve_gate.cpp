#include "curve_gate.hpp"

#include <zmq.h>

#include <cstdint>
#include <cstdio>
#include <cstring>

namespace floe::orch {

namespace {

constexpr const char* kMonitorEndpoint = "inproc://floe-router-monitor";
// A refused key is said by the ZAP handler. Which end of a connection detects a mismatch first
// is a race: a failure without detail is said only while nothing more precise was.
constexpr int kMonitorEvents = ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL | ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL;

std::vector<zmq::message_t> receiveAll(zmq::socket_t& s) {
  std::vector<zmq::message_t> parts;
  while (true) {
    zmq::message_t m;
    if (!s.recv(m, zmq::recv_flags::none)) break;
    bool more = m.more();
    parts.push_back(std::move(m));
    if (!more) break;
  }
  return parts;
}

}  // namespace

void CurveGate::start(zmq::socket_t& router) {
  // The ZAP handler must be bound before the first keyed connection arrives: without one,
  // libzmq admits every CURVE client.
  zap_ = zmq::socket_t(ctx_, zmq::socket_type::rep);
  zap_.set(zmq::sockopt::linger, 0);
  zap_.bind("inproc://zeromq.zap.01");
  if (zmq_socket_monitor(router.handle(), kMonitorEndpoint, kMonitorEvents) != 0)
    throw zmq::error_t();
  thread_ = std::thread([this] { serve(); });
}

void CurveGate::stop() {
  if (!thread_.joinable()) return;
  stop_ = true;
  thread_.join();
}

std::string CurveGate::lastRefusal() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_refusal_;
}

void CurveGate::refused(const std::string& what) {
  // A refused peer retries every 100 ms: each distinct refusal is said once.
  std::lock_guard<std::mutex> lock(mutex_);
  if (what == last_refusal_) return;
  std::fprintf(stderr, "floe: refused %s\n", what.c_str());
  last_refusal_ = what;
}

void CurveGate::serve() {
  zmq::socket_t monitor(ctx_, zmq::socket_type::pair);
  monitor.set(zmq::sockopt::linger, 0);
  monitor.connect(kMonitorEndpoint);  // start() set the monitor up before this thread
  while (!stop_) {
    zmq::pollitem_t items[2] = {{zap_.handle(), 0, ZMQ_POLLIN, 0}, {monitor.handle(), 0, ZMQ_POLLIN, 0}};
    try {
      if (zmq::poll(items, 2, std::chrono::milliseconds(50)) == 0) continue;
    } catch (const zmq::error_t&) {
      continue;  // EINTR: the main thread handles signals
    }
    if (items[0].revents & ZMQ_POLLIN) {
      // ZAP request: version, request id, domain, address, routing id, mechanism, credentials.
      std::vector<zmq::message_t> req = receiveAll(zap_);
      std::string status = "400", text = "key not admitted", user;
      std::string domain = req.size() > 2 ? req[2].to_string() : "";
      std::string address = req.size() > 3 ? req[3].to_string() : "?";
      std::string mechanism = req.size() > 5 ? req[5].to_string() : "";
      char key[41] = {0};
      if (req.size() >= 7 && req[6].size() == 32)
        zmq_z85_encode(key, static_cast<const std::uint8_t*>(req[6].data()), 32);
      auto it = admitted_.find(domain);
      if (it != admitted_.end() && mechanism == "CURVE") {
        for (const auto& k : it->second)
          if (k.public_key == key) {
            status = "200";
            text = "OK";
            user = k.name;
          }
        if (status != "200")
          refused("a connection on " + domain + " from " + address + ": its key " + key +
                  " is not one of the module keys in the scene's keys: directory");
      } else if (it == admitted_.end() && mechanism == "NULL") {
        status = "200";  // an endpoint without keys (the local ipc socket): nothing to check
        text = "OK";
      }
      if (req.size() < 2) continue;
      zap_.send(zmq::str_buffer("1.0"), zmq::send_flags::sndmore);
      zap_.send(req[1], zmq::send_flags::sndmore);
      zap_.send(zmq::buffer(status), zmq::send_flags::sndmore);
      zap_.send(zmq::buffer(text), zmq::send_flags::sndmore);
      zap_.send(zmq::buffer(user), zmq::send_flags::sndmore);
      zap_.send(zmq::message_t(), zmq::send_flags::none);
    }
    if (items[1].revents & ZMQ_POLLIN) {
      // Monitor event: [uint16 event, uint32 value], then the endpoint.
      std::vector<zmq::message_t> ev = receiveAll(monitor);
      if (ev.size() < 2 || ev[0].size() < 6) continue;
      std::uint16_t event;
      std::uint32_t value;
      std::memcpy(&event, ev[0].data(), 2);
      std::memcpy(&value, static_cast<const char*>(ev[0].data()) + 2, 4);
      if (event == ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL) {
        if (lastRefusal().empty())
          refused("a connection on " + ev[1].to_string() +
                  ": it closed in the handshake (an unencrypted peer, or one without floe's public key)");
        continue;
      }
      refused("a connection on " + ev[1].to_string() + ": " +
              curve::handshakeFailure(event, static_cast<int>(value)));
    }
  }
}

}  // namespace floe::orch

// The orchestrator's side of CURVE (floe/curve.hpp): a ZAP handler that admits the module keys
// of each keyed endpoint's directory, and a monitor of the ROUTER socket that says which
// connection attempts failed their handshake (an unencrypted peer, a peer without floe's
// public key). One thread serves both; it answers within the ZAP protocol (RFC 27) only.
#pragma once

#include <atomic>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <zmq.hpp>

#include "floe/curve.hpp"

namespace floe::orch {

class CurveGate {
 public:
  explicit CurveGate(zmq::context_t& ctx) : ctx_(ctx) {}
  ~CurveGate() { stop(); }
  CurveGate(const CurveGate&) = delete;
  CurveGate& operator=(const CurveGate&) = delete;

  // Before start(): the keys admitted on connections whose ZAP domain is `domain`.
  void admit(const std::string& domain, std::vector<curve::NamedKey> keys) { admitted_[domain] = std::move(keys); }
  // Binds the ZAP handler and monitors `router` (call before binding the keyed endpoints).
  void start(zmq::socket_t& router);
  void stop();
  // What the last refused connection attempt was, or "" (for the "did not connect" message).
  std::string lastRefusal() const;

 private:
  void serve();
  void refused(const std::string& what);

  zmq::context_t& ctx_;
  std::map<std::string, std::vector<curve::NamedKey>> admitted_;
  zmq::socket_t zap_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::string last_refusal_;
};

}  // namespace floe::orch

// The wire format: every message type round-trips; malformed input gives a clear WireError;
// integer blocks (cells) come back exactly; a peer of the old protocol version 1 is refused.
#include <catch2/catch.hpp>

#include <cstring>

#include "floe/channel.hpp"
#include "floe/wire.hpp"

using namespace floe::wire;

namespace {
Header sample(std::uint16_t type) {
  Header h;
  h.type = type;
  h.step = 123456789012ULL;
  h.time = 1.25e-3;
  h.dt = 3.3e-8;
  h.aux = (1ULL << 63) | 7;
  h.name = "modules.pd";
  h.text = "line one\nline two: \xc3\xa9\n";
  h.blocks = {{"embedded.displacement", 3, 1000}, {"scalars", 1, 4}, {"cells", 8, 5, Dtype::Int64}};
  return h;
}

// A ROUTER (the orchestrator's side) and a DEALER named `peer` (a module) connected in-process.
struct SocketPair {
  zmq::context_t ctx{1};
  zmq::socket_t router{ctx, zmq::socket_type::router}, dealer{ctx, zmq::socket_type::dealer};
  SocketPair(const std::string& endpoint, const std::string& peer) {
    router.bind(endpoint);
    dealer.set(zmq::sockopt::routing_id, peer);
    dealer.connect(endpoint);
  }
};
}  // namespace

TEST_CASE("every message type round-trips through encode/decode", "[wire]") {
  const Type types[] = {Type::Hello, Type::Describe, Type::Configure, Type::Setup, Type::GetMesh, Type::Initialize,
                        Type::Step, Type::Output, Type::Finalize, Type::Checkpoint, Type::Restore, Type::Error};
  for (Type t : types) {
    for (std::uint16_t code : {static_cast<std::uint16_t>(t), replyOf(t)}) {
      if (t == Type::Error && code != static_cast<std::uint16_t>(t)) continue;
      Header h = sample(code);
      std::string bytes;
      encodeHeader(h, bytes);
      Header r = decodeHeader(bytes.data(), bytes.size());
      CHECK(r.type == code);
      CHECK(r.version == kProtocolVersion);
      CHECK(r.step == h.step);
      CHECK(r.time == h.time);
      CHECK(r.dt == h.dt);
      CHECK(r.aux == h.aux);
      CHECK(r.name == h.name);
      CHECK(r.text == h.text);
      REQUIRE(r.blocks.size() == 3);
      CHECK(r.blocks[0].name == "embedded.displacement");
      CHECK(r.blocks[0].components == 3);
      CHECK(r.blocks[0].count == 1000);
      CHECK(r.blocks[0].dtype == Dtype::Float64);
      CHECK(r.blocks[2].name == "cells");
      CHECK(r.blocks[2].components == 8);
      CHECK(r.blocks[2].count == 5);
      CHECK(r.blocks[2].dtype == Dtype::Int64);
      std::size_t sizes[] = {3000 * 8, 4 * 8, 40 * 8};
      CHECK_NOTHROW(checkFrames(r, sizes));
    }
  }
}

TEST_CASE("every truncation of a header is refused with a message", "[wire]") {
  std::string bytes;
  encodeHeader(sample(static_cast<std::uint16_t>(Type::Step)), bytes);
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    try {
      decodeHeader(bytes.data(), n);
      FAIL("a header truncated to " << n << " bytes was accepted");
    } catch (const WireError& e) {
      CHECK(std::strlen(e.what()) > 10);
    }
  }
  // Trailing bytes are refused too.
  std::string longer = bytes + "x";
  CHECK_THROWS_WITH(decodeHeader(longer.data(), longer.size()), Catch::Contains("trailing"));
}

TEST_CASE("wrong magic, protocol version and unknown types are refused", "[wire]") {
  std::string bytes;
  encodeHeader(sample(static_cast<std::uint16_t>(Type::Step)), bytes);
  std::string bad = bytes;
  bad[0] = 'X';
  CHECK_THROWS_WITH(decodeHeader(bad.data(), bad.size()), Catch::Contains("magic"));
  Header h = sample(static_cast<std::uint16_t>(Type::Hello));
  h.version = kProtocolVersion + 1;
  encodeHeader(h, bad);
  CHECK_THROWS_WITH(decodeHeader(bad.data(), bad.size()),
                    Catch::Contains("protocol version " + std::to_string(kProtocolVersion + 1) + " received") &&
                        Catch::Contains("built from a newer floe"));
  h = sample(99);
  encodeHeader(h, bad);
  CHECK_THROWS_WITH(decodeHeader(bad.data(), bad.size()), Catch::Contains("unknown message type 99"));
}

TEST_CASE("corrupt lengths and shapes are refused, random bytes never crash", "[wire]") {
  std::string bytes;
  encodeHeader(sample(static_cast<std::uint16_t>(Type::Step)), bytes);
  // The name length field sits after magic(4) version(2) type(2) step(8) time(8) dt(8) aux(8).
  std::string bad = bytes;
  std::uint32_t huge = 0xffffffffu;
  std::memcpy(&bad[40], &huge, 4);
  CHECK_THROWS_AS(decodeHeader(bad.data(), bad.size()), WireError);
  Header h = sample(static_cast<std::uint16_t>(Type::Step));
  h.blocks[0].components = 0;
  encodeHeader(h, bad);
  CHECK_THROWS_WITH(decodeHeader(bad.data(), bad.size()), Catch::Contains("shape"));
  // Fuzz: flip bytes; decode must either succeed or throw WireError.
  std::uint32_t seed = 12345;
  for (int i = 0; i < 20000; ++i) {
    std::string f = bytes;
    for (int k = 0; k < 3; ++k) {
      seed = seed * 1664525u + 1013904223u;
      f[seed % f.size()] = static_cast<char>(seed >> 24);
    }
    try {
      decodeHeader(f.data(), f.size());
    } catch (const WireError&) {
    }
  }
}

TEST_CASE("data frames must match the header", "[wire]") {
  Header h = sample(static_cast<std::uint16_t>(Type::Step));
  std::size_t wrong_count[] = {3000 * 8};
  CHECK_THROWS_WITH(checkFrames(h, wrong_count), Catch::Contains("declares 3 data blocks but carries 1"));
  std::size_t wrong_size[] = {3000 * 8 - 1, 32, 320};
  CHECK_THROWS_WITH(checkFrames(h, wrong_size), Catch::Contains("embedded.displacement"));
}

TEST_CASE("a message goes over ZeroMQ and comes back intact, zero-copy buffers included", "[wire]") {
  SocketPair sockets("inproc://t", "pd");
  auto &router = sockets.router, &dealer = sockets.dealer;
  floe::SendBuffer buf;
  buf.resize(300000);
  auto w = buf.writable();
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = 0.5 * static_cast<double>(i);
  std::vector<double> small{1.0, 2.0, 3.0};
  floe::OutBlock blocks[2] = {{"embedded.force", 3, &buf, {}}, {"scalars", 1, nullptr, small}};
  Header h;
  h.type = static_cast<std::uint16_t>(Type::Step);
  h.text = "a\nb\nc\n";
  floe::sendMessage(dealer, h, blocks);
  auto m = floe::receiveMessage(router, true, 2000);
  REQUIRE(m);
  CHECK(m->peer == "pd");
  REQUIRE(m->header.blocks.size() == 2);
  CHECK(m->header.blocks[0].count == 100000);
  auto b = m->block(0);
  REQUIRE(b.size() == 300000);
  CHECK(b[299999] == 0.5 * 299999);
  CHECK(m->block(1)[2] == 3.0);
  CHECK(m->find("scalars") == 1);
  CHECK(m->find("nope") == -1);
  // A malformed message names its sender.
  dealer.send(zmq::str_buffer("garbage"), zmq::send_flags::none);
  try {
    floe::receiveMessage(router, true, 2000);
    FAIL("garbage accepted");
  } catch (const floe::PeerWireError& e) {
    CHECK(e.peer() == "pd");
  }
}

TEST_CASE("an integer block (cells) round-trips exactly, and is never read as doubles", "[wire]") {
  SocketPair sockets("inproc://ints", "hull");
  auto &router = sockets.router, &dealer = sockets.dealer;
  // Values a double cannot hold (above 2^53) and a negative one: only an integer block keeps them.
  const std::vector<std::int64_t> cells = {0, 1, 2, (std::int64_t(1) << 53) + 1, -5, std::int64_t(1) << 62};
  const std::vector<double> points = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  floe::OutBlock blocks[2] = {{"points", 3, nullptr, points}, floe::OutBlock::integers("cells", 3, cells)};
  Header h;
  h.type = replyOf(Type::GetMesh);
  h.text = "tri3";
  floe::sendMessage(dealer, h, blocks);
  auto m = floe::receiveMessage(router, true, 2000);
  REQUIRE(m);
  REQUIRE(m->header.blocks.size() == 2);
  CHECK(m->header.blocks[0].dtype == Dtype::Float64);
  CHECK(m->header.blocks[1].dtype == Dtype::Int64);
  CHECK(m->header.blocks[1].components == 3);
  CHECK(m->header.blocks[1].count == 2);
  auto c = m->integers(1);
  REQUIRE(c.size() == cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) CHECK(c[i] == cells[i]);
  auto p = m->block(0);
  REQUIRE(p.size() == points.size());
  CHECK(p[7] == 1.0);
  // Asking for the other element type is an error naming the block.
  CHECK_THROWS_WITH(m->block(1), Catch::Contains("'cells' holds int64 values, expected float64"));
  CHECK_THROWS_WITH(m->integers(0), Catch::Contains("'points' holds float64 values, expected int64"));
  // An unknown element type in the header is refused.
  Header bad = sample(static_cast<std::uint16_t>(Type::Step));
  std::string bytes;
  encodeHeader(bad, bytes);
  bytes.back() = 7;  // the last block's element type
  CHECK_THROWS_WITH(decodeHeader(bytes.data(), bytes.size()), Catch::Contains("block 'cells' element type 7"));
}

TEST_CASE("a header of protocol version 1 (an old module) is refused naming both versions", "[wire]") {
  // Version 1's layout, written out here as an old module wrote it: the same fields, and per
  // block name, components and count but no element type.
  auto put = [](std::string& out, const auto& v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); };
  std::string v1 = "FLOE";
  put(v1, std::uint16_t{1});
  put(v1, static_cast<std::uint16_t>(Type::Hello));
  put(v1, std::uint64_t{0});
  put(v1, 0.0);
  put(v1, 0.0);
  put(v1, std::uint64_t{0});
  put(v1, std::uint32_t{0});  // name
  const std::string text = "oscillator\noscillators";
  put(v1, static_cast<std::uint32_t>(text.size()));
  v1 += text;
  put(v1, std::uint32_t{0});  // no blocks
  CHECK(kProtocolVersion == 2);
  CHECK_THROWS_WITH(decodeHeader(v1.data(), v1.size()),
                    Catch::Contains("protocol version 1 received, this build speaks 2") &&
                        Catch::Contains("built from an older floe"));
}

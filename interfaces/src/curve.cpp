#include "floe/curve.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zmq.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace floe::curve {

namespace fs = std::filesystem;

namespace {

std::string path(const std::string& dir, const std::string& name, bool secret) {
  return (fs::path(dir) / (name + (secret ? ".key_secret" : ".key"))).string();
}

bool validZ85Key(const std::string& k) {
  if (k.size() != 40) return false;
  std::uint8_t raw[32];
  return zmq_z85_decode(raw, k.c_str()) != nullptr;
}

std::string header(const std::string& name, bool secret) {
  char when[64];
  std::time_t t = std::time(nullptr);
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&t));
  std::string s = "#   ****  Generated on " + std::string(when) + " by floe keys  ****\n";
  if (secret)
    s += "#   ZeroMQ CURVE **Secret** Certificate\n"
         "#   DO NOT PROVIDE THIS FILE TO OTHER USERS nor change its permissions.\n";
  else
    s += "#   ZeroMQ CURVE Public Certificate\n"
         "#   Exchange securely, or use a secure mechanism to verify the contents\n"
         "#   of this file after exchange.\n";
  s += "\nmetadata\n    name = \"" + name + "\"\ncurve\n";
  return s;
}

void writeFile(const std::string& file, const std::string& text, mode_t mode) {
  // Created with its final mode (a secret is never readable by others, not even for a moment),
  // and only if it does not exist (O_EXCL).
  mode_t old = umask(0);
  FILE* f = nullptr;
  int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL, mode);
  const int err = errno;
  umask(old);
  if (fd < 0 && err == EEXIST) throw std::runtime_error(file + ": exists (floe keys never overwrites a key)");
  if (fd >= 0) f = fdopen(fd, "w");
  if (!f) throw std::runtime_error(file + ": cannot be written");
  bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  ok = std::fclose(f) == 0 && ok;
  if (!ok) throw std::runtime_error(file + ": cannot be written");
}

// The quoted value of `key = "..."` in a certificate file, or "".
std::string field(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    auto p = line.find_first_not_of(" \t");
    if (p == std::string::npos || line.compare(p, key.size(), key) != 0) continue;
    auto q1 = line.find('"', p + key.size());
    auto q2 = q1 == std::string::npos ? q1 : line.find('"', q1 + 1);
    if (q2 == std::string::npos) return "";
    return line.substr(q1 + 1, q2 - q1 - 1);
  }
  return "";
}

KeyPair read(const std::string& dir, const std::string& name, bool secret) {
  std::string file = path(dir, name, secret);
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot be read (keys are made by `floe keys DIR`)");
  std::stringstream ss;
  ss << in.rdbuf();
  KeyPair k;
  k.public_key = field(ss.str(), "public-key");
  if (!validZ85Key(k.public_key)) throw std::runtime_error(file + ": no valid public-key (40 Z85 characters)");
  if (secret) {
    k.secret_key = field(ss.str(), "secret-key");
    if (!validZ85Key(k.secret_key)) throw std::runtime_error(file + ": no valid secret-key (40 Z85 characters)");
    char derived[41];
    if (zmq_curve_public(derived, k.secret_key.c_str()) != 0 || k.public_key != derived)
      throw std::runtime_error(file + ": its public-key is not that of its secret-key");
  }
  return k;
}

}  // namespace

KeyPair generate() {
  char pub[41], sec[41];
  if (!zmq_has("curve") || zmq_curve_keypair(pub, sec) != 0)
    throw std::runtime_error("this libzmq was built without CURVE (libsodium): no keys can be made");
  return {pub, sec};
}

void writePair(const std::string& dir, const std::string& name, const KeyPair& pair) {
  std::string pub = path(dir, name, false), sec = path(dir, name, true);
  for (const std::string& f : {pub, sec})
    if (fs::exists(f)) throw std::runtime_error(f + ": exists (floe keys never overwrites a key)");
  writeFile(sec, header(name, true) + "    public-key = \"" + pair.public_key + "\"\n    secret-key = \"" +
                     pair.secret_key + "\"\n",
            0600);
  writeFile(pub, header(name, false) + "    public-key = \"" + pair.public_key + "\"\n", 0644);
}

KeyPair readPublic(const std::string& dir, const std::string& name) { return read(dir, name, false); }
KeyPair readSecret(const std::string& dir, const std::string& name) { return read(dir, name, true); }

std::vector<NamedKey> admittedKeys(const std::string& dir) {
  std::vector<NamedKey> keys;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() != ".key") continue;
    std::string name = e.path().stem().string();
    if (name == kServerName) continue;
    keys.push_back({name, readPublic(dir, name).public_key});
  }
  std::sort(keys.begin(), keys.end(), [](const NamedKey& a, const NamedKey& b) { return a.name < b.name; });
  return keys;
}

std::string checkServerDir(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return "'" + dir + "' is not a directory (make one with `floe keys " + dir + "`)";
  try {
    readSecret(dir, kServerName);
    if (admittedKeys(dir).empty())
      return "'" + dir + "' holds no module key (<name>.key besides floe.key; `floe keys` writes module.key)";
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string handshakeFailure(int event, int value) {
  if (event == ZMQ_EVENT_HANDSHAKE_FAILED_AUTH)
    return "its key was refused (ZAP status " + std::to_string(value) + ")";
  if (event == ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL) {
    switch (value) {
      case ZMQ_PROTOCOL_ERROR_ZMTP_MECHANISM_MISMATCH:
        return "the two ends disagree on encryption (one uses CURVE keys, the other none)";
      case ZMQ_PROTOCOL_ERROR_ZMTP_CRYPTOGRAPHIC:
        return "the CURVE handshake failed: the client does not have this server's public key";
      default:
      {
        std::ostringstream s;
        s << "protocol error 0x" << std::hex << static_cast<unsigned>(value) << " in the handshake";
        return s.str();
      }
    }
  }
  return "the connection closed during the handshake";
}

bool isLoopbackTcp(const std::string& endpoint) {
  if (endpoint.rfind("tcp://", 0) != 0) return false;
  std::string rest = endpoint.substr(6);
  std::string host;
  if (!rest.empty() && rest[0] == '[') {
    auto close = rest.find(']');
    if (close == std::string::npos) return false;
    host = rest.substr(1, close - 1);
  } else {
    auto colon = rest.rfind(':');
    host = colon == std::string::npos ? rest : rest.substr(0, colon);
  }
  if (host == "localhost" || host == "::1" || host == "lo") return true;
  if (host.rfind("127.", 0) != 0) return false;
  return std::all_of(host.begin(), host.end(), [](char c) { return (c >= '0' && c <= '9') || c == '.'; });
}

}  // namespace floe::curve

// ZeroMQ CURVE keys for links between floe and modules on other hosts (docs/running.md,
// "Modules on other hosts"). `floe keys DIR` writes the key files; the orchestrator (a CURVE
// server, with a ZAP handler that admits the client keys of DIR) and a module started by hand
// with `--keys DIR` (a CURVE client that checks floe's public key) read them.
//
// Files, in CZMQ's certificate format (so that zcert tools read them):
//   DIR/floe.key, DIR/floe.key_secret        the orchestrator's pair
//   DIR/<name>.key, DIR/<name>.key_secret    a module's pair: `module` (shared by every module)
//                                            or one per instance name
// A secret file is created with mode 0600 and DIR with 0700. A module host needs floe.key and
// its own pair, never floe.key_secret.
#pragma once

#include <string>
#include <vector>

namespace floe::curve {

struct KeyPair {
  std::string public_key;  // Z85, 40 characters
  std::string secret_key;  // Z85, 40 characters; empty when read from a public file
};

inline constexpr const char* kServerName = "floe";
inline constexpr const char* kSharedModuleName = "module";

// A fresh key pair (zmq_curve_keypair). Throws std::runtime_error if libzmq has no CURVE.
KeyPair generate();
// Writes DIR/<name>.key and DIR/<name>.key_secret. Throws, naming the file, if one exists
// (keys are never overwritten) or cannot be written.
void writePair(const std::string& dir, const std::string& name, const KeyPair& pair);
// Reads DIR/<name>.key (public only) or DIR/<name>.key_secret (both keys). Throws
// std::runtime_error naming the file when it is missing or malformed.
KeyPair readPublic(const std::string& dir, const std::string& name);
KeyPair readSecret(const std::string& dir, const std::string& name);

// The module keys that DIR admits: every DIR/<name>.key except floe.key, sorted by name.
struct NamedKey {
  std::string name;
  std::string public_key;
};
std::vector<NamedKey> admittedKeys(const std::string& dir);

// Checks a key directory as the orchestrator needs it: floe.key_secret, and at least one
// module key. Returns "" or what is wrong.
std::string checkServerDir(const std::string& dir);

// Words for a failed handshake, from a ZeroMQ monitor event (ZMQ_EVENT_HANDSHAKE_FAILED_*)
// and its value (a ZMQ_PROTOCOL_ERROR_* code, or the ZAP status code).
std::string handshakeFailure(int event, int value);

// True when a tcp:// endpoint's host is a loopback address (127.0.0.0/8, localhost, [::1]).
bool isLoopbackTcp(const std::string& endpoint);

}  // namespace floe::curve

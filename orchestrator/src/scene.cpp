#include "scene.hpp"

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <set>
#include <fstream>
#include <sstream>

#include "floe/curve.hpp"
#include "floe/module.hpp"
#include "floe/params.hpp"
#include "mapping_registry.hpp"

namespace floe::orch {

namespace {

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw SceneError(path + ": cannot read the scene file");
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

bool isIndex(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

// A module started by hand: plain tcp only on loopback (or with insecure: true); keys name a
// directory that floe can serve from; modules sharing an endpoint share its security.
void checkLinkSecurity(const ModuleSpec& ms, const Params& m, const std::vector<ModuleSpec>& before) {
  if (ms.connect.empty()) {
    if (!ms.keys.empty())
      throw ConfigError(m.keyPath("keys"), "applies to a module started by hand only (with connect:)");
    if (ms.insecure)
      throw ConfigError(m.keyPath("insecure"), "applies to a module started by hand only (with connect:)");
    return;
  }
  if (!ms.keys.empty()) {
    if (ms.insecure) throw ConfigError(m.keyPath("insecure"), "contradicts keys: (CURVE encrypts the link)");
    std::string why = curve::checkServerDir(ms.keys);
    if (!why.empty()) throw ConfigError(m.keyPath("keys"), why);
  } else if (ms.connect.rfind("tcp://", 0) == 0 && !curve::isLoopbackTcp(ms.connect) && !ms.insecure) {
    throw ConfigError(m.keyPath("connect"),
                      "plain tcp on a non-loopback address ('" + ms.connect +
                          "') is neither authenticated nor encrypted: name a key directory (keys: DIR, made by "
                          "`floe keys DIR`), or say insecure: true");
  }
  for (const ModuleSpec& o : before)
    if (o.connect == ms.connect && (o.keys != ms.keys || o.insecure != ms.insecure))
      throw ConfigError(m.keyPath(ms.keys != o.keys ? "keys" : "insecure"),
                        "module '" + o.name + "' listens on the same endpoint " + ms.connect +
                            " with other security: modules sharing an endpoint share its keys");
}

// `launcher: [WORD, ...]`: a non-empty list of words (numbers are words too: taskset -c 1).
std::vector<std::string> readLauncher(const Params& m) {
  std::vector<std::string> words;
  if (!m.has("launcher")) return words;
  m.accept("launcher");
  const YAML::Node n = m.node()["launcher"];
  if (!n.IsSequence() || n.size() == 0)
    throw ConfigError(m.keyPath("launcher"), "must be a non-empty list of words, e.g. [taskset, -c, 1]");
  for (const auto& w : n) {
    if (!w.IsScalar() || w.Scalar().empty())
      throw ConfigError(m.keyPath("launcher"), "must be a non-empty list of words, e.g. [taskset, -c, 1]");
    words.push_back(w.Scalar());
  }
  return words;
}

// "pd/embedded.force" -> FieldRef
FieldRef parseRef(const std::string& s, const std::string& key, const SceneFile& sf) {
  auto slash = s.find('/');
  auto dot = s.rfind('.');
  if (slash == std::string::npos || dot == std::string::npos || dot < slash || slash == 0 || dot == slash + 1 ||
      dot + 1 == s.size())
    throw SceneError(sf.error(key, "must be INSTANCE/MESH.FIELD (e.g. fem/interface.displacement), got '" + s + "'"));
  return {s.substr(0, slash), s.substr(slash + 1, dot - slash - 1), s.substr(dot + 1)};
}

}  // namespace

SceneFile::SceneFile(const std::string& file, const std::vector<std::string>& overrides) : file_(file) {
  std::string text = readFile(file);
  try {
    root_ = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw SceneError(file + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (!root_.IsMap()) throw SceneError(file + ": a scene must be a YAML map of sections (modules, time, ...)");
  indexLines(root_, "");

  for (const std::string& o : overrides) {
    auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw SceneError(file + " (--set " + o + "): expected KEY=VALUE, e.g. time.steps=100");
    std::string key = o.substr(0, eq);
    YAML::Node value;
    try {
      value = YAML::Load(o.substr(eq + 1));
    } catch (const YAML::ParserException& e) {
      throw SceneError(file + " (--set " + key + "): value is not valid YAML: " + e.msg);
    }
    std::vector<std::string> parts = split(key, '.');
    // Walk down by reference semantics of YAML::Node (nodes share their data).
    YAML::Node cur = root_;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const std::string& p = parts[i];
      if (p.empty()) throw SceneError(file + " (--set " + key + "): empty key segment");
      bool last = i + 1 == parts.size();
      if (cur.IsSequence()) {
        if (!isIndex(p) || std::stoul(p) >= cur.size())
          throw SceneError(file + " (--set " + key + "): '" + p + "' is not an index of that list (size " +
                           std::to_string(cur.size()) + ")");
        if (last) {
          cur[std::stoul(p)] = value;
        } else {
          YAML::Node next = cur[std::stoul(p)];
          cur.reset(next);
        }
      } else {
        if (!cur.IsMap() && !cur.IsNull())
          throw SceneError(file + " (--set " + key + "): '" + p + "' is below a value that is not a map");
        if (last) {
          cur[p] = value;
        } else {
          if (!cur[p]) cur[p] = YAML::Node(YAML::NodeType::Map);
          YAML::Node next = cur[p];
          cur.reset(next);
        }
      }
    }
    overridden_.push_back(key);
  }
}

void SceneFile::indexLines(const YAML::Node& node, const std::string& path) {
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      std::string key = it->first.Scalar();
      std::string p = path.empty() ? key : path + "." + key;
      if (!seen.insert(key).second)
        throw SceneError(file_ + ":" + std::to_string(it->first.Mark().line + 1) + ": " + p +
                         ": duplicate key (first on line " + std::to_string(lines_[p]) + ")");
      lines_[p] = it->first.Mark().line + 1;
      indexLines(it->second, p);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      std::string p = path + "." + std::to_string(i);
      lines_[p] = node[i].Mark().line + 1;
      indexLines(node[i], p);
    }
  }
}

std::string SceneFile::where(const std::string& key_path) const {
  for (const std::string& o : overridden_)
    if (key_path == o || key_path.rfind(o + ".", 0) == 0) return file_ + " (--set " + o + "): ";
  // The deepest prefix of the path that the file has.
  std::string p = key_path;
  while (!p.empty()) {
    auto it = lines_.find(p);
    if (it != lines_.end()) return file_ + ":" + std::to_string(it->second) + ": ";
    auto dot = p.rfind('.');
    if (dot == std::string::npos) break;
    p = p.substr(0, dot);
  }
  return file_ + ": ";
}

std::string SceneFile::error(const std::string& key_path, const std::string& message) const {
  return where(key_path) + (key_path.empty() ? "" : key_path + ": ") + message;
}

std::string SceneFile::resolvedYaml() const {
  YAML::Emitter e;
  e << root_;
  return std::string(e.c_str()) + "\n";
}

Scene SceneFile::parse() const {
  Scene s;
  s.file = file_;
  try {
    Params root(root_, "");
    s.name = root.string("scene", std::filesystem::path(file_).stem().string());

    Params modules = root.child("modules");
    if (modules.keys().empty()) throw ConfigError("modules", "a scene needs at least one module");
    for (const std::string& name : modules.keys()) {
      if (name.empty() || name.find_first_of("/. ") != std::string::npos)
        throw ConfigError("modules." + name, "a module instance name may not contain '/', '.' or spaces");
      Params m = modules.child(name);
      ModuleSpec ms;
      ms.name = name;
      ms.path = "modules." + name;
      ms.exec = m.string("exec");
      ms.connect = m.string("connect", "");
      if (!ms.connect.empty() && ms.connect.rfind("tcp://", 0) != 0 && ms.connect.rfind("ipc://", 0) != 0)
        throw ConfigError(m.keyPath("connect"), "must be tcp://HOST:PORT or ipc://PATH, got '" + ms.connect + "'");
      ms.keys = m.string("keys", "");
      ms.insecure = m.boolean("insecure", false);
      checkLinkSecurity(ms, m, s.modules);
      ms.launcher = readLauncher(m);
      if (!ms.launcher.empty() && !ms.connect.empty())
        throw ConfigError(m.keyPath("launcher"), "applies to a module floe starts, not to one started by hand (connect:)");
      YAML::Node section(YAML::NodeType::Map);
      for (const std::string& k : m.keys()) {
        if (std::find_if(std::begin(kOrchestratorModuleKeys), std::end(kOrchestratorModuleKeys),
                         [&](const char* o) { return k == o; }) != std::end(kOrchestratorModuleKeys))
          continue;
        m.accept(k);  // validated by the module itself
        section[k] = YAML::Clone(m.node()[k]);
      }
      YAML::Emitter e;
      e << section;
      ms.section = e.c_str();
      s.modules.push_back(ms);
    }

    for (const Params& x : root.list("exchanges")) {
      ExchangeSpec ex;
      ex.path = x.path();
      ex.from = parseRef(x.string("from"), x.keyPath("from"), *this);
      ex.to = parseRef(x.string("to"), x.keyPath("to"), *this);
      ex.mapping = x.choice("mapping", kDefaultMapping, mappingNames());
      if (x.has("report")) {
        Params r = x.child("report");
        ex.report = r.string("name");
        std::string c = r.choice("component", "z", {"x", "y", "z"});
        ex.report_component = c == "x" ? 0 : c == "y" ? 1 : 2;
        r.finish();
      }
      bool from_ok = false, to_ok = false;
      for (const auto& m : s.modules) {
        from_ok |= m.name == ex.from.instance;
        to_ok |= m.name == ex.to.instance;
      }
      if (!from_ok) throw ConfigError(x.keyPath("from"), "no module instance named '" + ex.from.instance + "'");
      if (!to_ok) throw ConfigError(x.keyPath("to"), "no module instance named '" + ex.to.instance + "'");
      if (ex.from.instance == ex.to.instance)
        throw ConfigError(x.keyPath("to"), "an exchange connects two different module instances");
      x.finish();
      s.exchanges.push_back(ex);
    }
    for (std::size_t i = 0; i < s.exchanges.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (s.exchanges[i].to.str() == s.exchanges[j].to.str())
          throw ConfigError(s.exchanges[i].path + ".to", "field '" + s.exchanges[i].to.str() +
                                                             "' is already fed by " + s.exchanges[j].path);

    Params time = root.child("time");
    if (!time.has("dt")) time.accept("dt");
    if (time.has("dt") && time.node()["dt"].IsScalar() && time.node()["dt"].Scalar() == "auto") {
      time.accept("dt");
    } else if (time.has("dt")) {
      s.dt = time.number("dt", Range::positive());
    }
    s.safety = time.number("safety", 0.8, {0.0, 1.0, true, false});
    if (time.has("steps") && time.has("end"))
      throw ConfigError("time.end", "give either time.steps or time.end, not both");
    if (time.has("steps")) s.steps = time.integer("steps", 0, 1000000000000LL);
    if (time.has("end")) s.end = time.number("end", Range::positive());
    if (!s.steps && !s.end) throw ConfigError("time", "time.steps or time.end is required");
    s.force_dt = time.boolean("force_dt", false);
    if (time.has("stop_when")) {
      Params w = time.child("stop_when");
      StopWhen sw;
      if (w.has("scalar") && w.node()["scalar"].IsSequence()) {
        for (const auto& item : w.node()["scalar"]) {
          if (!item.IsScalar())  // (a nested list or map: as<string>() would throw past every handler)
            throw ConfigError(w.keyPath("scalar"), "a list of scalar names, each a plain name");
          sw.scalars.push_back(item.as<std::string>());
        }
        w.accept("scalar");
        if (sw.scalars.empty()) throw ConfigError(w.keyPath("scalar"), "an empty list");
      } else {
        sw.scalars.push_back(w.string("scalar"));
      }
      sw.scalar = sw.scalars.front();
      sw.below = w.number("below", Range::positive());
      sw.min_steps = w.integer("min_steps", 1, 0, 1000000000000LL);
      s.stop_when = sw;
    }

    Params out = root.child("output");
    s.output_interval = out.integer("interval", 1, 1, 1000000000000LL);
    s.field_interval = out.integer("fields", 0, 0, 1000000000000LL);

    Params health = root.child("health");
    s.timeout_s = health.number("timeout_s", 60.0, Range::positive());
    s.setup_timeout_s = health.number("setup_timeout_s", 600.0, Range::positive());
    s.retries = health.integer("retries", 0, 0, 1000);

    root.finish();
  } catch (const ConfigError& e) {
    throw SceneError(error(e.keyPath(), e.message()));
  }
  return s;
}

}  // namespace floe::orch

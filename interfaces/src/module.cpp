#include "floe/module.hpp"

#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "floe/json.hpp"

namespace floe {

void Scalars::set(const std::string& name, double value) {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) {
      values_[i] = value;
      return;
    }
  }
  names_.push_back(name);
  values_.push_back(value);
}

double StepInfo::globalOr(const std::string& name, double fallback) const {
  if (!global) return fallback;
  auto it = global->find(name);
  return it == global->end() ? fallback : it->second;
}

void Module::adoptMesh(const std::string& mesh, const CouplingMesh&) {
  throw std::runtime_error("this module adopts no mesh (asked to adopt '" + mesh + "')");
}

void Module::saveCheckpoint(const std::string& path) const {
  throw std::runtime_error("this module does not support checkpoints (asked to write " + path + ")");
}

void Module::restoreCheckpoint(const std::string& path) {
  throw std::runtime_error("this module does not support checkpoints (asked to read " + path + ")");
}

std::string descriptionToYaml(const Description& d) {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "kind" << YAML::Value << d.kind << YAML::Key << "summary" << YAML::Value
    << d.summary << YAML::Key << "meshes" << YAML::Value << YAML::BeginSeq;
  for (const MeshDecl& m : d.meshes) {
    e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << m.name << YAML::Key << "adopted" << YAML::Value
      << m.adopted << YAML::Key << "fields" << YAML::Value << YAML::BeginSeq;
    for (const FieldDecl& f : m.fields) {
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << f.name << YAML::Key << "components"
        << YAML::Value << f.components << YAML::Key << "written" << YAML::Value << f.written << YAML::Key
        << "timing" << YAML::Value << (f.timing == FieldTiming::State ? "state" : "response") << YAML::Key
        << "extensive" << YAML::Value << f.extensive << YAML::Key << "unit" << YAML::Value << f.unit
        << YAML::EndMap;
    }
    e << YAML::EndSeq << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::Key << "results" << YAML::Value << YAML::Flow << d.results << YAML::EndMap;
  return e.c_str();
}

Description descriptionFromYaml(const std::string& text) {
  YAML::Node n = YAML::Load(text);
  Description d;
  d.kind = n["kind"].as<std::string>();
  d.summary = n["summary"].as<std::string>("");
  for (const auto& m : n["meshes"]) {
    MeshDecl md;
    md.name = m["name"].as<std::string>();
    md.adopted = m["adopted"] && m["adopted"].as<bool>();
    for (const auto& f : m["fields"]) {
      FieldDecl fd;
      fd.name = f["name"].as<std::string>();
      fd.components = f["components"].as<int>();
      fd.written = f["written"].as<bool>();
      fd.timing = f["timing"].as<std::string>() == "state" ? FieldTiming::State : FieldTiming::Response;
      fd.extensive = f["extensive"].as<bool>();
      fd.unit = f["unit"].as<std::string>("");
      md.fields.push_back(fd);
    }
    d.meshes.push_back(md);
  }
  if (n["results"]) d.results = n["results"].as<std::vector<std::string>>();
  return d;
}

std::string descriptionToJson(const Description& d) {
  json::Value meshes = json::Value::array();
  for (const MeshDecl& m : d.meshes) {
    json::Value fields = json::Value::array();
    for (const FieldDecl& f : m.fields)
      fields.push_back({{"name", f.name},
                        {"components", f.components},
                        {"direction", f.written ? "write" : "read"},
                        {"timing", f.timing == FieldTiming::State ? "state" : "response"},
                        {"extensive", f.extensive},
                        {"unit", f.unit}});
    meshes.push_back({{"name", m.name}, {"adopted", m.adopted}, {"fields", std::move(fields)}});
  }
  json::Value o = {{"kind", d.kind}, {"summary", d.summary}, {"meshes", std::move(meshes)}, {"results", d.results}};
  return json::text(o);
}

}  // namespace floe
